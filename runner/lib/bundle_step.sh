# Sourced by the bundle's `all` and `differential` (as step.sh): step NAME CAP COMMAND... runs COMMAND
# under a time cap of CAP seconds (0 skips it; SIGKILL 30 s after the SIGTERM), its output in $out/NAME.log,
# then prints its exit status and time, its Fail/Crash/Timeout lines and the last $tail_lines lines of its log.
step() {
  name=$1 cap=$2; shift 2
  [ "$cap" = 0 ] && return
  start=$(date +%s)
  timeout -k 30 "$cap" "$@" > "$out/$name.log" 2>&1
  echo "== $name: exit $?, $(( $(date +%s) - start )) s (cap $cap s)"
  grep -E "^(Fail|Crash|Timeout) +[a-z]" "$out/$name.log" | head -40
  tail -n "${tail_lines:-15}" "$out/$name.log"
}
