# Shared by the runner scripts: paths, logging with step timings, and running a command in the build
# environment (the host, or the forky root through chroot). Sourced, never run.
set -euo pipefail

SER_TOP=$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)
SER_CACHE_DIR=${SER_CACHE_DIR:-/var/cache/ser-suite}
SER_ROOT=$SER_CACHE_DIR/forky-root
SER_MIRROR=${SER_MIRROR:-http://deb.debian.org/debian}
SER_SUITE=forky
SER_BUILD=$SER_TOP/build
# Which environment the build lives in: "host" or the path of the forky root. Written by setup.
SER_ENV_FILE=$SER_BUILD/.ser-env

ser_log() { printf '[%s] %s\n' "$(basename "$0")" "$*" >&2; }
ser_die() { printf '[%s] error: %s\n' "$(basename "$0")" "$*" >&2; exit "${2:-1}"; }

# ser_step NAME CMD...: runs CMD, then prints how long it took. A failing step stops the script.
ser_step() {
  local name=$1; shift
  local t0=$SECONDS
  ser_log "$name ..."
  # The status is taken by hand: callers use `ser_step ... || handle`, which turns off errexit inside.
  local rc=0
  "$@" || rc=$?
  if [ "$rc" != 0 ]; then ser_log "$name: FAILED (exit $rc) after $((SECONDS - t0)) s"; return "$rc"; fi
  ser_log "$name: done in $((SECONDS - t0)) s"
}

# Variables that cross into the forky root; everything else is reset so runs are reproducible.
ser_passthrough_env() {
  local v
  for v in $(compgen -e); do
    case $v in
      VK_*|GTEST_*|SER_*|CI|TERM|COLUMNS|LLVMPIPE_*|LP_*|MESA_*) printf '%s=%s\0' "$v" "${!v}" ;;
    esac
  done
}

# ser_in_root CMD...: runs CMD inside the forky root with the checkout at the same path. A private mount
# namespace holds the mounts, so they vanish with the command whatever way it ends.
ser_in_root() {
  [ "$(id -u)" = 0 ] || ser_die "entering the forky root needs root (chroot); run as root"
  local -a envs=()
  mapfile -d '' envs < <(ser_passthrough_env)
  ser_run_or_exec unshare --mount --propagation private -- /bin/bash -euc '
    root=$1 top=$2; shift 2
    mount -t proc proc "$root/proc"
    mount --rbind /dev "$root/dev"
    mount --rbind /sys "$root/sys"
    mkdir -p "$root$top" "$root/tmp"
    mount --bind "$top" "$root$top"
    cp -L /etc/resolv.conf "$root/etc/resolv.conf" 2>/dev/null || true
    cd "$top"
    exec chroot "$root" /usr/bin/env -i PATH=/usr/local/sbin:/usr/local/bin:/usr/sbin:/usr/bin:/sbin:/bin \
      HOME=/root LANG=C.UTF-8 "$@"
  ' ser-root "$SER_ROOT" "$SER_TOP" "${envs[@]}" /bin/sh -c 'cd "$0" && exec "$@"' "$PWD" "$@"
}

# With SER_EXEC=1, the command replaces this shell instead of running as its child (runner/run): a signal
# to the wrapper then reaches the suite itself, and nothing is left running when the wrapper is killed
# (SIGKILL included), because wrapper and suite are one process. Every step inside ser_in_root execs too.
ser_run_or_exec() {
  if [ "${SER_EXEC:-}" = 1 ]; then exec "$@"; else "$@"; fi
}

# ser_in_env CMD...: runs CMD where the build lives (as recorded by setup).
ser_in_env() {
  [ -f "$SER_ENV_FILE" ] || ser_die "the suite is not built yet: run runner/setup first"
  local env; env=$(cat "$SER_ENV_FILE")
  if [ "$env" = host ]; then ser_run_or_exec "$@"; else SER_ROOT=$env ser_in_root "$@"; fi
}
