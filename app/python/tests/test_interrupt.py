"""Ctrl-C in a long run: KeyboardInterrupt within a fraction of a second, even with 10,000
objects, and the process goes on as Python does after any KeyboardInterrupt."""

import textwrap

from conftest import interrupt_child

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
    latency, after = interrupt_child(CHILD.format(count=count), wait)
    assert after and after[0].startswith("after ")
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
        # 40,000 runs of Example 1 (about 10 ms each): minutes, far longer than the test waits.
        findpath.sweep({scenario!r}, {{"alpha": "1..400", "beta": "1..100"}}, out={out!r},
                       jobs=2)
    except KeyboardInterrupt:
        print("interrupted", time.monotonic(), flush=True)
        sys.exit(42)
    print("finished", flush=True)
""")


def test_ctrl_c_in_a_sweep_keeps_the_rows_done(tmp_path):
    import json
    from conftest import SCENARIOS
    out = tmp_path / "study"
    latency, _ = interrupt_child(SWEEP.format(scenario=str(SCENARIOS / "example1.json"),
                                              out=str(out)), 2.0)
    # The runs under way stop at their step under way, and give no row.
    assert latency < 5.0
    rows = (out / "sweep.csv").read_text().splitlines()
    report = json.loads((out / "report.json").read_text())
    assert 1 < len(rows) < 40001 and report["interrupted"] is True
    assert report["rows"] == len(rows) - 1
    # Whole rows only: each has the header's cells.
    assert all(r.count(",") == rows[0].count(",") for r in rows)
