#!/usr/bin/env python3
"""Python timings of issue 19 (BENCHMARKS.md, "Parsing and Python"):

1. KoopmanEstimator.fit against koopctl.identify on the same arrays (400k snapshots, monomials of
   degree 3 on the arm's 4 states: "mono3"); the target is <= 1.1x.
2. Two Python threads each running simulate (the paper's PID) or identify, against the same two
   calls one after the other; the target is <= 0.6x (it needs 2 free cores: say the load).

  PYTHONPATH=build/python tests/bench/python_threads.py build/koopctl [--rows 400000] [--runs 5]

Pairs alternate (a, b, a, b, ...) after one warm-up each, and the medians are printed.
"""
import argparse
import os
import statistics
import subprocess
import tempfile
import time
from concurrent.futures import ThreadPoolExecutor

import numpy as np
import pandas as pd

import koopctl

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
PAPER = os.path.join(ROOT, "problems", "paper_2dof.json")
STATES, INPUTS = ["q1", "q2", "dq1", "dq2"], ["tau1", "tau2"]
MONO3 = {"method": "edmdc", "state": STATES, "input": INPUTS,
         "dictionary": [{"type": "monomials", "degree": 3}], "regularization": {"type": "ridge", "lambda": 1e-8}}


def paired(a, b, runs):
    times = ([], [])
    a(), b()
    for _ in range(runs):
        for i, f in enumerate((a, b)):
            start = time.perf_counter()
            f()
            times[i].append(time.perf_counter() - start)
    return statistics.median(times[0]), statistics.median(times[1])


def report(name, a_name, b_name, ta, tb):
    print(f"{name}: {a_name} {ta:.3f} s, {b_name} {tb:.3f} s, ratio {tb / ta:.2f}")


def in_threads(*calls):
    with ThreadPoolExecutor(max_workers=len(calls)) as pool:
        for f in [pool.submit(c) for c in calls]:
            f.result()


def main():
    parser = argparse.ArgumentParser()
    parser.add_argument("binary")
    parser.add_argument("--rows", type=int, default=400000)
    parser.add_argument("--runs", type=int, default=5)
    args = parser.parse_args()
    print("load average before:", " ".join(f"{x:.2f}" for x in os.getloadavg()), "cores:", os.cpu_count())
    with tempfile.TemporaryDirectory() as tmp:
        csv = os.path.join(tmp, "data.csv")
        episodes = max(1, args.rows // 1000)
        subprocess.run([args.binary, "collect", os.path.join(ROOT, "problems", "arm_collect.json"),
                        "--set", f"collect.episodes={episodes}", "--out", csv], check=True, capture_output=True)
        frame = pd.read_csv(csv, float_precision="round_trip")
    data = {name: frame[name].to_numpy() for name in frame.columns}
    X, U, ids = frame[STATES].to_numpy(), frame[INPUTS].to_numpy(), frame["episode"].to_numpy()
    dt = float(frame["t"].iloc[1] - frame["t"].iloc[0])
    estimator = koopctl.KoopmanEstimator({k: v for k, v in MONO3.items() if k not in ("state", "input")}, dt=dt,
                                         state=STATES, input=INPUTS)
    print(f"{len(frame)} rows, {episodes} episodes")
    ti, te = paired(lambda: koopctl.identify(data, MONO3), lambda: estimator.fit(X, U, episodes=ids), args.runs)
    report("mono3 fit", "koopctl.identify", "KoopmanEstimator.fit", ti, te)

    def simulate():
        koopctl.simulate(PAPER, ["pid"])

    small = {name: v[: len(v) // 4] for name, v in data.items()}  # 100k rows: ~ the length of a simulate

    def identify():
        koopctl.identify(small, MONO3)

    for name, f in (("simulate (paper PID)", simulate), ("identify (mono3, 100k rows)", identify)):
        ts, tt = paired(lambda: (f(), f()), lambda: in_threads(f, f), args.runs)
        report(f"two {name}", "one after the other", "in two threads", ts, tt)
    print("load average after:", " ".join(f"{x:.2f}" for x in os.getloadavg()))


if __name__ == "__main__":
    main()
