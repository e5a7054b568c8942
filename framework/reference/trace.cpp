#include "framework/reference/trace.h"

#include <array>
#include <cmath>
#include <sstream>
#include <stdexcept>

#include "framework/reference/flags.h"
#include "framework/reference/instance_space.h"
#include "framework/reference/outcome.h"
#include "framework/reference/procedural.h"
#include "framework/reference/triangle.h"

namespace ser {
namespace {

enum class InRange { Yes, No, Maybe };

// Candidate determination: tMin < t < tMax for triangles (strict), tMin <= t <= tMax for generated
// (AABB) candidates; within the t error of either end a float implementation may decide either way.
InRange inRange(double t, double tError, const Ray& ray) {
  const double lo = ray.tMin, hi = ray.tMax;
  if (t + tError < lo || t - tError > hi) return InRange::No;
  if (t - tError > lo && t + tError < hi) return InRange::Yes;
  return InRange::Maybe;
}

bool exactlyInRange(double t, const Ray& ray, bool triangle) {
  return triangle ? (ray.tMin < t && t < ray.tMax) : (ray.tMin <= t && t <= ray.tMax);
}

std::string where(uint32_t instance, uint32_t geometry, uint32_t primitive) {
  std::ostringstream s;
  s << "instance " << instance << " geometry " << geometry << " primitive " << primitive;
  return s.str();
}

// Everything a hit record shares for one instance and geometry.
struct Context {
  const Scene& scene;
  const Ray& ray;
  const Instance& instance;
  uint32_t instanceIndex;
  uint32_t geometryIndex;
  const ObjectRay& objectRay;
  bool opaque;
  uint32_t sbtIndex;
  const HitGroup& hitGroup;
};

HitRecord baseRecord(const Context& ctx, uint32_t primitive, double t, uint32_t hitKind, bool triangle) {
  HitRecord r;
  r.hit = true;
  r.t = t;
  r.instanceIndex = ctx.instanceIndex;
  r.instanceCustomIndex = customIndexOf(ctx.instance);
  r.geometryIndex = ctx.geometryIndex;
  r.primitiveIndex = primitive;
  r.hitKind = hitKind;
  r.sbtRecordIndex = ctx.sbtIndex;
  r.triangle = triangle;
  r.objectOrigin = ctx.objectRay.origin;
  r.objectDirection = ctx.objectRay.direction;
  r.objectToWorld = mat4x3Of(ctx.objectRay.objectToWorld);
  r.worldToObject = mat4x3Of(ctx.objectRay.worldToObject);
  return r;
}

// A triangle candidate of one facing; culling and confirmation applied.
Candidate triangleCandidate(const Context& ctx, uint32_t primitive, const TriangleTest& test, bool detNegative) {
  const bool front = frontFacing(detNegative, ctx.instance);
  Candidate c;
  c.record = baseRecord(ctx, primitive, test.t, front ? kHitKindFrontFacingTriangle : kHitKindBackFacingTriangle,
                        true);
  c.record.attributes = {test.u, test.v, 0, 0};
  c.record.attributeCount = 2;
  c.tError = test.tError;
  const bool culled = culledByFacing(front, ctx.instance, ctx.ray.flags) || culledByOpacity(ctx.opaque, ctx.ray.flags);
  c.verdict = culled ? Verdict::Dropped : confirm(ctx.opaque, ctx.hitGroup.anyHit);
  return c;
}

// The near edge (as its two vertex positions, in the triangle's winding) when exactly one edge function is
// uncertain and the other two agree: the only case where watertightness pins down the outcome.
bool singleDoubtfulEdge(const TriangleTest& test, const std::array<glm::dvec3, 3>& v, glm::dvec3& from, glm::dvec3& to) {
  int uncertain = -1, count = 0;
  for (int i = 0; i < 3; ++i)
    if (test.edgeSign[i] == Sign::Uncertain) uncertain = i, ++count;
  if (count != 1 || test.grazing) return false;
  // U (weight of v0) is the side of edge v1->v2, V of v2->v0, W of v0->v1.
  from = v[(uncertain + 1) % 3];
  to = v[(uncertain + 2) % 3];
  return true;
}

struct EdgeDoubt {
  size_t site;
  uint32_t instance;
  bool detNegative;  // the facing as the ray sees it (certain: the triangle is not grazing)
  glm::dvec3 from, to;
};

void addTriangleSites(const Context& ctx, const Triangles& tris, std::vector<Site>& sites,
                      std::vector<EdgeDoubt>& edges) {
  if (tris.transform) throw std::invalid_argument("the reference model does not trace geometry transforms");
  const uint32_t count = uint32_t(tris.indices.size() / 3);
  for (uint32_t p = 0; p < count; ++p) {
    const std::array<glm::dvec3, 3> v = {glm::dvec3(tris.vertices.at(tris.indices[3 * p])),
                                         glm::dvec3(tris.vertices.at(tris.indices[3 * p + 1])),
                                         glm::dvec3(tris.vertices.at(tris.indices[3 * p + 2]))};
    const TriangleTest test = testTriangle(ctx.objectRay, v);
    const Coverage cover = coverage(test);
    if (cover == Coverage::Miss) continue;
    const InRange range = test.grazing ? InRange::Maybe : inRange(test.t, test.tError, ctx.ray);
    if (range == InRange::No) continue;

    // Facing: away from the plane the float det keeps the sign of the exact one (|det| > 4 E_edge and its
    // error is below |det| / 2, triangle.cpp); a grazing ray may see either face.
    const bool canNeg = test.grazing || test.det < 0;
    const bool canPos = test.grazing || test.det > 0;

    Site site;
    if (canNeg) site.alternatives.push_back(triangleCandidate(ctx, p, test, true));
    if (canPos) site.alternatives.push_back(triangleCandidate(ctx, p, test, false));
    site.mayBeAbsent = cover == Coverage::Maybe || range == InRange::Maybe;
    if (exactHit(test) && exactlyInRange(test.t, ctx.ray, true)) {
      site.exact = (canNeg && canPos && test.det > 0) ? 1 : 0;
    }
    if (site.mayBeAbsent || site.alternatives.size() > 1) {
      std::ostringstream why;
      why << where(ctx.instanceIndex, ctx.geometryIndex, p) << ": ";
      if (test.outsideModel) why << "float32 intermediates would underflow or overflow (outside the error model)";
      else if (test.grazing) why << "ray nearly in the triangle's plane";
      else if (cover == Coverage::Maybe) why << "ray within the error bound of an edge or vertex";
      if (range == InRange::Maybe && !test.grazing)
        why << (cover == Coverage::Maybe ? ", and " : "") << "t = " << test.t << " within " << test.tError
            << " of tMin/tMax";
      site.doubt = why.str();
    }
    glm::dvec3 from, to;
    if (cover == Coverage::Maybe && range == InRange::Yes && singleDoubtfulEdge(test, v, from, to))
      edges.push_back({sites.size(), ctx.instanceIndex, test.det < 0, from, to});
    sites.push_back(std::move(site));
  }
}

void addSphereSites(const Context& ctx, const Aabbs& boxes, std::vector<Site>& sites) {
  for (uint32_t p = 0; p < boxes.boxes.size(); ++p) {
    const SphereTest test = testSphere(ctx.objectRay, boxes.boxes[p]);
    if (test.discSign == Sign::Negative) continue;
    Site site;
    const auto add = [&](const SphereRoot& root) {
      Candidate c;
      c.record = baseRecord(ctx, p, root.t, root.hitKind, false);
      c.record.attributes = {root.normal[0], root.normal[1], root.normal[2], 0};
      c.record.attributeCount = 3;
      c.tError = root.tError;
      c.verdict = culledByOpacity(ctx.opaque, ctx.ray.flags) ? Verdict::Dropped
                                                             : confirm(ctx.opaque, ctx.hitGroup.anyHit);
      site.alternatives.push_back(c);
    };
    // The program reports t0 if in range, else t1 if in range, else nothing (procedural.h).
    const InRange r0 = inRange(test.roots[0].t, test.roots[0].tError, ctx.ray);
    const InRange r1 = inRange(test.roots[1].t, test.roots[1].tError, ctx.ray);
    if (r0 != InRange::No) add(test.roots[0]);
    if (r0 != InRange::Yes) {
      if (r1 != InRange::No) add(test.roots[1]);
      if (r1 != InRange::Yes) site.mayBeAbsent = true;
    }
    if (test.discSign == Sign::Uncertain) site.mayBeAbsent = true;
    if (site.alternatives.empty()) continue;
    if (test.disc >= 0) {
      const bool in0 = exactlyInRange(test.roots[0].t, ctx.ray, false);
      const bool in1 = exactlyInRange(test.roots[1].t, ctx.ray, false);
      for (size_t i = 0; i < site.alternatives.size(); ++i) {
        const uint32_t kind = site.alternatives[i].record.hitKind;
        if ((kind == 0 && in0) || (kind == 1 && !in0 && in1)) site.exact = int(i);
      }
    }
    if (site.mayBeAbsent || site.alternatives.size() > 1) {
      std::ostringstream why;
      why << where(ctx.instanceIndex, ctx.geometryIndex, p) << ": sphere ";
      if (test.discSign == Sign::Uncertain) why << "grazed (discriminant " << test.disc << " within " << test.discError << ")";
      else why << "root within its t error of tMin/tMax";
      site.doubt = why.str();
    }
    sites.push_back(std::move(site));
  }
}

}  // namespace

RayOutcome traceReference(const Scene& scene, const Ray& ray) {
  validateRay(ray);
  if (!scene.motionEnd.empty()) throw std::invalid_argument("the reference model does not trace motion instances");
  std::vector<Site> sites;
  std::vector<EdgeDoubt> edges;
  for (uint32_t i = 0; i < scene.instances.size(); ++i) {
    const Instance& instance = scene.instances[i];
    if (!instanceVisible(instance, ray)) continue;
    const ObjectRay objectRay = objectRayFor(instance.transform, ray);
    const Blas& blas = scene.blases.at(instance.blas);
    for (uint32_t g = 0; g < blas.geometries.size(); ++g) {
      const Geometry& geometry = blas.geometries[g];
      if (skippedByPrimitiveType(geometry.isTriangles(), ray.flags)) continue;
      const uint32_t sbt = sbtRecordIndex(scene, instance, ray, g);
      const HitGroup& group = scene.hitGroups[sbt];
      const Context ctx{scene, ray, instance, i, g, objectRay, effectiveOpaque(geometry, instance, ray.flags), sbt, group};
      if (geometry.isTriangles()) {
        addTriangleSites(ctx, geometry.triangles(), sites, edges);
      } else if (group.intersection == IntersectionProgram::Sphere) {
        addSphereSites(ctx, geometry.aabbs(), sites);
      } else {
        throw std::invalid_argument("AABB geometry whose hit group has no intersection program");
      }
    }
  }

  std::vector<SharedEdge> shared;
  for (size_t a = 0; a < edges.size(); ++a)
    for (size_t b = a + 1; b < edges.size(); ++b)
      if (edges[a].instance == edges[b].instance && edges[a].detNegative == edges[b].detNegative &&
          edges[a].from == edges[b].to && edges[a].to == edges[b].from)
        shared.push_back({edges[a].site, edges[b].site});

  HitRecord miss;
  miss.hit = false;
  miss.missIndex = missIndexOf(ray);
  return resolveOutcome(sites, shared, ray.flags, miss);
}

}  // namespace ser
