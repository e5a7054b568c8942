# ser-mutate: mutation testing of the suite (main.cpp). All but main() is a library, so that its unit tests
# link the same code.
add_library(ser_mutation STATIC candidates.cpp discovery.cpp mutant_job.cpp mutator.cpp options.cpp report.cpp
  rescore.cpp run.cpp score.cpp workers.cpp)
target_include_directories(ser_mutation PUBLIC ${PROJECT_SOURCE_DIR})
# ser_framework: glslang (spirv.hpp11), SPIRV-Tools (spvBinaryParse); ser_runner: the process pool, the case
# selection, the exit codes and the stop signal, shared with ser-suite.
target_link_libraries(ser_mutation PUBLIC ser_framework ser_runner CLI11::CLI11 nlohmann_json::nlohmann_json)

add_executable(ser-mutate main.cpp)
# Cases register themselves from static initializers: link their objects whole (as ser-suite does).
target_link_libraries(ser-mutate PRIVATE ser_mutation ser_cases)
set_target_properties(ser-mutate PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})

# The operators on real modules of the suite, and the workers (no device needed).
add_executable(mutation_tests mutator_test.cpp workers_test.cpp score_test.cpp)
target_link_libraries(mutation_tests PRIVATE ser_mutation ser_framework GTest::gtest_main)
target_compile_definitions(mutation_tests PRIVATE SER_NV_EQUIVALENTS="${CMAKE_CURRENT_SOURCE_DIR}/nv_equivalents.txt")
gtest_discover_tests(mutation_tests TEST_PREFIX "mutation/" DISCOVERY_MODE PRE_TEST)

# CI on lavapipe: every built-in mutant (a built-in read as another, builtin.*; a float built-in a few ULPs or
# 0.1% off, float.ulp:*) of the capture pipeline must be killed by a few scene cases, but those listed (with
# why) in smoke_survivors.txt, which must survive. About 40 s on 2 cores.
add_test(NAME mutation/scene_capture_smoke
  COMMAND ser-mutate --tier smoke --operators "builtin.*,float.ulp:*" --expect-all-killed
    --equivalent ${CMAKE_CURRENT_SOURCE_DIR}/smoke_survivors.txt --json ${PROJECT_BINARY_DIR}/mutation-smoke.json)
set_tests_properties(mutation/scene_capture_smoke PROPERTIES TIMEOUT 300
  ENVIRONMENT "VK_DRIVER_FILES=/usr/share/vulkan/icd.d/lvp_icd.json")

# Hit-object modules mutated on lavapipe through the emulation layer (--ser-emulation auto): every getter and
# execute mutant of the NV probe's ray generation modules (58) must be killed by a smoke case. About 30 s.
add_test(NAME mutation/emulated_probe_getters
  COMMAND ser-mutate --tier smoke --filter "ser.nv.trace.*" --modules "*ser_probe.rgen*" --operators "getter.*,execute.*"
    --ser-emulation auto --jobs 2 --expect-all-killed --equivalent ${CMAKE_CURRENT_SOURCE_DIR}/nv_equivalents.txt)
set_tests_properties(mutation/emulated_probe_getters PROPERTIES TIMEOUT 300
  ENVIRONMENT "VK_DRIVER_FILES=/usr/share/vulkan/icd.d/lvp_icd.json")

# The case selection and the exit statuses, shared with ser-suite.
add_test(NAME mutation/selection COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/selection_test.sh $<TARGET_FILE:ser-mutate>)
set_tests_properties(mutation/selection PROPERTIES TIMEOUT 120
  ENVIRONMENT "VK_DRIVER_FILES=/usr/share/vulkan/icd.d/lvp_icd.json")

# Stopped by SIGTERM, ser-mutate still prints and writes the scores of the mutants that ran.
add_test(NAME mutation/sigterm_writes_scores COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/sigterm_test.sh $<TARGET_FILE:ser-mutate>)
set_tests_properties(mutation/sigterm_writes_scores PROPERTIES TIMEOUT 60
  ENVIRONMENT "VK_DRIVER_FILES=/usr/share/vulkan/icd.d/lvp_icd.json")

# The H100 run's mutants (baselines/nvidia-580-mutate.json, a random sample: README "Mutation score") scored
# again with the current rules (nv_equivalents.txt): what the README reports, and a change of the rules shows
# here. No device: which mutants were killed is the run's record.
add_test(NAME mutation/h100_sample_rescored
  COMMAND ser-mutate --rescore ${PROJECT_SOURCE_DIR}/baselines/nvidia-580-mutate.json
    --equivalent ${CMAKE_CURRENT_SOURCE_DIR}/nv_equivalents.txt)
set_tests_properties(mutation/h100_sample_rescored PROPERTIES
  PASS_REGULAR_EXPRESSION "638 killed     4 survived   135 equivalent.*overall score 99.4%, 95% interval 98.4% to 99.8%")

# The interpreted generated programs on lavapipe through the emulation layer (baselines/lavapipe-emulated-fuzz-vm-
# mutate.json, README "Generated programs"), rescored with their rules: every mutant killed or equivalent.
add_test(NAME mutation/fuzz_vm_rescored
  COMMAND ser-mutate --rescore ${PROJECT_SOURCE_DIR}/baselines/lavapipe-emulated-fuzz-vm-mutate.json
    --equivalent ${CMAKE_CURRENT_SOURCE_DIR}/fuzz_equivalents.txt --expect-all-killed)
set_tests_properties(mutation/fuzz_vm_rescored PROPERTIES
  PASS_REGULAR_EXPRESSION "182 killed     0 survived    18 equivalent.*overall score 100.0%")

# The EXT sample of lavapipe through the emulation layer (baselines/lavapipe-emulated-ext-mutate.json, README
# "Mutation testing"), rescored the same way.
add_test(NAME mutation/emulated_ext_sample_rescored
  COMMAND ser-mutate --rescore ${PROJECT_SOURCE_DIR}/baselines/lavapipe-emulated-ext-mutate.json
    --equivalent ${CMAKE_CURRENT_SOURCE_DIR}/nv_equivalents.txt)
set_tests_properties(mutation/emulated_ext_sample_rescored PROPERTIES
  PASS_REGULAR_EXPRESSION "1715 killed     0 survived   433 equivalent.*overall score 100.0%, 95% interval 99.8% to 100.0%")
