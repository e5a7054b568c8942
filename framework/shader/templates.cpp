#include "framework/shader/templates.h"

#include <set>

namespace ser {

std::string_view shaderFile(std::string_view name) {
  const auto& files = embeddedShaders();
  auto it = files.find(name);
  if (it == files.end()) throw TemplateError("no shader template named '" + std::string(name) + "' in shaders/");
  return it->second;
}

std::string instantiate(std::string_view text, const Substitutions& subs, std::string_view where) {
  std::string out;
  std::set<std::string> used;
  size_t line = 1, pos = 0;
  while (pos < text.size()) {
    const size_t open = text.find("${", pos);
    const std::string_view chunk = text.substr(pos, open == std::string_view::npos ? std::string_view::npos : open - pos);
    for (char c : chunk) line += c == '\n';
    out += chunk;
    if (open == std::string_view::npos) break;
    const size_t close = text.find('}', open);
    if (close == std::string_view::npos)
      throw TemplateError(std::string(where) + ":" + std::to_string(line) + ": unterminated '${'");
    const std::string name(text.substr(open + 2, close - open - 2));
    auto it = subs.find(name);
    if (it == subs.end())
      throw TemplateError(std::string(where) + ":" + std::to_string(line) + ": no value for ${" + name + "}");
    out += it->second;
    used.insert(name);
    pos = close + 1;
  }
  for (const auto& [name, value] : subs)
    if (!used.count(name))
      throw TemplateError(std::string(where) + ": value given for ${" + name + "}, which it does not use");
  return out;
}

namespace {

// Replaces each line `#include "file"` by that file of shaders/ (recursively, each file once), so that
// substitution points inside included files are filled like the rest.
void expandIncludes(std::string_view name, std::set<std::string>& seen, std::string& out) {
  if (!seen.insert(std::string(name)).second) return;
  const std::string_view text = shaderFile(name);
  size_t pos = 0;
  while (pos < text.size()) {
    size_t end = text.find('\n', pos);
    if (end == std::string_view::npos) end = text.size();
    const std::string_view line = text.substr(pos, end - pos);
    constexpr std::string_view kInclude = "#include \"";
    if (line.substr(0, kInclude.size()) == kInclude && line.back() == '"') {
      expandIncludes(line.substr(kInclude.size(), line.size() - kInclude.size() - 1), seen, out);
    } else {
      out.append(line);
      out += '\n';
    }
    pos = end + 1;
  }
}

}  // namespace

std::string instantiateFile(std::string_view name, const Substitutions& subs) {
  std::set<std::string> seen;
  std::string text;
  expandIncludes(name, seen, text);
  return instantiate(text, subs, name);
}

}  // namespace ser
