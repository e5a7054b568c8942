// What a session keeps for its current device, by what it was made from: built programs (by program and
// binding shape), acceleration structures (by scene digest) and dispatch outputs (by dispatch key). Dropped
// whole when the session changes devices.
#pragma once

#include <cstdint>
#include <functional>
#include <map>
#include <memory>
#include <string>

#include "framework/engine/ray_dispatch.h"

namespace ser {

class Device;
class SceneAccel;

class DeviceCache {
 public:
  DeviceCache();
  ~DeviceCache();
  const BuiltProgram& program(Device& device, const RayDispatch& d);
  const SceneAccel& accel(Device& device, const Scene& scene);
  // The outputs stored under `key`, made by `run` the first time.
  const DispatchOutputs& outputs(const std::string& key, const std::function<DispatchOutputs()>& run);
  void clear();

  struct Counts {
    size_t programs = 0, accels = 0, dispatches = 0, reused = 0;
  };
  const Counts& counts() const { return counts_; }

 private:
  // Declared in the order they may refer to each other: outputs refer to nothing, programs to nothing.
  std::map<std::string, BuiltProgram> programs_;
  std::map<uint64_t, std::unique_ptr<SceneAccel>> accels_;
  std::map<std::string, DispatchOutputs> outputs_;
  Counts counts_;
};

}  // namespace ser
