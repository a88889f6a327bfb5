from typing import Literal, Optional

from . import Scenario

def sphere_swap(count: Optional[int] = ..., *, sphere_radius: Optional[float] = ...,
                object_radius: float = ..., range: Optional[float] = ...,
                layout: Literal["fibonacci", "rings"] = ..., spacing: float = ...,
                max_speed: Optional[float] = ..., max_acceleration: Optional[float] = ...) -> Scenario: ...
def ring_swap(count: Optional[int] = ..., *, sphere_radius: Optional[float] = ...,
              object_radius: float = ..., range: Optional[float] = ...,
              max_speed: Optional[float] = ..., max_acceleration: Optional[float] = ...) -> Scenario: ...
def lattice(count: Optional[int] = ..., *, sphere_radius: Optional[float] = ...,
            object_radius: float = ..., range: Optional[float] = ..., seed: int = ...,
            max_speed: Optional[float] = ..., max_acceleration: Optional[float] = ...) -> Scenario: ...
def random(count: Optional[int] = ..., *, sphere_radius: Optional[float] = ...,
           object_radius: float = ..., range: Optional[float] = ..., seed: int = ...,
           max_speed: Optional[float] = ..., max_acceleration: Optional[float] = ...) -> Scenario: ...
