"""Tests of evcalc.physics.battery: pack figures, current, sag, heat, energy demand.

"Lecture 1" is "Introduction to Autonomous Electric Vehicles", lecture 1.
"""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import assume, given
from hypothesis import strategies as st

from evcalc.physics.battery import (
    c_rate,
    cell_current,
    heat_power,
    matched_load_current,
    max_power,
    pack_capacity,
    pack_current,
    pack_current_of_cells,
    pack_energy,
    pack_mass,
    pack_resistance,
    pack_voltage,
    power_at_current,
    power_at_terminal_voltage,
    rated_power_energy,
    state_of_charge,
    terminal_voltage,
)
from evcalc.units import AMPERE_HOUR, KMH, WATT_HOUR

AH = AMPERE_HOUR  # C
WH = WATT_HOUR  # J

# --- golden: the lecture's battery selection example ----------------------------------------
# Source: lecture 1, "Battery selection example": a 1 kW, 50 V motor, 500 kg vehicle,
# 40 km/h top speed, 200 km range, battery and motor efficiency 80 % each, 1.1 stop-start factor.
# (The vehicle mass is given but the rated-power method does not use it.)


def test_lecture_example_currents() -> None:
    # "Nominal current I = 1KW / 50V = 20 A": the lecture's supply is ideal (R = 0).
    nominal = float(pack_current(1000.0, 50.0, 0.0))
    assert nominal == pytest.approx(20.0, rel=1e-12)
    # "Adjusted current ~ 1.1 * I = 22A" and "Power needed = 22 * 50 = 1.1kW"
    adjusted = 1.1 * nominal
    assert adjusted == pytest.approx(22.0, rel=1e-12)
    assert adjusted * 50.0 == pytest.approx(1100.0, rel=1e-12)


def test_lecture_example_energy() -> None:
    # 1.1 kW x (200 km / 40 km/h = 5 h) / (0.8 x 0.8) = 8.59375 kWh, recomputed from the
    # formula; the lecture prints it rounded to "~8.6 kWh".
    energy = rated_power_energy(1000.0, 1.1, 200e3, 40.0 * KMH, 0.8, 0.8)
    assert float(energy) == pytest.approx(8593.75 * WATT_HOUR, rel=1e-12)
    assert float(energy) / WATT_HOUR / 1000.0 == pytest.approx(8.6, abs=0.05)


# --- golden: the lecture's Tesla Model S pack ------------------------------------------------
# Source: lecture 1, "Tesla": 96s x 74p, 4.1 V fully charged, 2.8 Ah cells; "Additional
# factors in battery pack design": 48 g and USD 1.50 per cell.
# (the real Model S 85 cell is about 3.4 Ah, for 85 kWh; the tests follow the lecture's
# 2.8 Ah.)


def test_tesla_pack_voltage_and_capacity() -> None:
    # 96 x 4.1 V = 393.6 V; the lecture prints "96 * 4.1 ~ 390V", rounded down.
    assert float(pack_voltage(4.1, 96)) == pytest.approx(393.6, rel=1e-12)
    # 74 x 2.8 Ah = 207.2 Ah, printed exactly.
    assert float(pack_capacity(2.8 * AH, 74)) / AH == pytest.approx(207.2, rel=1e-12)


def test_tesla_pack_energy() -> None:
    # The lecture reckons the energy at the fully charged 4.1 V, not the nominal 3.6 V:
    # 96 x 4.1 V x 207.2 Ah = 81,553.92 Wh; it prints "~ 81 kWh" (truncated, not rounded).
    energy = float(pack_energy(4.1, 2.8 * AH, 96, 74)) / WH
    assert energy == pytest.approx(81_553.92, rel=1e-12)
    assert energy == pytest.approx(393.6 * 207.2, rel=1e-12)
    assert energy / 1000.0 == pytest.approx(81.0, abs=1.0)
    # At the nominal 3.6 V the same pack would store 96 x 3.6 x 207.2 = 71,608.32 Wh.
    assert float(pack_energy(3.6, 2.8 * AH, 96, 74)) / WH == pytest.approx(71_608.32, rel=1e-12)


def test_tesla_pack_cells_mass_and_cost() -> None:
    cells = 96 * 74
    assert cells == 7104
    # 7104 x 48 g = 340.992 kg for the cells alone; the lecture prints "~350 Kgs" (2.6 % high).
    mass = float(pack_mass(0.048, 96, 74))
    assert mass == pytest.approx(340.992, rel=1e-12)
    assert mass == pytest.approx(350.0, rel=0.03)
    # 7104 x USD 1.50 = USD 10,656; the lecture prints "~10K$".
    assert cells * 1.50 == pytest.approx(10_656.0, rel=1e-12)
    # with housing, wiring and cooling (the spec format's default pack_mass_factor 1.4)
    assert float(pack_mass(0.048, 96, 74, 1.4)) == pytest.approx(477.3888, rel=1e-12)


# --- golden: the paper's pack ----------------------------------------------------------------
# Source: the paper "Build a Model and Survey the Dynamics of Electric Vehicles according to
# the Testing Cycle", section III.B, "Battery specifications": 4200 mAh, 3.7 V cells.
# The paper's wording: a "Module" is 6 cells in parallel (3.7 V, "C_M = 6 x 4200 = 25.2 A.h",
# a slip for 25,200 mAh); a "row" is 10 modules in series (37 V); a "Block" is ten rows in
# parallel (37 V, "C_B = 10 x 25.2 = 252 A.h"); the battery is 10 blocks in series ("10 x 37 =
# 370 V"). So 10 blocks x 10 modules = 100 cells in series, 6 x 10 = 60 in parallel, 6000
# cells. The paper states no energy; 93.24 kWh is recomputed.


def test_paper_pack_intermediate_figures() -> None:
    assert float(pack_capacity(4.2 * AH, 6)) / AH == pytest.approx(25.2, rel=1e-12)  # module
    assert float(pack_voltage(3.7, 10)) == pytest.approx(37.0, rel=1e-12)  # row of modules
    assert float(pack_capacity(25.2 * AH, 10)) / AH == pytest.approx(252.0, rel=1e-12)  # block
    assert float(pack_voltage(37.0, 10)) == pytest.approx(370.0, rel=1e-12)  # battery


def test_paper_pack() -> None:
    series, parallel = 10 * 10, 6 * 10
    assert float(pack_voltage(3.7, series)) == pytest.approx(370.0, rel=1e-12)
    assert float(pack_capacity(4.2 * AH, parallel)) / AH == pytest.approx(252.0, rel=1e-12)
    energy = float(pack_energy(3.7, 4.2 * AH, series, parallel)) / WH
    assert energy == pytest.approx(93_240.0, rel=1e-12)
    # The paper sizes it for "about 1.5 h continuously at maximum capacity" of its 60 kW motor:
    # 90 kWh, which the pack covers.
    assert energy >= 60e3 * 1.5


# --- pack resistance, current, sag, heat ----------------------------------------------------


def test_pack_resistance_by_hand() -> None:
    # Samsung INR18650-25R, 22.15 mOhm DC typical (lecture 1 datasheet), as 96s74p:
    # 22.15 mOhm x 96 / 74 = 28.735 mOhm.
    assert float(pack_resistance(22.15e-3, 96, 74)) == pytest.approx(0.028735135, rel=1e-8)
    # one cell is one cell; 2s1p doubles, 1s2p halves
    assert pack_resistance(0.02, [1, 2, 1], [1, 1, 2]) == pytest.approx([0.02, 0.04, 0.01])


def test_pack_current_by_hand() -> None:
    # V_oc = 400 V, R = 0.1 Ohm, P = 100 kW: 0.1 I^2 - 400 I + 1e5 = 0,
    # I = (400 - sqrt(160000 - 40000)) / 0.2 = (400 - 346.4102) / 0.2 = 267.949 A.
    current = float(pack_current(100e3, 400.0, 0.1))
    assert current == pytest.approx((400.0 - np.sqrt(120_000.0)) / 0.2, rel=1e-12)
    assert current == pytest.approx(267.949, rel=1e-6)
    # the terminal sags by 0.1 x 267.949 = 26.79 V, dissipating 7.18 kW in the pack
    assert float(terminal_voltage(400.0, 0.1, current)) == pytest.approx(373.205, rel=1e-6)
    assert float(heat_power(0.1, current)) == pytest.approx(7179.68, rel=1e-6)


def test_pack_current_at_and_beyond_max_power() -> None:
    # at the matched load I = V / (2R) and the terminal is at V / 2
    v, r = 48.0, 0.05
    p_max = float(max_power(v, r))
    assert p_max == pytest.approx(48.0**2 / 0.2, rel=1e-12)  # 11,520 W
    assert float(pack_current(p_max, v, r)) == pytest.approx(v / (2 * r), rel=1e-9)
    beyond = pack_current([p_max * 1.001, 2.0 * p_max, 1e9], v, r)
    assert bool(np.all(np.isnan(beyond)))


def test_pack_current_with_zero_resistance() -> None:
    current = pack_current([1000.0, 0.0, -500.0], 50.0, 0.0)
    assert current == pytest.approx([20.0, 0.0, -10.0], rel=1e-12)
    assert float(max_power(50.0, 0.0)) == float("inf")


def test_pack_current_charging() -> None:
    # 10 kW of regen into 400 V behind 0.1 Ohm: 0.1 I^2 - 400 I - 1e4 = 0, the negative root
    # I = (400 - sqrt(160000 + 4000)) / 0.2 = -24.846 A; the terminal rises above V_oc.
    current = float(pack_current(-10e3, 400.0, 0.1))
    assert current == pytest.approx((400.0 - np.sqrt(164_000.0)) / 0.2, rel=1e-12)
    assert current < 0.0
    assert float(terminal_voltage(400.0, 0.1, current)) > 400.0


def test_pack_current_small_load_has_no_cancellation() -> None:
    # 1 W from 400 V behind 1 micro-ohm: I = P / V to 1e-12; the textbook root form would
    # lose most digits here.
    assert float(pack_current(1.0, 400.0, 1e-6)) == pytest.approx(1.0 / 400.0, rel=1e-12)


def test_c_rate() -> None:
    # Lecture 1: "2000 mAh => Battery lasts 1 hour @ 2A discharge" (1C), 2 hours at 1 A.
    assert c_rate([2.0, 1.0, -4.0], 2.0 * AH) == pytest.approx([1.0, 0.5, -2.0], rel=1e-12)


# --- properties -----------------------------------------------------------------------------

voltages = st.floats(1.0, 1000.0)
resistances = st.floats(1e-4, 10.0)
counts = st.integers(1, 500)


@given(
    v=st.floats(2.0, 4.5),
    c=st.floats(0.1, 300.0),
    m=counts,
    n=counts,
)
def test_pack_energy_is_m_n_cell_energy(v: float, c: float, m: int, n: int) -> None:
    cell = v * c
    assert float(pack_energy(v, c, m, n)) == pytest.approx(m * n * cell, rel=1e-12)
    # and equals pack voltage times pack capacity
    assert float(pack_energy(v, c, m, n)) == pytest.approx(
        float(pack_voltage(v, m)) * float(pack_capacity(c, n)), rel=1e-12
    )


@given(v=voltages, r=resistances, fraction=st.floats(-3.0, 1.0))
def test_pack_current_round_trip(v: float, r: float, fraction: float) -> None:
    p_max = v * v / (4.0 * r)
    power = fraction * p_max
    current = float(pack_current(power, v, r))
    assert v * current - r * current**2 == pytest.approx(power, rel=1e-9, abs=1e-9 * p_max)
    # energy balance: what the cells give up = terminal power + heat
    assert v * current == pytest.approx(
        power + float(heat_power(r, current)), rel=1e-9, abs=1e-9 * p_max
    )
    # the operating root never sags the terminal below half the open-circuit voltage
    assert float(terminal_voltage(v, r, current)) >= v / 2.0 * (1.0 - 1e-6)


@given(v=voltages, r=resistances, f1=st.floats(-3.0, 1.0), f2=st.floats(-3.0, 1.0))
def test_pack_current_increases_with_power(v: float, r: float, f1: float, f2: float) -> None:
    assume(f2 > f1 + 1e-6)
    p_max = v * v / (4.0 * r)
    low, high = pack_current([f1 * p_max, f2 * p_max], v, r)
    assert low < high


@given(
    powers=st.lists(st.floats(-1e5, 2e5), min_size=1, max_size=20),
    v=voltages,
    r=st.floats(0.0, 1.0),
)
def test_pack_current_scalar_and_array_agree(powers: list[float], v: float, r: float) -> None:
    array = pack_current(np.array(powers), v, r)
    scalars = np.array([float(pack_current(p, v, r)) for p in powers])
    assert np.array_equal(np.isnan(array), np.isnan(scalars))
    ok = ~np.isnan(scalars)
    assert array[ok] == pytest.approx(scalars[ok], rel=1e-15, abs=0.0)


def test_pack_figures_broadcast_over_designs() -> None:
    series = np.array([[96], [100]])
    parallel = np.array([74, 60])
    energy = pack_energy(3.6, 2.8, series, parallel)
    assert energy.shape == (2, 2)
    assert energy == pytest.approx(3.6 * 2.8 * series * parallel, rel=1e-12)


@given(
    power=st.floats(1.0, 2e5),
    v=st.floats(3.0, 800.0),
    r=st.floats(0.0, 5.0),
    limit=st.floats(0.5, 200.0),
)
def test_strings_for_power_is_the_fewest_that_keep_cells_within_their_limit(
    power: float, v: float, r: float, limit: float
) -> None:
    from evcalc.physics.battery import strings_for_power

    n = strings_for_power(power, v, r, limit)

    def cell_current(strings: int) -> float:
        return float(pack_current(power, v, r / strings)) / strings

    # N strings deliver the power with every cell within its limit ...
    assert cell_current(n) <= limit * (1 + 1e-6)
    # ... and one fewer cannot (the current is above the limit, or there is no solution)
    if n > 1:
        fewer = cell_current(n - 1)
        assert not fewer <= limit * (1 - 1e-6)  # NaN (no solution) compares False too


# --- the cycle check's forms: saturating current, limits as powers, coulomb counting ------


def test_saturated_pack_current_is_the_matched_load_current_beyond_max_power() -> None:
    # 48 V behind 0.05 Ohm gives at most 11,520 W at 480 A; asked more, the pack gives its
    # matched-load current instead of no answer, and below that it is the usual root
    v, r = 48.0, 0.05
    assert float(matched_load_current(v, r)) == pytest.approx(480.0, rel=1e-12)
    p_max = float(max_power(v, r))
    powers = np.array([-5e3, 0.0, 5e3, p_max, 1.5 * p_max])
    saturated = pack_current(powers, v, r, saturate=True)
    assert saturated[:3] == pytest.approx(pack_current(powers[:3], v, r), rel=1e-15)
    assert saturated[3:] == pytest.approx([480.0, 480.0], rel=1e-9)
    assert float(matched_load_current(v, 0.0)) == float("inf")  # an ideal source


def test_power_at_current_by_hand_and_beyond_the_matched_load() -> None:
    # 400 V behind 0.1 Ohm at 267.949 A delivers the 100 kW of test_pack_current_by_hand;
    # charging at 24.846 A takes the 10 kW of test_pack_current_charging
    assert float(power_at_current(267.949192, 400.0, 0.1)) == pytest.approx(100e3, rel=1e-8)
    assert float(power_at_current(-24.845673, 400.0, 0.1)) == pytest.approx(-10e3, rel=1e-6)
    # no power on the operating branch draws the matched-load current (2000 A) or more
    beyond = power_at_current([2000.0, 3000.0], 400.0, 0.1)
    assert bool(np.all(np.isinf(beyond)))


@given(v=voltages, r=resistances, fraction=st.floats(-3.0, 0.999))
def test_power_at_current_inverts_pack_current(v: float, r: float, fraction: float) -> None:
    p_max = v * v / (4.0 * r)
    current = float(pack_current(fraction * p_max, v, r))
    assert float(power_at_current(current, v, r)) == pytest.approx(
        fraction * p_max, rel=1e-9, abs=1e-9 * p_max
    )


def test_power_at_terminal_voltage_by_hand() -> None:
    # 400 V behind 0.1 Ohm sagging to 373.205 V carries 267.949 A: 100 kW
    assert float(power_at_terminal_voltage(373.205081, 400.0, 0.1)) == pytest.approx(
        100e3, rel=1e-8
    )
    # below V_oc / 2 no deliverable power sags it that far: the maximum power, 400 kW
    assert float(power_at_terminal_voltage(150.0, 400.0, 0.1)) == pytest.approx(400e3)


@given(v=voltages, r=resistances, fraction=st.floats(0.0, 0.999))
def test_power_at_terminal_voltage_inverts_the_sag(v: float, r: float, fraction: float) -> None:
    p_max = v * v / (4.0 * r)
    sag = float(terminal_voltage(v, r, pack_current(fraction * p_max, v, r)))
    assert float(power_at_terminal_voltage(sag, v, r)) == pytest.approx(
        fraction * p_max, rel=1e-6, abs=1e-9 * p_max
    )


def test_cell_and_pack_currents_of_parallel_strings() -> None:
    # 74 strings share 740 A: 10 A each; at a 20 A cell limit the pack carries 1480 A
    assert float(cell_current(740.0, 74)) == pytest.approx(10.0, rel=1e-12)
    assert float(pack_current_of_cells(20.0, 74)) == pytest.approx(1480.0, rel=1e-12)


def test_state_of_charge_by_coulomb_counting() -> None:
    # a 50 A h pack that has given 10 A h is at 80 %; 5 A h of regen brings it to 90 %
    q = 50.0 * AH
    assert float(state_of_charge(1.0, 10.0 * AH, q)) == pytest.approx(0.8, rel=1e-12)
    assert float(state_of_charge(0.8, -5.0 * AH, q)) == pytest.approx(0.9, rel=1e-12)


def test_a_full_pack_refuses_the_charge_beyond_full() -> None:
    from evcalc.physics.battery import refused_charge

    # by hand: room for 2 C; the cycle draws -1, -3, -2, +1, -5 C cumulatively (charging first)
    drawn = np.array([-1.0, -3.0, -2.0, 1.0, -5.0])
    refused = refused_charge(drawn, 2.0)
    np.testing.assert_allclose(refused, [0.0, 1.0, 1.0, 1.0, 3.0])
    held = drawn + refused  # never more charge taken in than there was room for
    np.testing.assert_allclose(held, [-1.0, -2.0, -1.0, 2.0, -2.0])
    assert np.all(held >= -2.0)
    # a pack that only discharges refuses nothing
    assert not refused_charge(np.array([1.0, 2.0, 3.0]), 0.0).any()
