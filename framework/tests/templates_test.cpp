#include <gtest/gtest.h>

#include "framework/shader/templates.h"

namespace ser {
namespace {

TEST(Templates, SubstitutesEveryPoint) {
  EXPECT_EQ(instantiate("a ${X} b ${Y} ${X}", {{"X", "1"}, {"Y", "two"}}, "t"), "a 1 b two 1");
}

TEST(Templates, MissingValueNamesFileAndLine) {
  try {
    instantiate("line1\nline2 ${NOPE}\n", {}, "shader.rgen");
    FAIL() << "no error";
  } catch (const TemplateError& e) {
    EXPECT_STREQ(e.what(), "shader.rgen:2: no value for ${NOPE}");
  }
}

TEST(Templates, UnusedValueIsAnError) {
  try {
    instantiate("nothing here", {{"EXTRA", "1"}}, "x.rmiss");
    FAIL() << "no error";
  } catch (const TemplateError& e) {
    EXPECT_STREQ(e.what(), "x.rmiss: value given for ${EXTRA}, which it does not use");
  }
}

TEST(Templates, UnterminatedPoint) {
  EXPECT_THROW(instantiate("a ${B", {}, "t"), TemplateError);
}

TEST(Templates, EmbeddedFilesAreThere) {
  EXPECT_NE(shaderFile("smoke.rgen").find("traceRayEXT"), std::string_view::npos);
  try {
    shaderFile("missing.rgen");
    FAIL() << "no error";
  } catch (const TemplateError& e) {
    EXPECT_STREQ(e.what(), "no shader template named 'missing.rgen' in shaders/");
  }
}

}  // namespace
}  // namespace ser
