#!/usr/bin/env bash
# GPU timeouts (issue 27, items 2 and 16). A submission that outlives --gpu-timeout is a Timeout record and the
# run goes on with a new device: the case's buffers were destroyed while lavapipe still ran the dispatch, and the
# run died of a segfault (139) with no record (isolating: a Crash, signal 11). SER_GPU_TIMEOUT_MS is checked
# like --gpu-timeout.
set -u
suite=$1
source "$(dirname "$0")/lib/checks.sh"
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
ulimit -c 0
# The device's largest launch (max_launch.xyz: 3 to 4 s on lavapipe through the layer; deep_z's 758,252
# invocations, 0.22 s since, no longer outlast the limit dependably) against a 150 ms limit, between cases whose
# submissions take a few ms and must still pass (the one after it on a new device).
slow=ser.ext.launch_shape.max_launch.xyz
filter="core.smoke.*:$slow:ser.nv.query.*"
count=$("$suite" --list --tier full --filter "$filter" | wc -l)
statuses() {  # statuses JSON: "name status" per case
  python3 -c 'import json,sys; [print(c["name"], c["status"]) for c in json.load(open(sys.argv[1]))["cases"]]' "$1"
}
check_run() {  # check_run WHAT JSON
  local s; s=$(statuses "$2" 2>&1)
  grep -qx "$slow Timeout" <<<"$s" && ok "$1: the slow case is a Timeout" || { bad "$1: the slow case"; echo "$s"; }
  [ "$(grep -c ' Pass$' <<<"$s")" = $((count - 1)) ] && ok "$1: every other case passed, on a new device" ||
    { bad "$1: the other cases"; echo "$s"; }
}

expect "single process: a GPU timeout is a Timeout line, exit 1" 1 "^Timeout +$slow " \
  env SER_GPU_TIMEOUT_MS=150 "$suite" --tier full --filter "$filter" --validation=off --json "$tmp/single.json"
grep -q '"message": "the GPU did not finish a submission within 150 ms' "$tmp/single.json" &&
  ok "single process: the record names the timeout" || bad "single process: the record lacks the timeout"
check_run "single process" "$tmp/single.json"
expect "isolating: a GPU timeout is a Timeout, not a Crash" 1 "^Timeout +$slow " \
  env SER_GPU_TIMEOUT_MS=150 "$suite" --tier full --filter "$filter" --validation=off --isolate --retries 0 --json "$tmp/iso.json"
check_run "isolating" "$tmp/iso.json"
# Every submission timing out, none finished in the grace period: devices abandoned one after another, and
# still a record for each case.
expect "1 ms for every submission: Timeouts, no crash" 1 "failed" \
  env SER_GPU_TIMEOUT_MS=1 "$suite" --filter 'core.smoke.*:scene.single_triangle:scene.misses' --validation=off --json "$tmp/ms.json"
[ "$(statuses "$tmp/ms.json" | wc -l)" = 3 ] && ok "1 ms: every case has a record" || bad "1 ms: $(statuses "$tmp/ms.json")"

# --- SER_GPU_TIMEOUT_MS, validated like --gpu-timeout ----------------------------------------------------
for v in garbage -5 0 18446744073710 3600001 1.5 ' 5'; do
  expect "SER_GPU_TIMEOUT_MS='$v', exit 2" 2 "SER_GPU_TIMEOUT_MS='.*' is not a whole number of milliseconds from 1 to 3600000" \
    env SER_GPU_TIMEOUT_MS="$v" "$suite" --filter 'core.smoke.*'
done
expect "SER_GPU_TIMEOUT_MS=5000 runs" 0 "^1 passed" env SER_GPU_TIMEOUT_MS=5000 "$suite" --filter 'core.smoke.*'
expect "--gpu-timeout replaces a bad SER_GPU_TIMEOUT_MS" 0 "^1 passed" \
  env SER_GPU_TIMEOUT_MS=garbage "$suite" --filter 'core.smoke.*' --gpu-timeout 5
finish
