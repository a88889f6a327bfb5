"""The Python run is the CLI's run: the same bits in the trajectory and the same report.json,
for Examples 1 and 2 and a generated swarm, with simulate and with validate."""

import json
import sys

import numpy as np
import pytest

import findpath
from conftest import SCENARIOS, cli, cli_run, records

try:
    import pandas
except ImportError:
    pandas = None


def same_bits(a, b):
    a, b = np.ascontiguousarray(a), np.ascontiguousarray(b)
    return a.shape == b.shape and a.dtype == b.dtype and a.tobytes() == b.tobytes()


def check_same(run, traj, t, report, code):
    assert same_bits(run.t, t)
    assert same_bits(run.x, traj[:, :, 0:3])
    assert same_bits(run.v, traj[:, :, 3:6])
    assert same_bits(run.u, traj[:, :, 6:9])
    # Every key and value of report.json but the file the CLI wrote the samples to.
    assert report["trajectory"] == "trajectory.npy and time.npy"
    assert run.report["trajectory"] is None
    mine = dict(run.report, trajectory=report["trajectory"])
    assert mine == report
    assert json.dumps(mine, sort_keys=True) == json.dumps(report, sort_keys=True)
    assert run.exit_code == code
    assert run.names == [o["name"] for o in report["objects"]]


@pytest.mark.parametrize("name", ["example1", "example2"])
def test_simulate_gives_the_cli_bits(exe, tmp_path, name):
    path = SCENARIOS / f"{name}.json"
    traj, t, report, code = cli_run(exe, "simulate", path, tmp_path / "cli")
    run = findpath.simulate(path)
    assert run.engine == "rk4" and run.x.shape == (len(t), len(report["objects"]), 3)
    check_same(run, traj, t, report, code)
    # A scenario loaded first, and every thread count, give the same bits.
    again = findpath.simulate(findpath.load(path), threads=1)
    assert same_bits(again.x, run.x) and again.report == run.report


def test_overrides_and_sample_every_are_the_cli_options(exe, tmp_path):
    path = SCENARIOS / "example1.json"
    traj, t, report, code = cli_run(exe, "simulate", path, tmp_path / "cli", "--controller",
                                    "paper", "--avoidance", "solid", "--sample-every", "7")
    run = findpath.simulate(path, controller="paper", avoidance="solid", sample_every=7)
    assert report["controller"] == "paper" and report["avoidance"] == "solid"
    check_same(run, traj, t, report, code)


def test_validate_gives_the_cli_bits(exe, tmp_path):
    path = SCENARIOS / "example1.json"
    traj, t, report, code = cli_run(exe, "validate", path, tmp_path / "cli")
    run = findpath.validate(path)
    assert run.engine == "bullet"
    check_same(run, traj, t, report, code)
    assert run.collision_free is report["collision_free"]
    assert run.contacts == report["contacts"]
    assert run.verdict == {0: "ok", 1: "contact", 3: "not_arrived"}[code]


def test_a_generated_swarm_is_the_cli_swarm_and_runs_to_the_same_bits(exe, tmp_path):
    cli(exe, "generate", "sphere-swap", "--count", "24", "--out", tmp_path / "swap.json", "-q")
    made = findpath.generate.sphere_swap(24)
    assert made.to_json() == (tmp_path / "swap.json").read_text()
    # A short run of it (the generated duration is long): the same edit for both.
    d = made.to_dict()
    d["duration"] = 12
    edited = findpath.Scenario.from_dict(d)
    edited.save(tmp_path / "short.json")
    traj, t, report, code = cli_run(exe, "simulate", tmp_path / "short.json", tmp_path / "cli")
    run = findpath.simulate(edited)
    assert run.x.shape[1] == 24
    check_same(run, traj, t, report, code)


def test_the_verdict_is_the_exit_code(exe, tmp_path):
    # Example 1 under the paper's controller with a short duration: not all home (exit 3).
    d = findpath.load(SCENARIOS / "example1.json").to_dict()
    d["duration"] = 5
    sc = findpath.Scenario.from_dict(d)
    sc.save(tmp_path / "short.json")
    code = cli(exe, "simulate", tmp_path / "short.json", "--out", tmp_path / "o", "-q",
               "--no-plots", "--trajectory", "none").returncode
    run = findpath.simulate(sc)
    assert code == 3 and run.exit_code == 3 and run.verdict == "not_arrived"
    assert "not arrived" in run.verdict_line


def test_sweep_writes_the_cli_rows(exe, tmp_path, monkeypatch):
    path = SCENARIOS / "example1.json"
    cli(exe, "sweep", path, "--vary", "alpha=4,6", "--out", tmp_path / "cli", "-q", "--no-plots",
        "--jobs", "2")
    table = records(findpath.sweep(path, {"alpha": [4, 6]}, out=tmp_path / "py", jobs=2))
    expected = (tmp_path / "cli" / "sweep.csv").read_bytes()
    assert (tmp_path / "py" / "sweep.csv").read_bytes() == expected
    header = expected.decode().splitlines()[0].split(",")
    assert list(table.dtype.names) == header
    assert list(table["alpha"]) == [4.0, 6.0] and list(table["run"]) == [0, 1]
    assert table["collision_free"].dtype == bool
    # The CLI's range syntax, and a temporary folder: the same rows.
    again = records(findpath.sweep(path, {"alpha": "4..6..2"}))
    assert again.tobytes() == table.tobytes()
    # The same table in both forms: a DataFrame where pandas is installed, a structured array
    # where it is not (hidden here).
    frame = findpath.read_table(tmp_path / "py" / "sweep.csv")
    if pandas is not None:
        assert isinstance(frame, pandas.DataFrame) and list(frame.columns) == header
        assert list(frame["alpha"]) == [4.0, 6.0] and frame["collision_free"].dtype == bool
    monkeypatch.setitem(sys.modules, "pandas", None)
    plain = findpath.read_table(tmp_path / "py" / "sweep.csv")
    assert isinstance(plain, np.ndarray) and plain.tobytes() == table.tobytes()
    with pytest.raises(findpath.UsageError) as e:
        findpath.sweep(path, {"speed": [1]})
    assert "speed" in str(e.value)
