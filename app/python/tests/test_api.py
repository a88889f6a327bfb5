"""The package as a user meets it: loading and editing scenarios, the generators, the run's
attributes, the docstrings and the stub."""

import inspect
import pathlib
import pydoc

import numpy as np

import findpath
from conftest import SCENARIOS


def test_a_scenario_round_trips_through_dict_and_json():
    sc = findpath.load(SCENARIOS / "example2.json")
    assert sc.file == str(SCENARIOS / "example2.json") and sc.name == "example2"
    assert len(sc) == len(sc.names) > 0
    again = findpath.Scenario.from_dict(sc.to_dict())
    assert again.to_json() == sc.to_json() and again.file == "<dict>"
    assert findpath.Scenario.from_json(sc.to_json()).to_dict() == sc.to_dict()
    assert "example2" in repr(sc)


def test_an_edit_changes_the_run():
    d = findpath.load(SCENARIOS / "example1.json").to_dict()
    base = findpath.simulate(findpath.Scenario.from_dict(d))
    d["objects"][0]["convergence"] = 2.0
    edited = findpath.simulate(findpath.Scenario.from_dict(d))
    first = [r.report["objects"][0]["time_to_target"] for r in (base, edited)]
    assert first[0] != first[1] and not np.array_equal(base.x, edited.x)
    assert np.array_equal(base.x[0], edited.x[0])  # the same start


def test_every_layout_generates():
    for make, n in ((findpath.generate.sphere_swap, 30), (findpath.generate.ring_swap, 12),
                    (findpath.generate.lattice, 27), (findpath.generate.random, 20)):
        sc = make(n)
        assert len(sc) == n and sc.file.startswith("<generated ")
    rings = findpath.generate.sphere_swap(layout="rings")
    assert len(rings) == 637
    seeded = [findpath.generate.random(20, seed=s).to_json() for s in (1, 1, 2)]
    assert seeded[0] == seeded[1] != seeded[2]


def test_a_run_holds_arrays_report_and_verdict():
    run = findpath.simulate(SCENARIOS / "example1.json", sample_every=10)
    n = len(run.names)
    assert run.x.shape == run.v.shape == run.u.shape == (len(run.t), n, 3) == (len(run), 3, 3)
    assert run.t[0] == 0.0 and run.t[-1] == run.report["reached"]
    assert np.all(np.diff(run.t) > 0)
    assert run.verdict == "ok" and run.exit_code == 0 and run.contacts is None
    assert run.collision_free is None and run.seconds > 0
    assert run.report["samples"] == len(run.t)
    # Positions end inside the targets the report says they reached.
    for i, o in enumerate(run.report["objects"]):
        assert np.array_equal(run.x[-1, i], o["final_position"])
    assert run.x is run.x  # the same view each time
    assert "example1" in repr(run)


def test_help_explains():
    text = pydoc.render_doc(findpath.simulate, renderer=pydoc.plaintext)
    for words in ("sample_every", "controller", "KeyboardInterrupt", "Returns", "report.json"):
        assert words in text
    for obj in (findpath, findpath.Scenario, findpath.Run, findpath.load, findpath.validate,
                findpath.generate, findpath.ScenarioError, findpath.UsageError,
                findpath.ResourceError, findpath.OutputError):
        assert inspect.getdoc(obj), obj
    for name in findpath.generate.__all__:
        assert inspect.getdoc(getattr(findpath.generate, name))
    for name in ("t", "x", "v", "u", "report", "verdict", "contacts", "collision_free"):
        assert inspect.getdoc(getattr(findpath.Run, name)), name


def test_the_stub_names_what_the_package_has():
    stub = (pathlib.Path(findpath.__file__).parent / "__init__.pyi").read_text()
    for name in findpath.__all__:
        if name != "generate":
            assert f"def {name}(" in stub or f"class {name}" in stub, name
    signature = inspect.signature(findpath.simulate)
    for p in signature.parameters:
        assert f"    {p}:" in stub or f"{p}:" in stub, p
