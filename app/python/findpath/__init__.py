"""findpath: n objects steered to their targets in 3-D by Liapunov feedback controllers.

The Python face of the findpath command line, over the same C++ core and run pipeline (the
same bits as ``findpath simulate`` and ``findpath validate``)::

    import findpath
    sc = findpath.load("assets/scenarios/example1.json")
    run = findpath.simulate(sc)
    run.verdict            # "ok", "contact", "not_arrived" or "failed"
    run.x.shape            # (samples, objects, 3): positions, a view of the run's own buffer
    run.report["liapunov"]["final"]

    swarm = findpath.generate.sphere_swap(200)
    run = findpath.validate(swarm)       # Bullet Physics judges the contacts
    run.collision_free, run.contacts

    table = findpath.sweep(sc, {"alpha": [4, 6, 8]})          # findpath sweep's rows
    t = findpath.tune(sc, {"alpha": (2, 12)}, minimize="makespan",
                      require=["collision_free"])              # findpath tune's search
    t.best, t.objective
    findpath.render(sc, out="renders/example1")                # frames, video, poster

Errors are :class:`ScenarioError` (with ``.file`` and ``.field``), :class:`UsageError` (an
argument), :class:`ResourceError` (memory) and :class:`OutputError`, each with the CLI's
message. Ctrl-C stops a run within a fraction of a second and raises KeyboardInterrupt.
"""

import json as _json
import math as _math
import os as _os

from ._errors import (Error, OutputError, ResourceError, ScenarioError, StepFailed, TableError,
                      UsageError)
from . import _findpath

__version__ = _findpath.version


def _passed(attr, doc):
    """A read-only attribute of the native object, passed through as it is."""
    return property(lambda self: getattr(self._native, attr), doc=doc)


__all__ = [
    "Error", "OutputError", "ResourceError", "ScenarioError", "TableError", "UsageError",
    "Scenario", "Run", "load", "simulate", "validate", "render", "sweep", "read_table",
    "tune", "Tuned", "generate", "StepFailed", "Model", "Data", "Judge", "step", "advance",
    "forward", "reset",
]


def _jsonable(value, field, file):
    """The value as plain JSON types (NumPy arrays and scalars become lists and numbers).

    Raises ScenarioError naming the field of a number JSON cannot hold (NaN, infinity) or of a
    value that is no JSON at all.
    """
    if isinstance(value, dict):
        out = {}
        for k, v in value.items():
            if not isinstance(k, str):
                raise ScenarioError(
                    f"{file}: {field or 'the scenario'}: key {k!r} is not a string; expected "
                    "the keys of a scenario file", file, field,
                    f"key {k!r} is not a string; expected the keys of a scenario file")
            out[k] = _jsonable(v, f"{field}.{k}" if field else k, file)
        return out
    if hasattr(value, "tolist") and not isinstance(value, (str, bytes)):
        value = value.tolist()  # NumPy arrays and scalars
    if isinstance(value, (list, tuple)):
        return [_jsonable(v, f"{field}[{i}]", file) for i, v in enumerate(value)]
    if isinstance(value, bool) or value is None or isinstance(value, str):
        return value
    if isinstance(value, (int, float)):
        if isinstance(value, float) and not _math.isfinite(value):
            reason = f"expected a finite number, got {value!r}"
            raise ScenarioError(f"{file}: {field}: {reason}", file, field, reason)
        return value
    reason = f"expected a JSON value (number, string, list, dict), got {type(value).__name__}"
    raise ScenarioError(f"{file}: {field}: {reason}", file, field, reason)


class Scenario:
    """A scenario: objects, targets, obstacles and the run's settings (schema 1).

    Made by :func:`load` (a file), :meth:`from_dict` (a dict as the file would hold it) or
    ``findpath.generate.*``. Every way goes through the same checks as a file given to the CLI,
    so a mistake raises :class:`ScenarioError` naming ``.file`` and ``.field``.

    To edit one, edit its dict and make a new scenario::

        d = sc.to_dict()
        d["objects"][0]["convergence"] = 3.0
        sc2 = findpath.Scenario.from_dict(d)
    """

    __slots__ = ("_native",)

    def __init__(self, native):
        """Not for direct use: see load(), Scenario.from_dict() and findpath.generate."""
        if not isinstance(native, _findpath.Scenario):
            raise TypeError("Scenario() is made by findpath.load(path), "
                            "Scenario.from_dict(d) or findpath.generate.*")
        self._native = native

    @classmethod
    def load(cls, path):
        """The scenario of a JSON file (schema 1); raises ScenarioError naming file and field."""
        return cls(_findpath.Scenario.load(path))

    @classmethod
    def from_json(cls, text, *, file="<json>", base=None):
        """The scenario of JSON text. ``file`` names it in errors; mesh paths are relative to
        ``base`` (default: the current directory)."""
        return cls(_findpath.Scenario.parse(text, file, _os.fspath(base or _os.getcwd())))

    @classmethod
    def from_dict(cls, d, *, file="<dict>", base=None):
        """The scenario of a dict with the keys of a scenario file (``to_dict()``'s form).

        NumPy arrays and numbers are taken as lists and numbers. ``file`` names the scenario in
        errors (default ``"<dict>"``); relative mesh paths are relative to ``base`` (default:
        the current directory). Raises ScenarioError with ``.file``, ``.field`` and the CLI's
        message for anything a scenario file could not hold.
        """
        if not isinstance(d, dict):
            reason = f"expected a dict with the keys of a scenario file, got {type(d).__name__}"
            raise ScenarioError(f"{file}: {reason}", file, "", reason)
        text = _json.dumps(_jsonable(d, "", file))
        return cls.from_json(text, file=file, base=base)

    def to_json(self):
        """The scenario as schema-1 JSON text (what ``findpath generate`` writes)."""
        return self._native.to_json()

    def to_dict(self):
        """The scenario as a dict with the keys of a scenario file; from_dict() reads it back."""
        return _json.loads(self._native.to_json())

    def save(self, path):
        """Writes the scenario to ``path`` as JSON (schema 1), for the command line."""
        with open(path, "w", encoding="utf-8") as f:
            f.write(self._native.to_json())

    name = _passed("name", "The scenario's name (the CLI's output folder renders/<name>/).")
    file = _passed("file", 'Where the scenario came from: a path, "<dict>" or "<generated KIND>".')
    names = _passed("names", "The objects' names, in order.")

    def __len__(self):
        """The number of objects."""
        return len(self._native)

    def __repr__(self):
        return f"<findpath.Scenario {self.name!r}: {len(self)} objects, from {self.file}>"


def load(path):
    """Loads a scenario file (JSON, schema 1) as the CLI does.

    Raises ScenarioError with ``.file``, ``.field`` and the CLI's message (malformed JSON: the
    line and column) for a file findpath refuses, and for one that cannot be read.
    """
    return Scenario.load(path)


def _native_scenario(scenario):
    if isinstance(scenario, Scenario):
        return scenario._native
    if isinstance(scenario, (str, bytes, _os.PathLike)):
        return _findpath.Scenario.load(scenario)
    raise TypeError(f"expected a findpath.Scenario or a path, got {type(scenario).__name__}")


class Run:
    """The result of :func:`simulate` or :func:`validate`.

    Arrays (NumPy, read-only views of the run's own buffers: nothing is copied, and the run's
    memory lives as long as any array over it):

    - ``t``: shape (samples,), seconds.
    - ``x``, ``v``, ``u``: shape (samples, objects, 3): positions, velocities and the controls
      the controller gave, at each sample (every ``sample_every``-th step and the last).

    The rest: ``names`` (the objects'), ``report`` (a dict with report.json's keys and values;
    ``report["trajectory"]`` is None since nothing was written), ``verdict`` ("ok", "contact",
    "not_arrived" or "failed", as the CLI's exit code 0, 1, 3, 1), ``verdict_line`` (the line
    the CLI prints), ``exit_code``, ``engine`` ("rk4" or "bullet"), ``seconds`` (the engines'
    wall time), and for a validated run ``collision_free`` and ``contacts`` (report.json's
    list: a, b, t_start, t_end, max_depth, where).
    """

    __slots__ = ("_native", "_report", "_arrays")

    def __init__(self, native):
        """Not for direct use: made by simulate() and validate()."""
        self._native = native
        self._report = None
        self._arrays = {}

    def _array(self, name):
        a = self._arrays.get(name)
        if a is None:
            a = self._arrays[name] = getattr(self._native, name)
        return a

    t = property(lambda self: self._array("t"),
                 doc="Sample times, seconds: shape (samples,).")
    x = property(lambda self: self._array("x"),
                 doc="Positions: shape (samples, objects, 3), a view of the run's buffer.")
    v = property(lambda self: self._array("v"),
                 doc="Velocities: shape (samples, objects, 3), a view of the run's buffer.")
    u = property(lambda self: self._array("u"),
                 doc="Controls u_i: shape (samples, objects, 3), a view of the run's buffer.")

    names = _passed("names", "The objects' names, in the order of the arrays' second axis.")

    @property
    def report(self):
        """report.json's content as a dict (the same keys and values the CLI writes)."""
        if self._report is None:
            self._report = _json.loads(self._native.report_json)
        return self._report

    report_json = _passed(
        "report_json", 'report.json\'s text, as the CLI writes it (with "trajectory": null).')
    verdict = _passed(
        "verdict", '"ok", "contact" (a contact or an overlap), "not_arrived" or "failed".')
    verdict_line = _passed("verdict_line", "The verdict as the CLI prints it.")
    exit_code = _passed("exit_code", "The exit code the CLI would give: 0, 1 or 3.")
    engine = _passed(
        "engine", 'Whose trajectory this is: "rk4" (simulate) or "bullet" (validate).')
    seconds = _passed("seconds", "The engines' wall time, seconds.")
    collision_free = _passed(
        "collision_free", "Validated runs: whether Bullet found no contact (None for simulate).")

    @property
    def contacts(self):
        """Validated runs: Bullet's contacts as report.json lists them (None for simulate)."""
        return self.report.get("contacts") if self._native.validated else None

    def __len__(self):
        """The number of samples."""
        return len(self.t)

    def __repr__(self):
        return (f"<findpath.Run {self.report['scenario']!r} ({self.engine}): {len(self)} samples "
                f"of {len(self.names)} objects, verdict {self.verdict!r}>")


def simulate(scenario, *, controller=None, avoidance=None, threads=None, sample_every=1,
             progress=False):
    """Runs a scenario with findpath's own integration, as ``findpath simulate`` does.

    Args:
        scenario: a Scenario, or the path of a scenario file.
        controller: None (the scenario's), "gradient" (u = -dL/dx - K r, L falls as proved)
            or "paper" (eq. (4)-(6) as printed); as --controller.
        avoidance: None (the scenario's), "point" or "solid"; as --avoidance.
        threads: controller threads; None or 0: every core. The bits do not depend on it.
        sample_every: keep every K-th step (and the last) in the arrays; as --sample-every.
        progress: show the CLI's progress line on standard error (when it is a terminal).

    Returns:
        A Run: ``run.t``, ``run.x``, ``run.v``, ``run.u`` (NumPy views of the run's buffers,
        samples x objects x 3), ``run.report`` (report.json as a dict), ``run.verdict`` ("ok",
        "contact", "not_arrived" or "failed") and ``run.verdict_line``.

    The same model, engine and report as the CLI: ``findpath simulate FILE --trajectory npy``
    writes the same bits. The GIL is released while the run computes; Ctrl-C ends the run after
    the step under way and raises KeyboardInterrupt (nothing is kept). Raises ScenarioError,
    UsageError (an argument) or ResourceError (the samples would not fit in memory: a larger
    sample_every helps).
    """
    return Run(_findpath.simulate(_native_scenario(scenario), controller=controller,
                                  avoidance=avoidance, threads=threads,
                                  sample_every=sample_every, progress=progress))


def validate(scenario, *, controller=None, avoidance=None, threads=None, sample_every=1,
             physics_step=None, contact_response=False, progress=False):
    """Runs a scenario in Bullet Physics beside its RK4 reference, as ``findpath validate``.

    Bullet's own contact detection judges whether any two solids touched. The arrays are
    Bullet's trajectory; ``run.collision_free`` and ``run.contacts`` its verdict, and
    ``run.report`` holds report.json's validation keys (contacts, bullet_min_clearance,
    deviation_from_rk4, step_bound).

    Args:
        scenario, controller, avoidance, threads, sample_every, progress: as for simulate().
        physics_step: Bullet's substep H, seconds, a divisor of the scenario's step (default:
            the largest for which no body moves more than 10% of the smallest radius per
            substep); as --physics-step.
        contact_response: let Bullet resolve contacts physically (default: it only observes).

    Returns a Run (see simulate()); ``run.verdict`` is "contact" for a Bullet contact.
    """
    return Run(_findpath.validate(_native_scenario(scenario), controller=controller,
                                  avoidance=avoidance, threads=threads,
                                  sample_every=sample_every, physics_step=physics_step,
                                  contact_response=contact_response, progress=progress))


def render(scenario, *, out=None, engine="bullet", camera="iso", width=1280, height=720,
           fps=30.0, physics_step=None, frames=True, video=True, ghost=False, labels="auto",
           gl="osmesa", trajectory="auto", plots=True, controller=None, avoidance=None,
           threads=None, progress=False):
    """A run drawn off-screen (OSMesa or EGL, no display), as ``findpath render``: PNG frames,
    an H.264 video and a poster of the whole paths, beside the run's files and page.

    Args:
        scenario: a Scenario or the path of a scenario file.
        out: the folder (default: renders/<scenario name>/, as the CLI's).
        engine: "bullet" (default: contacts drawn as they happen) or "rk4".
        camera: "iso" (default), "top", "front", "side", "orbit", or a view the scenario
            defines.
        width, height: pixels, even, 16 to 8192 (default 1280 x 720).
        fps: frames per second of simulated time, 1 to 240 (default 30).
        physics_step: Bullet's substep (see validate()).
        frames, video: write the PNG frames (OUT/frames/) and the video (OUT/NAME.mp4).
        ghost: draw each whole path faintly from the start.
        labels: "auto", "all", "objects" or "none".
        gl: "osmesa" (default) or "egl".
        trajectory: how the run's samples are written, as --trajectory: "auto", "csv", "npy"
            or "none".
        plots: write plots/ and index.html (they need gnuplot).
        controller, avoidance, threads, progress: as for simulate().

    Returns a dict: ``out`` (the folder), ``poster``, ``video`` and ``frames`` (paths, or None
    where not made), ``report`` (the folder's report.json), ``verdict``, ``verdict_line`` and
    ``exit_code`` (as the CLI's). Ctrl-C ends the run after the step under way, or the drawing
    after the frame under way; what was made is kept whole (report.json says "interrupted")
    and KeyboardInterrupt is raised.
    """
    d = _findpath.render(_native_scenario(scenario), controller, avoidance, threads,
                         "" if out is None else _os.fspath(out), engine, camera, width, height,
                         float(fps), physics_step, frames, video, ghost, labels, gl, trajectory,
                         plots, progress)
    folder = d["out"]
    with open(_os.path.join(folder, "report.json"), encoding="utf-8") as f:
        report = _json.load(f)
    return {
        "out": folder,
        "poster": _os.path.join(folder, d["name"] + ".png"),
        "video": _os.path.join(folder, d["name"] + ".mp4") if video else None,
        "frames": _os.path.join(folder, "frames") if frames else None,
        "report": report,
        "verdict": d["verdict"],
        "verdict_line": d["verdict_line"],
        "exit_code": d["exit_code"],
    }


_BOOL_COLUMNS = {"collision_free", "liapunov_monotone", "completed", "all_arrived", "feasible",
                 "limits_held"}
_INT_COLUMNS = {"run", "evaluation", "arrived", "stalled", "saturated"}
_TEXT_COLUMNS = {"phase"}


def _vary_text(name, values):
    if isinstance(values, str):
        return f"{name}={values}"
    values = list(values.tolist() if hasattr(values, "tolist") else values)
    return f"{name}=" + ",".join(repr(float(v)) for v in values)


def read_table(path):
    """A sweep.csv or tune.csv as findpath writes it, as a NumPy structured array (one field a
    column: run or evaluation, the parameters, the outcomes; an empty cell, "never arrived", is
    NaN), or as a pandas DataFrame where pandas is installed."""
    import csv
    import numpy as np
    where = _os.fspath(path)
    with open(path, newline="", encoding="utf-8", errors="replace") as f:
        rows = list(csv.reader(f))
    if not rows or not rows[0] or rows[0][0] not in ("run", "evaluation"):
        first = ",".join(rows[0])[:40] if rows and rows[0] else ""
        raise TableError(f"{where}: line 1: expected a sweep.csv or tune.csv (a header from "
                         f"\"run\" or \"evaluation\"), got {first!r}", where, 1)
    header, body = rows[0], rows[1:]
    for k, row in enumerate(body):
        if len(row) != len(header):
            raise TableError(f"{where}: line {k + 2}: expected {len(header)} cells, got {len(row)} "
                             f"(a cut file?)", where, k + 2)

    def kind(name):
        if name in _TEXT_COLUMNS:
            return "U" + str(max([len(row[header.index(name)]) for row in body] + [1]))
        return bool if name in _BOOL_COLUMNS else np.int64 if name in _INT_COLUMNS else np.float64

    def cell(name, text):
        if name in _TEXT_COLUMNS:
            return text
        if name in _BOOL_COLUMNS:
            return text == "true"
        if name in _INT_COLUMNS:
            return int(text)
        return float(text) if text else np.nan

    def checked(k, column, text):
        try:
            return cell(column, text)
        except ValueError:
            raise TableError(f"{where}: line {k + 2}, column {column}: expected a number, got "
                             f"{text!r}", where, k + 2, column) from None

    table = np.array([tuple(checked(k, n, c) for n, c in zip(header, row))
                      for k, row in enumerate(body)],
                     dtype=[(n, kind(n)) for n in header])
    try:
        import pandas
    except ImportError:
        return table
    return pandas.DataFrame(table)


def sweep(scenario, vary, *, controller=None, avoidance=None, engine="rk4", jobs=None,
          out=None, plots=False, restart=False, progress=False):
    """A parameter study, as ``findpath sweep``: every combination of the varied parameters,
    each run through the same pipeline (RK4, Bullet as the judge), in parallel.

    Args:
        scenario: a Scenario or the path of a scenario file.
        vary: a dict {NAME: values}, NAME as --vary's: alpha, beta, gyroscopic,
            convergence:OBJECT, alpha:OBJECT/AVOID or beta:OBJECT/OBJECT; values a list of
            numbers or --vary's text ("1..25", "0..1..0.25"). The first varies slowest.
        engine: "rk4" (default) or "bullet" for the metrics; collision_free is Bullet's.
        jobs: runs in parallel (None or 0: every core); the rows do not depend on it.
        out: a folder for sweep.csv and report.json (and plots/, index.html with plots=True);
            an earlier sweep of the same study there is resumed (restart=True: started
            afresh). Default: a temporary folder, removed.
        progress: show the CLI's progress line (runs done, the time left) on standard error
            when it is a terminal, as simulate()'s does.

    Returns the rows of sweep.csv as a NumPy structured array (a pandas DataFrame where pandas
    is installed): run, the parameters, max_time_to_target, min_clearance_point,
    min_clearance_solid, collision_free, path_length, max_control, liapunov_monotone,
    completed, all_arrived, arrived, stalled, makespan, flowtime, max_speed, max_acceleration,
    limits_held, saturated (and time_to_target:NAME for few objects).
    Ctrl-C stops the runs under way (they give no row), keeps the finished runs' rows in out's
    sweep.csv and raises KeyboardInterrupt; the same call resumes.
    """
    import tempfile
    if not isinstance(vary, dict):
        raise UsageError(f"vary: expected a dict {{NAME: values}}, got {type(vary).__name__}",
                         "--vary", "vary")
    texts = [_vary_text(k, v) for k, v in vary.items()]
    with tempfile.TemporaryDirectory() as tmp:
        folder = _os.fspath(out) if out is not None else tmp
        _findpath.sweep(_native_scenario(scenario), texts, controller, avoidance, engine, jobs,
                        folder, plots, restart, progress)
        return read_table(_os.path.join(folder, "sweep.csv"))


def _interval_text(name, box):
    if isinstance(box, str):
        return f"{name}={box}"
    try:
        low, high = (float(v) for v in box)
    except (TypeError, ValueError):
        raise UsageError(f"vary: expected (LOW, HIGH) for {name}, got {box!r}", "--vary",
                         "vary") from None
    return f"{name}={low!r}:{high!r}"


class Tuned:
    """What tune() found: ``best`` (the parameters, a dict; None when no evaluation met the
    constraints), ``closest`` (the best evaluation's parameters, feasible or not),
    ``objective`` (its value), ``feasible``, ``scenario`` (tuned.json as a Scenario: the
    scenario at those parameters), ``table`` (tune.csv: one row an evaluation), ``report``
    (report.json as a dict), ``validate`` (the verdict line of the best, validated again in
    Bullet), ``exit_code`` (the CLI's: 0 feasible, 1 not) and ``out`` (the folder, None when
    it was a temporary one)."""

    def __init__(self, folder, exit_code, keep):
        with open(_os.path.join(folder, "report.json"), encoding="utf-8") as f:
            self.report = _json.load(f)
        chosen = self.report.get("best") or self.report.get("closest")
        self.closest = dict(chosen["parameters"]) if chosen else None
        self.best = self.closest if self.report.get("best") else None
        self.feasible = self.best is not None
        self.objective = chosen["objective"] if chosen else None
        self.validate = (self.report.get("validate") or {}).get("verdict")
        self.table = read_table(_os.path.join(folder, "tune.csv"))
        tuned = _os.path.join(folder, "tuned.json")
        self.scenario = Scenario.load(tuned) if _os.path.exists(tuned) else None
        self.exit_code = exit_code
        self.out = folder if keep else None

    def __repr__(self):
        what = "best" if self.feasible else "closest (infeasible)"
        return (f"<findpath.Tuned {len(self.table)} evaluations, {what} {self.closest}, "
                f"{self.report.get('objective')} {self.objective}>")


def tune(scenario, vary, *, minimize="max_time_to_target", require=(), engine="rk4", budget=40,
         seed=1, jobs=None, threads=None, out=None, plots=False, controller=None,
         avoidance=None, progress=False):
    """Parameters that minimise an objective under constraints, as ``findpath tune``: a seeded
    Latin hypercube, then NLopt's Subplex restarts from its best points; each evaluation a run
    through the same pipeline as sweep()'s, Bullet judging collision_free. The best is
    validated again in Bullet.

    Args:
        scenario: a Scenario or the path of a scenario file.
        vary: a dict {NAME: (LOW, HIGH)} (or NAME: "LOW:HIGH"), NAME as --vary's: alpha, beta,
            gyroscopic, convergence:OBJECT, alpha:OBJECT/AVOID, beta:OBJECT/OBJECT, max_speed or
            max_acceleration (their columns: limit:max_speed, limit:max_acceleration).
        minimize: max_time_to_target (default), makespan, flowtime, total_path_length,
            max_control, max_speed or max_acceleration.
        require: constraints, each as --require's text: "all_arrived", "collision_free",
            "limits_held", "certificate" (L never rose) or "METRIC>=V" / "METRIC<=V" (e.g. "max_speed<=28", "min_clearance_solid>=0.5").
        engine: "rk4" (default) or "bullet" for the metrics; collision_free is Bullet's.
        budget: evaluations in all (default 40). seed: the design's seed; the same seed, the
            same result, for any jobs.
        jobs: evaluations in parallel (None or 0: every core). threads: the final validation's.
        out: the folder for tuned.json, tune.csv, report.json and best/ (and plots/, index.html
            with plots=True). Default: a temporary folder, removed.
        progress: show the CLI's progress line (evaluations done, the time left) on standard
            error when it is a terminal, as simulate()'s does.

    Returns a Tuned. Ctrl-C stops the evaluations under way (what finished is kept in out,
    when given, the best of it in tuned.json, not validated again) and raises
    KeyboardInterrupt.
    """
    import tempfile
    if not isinstance(vary, dict):
        raise UsageError(f"vary: expected a dict {{NAME: (LOW, HIGH)}}, got {type(vary).__name__}",
                         "--vary", "vary")
    if isinstance(require, str):
        require = [require]
    for keyword, value, low, high in (("budget", budget, 1, 2**63 - 1),
                                      ("seed", seed, 0, 2**64 - 1)):
        if isinstance(value, bool) or not isinstance(value, int) or not low <= value <= high:
            raise UsageError(f"{keyword}: expected a whole number in [{low}, {high}], got "
                             f"{value!r}", "--" + keyword, keyword)
    texts = [_interval_text(k, v) for k, v in vary.items()]
    with tempfile.TemporaryDirectory() as tmp:
        folder = _os.fspath(out) if out is not None else _os.path.join(tmp, "tune")
        d = _findpath.tune(_native_scenario(scenario), texts, minimize, list(require), controller,
                           avoidance, engine, int(budget), int(seed), jobs, threads, folder, plots,
                           progress)
        return Tuned(d["out"], d["exit_code"], out is not None)


class Model:
    """A scenario compiled once for stepping it yourself, as MuJoCo's mjModel (immutable).

    ``m = findpath.Model(scenario, threads=None)`` takes a Scenario or a path; threads: the
    controller's threads (None or 0: every core; the bits do not depend on it). Its Datas step
    one at a time on those threads.
    """

    def __init__(self, scenario, *, threads=None):
        self._native = _findpath.Model(_native_scenario(scenario), threads=threads)

    names = _passed("names", "The objects' names, in the scenario's order.")
    step = _passed("step", "The scenario's step: step() moves a Data to the next multiple of it.")
    duration = _passed("duration", "The scenario's duration, seconds (step() may go past it).")

    def __len__(self):
        return len(self._native)


class Data:
    """The state of one run of a Model, as MuJoCo's mjData: a value you copy, reset and step.

    ``d = findpath.Data(m)`` is the model's start, evaluated. ``d.x`` and ``d.v`` (objects x 3,
    NumPy views, no copies) are yours to write: the next step, advance or forward takes the state
    written, checks it (finite, inside D(L): else StepFailed naming the object) and restarts the
    certificate there. ``d.u`` (the control at the state) is read-only. ``d.copy()`` (or
    ``copy.copy(d)``) is a Data of its own that steps to the bits the original steps to.
    """

    def __init__(self, model, *, _native=None):
        if not isinstance(model, Model):
            raise TypeError(f"expected a findpath.Model, got {type(model).__name__}")
        self.model = model
        self._native = _native if _native is not None else _findpath.Data(model._native)

    t = _passed("t", "The time of the state, seconds.")
    x = _passed("x", "Positions, objects x 3: a writable view of this Data's state.")
    v = _passed("v", "Velocities, objects x 3: a writable view of this Data's state.")
    u = _passed("u", "The control at (x, v), objects x 3 (read-only).")
    liapunov = _passed("liapunov", "L at the state (the certificate: it never rises).")
    dissipation = _passed("dissipation", "-dL/dt at the state, as the construction gives it.")
    steps = _passed("steps", "The integrator's accepted steps so far.")

    def set_target(self, name, centre, radius):
        """Sends object ``name`` to a new target (centre, radius) from this state on.

        This Data (and the copies made from it after) steps under its own copy of the world;
        the model and other Datas keep theirs, and reset() brings the model's back. The state
        is evaluated and checked under the new targets (StepFailed where it lies outside D(L),
        an object inside another's new target, say; the old world then stays) and the
        certificate restarts there. A centre or radius the scenario would refuse raises
        ScenarioError naming the field.
        """
        c = [float(v) for v in centre]
        self._native.set_target(str(name), c, float(radius))

    @property
    def targets(self):
        """{name: (centre, radius)} of every object's target, as this Data steps."""
        return {n: (c, r) for n, c, r in self._native.targets}

    def copy(self):
        return Data(self.model, _native=self._native.copy())

    __copy__ = copy

    def __deepcopy__(self, memo):
        return self.copy()


class Judge:
    """The model's Bullet world, stepped beside a Data: Bullet's own contact detection judges
    the run, as ``findpath validate`` judges RK4's.

    ``j = findpath.Judge(m, physics_step=None, contact_response=False)`` starts at the model's
    start; ``findpath.step(m, d, judge=j)`` steps both in lockstep (or ``j.advance(t)`` alone).
    ``j.t``, ``j.x``, ``j.v`` (copies), ``j.substeps``, ``j.contacts`` (a structured array: a, b,
    t_start, t_end, max_depth, x, y, z) and ``j.collision_free``. A failure raises StepFailed.
    """

    def __init__(self, model, *, physics_step=None, contact_response=False):
        if not isinstance(model, Model):
            raise TypeError(f"expected a findpath.Model, got {type(model).__name__}")
        self.model = model
        self._native = _findpath.Judge(model._native, physics_step=physics_step,
                                       contact_response=contact_response)

    t = _passed("t", "The time Bullet's world has reached, seconds.")
    x = _passed("x", "Bullet's positions, objects x 3 (a copy).")
    v = _passed("v", "Bullet's velocities, objects x 3 (a copy).")
    substeps = _passed("substeps", "Bullet's substeps so far.")

    def advance(self, t):
        """Bullet's world to time t (>= j.t); StepFailed where it cannot go on."""
        self._native.advance(float(t))

    @property
    def contacts(self):
        import numpy as np
        rows = self._native.contacts
        width = max([1] + [max(len(r[0]), len(r[1])) for r in rows])
        dtype = [("a", f"U{width}"), ("b", f"U{width}"), ("t_start", "f8"), ("t_end", "f8"),
                 ("max_depth", "f8"), ("x", "f8"), ("y", "f8"), ("z", "f8")]
        return np.array(rows, dtype=dtype)

    @property
    def collision_free(self):
        return len(self._native.contacts) == 0


def _natives(model, data):
    if not isinstance(model, Model) or not isinstance(data, Data):
        raise TypeError("expected (findpath.Model, findpath.Data)")
    return model._native, data._native


def step(model, data, *, judge=None):
    """One step of the scenario's grid (to the next multiple of its step), as simulate takes it;
    with ``judge=``, the Judge's Bullet world is advanced to the same time (lockstep).

    Raises StepFailed (``.kind``, ``.objects``, ``.t``) where the step cannot be taken; the Data
    keeps the last good state.
    """
    _findpath.step(*_natives(model, data))
    if judge is not None:
        if not isinstance(judge, Judge) or judge.model is not model:
            raise TypeError("judge: expected a findpath.Judge of the same Model")
        judge.advance(data.t)


def advance(model, data, t):
    """Steps of the grid to time t (>= data.t), the last one shortened to land on t.

    Ctrl-C stops it between two steps (KeyboardInterrupt; the Data holds the state reached).
    """
    _findpath.advance(*_natives(model, data), float(t))


def forward(model, data):
    """Evaluates the state as it is (u, L), without moving; StepFailed outside D(L)."""
    _findpath.forward(*_natives(model, data))


def reset(model, data):
    """Back to the model's start: the Data a fresh ``findpath.Data(model)`` is."""
    _findpath.reset(*_natives(model, data))


from . import generate  # noqa: E402  (it needs Scenario)
