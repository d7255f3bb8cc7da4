"""Batches in chunks and in processes: the chunks cover the designs in order, and the results
join as if checked at once."""

from __future__ import annotations

from typing import NamedTuple

import numpy as np
import pytest

from evcalc.sizing.batch_run import chunked, concatenate, rows_of


class Inputs(NamedTuple):
    x: np.ndarray
    y: np.ndarray


class Inner(NamedTuple):
    z: np.ndarray
    flags: dict[str, np.ndarray]


class Out(NamedTuple):
    total: float
    """A figure of the whole batch (taken from the first chunk)."""
    doubled: np.ndarray
    counts: dict[str, np.ndarray]
    inner: Inner | None


def _check(shared: float, rows: tuple[Inputs, Inputs | None], keep: bool) -> Out:
    """A stand-in check: 2 x + y + shared per design; the inner record only when kept."""
    a, b = rows
    extra = np.zeros_like(a.x) if b is None else b.x
    inner = Inner(a.x * a.y, {"big": a.x > 2.0}) if keep else None
    return Out(shared, 2.0 * a.x + a.y + extra + shared, {"big": (a.x > 2.0).astype(int)}, inner)


def _inputs(n: int) -> Inputs:
    return Inputs(np.arange(n, dtype=float), np.linspace(0.0, 1.0, n))


def test_rows_of_takes_the_same_designs_of_every_record() -> None:
    a, b = rows_of((_inputs(6), None), slice(2, 4))
    assert b is None
    assert a.x == pytest.approx([2.0, 3.0]) and a.y == pytest.approx([0.4, 0.6])


@pytest.mark.parametrize("chunk", [1, 2, 4, 7, 100])
def test_chunks_join_as_if_checked_at_once(chunk: int) -> None:
    rows = (_inputs(7), _inputs(7))
    whole = _check(0.5, rows, True)
    parts = chunked(_check, 0.5, rows, designs=7, steps=1, keep=True, chunk=chunk)
    assert parts.total == pytest.approx(0.5)
    assert parts.doubled == pytest.approx(whole.doubled, rel=1e-15)
    assert parts.counts["big"].tolist() == whole.counts["big"].tolist()
    assert parts.inner is not None and whole.inner is not None
    assert parts.inner.z == pytest.approx(whole.inner.z, rel=1e-15)
    assert parts.inner.flags["big"].tolist() == whole.inner.flags["big"].tolist()


def test_a_batch_shared_among_processes_joins_in_order() -> None:
    rows = (_inputs(40), None)
    here = chunked(_check, 1.0, rows, designs=40, steps=1, chunk=3, workers=1)
    there = chunked(_check, 1.0, rows, designs=40, steps=1, chunk=3, workers=2)
    assert there.inner is None
    assert there.doubled == pytest.approx(here.doubled, rel=1e-15)


def test_concatenate_of_one_part_is_that_part() -> None:
    one = _check(0.0, (_inputs(3), None), False)
    assert concatenate([one]) is one
