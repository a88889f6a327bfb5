"""The exceptions findpath raises, each with the message the command line prints."""


class Error(Exception):
    """Base class of findpath's own errors. ``str(error)`` is the CLI's message."""


class ScenarioError(Error, ValueError):
    """A scenario that findpath refuses, from a file, a dict or an edit.

    Attributes:
        file: where the scenario came from (a path, ``"<dict>"`` or ``"<generated ...>"``).
        field: the JSON path of the field at fault, e.g. ``"objects[1].radius"`` (``""`` for
            the whole file, such as malformed JSON).
        reason: what was expected, without the file and field.
    """

    def __init__(self, message, file="", field="", reason=""):
        super().__init__(message)
        self.file = file
        self.field = field
        self.reason = reason


class UsageError(Error, ValueError):
    """An argument outside what findpath takes (a word, a count, a step).

    Attributes:
        option: the option as the CLI spells it (``"--count"``, ``"--sample-every"``).
        keyword: the Python keyword it is (``"count"``, ``"sample_every"``).
    """

    def __init__(self, message, option="", keyword=""):
        super().__init__(message)
        self.option = option
        self.keyword = keyword


class ResourceError(Error, MemoryError):
    """A run whose samples or model would not fit in this machine's memory.

    The message says what would help (a larger ``sample_every``, a coarser mesh).

    Attributes:
        file: the scenario it concerns, field: the field at fault where there is one.
    """

    def __init__(self, message, file="", field=""):
        super().__init__(message)
        self.file = file
        self.field = field


class OutputError(Error, OSError):
    """A file or folder findpath cannot write."""


class TableError(Error, ValueError):
    """A file ``read_table`` cannot read as the sweep.csv or tune.csv findpath writes.

    Attributes:
        file: the file, line: its line at fault (1 the header), column: the column's name
            (``""`` for a whole line).
    """

    def __init__(self, message, file="", line=0, column=""):
        super().__init__(message)
        self.file = file
        self.line = line
        self.column = column


# Shown as findpath.ScenarioError (and so on) in tracebacks, where users meet them.
for _cls in (Error, ScenarioError, UsageError, ResourceError, OutputError, TableError):
    _cls.__module__ = "findpath"
del _cls


class StepFailed(Error, RuntimeError):
    """A step of ``findpath.step``, ``advance`` or ``forward`` that could not be taken.

    The Data keeps the last good state.

    Attributes:
        kind: ``"not_finite"``, ``"left_domain"`` (an object entered what it avoids, or reached
            its top speed), ``"diverged"`` (L grew 100-fold) or ``"step_vanished"`` (the adaptive
            step fell below its floor).
        objects: the names of the objects it concerns.
        t: the time of the state that failed, seconds.
    """

    def __init__(self, message, kind="", objects=(), t=0.0):
        super().__init__(message)
        self.kind = kind
        self.objects = list(objects)
        self.t = t
