"""The secant step of the mass closure on pack-mass functions worked out by hand."""

from __future__ import annotations

import pytest

from evcalc.findings import Finding
from evcalc.sizing.closure import next_pack_mass, settled


def test_a_linear_closure_lands_on_its_fixed_point_in_one_secant_step() -> None:
    # f(m) = 100 + 0.5 m: from m = 0 (f = 100) and m = 100 (f = 150) the secant slope is 0.5,
    # so the next guess is 100 + (150 - 100) / (1 - 0.5) = 200 = f(200), the fixed point.
    step = next_pack_mass([0.0, 100.0], [100.0, 150.0], string_mass=1.0)
    assert step == pytest.approx(200.0)
    assert settled(200.0, 100 + 0.5 * 200.0)


def test_a_gain_of_one_or_more_diverges() -> None:
    # f(m) = 100 + 1.2 m: every kilogram of pack needs 1.2 kg more.
    step = next_pack_mass([0.0, 100.0], [100.0, 220.0], string_mass=1.0)
    assert isinstance(step, Finding) and step.code == "pack.mass-closure-diverges"
    assert step.facts["slope"] == pytest.approx(1.2)
    assert step.value == pytest.approx(100.0) and step.facts["mass_out"] == pytest.approx(220.0)
    assert step.severity == "violation"


def test_steps_within_a_few_strings_take_no_slope() -> None:
    # N is whole: 2 kg apart with 1 kg strings says nothing about the slope; plain iteration.
    assert next_pack_mass([0.0, 100.0, 102.0], [100.0, 102.0, 110.0], 1.0) == pytest.approx(110.0)
