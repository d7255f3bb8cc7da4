"""``[vehicle]``: mass, geometry, aerodynamics and tyres."""

from typing import Annotated, Literal

from pydantic import Field, StrictInt

from evcalc.spec.base import Length, Mass, Speed, Table
from evcalc.validation import Q

Layout = Literal["two-wheeler", "three-wheeler-delta", "three-wheeler-tadpole", "four-wheeler"]
Axle = Literal["front", "rear", "all"]

DEFAULT_WHEELS: dict[str, int] = {
    "two-wheeler": 2,
    "three-wheeler-delta": 3,
    "three-wheeler-tadpole": 3,
    "four-wheeler": 4,
}


class Vehicle(Table):
    """The vehicle: mass, geometry, aerodynamics and tyres. [SI]"""

    layout: Layout
    curb_mass: Mass = Field(description="includes the pack unless pack_in_curb_mass = false")
    payload: Annotated[float, Q("mass", ge=0)] = 0.0
    wheelbase: Length
    cg_to_front_axle: Annotated[float, Q("length", ge=0)] = Field(
        description="horizontal distance, CG to front axle (two-wheeler: front contact)"
    )
    cg_height: Length
    track: Length | None = Field(
        default=None, description="three- and four-wheelers; three-wheelers: the two-wheel axle"
    )
    wheel_radius: Length = Field(description="rolling radius")
    frontal_area: Annotated[float, Q("area", gt=0)]
    drag_coefficient: Annotated[float, Q("count", gt=0, le=3)]
    rolling_resistance: Annotated[float, Q("count", ge=0, lt=1)] = Field(description="f0")
    rolling_resistance_speed: Speed | None = Field(
        default=None, description="f = f0 (1 + (v / v_ref)^2) when given"
    )
    rotating_mass_factor: Annotated[float, Q("count", ge=1)] = Field(
        default=1.0,
        description="a number, at least 1: m_eff / m of the rotating parts; when neither it "
        "nor wheel_inertia is given, an estimated 1.03 applies (reported as an estimate); with "
        "wheel_inertia alone, 1.0",
    )
    wheel_inertia: Annotated[float, Q("inertia", ge=0)] = 0.0
    wheels: StrictInt | None = Field(
        default=None, ge=2, le=100, description="default: from the layout"
    )
    driven_axle: Axle = "rear"
    braked_axle: Axle = "all"
    max_steering_angle: Annotated[float, Q("angle", gt=0, lt=1.5707963267948966)] | None = None

    @property
    def wheel_count(self) -> int:
        return self.wheels if self.wheels is not None else DEFAULT_WHEELS[self.layout]

    @property
    def cg_to_rear_axle(self) -> float:
        return self.wheelbase - self.cg_to_front_axle
