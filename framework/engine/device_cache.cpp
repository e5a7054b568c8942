#include "framework/engine/device_cache.h"

#include "framework/engine/scene_digest.h"
#include "framework/vk/accel.h"
#include "framework/vk/descriptors.h"
#include "framework/vk/rt_pipeline.h"

namespace ser {

DeviceCache::DeviceCache() = default;
DeviceCache::~DeviceCache() = default;

const BuiltProgram& DeviceCache::program(Device& device, const RayDispatch& d) {
  const std::string key = d.program.key() + "|bindings " + bindingShape(d);
  auto it = programs_.find(key);
  if (it == programs_.end()) {
    it = programs_.emplace(key, buildProgram(device, d)).first;
    counts_.programs += 1;
  }
  return it->second;
}

const SceneAccel& DeviceCache::accel(Device& device, const Scene& scene) {
  const uint64_t key = accelDigest(scene);
  auto it = accels_.find(key);
  if (it == accels_.end()) {
    it = accels_.emplace(key, std::make_unique<SceneAccel>(device, scene)).first;
    counts_.accels += 1;
  }
  return *it->second;
}

const DispatchOutputs& DeviceCache::outputs(const std::string& key, const std::function<DispatchOutputs()>& run) {
  auto it = outputs_.find(key);
  if (it != outputs_.end()) {
    counts_.reused += 1;
    return it->second;
  }
  DispatchOutputs made = run();  // a dispatch that throws stores nothing
  counts_.dispatches += 1;
  return outputs_.emplace(key, std::move(made)).first->second;
}

void DeviceCache::clear() {
  outputs_.clear();
  programs_.clear();
  accels_.clear();
}

}  // namespace ser
