"""``[rules]``: the thresholds of the design rules (``evcalc check``), keyed by rule id; the
model has one field per configurable rule of :data:`evcalc.rule_set.RULES`."""

import math
from collections.abc import Callable
from typing import TYPE_CHECKING, Annotated, Any, Self

from pydantic import BeforeValidator, Field, WithJsonSchema, create_model, model_validator

from evcalc.rule_set import RULES, RuleDef, threshold_text
from evcalc.spec.base import Table
from evcalc.validation import Q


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


class _RulesBase(Table):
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
        group_model = create_model(f"{group.capitalize()}Rules", __base__=Table, **members)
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
