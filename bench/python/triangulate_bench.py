#!/usr/bin/python3
"""totalsim.triangulate on 10^6 bearing triplets against the C++ batch solver, per pose.

The set is the one of bench/localization/bench_total.cpp (the paper's benchmark set): 10^6
random poses in the 4 m x 4 m square, heading uniform, beacon configuration 1, exact bearings
precomputed. Times one call of totalsim.triangulate on all of them (the output arrays are
allocated by every call), for (N, 3) bearings in C order (gathered block-wise) and in F order
(read in place), and runs BM_TotalBatch of the C++ benchmark for the solver alone. Prints the
medians per pose and the ratio; issue 15 bounds it at 1.5.

    PYTHONPATH=build/release/python /usr/bin/python3 bench/python/triangulate_bench.py \
        [--cxx-bench build/release/bench/localization/bench_total] [--repeats 15]
"""
import argparse
import json
import pathlib
import statistics
import subprocess
import time

import numpy as np

import totalsim

ROOT = pathlib.Path(__file__).resolve().parents[2]
BEACONS = np.array([[0.0, 1.0], [-0.866, -0.5], [0.866, -0.5]])
N = 1_000_000


def bench_set(seed=20140601):
    rng = np.random.default_rng(seed)
    x, y = rng.uniform(-2, 2, N), rng.uniform(-2, 2, N)
    theta = rng.uniform(-np.pi, np.pi, N)
    phi = np.arctan2(BEACONS[None, :, 1] - y[:, None], BEACONS[None, :, 0] - x[:, None])
    return np.ascontiguousarray(phi - theta[:, None])


def python_median_s(bearings, repeats):
    totalsim.triangulate(BEACONS, bearings)  # warm-up
    times = []
    for _ in range(repeats):
        start = time.perf_counter()
        totalsim.triangulate(BEACONS, bearings)
        times.append(time.perf_counter() - start)
    return statistics.median(times)


def cxx_median_s(binary, repeats):
    done = subprocess.run(
        [str(binary), "--benchmark_filter=^BM_TotalBatch/heading:-1$",
         f"--benchmark_repetitions={repeats}", "--benchmark_format=json"],
        capture_output=True, text=True, check=True)
    runs = [b for b in json.loads(done.stdout)["benchmarks"]
            if b.get("aggregate_name") == "median"]
    unit = {"ms": 1e-3, "us": 1e-6, "ns": 1e-9}[runs[0]["time_unit"]]
    return runs[0]["real_time"] * unit


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--cxx-bench", default=ROOT / "build/release/bench/localization/bench_total")
    parser.add_argument("--repeats", type=int, default=15)
    args = parser.parse_args()
    phi = bench_set()
    cxx = cxx_median_s(args.cxx_bench, args.repeats)
    print(f"C++ SolveBatch (BM_TotalBatch)          {cxx / N * 1e9:7.2f} ns/pose")
    for label, bearings in [("C order, gathered", phi), ("F order, in place", np.asfortranarray(phi))]:
        py = python_median_s(bearings, args.repeats)
        print(f"totalsim.triangulate, {label}  {py / N * 1e9:7.2f} ns/pose   "
              f"ratio {py / cxx:.2f} (bound 1.5)")


if __name__ == "__main__":
    main()
