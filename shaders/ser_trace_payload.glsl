// The trace payload of the trace-payload family (framework/ser/row_pipelines.h): any-hit counts itself and
// leaves its primitive in it; `untouched` is set by ray generation and read back, never written elsewhere.
struct TracePayload {
  uint count;
  uint marker;
  uint untouched;
  uint pad;
};
