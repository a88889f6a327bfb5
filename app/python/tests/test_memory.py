"""A 10,000-object trajectory is not copied into NumPy: the arrays are views of the run's own
buffer (no new memory, the run kept alive as their base)."""

import resource

import numpy as np

import findpath


def rss():
    with open("/proc/self/statm") as f:
        return int(f.read().split()[1]) * resource.getpagesize()


def test_a_10000_object_trajectory_is_viewed_not_copied():
    d = findpath.generate.sphere_swap(10000).to_dict()
    d["duration"] = 12 * d["step"]
    run = findpath.simulate(findpath.Scenario.from_dict(d))
    samples, n = len(run.t), 10000
    assert n == len(run.names) and samples == 13
    size = samples * n * 9 * 8  # x, v and u of every sample
    before = rss()
    native = run._native
    x, v, u, t = native.x, native.v, native.u, native.t
    after = rss()
    # A copy of x, v and u would add `size` bytes (9.4 MB here); the views add none.
    assert after - before < size / 20, (after - before, size)
    for a in (x, v, u):
        assert a.shape == (samples, n, 3) and a.dtype == np.float64
        assert not a.flags.owndata and not a.flags.writeable
        assert a.base is native
    # One buffer: each sample's x, v, u in turn, each column-major (every object's x, then y, z).
    start = x.__array_interface__["data"][0]
    assert v.__array_interface__["data"][0] == start + 3 * n * 8
    assert u.__array_interface__["data"][0] == start + 6 * n * 8
    assert x.strides == (9 * n * 8, 8, n * 8)
    # The arrays keep the run's memory alive after the run itself is gone.
    last = np.array(x[-1])
    del run, native
    assert np.array_equal(x[-1], last) and np.isfinite(u).all()
    # The data are the run's: the start is the scenario's positions.
    first = np.array([o["position"] for o in d["objects"]])
    assert np.array_equal(x[0], first)
