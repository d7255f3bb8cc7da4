"""A robot's tip-over limits along its path (evcalc.robot.tipping), by hand and by property.

The box robot is the trial's warehouse robot: a differential drive, driven wheels 0.5 m apart
on the rear axle, casters on the front axle 0.6 m ahead, the centre of gravity midway
(l_f = l_r = 0.3 m) and 3 m high; g = 9.80665 m/s^2 (the spec's default gravity).
"""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from evcalc.robot.path import RobotPath
from evcalc.robot.tipping import tip_findings, tipping
from evcalc.spec import Spec
from tests.robot.test_drive import _spec, _turn_in_place

G = 9.80665


def _box(h: float = 3.0, **robot: object) -> Spec:
    vehicle = {
        "wheelbase": 0.6,
        "cg_to_front_axle": 0.3,
        "cg_height": h,
        "track": 0.5,
    }
    return _spec(vehicle=vehicle, robot=robot)


def _straight(accel: float, brake: float, top: float = 1.5) -> RobotPath:
    """From rest to ``top`` at ``accel``, and back to rest at ``brake`` (one step each)."""
    t = np.array([0.0, top / accel, top / accel + top / brake])
    return RobotPath(t, np.array([0.0, top, 0.0]), np.zeros(3), np.zeros(3), "straight")


def test_the_box_robot_tips_braking_and_accelerating_by_hand() -> None:
    # moments about the casters' axle with the driven wheels just lifting: m d h = m g l_f,
    # d = g l_f / h = 9.80665 x 0.3 / 3 = 0.980665 m/s^2; about the driven axle the same,
    # g l_r / h (l_r = l_f here): 3 m/s^2 each way tips it both ways
    tip = tipping(_box(), _straight(3.0, 3.0))
    assert tip.limit[0] == pytest.approx(np.full(2, G * 0.3 / 3.0), rel=1e-12)
    assert tip.limit[1] == pytest.approx(np.full(2, G * 0.3 / 3.0), rel=1e-12)
    assert tip.asked[0] == pytest.approx([-3.0, 3.0], rel=1e-12)
    found = tip_findings(_box(), _straight(3.0, 3.0), tip)
    assert [f.facts["direction"] for f in found] == ["forward", "backward"]
    assert all(f.code == "path.tip-over" and f.severity == "violation" for f in found)
    assert found[0].margin == pytest.approx(0.980665 / 3.0, rel=1e-12)
    assert found[0].facts["edge"] == "the casters"
    # at 0.25 m high: g 0.3 / 0.25 = 11.77 m/s^2, far beyond 3 m/s^2
    low = tipping(_box(0.25), _straight(3.0, 3.0))
    assert low.limit[0][0] == pytest.approx(G * 0.3 / 0.25, rel=1e-12)
    assert tip_findings(_box(0.25), _straight(3.0, 3.0), low) == []


def test_turning_in_place_on_one_caster_tips_sideways_by_hand() -> None:
    # one caster on the centre line (robot.caster_track = 0): the support is a triangle.
    # Turning about the driven axle's midpoint, the CG 0.3 m ahead of it (x_c = l_r); the
    # first step's mean yaw rate 0.5 rad/s, its yaw acceleration 2 rad/s^2 (0 to 1 rad/s in
    # 0.5 s): a_x = -0.5^2 x 0.3 = -0.075 m/s^2, a_y = 2 x 0.3 = 0.6 m/s^2. The ground's
    # resultant lies h 0.075 / g = 0.02294 m ahead of the CG, where the triangle's half
    # width is 0.25 - 0.25 (0.02294 + 0.3) / 0.6 = 0.11544 m: it tips at g w / h = 0.3774
    spec = _box(caster_track=0.0)
    path = _turn_in_place(1.0, ramp=0.5)
    tip = tipping(spec, path)
    ahead = 3.0 * 0.075 / G
    width = 0.25 - 0.25 * (ahead + 0.3) / 0.6
    assert tip.asked[2][0] == pytest.approx(0.6, rel=1e-12)
    assert tip.limit[2][0] == pytest.approx(G * width / 3.0, rel=1e-12)
    assert tip.limit[2][0] == pytest.approx(0.3774, rel=1e-3)
    found = [f for f in tip_findings(spec, path, tip) if f.facts["direction"] == "sideways"]
    assert len(found) == 2  # spinning up and slowing down (pushed the other way)
    # the same turn on two casters as wide as the wheels: g 0.25 / 3 = 0.817 m/s^2, upright
    wide = tipping(_box(), path)
    assert wide.limit[2][0] == pytest.approx(G * 0.25 / 3.0, rel=1e-12)
    assert not any(f.facts["direction"] == "sideways" for f in tip_findings(_box(), path, wide))


def _winding() -> RobotPath:
    """Accelerating into an arc, braking out of it, on a grade: every limit is asked."""
    t = np.array([0.0, 1.0, 2.0, 3.0, 4.0])
    speed = np.array([0.0, 1.0, 1.5, 1.0, 0.0])
    yaw = np.array([0.0, 0.8, -0.5, 0.6, 0.0])
    grade = np.array([0.0, 0.05, -0.08, 0.1, 0.0])
    return RobotPath(t, speed, yaw, grade, "winding")


@settings(max_examples=40, deadline=None)
@given(
    h=st.floats(min_value=0.1, max_value=3.0),
    rise=st.floats(min_value=0.0, max_value=2.0),
    track=st.floats(min_value=0.2, max_value=1.5),
    wider=st.floats(min_value=0.0, max_value=1.0),
    casters=st.sampled_from([None, 0.0, 0.3]),
)
def test_a_higher_cg_never_raises_a_limit_a_wider_track_never_lowers_one(
    h: float, rise: float, track: float, wider: float, casters: float | None
) -> None:
    path = _winding()

    def limits(h: float, track: float) -> tuple[np.ndarray, ...]:
        spec = _spec(
            vehicle={"wheelbase": 0.6, "cg_to_front_axle": 0.25, "cg_height": h, "track": track},
            robot={"caster_track": casters},
        )
        return tipping(spec, path).limit

    here = limits(h, track)
    for low, high in zip(limits(h + rise, track), here, strict=True):
        assert np.all(low <= high + 1e-9 * (1 + np.abs(high)))
    # the sideways limit with the wheels wider apart (and the casters, where they follow)
    assert np.all(limits(h, track + wider)[2] >= here[2] - 1e-9 * (1 + here[2]))
