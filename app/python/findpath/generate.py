"""Generated scenarios of any size, as ``findpath generate`` writes them.

Each function returns a :class:`findpath.Scenario` with the local L, solid avoidance and the
adaptive integrator; ``scenario.save(path)`` writes the file the CLI would. Arguments outside
what generate takes raise :class:`findpath.UsageError` (``.keyword`` names the argument) with
the CLI's message.
"""

from . import Scenario, _findpath

__all__ = ["sphere_swap", "ring_swap", "lattice", "random"]


def _make(kind, count, sphere_radius, object_radius, range, layout, spacing, max_speed,
          max_acceleration, seed):
    return Scenario(_findpath.generate(kind, count, sphere_radius, object_radius, range, layout,
                                       spacing, max_speed, max_acceleration, seed))


def sphere_swap(count=None, *, sphere_radius=None, object_radius=1.5, range=None,
                layout="fibonacci", spacing=3.2, max_speed=None, max_acceleration=None):
    """Objects on a sphere, each sent to the point opposite (RVO2-3D's benchmark).

    Args:
        count: objects (default 800; not with layout="rings", which places its own).
        sphere_radius: the sphere's radius (default: about 8 object radii between neighbours,
            at least 100).
        object_radius: each object's radius (default 1.5).
        range: the local L's interaction range (default: 8 object radii).
        layout: "fibonacci" (count objects spread evenly) or "rings" (RVO2-3D's
            examples/Sphere.cc: rings 0.1 rad apart, objects ``spacing`` apart on each).
        spacing: the rings' spacing (default 3.2: 637 objects on a sphere of radius 100).
        max_speed, max_acceleration: every object's limits (default: none).
    """
    return _make("sphere-swap", count, sphere_radius, object_radius, range, layout, spacing,
                 max_speed, max_acceleration, 1)


def ring_swap(count=None, *, sphere_radius=None, object_radius=1.5, range=None, max_speed=None,
              max_acceleration=None):
    """Objects on a ring, each sent to the point opposite (arguments as for sphere_swap;
    sphere_radius is the ring's radius)."""
    return _make("ring-swap", count, sphere_radius, object_radius, range, "fibonacci", 3.2,
                 max_speed, max_acceleration, 1)


def lattice(count=None, *, sphere_radius=None, object_radius=1.5, range=None, seed=1,
            max_speed=None, max_acceleration=None):
    """Objects on a jittered cubic lattice (``seed``), each sent to a target on a second lattice
    offset by half a spacing; sphere_radius is half the lattice's side (default: a spacing of
    10 for objects of radius 1.5)."""
    return _make("lattice", count, sphere_radius, object_radius, range, "fibonacci", 3.2,
                 max_speed, max_acceleration, seed)


def random(count=None, *, sphere_radius=None, object_radius=1.5, range=None, seed=1,
           max_speed=None, max_acceleration=None):
    """Objects at random points of a box, each sent to another object's start (``seed``; at
    least 2 objects); sphere_radius is half the box's side."""
    return _make("random", count, sphere_radius, object_radius, range, "fibonacci", 3.2,
                 max_speed, max_acceleration, seed)
