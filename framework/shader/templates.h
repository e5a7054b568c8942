// GLSL templates: the files of shaders/, compiled into the binary (shaders/embed.cmake), with named
// substitution points written ${NAME}. Instantiation is strict, so a typo is an error, not a silent shader.
#pragma once

#include <map>
#include <stdexcept>
#include <string>
#include <string_view>

namespace ser {

// Every file of shaders/, by file name.
const std::map<std::string_view, std::string_view>& embeddedShaders();

struct TemplateError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

using Substitutions = std::map<std::string, std::string>;

// The text of shaders/<name>; throws TemplateError naming the file when there is none.
std::string_view shaderFile(std::string_view name);

// Replaces every ${NAME} of `text` by subs[NAME]. Throws TemplateError when a point has no value or a
// value has no point (both are bugs in a case description). `where` names the template in messages.
std::string instantiate(std::string_view text, const Substitutions& subs, std::string_view where);

// shaderFile with its #include "file" lines expanded (each file once), then instantiate.
std::string instantiateFile(std::string_view name, const Substitutions& subs = {});

}  // namespace ser
