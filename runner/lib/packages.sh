# Packages the suite builds and runs with, and the oldest version of each it accepts.
# Sourced by runner/setup. The minimums come from what the suite uses:
#   Vulkan 1.4.350 headers define the EXT SER structures; glslang 16.3 has the hitKind overload of
#   hitObjectRecordFromQueryEXT; Mesa 25 has lavapipe with ray tracing pipelines and ray queries.
# Format: "package minimum-version" (minimum "-" means any version).
SER_PACKAGES=(
  "g++ 4:13"
  "cmake 3.25"
  "ninja-build -"
  "pkgconf -"
  "libvulkan-dev 1.4.350"
  "libvulkan-volk-dev 1.4.350"
  "glslang-dev 16.3"
  "glslang-tools 16.3"
  "spirv-tools 2025.1"
  "spirv-headers -"
  "libgtest-dev 1.14"
  "libglm-dev 1.0"
  "nlohmann-json3-dev 3.11"
  "libcli11-dev 2.3"
  "libxxhash-dev 0.8"
  "libpng-dev 1.6"
  "vulkan-validationlayers 1.4.350"
  "mesa-vulkan-drivers 25.1"
  "vulkan-utility-libraries-dev 1.4.350"
  "vulkan-tools -"
  "file -"
  "binutils -"
  "libglvnd0 -"
  "libegl1 -"
  "libgl1 -"
  "libglx0 -"
  "libopengl0 -"
  "libgles2 -"
)
