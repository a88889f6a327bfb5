"""Ctrl-C in a long run: KeyboardInterrupt within a fraction of a second, even with 10,000
objects, and the process goes on as Python does after any KeyboardInterrupt."""

import os
import signal
import subprocess
import sys
import textwrap
import time

CHILD = textwrap.dedent("""
    import sys, time
    import findpath
    d = findpath.generate.sphere_swap({count}).to_dict()
    d["duration"] = 100000 * d["step"]  # far longer than the test waits
    sc = findpath.Scenario.from_dict(d)
    print("ready", flush=True)
    try:
        findpath.simulate(sc, threads=1, sample_every=1000)
    except KeyboardInterrupt:
        print("interrupted", time.monotonic(), flush=True)
        # The interpreter is fine afterwards: another (short) run.
        d["duration"] = 2 * d["step"]
        print("after", findpath.simulate(findpath.Scenario.from_dict(d)).x.shape, flush=True)
        sys.exit(42)
    print("finished", flush=True)
""")


def interrupt(count, wait):
    child = subprocess.Popen([sys.executable, "-c", CHILD.format(count=count)],
                             stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True,
                             env=os.environ)
    try:
        assert child.stdout.readline().strip() == "ready"
        time.sleep(wait)  # the model compiled and the run under way
        sent = time.monotonic()
        child.send_signal(signal.SIGINT)
        line = child.stdout.readline().split()
        assert line and line[0] == "interrupted", child.stderr.read()
        latency = float(line[1]) - sent
        after = child.stdout.readline().split()
        assert after[0] == "after" and child.wait(60) == 42, child.stderr.read()
    finally:
        child.kill()
        child.wait()
    print(f"{count} objects: KeyboardInterrupt {latency * 1000:.0f} ms after SIGINT")
    return latency


def test_ctrl_c_interrupts_a_small_run_at_once():
    assert interrupt(50, 0.5) < 0.5


def test_ctrl_c_interrupts_a_10000_object_run_within_a_fraction_of_a_second():
    assert interrupt(10000, 1.5) < 1.0  # the model compiles in about 0.3 s


SWEEP = textwrap.dedent("""
    import sys, time
    import findpath
    print("ready", flush=True)
    try:
        findpath.sweep({scenario!r}, {{"alpha": "1..400"}}, out={out!r}, jobs=2)
    except KeyboardInterrupt:
        print("interrupted", time.monotonic(), flush=True)
        sys.exit(42)
    print("finished", flush=True)
""")


def test_ctrl_c_in_a_sweep_keeps_the_rows_done(tmp_path):
    import json
    from conftest import SCENARIOS
    out = tmp_path / "study"
    child = subprocess.Popen(
        [sys.executable, "-c", SWEEP.format(scenario=str(SCENARIOS / "example1.json"),
                                            out=str(out))],
        stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True, env=os.environ)
    try:
        assert child.stdout.readline().strip() == "ready"
        time.sleep(2.0)
        sent = time.monotonic()
        child.send_signal(signal.SIGINT)
        line = child.stdout.readline().split()
        assert line and line[0] == "interrupted", child.stderr.read()
        assert child.wait(60) == 42
    finally:
        child.kill()
        child.wait()
    # The runs under way finish first (each a few tenths of a second here).
    assert float(line[1]) - sent < 5.0
    rows = (out / "sweep.csv").read_text().splitlines()
    report = json.loads((out / "report.json").read_text())
    assert 1 < len(rows) < 401 and report["interrupted"] is True
    assert report["rows"] == len(rows) - 1
    # Whole rows only: each has the header's cells.
    assert all(r.count(",") == rows[0].count(",") for r in rows)
