"""Stepping a Data from one's own loop (findpath.Model, Data, step, advance, forward, reset):
simulate's bits, copies that step as their originals do, a state written from outside checked
before the next step, and failures as StepFailed."""

import copy

import numpy as np
import pytest

import findpath
from conftest import SCENARIOS


def same_bits(a, b):
    a, b = np.ascontiguousarray(a), np.ascontiguousarray(b)
    return a.shape == b.shape and a.tobytes() == b.tobytes()


@pytest.fixture(scope="module")
def example1():
    return findpath.Model(SCENARIOS / "example1.json")


def test_a_loop_of_steps_gives_simulates_bits(example1):
    run = findpath.simulate(SCENARIOS / "example1.json")
    d = findpath.Data(example1)
    assert same_bits(d.x, run.x[0]) and same_bits(d.u, run.u[0])
    for s in range(1, len(run.t)):
        findpath.step(example1, d)
        assert d.t == run.t[s]
        assert same_bits(d.x, run.x[s]), f"sample {s}"
        assert same_bits(d.v, run.v[s]) and same_bits(d.u, run.u[s])
    assert d.steps == len(run.t) - 1


def test_a_copy_steps_to_its_originals_bits_and_is_its_own(example1):
    d = findpath.Data(example1)
    findpath.advance(example1, d, 4.0)
    c, cc = d.copy(), copy.deepcopy(d)
    for data in (d, c, cc):
        findpath.advance(example1, data, 9.0)
    assert same_bits(c.x, d.x) and same_bits(cc.v, d.v) and c.liapunov == d.liapunov
    before = d.x.copy()
    findpath.step(example1, c)
    assert same_bits(d.x, before) and not same_bits(c.x, d.x)


def test_reset_is_a_fresh_data_and_advance_lands_on_t(example1):
    fresh = findpath.Data(example1)
    d = findpath.Data(example1)
    findpath.advance(example1, d, 2.345)
    assert d.t == 2.345
    findpath.reset(example1, d)
    assert d.t == 0.0 and same_bits(d.x, fresh.x) and d.liapunov == fresh.liapunov
    with pytest.raises(findpath.UsageError):
        findpath.advance(example1, d, -1.0)
    other = findpath.Model(SCENARIOS / "example1.json")
    with pytest.raises(findpath.UsageError):
        findpath.step(other, d)


def test_a_state_written_from_outside_is_taken_and_checked(example1):
    d = findpath.Data(example1)
    with pytest.raises(ValueError):
        d.u[0, 0] = 1.0  # the control is the controller's
    l0 = d.liapunov
    d.x[0] += [0.5, 0.0, 0.0]  # a position read from a motion-capture system, say
    findpath.forward(example1, d)
    assert d.liapunov != l0 and d.t == 0.0
    moved = d.copy()
    findpath.step(example1, moved)
    plain = findpath.Data(example1)
    findpath.step(example1, plain)
    assert not same_bits(moved.x, plain.x)
    # Into another object's avoided sphere: refused, naming both, the state kept.
    d.x[0] = d.x[1]
    with pytest.raises(findpath.StepFailed) as failed:
        findpath.step(example1, d)
    assert failed.value.kind == "left_domain"
    assert failed.value.objects == ["A1", "A2"]
    assert "entered the avoided sphere of object A2" in str(failed.value)
    d.v[2, 1] = np.nan
    with pytest.raises(findpath.StepFailed) as nan:
        findpath.forward(example1, d)
    assert nan.value.kind == "not_finite" and nan.value.objects == ["A3"]


def test_a_failed_step_raises_with_its_kind_and_time():
    d = findpath.load(SCENARIOS / "example1.json").to_dict()
    d["step"] = 0.5  # RK4 diverges at t = 12 s
    m = findpath.Model(findpath.Scenario.from_dict(d))
    d = findpath.Data(m)
    with pytest.raises(findpath.StepFailed) as failed:
        findpath.advance(m, d, m.duration)
    assert failed.value.kind in ("left_domain", "diverged", "not_finite")
    assert 0.0 < failed.value.t < m.duration
    assert d.t < failed.value.t + 1e-12  # the last good state is kept
    assert np.isfinite(d.x).all()


def test_a_judge_in_lockstep_is_validates_bullet_run():
    m = findpath.Model(SCENARIOS / "example1.json")
    d, j = findpath.Data(m), findpath.Judge(m)
    while d.t < m.duration:
        findpath.step(m, d, judge=j)
    assert j.t == d.t == m.duration
    assert j.collision_free and len(j.contacts) == 0
    run = findpath.validate(SCENARIOS / "example1.json")
    assert same_bits(j.x, run.x[-1])  # the same Bullet world, stepped the same way
    assert 0.0 < np.abs(j.x - d.x).max() < 0.01  # beside RK4's, not the same numbers


def test_a_judge_reports_the_contacts_validate_reports():
    # The printed controller (eq. 4-6) lets A2 touch A3 in Bullet at t = 1.9 s.
    sc = findpath.load(SCENARIOS / "example1.json").to_dict()
    sc["controller"] = "paper"
    sc = findpath.Scenario.from_dict(sc)
    m = findpath.Model(sc)
    d, j = findpath.Data(m), findpath.Judge(m)
    findpath.advance(m, d, 5.0)
    j.advance(5.0)
    contacts = j.contacts
    assert not j.collision_free
    expected = [c for c in findpath.validate(sc).contacts if c["t_start"] < 5.0]
    assert [(c["a"], c["b"]) for c in expected] == list(zip(contacts["a"], contacts["b"]))
    assert contacts["t_start"][0] == pytest.approx(expected[0]["t_start"], abs=1e-12)
    assert contacts["max_depth"][0] == pytest.approx(expected[0]["max_depth"], rel=1e-12)
    with pytest.raises(findpath.UsageError):
        j.advance(1.0)  # back in time
    with pytest.raises(TypeError):
        findpath.step(m, d, judge=findpath.Judge(findpath.Model(sc)))


def test_set_target_sends_objects_elsewhere_from_this_state_on():
    m = findpath.Model(findpath.generate.ring_swap(12))
    d = findpath.Data(m)
    other = findpath.Data(m)
    findpath.advance(m, d, 10.0)
    before = d.targets
    sent = m.names[::2]
    for name in sent:  # half the crowd back to where it came from
        centre, radius = before[name]
        d.set_target(name, (-centre[0], -centre[1], centre[2]), radius)
    assert d.t == 10.0
    kept = d.copy()  # a copy keeps the new world
    findpath.advance(m, d, m.duration)
    for i, name in enumerate(m.names):
        centre, radius = d.targets[name]
        assert np.linalg.norm(d.x[i] - centre) < radius, name
        if name in sent:
            assert centre[0] == -before[name][0][0]
    assert kept.targets == d.targets
    # The model and its other Datas keep their world; reset brings it back.
    assert other.targets == before and findpath.Data(m).targets == before
    findpath.reset(m, d)
    assert d.targets == before


def test_set_target_refuses_a_world_the_state_cannot_be_in():
    m = findpath.Model(SCENARIOS / "example1.json")
    d = findpath.Data(m)
    findpath.advance(m, d, 2.0)
    world = d.targets
    # A1's target around A2: A2 would be inside what it avoids.
    with pytest.raises(findpath.StepFailed) as failed:
        d.set_target("A1", d.x[1], 2.0)
    assert failed.value.kind == "left_domain" and "A2" in failed.value.objects
    assert d.targets == world  # the old world stays, and steps on
    findpath.step(m, d)
    with pytest.raises(findpath.ScenarioError) as bad:
        d.set_target("A1", (0.0, 0.0, 0.0), -1.0)
    assert "radius" in bad.value.field
    with pytest.raises(findpath.UsageError):
        d.set_target("nobody", (0.0, 0.0, 0.0), 1.0)
