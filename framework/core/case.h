// A case is a value: a stable dotted name, the device features it needs (checked before anything is
// allocated: missing ones make it NotSupported, never Fail), and the function that runs and judges it.
// Families are functions returning cases; the GoogleTest adapter (runner/) is a thin layer on top.
#pragma once

#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "framework/core/status.h"
#include "framework/vk/features.h"

namespace ser {

class Session;
struct DeviceInfo;

struct Case {
  std::string name;      // dotted lower_snake, derived from the parameters: ser.ext.getters.hit_kind.raygen.quad
  FeatureSet features;   // what the device must support
  // Further support conditions (limits, properties); returns the NotSupported reason, or nothing.
  std::function<std::optional<std::string>(const DeviceInfo&)> supported;
  std::function<Result(Session&)> run;
};

using Family = std::vector<Case> (*)();

// Families register themselves from their own file: SER_FAMILY(myFamily);
bool registerFamily(const char* name, Family family);
// Every case of every family, sorted by name (stable across runs and builds). Throws on a duplicate name.
const std::vector<Case>& allCases();

}  // namespace ser

#define SER_FAMILY(fn) [[maybe_unused]] static const bool ser_family_registered_##fn = ::ser::registerFamily(#fn, fn)
