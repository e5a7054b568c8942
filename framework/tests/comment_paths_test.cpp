// Every file a code comment names exists: a path under one of the project's folders
// ("framework/ser/probe.h", "shaders/ser_probe*.glsl", "framework/reference/"), or a bare shader file name
// ("capture.rgen"), looked up from the project root, the commenting file's folder, shaders/ and that
// folder's shaders/. A comment pointing at a file that was renamed or removed fails here, naming both.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <regex>
#include <set>
#include <sstream>
#include <string>
#include <vector>

namespace ser {
namespace {

namespace fs = std::filesystem;

const fs::path kRoot = SER_SOURCE_DIR;
const std::set<std::string> kFolders = {"shaders", "framework", "cases", "tools", "runner",
                                        "bench",   "layer",     "expected", "baselines"};
const std::set<std::string> kShaderExtensions = {".glsl", ".rgen", ".rchit", ".rmiss", ".rahit", ".rint", ".rcall"};
const std::set<std::string> kSourceExtensions = {".h", ".cpp", ".glsl", ".rgen", ".rchit", ".rmiss", ".rahit", ".rint",
                                                 ".rcall"};

// '*' matches any run of characters within one name.
bool wildcardMatch(const std::string& pattern, const std::string& name) {
  if (pattern.empty()) return name.empty();
  if (pattern[0] == '*')
    return wildcardMatch(pattern.substr(1), name) || (!name.empty() && wildcardMatch(pattern, name.substr(1)));
  return !name.empty() && pattern[0] == name[0] && wildcardMatch(pattern.substr(1), name.substr(1));
}

// Whether `path` (wildcards allowed in its last name; a trailing '/' for a folder) names something under `base`.
bool existsUnder(const fs::path& base, const std::string& path) {
  const bool folder = path.back() == '/';
  const fs::path p = base / (folder ? path.substr(0, path.size() - 1) : path);
  if (p.filename().string().find('*') == std::string::npos) return folder ? fs::is_directory(p) : fs::exists(p);
  std::error_code ec;
  for (const auto& entry : fs::directory_iterator(p.parent_path(), ec))
    if (wildcardMatch(p.filename().string(), entry.path().filename().string())) return true;
  return false;
}

// The text of every // and /* */ comment of a C++ or GLSL source.
std::vector<std::string> comments(const std::string& text) {
  std::vector<std::string> out;
  static const std::regex comment(R"(//[^\n]*|/\*[\s\S]*?\*/)");
  for (auto it = std::sregex_iterator(text.begin(), text.end(), comment); it != std::sregex_iterator(); ++it)
    out.push_back(it->str());
  return out;
}

// The file names a comment mentions: tokens like a/b/c.ext, a/b/, or name.ext of a shader extension.
std::vector<std::string> mentionedFiles(const std::string& comment) {
  std::vector<std::string> out;
  static const std::regex token(R"((^|[^\w/.*-])([\w*-]+(/[\w*-]+)*(\.[\w*]+|/))(?![\w/*-]))");
  for (auto it = std::sregex_iterator(comment.begin(), comment.end(), token); it != std::sregex_iterator(); ++it) {
    const std::string t = (*it)[2];
    const size_t slash = t.find('/');
    if (slash != std::string::npos ? kFolders.count(t.substr(0, slash)) > 0
                                   : kShaderExtensions.count(fs::path(t).extension().string()) > 0)
      out.push_back(t);
  }
  return out;
}

// "FILE: NAME" for every mention under `folder` that names nothing.
std::vector<std::string> staleMentions(const std::string& folder) {
  std::vector<std::string> stale;
  for (const auto& entry : fs::recursive_directory_iterator(kRoot / folder)) {
    if (!entry.is_regular_file() || !kSourceExtensions.count(entry.path().extension().string())) continue;
    std::ifstream in(entry.path());
    std::ostringstream text;
    text << in.rdbuf();
    const fs::path dir = entry.path().parent_path();
    for (const std::string& c : comments(text.str()))
      for (const std::string& name : mentionedFiles(c))
        if (!existsUnder(kRoot, name) && !existsUnder(dir, name) && !existsUnder(kRoot / "shaders", name) &&
            !existsUnder(dir / "shaders", name))
          stale.push_back(fs::relative(entry.path(), kRoot).string() + ": " + name);
  }
  return stale;
}

TEST(CommentPaths, MentionsAreFoundAsTheyAreWritten) {
  EXPECT_EQ(mentionedFiles("// see framework/ser/probe.h and shaders/ser_probe*.glsl (capture.rgen)"),
            (std::vector<std::string>{"framework/ser/probe.h", "shaders/ser_probe*.glsl", "capture.rgen"}));
  // Not files: a test name without an extension, a C++ header outside the folders, a member access.
  EXPECT_TRUE(mentionedFiles("// the test expected/up_to_date; probe.h; r.origin; 0.5").empty());
  EXPECT_EQ(mentionedFiles("/* folder framework/reference/, smoke.rgen. */"),
            (std::vector<std::string>{"framework/reference/", "smoke.rgen"}));
  EXPECT_TRUE(existsUnder(kRoot, "shaders/ser_probe*.glsl"));
  EXPECT_FALSE(existsUnder(kRoot, "shaders/no_such_*.glsl"));
  EXPECT_FALSE(existsUnder(kRoot, "framework/ser/probe.h/"));
}

TEST(CommentPaths, EveryMentionedFileExists) {
  for (const char* folder : {"shaders", "framework", "cases", "tools", "runner", "bench", "layer"})
    for (const std::string& s : staleMentions(folder)) ADD_FAILURE() << "a comment names a missing file: " << s;
}

}  // namespace
}  // namespace ser
