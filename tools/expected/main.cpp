// ser-expected: writes expected/<scene>.jsonl for every library scene from the reference model, or checks
// that the committed files are what the reference model computes now (the test expected/up_to_date).
//   ser-expected DIR           write every scene's file to DIR; remove DIR/*.jsonl of scenes that are gone
//   ser-expected --check DIR   compare DIR with a regeneration in memory; exit 1 on any difference
// runner/expected runs the first form on the checkout's expected/.
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include "framework/expected/expected_file.h"
#include "framework/scene/library.h"

namespace fs = std::filesystem;

namespace {

constexpr int kExitDiffers = 1;
constexpr int kExitUsage = 2;
constexpr int kExitError = 3;

int usage() {
  std::cerr << "usage: ser-expected DIR           write expected/<scene>.jsonl for every library scene\n"
               "       ser-expected --check DIR   exit 1 if DIR differs from what the reference model computes\n";
  return kExitUsage;
}

// File name -> text, for every scene of the library.
std::map<std::string, std::string> generate() {
  std::map<std::string, std::string> files;
  for (const ser::Scene& s : ser::sceneLibrary()) files[s.name + ".jsonl"] = ser::expectedText(s);
  return files;
}

// The *.jsonl files present in dir.
std::vector<std::string> present(const fs::path& dir) {
  std::vector<std::string> names;
  for (const fs::directory_entry& e : fs::directory_iterator(dir))
    if (e.is_regular_file() && e.path().extension() == ".jsonl") names.push_back(e.path().filename().string());
  return names;
}

bool readFile(const fs::path& path, std::string& text) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return false;
  std::ostringstream s;
  s << in.rdbuf();
  text = s.str();
  return true;
}

std::vector<std::string> splitLines(const std::string& text) {
  std::vector<std::string> lines;
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);) lines.push_back(line);
  return lines;
}

// The part of `line` around column `col`, at most about 100 characters, "..." marking what is cut.
std::string around(const std::string& line, size_t col) {
  constexpr size_t kBefore = 30, kWidth = 100;
  const size_t from = col > kBefore ? col - kBefore : 0;
  std::string s = (from > 0 ? "..." : "") + line.substr(from, kWidth);
  if (from + kWidth < line.size()) s += "...";
  return s;
}

// Prints where `committed` and `generated` first differ; they must differ.
void printFirstDifference(const std::string& name, const std::string& committed, const std::string& generated) {
  const std::vector<std::string> a = splitLines(committed), b = splitLines(generated);
  size_t n = 0;
  while (n < a.size() && n < b.size() && a[n] == b[n]) ++n;
  const std::string la = n < a.size() ? a[n] : std::string(), lb = n < b.size() ? b[n] : std::string();
  size_t col = 0;
  while (col < la.size() && col < lb.size() && la[col] == lb[col]) ++col;
  std::cout << name << ":" << n + 1 << ": differs (column " << col + 1 << ")\n"
            << "  committed: " << (n < a.size() ? around(la, col) : "(end of file)") << "\n"
            << "  generated: " << (n < b.size() ? around(lb, col) : "(end of file)") << "\n";
  if (n == a.size() && n == b.size()) std::cout << "  (the files differ only in line endings)\n";
}

int check(const fs::path& dir) {
  const auto files = generate();
  size_t differing = 0;
  std::vector<std::string> names = fs::is_directory(dir) ? present(dir) : std::vector<std::string>{};
  for (const auto& [name, text] : files) {
    std::string committed;
    if (!readFile(dir / name, committed)) {
      std::cout << name << ": missing\n";
      ++differing;
    } else if (committed != text) {
      printFirstDifference(name, committed, text);
      ++differing;
    }
  }
  for (const std::string& name : names)
    if (!files.count(name)) {
      std::cout << name << ": no library scene of that name (a stale file)\n";
      ++differing;
    }
  if (differing) {
    std::cout << "ser-expected: " << differing << " file(s) in " << dir.string()
              << " differ from what the reference model computes; run runner/expected and review the diff\n";
    return kExitDiffers;
  }
  std::cout << "ser-expected: " << files.size() << " files in " << dir.string() << " are up to date\n";
  return 0;
}

int write(const fs::path& dir) {
  const auto files = generate();
  fs::create_directories(dir);
  size_t changed = 0, removed = 0;
  for (const auto& [name, text] : files) {
    std::string old;
    if (readFile(dir / name, old) && old == text) continue;  // untouched files keep their time stamps
    const fs::path tmp = dir / (name + ".tmp");
    {
      std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
      out << text;
      if (!out.flush()) throw std::runtime_error("cannot write " + tmp.string());
    }
    fs::rename(tmp, dir / name);
    ++changed;
  }
  for (const std::string& name : present(dir))
    if (!files.count(name)) {
      fs::remove(dir / name);
      std::cout << "removed " << name << " (no library scene of that name)\n";
      ++removed;
    }
  std::cout << "ser-expected: " << files.size() << " files in " << dir.string() << ": " << changed << " written, "
            << removed << " removed\n";
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  const std::vector<std::string> args(argv + 1, argv + argc);
  try {
    if (args.size() == 1 && args[0] != "--check" && args[0].rfind("-", 0) != 0) return write(args[0]);
    if (args.size() == 2 && args[0] == "--check") return check(args[1]);
    return usage();
  } catch (const std::exception& e) {
    std::cerr << "ser-expected: error: " << e.what() << "\n";
    return kExitError;
  }
}
