"""findpath.tune searches as `findpath tune` does: the same evaluations, files and best; the same
errors; Ctrl-C keeps what was evaluated."""

import json
import os
import textwrap

import pytest

import findpath
from conftest import SCENARIOS, cli, interrupt_child, records

EXAMPLE1 = SCENARIOS / "example1.json"


def files(folder):
    return sorted(p.relative_to(folder) for p in folder.rglob("*") if p.is_file())


def test_tune_writes_what_the_cli_tune_writes(exe, tmp_path):
    args = ["--vary", "alpha=2:12", "--vary", "beta=0.5:3", "--minimize", "makespan",
            "--require", "collision_free", "--require", "max_speed<=40", "--budget", "6",
            "--seed", "3"]
    done = cli(exe, "tune", EXAMPLE1, *args, "--out", tmp_path / "cli", "-q", "--no-plots")
    t = findpath.tune(EXAMPLE1, {"alpha": (2, 12), "beta": "0.5:3"}, minimize="makespan",
                      require=["collision_free", "max_speed<=40"], budget=6, seed=3,
                      out=tmp_path / "py")
    cli_dir, py_dir = tmp_path / "cli", tmp_path / "py"
    assert t.exit_code == done.returncode == 0 and t.out == str(py_dir)
    assert files(cli_dir) == files(py_dir)
    for name in files(cli_dir):
        if name.name == "report.json" and len(name.parts) == 1:
            continue  # its "seconds" differ
        assert (cli_dir / name).read_bytes() == (py_dir / name).read_bytes(), name
    report = json.loads((cli_dir / "report.json").read_text())
    del report["seconds"], t.report["seconds"]
    assert t.report == report
    # The Tuned says what the files say.
    assert t.feasible and t.best == report["best"]["parameters"] == t.closest
    assert t.objective == report["best"]["objective"]
    assert t.validate == report["validate"]["verdict"]
    table = records(t.table)
    assert len(table) == 6 and list(table["evaluation"]) == list(range(6))
    assert table["phase"][0] == "design" and table["feasible"].dtype == bool
    assert table["objective:makespan"][report["best"]["evaluation"]] == t.objective
    assert t.scenario.to_dict()["alpha"] == pytest.approx(t.best["alpha"])


def test_an_infeasible_tune_names_the_closest_and_a_temporary_folder_is_removed(tmp_path,
                                                                                monkeypatch):
    import tempfile
    monkeypatch.setattr(tempfile, "tempdir", str(tmp_path))
    t = findpath.tune(EXAMPLE1, {"alpha": (2, 12)}, require="min_clearance_solid>=1000",
                      budget=2)
    assert list(tmp_path.iterdir()) == []
    assert t.exit_code == 1 and not t.feasible and t.best is None
    assert t.closest is not None and set(t.closest) == {"alpha"}
    assert t.out is None and t.report["best"] is None
    assert records(t.table)["violation:min_clearance_solid>=1000"].min() > 0


@pytest.mark.parametrize("kwargs, cli_args", [
    (dict(vary={"alpha": (12, 2)}), ["--vary", "alpha=12.0:2.0"]),
    (dict(vary={"speed": (1, 2)}), ["--vary", "speed=1.0:2.0"]),
    (dict(vary={"alpha": (1, 2)}, require="speed<3"), ["--vary", "alpha=1.0:2.0", "--require",
                                                       "speed<3"]),
    (dict(vary={"alpha": (1, 2)}, require=["all_arrived", "all_arrived"]),
     ["--vary", "alpha=1.0:2.0", "--require", "all_arrived", "--require", "all_arrived"]),
])
def test_tune_refuses_as_the_cli_does(exe, tmp_path, kwargs, cli_args):
    done = cli(exe, "tune", EXAMPLE1, *cli_args, "--out", tmp_path / "o", "-q", check=False)
    assert done.returncode == 2
    with pytest.raises(findpath.UsageError) as e:
        findpath.tune(EXAMPLE1, out=tmp_path / "p", **kwargs)
    assert "findpath: " + str(e.value) == done.stderr.strip().splitlines()[0]
    assert e.value.keyword in ("vary", "require")
    assert not (tmp_path / "p").exists()


@pytest.mark.parametrize("kwargs, keyword", [
    (dict(vary=[("alpha", 1, 2)]), "vary"),
    (dict(vary={"alpha": (1, 2, 3)}), "vary"),
    (dict(vary={"alpha": (1, 2)}, minimize="speed"), "minimize"),
    (dict(vary={"alpha": (1, 2)}, engine="ode"), "engine"),
    (dict(vary={"alpha": (1, 2)}, budget=0), "budget"),
    (dict(vary={"alpha": (1, 2)}, jobs=-1), "jobs"),
    (dict(vary={"alpha": (1, 2)}, seed=-1), "seed"),
    (dict(vary={"alpha": (1, 2)}, budget=2**63), "budget"),
])
def test_tune_arguments_name_their_keyword(kwargs, keyword):
    with pytest.raises(findpath.UsageError) as e:
        findpath.tune(EXAMPLE1, **kwargs)
    assert e.value.keyword == keyword


TUNE = textwrap.dedent("""
    import sys, time
    import findpath
    print("ready", flush=True)
    try:
        findpath.tune({scenario!r}, {{"alpha": (1, 400)}}, budget=100000, out={out!r}, jobs=2)
    except KeyboardInterrupt:
        print("interrupted", time.monotonic(), flush=True)
        sys.exit(42)
    print("finished", flush=True)
""")


def test_a_dict_scenario_with_meshes_tunes_and_its_tuned_json_finds_them(tmp_path):
    d = json.loads((SCENARIOS / "warehouse.json").read_text())
    d["duration"] = 2.0
    sc = findpath.Scenario.from_dict(d, base=SCENARIOS)
    t = findpath.tune(sc, {"alpha": (1, 3)}, budget=1, out=tmp_path / "t")
    assert t.scenario is not None and len(t.scenario) == len(sc)
    tuned = json.loads((tmp_path / "t" / "tuned.json").read_text())
    assert all(os.path.isabs(o["mesh"]) for o in tuned["obstacles"] if "mesh" in o)


def test_ctrl_c_in_a_tune_keeps_what_was_evaluated(tmp_path):
    out = tmp_path / "tune"
    latency, _ = interrupt_child(TUNE.format(scenario=str(EXAMPLE1), out=str(out)), 2.0)
    # The evaluations under way stop; the best so far goes to tuned.json, and is not validated
    # again (that run may be as long as any evaluation: the user asked to stop).
    assert latency < 5.0
    report = json.loads((out / "report.json").read_text())
    rows = (out / "tune.csv").read_text().splitlines()
    assert report["interrupted"] is True and 1 < len(rows) < 100001
    assert report["evaluations"] == len(rows) - 1
    assert all(r.count(",") == rows[0].count(",") for r in rows)
    assert (out / "tuned.json").exists() and not (out / "best").exists()
    assert report["validate"] is None
