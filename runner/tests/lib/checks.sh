# The checks of the shell tests (runner/tests/*.sh, tools/mutate/*_test.sh), sourced by each: a check prints
# "ok   NAME" or "FAIL NAME: why" (with the output or file that lacks what was wanted) and counts the
# failures; `finish`, last, exits 1 when any failed.
fails=0
ok() { echo "ok   $1"; }
bad() { echo "FAIL $1"; fails=$((fails + 1)); }
expect() {  # expect NAME WANTED_STATUS PATTERN CMD...: runs CMD, checks its exit status and output
  local name=$1 want=$2 pattern=$3; shift 3
  local out rc
  out=$("$@" 2>&1); rc=$?
  if [ "$rc" != "$want" ]; then bad "$name: exit $rc, wanted $want"; echo "$out" | tail -20; return; fi
  if ! grep -qE -- "$pattern" <<<"$out"; then bad "$name: output lacks /$pattern/"; echo "$out" | tail -20; return; fi
  ok "$name"
}
check() {  # check NAME FILE PATTERN: FILE holds a line matching the extended regex PATTERN
  if grep -qE -- "$3" "$2"; then ok "$1"; else bad "$1: $2 lacks /$3/"; head -c 3000 "$2"; echo; fi
}
# The case names a --json document or results file holds, sorted.
names() { grep -oE '"name": ?"[a-z0-9_.]+"' "$1" | sed -E 's/.*"([a-z0-9_.]+)"$/\1/' | sort; }
finish() { [ "$fails" = 0 ] || { echo "$fails check(s) failed"; exit 1; }; }
