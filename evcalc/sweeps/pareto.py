"""The Pareto front of a sweep's feasible designs over the objectives a user names.

``--pareto mass,cost,energy``: each name is a figure of the rows (or a short name below),
minimised, except those that are better larger (range, top speed, margins), which are
maximised; ``NAME:min`` or ``NAME:max`` says so explicitly. A design is on the front when no
other feasible design is at least as good in every objective and better in one. The front is
kept as the rows stream by (a running front, merged chunk by chunk), so memory holds the front,
not the sweep.
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import Any, NamedTuple

import numpy as np
from numpy.typing import NDArray

from evcalc.errors import UsageError
from evcalc.sweeps.rows import FIGURES

SHORT_NAMES = {
    "mass": "powertrain_mass_kg",
    "cost": "cost_usd",
    "energy": "energy_wh_per_km",
    "range": "range_km",
    "accel": "accel_time_s",
    "total_mass": "mass_kg",
    "pack_mass": "pack_mass_kg",
    "top_speed": "top_speed_m_per_s",
    "cells": "cells",
}
"""Short objective names and the figure each stands for (mass: motors and pack)."""
_LARGER_IS_BETTER = {
    "range_km",
    "top_speed_m_per_s",
    "range_margin",
    "accel_margin",
    "stability_margin",
    "rms_torque_margin",
    "usable_energy_wh",
}
_NUMERIC = {name for name, kind in FIGURES if kind in ("float", "int")}
_CLOUD_LIMIT = 500_000  # feasible points kept for the plot; beyond, every other one is dropped


class Objective(NamedTuple):
    name: str
    """The figure (a row's column)."""
    maximise: bool

    @property
    def label(self) -> str:
        return f"{self.name} ({'max' if self.maximise else 'min'})"


def parse_objectives(
    text: str, option: str = "--pareto", extra: Sequence[str] = ()
) -> list[Objective]:
    """``mass,cost,range:max`` as objectives; ``extra`` are more numeric columns (the varied
    keys)."""
    out: list[Objective] = []
    for part in (p.strip() for p in text.split(",")):
        if not part:
            continue
        name, _, sense = part.partition(":")
        name = SHORT_NAMES.get(name.strip(), name.strip())
        if name not in _NUMERIC and name not in extra:
            known = ", ".join([*SHORT_NAMES, *sorted(_NUMERIC)])
            raise UsageError(f"{option}: unknown objective '{part}'; expected one of {known}")
        if sense not in ("", "min", "max"):
            raise UsageError(f"{option}: '{part}': expected NAME, NAME:min or NAME:max")
        maximise = sense == "max" or (sense == "" and name in _LARGER_IS_BETTER)
        out.append(Objective(name, maximise))
    if not out:
        raise UsageError(f"{option}: expected at least one objective, e.g. mass,energy")
    if len({o.name for o in out}) != len(out):
        raise UsageError(f"{option}: an objective is named twice")
    return out


def nondominated(points: NDArray[np.float64]) -> NDArray[np.bool_]:
    """Which rows of ``points`` (designs x objectives, all minimised) no other row dominates:
    none is at least as good in every objective and better in one."""
    n = len(points)
    keep = np.ones(n, dtype=bool)
    block = max(1, 4_000_000 // max(n * points.shape[1], 1))
    for start in range(0, n, block):
        p = points[start : start + block]
        no_worse = np.all(points[None, :, :] <= p[:, None, :], axis=2)
        better = np.any(points[None, :, :] < p[:, None, :], axis=2)
        keep[start : start + block] = ~np.any(no_worse & better, axis=1)
    return keep


class Front:
    """The running Pareto front of the rows seen, and the feasible cloud of two axes."""

    def __init__(self, objectives: Sequence[Objective], axes: Sequence[str] = ()) -> None:
        self.objectives = list(objectives)
        self.axes = list(axes)
        self.rows: list[dict[str, Any]] = []
        self.points = np.empty((0, len(self.objectives)))
        self.cloud: list[NDArray[np.float64]] = []
        self.cloud_size = 0
        self.thinning = 1
        self.seen = 0

    def _signed(self, row: dict[str, Any]) -> list[float] | None:
        values = []
        for o in self.objectives:
            v = row.get(o.name)
            if v is None or isinstance(v, bool) or not np.isfinite(v):
                return None
            values.append(-float(v) if o.maximise else float(v))
        return values

    def add(self, rows: Sequence[dict[str, Any]]) -> None:
        """Merge a chunk's feasible rows into the front (and the cloud)."""
        fresh, points = [], []
        for row in rows:
            if not row["feasible"]:
                continue
            signed = self._signed(row)
            if signed is None:
                continue
            fresh.append(row)
            points.append(signed)
        if self.axes:
            self._add_cloud(rows)
        if not fresh:
            return
        everything = np.vstack([self.points, np.array(points)])
        keep = nondominated(everything)
        candidates = self.rows + fresh
        self.rows = [r for r, k in zip(candidates, keep, strict=True) if k]
        self.points = everything[keep]

    def _add_cloud(self, rows: Sequence[dict[str, Any]]) -> None:
        xs = []
        for row in rows:
            if not row["feasible"]:
                continue
            x, y = (row.get(a) for a in self.axes)
            if x is None or y is None:
                continue
            self.seen += 1
            if self.seen % self.thinning == 0:
                xs.append((float(x), float(y)))
        if xs:
            self.cloud.append(np.array(xs))
            self.cloud_size += len(xs)
        if self.cloud_size > _CLOUD_LIMIT:
            whole = np.vstack(self.cloud)[::2]
            self.cloud, self.cloud_size, self.thinning = [whole], len(whole), self.thinning * 2

    def sorted_rows(self) -> list[dict[str, Any]]:
        """The front, best first in the first objective (then the design index)."""
        order = np.lexsort((np.array([r["design"] for r in self.rows]), self.points[:, 0]))
        return [self.rows[i] for i in order] if self.rows else []

    def cloud_points(self) -> NDArray[np.float64]:
        return np.vstack(self.cloud) if self.cloud else np.empty((0, 2))
