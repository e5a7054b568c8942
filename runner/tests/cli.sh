#!/usr/bin/env bash
# The command line's contract: exit statuses and messages for good and bad input (README.md, "Exit status").
set -u
suite=$1
source "$(dirname "$0")/lib/checks.sh"

expect "unknown flag prints usage, exits 2" 2 "^usage: ser-suite \\[OPTIONS\\]" "$suite" --no-such-flag
expect "bad --validation value exits 2" 2 "--validation: maybe not in" "$suite" --validation=maybe
expect "--list prints case names" 0 "^core\.smoke\.single_triangle$" "$suite" --list
expect "--list honours --filter" 0 "^ser\.nv\.query\.property\.reordering_hint$" "$suite" --list --filter 'ser.nv.*'
expect "negative filter removes cases" 4 "no case matches" "$suite" --list --filter 'core.smoke.*-core.smoke.*'
expect "a filter matching nothing says so, exits 4" 4 "no case matches --filter 'nothing.here'" "$suite" --filter nothing.here
expect "bad --gpu-timeout value exits 2" 2 "--gpu-timeout: Value 0 not in range" "$suite" --gpu-timeout 0
expect "--gpu-timeout in range runs" 0 "^1 passed" "$suite" --gpu-timeout 5 --filter 'core.smoke.*'
expect "bad --tier value exits 2" 2 "--tier: huge not in" "$suite" --tier huge
expect "a full-tier case is outside the default tier" 4 "in tier default" "$suite" --list --filter 'ser.nv.trace.ray_t_max.closest_hit.extreme_values'
expect "--tier full selects it" 0 "^ser\.nv\.trace\.ray_t_max\.closest_hit\.extreme_values$" "$suite" --list --tier full --filter 'ser.nv.trace.ray_t_max.*'
expect "a run names its tier" 0 "^tier smoke: 4 of [0-9]* cases selected$" "$suite" --tier smoke --filter 'ser.nv.query.*'
expect "--device naming no device exits 3" 3 "no Vulkan device matches --device 'no-such-gpu'" "$suite" --device no-such-gpu --filter 'core.*'
expect "no driver at all exits 3" 3 "no Vulkan device" env VK_DRIVER_FILES=/nonexistent.json "$suite" --filter 'core.*'
expect "device report comes first" 0 "^Device 0: llvmpipe" "$suite" --filter 'ser.nv.query.*'
expect "closing line counts statuses" 0 "^0 passed, 0 failed, 4 skipped$" "$suite" --filter 'ser.nv.query.*' --ser-emulation=off
expect "NotSupported carries its reason" 0 "VK_NV_ray_tracing_invocation_reorder is not exposed by llvmpipe" "$suite" --filter 'ser.nv.query.*' --ser-emulation=off
# SER on lavapipe comes from VK_LAYER_SER_emulation (README, "SER emulation layer"): by default, and named.
expect "bad --ser-emulation value exits 2" 2 "--ser-emulation: maybe not in" "$suite" --ser-emulation=maybe
expect "auto emulates SER on lavapipe, and says so" 0 "^  SER emulation: +VK_LAYER_SER_emulation version [0-9]+ \(auto\)$" "$suite" --filter 'ser.nv.query.*'
expect "emulated SER cases run" 0 "^4 passed, 0 failed, 0 skipped$" "$suite" --filter 'ser.nv.query.*'
expect "--ser-emulation=on on lavapipe too" 0 "^  SER emulation: +VK_LAYER_SER_emulation version [0-9]+ \(on: native SER hidden\)$" "$suite" --filter 'ser.nv.query.*' --ser-emulation=on
expect "--ser-emulation=off: no layer" 0 "^  SER emulation: +no " "$suite" --filter 'core.smoke.*' --ser-emulation=off
# A binary with no layer folder beside it (the layer is looked for in <binary dir>/layer and VK_ADD_LAYER_PATH).
lonely=$(mktemp -d)
cp "$suite" "$lonely/ser-suite"
expect "a missing layer is a clear error, exit 3" 3 "VK_LAYER_SER_emulation is needed \(--ser-emulation\) but the loader does not find it" \
  env SER_EXPECTED_DIR="$(dirname "$0")/../../expected" "$lonely/ser-suite" --filter 'ser.nv.query.*' --ser-emulation=on
rm -rf "$lonely"

# --json writes the device report, a record per case and the summary.
json=$(mktemp)
"$suite" --filter 'core.smoke.*:ser.ext.query.feature.*' --ser-emulation=off --json "$json" >/dev/null 2>&1
if grep -q '"name": "core.smoke.single_triangle"' "$json" && grep -q '"status": "NotSupported"' "$json" &&
   grep -q '"driver_name": "llvmpipe"' "$json" && grep -q '"Pass": 1' "$json"; then echo "ok   --json"; else
  echo "FAIL --json: unexpected content"; cat "$json"; fails=$((fails + 1)); fi
rm -f "$json"

# Every record of a case whose SER was emulated names the layer (JSON and JUnit alike); a case without SER none.
json=$(mktemp) xml=$(mktemp)
"$suite" --filter 'core.smoke.*:ser.ext.query.feature.*' --json "$json" --junit "$xml" >/dev/null 2>&1
if grep -q '"ser_emulation": "VK_LAYER_SER_emulation version [0-9]* (auto)"' "$json" &&
   [ "$(grep -c '"ser_emulation": "VK_LAYER' "$json")" = "$(grep -c '"name": "ser.ext.query.feature' "$json")" ] &&
   grep -q '<property name="ser_emulation" value="VK_LAYER_SER_emulation' "$xml"; then
  echo "ok   emulated records name the layer"; else
  echo "FAIL emulated records: no ser_emulation field"; cat "$json"; fails=$((fails + 1)); fi
rm -f "$json" "$xml"

# SIGTERM (a CI job's time limit) in single-process mode: the case running ends, the rest are not run, and the
# results of those that ended are written; exit 128 + 15. A hanging case (fault injection) stands in for a
# long run, so that the signal surely comes while a case runs.
json=$(mktemp)
expect "SIGTERM writes the results so far, exits 143" 143 "stopped by signal 15" \
  env SER_FAULT_INJECT='scene.misses=hang' timeout --preserve-status -s TERM 5 \
  "$suite" --filter 'core.smoke.*:scene.misses:scene.multi_instance' --json "$json"
if grep -q '"name": "core.smoke.single_triangle"' "$json" && ! grep -q 'scene.multi_instance\|scene.misses' "$json"; then
  echo "ok   SIGTERM: the JSON holds the case that ended and none after"; else
  echo "FAIL SIGTERM: unexpected JSON"; cat "$json"; fails=$((fails + 1)); fi
rm -f "$json"

finish
