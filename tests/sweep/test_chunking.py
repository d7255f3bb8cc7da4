"""Batch chunks whose rows carry their own vehicle mass are cut by the work they hold (each
distinct mass a motor step), so a chunk stays a few hundred milliseconds and an interrupted
sweep stops soon; other batch chunks hold BATCH_CHUNK rows."""

from __future__ import annotations

import itertools

from evcalc.sweeps.chunking import BATCH_CHUNK, by_cost, in_parts


def combos(payloads: list[float], ratios: list[float], parallels: list[int]) -> list[tuple]:  # type: ignore[type-arg]
    """Combinations as the plan gives them: one tuple of values per dimension."""
    return list(
        itertools.product(
            [(w,) for w in payloads], [(i,) for i in ratios], [(n,) for n in parallels]
        )
    )


def test_rows_of_distinct_masses_make_small_chunks() -> None:
    # each row its own mass and (mass, ratio): 3.5 + 0.7 + 0.1 = 4.3 ms a row, so a chunk
    # reaches 500 ms at its 117th row (116 x 4.3 = 498.8, 117 x 4.3 = 503.1)
    items = combos([0.0], [10.0], list(range(20, 320)))
    parts = list(by_cost(iter(items), [0, 2], 1))
    assert [len(p) for p in parts] == [117, 117, 66]
    assert [x for p in parts for x in p] == items  # in order, none lost


def test_rows_of_one_mass_share_its_motor_step() -> None:
    # one mass, every row another ratio: 3.5 ms once, then 0.8 ms a row: 500 ms at the 621st
    # (3.5 + 620 x 0.8 = 499.5, 3.5 + 621 x 0.8 = 500.3)
    items = combos([0.0], [8 + k / 1000 for k in range(1400)], [30])
    parts = list(by_cost(iter(items), [0, 2], 1))
    assert [len(p) for p in parts] == [621, 621, 158]


def test_rows_that_differ_in_no_mass_nor_ratio_cost_their_cycle_check_only() -> None:
    # a review found every row counted as its own (mass, ratio): rows of one mass and one
    # ratio (here differing only in the parallel count, a pack the curb mass holds whatever
    # its mass: not a mass key) share the motor step, 3.5 + 0.7 ms once and 0.1 ms a row, so
    # a chunk holds BATCH_CHUNK of them (3.5 + 0.7 + 2048 x 0.1 = 209 ms)
    items = combos([0.0], [10.0], list(range(1, 3001)))
    parts = list(by_cost(iter(items), [0], 1))
    assert [len(p) for p in parts] == [BATCH_CHUNK, 3000 - BATCH_CHUNK]


def test_other_batch_chunks_hold_batch_chunk_rows() -> None:
    parts = list(in_parts(iter(range(5000)), BATCH_CHUNK))
    assert [len(p) for p in parts] == [2048, 2048, 904]
