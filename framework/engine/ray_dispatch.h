// One ray dispatch described as data (program, scene, buffers, SBT, launch) and the one function that runs
// it. The description is also the cache key: two dispatches with equal descriptions give equal outputs,
// so every case of a batch that asks for the same one shares a single run.
#pragma once

#include <cstdint>
#include <cstring>
#include <map>
#include <memory>
#include <span>
#include <stdexcept>
#include <string>
#include <vector>

#include "framework/engine/ray_program.h"
#include "framework/scene/scene.h"
#include "framework/vk/buffer.h"
#include "framework/vk/features.h"
#include "framework/vk/sbt.h"

namespace ser {

class Device;
class Session;
class SceneAccel;
class DescriptorLayout;
class DescriptorSet;

// A storage buffer: its size, what it starts with, and whether the dispatch's outputs include it.
struct BufferSpec {
  uint32_t binding = 0;
  size_t size = 4;
  std::vector<uint8_t> data;  // the initial contents (size bytes), or empty: every byte is `fill`
  uint8_t fill = 0;
  bool readBack = false;
  MemoryKind memory = MemoryKind::HostVisible;  // DeviceLocal: no initial contents, never read back

  template <typename T>
  static BufferSpec input(uint32_t binding, std::span<const T> values) {
    BufferSpec b{binding, std::max<size_t>(values.size_bytes(), 4), {}, 0, false};
    b.data.resize(b.size, 0);
    if (!values.empty()) std::memcpy(b.data.data(), values.data(), values.size_bytes());
    return b;
  }
  template <typename T>
  static BufferSpec input(uint32_t binding, const std::vector<T>& values) { return input(binding, std::span<const T>(values)); }
  // A buffer the shaders write, read back after the dispatch.
  static BufferSpec output(uint32_t binding, size_t bytes, uint8_t fill = 0) {
    return BufferSpec{binding, std::max<size_t>(bytes, 4), {}, fill, true};
  }
};

// How a dispatch is traced: vkCmdTraceRaysKHR; vkCmdTraceRaysIndirectKHR, the size read from a buffer (needs
// Feature::TraceRaysIndirect); vkCmdTraceRaysIndirect2KHR, the size and the shader binding table regions read from a
// VkTraceRaysIndirectCommand2KHR (needs Feature::TraceRaysIndirect2).
enum class TraceCommand { Direct, Indirect, Indirect2 };

struct Launch {
  uint32_t width = 1, height = 1, depth = 1;
  TraceCommand command = TraceCommand::Direct;
  bool indirect() const { return command != TraceCommand::Direct; }
};

struct RayDispatch {
  FeatureSet features;  // the device the dispatch runs on
  RayProgram program;
  // Built once per device (SceneAccel) and bound at binding 0; nullptr: no acceleration structure.
  const Scene* scene = nullptr;
  std::vector<BufferSpec> buffers;
  SbtDesc sbt;
  Launch launch;

  std::string key() const;  // everything that decides the outputs
};

// A scene program's SBT (framework/capture/scene_program.h) for `program`, which must have one miss
// shader and the scene's hit groups.
SbtDesc sceneSbtFor(const RayProgram& program, const Scene& scene);

// The read-back buffers after the dispatch, by binding.
class DispatchOutputs {
 public:
  void set(uint32_t binding, std::vector<uint8_t> bytes) { buffers_[binding] = std::move(bytes); }
  // Binding `binding` as `count` values of T (throws if the buffer is not an output or is too small).
  template <typename T>
  std::vector<T> read(uint32_t binding, size_t count) const {
    const std::vector<uint8_t>& b = bytes(binding);
    if (b.size() < count * sizeof(T)) throw std::logic_error("dispatch output " + std::to_string(binding) + " is too small");
    std::vector<T> out(count);
    if (count) std::memcpy(out.data(), b.data(), count * sizeof(T));
    return out;
  }
  const std::vector<uint8_t>& bytes(uint32_t binding) const;

 private:
  std::map<uint32_t, std::vector<uint8_t>> buffers_;
};

// A dispatch made ready on one device: pipeline, buffers, descriptor set, SBT. Record it as many times as
// needed (the benchmark), or run it once (dispatch()).
class PreparedDispatch {
 public:
  // `layout` and `pipeline` must come from buildProgram for this dispatch's program and buffers.
  PreparedDispatch(Device& device, const RayDispatch& d, VkAccelerationStructureKHR tlas,
                   std::shared_ptr<const DescriptorLayout> layout, const RtPipeline& pipeline);
  ~PreparedDispatch();
  PreparedDispatch(const PreparedDispatch&) = delete;
  PreparedDispatch& operator=(const PreparedDispatch&) = delete;

  void record(VkCommandBuffer cmd) const { record(cmd, launch_); }
  void record(VkCommandBuffer cmd, Launch launch) const;
  DispatchOutputs read() const;

 private:
  const RtPipeline& pipeline_;
  std::vector<std::pair<BufferSpec, Buffer>> buffers_;
  std::unique_ptr<DescriptorSet> set_;
  std::unique_ptr<Sbt> sbt_;
  Launch launch_;
  std::unique_ptr<Buffer> indirect_;  // VkTraceRaysIndirectCommand(2)KHR of launch_, when indirect
};

// A built program: the descriptor layout of the dispatch's bindings and the pipeline on it.
struct BuiltProgram {
  std::shared_ptr<const DescriptorLayout> layout;
  std::unique_ptr<RtPipeline> pipeline;
};
BuiltProgram buildProgram(Device& device, const RayDispatch& d);
// The shape of a dispatch's bindings (what its descriptor layout depends on): "a0 b1 b2".
std::string bindingShape(const RayDispatch& d);

// Runs `d` on the session's device (once per equal description and device) and returns its outputs, which
// the session's cache owns: the reference outlives `d` (a temporary description is fine: gnu::no_dangling).
[[gnu::no_dangling]] const DispatchOutputs& dispatch(Session& session, const RayDispatch& d);
// The same, for outputs one case reads once (generated programs, thousands a run): the pipeline, scene and
// device are the session's, the outputs are nobody's but the caller's, so memory stays one dispatch's.
DispatchOutputs dispatchOnce(Session& session, const RayDispatch& d);

}  // namespace ser
