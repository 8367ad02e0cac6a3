#!/usr/bin/env bash
# A throwaway PostgreSQL cluster on loopback for the history tests (ctest's pg.start / pg.stop
# fixture, and PrivatePgCluster for the tests that kill their server).
#   pg_cluster.sh start DIR     initdb + start on a free 127.0.0.1 port; writes DIR/conninfo, port, bindir,
#                               datadir, runas. No server binaries: says so and exits 0 without conninfo
#                               (the tests skip), except under CI=true (exit 1: CI must run them).
#   pg_cluster.sh stop DIR      stops it (fast, then immediate, then SIGKILL) and removes the data and DIR's
#                               files; exits 0 when nothing runs, also after a start that failed half way.
#   pg_cluster.sh kill DIR      SIGKILLs the postmaster and its children: clients see their connection drop.
#   pg_cluster.sh restart DIR   starts it again on the same port and data (crash recovery after kill).
# The data and the unix socket live in a mktemp folder under /tmp: the build tree may be neither writable
# by the unprivileged user nor short enough for a socket path. As root the server runs as nobody, since
# initdb and postgres refuse root.
set -uo pipefail

usage() { echo "usage: pg_cluster.sh start|stop|kill|restart DIR" >&2; exit 2; }
[ $# -eq 2 ] || usage
action=$1
dir=$(realpath -m "$2")
# The server's owner may not be allowed into the caller's working folder (pg_ctl and initdb complain).
cd / || exit 1
state_files=(conninfo port bindir datadir runas)

say() { echo "pg_cluster: $*"; }
fail() { echo "pg_cluster: $*" >&2; exit 1; }

# Runs a command as the cluster's owner ($runas: "" for the current user).
as_owner() {
  if [ -n "${runas:-}" ]; then
    setpriv --reuid="$(id -u "$runas")" --regid="$(id -g "$runas")" --clear-groups -- "$@"
  else
    "$@"
  fi
}

find_bindir() {
  local candidates=()
  if [ -n "${INSWB_PG_BIN:-}" ]; then
    candidates=("$INSWB_PG_BIN")
  else
    candidates=(/usr/lib/postgresql/15/bin)
    if command -v pg_config >/dev/null 2>&1; then candidates+=("$(pg_config --bindir)"); fi
  fi
  local d
  for d in "${candidates[@]}"; do
    if [ -x "$d/initdb" ] && [ -x "$d/pg_ctl" ] && [ -x "$d/postgres" ]; then
      echo "$d"
      return 0
    fi
  done
  return 1
}

free_port() {
  python3 -c 'import socket; s = socket.socket(); s.bind(("127.0.0.1", 0)); print(s.getsockname()[1])' 2>/dev/null ||
    echo $((20000 + RANDOM % 40000))
}

load_state() {
  datadir=$(cat "$dir/datadir" 2>/dev/null || true)
  bindir=$(cat "$dir/bindir" 2>/dev/null || true)
  runas=$(cat "$dir/runas" 2>/dev/null || true)
  port=$(cat "$dir/port" 2>/dev/null || true)
}

# A zombie counts as gone: here pid 1 may take a while to reap the orphans of a killed postmaster.
alive() {
  local pid=$1 state
  [ -d /proc/self ] || { kill -0 "$pid" 2>/dev/null; return; }
  state=$(sed -E 's/^.*\) ([A-Za-z]).*$/\1/' "/proc/$pid/stat" 2>/dev/null)
  [ -n "$state" ] && [ "$state" != Z ]
}

# The postmaster's pid when it is alive, else nothing.
postmaster_pid() {
  local pid
  pid=$(head -n 1 "$datadir/postmaster.pid" 2>/dev/null || true)
  if [[ "$pid" =~ ^[0-9]+$ ]] && alive "$pid"; then echo "$pid"; fi
}

wait_gone() {  # pid...: up to 10 s
  local pid left
  for _ in $(seq 100); do
    left=0
    for pid in "$@"; do alive "$pid" && left=1; done
    [ $left -eq 1 ] || return 0
    sleep 0.1
  done
  return 1
}

kill_server() {  # SIGKILL the postmaster and its children, frozen first so it forks no new one meanwhile
  local pid children
  pid=$(postmaster_pid)
  [ -n "$pid" ] || return 0
  kill -STOP "$pid" 2>/dev/null || true
  # /proc first: minimal images (Debian's docker image) have no procps.
  children=$(cat /proc/"$pid"/task/*/children 2>/dev/null || ps -o pid= --ppid "$pid" 2>/dev/null)
  children=$(echo "$children" | tr -s ' \n' ' ')
  # shellcheck disable=SC2086
  kill -KILL "$pid" $children 2>/dev/null || true
  # shellcheck disable=SC2086
  wait_gone "$pid" $children
}

# A killed postmaster leaves its 56-byte System V interlock segment behind (line 7 of postmaster.pid: key
# and id); only a later postmaster on the same data would reclaim it, and the data is about to go.
drop_orphan_shmem() {
  local shmid nattch
  shmid=$(sed -n 7p "$datadir/postmaster.pid" 2>/dev/null | awk '{print $2}')
  [[ "$shmid" =~ ^[0-9]+$ ]] || return 0
  nattch=$(ipcs -m 2>/dev/null | awk -v id="$shmid" '$2 == id {print $6}')
  if [ "$nattch" = 0 ]; then ipcrm -m "$shmid" 2>/dev/null || true; fi
}

do_stop() {
  load_state
  if [ -n "$datadir" ] && [ -n "$(postmaster_pid)" ]; then
    as_owner "$bindir/pg_ctl" stop -D "$datadir" -m fast -w -t 30 >/dev/null 2>&1 ||
      as_owner "$bindir/pg_ctl" stop -D "$datadir" -m immediate -w -t 30 >/dev/null 2>&1 ||
      kill_server
    [ -z "$(postmaster_pid)" ] || fail "the server of $datadir does not stop"
  fi
  drop_orphan_shmem
  # Only ever remove a folder this script made (mktemp's pattern below).
  local root
  root=$(dirname "${datadir:-/nonexistent}")
  if [[ "$(basename "$root")" == inswb-pg.* ]]; then rm -rf "$root"; fi
  local f
  for f in "${state_files[@]}"; do rm -f "$dir/$f"; done
  rmdir "$dir" 2>/dev/null || true
  return 0
}

# After kill the lock files name a dead postmaster, maybe a zombie that pid 1 reaps seconds later (~2 s
# here): postgres takes a zombie for a live server ("lock file already exists"), so they go. Its shared
# memory needs no care: a dead process holds none, and postgres reclaims an unattached segment.
clear_stale_lock() {
  local pid
  pid=$(head -n 1 "$datadir/postmaster.pid" 2>/dev/null || true)
  [[ "$pid" =~ ^[0-9]+$ ]] || return 0
  alive "$pid" && return 0
  rm -f "$datadir/postmaster.pid" "$(dirname "$datadir")"/socket/.s.PGSQL.*.lock
}

# Starts the server of $datadir on $port; returns 3 when the port is taken (the caller picks another).
start_server() {
  local root log
  root=$(dirname "$datadir")
  log="$root/postgres.log"
  clear_stale_lock
  : >"$log"
  [ -z "$runas" ] || chown "$runas" "$log"
  local options="-c listen_addresses=127.0.0.1 -p $port -k $root/socket -c fsync=off -c max_connections=100"
  if as_owner "$bindir/pg_ctl" start -D "$datadir" -w -t 60 -l "$log" -o "$options" >"$root/pg_ctl.out" 2>&1; then
    return 0
  fi
  if grep -q 'could not bind\|Address already in use\|could not create any TCP/IP sockets' "$log"; then return 3; fi
  echo "pg_cluster: the server did not start on 127.0.0.1:$port; pg_ctl and the server's log said:" >&2
  tail -n 20 "$root/pg_ctl.out" "$log" >&2
  return 1
}

do_start() {
  do_stop
  if ! bindir=$(find_bindir); then
    local install="(scripts/setup.sh installs postgresql)"
    if [ "${CI:-}" = true ]; then
      fail "no PostgreSQL server binaries (initdb) under CI=true, where the PostgreSQL history tests must run $install"
    fi
    say "no PostgreSQL server binaries (initdb): the PostgreSQL history tests will skip $install"
    exit 0
  fi
  runas=""
  if [ "$(id -u)" -eq 0 ]; then runas=nobody; fi
  mkdir -p "$dir" || fail "cannot create $dir"
  local root
  root=$(mktemp -d /tmp/inswb-pg.XXXXXXXX) || fail "cannot create a folder under /tmp"
  datadir="$root/data"
  # Written first, so that stop cleans up after a start that fails from here on.
  echo "$datadir" >"$dir/datadir"
  echo "$bindir" >"$dir/bindir"
  echo "$runas" >"$dir/runas"
  mkdir "$root/socket"
  [ -z "$runas" ] || chown -R "$runas:$(id -gn "$runas")" "$root"
  if ! as_owner "$bindir/initdb" -D "$datadir" -U inswb_admin --auth=trust --encoding=UTF8 --no-locale --no-sync \
    >"$root/initdb.log" 2>&1; then
    cat "$root/initdb.log" >&2
    do_stop
    fail "initdb failed"
  fi
  # Only the admin is trusted; any other role gives its password (the tests check it never leaks).
  cat >"$datadir/pg_hba.conf" <<'EOF'
local all inswb_admin                trust
host  all inswb_admin 127.0.0.1/32   trust
host  all all         127.0.0.1/32   scram-sha-256
EOF
  local rc
  for _ in 1 2 3 4 5; do
    port=$(free_port)
    start_server
    rc=$?
    [ $rc -eq 3 ] || break
    say "127.0.0.1:$port was taken, trying another port"
  done
  if [ $rc -ne 0 ]; then
    do_stop
    fail "could not start PostgreSQL from $bindir"
  fi
  echo "$port" >"$dir/port"
  echo "host=127.0.0.1 port=$port user=inswb_admin dbname=postgres" >"$dir/conninfo"
  local version
  version=$("$bindir/postgres" --version | sed -E 's/^[^)]*\) *([^ ]+).*/\1/')
  say "PostgreSQL $version on 127.0.0.1:$port ($datadir)"
}

do_restart() {
  load_state
  if [ -z "$datadir" ] || [ ! -d "$datadir" ] || [ -z "$port" ]; then fail "no cluster in $dir to restart"; fi
  if [ -n "$(postmaster_pid)" ]; then as_owner "$bindir/pg_ctl" stop -D "$datadir" -m fast -w -t 30 >/dev/null 2>&1; fi
  start_server || fail "could not restart the server on 127.0.0.1:$port"
  say "restarted on 127.0.0.1:$port ($datadir)"
}

case "$action" in
  start) do_start ;;
  stop) do_stop ;;
  kill)
    load_state
    [ -n "$datadir" ] || fail "no cluster in $dir"
    kill_server || fail "the server of $datadir survived SIGKILL"
    ;;
  restart) do_restart ;;
  *) usage ;;
esac
