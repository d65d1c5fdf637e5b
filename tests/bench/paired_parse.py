#!/usr/bin/env python3
"""Paired whole-process timings of reading a 400k-row trajectory CSV (BENCHMARKS.md, issue 19).

`koopctl identify` with DMD (the fit is a 6 x 6 solve: the process is the read) on the same file,
old binary against new, run alternately N times after a warm-up each; prints the medians of the
wall time, of the CPU time (user + sys) and of the summary's `read` phase, and the ratios.

  tests/bench/paired_parse.py OLD_KOOPCTL NEW_KOOPCTL [--runs 9]
"""
import argparse
import os
import re
import resource
import statistics
import subprocess
import tempfile
import time

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))


def run(binary, data, config, out):
    before = resource.getrusage(resource.RUSAGE_CHILDREN)
    start = time.perf_counter()
    r = subprocess.run([binary, "identify", data, "--config", config, "--out", out],
                       check=True, capture_output=True, text=True)
    wall = time.perf_counter() - start
    after = resource.getrusage(resource.RUSAGE_CHILDREN)
    cpu = (after.ru_utime - before.ru_utime) + (after.ru_stime - before.ru_stime)
    read = float(re.search(r"read ([0-9.e+-]+) s", r.stdout + r.stderr).group(1))
    return wall, cpu, read


def main():
    parser = argparse.ArgumentParser()
    parser.add_argument("old")
    parser.add_argument("new")
    parser.add_argument("--runs", type=int, default=9)
    args = parser.parse_args()
    print("load average before:", " ".join(f"{x:.2f}" for x in os.getloadavg()))
    with tempfile.TemporaryDirectory() as tmp:
        data, config = os.path.join(tmp, "data.csv"), os.path.join(tmp, "dmd.json")
        subprocess.run([args.new, "collect", os.path.join(ROOT, "problems", "arm_collect.json"),
                        "--set", "collect.episodes=400", "--out", data], check=True, capture_output=True)
        with open(config, "w") as f:
            f.write('{"method": "dmd"}')
        print(f"{data}: {os.path.getsize(data) / 1e6:.1f} MB")
        times = {0: [], 1: []}
        for i, binary in enumerate((args.old, args.new)):
            run(binary, data, config, os.path.join(tmp, f"warm{i}.json"))
        for k in range(args.runs):
            for i, binary in enumerate((args.old, args.new)):
                times[i].append(run(binary, data, config, os.path.join(tmp, f"m{i}_{k}.json")))
    med = {i: [statistics.median(t[j] for t in times[i]) for j in range(3)] for i in (0, 1)}
    for j, name in enumerate(("wall", "cpu", "read phase")):
        print(f"{name}: old {med[0][j] * 1e3:.0f} ms, new {med[1][j] * 1e3:.0f} ms, old / new {med[0][j] / med[1][j]:.2f}x")
    print("load average after:", " ".join(f"{x:.2f}" for x in os.getloadavg()))


if __name__ == "__main__":
    main()
