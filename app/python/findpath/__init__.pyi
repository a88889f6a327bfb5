# Type stubs of the package findpath (editors complete from these; the docstrings are in
# __init__.py and generate.py).
import os
from typing import Any, Literal, Optional, Sequence, Union

import numpy as np
import numpy.typing as npt

from . import generate as generate

__version__: str

PathLike = Union[str, bytes, os.PathLike[str]]
Verdict = Literal["ok", "contact", "not_arrived", "failed"]

class Error(Exception): ...

class ScenarioError(Error, ValueError):
    file: str
    field: str
    reason: str
    def __init__(self, message: str, file: str = ..., field: str = ..., reason: str = ...) -> None: ...

class UsageError(Error, ValueError):
    option: str
    keyword: str
    def __init__(self, message: str, option: str = ..., keyword: str = ...) -> None: ...

class ResourceError(Error, MemoryError):
    file: str
    field: str
    def __init__(self, message: str, file: str = ..., field: str = ...) -> None: ...

class OutputError(Error, OSError): ...

class StepFailed(Error, RuntimeError):
    kind: Literal["not_finite", "left_domain", "diverged", "step_vanished"]
    objects: list[str]
    t: float
    def __init__(self, message: str, kind: str = ..., objects: Sequence[str] = ...,
                 t: float = ...) -> None: ...
class TableError(Error, ValueError):
    file: str
    line: int
    column: str
    def __init__(self, message: str, file: str = ..., line: int = ..., column: str = ...) -> None: ...

class Scenario:
    @classmethod
    def load(cls, path: PathLike) -> Scenario: ...
    @classmethod
    def from_json(cls, text: str, *, file: str = ..., base: Optional[PathLike] = ...) -> Scenario: ...
    @classmethod
    def from_dict(cls, d: dict[str, Any], *, file: str = ..., base: Optional[PathLike] = ...) -> Scenario: ...
    def to_json(self) -> str: ...
    def to_dict(self) -> dict[str, Any]: ...
    def save(self, path: PathLike) -> None: ...
    @property
    def name(self) -> str: ...
    @property
    def file(self) -> str: ...
    @property
    def names(self) -> list[str]: ...
    def __len__(self) -> int: ...

class Run:
    @property
    def t(self) -> npt.NDArray[np.float64]: ...
    @property
    def x(self) -> npt.NDArray[np.float64]: ...
    @property
    def v(self) -> npt.NDArray[np.float64]: ...
    @property
    def u(self) -> npt.NDArray[np.float64]: ...
    @property
    def names(self) -> list[str]: ...
    @property
    def report(self) -> dict[str, Any]: ...
    @property
    def report_json(self) -> str: ...
    @property
    def verdict(self) -> Verdict: ...
    @property
    def verdict_line(self) -> str: ...
    @property
    def exit_code(self) -> int: ...
    @property
    def engine(self) -> Literal["rk4", "bullet"]: ...
    @property
    def seconds(self) -> float: ...
    @property
    def collision_free(self) -> Optional[bool]: ...
    @property
    def contacts(self) -> Optional[list[dict[str, Any]]]: ...
    def __len__(self) -> int: ...

def load(path: PathLike) -> Scenario: ...
def simulate(
    scenario: Union[Scenario, PathLike],
    *,
    controller: Optional[Literal["gradient", "paper"]] = ...,
    avoidance: Optional[Literal["point", "solid"]] = ...,
    threads: Optional[int] = ...,
    sample_every: int = ...,
    progress: bool = ...,
) -> Run: ...
def validate(
    scenario: Union[Scenario, PathLike],
    *,
    controller: Optional[Literal["gradient", "paper"]] = ...,
    avoidance: Optional[Literal["point", "solid"]] = ...,
    threads: Optional[int] = ...,
    sample_every: int = ...,
    physics_step: Optional[float] = ...,
    contact_response: bool = ...,
    progress: bool = ...,
) -> Run: ...
def read_table(path: PathLike) -> Any: ...
def sweep(
    scenario: Union[Scenario, PathLike],
    vary: dict[str, Union[str, list[float], npt.NDArray[np.float64]]],
    *,
    controller: Optional[Literal["gradient", "paper"]] = ...,
    avoidance: Optional[Literal["point", "solid"]] = ...,
    engine: Literal["rk4", "bullet"] = ...,
    jobs: Optional[int] = ...,
    out: Optional[PathLike] = ...,
    plots: bool = ...,
    restart: bool = ...,
    progress: bool = ...,
) -> Any: ...
class Tuned:
    best: Optional[dict[str, float]]
    closest: Optional[dict[str, float]]
    objective: Optional[float]
    feasible: bool
    scenario: Optional[Scenario]
    table: Any
    report: dict[str, Any]
    validate: Optional[str]
    exit_code: int
    out: Optional[str]
def tune(
    scenario: Union[Scenario, PathLike],
    vary: dict[str, Union[str, tuple[float, float], list[float]]],
    *,
    minimize: Literal["max_time_to_target", "makespan", "flowtime", "total_path_length",
                      "max_control", "max_speed", "max_acceleration"] = ...,
    require: Union[str, Sequence[str]] = ...,
    engine: Literal["rk4", "bullet"] = ...,
    budget: int = ...,
    seed: int = ...,
    jobs: Optional[int] = ...,
    threads: Optional[int] = ...,
    out: Optional[PathLike] = ...,
    plots: bool = ...,
    controller: Optional[Literal["gradient", "paper"]] = ...,
    avoidance: Optional[Literal["point", "solid"]] = ...,
    progress: bool = ...,
) -> Tuned: ...
def render(
    scenario: Union[Scenario, PathLike],
    *,
    out: Optional[PathLike] = ...,
    engine: Literal["bullet", "rk4"] = ...,
    camera: str = ...,
    width: int = ...,
    height: int = ...,
    fps: float = ...,
    physics_step: Optional[float] = ...,
    frames: bool = ...,
    video: bool = ...,
    ghost: bool = ...,
    labels: Literal["auto", "all", "objects", "none"] = ...,
    gl: Literal["osmesa", "egl"] = ...,
    trajectory: Literal["auto", "csv", "npy", "none"] = ...,
    plots: bool = ...,
    controller: Optional[Literal["gradient", "paper"]] = ...,
    avoidance: Optional[Literal["point", "solid"]] = ...,
    threads: Optional[int] = ...,
    progress: bool = ...,
) -> dict[str, Any]: ...

class Model:
    def __init__(self, scenario: Union[Scenario, PathLike], *,
                 threads: Optional[int] = ...) -> None: ...
    @property
    def names(self) -> list[str]: ...
    @property
    def step(self) -> float: ...
    @property
    def duration(self) -> float: ...
    def __len__(self) -> int: ...

class Data:
    model: Model
    def __init__(self, model: Model) -> None: ...
    @property
    def t(self) -> float: ...
    @property
    def x(self) -> npt.NDArray[np.float64]: ...
    @property
    def v(self) -> npt.NDArray[np.float64]: ...
    @property
    def u(self) -> npt.NDArray[np.float64]: ...
    @property
    def liapunov(self) -> float: ...
    @property
    def dissipation(self) -> float: ...
    @property
    def steps(self) -> int: ...
    def set_target(self, name: str, centre: Sequence[float], radius: float) -> None: ...
    @property
    def targets(self) -> dict[str, tuple[tuple[float, float, float], float]]: ...
    def copy(self) -> Data: ...
    def __copy__(self) -> Data: ...
    def __deepcopy__(self, memo: Any) -> Data: ...

class Judge:
    model: Model
    def __init__(self, model: Model, *, physics_step: Optional[float] = ...,
                 contact_response: bool = ...) -> None: ...
    @property
    def t(self) -> float: ...
    @property
    def x(self) -> npt.NDArray[np.float64]: ...
    @property
    def v(self) -> npt.NDArray[np.float64]: ...
    @property
    def substeps(self) -> int: ...
    @property
    def contacts(self) -> Any: ...
    @property
    def collision_free(self) -> bool: ...
    def advance(self, t: float) -> None: ...

def step(model: Model, data: Data, *, judge: Optional[Judge] = ...) -> None: ...
def advance(model: Model, data: Data, t: float) -> None: ...
def forward(model: Model, data: Data) -> None: ...
def reset(model: Model, data: Data) -> None: ...
