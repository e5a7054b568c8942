# ==== BEGIN spirv/lower targets (SPIR-V IR and lowering passes) ====
# The grammar table is generated at build time from the spirv-headers JSON (never read at run time).
find_path(SER_SPIRV_GRAMMAR_DIR spirv.core.grammar.json PATH_SUFFIXES spirv/unified1 REQUIRED)
add_executable(ser_spirv_grammar_gen spirv/grammar_gen.cpp)
target_link_libraries(ser_spirv_grammar_gen PRIVATE nlohmann_json::nlohmann_json)
set(SER_GRAMMAR_TABLE ${CMAKE_CURRENT_BINARY_DIR}/spirv_grammar_table.cpp)
add_custom_command(
  OUTPUT ${SER_GRAMMAR_TABLE}
  COMMAND ser_spirv_grammar_gen ${SER_SPIRV_GRAMMAR_DIR}/spirv.core.grammar.json ${SER_GRAMMAR_TABLE}
  DEPENDS ser_spirv_grammar_gen ${SER_SPIRV_GRAMMAR_DIR}/spirv.core.grammar.json
  COMMENT "Generating the SPIR-V grammar table")

add_library(ser_spirv_ir STATIC spirv/grammar.cpp spirv/module.cpp spirv/builder.cpp ${SER_GRAMMAR_TABLE})
target_include_directories(ser_spirv_ir PUBLIC ${PROJECT_SOURCE_DIR})
set_target_properties(ser_spirv_ir PROPERTIES POSITION_INDEPENDENT_CODE ON)


if(TARGET ser_framework)
  add_executable(layer_lower_tests tests/spirv_ir_test.cpp)
  target_link_libraries(layer_lower_tests PRIVATE ser_spirv_ir ser_framework SPIRV-Tools-static GTest::gtest_main)
  gtest_discover_tests(layer_lower_tests TEST_PREFIX layer/ DISCOVERY_TIMEOUT 60)
endif()
# ==== END spirv/lower targets ====
