"""``[environment]``: the air, gravity, the road's friction and the wind."""

from typing import Annotated

from pydantic import Field

from evcalc.spec.base import Table
from evcalc.units import STANDARD_GRAVITY
from evcalc.validation import Q


class Environment(Table):
    air_density: Annotated[float, Q("density", gt=0)] = 1.2
    gravity: Annotated[float, Q("acceleration", gt=0)] = STANDARD_GRAVITY
    road_friction: Annotated[float, Q("count", gt=0, le=2)] = 0.8
    wind_speed: Annotated[float, Q("speed")] = Field(default=0.0, description="head wind positive")
