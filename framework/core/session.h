// What cases run against: the chosen physical device, the current logical device (recreated only when
// the next case needs a different feature set; cases run sorted, so families share one), and a cache
// for objects that cases of one batch share (pipelines, scenes, results of one dispatch).
#pragma once

#include <functional>
#include <map>
#include <memory>
#include <set>
#include <string>
#include <vector>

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
    if (it == shared_.end()) {
      making_.push_back(key);
      struct Pop {
        std::vector<std::string>& v;
        ~Pop() { v.pop_back(); }
      } pop{making_};
      it = shared_.emplace(key, std::shared_ptr<void>(make())).first;
    }
    noteUse(key);
    return *static_cast<T*>(it->second.get());
  }

  // Which shader modules a case depends on (mutation testing runs a mutant only against the cases whose
  // modules it changes): those compiled while it ran, and those of every shared object it used, also one
  // an earlier case made. The compile hook reports each module here (noteModule); takeUsedModules returns
  // the set gathered since the last call and starts a new one.
  void noteModule(const std::string& name);
  std::set<std::string> takeUsedModules();

 private:
  void noteUse(const std::string& key);

  const DeviceInfo& info_;
  std::unique_ptr<Device> device_;
  std::map<std::string, std::shared_ptr<void>> shared_;  // declared after device_: destroyed before it
  std::vector<std::string> making_;                     // the keys whose make() is running, outermost first
  std::map<std::string, std::set<std::string>> keyModules_;  // modules each shared object was made from
  std::set<std::string> used_;
};

// Runs one case: support check first, then the case; exceptions and validation errors become statuses.
Result runCase(Session& session, const Case& c);

}  // namespace ser
