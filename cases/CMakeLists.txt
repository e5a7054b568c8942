file(GLOB SER_CASE_SOURCES CONFIGURE_DEPENDS *.cpp */*.cpp)
add_library(ser_cases OBJECT ${SER_CASE_SOURCES})
target_include_directories(ser_cases PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(ser_cases PUBLIC ser_framework)
