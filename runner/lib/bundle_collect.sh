#!/usr/bin/env bash
# Part of runner/bundle, run where the build lives (host or forky root): copies ser-suite and the closure of
# the shared libraries it, the Vulkan loader, the validation layer and the glvnd libraries need into $1.
set -euo pipefail
dst=$1/ser-suite-bundle multiarch=/usr/lib/x86_64-linux-gnu
cp build/ser-suite "$dst/bin/"
# The benchmark (runner/bench) travels too; it needs no library the suite does not.
[ -x build/ser-bench ] && cp build/ser-bench "$dst/bin/"
roots=(build/ser-suite "$multiarch/libvulkan.so.1" "$multiarch/libVkLayer_khronos_validation.so"
             "$multiarch/libGLdispatch.so.0" "$multiarch/libGLX.so.0" "$multiarch/libEGL.so.1"
             "$multiarch/libOpenGL.so.0" "$multiarch/libGL.so.1" "$multiarch/libGLESv2.so.2")
for f in "${roots[@]}"; do
  [ "$f" = build/ser-suite ] || cp -L "$f" "$dst/lib/"
  for lib in $(ldd "$f" | awk '/=> \// {print $3} /^\t\/lib64/ {print $1}'); do cp -Ln "$lib" "$dst/lib/"; done
done
cp /usr/share/vulkan/explicit_layer.d/VkLayer_khronos_validation.json "$dst/layers/"
strip --strip-debug "$dst/bin/"* "$dst/lib/"*.so* 2>/dev/null || true
