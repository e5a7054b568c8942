#include "framework/fuzz/program_text.h"

#include <bit>
#include <charconv>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <vector>

#include "shaders/fuzz.h"

namespace ser::fuzz {

namespace {

constexpr std::string_view kMagic = "ser-fuzz-program 1";

std::string u(uint64_t v) { return std::to_string(v); }
std::string f(float v) { return u(std::bit_cast<uint32_t>(v)); }

void writeBlock(std::ostringstream& out, const std::vector<Stmt>& body, int depth) {
  for (const Stmt& s : body) {
    out << std::string(2 * depth, ' ') << "stmt op=" << u(uint32_t(s.op)) << " object=" << s.object << " payload=" << s.payload
        << " getter=" << u(uint32_t(s.getter)) << " reorder=" << u(uint32_t(s.reorder)) << " hint=" << u(uint32_t(s.hint))
        << " hint_value=" << s.hintValue << " bits=" << s.bits << " value=" << s.value << " literal=" << s.literal
        << " flags=" << s.args.flags << " cull=" << s.args.cullMask << " offset=" << s.args.sbtOffset
        << " stride=" << s.args.sbtStride << " miss=" << s.args.missIndex << " ray=" << s.ray << " word=" << s.word
        << " cond=" << u(uint32_t(s.cond)) << " cond_a=" << s.condA << " cond_b=" << s.condB << " count=" << s.count
        << " divergent=" << (s.divergentCount ? 1 : 0) << " body_rays=" << s.bodyRays << " body_words=" << s.bodyWords
        << "\n";
    if (!s.body.empty() || !s.orElse.empty()) {
      out << std::string(2 * depth, ' ') << "{\n";
      writeBlock(out, s.body, depth + 1);
      out << std::string(2 * depth, ' ') << "}\n";
      if (!s.orElse.empty()) {
        out << std::string(2 * depth, ' ') << "else {\n";
        writeBlock(out, s.orElse, depth + 1);
        out << std::string(2 * depth, ' ') << "}\n";
      }
    }
  }
}

struct Reader {
  std::vector<std::string> lines;
  size_t at = 0;

  [[noreturn]] void fail(const std::string& why) const {
    throw ProgramTextError("fuzz program text, line " + std::to_string(at + 1) + ": " + why);
  }
  static std::string trim(const std::string& s) {
    const size_t a = s.find_first_not_of(' '), b = s.find_last_not_of(' ');
    return a == std::string::npos ? std::string() : s.substr(a, b - a + 1);
  }
  std::string line() const { return at < lines.size() ? trim(lines[at]) : std::string(); }
  uint64_t number(std::string_view text, uint64_t max) const {
    uint64_t v = 0;
    const auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), v);
    if (ec != std::errc() || end != text.data() + text.size() || v > max) fail("'" + std::string(text) + "' is not a number up to " + u(max));
    return v;
  }
  // "key=value ..." after a leading word.
  std::map<std::string, uint64_t> fields(const std::string& l, std::string_view word) const {
    std::istringstream in(l);
    std::string w;
    in >> w;
    if (w != word) fail("expected '" + std::string(word) + "'");
    std::map<std::string, uint64_t> out;
    while (in >> w) {
      const size_t eq = w.find('=');
      if (eq == std::string::npos) fail("'" + w + "' is not key=value");
      out[w.substr(0, eq)] = number(std::string_view(w).substr(eq + 1), UINT64_MAX);
    }
    return out;
  }
  uint32_t get(const std::map<std::string, uint64_t>& m, const char* key, uint32_t max = UINT32_MAX) const {
    auto it = m.find(key);
    if (it == m.end()) fail(std::string("missing ") + key);
    if (it->second > max) fail(std::string(key) + " " + u(it->second) + " is beyond " + u(max));
    return static_cast<uint32_t>(it->second);
  }

  std::vector<Stmt> block(int depth) {
    std::vector<Stmt> out;
    while (at < lines.size()) {
      const std::string l = line();
      if (l == "}") {
        if (depth == 0) fail("'}' without a block");
        return out;
      }
      if (l.rfind("stmt ", 0) != 0) {
        if (depth == 0) return out;
        fail("expected a statement or '}'");
      }
      const auto m = fields(l, "stmt");
      Stmt s;
      s.op = static_cast<Op>(get(m, "op", uint32_t(Op::RecordFromQuery)));
      s.object = get(m, "object", 2);
      s.payload = get(m, "payload", 2);
      s.getter = static_cast<Getter>(get(m, "getter", kGetterCount - 1));
      s.reorder = static_cast<ReorderForm>(get(m, "reorder", uint32_t(ReorderForm::Hinted)));
      s.hint = static_cast<HintExpr>(get(m, "hint", uint32_t(HintExpr::LaneHash)));
      s.hintValue = get(m, "hint_value");
      s.bits = get(m, "bits", 32);
      s.value = get(m, "value");
      s.literal = get(m, "literal", 31);
      s.args.flags = get(m, "flags");
      s.args.cullMask = get(m, "cull");
      s.args.sbtOffset = get(m, "offset");
      s.args.sbtStride = get(m, "stride");
      s.args.missIndex = get(m, "miss");
      s.ray = get(m, "ray");
      s.word = get(m, "word");
      s.cond = static_cast<Cond>(get(m, "cond", uint32_t(Cond::LoopParity)));
      s.condA = get(m, "cond_a");
      s.condB = get(m, "cond_b");
      s.count = get(m, "count", 64);
      s.divergentCount = get(m, "divergent", 1) != 0;
      s.bodyRays = get(m, "body_rays");
      s.bodyWords = get(m, "body_words");
      ++at;
      if (line() == "{") {
        if (s.op != Op::If && s.op != Op::Loop) fail("only an if or a loop has a block");
        ++at;
        s.body = block(depth + 1);
        if (line() != "}") fail("expected '}'");
        ++at;
        if (line() == "else {") {
          if (s.op != Op::If) fail("only an if has an else");
          ++at;
          s.orElse = block(depth + 1);
          if (line() != "}") fail("expected '}'");
          ++at;
        }
      }
      out.push_back(std::move(s));
    }
    if (depth > 0) fail("a block is not closed");
    return out;
  }
};

}  // namespace

std::string writeProgram(const Program& p) {
  std::ostringstream out;
  out << kMagic << "\n";
  out << "program seed=" << p.seed << " objects=" << p.objects << " rays_per_lane=" << p.raysPerLane
      << " words_per_lane=" << p.wordsPerLane << " skips=" << (p.skipsPrimitives ? 1 : 0) << " p0=" << p.payloadInit[0][0]
      << " p1=" << p.payloadInit[1][0] << " pt0=" << p.traceInit[0] << " pt1=" << p.traceInit[1] << "\n";
  out << "control";
  for (uint32_t c : p.control) out << " " << c;
  out << "\n";
  writeBlock(out, p.body, 0);
  for (size_t i = 0; i < p.rays.size(); ++i) {
    const Ray& r = p.rays[i];
    out << "ray " << i << " " << f(r.origin.x) << " " << f(r.origin.y) << " " << f(r.origin.z) << " " << f(r.tMin) << " "
        << f(r.direction.x) << " " << f(r.direction.y) << " " << f(r.direction.z) << " " << f(r.tMax) << " " << r.flags << " "
        << r.cullMask << " " << r.sbtOffset << " " << r.sbtStride << " " << r.missIndex << "\n";
  }
  for (size_t i = 0; i < p.hits.size(); ++i) {
    const FuzzHitInput& h = p.hits[i];
    if (!h.valid) continue;
    out << "hit " << i << " " << uint32_t(h.instanceId) << " " << uint32_t(h.primitiveId) << " " << uint32_t(h.geometryIndex) << " "
        << h.hitKind << " " << f(h.t) << " " << f(h.attributes.x) << " " << f(h.attributes.y) << " " << f(h.attributes.z) << " "
        << h.sbtRecordIndex << "\n";
  }
  return out.str();
}

Program readProgram(std::string_view text) {
  Reader rd;
  std::istringstream in{std::string(text)};
  for (std::string l; std::getline(in, l);) rd.lines.push_back(l);
  if (rd.line() != kMagic) rd.fail("not a fuzz program (the first line is not '" + std::string(kMagic) + "')");
  ++rd.at;
  Program p;
  {
    const auto m = rd.fields(rd.line(), "program");
    if (!m.count("seed")) rd.fail("missing seed");
    p.seed = m.at("seed");  // any 64-bit value
    p.objects = rd.get(m, "objects", 3);
    if (p.objects == 0) rd.fail("objects is 0");
    p.raysPerLane = rd.get(m, "rays_per_lane", 1u << 16);
    p.wordsPerLane = rd.get(m, "words_per_lane", 1u << 16);
    p.skipsPrimitives = rd.get(m, "skips", 1) != 0;
    const uint32_t p0 = rd.get(m, "p0"), p1 = rd.get(m, "p1");
    for (uint32_t k = 0; k < kFuzzPayloadWords; ++k) {
      p.payloadInit[0][k] = p0 + k * 0x01000193u;
      p.payloadInit[1][k] = p1 + k * 0x01000193u;
    }
    p.traceInit = {rd.get(m, "pt0"), rd.get(m, "pt1")};
    ++rd.at;
  }
  {
    std::istringstream c(rd.line());
    std::string w;
    c >> w;
    if (w != "control") rd.fail("expected 'control'");
    while (c >> w) p.control.push_back(static_cast<uint32_t>(rd.number(w, UINT32_MAX)));
    if (p.control.size() != 4) rd.fail("4 control words expected");
    ++rd.at;
  }
  p.body = rd.block(0);
  const size_t rays = size_t(kFuzzLanes) * std::max(p.raysPerLane, 1u);
  p.rays.resize(rays);
  for (size_t i = 0; i < rays; ++i, ++rd.at) {
    std::istringstream r(rd.line());
    std::string w;
    r >> w;
    if (w != "ray") rd.fail("expected ray " + std::to_string(i));
    std::vector<uint32_t> v;
    while (r >> w) v.push_back(static_cast<uint32_t>(rd.number(w, UINT32_MAX)));
    if (v.size() != 14 || v[0] != i) rd.fail("ray " + std::to_string(i) + ": its index and 13 values expected");
    Ray& ray = p.rays[i];
    const auto fl = [&](size_t k) { return std::bit_cast<float>(v[k]); };
    ray.origin = {fl(1), fl(2), fl(3)};
    ray.tMin = fl(4);
    ray.direction = {fl(5), fl(6), fl(7)};
    ray.tMax = fl(8);
    ray.flags = v[9];
    ray.cullMask = v[10];
    ray.sbtOffset = v[11];
    ray.sbtStride = v[12];
    ray.missIndex = v[13];
  }
  p.hits.assign(rays, FuzzHitInput{});
  for (; rd.at < rd.lines.size() && rd.line().rfind("hit ", 0) == 0; ++rd.at) {
    std::istringstream r(rd.line());
    std::string w;
    r >> w;
    std::vector<uint32_t> v;
    while (r >> w) v.push_back(static_cast<uint32_t>(rd.number(w, UINT32_MAX)));
    if (v.size() != 10 || v[0] >= rays) rd.fail("a hit: a ray index below " + std::to_string(rays) + " and 9 values expected");
    FuzzHitInput& h = p.hits[v[0]];
    const auto fl = [&](size_t k) { return std::bit_cast<float>(v[k]); };
    h.instanceId = static_cast<int32_t>(v[1]);
    h.primitiveId = static_cast<int32_t>(v[2]);
    h.geometryIndex = static_cast<int32_t>(v[3]);
    h.hitKind = v[4];
    h.t = fl(5);
    h.attributes = {fl(6), fl(7), fl(8)};
    h.sbtRecordIndex = v[9];
    h.valid = 1;
  }
  if (rd.at < rd.lines.size() && !rd.line().empty()) rd.fail("unexpected text after the rays");
  return p;
}

Program readProgramFile(const std::string& path) {
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec)) throw ProgramTextError(path + " is a directory");
  std::ifstream in(path, std::ios::binary);
  if (!in) throw ProgramTextError("cannot read " + path);
  std::ostringstream text;
  text << in.rdbuf();
  try {
    return readProgram(text.str());
  } catch (const ProgramTextError& e) {
    throw ProgramTextError(path + ": " + e.what());
  }
}

std::optional<std::string> programFileError(const std::string& path) {
  try {
    readProgramFile(path);
    return std::nullopt;
  } catch (const std::exception& e) {
    return std::string(e.what());
  }
}

}  // namespace ser::fuzz
