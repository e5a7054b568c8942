#!/usr/bin/env bash
# ser-mutate stopped by SIGTERM (a CI job's time limit): the mutant running ends, the rest are "not_run",
# the scores of those that ran are printed and written to --json, and the exit status is 128 + 15.
set -u
mutate=$1
out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT
timeout --preserve-status -s TERM 8 "$mutate" --tier smoke --operators 'builtin.*' --json "$out/m.json" > "$out/log" 2>&1
rc=$?
fail() { echo "FAIL $*"; cat "$out/log"; exit 1; }
[ "$rc" = 143 ] || fail "exit $rc, wanted 143"
grep -q "^stopped by signal 15: [0-9]* mutants not run" "$out/log" || fail "no 'stopped by signal' line"
grep -q '"outcome": "not_run"' "$out/m.json" || fail "the JSON has no not_run mutant"
grep -q '"outcome": "killed"' "$out/m.json" || fail "the JSON has no mutant that ran"
echo "ok   SIGTERM: $(grep -c '"outcome": "not_run"' "$out/m.json") mutants not run, scores of the rest written"
