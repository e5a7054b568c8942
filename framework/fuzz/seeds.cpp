#include "framework/fuzz/seeds.h"

#include <charconv>
#include <cstdlib>

namespace ser::fuzz {

std::optional<SeedRange> parseSeedRange(std::string_view text) {
  const auto number = [](std::string_view t, uint64_t& v) {
    const auto [end, ec] = std::from_chars(t.data(), t.data() + t.size(), v);
    return !t.empty() && ec == std::errc() && end == t.data() + t.size();
  };
  SeedRange r{0, 1};
  const size_t colon = text.find(':');
  if (!number(text.substr(0, colon), r.first)) return std::nullopt;
  if (colon != std::string_view::npos && !number(text.substr(colon + 1), r.count)) return std::nullopt;
  if (r.count == 0) return std::nullopt;
  return r;
}

SeedRange seedRange(uint64_t ciSeeds) {
  const char* v = std::getenv("SER_FUZZ_SEEDS");
  return (v ? parseSeedRange(v) : std::nullopt).value_or(SeedRange{kCiFirstSeed, ciSeeds});
}

}  // namespace ser::fuzz
