# ser-expected writes and checks the expected/ files (runner/expected, the test expected/up_to_date).
add_executable(ser-expected main.cpp)
target_link_libraries(ser-expected PRIVATE ser_expected)
set_target_properties(ser-expected PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})
add_test(NAME expected/up_to_date COMMAND ser-expected --check ${PROJECT_SOURCE_DIR}/expected)
