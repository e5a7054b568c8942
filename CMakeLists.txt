cmake_minimum_required(VERSION 3.25)
project(ser_suite LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
add_compile_options(-Wall -Wextra -Wno-missing-field-initializers)

# Every dependency comes from a distribution package (see runner/lib/packages.sh).
find_package(VulkanHeaders 1.4.350 CONFIG REQUIRED)
find_package(volk CONFIG REQUIRED)
find_package(glslang 16.3 CONFIG REQUIRED)
find_package(SPIRV-Tools CONFIG REQUIRED)
find_package(GTest CONFIG REQUIRED)
find_package(glm CONFIG REQUIRED)
find_package(nlohmann_json CONFIG REQUIRED)
find_package(CLI11 CONFIG REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(XXHASH REQUIRED IMPORTED_TARGET libxxhash)

enable_testing()
include(GoogleTest)

add_subdirectory(shaders)
add_subdirectory(framework)
add_subdirectory(layer)
add_subdirectory(cases)
add_subdirectory(runner)
add_subdirectory(bench)
add_subdirectory(tools)

# What `runner/setup` builds by default, and all `runner/run` needs: the suite and the emulation layer. The
# tests, the benchmark and the tools are built by `runner/setup --all` (runner/test) or on first use.
add_custom_target(suite DEPENDS ser-suite VkLayer_ser_emulation)
