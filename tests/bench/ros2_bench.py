#!/usr/bin/env python3
"""ROS 2 bag reading speed and memory (issue 26, docs/formats.md "ROS 2 bags"): a 1 h x 400 Hz
static log simulated as CSV, written as zstd-chunked MCAP by Foxglove's own writer (tests/support/ros2_fixtures/make_bench_mcap.mjs:
needs node and `npm ci` there; chunks of 32 KiB as the fixtures', and of 768 KiB as `ros2 bag record
-s mcap` writes them) and as a rosbag2
.db3 (tests/support/csv_to_rosbag2.py), then `inswb inspect` on each, side by side in one run.

usage: /usr/bin/python3 tests/bench/ros2_bench.py [--dir DIR] [--minutes 60] [--rate 400]

Wall times are the fastest of three runs (page cache warm); peak memory is the child's maximum
resident set (wait4). "The samples" are N x (6 channels + time) x 8 bytes.
"""
import argparse
import os
import subprocess
import sys
import time

ROOT = os.path.abspath(os.path.join(os.path.dirname(__file__), "..", ".."))
INSWB = os.path.join(ROOT, "build", "app", "inswb")
FIXTURES = os.path.join(ROOT, "tests", "support", "ros2_fixtures")
SITE = ["--lat", "23.0293", "--lon", "120.2203", "--height", "30"]


def cpu_model():
    with open("/proc/cpuinfo") as f:
        for line in f:
            if line.startswith("model name"):
                return line.split(":", 1)[1].strip()
    return "unknown CPU"


def timed(cmd):
    """(wall s, peak RSS MB) of one run of cmd."""
    t0 = time.perf_counter()
    p = subprocess.Popen(cmd, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE)
    _, status, usage = os.wait4(p.pid, 0)
    wall = time.perf_counter() - t0
    err = p.stderr.read().decode()
    if os.waitstatus_to_exitcode(status) != 0:
        sys.exit(f"failed: {' '.join(cmd)}\n{err}")
    return wall, usage.ru_maxrss / 1024.0


def best(cmd, runs=3):
    results = [timed(cmd) for _ in range(runs)]
    return min(r[0] for r in results), max(r[1] for r in results)


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--dir", default=os.path.join(ROOT, "build", "bench-ros2"))
    ap.add_argument("--minutes", type=float, default=60.0)
    ap.add_argument("--rate", type=int, default=400)
    a = ap.parse_args()
    os.makedirs(a.dir, exist_ok=True)
    scenario = os.path.join(a.dir, "static.yaml")
    with open(os.path.join(ROOT, "datasets", "demo", "imu500_static.yaml")) as f:
        text = f.read()
    text = text.replace("duration_s: 600", f"duration_s: {a.minutes * 60:g}")
    text = text.replace("\nseed:", f"\nrate_hz: {a.rate}\nseed:")
    text = text.replace("profile: ../../", "profile: " + ROOT + "/")
    text = text.replace("file: imu500_static.csv", "file: static.csv")
    with open(scenario, "w") as f:
        f.write(text)
    csv = os.path.join(a.dir, "sim", "static.csv")
    mcap = os.path.join(a.dir, "static_zstd.mcap")
    mcap768 = os.path.join(a.dir, "static_zstd_768k.mcap")
    db3 = os.path.join(a.dir, "static.db3")
    if not os.path.exists(csv):
        subprocess.run([INSWB, "simulate", scenario, "-o", os.path.join(a.dir, "sim")], check=True,
                       stdout=subprocess.DEVNULL)
    if not os.path.exists(mcap):
        if not os.path.isdir(os.path.join(FIXTURES, "node_modules")):
            subprocess.run(["npm", "ci", "--silent"], cwd=FIXTURES, check=True)
        subprocess.run(["node", os.path.join(FIXTURES, "make_bench_mcap.mjs"), csv, mcap], check=True)
    if not os.path.exists(mcap768):
        subprocess.run(["node", os.path.join(FIXTURES, "make_bench_mcap.mjs"), csv, mcap768, "768"], check=True)
    if not os.path.exists(db3):
        subprocess.run(["/usr/bin/python3", os.path.join(ROOT, "tests", "support", "csv_to_rosbag2.py"), csv, db3],
                       check=True)
    n = sum(1 for line in open(csv) if line[:1].isdigit())
    samples_mb = n * 7 * 8 / 1e6
    print(f"CPU: {cpu_model()}; {n} samples ({a.minutes:g} min at {a.rate} Hz), the samples {samples_mb:.0f} MB")
    rows = []
    for name, path in (("CSV", csv), ("MCAP zstd 32K", mcap), ("MCAP zstd 768K", mcap768), ("rosbag2 .db3", db3)):
        wall, rss = best([INSWB, "inspect", path] + SITE, runs=3)
        rows.append((name, path, wall, rss))
    base = rows[0][2]
    print(f"{'input':15} {'size MB':>8} {'inspect s':>10} {'x CSV':>6} {'peak RSS MB':>12}")
    for name, path, wall, rss in rows:
        print(f"{name:15} {os.path.getsize(path) / 1e6:8.1f} {wall:10.2f} {wall / base:6.2f} {rss:12.0f}")


if __name__ == "__main__":
    main()
