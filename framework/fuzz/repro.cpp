#include "framework/fuzz/repro.h"

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <stdexcept>

#include "framework/fuzz/program_text.h"
#include "framework/shader/templates.h"

namespace ser::fuzz {

namespace {

// To a temporary name first, renamed once complete (a full disk leaves no truncated reproduction).
void writeFile(const std::string& path, const std::string& text) {
  const std::string tmp = path + ".partial";
  {
    std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
    out << text;
    out.close();
    if (out.fail()) {
      const std::string why = std::strerror(errno);
      std::error_code ec;
      std::filesystem::remove(tmp, ec);
      throw std::runtime_error("cannot write " + path + ": " + why);
    }
  }
  std::error_code ec;
  std::filesystem::rename(tmp, path, ec);
  if (ec) throw std::runtime_error("cannot write " + path + ": " + ec.message());
}

}  // namespace

std::string standaloneGlsl(const Program& p, Dialect d) {
  return instantiateFile("fuzz.rgen", {{"DIALECT", d == Dialect::Ext ? "EXT" : "NV"},
                                       {"SEED", std::to_string(p.seed) + " (minimised)"},
                                       {"RAYS", std::to_string(std::max(p.raysPerLane, 1u))},
                                       {"WORDS", std::to_string(p.wordsPerLane)},
                                       {"BODY", emitBody(p, d)}});
}

std::string replayCommand(const std::string& programFile, Dialect d) {
  return "runner/run --fuzz-replay " + programFile + " --filter 'ser." + dialectName(d) + ".fuzz_replay.*'";
}

std::vector<std::string> writeReproduction(const std::string& dir, const Program& minimised, const Program& original,
                                           Dialect d, const Result& minimisedVerdict, const std::string& howMinimised) {
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec) throw std::runtime_error("cannot create " + dir + ": " + ec.message());
  const std::string stem = (std::filesystem::path(dir) / (std::string(dialectName(d)) + ".seed_" + std::to_string(original.seed))).string();
  const std::string program = stem + ".program";
  std::string expected = "Generated program, seed " + std::to_string(original.seed) + ", dialect " + dialectName(d) + ", " +
                         howMinimised + ".\n" + "Verdict of the minimised program: " + std::string(statusName(minimisedVerdict.status)) +
                         "\n" + minimisedVerdict.message + "\n\nReplay: " + replayCommand(program, d) +
                         "\n(the original: runner/run --fuzz " + std::to_string(original.seed) + " --filter 'ser." + dialectName(d) +
                         ".fuzz*')\nLanes: gl_LaunchIDEXT.x 0..31, one dispatch of 32x1x1; lane L reads its rays at rays[L * RAYS ..] and " +
                         "writes its words at outWords[L * WORDS ..]; words are numbered within the lane.\n";
  const std::vector<std::string> paths = {stem + ".rgen", program, stem + ".original.program", stem + ".expected.txt"};
  writeFile(paths[0], standaloneGlsl(minimised, d));
  writeFile(paths[1], writeProgram(minimised));
  writeFile(paths[2], writeProgram(original));
  writeFile(paths[3], expected);
  return paths;
}

}  // namespace ser::fuzz
