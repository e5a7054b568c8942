#!/usr/bin/env bash
# ser-mutate selects its cases as ser-suite does (runner/selection.h) and exits with ser-suite's statuses
# (runner/exit_codes.h): a filter matching nothing is 4 with the same message, a caselist naming no case is 5
# at its line, bad usage is 2, and a caselist without --tier names its cases exactly (tier full).
set -u
mutate=$1
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
source "$(dirname "$0")/../../runner/tests/lib/checks.sh"
expect "unknown flag exits 2" 2 "^ser-mutate: .*--no-such-flag" "$mutate" --no-such-flag
expect "--timeout 0 exits 2" 2 "--timeout: Value 0 not in range" "$mutate" --timeout 0
expect "a filter matching nothing exits 4, as ser-suite says it" 4 "^ser-mutate: no case matches --filter 'nothing.here' in tier default \(" \
  "$mutate" --filter nothing.here
printf 'core.smoke.single_triangle\nno.such.case\n' > "$tmp/bad.txt"
expect "a caselist naming no case exits 5 at its line" 5 "bad.txt:2: no case is named 'no.such.case'" \
  "$mutate" --caselist "$tmp/bad.txt"
# A caselist names its cases exactly: a full-tier case (NotSupported here, so nothing passes) is taken
# without --tier, and --tier narrows the list.
printf 'ser.nv.trace.ray_t_max.closest_hit.extreme_values\n' > "$tmp/full.txt"
expect "a caselist without --tier takes its full-tier case" 4 "^ser-mutate on .*, tier full, cases '\\*'" \
  "$mutate" --caselist "$tmp/full.txt"
expect "--tier narrows a caselist" 4 "in tier default with --caselist" "$mutate" --caselist "$tmp/full.txt" --tier default
printf 'scene.any_hit_accept\n' > "$tmp/scene.txt"
expect "the caselist's cases run" 0 "^1 cases pass unmutated" \
  "$mutate" --caselist "$tmp/scene.txt" --operators 'builtin.t*' --list
finish
