#!/usr/bin/env bash
# runner/compare-runs (issue 27, items 7 and 9): never green on partial data (disjoint case sets gave "0 cases in
# both runs; 0 differ" and exit 0; an incomplete run was compared as if whole), and bad input is exit 2 with a
# message, not a traceback (a case without "status", "message": null, /dev/zero) nor the "runs differ" exit 1
# (an unreadable file); --filter GLOB, as its usage shows it, works.
set -u
source "$(dirname "$0")/lib/checks.sh"
cmp=$(cd "$(dirname "$0")/.." && pwd)/compare-runs
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
doc() {  # doc FILE COMPLETE NAME:STATUS...: a --json document
  local f=$1 complete=$2; shift 2
  { echo '{"device": {}, "cases": ['
    local sep=""
    for c in "$@"; do printf '%s{"name": "%s", "status": "%s", "message": "m", "seconds": 0}' "$sep" "${c%%:*}" "${c#*:}"; sep=,; done
    echo "], \"summary\": {\"complete\": $complete}}"; } > "$f"
}
doc "$tmp/a.json" true ser.nv.x.a:Pass ser.nv.x.b:Pass core.c:Fail
doc "$tmp/same.json" true ser.nv.x.a:Pass ser.nv.x.b:Pass core.c:Fail
doc "$tmp/other.json" true ser.ext.y.a:Pass
doc "$tmp/fewer.json" true ser.nv.x.a:Pass
doc "$tmp/diff.json" true ser.nv.x.a:Pass ser.nv.x.b:Fail core.c:Fail
doc "$tmp/cut.json" false ser.nv.x.a:Pass ser.nv.x.b:Pass core.c:Fail
expect "the same cases and statuses: exit 0" 0 "^3 cases in both runs .*; 0 differ$" "$cmp" "$tmp/a.json" "$tmp/same.json"
expect "a status that differs: exit 1" 1 "^ser.nv.x.b: Pass -> Fail$" "$cmp" "$tmp/a.json" "$tmp/diff.json"
expect "disjoint case sets: exit 1, the one-sided cases listed" 1 "^1 cases only in $tmp/other.json:$" "$cmp" "$tmp/a.json" "$tmp/other.json"
expect "cases in one run only: exit 1" 1 "^2 cases only in $tmp/a.json:$" "$cmp" "$tmp/a.json" "$tmp/fewer.json"
expect "an incomplete run: exit 1, said so" 1 "^$tmp/cut.json is incomplete" "$cmp" "$tmp/a.json" "$tmp/cut.json"
expect "--filter GLOB (two arguments)" 0 "^1 cases in both runs .*; 0 differ$" "$cmp" "$tmp/a.json" "$tmp/diff.json" --filter 'core.*'
expect "--filter=GLOB" 1 "^1 cases in both runs" "$cmp" "$tmp/a.json" "$tmp/diff.json" --filter='ser.nv.x.b'
expect "--filter GLOB before the files" 0 "^1 cases in both runs" "$cmp" --filter 'ser.nv.x.a' "$tmp/a.json" "$tmp/fewer.json"
# The three-way report of generated programs: seeds failing natively only, through the layer only, in both.
fuzz() {  # fuzz FILE STATUS "SEEDS": one interpreted batch whose message lists SEEDS as not passing
  printf '{"device": {}, "cases": [{"name": "ser.nv.fuzz_vm.seed_1.programs_1000", "status": "%s", "message": "1000 interpreted programs%s", "seconds": 0}], "summary": {"complete": true}}\n' \
    "$2" "${3:+\\nnot passing: seeds $3}" > "$1"
}
fuzz "$tmp/native.json" Fail "3 17 40"
fuzz "$tmp/layer.json" Fail "17 99"
fuzz "$tmp/clean.json" Pass ""
expect "generated programs: the seeds of each side and both" 0 "2 fail only in $tmp/native.json, 1 only in $tmp/layer.json, 1 in both" \
  "$cmp" "$tmp/native.json" "$tmp/layer.json"
expect "generated programs: the seeds named" 0 "2 programs fail only in $tmp/native.json: 3 40$" "$cmp" "$tmp/native.json" "$tmp/layer.json"
expect "generated programs against a clean run: exit 1, every seed named" 1 "3 programs fail only in $tmp/native.json: 3 17 40$" \
  "$cmp" "$tmp/native.json" "$tmp/clean.json"
expect "two empty runs: nothing compared, exit 1" 1 "no case to compare" "$cmp" "$tmp/a.json" "$tmp/other.json" --filter 'none*'

# --- input errors: exit 2, a message, no traceback -------------------------------------------------------
bad_input() {  # bad_input NAME PATTERN ARGS...
  local name=$1 pattern=$2; shift 2
  local out rc
  out=$(timeout 20 "$cmp" "$@" 2>&1); rc=$?
  if [ "$rc" = 2 ] && grep -qE -- "$pattern" <<<"$out" && ! grep -q Traceback <<<"$out"; then ok "$name"
  else bad "$name: exit $rc"; echo "$out" | tail -5; fi
}
sed 's/"status": "Pass", //' "$tmp/a.json" > "$tmp/nostatus.json"
sed 's/"message": "m"/"message": null/' "$tmp/a.json" > "$tmp/nullmsg.json"
bad_input "a file that does not exist" "compare-runs: $tmp/none.json: cannot read: No such file or directory" "$tmp/a.json" "$tmp/none.json"
bad_input "a directory" "compare-runs: $tmp: is a directory" "$tmp" "$tmp/a.json"
bad_input "a case without a status" "case 1 \\(ser.nv.x.a\\) has no \"status\" string" "$tmp/a.json" "$tmp/nostatus.json"
bad_input "\"message\": null" "case 1 \\(ser.nv.x.a\\) has no \"message\" string \\(got null\\)" "$tmp/a.json" "$tmp/nullmsg.json"
bad_input "/dev/zero" "/dev/zero: holds a NUL byte" "$tmp/a.json" /dev/zero
printf 'not json' > "$tmp/text.json"
bad_input "not JSON" "$tmp/text.json: not JSON" "$tmp/a.json" "$tmp/text.json"
echo '[1, 2]' > "$tmp/list.json"
bad_input "JSON but no --json file" "no \"cases\" list" "$tmp/a.json" "$tmp/list.json"
printf '{"cases": [{"name": "a\xff", "status": "Pass", "message": ""}]}' > "$tmp/latin.json"
bad_input "not UTF-8" "not UTF-8" "$tmp/a.json" "$tmp/latin.json"
bad_input "one file" "two --json files are needed, 1 given" "$tmp/a.json"
bad_input "--filter without its GLOB" "--filter needs a GLOB" "$tmp/a.json" "$tmp/same.json" --filter
bad_input "an unknown option" "unknown option --frobnicate" "$tmp/a.json" "$tmp/same.json" --frobnicate
finish
