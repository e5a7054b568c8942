# ser-bench: the SER benchmark (runner/bench runs it). Not a test: CI only builds it, and a smoke run on
# lavapipe (no SER there) checks that it measures plain tracing and exits 4.
add_executable(ser-bench main.cpp gpu_timer.cpp)
target_include_directories(ser-bench PRIVATE ${PROJECT_SOURCE_DIR})
target_link_libraries(ser-bench PRIVATE ser_framework CLI11::CLI11 nlohmann_json::nlohmann_json)
set_target_properties(ser-bench PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})
# Exit 4 (SER missing: plain tracing measured, SER modes listed as unsupported) is what lavapipe gives.
add_test(NAME bench/lavapipe_plain_only
  COMMAND sh -c "\"$0\" --sizes 4096 --repeats 2 --warmup 1 --json \"$1\"; rc=$?; [ $rc = 0 ] || [ $rc = 4 ]"
          $<TARGET_FILE:ser-bench> ${PROJECT_BINARY_DIR}/bench-lavapipe.json)
set_tests_properties(bench/lavapipe_plain_only PROPERTIES ENVIRONMENT "VK_DRIVER_FILES=/usr/share/vulkan/icd.d/lvp_icd.json")
