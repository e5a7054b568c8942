// ser.<d>.launch_shape.<n>.<shape>: 2D and 3D launches, the CTS's large_dim cases (dEQP-VK.ray_tracing_pipeline.
// ser.large_dim.*): wide_x 15210x23x1 with reorderThread(hint, 1), tall_y 44x15181x1 and deep_z 44x1x17233 with
// reorderThread(h, hint, 1). Each invocation traces a row ray chosen by its launch id (framework/ser/row.h;
// SBT offset 1, miss index 1, as the CTS), executes, and leaves a word at its flattened launch index that
// depends on its id and on what ran: every invocation of the launch ran exactly once, with its own id.
// ser.<d>.launch_shape.max_launch.xyz: a 256x256xD launch, D as large as the device's
// maxRayDispatchInvocationCount and trace-rays bounds allow (within 65536 of the maximum), checked by a sum and a
// count per row (y, z) computed on the CPU, so the buffer stays small; full tier only.
// ser.<d>.launch_shape.11520.indirect_xyz: a 96x40x3 launch through vkCmdTraceRaysIndirectKHR (needs
// rayTracingPipelineTraceRaysIndirect), whose size only the device reads; indirect2_xyz the same through
// vkCmdTraceRaysIndirect2KHR (needs rayTracingPipelineTraceRaysIndirect2 of VK_KHR_ray_tracing_maintenance1),
// whose shader binding table regions (the executes' hit and miss records) are device memory too.
#include "framework/compare/expectations.h"
#include "framework/core/case.h"
#include "framework/core/session.h"
#include "framework/ser/row_pipelines.h"
#include "framework/vk/device_info.h"

namespace ser {
namespace {

struct Shape {
  const char* name;
  Launch launch;  // max_launch: depth from the device
  bool hitObjectHint;
  bool max = false;
};
// indirect_xyz: through vkCmdTraceRaysIndirectKHR (the launch size on the device), a 3D launch; indirect2_xyz:
// through vkCmdTraceRaysIndirect2KHR (the size and the SBT regions on the device).
constexpr Shape kShapes[] = {
    {"wide_x", {15210, 23, 1}, false},
    {"tall_y", {44, 15181, 1}, true},
    {"deep_z", {44, 1, 17233}, true},
    {"xyz", {256, 256, 0}, true, true},
    {"indirect_xyz", {96, 40, 3, TraceCommand::Indirect}, true},
    {"indirect2_xyz", {96, 40, 3, TraceCommand::Indirect2}, true},
};

FeatureSet shapeFeatures(Dialect d, const Shape& shape) {
  FeatureSet f{Feature::RayTracingPipeline, dialectFeature(d)};
  if (shape.launch.command == TraceCommand::Indirect) f.add(Feature::TraceRaysIndirect);
  if (shape.launch.command == TraceCommand::Indirect2) f.add(Feature::TraceRaysIndirect2);
  return f;
}

Launch maxLaunch(const DeviceInfo& info) {
  const RayTracingLimits& rt = *info.rayTracing;
  const uint64_t depth = std::min<uint64_t>(rt.maxRayDispatchInvocationCount / (256 * 256), rt.maxLaunchSize[2]);
  return {256, 256, static_cast<uint32_t>(depth)};
}

std::optional<std::string> launchFits(const Shape& shape, const DeviceInfo& info) {
  if (!info.rayTracing) return std::nullopt;  // the feature check reports it
  const RayTracingLimits& rt = *info.rayTracing;
  const Launch l = shape.max ? maxLaunch(info) : shape.launch;
  if (l.depth == 0) return "maxRayDispatchInvocationCount " + std::to_string(rt.maxRayDispatchInvocationCount) +
                           " is below one 256x256 layer";
  const uint64_t total = uint64_t(l.width) * l.height * l.depth;
  if (total > rt.maxRayDispatchInvocationCount)
    return "a " + std::to_string(total) + "-invocation launch exceeds maxRayDispatchInvocationCount " +
           std::to_string(rt.maxRayDispatchInvocationCount);
  const uint32_t dims[3] = {l.width, l.height, l.depth};
  for (int i = 0; i < 3; ++i)
    if (dims[i] > rt.maxLaunchSize[i])
      return "launch dimension " + std::to_string(i) + " (" + std::to_string(dims[i]) +
             ") exceeds maxComputeWorkGroupCount * maxComputeWorkGroupSize (" + std::to_string(rt.maxLaunchSize[i]) + ")";
  return std::nullopt;
}

// The word invocation (x, y, z) leaves (shaders/ser_launch_shape.rgen).
uint32_t expectedWord(uint32_t x, uint32_t y, uint32_t z, uint32_t flat) {
  const uint32_t r = (x + 3 * y + 5 * z) % kRowRays;
  return (rowRayHits(r) ? kRowHit2Marker | r : kRowMiss2Marker) ^ pcgHash(flat);
}

Result checkShape(Session& s, Dialect d, const Shape& shape) {
  const FeatureSet f = shapeFeatures(d, shape);
  const Launch l = shape.max ? maxLaunch(s.info()) : shape.launch;
  const size_t rows = size_t(l.height) * l.depth;
  const size_t words = shape.max ? 2 * rows : size_t(l.width) * rows;
  const std::vector<uint32_t> w = runRowLaunch(s, f, launchShapePipeline(d, shape.hitObjectHint, shape.max),
                                               RowGeometry::OpaqueTriangles, {}, l, words);
  Expectations e(shape.max ? "row" : "invocation");
  const auto u = e.under(src("vk.launch"));
  for (uint32_t z = 0; z < l.depth; ++z)
    for (uint32_t y = 0; y < l.height; ++y) {
      const size_t row = size_t(y) + size_t(l.height) * z;
      uint32_t sum = 0;
      for (uint32_t x = 0; x < l.width; ++x) {
        const uint32_t flat = static_cast<uint32_t>(x + l.width * row);
        const uint32_t want = expectedWord(x, y, z, flat);
        if (shape.max) sum += want;
        else if (w[flat] != want) e.equalHex(flat, "word (x " + std::to_string(x) + ", y " + std::to_string(y) + ", z " +
                                                 std::to_string(z) + ")", want, w[flat]);
        else e.check();
      }
      if (shape.max) {
        e.equal(row, "invocations of the row (y " + std::to_string(y) + ", z " + std::to_string(z) + ")", l.width, w[2 * row + 1]);
        e.equalHex(row, "sum of the row's words", sum, w[2 * row]);
      }
    }
  Result r = e.result();
  r.message = std::to_string(l.width) + "x" + std::to_string(l.height) + "x" + std::to_string(l.depth) + " launch: " + r.message;
  return r;
}

std::vector<Case> launchShapeFamily() {
  std::vector<Case> cases;
  for (Dialect d : {Dialect::Ext, Dialect::Nv})
    for (const Shape& shape : kShapes) {
      CaseParams p{.dialect = d, .family = "launch_shape", .check = shape.name};
      if (shape.max) p.maxLaunch = true;
      else p.launch = shape.launch.width * shape.launch.height * shape.launch.depth;
      cases.push_back({p, shapeFeatures(d, shape),
                       [&shape](const DeviceInfo& info) { return launchFits(shape, info); },
                       [d, &shape] { return launchShapePipeline(d, shape.hitObjectHint, shape.max).shaders(); },
                       [d, &shape](Session& s) { return checkShape(s, d, shape); }});
    }
  return cases;
}

}  // namespace
SER_FAMILY(launchShapeFamily);
}  // namespace ser
