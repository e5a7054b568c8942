add_executable(ser-suite main.cpp gtest_adapter.cpp report.cpp)
target_include_directories(ser-suite PRIVATE ${PROJECT_SOURCE_DIR})
# Cases register themselves from static initializers: link their objects whole.
target_link_libraries(ser-suite PRIVATE ser_cases ser_framework GTest::gtest CLI11::CLI11 nlohmann_json::nlohmann_json)
set_target_properties(ser-suite PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})

# The suite itself on the default device (lavapipe), validation required: every case must be Pass or
# NotSupported with no validation error.
add_test(NAME suite/lavapipe COMMAND ser-suite --validation=on --json ${PROJECT_BINARY_DIR}/suite-lavapipe.json)
set_tests_properties(suite/lavapipe PROPERTIES ENVIRONMENT "VK_DRIVER_FILES=/usr/share/vulkan/icd.d/lvp_icd.json")

file(GLOB SER_RUNNER_TESTS CONFIGURE_DEPENDS tests/*.sh)
foreach(t IN LISTS SER_RUNNER_TESTS)
  get_filename_component(n ${t} NAME_WE)
  add_test(NAME runner/${n} COMMAND bash ${t} $<TARGET_FILE:ser-suite>)
  set_tests_properties(runner/${n} PROPERTIES ENVIRONMENT "VK_DRIVER_FILES=/usr/share/vulkan/icd.d/lvp_icd.json")
endforeach()
