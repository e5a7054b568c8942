#!/usr/bin/env bash
# The isolating mode survives what drivers do: cases made to crash, hang and lose the device (through
# SER_FAULT_INJECT, runner/fault_inject.h) are recorded as Crash and Timeout with what they printed, and every
# other case still gets its result; a runner killed mid-run resumes without losing or repeating a case; and
# two full runs give the same results apart from timings.
set -u
suite=$1
source "$(dirname "$0")/lib/checks.sh"
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
ulimit -c 0  # the injected crashes would otherwise leave core files

# Cases whose results do not depend on work in progress elsewhere: the smoke test and the queries.
filter='core.smoke.*:ser.ext.query.*:ser.nv.query.*:ser.query.*'
"$suite" --list --filter "$filter" > "$tmp/selected"

# --- fault injection: one batch for every case, so each fault must restart it --------------------------
SER_FAULT_INJECT='core.smoke.single_triangle=crash,ser.ext.query.extension.spec_version=hang,ser.nv.query.feature.device_creation=device_lost' \
  "$suite" --filter "$filter" --timeout 2 --retries 0 --batch-size 1000 --results "$tmp/faults.jsonl" \
  --json "$tmp/faults.json" > "$tmp/faults.out" 2>&1
rc=$?
[ "$rc" = 1 ] && ok "faults: exit 1" || bad "faults: exit $rc, wanted 1"
check "crash: recorded with the signal" "$tmp/faults.jsonl" \
  '"message":"the process was killed by signal 6 \(Aborted\)","name":"core.smoke.single_triangle","output":"fault injection: aborting in core.smoke.single_triangle\\n"'
check "crash: status Crash" "$tmp/faults.jsonl" '"name":"core.smoke.single_triangle".*"status":"Crash"'
check "hang: recorded as Timeout with its output" "$tmp/faults.jsonl" \
  '"message":"no progress within 2 s: the process was killed","name":"ser.ext.query.extension.spec_version","output":"fault injection: hanging in ser.ext.query.extension.spec_version\\n".*"status":"Timeout"'
check "device lost: recorded as Crash" "$tmp/faults.jsonl" \
  '"message":"device lost: vkQueueSubmit returned VK_ERROR_DEVICE_LOST \(fault injection\)","name":"ser.nv.query.feature.device_creation".*"status":"Crash"'
if diff <(names "$tmp/faults.json") "$tmp/selected" > "$tmp/diff"; then ok "faults: the report holds every case once"
else bad "faults: the report's cases differ from the selection"; cat "$tmp/diff"; fi
check "faults: the others ran (a fresh child after the device loss; SER emulated on lavapipe)" "$tmp/faults.jsonl" \
  '"name":"ser.nv.query.property.reordering_hint".*"status":"Pass"'
check "faults: summary counts" "$tmp/faults.out" '^[0-9]+ passed, 3 failed, [0-9]+ skipped$'
check "faults: new failures listed" "$tmp/faults.out" '^  ser.ext.query.extension.spec_version: Timeout \(baseline: no failure\)$'

# --- kill the runner mid-run, then resume -----------------------------------------------------------
# A case in the middle hangs (a long timeout keeps the runner waiting there); the runner is killed with
# SIGKILL once the cases before it are in the results file.
hang=ser.ext.query.property.reordering_hint
before=$(( $(grep -n -x "$hang" "$tmp/selected" | cut -d: -f1) - 1 ))
mark=ser-resume-test-$$
SER_TEST_MARK=$mark SER_FAULT_INJECT="$hang=hang" "$suite" --filter "$filter" --timeout 600 \
  --results "$tmp/resume.jsonl" > "$tmp/killed.out" 2>&1 &
runner=$!
for _ in $(seq 200); do
  [ "$(grep -c '"type":"case"' "$tmp/resume.jsonl" 2>/dev/null)" -ge "$before" ] 2>/dev/null && break
  sleep 0.1
done
sleep 0.3
kill -9 "$runner"; wait "$runner" 2>/dev/null
sleep 0.3
# Its children die with it (PR_SET_PDEATHSIG): nothing of the killed run may still be running.
left=$(grep -l "SER_TEST_MARK=$mark" /proc/[0-9]*/environ 2>/dev/null | wc -l)
[ "$left" = 0 ] && ok "kill: no child outlives the runner" || bad "kill: $left process(es) of the killed run remain"
done=$(grep -c '"type":"case"' "$tmp/resume.jsonl")
[ "$done" = "$before" ] && ok "kill: the $before cases before the hang are in the results file" ||
  bad "kill: $done case records, wanted $before"
"$suite" --filter "$filter" --resume "$tmp/resume.jsonl" --json "$tmp/resumed.json" > "$tmp/resume.out" 2>&1
rc=$?
[ "$rc" = 0 ] && ok "resume: exit 0" || { bad "resume: exit $rc, wanted 0"; cat "$tmp/resume.out"; }
check "resume: says what was done" "$tmp/resume.out" "^resuming $tmp/resume.jsonl: $before of $(wc -l < "$tmp/selected") cases already done$"
if diff <(names "$tmp/resume.jsonl") "$tmp/selected" > "$tmp/diff"; then ok "resume: every case once in the results file"
else bad "resume: the results file's cases differ from the selection"; cat "$tmp/diff"; fi
if diff <(names "$tmp/resumed.json") "$tmp/selected" > "$tmp/diff"; then ok "resume: the report holds every case"
else bad "resume: the report's cases differ"; cat "$tmp/diff"; fi

# A run killed while writing leaves an incomplete last line: resume drops it and carries on.
head -n 3 "$tmp/resume.jsonl" > "$tmp/cut.jsonl"; printf '{"type":"case","attempt":0,"na' >> "$tmp/cut.jsonl"
"$suite" --filter "$filter" --resume "$tmp/cut.jsonl" > "$tmp/cut.out" 2>&1
rc=$?
[ "$rc" = 0 ] && ok "resume after a cut line: exit 0" || bad "resume after a cut line: exit $rc"
check "resume after a cut line: warns" "$tmp/cut.out" \
  "^ser-suite: warning: $tmp/cut.jsonl:4: ignoring an incomplete last line \\(the run was stopped while writing it\\)$"
if diff <(names "$tmp/cut.jsonl") "$tmp/selected" > /dev/null; then ok "resume after a cut line: every case once"
else bad "resume after a cut line: cases differ"; fi

# Resuming with another selection is refused: the file would mix two runs.
"$suite" --filter 'core.*' --resume "$tmp/resume.jsonl" > "$tmp/other.out" 2>&1
rc=$?
[ "$rc" = 5 ] && ok "resume with another selection: exit 5" || bad "resume with another selection: exit $rc, wanted 5"
check "resume with another selection: says so" "$tmp/other.out" \
  "^ser-suite: error: $tmp/resume.jsonl:1: the run it holds selected \\{\"cases\":$(wc -l < "$tmp/selected"),"

# --- two full runs give the same results apart from timings -----------------------------------------
strip() { sed -E 's/"(seconds|wall_seconds)": ?[-0-9.e+]+,?//g' "$1" | grep -v '^ *$' | sort; }
for run in 1 2; do
  "$suite" --jobs 2 --retries 0 --results "$tmp/full$run.jsonl" --json "$tmp/full$run.json" > "$tmp/full$run.out" 2>&1
done
if diff <(strip "$tmp/full1.json") <(strip "$tmp/full2.json") > "$tmp/diff" &&
   diff <(strip "$tmp/full1.jsonl") <(strip "$tmp/full2.jsonl") >> "$tmp/diff"; then
  ok "two full runs: identical apart from timings ($(names "$tmp/full1.json" | wc -l) cases)"
else
  bad "two full runs differ"; head -40 "$tmp/diff"
fi

finish
