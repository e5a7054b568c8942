#!/usr/bin/env bash
# A missing or stale expected/ file fails only the cases that read it: every command still works, the case
# list is the same, other scenes' cases pass, and the scene's own cases (scene.<name> and the hit-object
# families on it) fail naming the file and what to run.
set -u
suite=$1
source "$(dirname "$0")/lib/checks.sh"
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
cp "$(dirname "$0")/../../expected/"*.jsonl "$tmp/"
rm "$tmp/misses.jsonl"
sed -i '1s/"fingerprint":"[0-9a-f]*"/"fingerprint":"0000000000000000"/' "$tmp/aabb_spheres.jsonl"
broken() { env SER_EXPECTED_DIR="$tmp" "$suite" "$@"; }

"$suite" --list --tier full > "$tmp/list.want"
if broken --list --tier full > "$tmp/list.got" && cmp -s "$tmp/list.want" "$tmp/list.got"; then
  ok "--list is unchanged without misses.jsonl and with a stale aabb_spheres.jsonl ($(wc -l < "$tmp/list.got") cases)"
else
  bad "--list with a missing and a stale file differs or fails"; diff "$tmp/list.want" "$tmp/list.got" | head
fi

cases='scene.misses:ser.ext.trace.is_hit.raygen.misses:scene.aabb_spheres:ser.nv.record_hit.execute.raygen.aabb_spheres'
cases="$cases:scene.single_triangle:ser.ext.trace.is_hit.raygen.single_triangle"
broken --filter "$cases" > "$tmp/run.txt" 2>&1
rc=$?
[ "$rc" = 1 ] && ok "the run ends, exit 1 (failures)" || bad "the run exits $rc, wanted 1"
check "two cases of other scenes pass" "$tmp/run.txt" "^2 passed, 4 failed, 0 skipped$"
check "scene.single_triangle passes" "$tmp/run.txt" "^Pass +scene\.single_triangle "
for c in scene.misses ser.ext.trace.is_hit.raygen.misses; do
  if grep -A1 -E "^Fail +$c " "$tmp/run.txt" | grep -qF "no expected results: $tmp/misses.jsonl: missing; run runner/expected"; then
    ok "$c fails: misses.jsonl missing"
  else
    bad "$c does not fail naming the missing file"; cat "$tmp/run.txt"
  fi
done
for c in scene.aabb_spheres ser.nv.record_hit.execute.raygen.aabb_spheres; do
  stale="$tmp/aabb_spheres.jsonl:1: generated for a different version of scene aabb_spheres; run runner/expected"
  if grep -A1 -E "^Fail +$c " "$tmp/run.txt" | grep -qF "no expected results: $stale"; then
    ok "$c fails: aabb_spheres.jsonl stale"
  else
    bad "$c does not fail naming the stale file"; cat "$tmp/run.txt"
  fi
done
finish
