#!/usr/bin/env bash
# The fuzzer's file flags: --fuzz-replay refuses a file that holds no program (missing, a directory, malformed,
# truncated) with its line and exit 5, and replays a good one compiled and interpreted in both dialects (EXT also
# with ray queries); --fuzz-minimise refuses a directory it cannot make. A written program reads back (framework tests pin the
# format; this pins what the runner does with it).
set -u
suite=$1
source "$(dirname "$0")/lib/checks.sh"
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
expect "--fuzz-replay of a missing file, exit 5" 5 "cannot read $tmp/none.program" "$suite" --fuzz-replay "$tmp/none.program"
expect "--fuzz-replay of a directory, exit 5" 5 "is a directory" "$suite" --fuzz-replay "$tmp"
printf 'garbage\n' >"$tmp/bad.program"
expect "--fuzz-replay of text that is no program, exit 5" 5 "line 1: not a fuzz program" "$suite" --fuzz-replay "$tmp/bad.program"
printf 'ser-fuzz-program 1\nprogram seed=1 objects=2 rays_per_lane=1 words_per_lane=1 skips=0 p0=1 p1=2 pt0=3 pt1=4\ncontrol 0 0 0 0\nstmt op=77\n' \
  >"$tmp/op.program"
expect "--fuzz-replay of an unknown statement, exit 5 naming line 4" 5 "line 4: op 77 is beyond" "$suite" --fuzz-replay "$tmp/op.program"
printf 'ser-fuzz-program 1\nprogram seed=1 objects=2 rays_per_lane=1 words_per_lane=1 skips=0 p0=1 p1=2 pt0=3 pt1=4\ncontrol 0 0 0 0\nray 0 0 0 0 0 0 0 1065353216 1065353216 0 255 0 1 0\n' \
  >"$tmp/short.program"
expect "--fuzz-replay of a program without its 32 lanes' rays, exit 5" 5 "expected ray 1" "$suite" --fuzz-replay "$tmp/short.program"
# An empty program: every lane records nothing and writes nothing; it passes both ways in both dialects.
{
  printf 'ser-fuzz-program 1\nprogram seed=7 objects=1 rays_per_lane=0 words_per_lane=1 skips=0 p0=1 p1=2 pt0=3 pt1=4\ncontrol 0 0 0 0\n'
  printf 'stmt op=0 object=0 payload=0 getter=0 reorder=3 hint=0 hint_value=0 bits=0 value=0 literal=0 flags=0 cull=255 offset=0 stride=1 miss=0 ray=0 word=0 cond=0 cond_a=0 cond_b=0 count=0 divergent=0 body_rays=0 body_words=0\n'
  for i in $(seq 0 31); do printf 'ray %d 0 0 0 0 0 0 1065353216 1065353216 0 255 0 1 0\n' "$i"; done
} >"$tmp/empty.program"
expect "--fuzz-replay of a good program runs 5 cases" 0 "5 passed, 0 failed" "$suite" --fuzz-replay "$tmp/empty.program"
expect "--fuzz-minimise into a path below a file, exit 5" 5 "not a directory that can be made" \
  "$suite" --fuzz-minimise "$tmp/bad.program/x" --fuzz 1
finish
