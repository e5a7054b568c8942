// The dispatch engine (framework/engine/): a description runs once per device however many cases ask for
// it, anything that changes the outputs changes the key, and a case reading cached outputs still names the
// modules they came from (mutation testing relies on it).
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "framework/core/session.h"
#include "framework/engine/ray_dispatch.h"
#include "framework/engine/scene_digest.h"
#include "framework/vk/instance.h"

namespace ser {
namespace {

Scene triangleScene() {
  Scene s;
  s.name = "one_triangle";
  s.blases.push_back({{Geometry{Triangles{{{0, 0, 2}, {1, 0, 2}, {0, 1, 2}}, {0, 1, 2}}, true}}});
  s.instances.push_back(Instance{});
  s.hitGroups.push_back({});
  s.missCount = 2;
  for (float x : {0.25f, -1.0f}) {
    Ray r;
    r.origin = {x, 0.25f, 0};
    r.tMax = 100;
    s.rays.push_back(r);
  }
  return s;
}

// shaders/smoke.*: bindings 0 TLAS, 1 rays, 2 six words per ray.
RayDispatch smokeDispatch(const Scene& scene) {
  RayDispatch d;
  d.features = {Feature::RayTracingPipeline};
  d.program.raygen = {VK_SHADER_STAGE_RAYGEN_BIT_KHR, "smoke.rgen", {}};
  d.program.miss = {{VK_SHADER_STAGE_MISS_BIT_KHR, "smoke.rmiss", {{"MISS_ID", "0"}}},
                    {VK_SHADER_STAGE_MISS_BIT_KHR, "smoke.rmiss", {{"MISS_ID", "1"}}}};
  d.program.hitGroups = {HitGroupShaders{ShaderModule{VK_SHADER_STAGE_CLOSEST_HIT_BIT_KHR, "smoke.rchit", {}}}};
  d.scene = &scene;
  d.buffers = {BufferSpec::input(1, scene.rays), BufferSpec::output(2, 24 * scene.rays.size(), 0xFF)};
  d.sbt = {{0}, {{1}, {2}}, {{3}}, {}};
  d.launch.width = static_cast<uint32_t>(scene.rays.size());
  return d;
}

class DispatchTest : public testing::Test {
 protected:
  static void SetUpTestSuite() { instance_ = new VulkanInstance(ValidationMode::Required); }
  static void TearDownTestSuite() { delete instance_; }
  void SetUp() override {
    session_ = std::make_unique<Session>(instance_->select(""));
    if (!session_->info().supported.has(Feature::RayTracingPipeline)) GTEST_SKIP() << "no ray tracing pipelines";
  }
  static VulkanInstance* instance_;
  std::unique_ptr<Session> session_;
};
VulkanInstance* DispatchTest::instance_ = nullptr;

TEST_F(DispatchTest, AnEqualDescriptionRunsOnce) {
  const Scene scene = triangleScene();
  const DispatchOutputs& first = dispatch(*session_, smokeDispatch(scene));
  const DispatchOutputs& second = dispatch(*session_, smokeDispatch(triangleScene()));  // equal, not the same object
  EXPECT_EQ(&first, &second);
  const auto& n = session_->cache().counts();
  EXPECT_EQ(n.dispatches, 1u);
  EXPECT_EQ(n.reused, 1u);
  const auto words = first.read<uint32_t>(2, 12);
  EXPECT_EQ(words[0], 1u);  // ray 0 hits
  EXPECT_EQ(words[6], 0u);  // ray 1 misses
}

TEST_F(DispatchTest, OtherInputsRunAgainOnTheSameProgramAndAccel) {
  Scene scene = triangleScene();
  const DispatchOutputs& a = dispatch(*session_, smokeDispatch(scene));
  scene.rays[1].origin.x = 0.5f;  // now a hit too
  const DispatchOutputs& b = dispatch(*session_, smokeDispatch(scene));
  EXPECT_NE(&a, &b);
  EXPECT_EQ(b.read<uint32_t>(2, 12)[6], 1u);
  const auto& n = session_->cache().counts();
  EXPECT_EQ(n.dispatches, 2u);
  EXPECT_EQ(n.programs, 1u);
  EXPECT_EQ(n.accels, 1u);
}

TEST_F(DispatchTest, CachedOutputsStillNameTheirModules) {
  const Scene scene = triangleScene();
  const RayDispatch d = smokeDispatch(scene);
  dispatch(*session_, d);
  session_->takeUsedModules();
  dispatch(*session_, d);  // cached: nothing compiles
  const std::set<std::string> used = session_->takeUsedModules();
  for (const ShaderModule& s : d.program.shaders()) EXPECT_TRUE(used.count(s.name())) << s.name();
  EXPECT_EQ(used.size(), 4u);  // smoke.rgen, two smoke.rmiss, smoke.rchit
}

TEST_F(DispatchTest, AFailedRunStoresNothing) {
  DeviceCache& cache = session_->cache();
  EXPECT_THROW(cache.outputs("k", []() -> DispatchOutputs { throw std::runtime_error("lost"); }), std::runtime_error);
  int runs = 0;
  cache.outputs("k", [&] { ++runs; return DispatchOutputs{}; });
  EXPECT_EQ(runs, 1);
}

TEST(DispatchKey, ChangesWithEverythingThatDecidesTheOutputs) {
  const Scene scene = triangleScene();
  const RayDispatch base = smokeDispatch(scene);
  const std::string k = base.key();
  EXPECT_EQ(k, smokeDispatch(triangleScene()).key());
  auto changed = [&](auto edit) {
    RayDispatch d = smokeDispatch(scene);
    edit(d);
    return d.key() != k;
  };
  EXPECT_TRUE(changed([](RayDispatch& d) { d.launch.width = 1; }));
  EXPECT_TRUE(changed([](RayDispatch& d) { d.sbt.miss[1].data = {1, 0, 0, 0}; }));
  EXPECT_TRUE(changed([](RayDispatch& d) { d.sbt.hit[0].group = 2; }));
  EXPECT_TRUE(changed([](RayDispatch& d) { d.buffers[1].fill = 0; }));
  EXPECT_TRUE(changed([](RayDispatch& d) { d.buffers[0].data[0] ^= 1; }));
  EXPECT_TRUE(changed([](RayDispatch& d) { d.program.recursionDepth = 2; }));
  EXPECT_TRUE(changed([](RayDispatch& d) { d.program.miss[1].subs["MISS_ID"] = "2"; }));
  // The same modules in other roles: another program.
  EXPECT_TRUE(changed([](RayDispatch& d) { std::swap(d.program.miss[0], d.program.miss[1]); }));
}

TEST(AccelDigest, BitwiseOverGeometryAndInstancesOnly) {
  const Scene a = triangleScene();
  Scene b = a;
  b.rays.clear();
  b.name = "another_name";
  EXPECT_EQ(accelDigest(a), accelDigest(b));  // rays and names build no acceleration structure
  b.instances[0].customIndex = 1;
  EXPECT_NE(accelDigest(a), accelDigest(b));
  Scene c = a;
  c.blases[0].geometries[0].opaque = false;
  EXPECT_NE(accelDigest(a), accelDigest(c));
  Scene nan = a;  // NaN compares unequal to itself as a float, equal to itself as bytes
  std::get<Triangles>(nan.blases[0].geometries[0].shape).vertices[0].x = std::numeric_limits<float>::quiet_NaN();
  EXPECT_EQ(accelDigest(nan), accelDigest(Scene(nan)));
  EXPECT_NE(accelDigest(nan), accelDigest(a));
}

TEST(DispatchOutputs, ReadsOnlyWhatWasReadBack) {
  DispatchOutputs out;
  out.set(2, std::vector<uint8_t>(8, 0));
  EXPECT_EQ(out.read<uint32_t>(2, 2).size(), 2u);
  EXPECT_THROW(out.read<uint32_t>(2, 3), std::logic_error);
  EXPECT_THROW(out.read<uint32_t>(1, 1), std::logic_error);
}

}  // namespace
}  // namespace ser
