#!/usr/bin/env python3
"""The reference of the performance targets: full-overlap OADEV the way numpy users compute it
(allantools' prefix-sum form), on N samples x AXES axes held in memory, at the tau grid inswb uses
(10 per decade, factors rounded from 10^(i/10)). Prints the seconds of the computation alone; the
samples are generated first and not timed.   usage: numpy_oadev.py N AXES"""
import sys
import time

import numpy as np


def factors(n_phase, per_decade=10):
    top = (n_phase - 1) // 2
    ms, i = [], 0
    while True:
        m = int(round(10 ** (i / per_decade)))
        if m > top:
            return ms
        if not ms or m != ms[-1]:
            ms.append(m)
        i += 1


def oadev(y, tau0):
    x = np.concatenate(([0.0], np.cumsum((y - y.mean()) * tau0)))
    out = []
    for m in factors(x.size):
        d = x[2 * m:] - 2.0 * x[m:-m] + x[:-2 * m]
        out.append(np.sqrt(np.mean(d * d) / (2.0 * (m * tau0) ** 2)))
    return out


def main():
    n, axes = int(sys.argv[1]), int(sys.argv[2])
    rng = np.random.default_rng(2026)
    data = [rng.standard_normal(n) * 1e-4 for _ in range(axes)]
    t0 = time.perf_counter()
    for y in data:
        oadev(y, 1.0 / 600.0)
    print(f"{time.perf_counter() - t0:.3f}")


if __name__ == "__main__":
    main()
