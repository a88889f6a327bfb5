"""Benchmarks of the Python module: the Python call's overhead against the C++ run for
Example 1, the time to get a 10,000-object trajectory into NumPy, and stepping a Data from a
Python loop against the same loop in C++ (Example 1) and against simulate (10,000 objects).

    PYTHONPATH=build/python FINDPATH_EXE=build/findpath python3 app/bench/python_bench.py \
        [--repeat 5] [--count 10000] [--steps 20]

Prints what it measured; nothing is asserted (the tests do that).
"""

import argparse
import os
import pathlib
import statistics
import subprocess
import tempfile
import time

import numpy as np

import findpath

ROOT = pathlib.Path(__file__).resolve().parents[2]
EXAMPLE1 = ROOT / "assets" / "scenarios" / "example1.json"


def wall(f):
    start = time.perf_counter()
    result = f()
    return time.perf_counter() - start, result


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeat", type=int, default=5)
    parser.add_argument("--count", type=int, default=10000)
    parser.add_argument("--steps", type=int, default=20)
    parser.add_argument("--findpath", default=os.environ.get("FINDPATH_EXE", "build/findpath"))
    args = parser.parse_args()

    # 1. Example 1: findpath.simulate's wall time against the same pipeline in C++ alone
    # (_time_pipeline: load, model, engines, report, verdict on the calling thread), alternated
    # so that both see the same load; and the engines' own time (RunResult::seconds).
    calls, cpp, engines = [], [], []
    for _ in range(args.repeat):
        seconds, run = wall(lambda: findpath.simulate(EXAMPLE1, threads=1))
        calls.append(seconds)
        engines.append(run.seconds)
        cpp.append(findpath._findpath._time_pipeline(str(EXAMPLE1), 1))
    call, base, engine = (statistics.median(v) for v in (calls, cpp, engines))
    print(f"Example 1 ({len(run.t)} samples of 3 objects), median of {args.repeat}, 1 thread:")
    print(f"  findpath.simulate {call * 1000:.1f} ms; the same pipeline in C++ {base * 1000:.1f} ms"
          f" (its engines {engine * 1000:.1f} ms): Python's overhead "
          f"{100 * (call - base) / base:+.1f}%")
    print("  every pair (Python, C++) ms: " +
          ", ".join(f"({a * 1000:.0f}, {b * 1000:.0f})" for a, b in zip(calls, cpp)))
    # The same for a run of one step: what a call costs beyond its C++ (the thread it runs on,
    # the signal watch, the arrays' wrappers), which a long run's time would hide under load.
    with tempfile.TemporaryDirectory() as tmp:
        d = findpath.load(EXAMPLE1).to_dict()
        d["duration"] = d["step"]
        one = pathlib.Path(tmp) / "one-step.json"
        findpath.Scenario.from_dict(d).save(one)
        short_calls, short_cpp = [], []
        for _ in range(20 * args.repeat):
            seconds, _ = wall(lambda: findpath.simulate(one, threads=1))
            short_calls.append(seconds)
            short_cpp.append(findpath._findpath._time_pipeline(str(one), 1))
    fixed = statistics.median(short_calls) - statistics.median(short_cpp)
    print(f"  one step: findpath.simulate {statistics.median(short_calls) * 1000:.3f} ms, in C++ "
          f"{statistics.median(short_cpp) * 1000:.3f} ms (median of {len(short_calls)}): a "
          f"call costs {fixed * 1000:.3f} ms more, {100 * fixed / base:.2f}% of Example 1's "
          f"{base * 1000:.1f} ms")
    with tempfile.TemporaryDirectory() as tmp:
        processes = []
        for _ in range(args.repeat):
            seconds, _ = wall(lambda: subprocess.run(
                [args.findpath, "simulate", str(EXAMPLE1), "--threads", "1", "--trajectory",
                 "none", "--no-plots", "-q", "--out", tmp], check=True))
            processes.append(seconds)
    print(f"  the CLI process, findpath simulate --trajectory none --no-plots: "
          f"{statistics.median(processes) * 1000:.1f} ms (with its start-up)")

    # 2. A 10,000-object trajectory into NumPy: the views of a run in memory, against np.load of
    # the CLI's trajectory.npy and a copy.
    d = findpath.generate.sphere_swap(args.count).to_dict()
    d["duration"] = args.steps * d["step"]
    sc = findpath.Scenario.from_dict(d)
    seconds, run = wall(lambda: findpath.simulate(sc, threads=1))
    print(f"{args.count} objects, {len(run.t)} samples: findpath.simulate {seconds:.2f} s "
          f"(engines {run.seconds:.2f} s)")
    views = []
    for _ in range(args.repeat):
        native = run._native  # fresh views each time, not the cached ones
        t, _ = wall(lambda: (native.t, native.x, native.v, native.u))
        views.append(t)
    nbytes = run.x.shape[0] * run.x.shape[1] * 9 * 8
    print(f"  run.t, .x, .v, .u as NumPy views of {nbytes / 1e6:.1f} MB: "
          f"{statistics.median(views) * 1e6:.0f} us")
    copy, _ = wall(lambda: np.array(run.x))
    print(f"  np.array(run.x), a copy of the positions: {copy * 1000:.1f} ms")
    with tempfile.TemporaryDirectory() as tmp:
        sc.save(pathlib.Path(tmp) / "s.json")
        done = subprocess.run([args.findpath, "simulate", str(pathlib.Path(tmp) / "s.json"),
                               "--threads", "1", "--trajectory", "npy", "--no-plots", "-q",
                               "--out", tmp])
        assert done.returncode in (0, 3), done.returncode  # 3: a short run, not all home
        loaded, traj = wall(lambda: np.load(pathlib.Path(tmp) / "trajectory.npy"))
        mapped, _ = wall(lambda: np.load(pathlib.Path(tmp) / "trajectory.npy", mmap_mode="r"))
        same = np.array_equal(traj[:, :, 0:3], run.x)
        print(f"  np.load(trajectory.npy) of the CLI's run: {loaded * 1000:.1f} ms "
              f"(memory-mapped: {mapped * 1000:.2f} ms); the same positions: {same}")

    # 3. Stepping from a Python loop: findpath.step per step against the same loop of
    # findpath::step in C++ (Example 1, 2,000 steps, 1 thread), alternated; and at 10,000 objects
    # a Python loop of steps against simulate's engines for the same steps (every core).
    m = findpath.Model(EXAMPLE1, threads=1)
    py_steps, cpp_steps = [], []
    for _ in range(args.repeat):
        d = findpath.Data(m)
        start = time.perf_counter()
        for _ in range(2000):
            findpath.step(m, d)
        py_steps.append((time.perf_counter() - start) / 2000)
        cpp_steps.append(findpath._findpath._time_steps(m._native, 2000) / 2000)
    a, b = statistics.median(py_steps), statistics.median(cpp_steps)
    print(f"Example 1, 2000 steps from a loop, median of {args.repeat}, 1 thread: "
          f"findpath.step {a * 1e6:.2f} us a step, findpath::step in C++ {b * 1e6:.2f} us: "
          f"{(a - b) * 1e6:+.2f} us a step from Python")
    big = findpath.Model(sc)
    loops, sims = [], []
    for _ in range(args.repeat):
        start = time.perf_counter()
        d = findpath.Data(big)  # the start's evaluation, as simulate's engines count it
        for _ in range(args.steps):
            findpath.step(big, d)
        loops.append(time.perf_counter() - start)
        sims.append(findpath.simulate(sc).seconds)
    a, b = statistics.median(loops), statistics.median(sims)
    print(f"{args.count} objects, {args.steps} steps, every core: a Python loop of findpath.step "
          f"{a:.3f} s, simulate's engines {b:.3f} s: {100 * (a - b) / b:+.1f}%")


if __name__ == "__main__":
    main()
