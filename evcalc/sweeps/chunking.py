"""How a sweep's batch rows are cut into chunks of work: a few hundred milliseconds each, so
an interrupted sweep stops soon and the engines' chunks stay balanced."""

from __future__ import annotations

import itertools
from collections.abc import Iterator
from typing import Any

BATCH_CHUNK = 2048
"""Designs per batch chunk: a few hundred milliseconds of cycle checks on a core."""


def in_parts(items: Iterator[Any], size: int) -> Iterator[list[Any]]:
    """Consecutive lists of ``size`` items (the last may be shorter)."""
    while part := list(itertools.islice(items, size)):
        yield part


MASS_KEYS = ("vehicle.payload", "battery.series", "battery.parallel")
"""The batch keys that set a row's vehicle mass: the payload always, the counts where the
vehicle carries its pack."""
_MASS_MS, _RATIO_MS, _ROW_MS, _CHUNK_MS = 3.5, 0.7, 0.1, 500.0
"""What a batch chunk costs (measured on the budget sweep's city car: the motor step of a
vehicle mass, of each ratio at that mass with its pack's needs, a row's cycle check), and
the work a chunk holds at most. Rows that cannot follow the cycle, each driven alone by the
forward simulation (some 7 ms on WLTC), are not foreseen. [ms]"""


def by_cost(
    items: Iterator[Any], mass_at: list[int], ratio_at: int | None = None
) -> Iterator[list[Any]]:
    """Consecutive lists of combinations, each about a chunk's work (``_CHUNK_MS``) where the
    rows differ in vehicle mass (each distinct mass a motor step, ``mass_at``: the places of
    the keys that set it in a combination's values; each distinct ratio at a mass, at
    ``ratio_at`` (None: not varied), its share of it), at most ``BATCH_CHUNK``."""
    part: list[Any] = []
    masses: set[tuple[Any, ...]] = set()
    pairs: set[tuple[Any, ...]] = set()
    for item in items:
        values = tuple(itertools.chain.from_iterable(item))
        mass = tuple(values[i] for i in mass_at)
        masses.add(mass)
        pairs.add((mass, None if ratio_at is None else values[ratio_at]))
        part.append(item)
        cost = _MASS_MS * len(masses) + _RATIO_MS * len(pairs) + _ROW_MS * len(part)
        if cost >= _CHUNK_MS or len(part) == BATCH_CHUNK:
            yield part
            part, masses, pairs = [], set(), set()
    if part:
        yield part
