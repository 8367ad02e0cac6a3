#!/usr/bin/env bash
# Recording into the history (docs/history.md "Scale"): sessions per second that one store takes from
# 1 and from 8 concurrent writers, SQLite and PostgreSQL side by side (tests/bench/history_bench.cpp).
#   SQLite       as inswb opens it: WAL, synchronous left at SQLite's default, FULL (the WAL synced at
#                every commit); a file in a fresh folder under /tmp.
#   PostgreSQL   a throwaway PostgreSQL 15 on loopback (tests/support/pg_cluster.sh), two passes:
#                fsync=off   as pg_cluster.sh runs it for the tests: nothing is forced to disk, so these
#                            figures are not those of a real server;
#                fsync=on    the same server restarted with fsync=on, PostgreSQL's default (with
#                            synchronous_commit=on): what a lab's server runs. A reload cannot turn it on:
#                            pg_cluster.sh sets fsync=off on the command line, which beats ALTER SYSTEM.
# The cluster is stopped on exit, also on failure or Ctrl-C.
# Usage: bash tests/bench/run_history_bench.sh   (INSWB_BUILD_DIR: the build folder, default build)
set -euo pipefail
cd "$(dirname "$0")/../.."
build="${INSWB_BUILD_DIR:-build}"
cmake --build "$build" --target inswb_history_bench >/dev/null
bench="$build/tests/inswb_history_bench"

work=$(mktemp -d /tmp/inswb-history-bench.XXXXXXXX)
cluster="$work/cluster"
cleanup() {
  bash tests/support/pg_cluster.sh stop "$cluster" >/dev/null || echo "run_history_bench: the cluster in $cluster did not stop" >&2
  rm -rf "$work"
}
trap cleanup EXIT
trap 'exit 130' INT
trap 'exit 143' TERM

echo "CPU: $(lscpu | sed -n 's/^Model name: *//p') ($(nproc) cores), load average $(cut -d' ' -f1-3 /proc/loadavg) before the run"
sqlite_sync=$(python3 -c '
import sqlite3, sys
c = sqlite3.connect(sys.argv[1])
c.execute("PRAGMA journal_mode=WAL")
level = ["OFF", "NORMAL", "FULL", "EXTRA"][c.execute("PRAGMA synchronous").fetchone()[0]]
print(f"SQLite {sqlite3.sqlite_version}: WAL, synchronous={level}")
' "$work/probe.sqlite")
echo "$sqlite_sync (the system libsqlite3 inswb links, no PRAGMA synchronous in inswb)"
# Both durable stores wait for the disk at each commit: how long it takes now (other work on the
# machine's disk moves it, and with it those figures).
disk_sync() {
  python3 -c '
import os, statistics, sys, time
fd = os.open(sys.argv[1], os.O_WRONLY | os.O_CREAT)
os.write(fd, bytes(4096 * 200))  # written once first: the WALs also overwrite blocks a file already has
os.fsync(fd)
ms = []
for i in range(200):
    os.pwrite(fd, os.urandom(4096), 4096 * i)
    t = time.perf_counter()
    os.fdatasync(fd)
    ms.append(1e3 * (time.perf_counter() - t))
print(f"{statistics.median(ms):.2f} ms (median of 200 fdatasync of 4 KiB rewritten)")
' "$work/probe.sync"
}
echo "disk under /tmp: $(df --output=source,fstype /tmp | tail -1 | tr -s ' '), a write synced in $(disk_sync)"

bash tests/support/pg_cluster.sh start "$cluster"
pg_url=""
if [ -f "$cluster/conninfo" ]; then
  port=$(cat "$cluster/port")
  bindir=$(cat "$cluster/bindir")
  pg_url="postgresql://inswb_admin@127.0.0.1:$port/inswb_bench"
  "$bindir/psql" -qAt "postgresql://inswb_admin@127.0.0.1:$port/postgres" -c "CREATE DATABASE inswb_bench"
else
  echo "no PostgreSQL server binaries: SQLite only"
fi
pg_setting() { "$bindir/psql" -qAt "$pg_url" -c "SELECT current_setting('$1')"; }

echo
echo "== pass 1: $sqlite_sync; PostgreSQL with fsync=$([ -z "$pg_url" ] || pg_setting fsync)," \
  "synchronous_commit=$([ -z "$pg_url" ] || pg_setting synchronous_commit) =="
TMPDIR="$work" INSWB_BENCH_PG="$pg_url" "$bench" --benchmark_counters_tabular=true \
  --benchmark_out="$work/pass1.json" --benchmark_out_format=json

# The server again with fsync=on: its own command line (postmaster.opts) with fsync=off turned on.
durable_restart() {
  local datadir runas opts
  datadir=$(cat "$cluster/datadir")
  runas=$(cat "$cluster/runas")
  opts=$(sed -e 's/^[^ ]* //' -e 's/fsync=off/fsync=on/' "$datadir/postmaster.opts")
  local owner=()
  [ -z "$runas" ] || owner=(setpriv --reuid="$(id -u "$runas")" --regid="$(id -g "$runas")" --clear-groups --)
  (cd / && "${owner[@]}" "$bindir/pg_ctl" restart -D "$datadir" -m fast -w -t 60 \
    -l "$(dirname "$datadir")/postgres.log" -o "$opts" >/dev/null)
}

if [ -n "$pg_url" ]; then
  "$bindir/psql" -qAt "$pg_url" -c "ALTER SYSTEM SET fsync = on" -c "SELECT pg_reload_conf()" >/dev/null
  sleep 1
  echo
  echo "ALTER SYSTEM SET fsync = on and a reload leave fsync=$(pg_setting fsync) ($("$bindir/psql" -qAt "$pg_url" \
    -c "SELECT source FROM pg_settings WHERE name = 'fsync'") wins): restarting the server with fsync=on"
  durable_restart
  [ "$(pg_setting fsync)" = on ] || { echo "run_history_bench: fsync is still off after the restart" >&2; exit 1; }
  echo "disk: a write synced in $(disk_sync)"
  echo "== pass 2: PostgreSQL with fsync=$(pg_setting fsync), synchronous_commit=$(pg_setting synchronous_commit)," \
    "wal_sync_method=$(pg_setting wal_sync_method) =="
  INSWB_BENCH_PG="$pg_url" "$bench" --benchmark_filter=postgres --benchmark_counters_tabular=true \
    --benchmark_out="$work/pass2.json" --benchmark_out_format=json
fi

echo
python3 - "$sqlite_sync" "$work/pass1.json" "$work/pass2.json" <<'EOF'
import json, os, re, sys

def rates(path, rename):
    out = {}
    if not os.path.exists(path):
        return out
    for b in json.load(open(path))["benchmarks"]:
        m = re.match(r"BM_Record/(\w+)/.*threads:(\d+)", b["name"])
        if m and not b.get("error_occurred") and "items_per_second" in b:
            out[(rename[m.group(1)], int(m.group(2)))] = b["items_per_second"]
    return out

sqlite = sys.argv[1].split(": ", 1)[1]
r = rates(sys.argv[2], {"sqlite": f"SQLite ({sqlite})", "postgres": "PostgreSQL fsync=off"})
r.update(rates(sys.argv[3], {"postgres": "PostgreSQL fsync=on"}))
stores = list(dict.fromkeys(k[0] for k in r))
print("sessions/s recorded into one store (each 6 stages, 39 figures, one transaction)")
print(f"{'':38}{'1 writer':>10}{'8 writers':>11}{'8/1':>7}")
for s in stores:
    one, eight = r.get((s, 1)), r.get((s, 8))
    ratio = f"{eight / one:7.2f}" if one and eight else f"{'-':>7}"
    print(f"{s:38}{one or 0:10.0f}{eight or 0:11.0f}{ratio}")
base = r.get((stores[0], 8)) if stores else None
for s in stores[1:]:
    if base and (s, 8) in r:
        print(f"{s} / SQLite at 8 writers: {r[(s, 8)] / base:.2f}")
EOF
