"""Every error path: the exception class, its .file and .field, and the CLI's own message."""

import json
import math

import pytest

import findpath
from conftest import SCENARIOS, cli


def example1():
    return json.loads((SCENARIOS / "example1.json").read_text())


def cli_message(exe, *args):
    """The CLI's error line without "findpath: " and CLI11's "(see ... --help)"."""
    done = cli(exe, *args, check=False)
    assert done.returncode == 2, done.stderr
    line = done.stderr.strip().splitlines()[-1]
    assert line.startswith("findpath: ")
    return line[len("findpath: "):]


def write(tmp_path, d, name="bad.json"):
    path = tmp_path / name
    path.write_text(json.dumps(d) if not isinstance(d, str) else d)
    return path


@pytest.mark.parametrize("edit, field", [
    (lambda d: d["objects"][0].update(radius=-4), "objects[0].radius"),
    (lambda d: d["objects"][1].update(position=[1, 2]), "objects[1].position"),
    (lambda d: d.update(step="small"), "step"),
    (lambda d: d.pop("objects"), "objects"),
    (lambda d: d.update(controller="best"), "controller"),
    (lambda d: d["objects"][2]["target"].update(radius=0), "objects[2].target.radius"),
])
def test_a_bad_field_names_file_and_field_with_the_cli_message(exe, tmp_path, edit, field):
    d = example1()
    edit(d)
    path = write(tmp_path, d)
    expected = cli_message(exe, "simulate", path, "--out", tmp_path / "o", "-q")
    for call in (findpath.load, findpath.simulate, findpath.validate):
        with pytest.raises(findpath.ScenarioError) as e:
            call(path)
        assert e.value.file == str(path)
        assert e.value.field == field
        assert str(e.value) == expected
        assert isinstance(e.value, ValueError) and isinstance(e.value, findpath.Error)
    # The same edit made in Python: the same field and reason, the file "<dict>".
    with pytest.raises(findpath.ScenarioError) as e:
        findpath.Scenario.from_dict(d)
    assert e.value.file == "<dict>" and e.value.field == field
    assert str(e.value) == expected.replace(str(path), "<dict>", 1)
    assert e.value.reason and e.value.reason in expected


def test_what_the_model_refuses_names_the_file(exe, tmp_path):
    d = example1()
    d["objects"][1]["name"] = d["objects"][0]["name"]  # a name twice
    path = write(tmp_path, d)
    expected = cli_message(exe, "simulate", path, "--out", tmp_path / "o", "-q")
    with pytest.raises(findpath.ScenarioError) as e:
        findpath.simulate(path)
    assert e.value.file == str(path) and str(e.value) == expected
    with pytest.raises(findpath.ScenarioError) as e:
        findpath.simulate(findpath.Scenario.from_dict(d, file="mine"))
    assert e.value.file == "mine" and e.value.field == e.value.field and "mine" in str(e.value)


def test_malformed_and_missing_files(exe, tmp_path):
    path = write(tmp_path, '{"schema": 1, "name": ')
    expected = cli_message(exe, "simulate", path, "--out", tmp_path / "o", "-q")
    with pytest.raises(findpath.ScenarioError) as e:
        findpath.load(path)
    assert e.value.file == str(path) and str(e.value) == expected and "line" in str(e.value)
    missing = tmp_path / "nowhere.json"
    expected = cli_message(exe, "simulate", missing, "--out", tmp_path / "o", "-q")
    with pytest.raises(findpath.ScenarioError) as e:
        findpath.simulate(missing)
    assert e.value.file == str(missing) and str(e.value) == expected


def test_what_json_cannot_hold_is_refused_by_field():
    d = example1()
    d["objects"][0]["radius"] = math.nan
    with pytest.raises(findpath.ScenarioError) as e:
        findpath.Scenario.from_dict(d)
    assert e.value.field == "objects[0].radius" and "finite" in str(e.value)
    d = example1()
    d["alpha"] = object()
    with pytest.raises(findpath.ScenarioError) as e:
        findpath.Scenario.from_dict(d)
    assert e.value.field == "alpha"
    with pytest.raises(findpath.ScenarioError) as e:
        findpath.Scenario.from_dict([1, 2])
    assert e.value.file == "<dict>"
    with pytest.raises(TypeError):
        findpath.simulate(42)


def test_numpy_values_are_taken_as_numbers():
    np = pytest.importorskip("numpy")
    d = example1()
    d["objects"][0]["position"] = np.array([200.0, 90.0, 200.0])
    d["alpha"] = np.float64(6.0)
    assert findpath.Scenario.from_dict(d).to_dict() == findpath.Scenario.from_dict(
        example1()).to_dict()


@pytest.mark.parametrize("kwargs, keyword", [
    (dict(controller="best"), "controller"),
    (dict(avoidance="edge"), "avoidance"),
    (dict(threads=-1), "threads"),
    (dict(sample_every=0), "sample_every"),
])
def test_bad_arguments_name_their_keyword(kwargs, keyword):
    with pytest.raises(findpath.UsageError) as e:
        findpath.simulate(SCENARIOS / "example1.json", **kwargs)
    assert e.value.keyword == keyword and str(e.value).startswith(keyword + ": expected")


def test_a_physics_step_is_checked_as_the_cli_checks_it(exe, tmp_path):
    path = SCENARIOS / "example1.json"
    expected = cli_message(exe, "validate", path, "--physics-step", "0.003", "--out",
                           tmp_path / "o", "-q")
    with pytest.raises(findpath.UsageError) as e:
        findpath.validate(path, physics_step=0.003)
    assert e.value.option == "--physics-step" and e.value.keyword == "physics_step"
    assert str(e.value) == expected
    with pytest.raises(findpath.UsageError) as e:
        findpath.validate(path, physics_step=-1)
    assert e.value.keyword == "physics_step"


def test_samples_that_would_not_fit_in_memory_are_refused_up_front():
    d = example1()
    d["duration"] = 1e6
    d["step"] = 1e-3  # a thousand million samples of three objects: about 230 GB
    with pytest.raises(findpath.ResourceError) as e:
        findpath.simulate(findpath.Scenario.from_dict(d, file="long"))
    assert e.value.file == "long" and e.value.field == "duration"
    k = int(str(e.value).split("sample_every=")[1].split()[0])
    assert k > 1
    # The advice holds: with it the run is accepted (and given a short duration, it runs).
    d["duration"] = 2e-2
    run = findpath.simulate(findpath.Scenario.from_dict(d), sample_every=k)
    assert len(run.t) == len(range(0, 21, k)) + (20 % k != 0)  # every k-th of 20 steps, the last
    assert isinstance(e.value, MemoryError)


@pytest.mark.parametrize("call, cli_args", [
    (lambda: findpath.generate.random(1), ["random", "--count", "1"]),
    (lambda: findpath.generate.sphere_swap(40, layout="rings"),
     ["sphere-swap", "--count", "40", "--layout", "rings"]),
    (lambda: findpath.generate.ring_swap(50, sphere_radius=10),
     ["ring-swap", "--count", "50", "--sphere-radius", "10"]),
])
def test_generate_refuses_as_the_cli_does(exe, tmp_path, call, cli_args):
    expected = cli_message(exe, "generate", *cli_args, "--out", tmp_path / "g.json")
    with pytest.raises(findpath.UsageError) as e:
        call()
    assert str(e.value) == expected
    assert e.value.option == expected.split(":")[0]
    assert e.value.keyword == e.value.option.lstrip("-").replace("-", "_")


@pytest.mark.parametrize("call, keyword", [
    (lambda: findpath.generate.sphere_swap(0), "count"),
    (lambda: findpath.generate.sphere_swap(10, layout="spiral"), "layout"),
    (lambda: findpath.generate.sphere_swap(10, object_radius=-1), "object_radius"),
    (lambda: findpath.generate.lattice(8, sphere_radius=math.inf), "sphere_radius"),
])
def test_generate_arguments_name_their_keyword(call, keyword):
    with pytest.raises(findpath.UsageError) as e:
        call()
    assert e.value.keyword == keyword
    # The option is always the CLI's spelling, whichever layer refused the value.
    assert e.value.option == "--" + keyword.replace("_", "-")


def test_a_bad_table_is_named_with_its_line_and_column(tmp_path):
    bad = tmp_path / "x.json"
    bad.write_text('{"name": "not a table"}\n')
    with pytest.raises(findpath.TableError) as e:
        findpath.read_table(bad)
    assert str(bad) in str(e.value) and "expected a sweep.csv or tune.csv" in str(e.value)
    assert isinstance(e.value, ValueError) and e.value.file == str(bad) and e.value.line == 1
    table = tmp_path / "sweep.csv"
    table.write_text("run,alpha,all_arrived\n0,1.5,true\n1,abc,false\n")
    with pytest.raises(findpath.TableError) as e:
        findpath.read_table(table)
    assert str(e.value) == f"{table}: line 3, column alpha: expected a number, got 'abc'"
    assert e.value.line == 3 and e.value.column == "alpha"
    table.write_text("run,alpha,all_arrived\n0,1.5\n")
    with pytest.raises(findpath.TableError) as e:
        findpath.read_table(table)
    assert str(e.value) == f"{table}: line 2: expected 3 cells, got 2 (a cut file?)"
