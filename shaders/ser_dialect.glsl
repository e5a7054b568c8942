// One spelling of the hit-object API for both dialects: the including shader defines SER_EXT
// (GL_EXT_shader_invocation_reorder) or SER_NV (GL_NV_shader_invocation_reorder) first. Functions a dialect
// lacks are not defined there, so a template using one fails to compile in that dialect instead of
// silently testing something else.
#if defined(SER_EXT)
#extension GL_EXT_shader_invocation_reorder : require
#define HitObject hitObjectEXT
#define hitObjectAttribute hitObjectAttributeEXT
#define hoTraceRay hitObjectTraceRayEXT
#define hoRecordMiss(h, flags, index, o, tmin, d, tmax) hitObjectRecordMissEXT(h, flags, index, o, tmin, d, tmax)
#define hoRecordEmpty hitObjectRecordEmptyEXT
#define hoRecordFromQuery hitObjectRecordFromQueryEXT
#define hoExecute hitObjectExecuteShaderEXT
#define hoIsHit hitObjectIsHitEXT
#define hoIsMiss hitObjectIsMissEXT
#define hoIsEmpty hitObjectIsEmptyEXT
#define hoGetRayTMin hitObjectGetRayTMinEXT
#define hoGetRayTMax hitObjectGetRayTMaxEXT
#define hoGetRayFlags hitObjectGetRayFlagsEXT
#define hoGetWorldRayOrigin hitObjectGetWorldRayOriginEXT
#define hoGetWorldRayDirection hitObjectGetWorldRayDirectionEXT
#define hoGetObjectRayOrigin hitObjectGetObjectRayOriginEXT
#define hoGetObjectRayDirection hitObjectGetObjectRayDirectionEXT
#define hoGetObjectToWorld hitObjectGetObjectToWorldEXT
#define hoGetWorldToObject hitObjectGetWorldToObjectEXT
#define hoGetInstanceCustomIndex hitObjectGetInstanceCustomIndexEXT
#define hoGetInstanceId hitObjectGetInstanceIdEXT
#define hoGetGeometryIndex hitObjectGetGeometryIndexEXT
#define hoGetPrimitiveIndex hitObjectGetPrimitiveIndexEXT
#define hoGetHitKind hitObjectGetHitKindEXT
#define hoGetAttributes hitObjectGetAttributesEXT
#define hoGetShaderRecordBufferHandle hitObjectGetShaderRecordBufferHandleEXT
#define hoGetSbtRecordIndex hitObjectGetShaderBindingTableRecordIndexEXT
#define hoSetSbtRecordIndex hitObjectSetShaderBindingTableRecordIndexEXT
#define hoReorderExecute hitObjectReorderExecuteEXT
#define hoTraceReorderExecute hitObjectTraceReorderExecuteEXT
// Motion forms (the including shader enables GL_NV_ray_tracing_motion_blur).
#define hoTraceRayMotion hitObjectTraceRayMotionEXT
#define hoRecordMissMotion(h, flags, index, o, tmin, d, tmax, time) hitObjectRecordMissMotionEXT(h, flags, index, o, tmin, d, tmax, time)
#define hoGetCurrentTime hitObjectGetCurrentTimeEXT
#define hoTraceMotionReorderExecute hitObjectTraceMotionReorderExecuteEXT
#define reorderThread reorderThreadEXT
#elif defined(SER_NV)
#extension GL_NV_shader_invocation_reorder : require
#define HitObject hitObjectNV
#define hitObjectAttribute hitObjectAttributeNV
#define hoTraceRay hitObjectTraceRayNV
// NV record-miss has no ray flags argument.
#define hoRecordMiss(h, flags, index, o, tmin, d, tmax) hitObjectRecordMissNV(h, index, o, tmin, d, tmax)
#define hoRecordEmpty hitObjectRecordEmptyNV
#define hoRecordHit hitObjectRecordHitNV
#define hoRecordHitWithIndex hitObjectRecordHitWithIndexNV
#define hoExecute hitObjectExecuteShaderNV
#define hoIsHit hitObjectIsHitNV
#define hoIsMiss hitObjectIsMissNV
#define hoIsEmpty hitObjectIsEmptyNV
#define hoGetRayTMin hitObjectGetRayTMinNV
#define hoGetRayTMax hitObjectGetRayTMaxNV
#define hoGetWorldRayOrigin hitObjectGetWorldRayOriginNV
#define hoGetWorldRayDirection hitObjectGetWorldRayDirectionNV
#define hoGetObjectRayOrigin hitObjectGetObjectRayOriginNV
#define hoGetObjectRayDirection hitObjectGetObjectRayDirectionNV
#define hoGetObjectToWorld hitObjectGetObjectToWorldNV
#define hoGetWorldToObject hitObjectGetWorldToObjectNV
#define hoGetInstanceCustomIndex hitObjectGetInstanceCustomIndexNV
#define hoGetInstanceId hitObjectGetInstanceIdNV
#define hoGetGeometryIndex hitObjectGetGeometryIndexNV
#define hoGetPrimitiveIndex hitObjectGetPrimitiveIndexNV
#define hoGetHitKind hitObjectGetHitKindNV
#define hoGetAttributes hitObjectGetAttributesNV
#define hoGetShaderRecordBufferHandle hitObjectGetShaderRecordBufferHandleNV
#define hoGetSbtRecordIndex hitObjectGetShaderBindingTableRecordIndexNV
#define hoTraceRayMotion hitObjectTraceRayMotionNV
#define hoRecordMissMotion(h, flags, index, o, tmin, d, tmax, time) hitObjectRecordMissMotionNV(h, index, o, tmin, d, tmax, time)
#define hoGetCurrentTime hitObjectGetCurrentTimeNV
#define reorderThread reorderThreadNV
#else
#error "define SER_EXT or SER_NV before including ser_dialect.glsl"
#endif
