#!/usr/bin/python3
"""Runs in Python threads use several cores: totalsim.run releases the GIL.

Times 4 runs of scenarios/tests/square_closed_loop.yaml (duration_s 5, seeds 1-4) in a serial
loop and on 2 Python threads, and prints both wall times and the speed-up (2 at best on two
free cores). The results of both are checked equal.

    PYTHONPATH=build/release/python /usr/bin/python3 bench/python/threads_bench.py
"""
import concurrent.futures
import pathlib
import time

import totalsim

SCENARIO = pathlib.Path(__file__).resolve().parents[2] / "scenarios/tests/square_closed_loop.yaml"
SEEDS = [1, 2, 3, 4]


def one(seed):
    return totalsim.run(SCENARIO, seed=seed, overrides={"duration_s": 5}).summary["final_state_hash"]


def main():
    start = time.perf_counter()
    serial = [one(s) for s in SEEDS]
    serial_s = time.perf_counter() - start
    start = time.perf_counter()
    with concurrent.futures.ThreadPoolExecutor(max_workers=2) as pool:
        threaded = list(pool.map(one, SEEDS))
    threaded_s = time.perf_counter() - start
    assert threaded == serial
    print(f"4 runs: serial {serial_s:.2f} s, 2 threads {threaded_s:.2f} s, "
          f"speed-up {serial_s / threaded_s:.2f}")


if __name__ == "__main__":
    main()
