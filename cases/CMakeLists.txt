file(GLOB SER_CASE_SOURCES CONFIGURE_DEPENDS *.cpp */*.cpp)
list(FILTER SER_CASE_SOURCES EXCLUDE REGEX "/tests/")
add_library(ser_cases OBJECT ${SER_CASE_SOURCES})
target_include_directories(ser_cases PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(ser_cases PUBLIC ser_framework)

# Tests over every registered case (what the cases declare). Built beside ser-suite, where the emulation
# layer's folder is (framework/vk/ser_emulation.h), for the test that runs cases on lavapipe.
file(GLOB SER_CASE_TESTS CONFIGURE_DEPENDS tests/*.cpp)
add_executable(cases_tests ${SER_CASE_TESTS})
target_link_libraries(cases_tests PRIVATE ser_cases GTest::gtest_main)
set_target_properties(cases_tests PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})
add_dependencies(cases_tests VkLayer_ser_emulation)
gtest_discover_tests(cases_tests TEST_PREFIX "cases/" DISCOVERY_MODE PRE_TEST
  PROPERTIES ENVIRONMENT "VK_DRIVER_FILES=/usr/share/vulkan/icd.d/lvp_icd.json")
