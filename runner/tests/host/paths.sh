#!/usr/bin/env bash
# Issue 16 item 14: the paths a user names to runner/run and runner/bench mean what they mean on this host,
# also where the build lives in a forky root (only the checkout is inside it). Run by runner/test on the
# host, after ctest: ctest itself runs inside the root, where this cannot be seen.
# Usage: runner/tests/host/paths.sh   (needs a build: runner/setup)
top=$(cd "$(dirname "$0")/../../.." && pwd)
source "$top/runner/tests/lib/checks.sh"
tmp=$(mktemp -d /tmp/ser-host-paths.XXXXXX)
trap 'rm -rf "$tmp"' EXIT
mkdir -p "$tmp/sub"
run=$top/runner/run
smoke='core.smoke.*'
ser_case=$("$run" --list --tier smoke | grep -m1 '^ser\.ext\.trace\.is_hit\.raygen\.')

expect "a --json in a host folder is written there" 0 "" "$run" --filter "$smoke" --json "$tmp/sub/x.json"
check "the --json file holds the case" "$tmp/sub/x.json" '"core\.smoke\.'
expect "--junit, --html and --results in a host folder" 0 "" \
  "$run" --filter "$smoke" --junit "$tmp/sub/x.xml" --html "$tmp/sub/x.html" --results "$tmp/sub/r.jsonl"
for f in x.xml x.html r.jsonl; do
  if [ -s "$tmp/sub/$f" ]; then ok "$f written on the host"; else bad "$f written on the host: missing"; fi
done
expect "--merge reads the host's results file" 0 "" "$run" --merge "$tmp/sub/r.jsonl" --json "$tmp/merged.json"
check "the merge holds the case" "$tmp/merged.json" '"core\.smoke\.'
printf '%s\n' "$ser_case" > "$tmp/caselist.txt"
expect "--caselist reads the host's file; the SER case runs through the emulation layer" 0 "" \
  "$run" --caselist "$tmp/caselist.txt" --json "$tmp/ser.json"
check "the SER case passed (not NotSupported: the layer was found)" "$tmp/ser.json" '"status": ?"Pass"'
expect "the isolating mode's children start the same way" 0 "" \
  "$run" --caselist "$tmp/caselist.txt" --isolate --json "$tmp/isolated.json"
check "the isolated SER case passed" "$tmp/isolated.json" '"status": ?"Pass"'
expect "a host folder that does not exist is refused at once" 5 "" "$run" --filter "$smoke" --json "$tmp/none/x.json"
expect "runner/bench --json in a host folder" 0 "" "$top/runner/bench" --json "$tmp/sub/bench.json" --sizes 4096 --repeats 1 --warmup 0
if [ -s "$tmp/sub/bench.json" ]; then ok "bench.json written on the host"; else bad "bench.json written on the host: missing"; fi
finish
