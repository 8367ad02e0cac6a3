#!/usr/bin/env python3
"""The performance figures of docs/ measured side by side in one run on this machine, each beside
its reference and its target: whole `inswb` commands (parse, checks, SHA-256 and outputs included)
against numpy's prefix-sum OADEV of the same N held in memory.

usage: python3 tests/bench/bench.py [--data DIR] [--skip-24h] [--before OLD_INSWB]

--before: an older build's inswb (e.g. a git worktree of the previous release), timed beside this
one in the same run, for the before/after column of a performance note.

Wall times are the faster of two runs (the page cache warm, as a lab re-running a log has it);
peak memory is the child's maximum resident set (getrusage through wait4). "The samples" are
N x 6 channels x 8 bytes, the float64 data a command cannot do without.
"""
import argparse
import os
import platform
import subprocess
import sys
import time

ROOT = os.path.abspath(os.path.join(os.path.dirname(__file__), "..", ".."))
INSWB = os.path.join(ROOT, "build", "app", "inswb")
BENCH = os.path.join(ROOT, "build", "tests", "inswb_bench")
NUMPY_REF = os.path.join(ROOT, "tests", "bench", "numpy_oadev.py")
PYTHON = "/usr/bin/python3"   # Debian's, with python3-numpy (scripts/setup.sh)
RATE = 600
SITE = ["--lat", "23.03", "--height", "30"]


def cpu_model():
    with open("/proc/cpuinfo") as f:
        for line in f:
            if line.startswith("model name"):
                return line.split(":", 1)[1].strip()
    return platform.processor() or "unknown CPU"


def run(cmd):
    """(wall seconds, stdout) of one run; exits on a failed command."""
    t0 = time.perf_counter()
    p = subprocess.run(cmd, capture_output=True, text=True)
    if p.returncode != 0:
        sys.exit(f"bench: {' '.join(cmd)} failed ({p.returncode}):\n{p.stderr}")
    return time.perf_counter() - t0, p.stdout


def timed(cmd, repeat=2):
    """Fastest wall time of `repeat` runs and their peak RSS (wait4 gives each child's rusage)."""
    best, peak, out = None, 0, ""
    for _ in range(repeat):
        t0 = time.perf_counter()
        pid = os.fork()
        if pid == 0:
            devnull = os.open(os.devnull, os.O_WRONLY)
            os.dup2(devnull, 1)
            os.dup2(devnull, 2)
            os.execv(cmd[0], cmd)
        _, status, usage = os.wait4(pid, 0)
        wall = time.perf_counter() - t0
        code = os.waitstatus_to_exitcode(status)  # negative: killed by that signal
        if code != 0:
            sys.exit(f"bench: {' '.join(cmd)} exited with {code}")
        best = wall if best is None else min(best, wall)
        peak = max(peak, usage.ru_maxrss * 1024)
    return best, peak


def numpy_seconds(n, axes):
    _, out = run([PYTHON, NUMPY_REF, str(n), str(axes)])
    return float(out.strip())


def ensure_log(path, hours):
    if not os.path.exists(path):
        print(f"  generating {os.path.basename(path)} ({hours} h)...", flush=True)
        run([BENCH, "generate", path, str(hours)])
    with open(path, "rb") as f:  # into the page cache
        while f.read(1 << 24):
            pass


ROWS = []
BEFORE = {}  # row name -> the older build's figure


def row(what, measured, reference, ratio, target, met):
    ROWS.append((what, BEFORE.get(what, "-"), measured, reference, ratio, target, "yes" if met else "NO"))


def timed_both(args, old, names, repeat=2):
    """This build's (time, peak RSS) of `inswb args`; with an older build, its figures are kept
    for the rows `names` (time row, memory row or None), measured in the same run."""
    if old:
        t, rss = timed([old, *args], repeat)
        if names[0]:
            BEFORE[names[0]] = f"{t:.2f} s"
        if names[1]:
            BEFORE[names[1]] = f"{rss / 1e9:.2f} GB"
    return timed([INSWB, *args], repeat)


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--data", default=os.path.join(ROOT, "build", "bench-data"))
    ap.add_argument("--skip-24h", action="store_true", help="leave out the 24 h log (2.9 GB, minutes of numpy)")
    ap.add_argument("--before", help="an older build's inswb, timed beside this one")
    a = ap.parse_args()
    os.makedirs(a.data, exist_ok=True)
    subprocess.run(["cmake", "--build", os.path.join(ROOT, "build"), "--target", "inswb", "inswb_bench", "-j", str(os.cpu_count())],
                   check=True, stdout=subprocess.DEVNULL)
    print(f"inswb bench on {cpu_model()}, {os.cpu_count()} cores, {time.strftime('%Y-%m-%d %H:%M')}", flush=True)
    out = os.path.join(a.data, "out")

    h1 = os.path.join(a.data, "imu500_1h.csv")
    h4 = os.path.join(a.data, "imu500_4h.bin")
    h24 = os.path.join(a.data, "imu500_24h.bin")
    ensure_log(h1, 1)
    ensure_log(h4, 4)
    n1, n4, n24 = 1 * 3600 * RATE, 4 * 3600 * RATE, 24 * 3600 * RATE

    # Allan, 1 h CSV: the whole command against numpy on the same N.
    ref1 = numpy_seconds(n1, 6)
    t, rss = timed_both(["allan", h1, "-o", out], a.before, ("allan, 1 h x 600 Hz x 6, CSV (whole command)", None))
    row("allan, 1 h x 600 Hz x 6, CSV (whole command)", f"{t:.2f} s", f"numpy {ref1:.2f} s", f"{t / ref1:.3f}", "<= 0.10", t <= 0.10 * ref1)

    # 4 h binary: allan, align, inspect.
    ref4 = numpy_seconds(n4, 6)
    samples4 = n4 * 6 * 8
    t, rss = timed_both(["allan", h4, "-o", out], a.before, ("allan, 4 h x 600 Hz x 6, binary", None))
    row("allan, 4 h x 600 Hz x 6, binary", f"{t:.2f} s", f"numpy {ref4:.2f} s", f"{t / ref4:.3f}", "<= 0.10", t <= 0.10 * ref4)
    # --force-heading: a tactical prior cannot find north, and the bench times the whole stage anyway.
    t, rss = timed_both(["align", h4, *SITE, "--grade", "tactical", "--force-heading", "-o", out], a.before,
                        ("align, 4 h x 600 Hz, binary: time", "align, 4 h x 600 Hz, binary: peak memory"))
    row("align, 4 h x 600 Hz, binary: time", f"{t:.2f} s", f"numpy Allan {ref4:.2f} s", f"{t / ref4:.3f}", "<= 0.25", t <= 0.25 * ref4)
    row("align, 4 h x 600 Hz, binary: peak memory", f"{rss / 1e9:.2f} GB", f"samples {samples4 / 1e9:.3f} GB", f"{rss / samples4:.2f}",
        "<= 1.5", rss <= 1.5 * samples4)
    t, rss = timed_both(["inspect", h4, "--json"], a.before, ("inspect, 4 h x 600 Hz, binary: time", "inspect, 4 h x 600 Hz, binary: peak memory"))
    row("inspect, 4 h x 600 Hz, binary: time", f"{t:.2f} s", "-", "-", "-", True)
    row("inspect, 4 h x 600 Hz, binary: peak memory", f"{rss / 1e9:.2f} GB", f"samples {samples4 / 1e9:.3f} GB", f"{rss / samples4:.2f}",
        "<= 1.2", rss <= 1.2 * samples4)

    # CSV reader throughput: the best of three runs, alternating with the older build's reader
    # (its inswb_bench beside its inswb) when there is one: this VM's speed drifts within minutes.
    old_bench = os.path.join(os.path.dirname(os.path.dirname(a.before)), "tests", "inswb_bench") if a.before else None
    throughput = lambda text: float(text.split("=")[1].split()[0])
    mbs, old_mbs = 0.0, 0.0
    for _ in range(3):
        if old_bench and os.path.exists(old_bench):
            old_mbs = max(old_mbs, throughput(run([old_bench, "csv", h1])[1]))
        mbs = max(mbs, throughput(run([BENCH, "csv", h1])[1]))
    if old_mbs:
        BEFORE["CSV reader, 1 h (313 MB)"] = f"{old_mbs:.0f} MB/s"
    row("CSV reader, 1 h (313 MB)", f"{mbs:.0f} MB/s", "-", f"{mbs / 1000:.2f}", ">= 1 GB/s", mbs >= 1000)

    if not a.skip_24h:
        ensure_log(h24, 24)
        # numpy on one axis, times six: the axes are the same work, and six 415 MB axes with
        # numpy's temporaries would not fit beside the page cache of the 2.9 GB log.
        ref24 = 6 * numpy_seconds(n24, 1)
        samples24 = n24 * 6 * 8
        t, rss = timed_both(["allan", h24, "-o", out], a.before,
                            ("allan, 24 h x 600 Hz x 6, binary: time", "allan, 24 h x 600 Hz x 6, binary: peak memory"))
        row("allan, 24 h x 600 Hz x 6, binary: time", f"{t:.2f} s", f"numpy {ref24:.1f} s", f"{t / ref24:.3f}", "<= 0.10 and <= 5 s",
            t <= 0.10 * ref24 and t <= 5.0)
        row("allan, 24 h x 600 Hz x 6, binary: peak memory", f"{rss / 1e9:.2f} GB", f"samples {samples24 / 1e9:.2f} GB",
            f"{rss / samples24:.2f}", "<= 1.2", rss <= 1.2 * samples24)
        _, text = run([BENCH, "sha", h24])
        row("SHA-256 of the 24 h log (provenance)", text.split("=")[1].split("(")[0].strip(), "-", "-", "-", True)

    header = ("what", "before" if a.before else "-", "measured", "reference (same run)", "ratio", "target", "met")
    widths = [max(len(str(r[i])) for r in ROWS + [header]) for i in range(len(header))]
    print("| " + " | ".join(h.ljust(w) for h, w in zip(header, widths)) + " |")
    print("|" + "|".join("-" * (w + 2) for w in widths) + "|")
    for r in ROWS:
        print("| " + " | ".join(str(c).ljust(w) for c, w in zip(r, widths)) + " |")


if __name__ == "__main__":
    main()
