"""A 10,000-object run written by the CLI as .npy, loaded into NumPy without a parser (memory-
mapped: nothing is read until used), and a figure of the swarm's progress.

    python3 load_npy.py [--count 10000] [--steps 40] [--out swarm.png] [--findpath PATH]
    python3 load_npy.py --run renders/sphere-swap-10000   # a folder the CLI already wrote

Without --run it generates the sphere swap with findpath.generate, shortens it to --steps
steps, and runs `findpath simulate FILE --trajectory npy`.
"""

import argparse
import os
import pathlib
import shutil
import subprocess
import tempfile
import time

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

import findpath  # noqa: E402


def cli_run(count, steps, exe, folder):
    d = findpath.generate.sphere_swap(count).to_dict()
    d["duration"] = steps * d["step"]
    scenario = pathlib.Path(folder) / "swarm.json"
    findpath.Scenario.from_dict(d).save(scenario)
    out = pathlib.Path(folder) / "run"
    start = time.monotonic()
    done = subprocess.run([exe, "simulate", str(scenario), "--trajectory", "npy", "--out",
                           str(out), "-q", "--no-plots"])
    if done.returncode not in (0, 3):  # 3: not every object home, as expected of a short run
        raise SystemExit(f"findpath simulate failed with exit code {done.returncode}")
    print(f"findpath simulate: {count} objects, {steps} steps in {time.monotonic() - start:.1f} s")
    return out


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--run", help="a run folder with trajectory.npy and time.npy")
    parser.add_argument("--count", type=int, default=10000, help="objects (default 10000)")
    parser.add_argument("--steps", type=int, default=40, help="steps to run (default 40)")
    parser.add_argument("--findpath", default=os.environ.get("FINDPATH_EXE") or "findpath",
                        help="the findpath executable (default: $FINDPATH_EXE or findpath)")
    parser.add_argument("--out", default="swarm.png", help="the figure (default swarm.png)")
    args = parser.parse_args()

    with tempfile.TemporaryDirectory() as tmp:
        exe = shutil.which(args.findpath) or args.findpath
        folder = pathlib.Path(args.run) if args.run else cli_run(args.count, args.steps, exe, tmp)
        start = time.monotonic()
        traj = np.load(folder / "trajectory.npy", mmap_mode="r")  # samples x objects x 9
        t = np.load(folder / "time.npy")
        print(f"loaded {traj.shape} (x, y, z, vx, vy, vz, ux, uy, uz) in "
              f"{(time.monotonic() - start) * 1000:.1f} ms, memory-mapped")
        x, v = traj[:, :, 0:3], traj[:, :, 3:6]
        speed = np.linalg.norm(v, axis=2)  # samples x objects: read here
        radius = np.linalg.norm(x, axis=2)
        fig, (left, right) = plt.subplots(1, 2, figsize=(10, 4), layout="constrained")
        for q, label in ((50, "median"), (90, "90th percentile"), (100, "fastest")):
            left.plot(t, np.percentile(speed, q, axis=1), label=label)
        left.set(xlabel="t (s)", ylabel="speed", title=f"{traj.shape[1]} objects: speeds")
        left.legend()
        right.hist(radius[-1], bins=50)
        right.set(xlabel="distance from the centre at the end", title="where the swarm is")
        fig.savefig(args.out, dpi=100)
    print(f"wrote {args.out}")


if __name__ == "__main__":
    main()
