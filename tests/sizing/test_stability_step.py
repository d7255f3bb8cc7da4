"""The stability step: limits per layout by hand, margins, the traction cap, infeasibility."""

from __future__ import annotations

import json
import math
from typing import Any

import pytest
from typer.testing import CliRunner

from evcalc.cli import app
from evcalc.pipeline import run
from evcalc.sizing.stability import Geometry, stability_limits
from evcalc.spec import parse_spec
from tests.conftest import ROOT

G = 9.80665
runner = CliRunner()


def _spec(vehicle: dict[str, Any] | None = None, **sections: Any) -> Any:
    data: dict[str, Any] = {
        "vehicle": {
            "layout": "four-wheeler",
            "curb_mass": 1000.0,
            "wheelbase": 2.5,
            "cg_to_front_axle": 1.0,
            "cg_height": 0.5,
            "track": 1.5,
            "wheel_radius": 0.3,
            "frontal_area": 2.0,
            "drag_coefficient": 0.3,
            "rolling_resistance": 0.01,
            "driven_axle": "rear",
            **(vehicle or {}),
        },
        "environment": {"road_friction": 0.8},
        "requirements": {"top_speed": 30.0},
    }
    for name, values in sections.items():
        data.setdefault(name, {}).update(values)
    if data["vehicle"]["layout"] == "two-wheeler":
        del data["vehicle"]["track"]  # its wheels run in line: a track is refused
    return parse_spec(data)


def test_four_wheeler_by_hand() -> None:
    # l_f = 1.0, l_r = 1.5, L = 2.5, h = 0.5, mu = 0.8, rear drive.
    # Rear traction with load transfer: a = mu g l_f / (L - mu h) = 0.8 g 1.0 / 2.1 = 0.381 g.
    # Wheelie: g l_r / h = 3 g (never first). Braking all wheels: mu g; stoppie g l_f/h = 2 g.
    # Lateral: t / (2 h) = 1.5 g > mu, so it slides first at 0.8 g.
    # Grade: tan = mu l_f / (L - mu h) = 0.381 (38.1 %), tip-back l_r / h = 3 (300 %).
    s = stability_limits(Geometry.from_spec(_spec(), 1000.0))
    assert s.accel_limit == pytest.approx(0.8 * G / 2.1)
    assert s.accel_limited_by.startswith("traction")
    assert s.brake_limit == pytest.approx(0.8 * G) and s.brake_limited_by.startswith("slide")
    assert s.rollover_threshold == pytest.approx(1.5)
    assert s.lateral_limit == pytest.approx(0.8) and s.lateral_limited_by.startswith("slide")
    assert s.grade_limit == pytest.approx(0.8 / 2.1)
    assert s.tip_back_grade == pytest.approx(3.0)
    front, rear = s.axle_loads or (0.0, 0.0)
    assert front == pytest.approx(1000 * G * 1.5 / 2.5) and rear == pytest.approx(1000 * G * 0.4)


def test_tall_four_wheeler_rolls_before_it_slides() -> None:
    # h = 1.0, t = 1.5: t / (2 h) = 0.75 g < mu = 0.8, so rollover binds.
    s = stability_limits(Geometry.from_spec(_spec({"cg_height": 1.0}), 1000.0))
    assert s.lateral_limit == pytest.approx(0.75)
    assert s.lateral_limited_by.startswith("rollover")


def test_delta_and_tadpole_by_hand() -> None:
    # Three-wheeler, t = 1.5 (the two-wheel axle), L = 2.5, l_f = 1.0, h = 0.5.
    # Delta (single wheel in front): the CG is l_f = 1.0 from the single wheel's axle, so
    # the half width of the wheel triangle at the CG is (t/2)(l_f/L) = 0.75 * 0.4 = 0.3 m and
    # the threshold 0.3 / 0.5 = 0.6 g. Tadpole (single wheel behind): (t/2)(l_r/L) = 0.45 m,
    # 0.9 g, above mu = 0.8, so the tadpole slides first.
    delta = stability_limits(Geometry.from_spec(_spec({"layout": "three-wheeler-delta"}), 1000.0))
    tadpole = stability_limits(
        Geometry.from_spec(_spec({"layout": "three-wheeler-tadpole"}), 1000.0)
    )
    assert delta.rollover_threshold == pytest.approx(0.6)
    assert delta.lateral_limited_by.startswith("rollover")
    assert tadpole.rollover_threshold == pytest.approx(0.9)
    assert tadpole.lateral_limit == pytest.approx(0.8)


def test_two_wheeler_meets_the_lecture_bound_at_the_wheelie_point() -> None:
    # Two-wheeler, rear drive, l_r = 0.4, h = 1.0, so the wheelie point is mu = l_r/h = 0.4:
    # there the load-transfer traction limit mu g l_f/(L - mu h) equals the lecture's
    # min(mu, l_r/h) g = 0.4 g. Below it (mu = 0.3) the lecture is optimistic.
    v = {"layout": "two-wheeler", "wheelbase": 1.2, "cg_to_front_axle": 0.8, "cg_height": 1.0}
    at = stability_limits(Geometry.from_spec(_spec(v, environment={"road_friction": 0.4}), 90.0))
    assert at.traction_accel == pytest.approx(0.4 * G)
    assert at.lecture_bound == pytest.approx(0.4 * G)
    below = stability_limits(Geometry.from_spec(_spec(v, environment={"road_friction": 0.3}), 90.0))
    assert below.lecture_bound is not None and below.traction_accel < below.lecture_bound
    # a two-wheeler leans: lean at the slide limit atan(mu)
    assert below.lean_angle == pytest.approx(math.atan(0.3))
    assert below.lateral_limited_by.startswith("slide")


def test_margins_and_infeasible_turn() -> None:
    # Turn of 10 m at 40 km/h needs v^2/(R g) = 12.35^2 / 98.07 = 1.26 g > 0.8 g: infeasible.
    spec = _spec(requirements={"turn": {"radius": "10 m", "speed": "40 km/h"}})
    design = run(spec, "x", ("stability",))
    m = design.margins["turn"]
    assert m.need == pytest.approx((40 / 3.6) ** 2 / (10 * G))
    assert m.margin == pytest.approx(0.8 / m.need)
    assert not design.feasible
    (found,) = design.findings
    assert found.code == "stability.lateral" and found.key == "requirements.turn"
    # the record keeps m/s^2: v^2 / R against mu g
    assert found.value == pytest.approx((40 / 3.6) ** 2 / 10, rel=1e-12)
    assert found.limit == pytest.approx(0.8 * G, rel=1e-12)
    assert found.margin == pytest.approx(m.margin, rel=1e-12)
    assert found.margin == pytest.approx(0.6355, abs=5e-5)
    assert found.facts["limited_by"].startswith("slide")
    # golden sentence: the turn in g (the record's m/s^2 over its gravity), the margin to 2 digits
    assert found.message == (
        "the required turn needs 1.26 g but slide (the tyres slide before it tips) limits it to "
        "0.8 g (margin 0.64); try grippier tyres or a gentler requirement"
    )


def test_grade_requirement_beyond_traction_is_infeasible() -> None:
    # Front drive with l_r = 1.5: the tyres give F = m mu g l_r cos(th) / (L + mu h) on a
    # slope th (load transfer included), so by traction alone tan = mu l_r / (L + mu h)
    # = 1.2 / 2.9 = 41.4 %. Climbing at 5 km/h the tyres also carry rolling (f = 0.01) and
    # drag (0.5 x 1.2 x 0.3 x 2 x 1.389^2 = 0.694 N). The rolling resistance acts at the road
    # and moves no load, so with W = m g cos the front gives F = mu (W l_r + h f W) / (L + mu h)
    # and the climb needs W tan + f W + D:
    # tan + f + D / W = 0.8 (1.5 + 0.005) / 2.9 = 1.204 / 2.9 = 41.517 %, so the climbable
    # slope is 41.517 - 1.000 - 0.008 = 40.510 % (recomputed by hand; 40.37 % when rolling
    # resistance was counted in the load transfer). Ask for 50 %.
    spec = _spec(
        {"driven_axle": "front"}, requirements={"grade": {"slope": "50 %", "speed": "5 km/h"}}
    )
    design = run(spec, "x", ("stability",))
    drag = 0.5 * 1.2 * 0.3 * 2.0 * (5 / 3.6) ** 2
    expected = 1.204 / 2.9 - 0.01 - drag / (1000 * G) * math.sqrt(1 + 0.4051**2)
    assert design.stability.grade_limit == pytest.approx(1.2 / 2.9)
    assert design.margins["grade"].limit == pytest.approx(expected, rel=1e-4)
    assert design.margins["grade"].margin == pytest.approx(expected / 0.5, rel=1e-4)
    assert not design.feasible
    (found,) = design.findings
    assert found.code == "stability.grade" and found.key == "requirements.grade"
    assert found.value == pytest.approx(0.5, rel=1e-12) and found.unit == ""
    assert found.limit == pytest.approx(expected, rel=1e-4)
    assert found.margin == pytest.approx(expected / 0.5, rel=1e-4)
    assert found.facts["limited_by"].startswith("traction")


# The driven (rear) wheels' half of the estimated rotating mass, 3 % of 1000 kg: its spin-up
# takes drive torque that never reaches the tyres' contact.
DRIVELINE = 0.03 * 1000 / 2


def _slip_wheel_force(tyre: float, resist: float) -> float:
    """The wheel force at which the tyres give ``tyre`` while accelerating against
    ``resist``: tyre + m_d a, a = (tyre - resist) / (m_eff - m_d), m_eff = 1030 kg. [N]"""
    return tyre + DRIVELINE * (tyre - resist) / (1030 - DRIVELINE)


def test_traction_cap_limits_the_torque_passed_on() -> None:
    # A launch of 6 m/s^2 asks ~6.3 kN from a rear-drive car whose tyres give
    # mu (W l_f - h R) / (L - mu h) with W = m g and the rolling resistance R = f W at the
    # road (it moves no load): 0.8 x 1000 g x (1.0 - 0.5 x 0.01) / 2.1 = 3.717 kN (by hand;
    # 3.736 kN with R in the load transfer). Infeasible, and the peak wheel torque passed to
    # motor sizing is the wheel force at that tyre force: 3.717 kN plus the driveline's
    # spin-up at the launch point (base speed 10 m/s, road load 98.07 + 36 N), times 0.3 m.
    spec = _spec(requirements={"acceleration": {"rate": "6 m/s^2"}})
    design = run(spec, "x")
    cap = 1000 * 0.8 * G * 0.995 / 2.1
    wheel = _slip_wheel_force(cap, 1000 * G * 0.01 + 0.5 * 1.2 * 0.3 * 2.0 * 10.0**2)
    assert design.demand.capped["acceleration"] == pytest.approx(cap)
    assert design.demand.peak.wheel_torque == pytest.approx(wheel * 0.3)
    assert design.demand.points["acceleration"].force > cap
    assert not design.feasible and design.margins["acceleration"].margin < 1


def test_capped_zero_to_v_needs_more_power() -> None:
    # 0-100 km/h in 9 s on a rear-drive car: with the traction cap the launch is weaker, so
    # the power that meets the time is higher than without it, and the point sits at the
    # envelope corner v_c = P / F_cap, F_cap the wheel force at the tyre limit
    # 0.8 x 1000 g x 0.995 / 2.1 as above, with the road load at v_c.
    spec = _spec(requirements={"acceleration": {"to": "100 km/h", "time": "9 s"}})
    from evcalc.sizing.demand import compute_demand

    free = compute_demand(spec).points["acceleration"]
    capped = run(spec, "x").demand.points["acceleration"]
    v = capped.speed
    cap = _slip_wheel_force(1000 * 0.8 * G * 0.995 / 2.1, 1000 * G * 0.01 + 0.36 * v**2)
    assert capped.wheel_power > free.wheel_power
    assert capped.force == pytest.approx(cap, rel=1e-6)
    assert v == pytest.approx(capped.wheel_power / cap, rel=1e-6)


def _cli(*args: str) -> tuple[int, str, str]:
    r = runner.invoke(app, list(args), env={"COLUMNS": "120", "NO_COLOR": "1"})
    return r.exit_code, r.stdout, r.stderr


def test_rollover_on_the_trike_spec() -> None:
    code, out, _ = _cli("rollover", str(ROOT / "specs" / "delivery-trike.toml"), "--json")
    s = json.loads(out)["stability"]
    # delta, t = 1.1, l_f = 1.2, L = 1.9, h = 0.75: (0.55 * 1.2 / 1.9) / 0.75 = 0.463 g
    assert code == 0
    assert s["lateral_limit_g"] == pytest.approx(0.55 * 1.2 / 1.9 / 0.75)
    assert s["margins"]["turn"]["need"] == pytest.approx((20 / 3.6) ** 2 / (8 * G))
    assert set(s["axle_loads_n"]) == {"front", "rear"}
    for key in ("accel_limited_by", "brake_limited_by", "lateral_limited_by", "grade_limited_by"):
        assert s[key]
    code, text, _ = _cli("rollover", str(ROOT / "specs" / "delivery-trike.toml"))
    assert code == 0 and "rollover (tips before" in text and "margin" in text


def test_rollover_from_options() -> None:
    code, out, _ = _cli(
        "rollover",
        "--layout",
        "four-wheeler",
        "--wheelbase",
        "100 in",
        "--cg-to-front-axle",
        "1 m",
        "--cg-height",
        "0.5 m",
        "--track",
        "1.5 m",
        "--friction",
        "0.8",
        "--json",
    )
    s = json.loads(out)["stability"]
    L = 100 * 0.0254
    assert code == 0
    assert s["accel_limit_m_per_s2"] == pytest.approx(0.8 * G * 1.0 / (L - 0.4))
    assert s["lateral_limit_g"] == pytest.approx(0.8)


@pytest.mark.parametrize(
    ("args", "phrase"),
    [
        (
            [
                "--layout",
                "four-wheeler",
                "--wheelbase",
                "2 m",
                "--cg-to-front-axle",
                "1 m",
                "--cg-height",
                "0.5 m",
            ],
            "--track: missing",
        ),
        (
            [
                "--layout",
                "two-wheeler",
                "--wheelbase",
                "2 kg",
                "--cg-to-front-axle",
                "1 m",
                "--cg-height",
                "0.5 m",
            ],
            "--wheelbase",
        ),
        (
            [
                "--layout",
                "two-wheeler",
                "--wheelbase",
                "2 m",
                "--cg-to-front-axle",
                "3 m",
                "--cg-height",
                "0.5 m",
            ],
            "--cg-to-front-axle",
        ),
        (
            [
                "--layout",
                "bike",
                "--wheelbase",
                "2 m",
                "--cg-to-front-axle",
                "1 m",
                "--cg-height",
                "0.5 m",
            ],
            "--layout",
        ),
        (["--wheelbase", "2 m"], "--layout"),
    ],
)
def test_rollover_option_errors(args: list[str], phrase: str) -> None:
    code, out, err = _cli("rollover", *args)
    assert code == 2 and phrase in err and "Traceback" not in out + err


def test_drag_at_top_speed_moves_load_to_the_rear() -> None:
    # City car (paper, Table I): aero drag at 120 km/h is 681.8 N (rho 1.18, Cd 0.4, 2.6 m^2);
    # acting at the CG height h = 0.45 m over L = 3.16 m it moves 681.8 x 0.45 / 3.16 = 97.1 N
    # from the front axle to the rear one (paper eq. 4 with Z_d), the total staying m g.
    code, out, _ = _cli("size", str(ROOT / "specs" / "city-car.toml"), "--json")
    s = json.loads(out)["stability"]
    static, fast = s["axle_loads_n"], s["axle_loads_top_speed_n"]
    assert fast["rear"] - static["rear"] == pytest.approx(681.78 * 0.45 / 3.16, rel=1e-3)
    assert fast["front"] + fast["rear"] == pytest.approx(static["front"] + static["rear"])
    assert static["front"] + static["rear"] == pytest.approx(1959 * 9.8)


def test_zero_to_v_margin_counts_rotating_mass_and_road_load() -> None:
    # Rear drive, rotating-mass factor 1.05, no road load: the least constant tyre force for
    # 0-100 km/h in 10 s is (m_eff - m_d) v / t, with m_d the driven wheels' half of the
    # rotating mass, whose spin-up the drive torque pays without the tyres: (1.05 - 0.025) x
    # 2.778 = 2.847 m/s^2 per unit of (static) mass, not the naive v / t = 2.778.
    spec = _spec(
        {"rotating_mass_factor": 1.05, "rolling_resistance": 0.0, "drag_coefficient": 1e-9},
        requirements={"acceleration": {"to": "100 km/h", "time": "10 s"}},
    )
    m = run(spec, "x", ("stability",)).margins["acceleration"]
    assert m.need == pytest.approx(1.025 * (100 / 3.6) / 10, rel=1e-4)
    # All-wheel drive, mu = 0.315: the tyres give mu g = 3.089 m/s^2 per unit mass; every
    # wheel is driven, so the tyres push the translating mass alone: need v / t = 2.778.
    spec = _spec(
        {
            "driven_axle": "all",
            "rotating_mass_factor": 1.05,
            "rolling_resistance": 0.0,
            "drag_coefficient": 1e-9,
        },
        environment={"road_friction": 0.315},
        requirements={"acceleration": {"to": "100 km/h", "time": "10 s"}},
    )
    m = run(spec, "x", ("stability",)).margins["acceleration"]
    assert m.need == pytest.approx((100 / 3.6) / 10, rel=1e-4)
    assert m.limit == pytest.approx(0.315 * G)
    assert m.margin == pytest.approx(0.315 * G / (100 / 36), rel=1e-4)
    # with rolling resistance 0.01 the need rises by f g = 0.098 m/s^2 and with Cd 0.3 by
    # the drag's share (about 0.09 m/s^2 over the run): the margin falls from 1.112 below 1.05
    spec = _spec(
        {"driven_axle": "all", "rotating_mass_factor": 1.05, "drag_coefficient": 0.3},
        environment={"road_friction": 0.315},
        requirements={"acceleration": {"to": "100 km/h", "time": "10 s"}},
    )
    assert run(spec, "x", ("stability",)).margins["acceleration"].margin < 1.05


def test_lecture_bound_only_for_rear_drive_two_wheelers() -> None:
    # The lecture's min(mu, l_r/h) g puts the whole weight on a driven rear wheel: a
    # front-driven scooter gets no such bound (its traction vanishes as the front lifts).
    v = {"layout": "two-wheeler", "wheelbase": 0.83, "cg_to_front_axle": 0.45, "cg_height": 0.95}
    front = stability_limits(Geometry.from_spec(_spec({**v, "driven_axle": "front"}), 87.5))
    rear = stability_limits(Geometry.from_spec(_spec({**v, "driven_axle": "rear"}), 87.5))
    assert front.lecture_bound is None
    # rear: min(0.8, 0.38 / 0.95) g = 0.4 g
    assert rear.lecture_bound == pytest.approx(0.4 * G)
    code, text, _ = _cli("rollover", str(ROOT / "specs" / "e-scooter.toml"))
    assert code == 0 and "is for rear drive" in text and "rear-drive bound" not in text


def test_rear_drive_with_l_near_mu_h_reports_physical_limits() -> None:
    # Two-wheeler, L = 1.0 m, l_f = l_r = 0.5 m, h = 1.0 m, mu = 0.99, rear drive. The
    # load-transfer formula mu g l_f / (L - mu h) = 0.495 / 0.01 g = 49.5 g would ask the rear
    # for 50 times the weight; the rear gives at most mu g = 0.99 g, and the front lifts at
    # g l_r / h = 0.5 g first. Climbing: by traction at most tan = mu = 0.99, tipping back at
    # l_r / h = 0.5 first.
    geo = Geometry("two-wheeler", 1.0, 0.5, 1.0, None, 0.99, "rear", mass=100.0)
    s = stability_limits(geo)
    assert s.traction_accel == pytest.approx(0.99 * G)
    assert s.accel_limit == pytest.approx(0.5 * G)
    assert s.accel_limited_by.startswith("wheelie")
    assert s.traction_grade == pytest.approx(0.99)
    assert s.grade_limit == pytest.approx(0.5) and s.grade_limited_by.startswith("tipping")
    assert s.lecture_bound == pytest.approx(0.5 * G)
    # the useful tractive force: the wheelie's m g l_r / h (no rolling resistance here)
    assert s.traction_force(100.0, 0.0) == pytest.approx(100.0 * G * 0.5)
    assert s.traction_limited_by(100.0, 0.0).startswith("wheelie")


def test_every_printed_limit_is_the_one_its_margin_uses() -> None:
    # City car: the grade row prints the slope climbable at 20 km/h with rolling resistance
    # and drag (the margin's limit), and the traction-only 35.9 % and the tip-back slope
    # only as mechanisms; the acceleration and hill-start rows print the tractive force per
    # unit mass that their margins divide.
    from evcalc.report.sheet import fmt

    spec = str(ROOT / "specs" / "city-car.toml")
    code, out, _ = _cli("rollover", spec, "--json")
    s = json.loads(out)["stability"]
    margins = s["margins"]
    code_text, text, _ = _cli("rollover", spec)
    assert code == 0 and code_text == 0
    rows = {line.split("  ")[1].strip(): line for line in text.splitlines() if line[:2] == "  "}
    grade = margins["grade"]
    assert grade["limit"] < s["traction_grade"]
    assert fmt(grade["limit"] * 100, "%") in rows["grade at its speed"]
    assert fmt(grade["limit"] / grade["need"], digits=3) in rows["grade at its speed"]
    assert fmt(s["traction_grade"] * 100, "%") not in rows["grade at its speed"]
    assert f"steady grade by traction {fmt(s['traction_grade'] * 100, '%')}" in " ".join(
        text.split()
    )
    for key, label in (("acceleration", "acceleration"), ("hill_start", "hill start")):
        m = margins[key]
        assert fmt(m["limit"], "m/s^2") in rows[label]
        assert m["limited_by"] in rows[label]


def test_rolling_resistance_moves_no_load() -> None:
    # Front drive, l_r = 1.5, L = 2.5, h = 0.5, mu = 0.8, f = 0.01, 1000 kg, flat: the
    # rolling resistance R = f W acts at the road, so N_f = (W l_r - h (F_t - R)) / L and
    # F_t = mu (W l_r + h R) / (L + mu h) = 0.8 W (1.5 + 0.005) / 2.9 (by hand; counting R in
    # the load transfer would give 0.8 W 1.5 / 2.9, 0.3 % less).
    s = stability_limits(Geometry.from_spec(_spec({"driven_axle": "front"}), 1000.0))
    w = 1000.0 * G
    assert s.traction_force(1000.0, 0.0) == pytest.approx(0.8 * w * 1.505 / 2.9, rel=1e-12)
    # all-wheel drive: mu W whatever the rolling resistance
    s = stability_limits(Geometry.from_spec(_spec({"driven_axle": "all"}), 1000.0))
    assert s.traction_force(1000.0, 0.0) == pytest.approx(0.8 * w, rel=1e-12)
