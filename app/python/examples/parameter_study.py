"""A parameter study in a loop: Example 1 of the paper with the convergence gain of every
object swept, each run's makespan and closest approach taken from its report, and a figure.

    python3 parameter_study.py [--values 8] [--out study.png]
"""

import argparse
import pathlib

import matplotlib

matplotlib.use("Agg")  # no display needed
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

import findpath  # noqa: E402

HERE = pathlib.Path(__file__).resolve().parent
EXAMPLE1 = HERE.parents[2] / "assets" / "scenarios" / "example1.json"


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--values", type=int, default=8, help="gains to try (default 8)")
    parser.add_argument("--out", default="study.png", help="the figure (default study.png)")
    args = parser.parse_args()

    base = findpath.load(EXAMPLE1).to_dict()
    gains = np.linspace(2.0, 9.0, args.values)
    makespan, closest, runs = [], [], []
    for rho in gains:
        d = {**base, "objects": [{**o, "convergence": float(rho)} for o in base["objects"]]}
        run = findpath.simulate(findpath.Scenario.from_dict(d, file=f"rho={rho:g}"))
        rep = run.report
        makespan.append(rep["makespan"] if rep["makespan"] is not None else np.nan)
        closest.append(rep["min_clearance"]["solid"]["value"])
        runs.append(run)
        print(f"rho = {rho:5.2f}: {run.verdict:11s} makespan {makespan[-1]:7.2f} s, "
              f"closest {closest[-1]:6.2f}")

    fig, (left, right) = plt.subplots(1, 2, figsize=(10, 4), layout="constrained")
    left.plot(gains, makespan, "o-", label="makespan (s)")
    left.plot(gains, closest, "s-", label="closest approach, surface to surface")
    left.set(xlabel="convergence gain rho (every object)",
             title="Example 1: gain against time and clearance")
    left.legend()
    for run, rho in zip(runs[:: max(1, len(runs) // 4)], gains[:: max(1, len(runs) // 4)]):
        for i, name in enumerate(run.names):
            right.plot(run.x[:, i, 0], run.x[:, i, 1], lw=0.8,
                       label=f"rho {rho:g}" if i == 0 else None)
    right.set(aspect="equal", xlabel="x", ylabel="y", title="paths (x, y)")
    right.legend(fontsize="small")
    fig.savefig(args.out, dpi=100)
    print(f"wrote {args.out}")


if __name__ == "__main__":
    main()
