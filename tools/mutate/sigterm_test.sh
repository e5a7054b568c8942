#!/usr/bin/env bash
# ser-mutate stopped by SIGTERM (a CI job's time limit): the mutants running end, no other starts, the
# scores of those that ran are printed and written to --json (as a sample of the candidates, which run in a
# random order), and the exit status is 128 + 15. The signal comes once a mutant has been killed (not at a
# fixed time: discovery takes longer on a loaded machine), while most are still to run.
set -u
mutate=$1
out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT
"$mutate" --tier smoke --operators 'builtin.*,float.*' --json "$out/m.json" > "$out/log" 2>&1 &
pid=$!
for _ in $(seq 600); do grep -q '^\[[0-9]*\] killed' "$out/log" && break; kill -0 "$pid" 2>/dev/null || break; sleep 0.1; done
kill -TERM "$pid"
wait "$pid"
rc=$?
fail() { echo "FAIL $*"; cat "$out/log"; exit 1; }
[ "$rc" = 143 ] || fail "exit $rc, wanted 143"
grep -q "^stopped by signal 15: [1-9][0-9]* of the [0-9]* candidate sites not examined" "$out/log" || fail "no 'stopped by signal' line"
grep -q '"sampled": true' "$out/m.json" || fail "the JSON does not say it is a sample"
grep -q '"outcome": "killed"' "$out/m.json" || fail "the JSON has no mutant that ran"
echo "ok   SIGTERM: $(grep -c '"outcome": "killed"' "$out/m.json") mutants killed before the stop, scores written"
