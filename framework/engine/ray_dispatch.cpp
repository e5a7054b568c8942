#include "framework/engine/ray_dispatch.h"

#include <cstdio>

#include <xxhash.h>

#include "framework/capture/scene_program.h"
#include "framework/core/session.h"
#include "framework/engine/scene_digest.h"
#include "framework/vk/accel.h"
#include "framework/vk/descriptors.h"
#include "framework/vk/device.h"
#include "framework/vk/rt_pipeline.h"

namespace ser {
namespace {

std::string hex(uint64_t v) {
  char b[20];
  std::snprintf(b, sizeof b, "%016llx", static_cast<unsigned long long>(v));
  return b;
}

// The Indirect2 command of a launch: the SBT's regions as vkCmdTraceRaysKHR gets them, and the size.
VkTraceRaysIndirectCommand2KHR indirectCommand2(const Sbt& sbt, uint32_t width, uint32_t height, uint32_t depth) {
  VkTraceRaysIndirectCommand2KHR c{};
  c.raygenShaderRecordAddress = sbt.raygen().deviceAddress;
  c.raygenShaderRecordSize = sbt.raygen().size;
  c.missShaderBindingTableAddress = sbt.miss().deviceAddress;
  c.missShaderBindingTableSize = sbt.miss().size;
  c.missShaderBindingTableStride = sbt.miss().stride;
  c.hitShaderBindingTableAddress = sbt.hit().deviceAddress;
  c.hitShaderBindingTableSize = sbt.hit().size;
  c.hitShaderBindingTableStride = sbt.hit().stride;
  c.callableShaderBindingTableAddress = sbt.callable().deviceAddress;
  c.callableShaderBindingTableSize = sbt.callable().size;
  c.callableShaderBindingTableStride = sbt.callable().stride;
  c.width = width;
  c.height = height;
  c.depth = depth;
  return c;
}

std::string recordKey(const SbtRecord& r) {
  return std::to_string(r.group) + ":" + hex(XXH64(r.data.data(), r.data.size(), 0)) + "/" + std::to_string(r.data.size());
}

// Bindings of `d` over `buffers` (one per BufferSpec, in order), the TLAS at binding 0.
template <typename GetBuffer>
Bindings bindingsOf(const RayDispatch& d, VkAccelerationStructureKHR tlas, GetBuffer buffer) {
  Bindings b;
  if (d.scene) b.accelerationStructure(0, tlas);
  for (size_t k = 0; k < d.buffers.size(); ++k) b.storageBuffer(d.buffers[k].binding, buffer(k));
  return b;
}

}  // namespace

std::string RayDispatch::key() const {
  std::string k = program.key() + "|launch " + std::to_string(launch.width) + "x" + std::to_string(launch.height) + "x" +
                  std::to_string(launch.depth) +
                  (launch.command == TraceCommand::Indirect ? " indirect" : launch.command == TraceCommand::Indirect2 ? " indirect2" : "");
  if (scene) k += "|accel " + hex(accelDigest(*scene));
  for (const BufferSpec& b : buffers)
    k += "|buffer " + std::to_string(b.binding) + ":" + std::to_string(b.size) + ":" +
         (b.data.empty() ? "fill " + std::to_string(b.fill) : hex(XXH64(b.data.data(), b.data.size(), 0))) +
         (b.readBack ? ":out" : "") + (b.memory == MemoryKind::DeviceLocal ? ":local" : "");
  k += "|sbt " + recordKey(sbt.raygen);
  for (const auto* region : {&sbt.miss, &sbt.hit, &sbt.callable}) {
    k += ";";
    for (const SbtRecord& r : *region) k += recordKey(r) + ",";
  }
  return k;
}

std::string bindingShape(const RayDispatch& d) {
  std::string s = d.scene ? "a0" : "";
  for (const BufferSpec& b : d.buffers) s += (s.empty() ? "b" : " b") + std::to_string(b.binding);
  return s;
}

SbtDesc sceneSbtFor(const RayProgram& program, const Scene& scene) {
  if (!program.sceneHitGroups || program.miss.size() != 1 || !program.hitGroups.empty())
    throw std::logic_error("a scene SBT needs a program of one miss shader and the scene's hit groups");
  return sceneSbt(scene);
}

const std::vector<uint8_t>& DispatchOutputs::bytes(uint32_t binding) const {
  auto it = buffers_.find(binding);
  if (it == buffers_.end()) throw std::logic_error("binding " + std::to_string(binding) + " is not a dispatch output");
  return it->second;
}

BuiltProgram buildProgram(Device& device, const RayDispatch& d) {
  const std::vector<Buffer> none(d.buffers.size());
  BuiltProgram b;
  b.layout = std::make_shared<DescriptorLayout>(device, bindingsOf(d, VK_NULL_HANDLE, [&](size_t k) -> const Buffer& { return none[k]; }));
  b.pipeline = std::make_unique<RtPipeline>(device, d.program.compile(), b.layout->pipelineLayout());
  return b;
}

PreparedDispatch::PreparedDispatch(Device& device, const RayDispatch& d, VkAccelerationStructureKHR tlas,
                                   std::shared_ptr<const DescriptorLayout> layout, const RtPipeline& pipeline)
    : pipeline_(pipeline), launch_(d.launch) {
  buffers_.reserve(d.buffers.size());
  for (const BufferSpec& spec : d.buffers) {
    if (spec.memory == MemoryKind::DeviceLocal && (!spec.data.empty() || spec.readBack))
      throw std::logic_error("a device-local dispatch buffer has no initial contents and is never read back");
    Buffer buffer(device, spec.size, VK_BUFFER_USAGE_STORAGE_BUFFER_BIT, spec.memory);
    if (spec.memory == MemoryKind::HostVisible) {
      if (spec.data.empty()) buffer.fill(spec.fill);
      else buffer.write(spec.data.data(), spec.data.size());
    }
    buffers_.emplace_back(spec, std::move(buffer));
  }
  set_ = std::make_unique<DescriptorSet>(device, std::move(layout),
                                         bindingsOf(d, tlas, [&](size_t k) -> const Buffer& { return buffers_[k].second; }));
  sbt_ = std::make_unique<Sbt>(device, pipeline, d.sbt);
  if (launch_.command == TraceCommand::Indirect) {
    const VkTraceRaysIndirectCommandKHR size{launch_.width, launch_.height, launch_.depth};
    indirect_ = std::make_unique<Buffer>(device, sizeof size, VK_BUFFER_USAGE_INDIRECT_BUFFER_BIT);
    indirect_->write(&size, sizeof size);
  } else if (launch_.command == TraceCommand::Indirect2) {
    const VkTraceRaysIndirectCommand2KHR c = indirectCommand2(*sbt_, launch_.width, launch_.height, launch_.depth);
    indirect_ = std::make_unique<Buffer>(device, sizeof c, VK_BUFFER_USAGE_INDIRECT_BUFFER_BIT);
    indirect_->write(&c, sizeof c);
  }
}

PreparedDispatch::~PreparedDispatch() = default;

void PreparedDispatch::record(VkCommandBuffer cmd, Launch launch) const {
  vkCmdBindPipeline(cmd, VK_PIPELINE_BIND_POINT_RAY_TRACING_KHR, pipeline_.handle());
  set_->bind(cmd);
  if (launch.indirect()) {
    if (!indirect_ || launch.command != launch_.command || launch.width != launch_.width ||
        launch.height != launch_.height || launch.depth != launch_.depth)
      throw std::logic_error("an indirect launch records the command and size the dispatch was prepared with");
    if (launch.command == TraceCommand::Indirect2) vkCmdTraceRaysIndirect2KHR(cmd, indirect_->address());
    else vkCmdTraceRaysIndirectKHR(cmd, &sbt_->raygen(), &sbt_->miss(), &sbt_->hit(), &sbt_->callable(), indirect_->address());
    return;
  }
  traceRays(cmd, *sbt_, launch.width, launch.height, launch.depth);
}

DispatchOutputs PreparedDispatch::read() const {
  DispatchOutputs out;
  for (const auto& [spec, buffer] : buffers_)
    if (spec.readBack) out.set(spec.binding, buffer.read<uint8_t>());
  return out;
}

namespace {

DispatchOutputs runOn(Device& device, DeviceCache& cache, const RayDispatch& d) {
  const BuiltProgram& built = cache.program(device, d);
  const VkAccelerationStructureKHR tlas = d.scene ? cache.accel(device, *d.scene).tlas() : VK_NULL_HANDLE;
  PreparedDispatch prepared(device, d, tlas, built.layout, *built.pipeline);
  device.submit([&](VkCommandBuffer cmd) { prepared.record(cmd); });
  return prepared.read();
}

}  // namespace

const DispatchOutputs& dispatch(Session& session, const RayDispatch& d) {
  Device& device = session.device(d.features);
  // Every case that reads these outputs depends on the program's modules, also when an earlier case ran it.
  for (const ShaderModule& s : d.program.shaders()) session.noteModule(s.name());
  DeviceCache& cache = session.cache();
  return cache.outputs(d.key(), [&] { return runOn(device, cache, d); });
}

DispatchOutputs dispatchOnce(Session& session, const RayDispatch& d) {
  Device& device = session.device(d.features);
  for (const ShaderModule& s : d.program.shaders()) session.noteModule(s.name());
  return runOn(device, session.cache(), d);
}

}  // namespace ser
