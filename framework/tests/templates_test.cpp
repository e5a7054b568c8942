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
  // ser_probe.rgen's ${CONSTRUCT} point lives in the included ser_probe.glsl.
  const std::string text = instantiateFile("ser_probe.rgen", {{"DIALECT", "NV"}, {"CONSTRUCT", "/*made*/"},
                                                              {"REORDER", ""}, {"EXECUTE", ""},
                                                              {"EXEC_PAYLOAD", "ProbePayload"}, {"EXEC_LOCATION", "2"},
                                                              {"PROBE_EXTENSIONS", ""}, {"PROBE_HITS", "1"},
                                                              {"PROBE_MISSES", "1"}, {"PROBE_KEY", "nv.test"},
                                                              {"PROBE_IN_RAYGEN", "1"}});
  EXPECT_NE(text.find("/*made*/"), std::string::npos);
  EXPECT_EQ(text.find("#include \"ser_probe.glsl\""), std::string::npos);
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
