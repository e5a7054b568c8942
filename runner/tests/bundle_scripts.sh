#!/usr/bin/env bash
# The bundle's `all` and `differential` (runner/lib/bundle_all.sh, bundle_differential.sh; issue 27, item 8)
# exited 0 whatever their steps did: an OUTDIR that is a file, /dev/full or unwritable, a bogus or missing
# VK_DRIVER_FILES. Now a bad OUTDIR stops them at once (exit 2) and a failed step makes them exit 1, listing it.
# A bundle's layout is made here around this build's ser-suite (the real archive: runner/tests/host/bundle.sh).
set -u
suite=$1
src=$(cd "$(dirname "$0")/../.." && pwd)
source "$(dirname "$0")/lib/checks.sh"
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
b=$tmp/bundle
mkdir -p "$b"
cp "$src/runner/lib/bundle_all.sh" "$b/all"; cp "$src/runner/lib/bundle_differential.sh" "$b/differential"
cp "$src/runner/lib/bundle_step.sh" "$b/step.sh"
printf '#!/bin/sh\nexec %q "$@"\n' "$suite" > "$b/run"
# Stand-ins for the benchmark (exit BENCH_RC, natively BENCH_NATIVE_RC) and ser-mutate (sleeps MUTATE_SLEEP s).
cat > "$b/bench" <<'SH'
#!/bin/sh
echo bench "$@"
case " $* " in *" --ser-emulation=off "*) exit "${BENCH_NATIVE_RC:-0}" ;; esac
exit "${BENCH_RC:-0}"
SH
printf '#!/bin/sh\necho mutate "$@"; sleep "${MUTATE_SLEEP:-0}"\n' > "$b/mutate"
chmod +x "$b"/*
small() {  # the steps on a few cases, quickly
  env ALL_TIER=smoke ALL_FILTER='core.smoke.*' ALL_ISOLATE=0 ALL_STARTUP=60 ALL_SUITE=60 ALL_MUTATE=10 ALL_FUZZ_SEEDS=1:20 \
    DIFF_TIER=smoke DIFF_FILTER='core.smoke.*' DIFF_SUITE=60 DIFF_BENCH=10 "$@"
}

for script in all differential; do
  : > "$tmp/afile"
  for dir in "$tmp/afile" /dev/full /proc/version/x "$tmp/afile/sub"; do
    expect "$script OUTDIR=$dir: refused at once, exit 2" 2 "error: OUTDIR $dir (is not a directory|cannot be written)" \
      small timeout 20 "$b/$script" "$dir"
  done
  expect "$script: every step ends well, exit 0" 0 "^== every step ended well" small "$b/$script" "$tmp/$script-ok"
  expect "$script: a bogus VK_DRIVER_FILES fails its steps, exit 1" 1 "^== failed: .*(startup|native) \\(exit 3\\)" \
    small env VK_DRIVER_FILES=/nonexistent/icd.json "$b/$script" "$tmp/$script-nodriver"
  expect "$script: VK_DRIVER_FILES naming a file that is no manifest, exit 1" 1 "^== failed:" \
    small env VK_DRIVER_FILES="$tmp/afile" "$b/$script" "$tmp/$script-bogus"
done
expect "all: a failing benchmark, exit 1" 1 "^== failed: bench \\(exit 5\\);" small env BENCH_RC=5 "$b/all" "$tmp/bench-fails"
expect "all: a step stopped by its cap is named" 1 "mutate \\(stopped by its cap of 1 s\\)" \
  small env ALL_MUTATE=1 MUTATE_SLEEP=10 "$b/all" "$tmp/capped"
expect "differential: the native benchmark may find no SER (exit 4)" 0 "^== every step ended well" \
  small env BENCH_NATIVE_RC=4 DIFF_SUITE=0 "$b/differential" "$tmp/nosers"
finish
