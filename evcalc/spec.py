"""The spec file (format 1): pydantic models of the TOML a designer writes.

This module and the catalogue and cycle loaders are the only places where user units become
SI. Every quantity field accepts a plain number in the field's SI unit or a string with units
("40 km/h"); after validation every quantity is an SI float.

Annotations are evaluated as written (no ``from __future__ import annotations``): pydantic
would otherwise evaluate every field's annotation string when it builds the models, a few
milliseconds of each start.
"""

import difflib
import math
from collections.abc import Callable
from pathlib import Path
from typing import TYPE_CHECKING, Annotated, Any, Literal, Self

from pydantic import (
    BaseModel,
    BeforeValidator,
    ConfigDict,
    Discriminator,
    Field,
    GetJsonSchemaHandler,
    StrictBool,
    StrictInt,
    Tag,
    ValidationError,
    WithJsonSchema,
    create_model,
    model_validator,
)
from pydantic_core import core_schema

from evcalc.errors import InputError
from evcalc.rule_set import RULES, RuleDef, threshold_text
from evcalc.units import KMH, STANDARD_GRAVITY
from evcalc.validation import Q, input_error, read_toml

SPEC_FORMAT = 1


# the built-in cycles, as evcalc.cycles.cycle_names() lists them (a test keeps the two equal;
# the spec does not import the cycle library, which needs numpy)
_WLTC_PHASES = ("low", "medium", "high", "extra-high")
CYCLE_NAMES: tuple[str, ...] = (
    "udds",
    "ftp75",
    "hwfet",
    "us06",
    *(name for c in ("wltc3a", "wltc3b") for name in (c, *(f"{c}-{p}" for p in _WLTC_PHASES))),
    "wmtc",
    "nedc",
    "ece15",
    "eudc",
)
_CYCLE_LIST = (
    "udds, ftp75, hwfet, us06, wltc3a, wltc3b (and their phases, e.g. wltc3b-low), wmtc, "
    "nedc, ece15, eudc"
)


def _format(value: object) -> object:
    if isinstance(value, bool) or value != 1:
        raise ValueError("expected 1 (the only spec format so far)")
    return value


def _auto_or_count(value: object) -> object:
    if value == "auto":
        return value
    if isinstance(value, bool) or not isinstance(value, int) or not 1 <= value <= 100_000:
        raise ValueError('expected "auto" or a whole number of cells, 1 to 100000')
    return value


AutoCount = Annotated[
    int | Literal["auto"],
    BeforeValidator(_auto_or_count),
    WithJsonSchema({"anyOf": [{"type": "integer", "minimum": 1}, {"const": "auto"}]}),
]

Mass = Annotated[float, Q("mass", gt=0)]
Length = Annotated[float, Q("length", gt=0)]
Speed = Annotated[float, Q("speed", gt=0)]
Fraction = Annotated[float, Q("count", gt=0, le=1)]


class _Model(BaseModel):
    model_config = ConfigDict(extra="forbid", frozen=True)


Layout = Literal["two-wheeler", "three-wheeler-delta", "three-wheeler-tadpole", "four-wheeler"]
Axle = Literal["front", "rear", "all"]

DEFAULT_WHEELS: dict[str, int] = {
    "two-wheeler": 2,
    "three-wheeler-delta": 3,
    "three-wheeler-tadpole": 3,
    "four-wheeler": 4,
}


class Vehicle(_Model):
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


class Environment(_Model):
    air_density: Annotated[float, Q("density", gt=0)] = 1.2
    gravity: Annotated[float, Q("acceleration", gt=0)] = STANDARD_GRAVITY
    road_friction: Annotated[float, Q("count", gt=0, le=2)] = 0.8
    wind_speed: Annotated[float, Q("speed")] = Field(default=0.0, description="head wind positive")


class AccelerationRequirement(_Model):
    """Either ``{to, time}`` (0 to a speed in a time) or ``{rate}`` (at launch)."""

    to: Speed | None = None
    time: Annotated[float, Q("time", gt=0)] | None = None
    rate: Annotated[float, Q("acceleration", gt=0)] | None = None


class GradeRequirement(_Model):
    slope: Annotated[float, Q("slope", gt=0)]
    speed: Speed


class HillStartRequirement(_Model):
    slope: Annotated[float, Q("slope", gt=0)]
    acceleration: Annotated[float, Q("acceleration", gt=0)] = 0.5


class TurnRequirement(_Model):
    radius: Length
    speed: Speed


class TrapezoidCycle(_Model):
    """A synthetic cycle for small vehicles: from rest to ``speed`` at ``acceleration``, a
    cruise (``cruise_distance`` or ``cruise_time``; neither: none), a stop at
    ``deceleration``, ``idle`` at rest; ``repeat`` times, sampled every ``step``. [SI]

    Written in a spec as ``cycle = { trapezoid = { speed = "6 km/h", ... } }``.
    """

    speed: Speed
    acceleration: Annotated[float, Q("acceleration", gt=0)]
    deceleration: Annotated[float, Q("acceleration", gt=0)] = Field(
        description="braking to rest, a positive magnitude"
    )
    cruise_distance: Annotated[float, Q("length", ge=0)] | None = None
    cruise_time: Annotated[float, Q("time", ge=0)] | None = None
    idle: Annotated[float, Q("time", ge=0)] = 0.0
    repeat: StrictInt = Field(default=1, ge=1, le=100_000)
    step: Annotated[float, Q("time", gt=0)] = Field(default=1.0, description="sampling interval")

    @model_validator(mode="after")
    def _one_cruise(self) -> Self:
        if self.cruise_distance is not None and self.cruise_time is not None:
            raise ValueError("expected cruise_distance or cruise_time, not both")
        return self


def _cycle_name(value: object) -> object:
    """A built-in name (lower-cased) or a .csv path as given; a ``{ trapezoid = {...} }``
    table unwrapped to its parameters."""
    if isinstance(value, str):
        name = value.strip().lower()
        if name in CYCLE_NAMES:
            return name
        if name.endswith(".csv"):
            return value
        close = difflib.get_close_matches(name, CYCLE_NAMES, n=1, cutoff=0.6)
        hint = f'did you mean "{close[0]}"? ' if close else ""
        raise ValueError(
            f"unknown cycle; {hint}expected {_CYCLE_LIST}, a .csv file, or "
            "{ trapezoid = { ... } }"
        )
    if isinstance(value, dict):
        table = "{ trapezoid = { speed, acceleration, deceleration, ... } }"
        if list(value) == ["trapezoid"]:
            if not isinstance(value["trapezoid"], dict | TrapezoidCycle):
                raise ValueError(f"expected {table}; trapezoid is not a table")
            return value["trapezoid"]
        other = next((str(k) for k in value if k != "trapezoid"), None)
        if other is None:
            raise ValueError(f"expected {table}; the table is empty")
        close = difflib.get_close_matches(other, ["trapezoid"], n=1)
        hint = '; did you mean "trapezoid"?' if close else ""
        raise ValueError(f'expected {table}; unknown key "{other}"{hint}')
    if isinstance(value, TrapezoidCycle):
        return value
    raise ValueError(
        "expected a cycle name, a .csv file, or { trapezoid = { speed, acceleration, ... } }"
    )


class _AsTrapezoidTable:
    """The JSON Schema of the trapezoid choice as a spec writes it: { trapezoid = {...} }."""

    def __get_pydantic_json_schema__(
        self, schema: core_schema.CoreSchema, handler: GetJsonSchemaHandler
    ) -> dict[str, Any]:
        return {
            "type": "object",
            "properties": {"trapezoid": handler(schema)},
            "required": ["trapezoid"],
            "additionalProperties": False,
        }


CycleChoice = Annotated[
    Annotated[str, Tag("name")] | Annotated[TrapezoidCycle, Tag("trapezoid"), _AsTrapezoidTable()],
    Discriminator(lambda value: "name" if isinstance(value, str) else "trapezoid"),
    BeforeValidator(_cycle_name),
]
"""``requirements.cycle``: a built-in name, a .csv path, or the trapezoid's parameters
(errors inside the table are keyed ``requirements.cycle.trapezoid.speed``)."""


class Requirements(_Model):
    top_speed: Speed
    acceleration: AccelerationRequirement | None = None
    grade: GradeRequirement | None = None
    hill_start: HillStartRequirement | None = None
    range: Annotated[float, Q("length", gt=0)] | None = None
    cycle: CycleChoice | None = Field(
        default=None,
        description=f"a built-in cycle ({_CYCLE_LIST}), a .csv file (relative to the spec), or "
        "{ trapezoid = { speed, acceleration, deceleration, cruise_distance or cruise_time, "
        "idle, repeat } }; default wltc3b for four-wheelers, wmtc for two- and three-wheelers",
    )
    turn: TurnRequirement | None = None


def _motor_choice(value: object) -> object:
    if isinstance(value, str) and value:
        return value
    if isinstance(value, list) and value and all(isinstance(v, str) and v for v in value):
        return value
    raise ValueError('expected "auto", a catalogue motor id, or a list of ids')


class Powertrain(_Model):
    motor: Annotated[
        str | list[str],
        BeforeValidator(_motor_choice),
        WithJsonSchema(
            {"anyOf": [{"type": "string"}, {"type": "array", "items": {"type": "string"}}]}
        ),
    ] = "auto"
    motor_count: StrictInt = Field(default=1, ge=1, le=100)
    gear_ratio: Annotated[float | Literal["auto"], Q("count", gt=0, auto="auto")] = "auto"
    drivetrain_efficiency: Fraction = 0.95
    motor_efficiency: Annotated[
        float | Literal["catalogue"], Q("count", gt=0, le=1, auto="catalogue")
    ] = "catalogue"
    regen: Annotated[float, Q("count", ge=0, le=1)] = 1.0
    auxiliary_power: Annotated[float, Q("power", ge=0)] = 0.0
    controller_current_limit: Annotated[
        float | Literal["auto"], Q("current", gt=0, auto="auto")
    ] = Field(
        default="auto",
        description="battery-side current the controller may draw; auto: what the demand needs",
    )
    objective: Literal["energy", "mass", "cost"] = "energy"
    base_speed: Annotated[float | Literal["auto"], Q("speed", gt=0, auto="auto")] = "auto"


class Battery(_Model):
    cell: str = "auto"
    voltage: Annotated[float | Literal["auto"], Q("voltage", gt=0, auto="auto")] = "auto"
    series: AutoCount = "auto"
    parallel: AutoCount = "auto"
    usable_fraction: Fraction = 0.9
    energy_method: Literal["cycle", "constant-speed", "rated-power"] = "cycle"
    stop_start_factor: Annotated[float, Q("count", ge=1)] = 1.1
    efficiency: Fraction = 0.95
    pack_mass_factor: Annotated[float, Q("count", ge=1)] = 1.4
    pack_in_curb_mass: StrictBool = True
    cruise_speed: Speed | None = Field(
        default=None, description="constant-speed method; default: the top speed"
    )


def _rule_value(r: RuleDef) -> Callable[[object], object]:
    """The parser of one ``[rules]`` entry: ``false``, ``true`` (the default), or the
    rule's threshold (a minimum margin, a mass, a share, a C-rate)."""
    examples = {"mass": 3500.0, "share": 0.8, "c-rate": 5.0, "margin": 1.1, "switch": 1.0}
    example = threshold_text(r, r.default or examples[r.threshold])

    def parse(value: object) -> object:
        if isinstance(value, bool):
            if value and r.default is None:
                raise ValueError(
                    f"expected a limit (e.g. {example}) or false: this rule has no default"
                )
            return value
        if r.threshold == "switch":
            raise ValueError("expected true or false: this rule has no threshold")
        if r.threshold == "mass":
            return Q("mass", gt=0)._parse(value)
        if r.threshold == "share":
            return _share(value)
        if r.threshold == "c-rate" and isinstance(value, str):
            text = value.strip()
            if text.upper().endswith("C"):
                value = _number(text[:-1])
        number = _number(value)
        if number is None or not number > 0:
            what = "a C-rate" if r.threshold == "c-rate" else "a minimum margin"
            raise ValueError(f"expected {what}, a positive number (e.g. {example}), or false")
        return number

    return parse


def _number(value: object) -> float | None:
    if isinstance(value, bool):
        return None
    if isinstance(value, int | float):
        return float(value) if math.isfinite(value) else None
    if isinstance(value, str):
        try:
            number = float(value)
        except ValueError:
            return None
        return number if math.isfinite(number) else None
    return None


def _share(value: object) -> float:
    number: float | None
    if isinstance(value, str) and value.strip().endswith("%"):
        number = _number(value.strip()[:-1])
        number = None if number is None else number / 100.0
    else:
        number = _number(value) if not isinstance(value, str) else None
    if number is None or not 0 < number <= 1:
        raise ValueError('expected a share above 0 and at most 1, or a percentage ("80 %")')
    return number


def _rule_schema(r: RuleDef) -> dict[str, Any]:
    number: dict[str, Any] = {"type": "number", "exclusiveMinimum": 0}
    options: list[dict[str, Any]]
    if r.threshold == "switch":
        options = [{"type": "boolean"}]
    elif r.threshold == "mass":
        options = [number, {"type": "string", "description": "number and unit: kg, g, t, lb"}]
    elif r.threshold == "share":
        options = [number | {"maximum": 1}, {"type": "string", "pattern": r"^\s*[0-9.]+\s*%\s*$"}]
    elif r.threshold == "c-rate":
        options = [number, {"type": "string", "pattern": r"^\s*[0-9.]+\s*[Cc]\s*$"}]
    else:
        options = [number]
    if r.threshold != "switch":
        options.append({"type": "boolean"})
    default = "none: judged only when given" if r.default is None else threshold_text(r)
    what = {
        "margin": "minimum margin",
        "mass": "limit",
        "share": "limit",
        "c-rate": "limit",
        "switch": "on or off",
    }[r.threshold]
    return {
        "anyOf": options,
        "description": f"{r.doc} {what.capitalize()}; default {default}; false: off.",
    }


class _RulesBase(_Model):
    """Thresholds of the design rules (``evcalc check``), keyed by rule id."""

    @model_validator(mode="before")
    @classmethod
    def _nest(cls, data: Any) -> Any:
        # "stability.acceleration" = 1.2 (a quoted key) means the same as the dotted key
        if not isinstance(data, dict):
            return data
        out: dict[str, Any] = {}
        for key, value in data.items():
            head, dot, rest = str(key).partition(".")
            if not dot:
                if key in out and isinstance(out[key], dict) and isinstance(value, dict):
                    out[key] = {**out[key], **value}
                else:
                    out[key] = value
                continue
            group = out.setdefault(head, {})
            if not isinstance(group, dict):
                raise ValueError(f'"{key}" and "{head}" are both given')
            if rest in group:
                raise ValueError(f'rule "{key}" is given twice')
            group[rest] = value
        return out

    @model_validator(mode="after")
    def _one_acceleration_margin(self) -> Self:
        old = getattr(self, "min_acceleration_margin", None)
        if old is not None and self.setting("stability.acceleration", alias=False) is not None:
            raise ValueError(
                "min_acceleration_margin and stability.acceleration are the same rule; "
                "give stability.acceleration only"
            )
        return self

    def setting(self, rule_id: str, *, alias: bool = True) -> float | bool | None:
        """What the spec sets for a rule: a threshold, True, False, or None (not given)."""
        group, _, leaf = rule_id.rpartition(".")
        holder = getattr(self, group) if group else self
        value: float | bool | None = getattr(holder, leaf.replace("-", "_"))
        if value is None and alias and rule_id == "stability.acceleration":
            value = getattr(self, "min_acceleration_margin", None)
        return value

    def key(self, rule_id: str) -> str | None:
        """The spec key that sets a rule, when the spec sets it."""
        if self.setting(rule_id, alias=False) is not None:
            return f"rules.{rule_id}"
        if rule_id == "stability.acceleration" and self.setting(rule_id) is not None:
            return "rules.min_acceleration_margin"
        return None


def _rules_model() -> type[_RulesBase]:
    """The ``[rules]`` model, one optional field per configurable rule of
    :data:`evcalc.rule_set.RULES`, grouped by the id's prefix (``stability``, ``motor``
    ...) as TOML's dotted keys group them."""
    groups: dict[str, dict[str, Any]] = {}
    top: dict[str, Any] = {}
    for r in RULES:
        if not r.configurable:
            continue
        group, _, leaf = r.id.rpartition(".")
        field = (
            Annotated[
                float | bool | None,
                BeforeValidator(_rule_value(r)),
                WithJsonSchema(_rule_schema(r)),
            ],
            Field(default=None, alias=leaf),
        )
        (groups.setdefault(group, {}) if group else top)[leaf.replace("-", "_")] = field
    fields: dict[str, Any] = {}
    for group, members in groups.items():
        group_model = create_model(f"{group.capitalize()}Rules", __base__=_Model, **members)
        fields[group] = (group_model, Field(default_factory=group_model))
    fields.update(top)
    fields["min_acceleration_margin"] = (
        Annotated[float | None, Q("count", gt=0)],
        Field(default=None, description="the former name of stability.acceleration"),
    )
    return create_model("Rules", __base__=_RulesBase, **fields)


if TYPE_CHECKING:
    Rules = _RulesBase
else:
    Rules = _rules_model()


class CatalogueFiles(_Model):
    motors: list[Annotated[str, Field(min_length=1)]] = []
    cells: list[Annotated[str, Field(min_length=1)]] = []


class Spec(_Model):
    """A whole spec file, format 1."""

    format: Annotated[Literal[1], BeforeValidator(_format)] = 1
    name: str = ""
    vehicle: Vehicle
    environment: Environment = Environment()
    requirements: Requirements
    powertrain: Powertrain = Powertrain()
    battery: Battery = Battery()
    rules: Rules = Rules()
    catalogue: CatalogueFiles = CatalogueFiles()


def parse_spec(data: dict[str, Any], file: str = "<spec>") -> Spec:
    """Validate a parsed TOML table as a spec; raise InputError with the key path."""
    try:
        spec = Spec.model_validate(data)
    except ValidationError as exc:
        raise input_error(exc, file, Spec) from None
    _cross_check(spec, file)
    return spec


def load_spec(path: str | Path) -> Spec:
    """Read and validate a spec file."""
    path = Path(path)
    spec = parse_spec(read_toml(path), str(path))
    if not spec.name:
        spec = spec.model_copy(update={"name": path.stem})
    return spec


def _cross_check(spec: Spec, file: str) -> None:
    """Checks that involve more than one key."""
    v = spec.vehicle
    if v.cg_to_front_axle > v.wheelbase:
        raise InputError(
            f"expected a distance within the wheelbase (0 to {v.wheelbase:g} m); "
            "the CG lies outside the wheelbase",
            file=file,
            key="vehicle.cg_to_front_axle",
            given=f"{v.cg_to_front_axle:g} m",
        )
    wheels = {"two-wheeler": 2, "three-wheeler-delta": 3, "three-wheeler-tadpole": 3}
    if v.wheels is not None and v.wheels != wheels.get(v.layout, v.wheels if v.wheels >= 4 else 4):
        raise InputError(
            f"expected {wheels.get(v.layout, 'at least 4')} wheels for a {v.layout}",
            file=file,
            key="vehicle.wheels",
            given=v.wheels,
        )
    if v.layout != "two-wheeler" and v.track is None:
        raise InputError(
            f"missing; a {v.layout} needs its track (the two-wheel axle's, for a three-wheeler)",
            file=file,
            key="vehicle.track",
        )
    req = spec.requirements
    top = req.top_speed
    faster = [
        ("requirements.grade.speed", None if req.grade is None else req.grade.speed, "climb"),
        (
            "requirements.acceleration.to",
            None if req.acceleration is None else req.acceleration.to,
            "target of the 0-to-v time",
        ),
        ("requirements.turn.speed", None if req.turn is None else req.turn.speed, "turn"),
    ]
    for key, speed, what in faster:
        if speed is not None and speed > top * (1 + 1e-9):
            raise InputError(
                f"expected at most the top speed ({top / KMH:.4g} km/h): the {what} cannot be "
                "faster than the vehicle; raise requirements.top_speed or lower this one",
                file=file,
                key=key,
                given=f"{speed / KMH:.4g} km/h",
            )
    acc = spec.requirements.acceleration
    if acc is not None:
        timed = acc.to is not None or acc.time is not None
        if acc.rate is not None and timed:
            raise InputError(
                "expected either { to, time } or { rate }, not both",
                file=file,
                key="requirements.acceleration",
            )
        if acc.rate is None and (acc.to is None or acc.time is None):
            missing = "time" if acc.to is not None else "to"
            raise InputError(
                "missing; a 0-to-v requirement needs both to and time (or give rate instead)",
                file=file,
                key=f"requirements.acceleration.{missing}",
            )


def spec_json_schema() -> dict[str, Any]:
    """The JSON Schema of spec format 1."""
    schema = Spec.model_json_schema()
    schema["$schema"] = "https://json-schema.org/draft/2020-12/schema"
    schema["title"] = "evcalc vehicle spec, format 1"
    return schema


class StabilityOptions(_Model):
    """The geometry of ``evcalc rollover`` given as command-line options, without a spec."""

    layout: Layout
    wheelbase: Length
    cg_to_front_axle: Annotated[float, Q("length", ge=0)]
    cg_height: Length
    track: Length | None = None
    friction: Annotated[float, Q("count", gt=0, le=2)] = 0.8
    driven_axle: Axle = "rear"
    braked_axle: Axle = "all"
    mass: Mass | None = None
    gravity: Annotated[float, Q("acceleration", gt=0)] = STANDARD_GRAVITY
    max_steering_angle: Annotated[float, Q("angle", gt=0, lt=1.5707963267948966)] | None = None


def parse_stability_options(options: dict[str, Any]) -> StabilityOptions:
    """Validate ``rollover`` options; errors name the option (``--cg-height``)."""
    given = {k: v for k, v in options.items() if v is not None}
    try:
        parsed = StabilityOptions.model_validate(given)
    except ValidationError as exc:
        error = input_error(exc, "", StabilityOptions, prefix="--")
        hint = error.hint
        for name in StabilityOptions.model_fields:  # every problem listed names its option
            if hint is not None:
                hint = hint.replace(f"also --{name}:", f"also --{name.replace('_', '-')}:")
        key = (error.key or "").replace("_", "-")
        detail = error.detail.replace("this key is required", "this option is required")
        if hint is not None:
            hint = hint.replace("this key is required", "this option is required")
        raise InputError(detail, key=key, given=error.given, hint=hint) from None
    if parsed.cg_to_front_axle > parsed.wheelbase:
        raise InputError(
            f"expected a distance within the wheelbase (0 to {parsed.wheelbase:g} m)",
            key="--cg-to-front-axle",
            given=f"{parsed.cg_to_front_axle:g} m",
        )
    if parsed.layout != "two-wheeler" and parsed.track is None:
        raise InputError(f"missing; a {parsed.layout} needs its track", key="--track")
    return parsed


def with_overrides(spec: Spec, *, motor: str | None = None, voltage: str | None = None) -> Spec:
    """The spec with ``powertrain.motor`` and ``battery.voltage`` replaced from options."""
    if motor is not None:
        spec = spec.model_copy(
            update={"powertrain": spec.powertrain.model_copy(update={"motor": motor})}
        )
    if voltage is not None:
        try:
            volts = Q("voltage", gt=0)._parse(voltage)
        except ValueError as exc:
            raise InputError(str(exc), key="--voltage", given=voltage) from None
        spec = spec.model_copy(
            update={"battery": spec.battery.model_copy(update={"voltage": volts})}
        )
    return spec
