#!/bin/sh
# all OUTDIR: everything a device run of the bundle measures, in one go, for machines whose time is scarce
# (the H100 of README, "Drivers the suite has run on"). Steps, each with its own time cap (seconds, from the
# environment) and its log in OUTDIR: a start-up probe (one case: what a run costs before its cases), the
# suite (--tier full, validation on, --measure, JSON), the benchmark, the NV mutation run, and the isolating
# mode on the smoke tier. A step stopped by its cap still writes what it has: ser-suite handles SIGTERM by
# writing the results of the cases that ended, ser-mutate by printing and writing the scores of the mutants
# that ran (the one running is given 30 s to end before SIGKILL).
# Caps: ALL_STARTUP (15), ALL_SUITE (120), ALL_FUZZ (90), ALL_BENCH (60), ALL_MUTATE (330), ALL_ISOLATE (45); 0
# skips a step. Together they fit a 10-minute device call (the full suite took 31 s on the H100).
# ALL_FUZZ_SEEDS (1:20000): the generated programs interpreted natively (fuzz: NV where the driver has only NV) and
# through the emulation layer (fuzz_layer), each failing one minimised into OUTDIR/minimised.
# ALL_MUTATE_JOBS (12): the mutation run's worker processes.
# ALL_TIER (full) and ALL_MUTATE_TIER (full) pick the tiers, ALL_FILTER (*) narrows the suite.
# Exit status: 1 when a step failed (its exit status, or its cap stopped it: listed at the end), 2 when OUTDIR
# cannot hold the logs (checked first), else 0.
here=$(cd "$(dirname "$0")" && pwd)
# A hang costs a device visit the whole GPU timeout: 10 s here (the longest dispatch seen on the H100 is
# far below 1 s) instead of the default 60.
export SER_GPU_TIMEOUT_MS="${SER_GPU_TIMEOUT_MS:-10000}"
tail_lines=${ALL_TAIL:-15}
. "$here/step.sh"
open_outdir "${1:?usage: all OUTDIR}"
step startup "${ALL_STARTUP:-15}" "$here/run" --filter 'core.smoke.*' --validation=on
step suite "${ALL_SUITE:-120}" "$here/run" --tier "${ALL_TIER:-full}" --filter "${ALL_FILTER:-*}" --validation=on \
  --measure --json "$out/suite.json"
fuzz_cap=${ALL_FUZZ:-90}
step fuzz "$fuzz_cap" "$here/run" --fuzz "${ALL_FUZZ_SEEDS:-1:20000}" --filter 'ser.*.fuzz_vm.*' --validation=on \
  --fuzz-minimise "$out/minimised" --json "$out/fuzz.json"
step fuzz_layer "$fuzz_cap" "$here/run" --fuzz "${ALL_FUZZ_SEEDS:-1:20000}" --filter 'ser.*.fuzz_vm.*' --validation=on \
  --ser-emulation=on --fuzz-minimise "$out/minimised-layer" --json "$out/fuzz-layer.json"
step bench "${ALL_BENCH:-60}" "$here/bench" --json "$out/bench.json"
# The NV mutants, in ser-mutate's random order, by ALL_MUTATE_JOBS workers: none starts in the last 60 s of
# the cap, so the run ends by itself with a uniform sample of what fitted.
mutate_cap=${ALL_MUTATE:-330}
step mutate "$mutate_cap" "$here/mutate" --tier "${ALL_MUTATE_TIER:-full}" --filter 'ser.nv.*' \
  --modules '*DIALECT=NV*' --timeout 40 --jobs "${ALL_MUTATE_JOBS:-12}" --seconds $(( mutate_cap > 120 ? mutate_cap - 60 : 60 )) \
  --equivalent "$here/nv_equivalents.txt" --json "$out/mutate.json"
step isolate "${ALL_ISOLATE:-45}" "$here/run" --tier smoke --jobs 4 --validation=on --results "$out/isolate.jsonl" \
  --json "$out/isolate.json"
steps_end
