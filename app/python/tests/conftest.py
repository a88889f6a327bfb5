"""What the Python tests share: the findpath executable beside the module (FINDPATH_EXE, set by
CTest) and the repository's scenarios."""

import json
import os
import pathlib
import signal
import subprocess
import sys
import time

import numpy as np
import pytest

ROOT = pathlib.Path(__file__).resolve().parents[3]
SCENARIOS = ROOT / "assets" / "scenarios"


@pytest.fixture(scope="session")
def exe():
    path = os.environ.get("FINDPATH_EXE")
    if not path:
        pytest.fail("FINDPATH_EXE is not set: run the Python tests through CTest")
    return path


def cli(exe, *args, check=True):
    """Runs the findpath executable; returns the CompletedProcess."""
    done = subprocess.run([exe, *map(str, args)], capture_output=True, text=True)
    if check and done.returncode not in (0, 3):
        raise AssertionError(f"findpath {' '.join(map(str, args))} gave {done.returncode}: "
                             f"{done.stderr}")
    return done


def cli_run(exe, command, scenario, out, *extra):
    """`findpath COMMAND SCENARIO --trajectory npy --out OUT -q --no-plots`: the trajectory
    (samples x objects x 9), the times, report.json as a dict, and the exit code."""
    done = cli(exe, command, scenario, "--trajectory", "npy", "--out", out, "-q", "--no-plots",
               *extra)
    traj = np.load(pathlib.Path(out) / "trajectory.npy")
    t = np.load(pathlib.Path(out) / "time.npy")
    report = json.loads((pathlib.Path(out) / "report.json").read_text())
    return traj, t, report, done.returncode


def interrupt_child(code, wait):
    """Runs `python -c code`, a child that prints "ready", starts long work, and on
    KeyboardInterrupt prints "interrupted MONOTONIC-TIME" and exits 42; sends it SIGINT `wait`
    seconds after "ready". Returns the seconds from SIGINT to "interrupted" and the lines the
    child printed after that."""
    child = subprocess.Popen([sys.executable, "-c", code], stdout=subprocess.PIPE,
                             stderr=subprocess.PIPE, text=True, env=os.environ)
    def said():  # the child's stderr, without waiting on a child that goes on
        child.kill()
        return child.communicate(timeout=60)[1]

    try:
        if child.stdout.readline().strip() != "ready":
            raise AssertionError(said())
        time.sleep(wait)
        sent = time.monotonic()
        child.send_signal(signal.SIGINT)
        line = child.stdout.readline().split()
        if not (line and line[0] == "interrupted"):
            raise AssertionError(f"{line}: {said()}")
        rest, err = child.communicate(timeout=60)
        assert child.returncode == 42, err
    finally:
        child.kill()
        child.wait()
    return float(line[1]) - sent, rest.splitlines()


def records(table):
    """A table sweep(), tune() or read_table() gave (a DataFrame where pandas is installed, else
    a NumPy structured array) as a structured array."""
    if isinstance(table, np.ndarray):
        return table
    return table.to_records(index=False)
