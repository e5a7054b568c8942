// Where each check's expected outcome comes from, and so how strong its verdict may be. Every check runs under
// one of these sources (Expectations::under); a check without one is a harness error, and so is a verdict that
// no check made (runCase). The table is the one list of the texts the suite rests on; README's "Sources of the
// verdicts" is printed from it (ser-suite --sources-table) and a test keeps the two equal.
#pragma once

#include <cstddef>
#include <span>
#include <string_view>

#include "framework/core/status.h"

namespace ser {

enum class Authority {
  Spec,     // a normative sentence of a Khronos text (SPIR-V or GLSL extension, Vulkan chapter, glossary, VU)
  Cts,      // a VK-GL-CTS case requires the outcome (what conformant drivers pass)
  D3d12,    // only D3D12's HitObject text (the HLSL SER proposal) decides
  Reading,  // only this suite's reading of the texts decides
  Quality,  // a "should" of a normative text, or a "must" that no finite test refutes: a shortfall is a QualityWarning
  Open,     // nothing decides: both outcomes pass, and the report says which one happened
};

// What a mismatch under each authority makes of a case: Fail (Spec, Cts), CompatibilityWarning (D3d12,
// Reading), QualityWarning (Quality), Pass (Open: the other outcome happened, and the message says so).
Status verdictOf(Authority a);
std::string_view authorityName(Authority a);

struct Source {
  std::string_view key;    // stable, printed next to every mismatch: "spv.get.ray_t_min"
  Authority authority;
  std::string_view where;  // the text (file and section, instruction, CTS case), or why nothing decides
  std::string_view rule;   // what it requires of the implementation, in this suite's words
};

// Citations (the copies read: research notes in README, "Sources of the verdicts"): SPV = SPV_EXT_shader_invocation_
// reorder rev. 3 (2026-03-13) and SPV_NV_shader_invocation_reorder rev. 2, GLSL = GLSL_EXT_shader_invocation_reorder
// rev. 3 and GLSL_NV_shader_invocation_reorder rev. 2, Vulkan = Vulkan-Docs chapters and refpages, CTS =
// dEQP-VK.ray_tracing_pipeline.ser.*, D3D12 = microsoft/hlsl-specs proposal 0027 (HitObject).
inline constexpr Source kSources[] = {
    // Core ray tracing: the scene and core.* cases, and the traces the hit-object cases stand on.
    {"vk.traversal.outcome", Authority::Spec,
     "Vulkan raytraversal.adoc: Ray Intersection Candidate Determination, Ray Intersection Culling, Ray Closest Hit "
     "Determination",
     "the hit or miss a trace commits: primitive, geometry, instance, t, barycentrics, facing, within the float error "
     "bounds of framework/reference/ERROR_ANALYSIS.md"},
    {"vk.traversal.shader_called", Authority::Spec,
     "Vulkan raytraversal.adoc, Ray Result Determination; raytracing.adoc, Shader Binding Table Indexing Rules",
     "a pipeline trace runs the closest-hit of hit group record instance offset + SBT offset + stride * geometry for "
     "a hit, else the miss shader of Miss Index"},
    {"vk.traversal.skip_closest_hit", Authority::Spec,
     "Vulkan raytraversal.adoc, Ray Result Determination: for pipeline trace ray instructions \"which can invoke a "
     "closest hit shader ... This shader is skipped if either the ray flags included SkipClosestHitShaderKHR\"",
     "traceRayEXT, and the fused trace-reorder-execute (it invokes closest-hit shaders: SPV), with "
     "SkipClosestHitShader run no closest-hit for a hit; a miss still runs its miss shader"},
    {"vk.builtins.ray", Authority::Spec,
     "Vulkan built-ins RayTminKHR, RayTmaxKHR, WorldRayOriginKHR, WorldRayDirectionKHR (\"the parameter passed into "
     "the pipeline trace ray instruction\"), IncomingRayFlagsKHR (\"the ray flags passed in to the trace call\")",
     "a shader a trace invokes sees the trace's ray bit-exact: tMin, flags, world origin and direction; tMax is the "
     "hit's t in a closest-hit, the trace's tMax in a miss"},
    {"vk.hit_attributes", Authority::Spec,
     "Vulkan raytraversal.adoc (triangle barycentrics \"available ... in the HitAttributeKHR storage class\"); "
     "SPV_KHR_ray_tracing OpReportIntersectionKHR",
     "the closest-hit of a hit reads the attributes reported for the committed candidate"},
    {"vk.payload", Authority::Spec, "Vulkan raytracing.adoc, Ray Tracing Payloads; SPV_KHR_ray_tracing OpTraceRayKHR",
     "the payload a shader call passes is what the shaders it invokes read and write, and what the caller sees after"},
    {"vk.launch", Authority::Spec,
     "Vulkan built-ins LaunchIdKHR, LaunchSizeKHR; vkCmdTraceRaysKHR, vkCmdTraceRaysIndirectKHR, vkCmdTraceRaysIndirect2KHR",
     "every invocation of the launch runs once, with its own launch id"},
    {"vk.watertight", Authority::Quality,
     "Vulkan raytraversal.adoc, Watertightness: implementations \"should not double-hit or miss\" a shared edge",
     "a ray through a shared edge hits exactly one of the two triangles"},

    // The hit object's state and getters: each instruction's own description (SPV and GLSL alike).
    {"spv.trace.populates", Authority::Spec,
     "SPV OpHitObjectTraceRayEXT/NV: \"populates resulting hit or miss information in the hit object\", its "
     "arguments' semantics \"same as ... OpTraceRayKHR\"; CTS builtin_var.trace_ray (never empty)",
     "a traced object is the hit or miss the same traceRayEXT commits, and no closest-hit or miss shader runs"},
    {"spv.trace.any_hit", Authority::Spec,
     "SPV OpHitObjectTraceRayEXT/NV: \"may invoke shaders with the IntersectionKHR and AnyHitKHR execution models\"; "
     "SPV_KHR_ray_tracing IncomingRayFlagsKHR: \"as passed in through trace call in parent\"",
     "any-hit and intersection shaders run during a hit-object trace, with its payload and its ray flags"},
    {"spv.state", Authority::Spec,
     "SPV OpHitObjectIsHitEXT, OpHitObjectIsMissEXT, OpHitObjectIsEmptyEXT (NV alike): \"true if hit object encodes "
     "a hit\" / \"a miss\" / \"a NOP\"; OpHitObjectRecordEmptyEXT: \"neither a hit nor a miss\"; CTS "
     "builtin_var.empty",
     "exactly one of IsHit, IsMiss, IsEmpty holds: the kind the construction encoded (a recorded empty object is empty)"},
    {"spv.record_miss", Authority::Spec,
     "SPV OpHitObjectRecordMissEXT/NV: \"Encodes the hit object to represent a miss\"; GLSL: legal \"for a ray that "
     "could have hit\"",
     "a recorded miss is a miss with the given miss index, ray and (EXT) flags, even where a trace would hit"},
    {"spv.nv.record_hit", Authority::Spec,
     "SPV_NV OpHitObjectRecordHitNV, OpHitObjectRecordHitWithIndexNV; GLSL_NV hitObjectRecordHit*NV",
     "a recorded hit encodes the given instance, geometry, primitive, hit kind, ray and attributes, and the SBT record "
     "from the offset and stride (or the given index, below 16: GLSL_NV uses its 4 low bits)"},
    {"open.nv.record_index_beyond_4_bits", Authority::Open,
     "GLSL_NV hitObjectRecordHitWithIndexNV: \"Only the 4 least-significant bits are used; other bits are ignored\" "
     "(likely a slip from traceRay's wording: SPV_NV states no bound, NVIDIA 580 keeps 27 bits)",
     "observed: an NV record index of 16 or more comes back whole, or otherwise (reported)"},
    {"spv.from_query", Authority::Spec,
     "SPV OpHitObjectRecordFromQueryEXT: \"Populates the hit object to represent a hit\"; triangles take attributes and "
     "hit kind from the query, AABBs from the operands",
     "an object recorded from a query that committed a hit encodes that hit and the given SBT record index"},
    {"spv.set_sbt_index", Authority::Spec, "SPV OpHitObjectSetShaderBindingTableRecordIndexEXT; CTS set_sbt_record_index",
     "setting the index changes the record the object names and nothing else"},
    {"spv.get.ray", Authority::Spec,
     "SPV OpHitObjectGetRayTMinEXT, GetRayTMaxEXT (\"similar to RayTMaxKHR\"), GetRayFlagsEXT, GetWorldRayOriginEXT, "
     "GetWorldRayDirectionEXT (NV alike, no flags getter); CTS builtin_var.tmin, tmax, ray_flags, world_ray_*",
     "the ray the object encodes, bit-exact: tMin, flags, world origin and direction as given; tMax the hit's t for a "
     "traced hit, else the ray's tMax"},
    {"spv.get.object_space", Authority::Spec,
     "SPV OpHitObjectGetObjectRayOriginEXT, GetObjectRayDirectionEXT, GetObjectToWorldEXT, GetWorldToObjectEXT; CTS "
     "builtin_var.object_ray_*, object_to_world, world_to_object",
     "the object-space ray and the instance transforms of the encoded hit, within the float error bounds"},
    {"spv.get.indices", Authority::Spec,
     "SPV OpHitObjectGetInstanceCustomIndexEXT, GetInstanceIdEXT, GetGeometryIndexEXT, GetPrimitiveIndexEXT, "
     "GetHitKindEXT (GLSL: \"as defined ... for gl_HitKindEXT\", so procedural kinds too)",
     "the indices and the hit kind of the encoded hit, exactly"},
    {"spv.get.attributes", Authority::Spec, "SPV OpHitObjectGetAttributesEXT/NV: \"the attributes as encoded\"",
     "the hit's attributes: triangle barycentrics, or the words the intersection shader reported, bit-exact"},
    {"spv.get.sbt_index", Authority::Spec,
     "SPV OpHitObjectGetShaderBindingTableRecordIndexEXT/NV; Vulkan raytracing.adoc, Shader Binding Table Indexing "
     "Rules; the trace uses the low 8, 4 and 16 bits of Cull Mask, SBT Offset and Stride, Miss Index",
     "a traced hit's index is instance offset + (SBT offset & 0xF) + (stride & 0xF) * geometry, a miss's its miss "
     "index & 0xFFFF, a recorded or set index as given"},
    {"spv.get.record_handle", Authority::Spec,
     "SPV OpHitObjectGetShaderRecordBufferHandleEXT/NV: \"the address of shader record buffer for the hit or miss "
     "record encoded\"; CTS get_sbt_record_handle",
     "the address of the shader record of the record the object names"},
    {"spv.get.positions", Authority::Spec,
     "SPV OpHitObjectGetIntersectionTriangleVertexPositionsEXT; Vulkan HitTriangleVertexPositionsKHR: \"transformed by "
     "the geometry transform\"; CTS get_tri_vertices",
     "the three vertices of the encoded triangle, bit-exact"},
    {"spv.get.current_time", Authority::Spec, "SPV OpHitObjectGetCurrentTimeEXT/NV; CTS motion_get_time",
     "the time the object was traced or recorded at"},
    {"glsl.hit_object_array", Authority::Spec,
     "GLSL_EXT/NV_shader_invocation_reorder: arrays of hitObjectEXT, indexed dynamically uniformly or with "
     "nonuniformEXT; CTS builtin_var.array",
     "every element of an array of hit objects holds its own object, whatever index reaches it"},

    // Execute.
    {"spv.execute", Authority::Spec,
     "SPV OpHitObjectExecuteShaderEXT/NV: \"Executes the closest-hit or miss shader as encoded in the hit object\"; "
     "the payload may be RayPayloadKHR or IncomingRayPayloadKHR",
     "the encoded record's closest-hit (hit) or miss shader runs once with the given payload, whose words come back"},
    {"spv.execute.empty", Authority::Spec,
     "SPV OpHitObjectExecuteShaderEXT: \"If the hit object encodes an empty hit object ... no function is called\"; "
     "CTS builtin_var.empty",
     "executing an empty object runs nothing and leaves the payload alone"},
    {"spv.execute.equivalence", Authority::Spec,
     "SPV_EXT, Hit Object Instructions: \"The sequence OpHitObjectTraceRayEXT, OpReorderThreadWithHitObjectEXT, "
     "OpHitObjectExecuteShaderEXT is equivalent to OpTraceRayKHR\" (a reorder changes no invocation state: "
     "spv.reorder.invisible); the fused forms are their parts (GLSL: \"Equivalent of\")",
     "the shader an execute of a traced EXT object runs sees what traceRayEXT's would: hit t, indices, hit kind, "
     "transforms, attributes, and tMin, tMax, world ray bit-exact"},
    {"glsl.execute.attributes", Authority::Spec,
     "GLSL_EXT hitObjectExecuteShaderEXT: \"the attributes stored in the hit object ... are made available to that "
     "shader through hitAttributeEXT variables, following the same mechanism as traceRayEXT\"",
     "the closest-hit an EXT execute runs reads the object's attributes, whatever made the object"},
    {"d3d12.execute.system_values", Authority::D3d12,
     "D3D12 HitObject::Invoke: \"The HitObject fully determines the system values accessible from the closesthit or "
     "miss shader\"; no Khronos text speaks of the executed shader's built-ins beyond spv.execute.equivalence",
     "the shader an execute runs (an NV object, or an EXT object not simply traced) sees the object's hit and ray"},
    {"d3d12.execute.incoming_flags", Authority::D3d12,
     "D3D12 HitObject::Invoke (\"fully determines the system values\"); Vulkan IncomingRayFlagsKHR names \"the trace "
     "call that invoked this particular shader\", and an execute is none; an NV object holds no flags (NVIDIA's NV "
     "driver gives 0)",
     "gl_IncomingRayFlagsEXT in the shader an EXT execute runs is the object's ray flags"},
    {"open.trace_skip_closest_hit.execute", Authority::Open,
     "no text on hitObjectTraceRay with SkipClosestHitShader followed by a separate execute: SPV's execute runs the "
     "encoded closest-hit, the equivalence sentence says traceRayEXT would skip it; no CTS case",
     "observed: the closest-hit runs, or nothing runs (reported); another shader, or a miss, is a Fail"},

    // Record from query: what the texts leave open.
    {"cts.from_query.nothing_runs", Authority::Cts,
     "CTS builtin_var.record_from_query_proceed (a query that committed nothing: \"miss shader should not be "
     "called\", the payload stays)",
     "executing an object recorded from a query that committed nothing runs no shader"},
    {"cts.from_query.never_proceeded_empty", Authority::Cts,
     "CTS builtin_var.record_from_query_empty (hitObjectIsEmptyEXT on a query never proceeded)",
     "an object recorded from a query that never proceeded is empty"},
    {"d3d12.from_query.nothing_committed_empty", Authority::D3d12,
     "D3D12 HitObject::FromRayQuery: \"If no hit is committed in the RayQuery, the HitObject returned is a "
     "NOP-HitObject\"; SPIR-V and GLSL are silent; no CTS case reads the state",
     "an object recorded from a query that proceeded and committed nothing is empty"},
    {"cts.from_query.execute_given_record", Authority::Cts,
     "CTS builtin_var.record_from_query_proceed runs record 0 given to record-from-query. Against it: GLSL_EXT \"a hit "
     "object created from a ray query where hitObjectSetShaderBindingTableRecordIndexEXT hasn't been called then no "
     "shader will be called\" (SPV: \"with no shader index set, no function is called\"; D3D12 alike)",
     "executing a from-query hit without a set-index call runs the given record's closest-hit, as conformant drivers "
     "do"},

    // Reorder.
    {"spv.reorder.invisible", Authority::Spec,
     "Vulkan raytracing.adoc, invocation repack instructions: \"the invocation is suspended ... the original "
     "invocation is resumed\", memory operations \"ordered by program-order\"; hint NONE: \"does not reorder\"",
     "every invocation-private value (locals, hit objects, payloads, launch id) is the same after a reorder, and each "
     "side effect before and after it happens exactly once"},
    {"vk.subgroup", Authority::Spec,
     "Vulkan raytracing.adoc, invocation repack: SubgroupSize, SubgroupLocalInvocationId ... \"must be changed "
     "accordingly\"; shaders.adoc, Subgroup Operations",
     "subgroup operations after a reorder see a consistent subgroup: ballot count = subgroupAdd(1), in [1, "
     "SubgroupSize]"},
    {"cts.subgroup.launch_totals", Authority::Cts,
     "CTS reorder.reorder_subgroup_256x64 (elected lanes' subgroupAdd, the add of a subgroupShuffle rotation and the "
     "ballot count, every lane's subgroupMax and subgroupAll, over the launch before and after "
     "reorderThreadEXT(sid % 2, 1)); its subgroupMin word starts at 0, so its atomicMin can show nothing",
     "the subgroups before and after a reorder partition the launch: totals n(n-1)/2, n-1, n, n(n-1)/2, n (mod "
     "2^32), and the min, into a word that starts at 0xFFFFFFFF, 0"},
    {"vk.reorder_hint.reorder", Authority::Quality,
     "Vulkan VkPhysicalDeviceRayTracingInvocationReorderPropertiesEXT: under REORDER \"there must exist conditions "
     "under which the ordered set of invocations before a reorder instruction is different\"",
     "under hint REORDER a reorder on the activity scene makes subgroups measurably more coherent"},
    {"cts.activity.order_changes", Authority::Cts,
     "CTS rtir_activity.activity (under REORDER, 512x512, reorderThreadEXT(hObj) where x > 256: \"Comparison should "
     "not match\" when every pixel's gl_SubgroupInvocationID equals that of the pixel 256 to its left)",
     "under hint REORDER the lanes of the half that reorders differ from the other half's somewhere"},

    // Feature and property queries.
    {"cts.query.feature", Authority::Cts,
     "CTS ser checkSupport: TestError when the extension is exposed without rayTracingInvocationReorder (no Vulkan "
     "sentence found)",
     "a device exposing the extension reports the feature VK_TRUE and creates a device with it"},
    {"vk.query.hint", Authority::Spec, "Vulkan VkRayTracingInvocationReorderModeEXT",
     "the reordering hint is NONE or REORDER"},
    {"vk.query.spec_version", Authority::Spec, "Vulkan VkExtensionProperties: specVersion", "the spec version is at least 1"},
    {"vk.query.max_sbt_index", Authority::Spec,
     "Vulkan Required Limits: maxShaderBindingTableRecordIndex, minimum 2^28 - 1",
     "maxShaderBindingTableRecordIndex is at least 268435455"},
    {"reading.query.hints_agree", Authority::Reading, "no text: the EXT and NV properties describe the same device",
     "the EXT and NV reordering hints of one device are the same"},

    // Appended (issue 24, items 6 and 8).
    {"spv.from_query.without_hit_kind", Authority::Quality,
     "SPV OpHitObjectRecordFromQueryEXT (rev. 3): for an AABB commit \"'Hit Kind' must be present\"; its Issue 1: "
     "\"implementations in practice should accept OpHitObjectRecordFromQueryEXT for AABB intersections even when "
     "'Hit Kind' is not provided\"",
     "on a device with the Hit Kind operand (spec version 2), a record of an AABB commit without it still encodes the "
     "hit: state, primitive, t, attributes, SBT record index, and the closest-hit an execute runs"},
    {"glsl.hit_object_shader_record", Authority::Spec,
     "GLSL_EXT/NV_shader_invocation_reorder 4.4.10, Hit Object Shader Record Buffer: hitobjectshaderrecordext/nv "
     "\"allows a buffer reference to be used in context of reading from data section of a shader record as it is "
     "encoded in a hit object\"; SPV decoration HitObjectShaderRecordBufferEXT/NV (5389/5386)",
     "a buffer reference declared with the qualifier, made from the object's shader record buffer handle, reads the "
     "data words of the record the object names (hit or miss)"},
};

// The source named `key`; a key that is not in the table does not compile.
consteval const Source& src(std::string_view key) {
  for (const Source& s : kSources)
    if (s.key == key) return s;
  throw "no such source in kSources (framework/compare/sources.h)";
}

inline constexpr size_t kSourceCount = std::size(kSources);
inline size_t sourceIndex(const Source& s) { return static_cast<size_t>(&s - kSources); }

// The table as README prints it: one row per source, in table order.
std::string sourcesTable();

}  // namespace ser
