#include "framework/core/tier.h"

#include <algorithm>
#include <array>
#include <string_view>
#include <vector>

namespace ser {
namespace {

std::vector<std::string_view> split(std::string_view name) {
  std::vector<std::string_view> parts;
  for (size_t start = 0;;) {
    const size_t dot = name.find('.', start);
    parts.push_back(name.substr(start, dot - start));
    if (dot == std::string_view::npos) return parts;
    start = dot + 1;
  }
}

template <size_t N>
bool oneOf(std::string_view s, const std::array<std::string_view, N>& set) {
  return std::find(set.begin(), set.end(), s) != set.end();
}

constexpr std::array<std::string_view, 6> kSmokeScenes = {"single_triangle", "multi_instance", "aabb_spheres",
                                                          "mixed_triangles_aabbs", "misses", "extreme_t_range"};

bool isExtremeScene(std::string_view scene) {
  return scene.starts_with("extreme_") || scene.starts_with("degenerate") || scene.starts_with("grazing") ||
         scene.starts_with("watertight");
}

// A scene's tier when every stage of it runs (scene.*), or when a hit object of it is used in `stage`.
Tier sceneTier(std::string_view scene, std::string_view stage = "raygen") {
  if (oneOf(scene, kSmokeScenes)) return stage == "raygen" ? Tier::Smoke : Tier::Default;
  if (isExtremeScene(scene)) return stage == "raygen" ? Tier::Default : Tier::Full;
  return Tier::Default;
}

Tier hintBitsTier(std::string_view bits) {
  constexpr std::array<std::string_view, 4> smoke = {"bits_0", "bits_1", "bits_16", "bits_32"};
  constexpr std::array<std::string_view, 8> more = {"bits_2", "bits_3", "bits_4", "bits_8",
                                                    "bits_15", "bits_17", "bits_24", "bits_31"};
  return oneOf(bits, smoke) ? Tier::Smoke : oneOf(bits, more) ? Tier::Default : Tier::Full;
}

}  // namespace

Tier tierOf(const std::string& caseName) {
  const std::vector<std::string_view> p = split(caseName);
  if (p[0] == "scene" && p.size() >= 2) return sceneTier(p[1]);
  if (p[0] != "ser" || p.size() < 4) return Tier::Smoke;  // core.*, and families too small to split
  // ser.<dialect>.<family>...
  const std::string_view family = p[2];
  if (family == "reorder") {
    if (p[3] == "hint" && p.size() >= 5) return hintBitsTier(p[4]);
    if (p[3] == "large_launch") return Tier::Default;
    // ser.<d>.reorder.hit_object.<form>[.<check>].<scene>: the hit object comes from raygen.
    if (p[3] == "hit_object" && p.size() >= 6) return p[5].starts_with("bits_") ? hintBitsTier(p[5]) : sceneTier(p.back());
    return Tier::Smoke;
  }
  // ser.<d>.<construct>.<check>.<stage>.<scene>
  if (p.size() >= 6) return sceneTier(p[5], p[4]);
  return Tier::Smoke;
}

std::optional<Tier> parseTier(const std::string& text) {
  if (text == "smoke") return Tier::Smoke;
  if (text == "default") return Tier::Default;
  if (text == "full") return Tier::Full;
  return std::nullopt;
}

const char* tierName(Tier tier) {
  switch (tier) {
    case Tier::Smoke: return "smoke";
    case Tier::Default: return "default";
    case Tier::Full: return "full";
  }
  return "?";
}

}  // namespace ser
