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

TEST(Templates, IncludesAreExpandedBeforeSubstitution) {
  // ser_probe.rgen's ${CONSTRUCT} point lives in the included ser_probe.glsl, its records in the header
  // ser_probe.glsl includes (ser_probe.h, shared with C++).
  const std::string text = instantiateFile("ser_probe.rgen", {{"DIALECT", "NV"}, {"CONSTRUCT", "made"},
                                                              {"REORDER", "none"}, {"OTHER_PAYLOAD", "0"},
                                                              {"PROBE_HITS", "1"}, {"PROBE_MISSES", "1"},
                                                              {"PROBE_KEY", "nv.test"}, {"PROBE_IN_RAYGEN", "1"}});
  EXPECT_NE(text.find("#define CONSTRUCT_made"), std::string::npos);
  EXPECT_EQ(text.find("#include \"ser_probe.glsl\""), std::string::npos);
  EXPECT_EQ(text.find("#include \"ser_probe.h\""), std::string::npos);
  EXPECT_NE(text.find("struct HitObjectRecord"), std::string::npos);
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
