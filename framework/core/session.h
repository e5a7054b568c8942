// What cases run against: the chosen physical device, the current logical device (recreated only when
// the next case needs a different feature set; cases run sorted, so families share one), and a cache
// for objects that cases of one batch share (pipelines, scenes, results of one dispatch).
#pragma once

#include <functional>
#include <map>
#include <memory>
#include <string>

#include "framework/core/case.h"
#include "framework/vk/device.h"
#include "framework/vk/device_info.h"

namespace ser {

class Session {
 public:
  explicit Session(const DeviceInfo& info) : info_(info) {}

  const DeviceInfo& info() const { return info_; }
  // The device with exactly `features` enabled. Invalidates the shared cache when it changes devices.
  Device& device(const FeatureSet& features);

  // The object stored under `key` for the current device, made by `make` on first use.
  template <typename T>
  T& shared(const std::string& key, const std::function<std::unique_ptr<T>()>& make) {
    auto it = shared_.find(key);
    if (it == shared_.end()) it = shared_.emplace(key, std::shared_ptr<void>(make())).first;
    return *static_cast<T*>(it->second.get());
  }

 private:
  const DeviceInfo& info_;
  std::unique_ptr<Device> device_;
  std::map<std::string, std::shared_ptr<void>> shared_;  // declared after device_: destroyed before it
};

// Runs one case: support check first, then the case; exceptions and validation errors become statuses.
Result runCase(Session& session, const Case& c);

}  // namespace ser
