# The GLSL templates and the headers shared with C++ (cpp_glsl.h) are compiled into the binary, so a bundle
# needs no shader files beside it.
file(GLOB SER_SHADER_FILES CONFIGURE_DEPENDS
  ${CMAKE_CURRENT_SOURCE_DIR}/*.glsl ${CMAKE_CURRENT_SOURCE_DIR}/*.h ${CMAKE_CURRENT_SOURCE_DIR}/*.rgen
  ${CMAKE_CURRENT_SOURCE_DIR}/*.rchit ${CMAKE_CURRENT_SOURCE_DIR}/*.rmiss ${CMAKE_CURRENT_SOURCE_DIR}/*.rahit ${CMAKE_CURRENT_SOURCE_DIR}/*.rint
  ${CMAKE_CURRENT_SOURCE_DIR}/*.rcall)
string(REPLACE ";" "|" SER_SHADER_LIST "${SER_SHADER_FILES}")  # a list cannot cross the command line
set(SER_EMBEDDED ${CMAKE_CURRENT_BINARY_DIR}/embedded_shaders.cpp)
add_custom_command(
  OUTPUT ${SER_EMBEDDED}
  COMMAND ${CMAKE_COMMAND} -DOUT=${SER_EMBEDDED} "-DFILES=${SER_SHADER_LIST}"
          -P ${CMAKE_CURRENT_SOURCE_DIR}/embed.cmake
  DEPENDS ${SER_SHADER_FILES} ${CMAKE_CURRENT_SOURCE_DIR}/embed.cmake
  COMMENT "Embedding shader templates"
  VERBATIM)
add_library(ser_shaders STATIC ${SER_EMBEDDED})
target_include_directories(ser_shaders PUBLIC ${PROJECT_SOURCE_DIR})
