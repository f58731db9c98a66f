"""Pure helpers: path validation, speed limits, mocap downsampling, map <-> local NED."""

import math

import numpy as np
import pytest

from fm_planner_core.frames import quat_from_yaw
from fm_planner_exec import px4
from fm_planner_exec.local_frame import LocalFrame
from fm_planner_exec.mavlink_link import LinkSnapshot
from fm_planner_exec.mocap import BadPose, Downsampler, pose_to_vision
from fm_planner_exec.offboard import Setpoint
from fm_planner_exec.safety import (Geofence, PathRejected, RejectReason, limit_speed,
                                    limit_step, validate_path)

FENCE = Geofence((-3.0, 3.0), (-8.0, 8.0), (0.0, 3.0))


def test_valid_path_passes_and_drops_duplicates():
    out = validate_path([(0, 0, 1), (0, 0, 1), (1, 2, 1)], FENCE)
    assert out == [(0.0, 0.0, 1.0), (1.0, 2.0, 1.0)]


@pytest.mark.parametrize('points,reason,index', [
    ([], RejectReason.EMPTY, -1),
    ([(0, 0, 1), (0, math.nan, 1)], RejectReason.NON_FINITE, 1),
    ([(math.inf, 0, 1)], RejectReason.NON_FINITE, 0),
    ([(0, 0, 1), (0, 0, 1), (3.5, 0, 1)], RejectReason.OUT_OF_GEOFENCE, 2),
    ([(0, 0, -0.5)], RejectReason.OUT_OF_GEOFENCE, 0),
    ([(0, 0)], RejectReason.NON_FINITE, 0),
])
def test_bad_paths_are_rejected_with_reason(points, reason, index):
    with pytest.raises(PathRejected) as e:
        validate_path(points, FENCE)
    assert e.value.reason == reason and e.value.index == index
    assert reason.name in str(e.value)


def test_wrong_frame_is_rejected():
    with pytest.raises(PathRejected) as e:
        validate_path([(0, 0, 1)], FENCE, frame_id='odom')
    assert e.value.reason == RejectReason.WRONG_FRAME and "'odom'" in str(e.value)
    assert validate_path([(0, 0, 1)], FENCE, frame_id='/map')


def test_geofence_validation_and_clamp():
    with pytest.raises(ValueError):
        Geofence((1.0, -1.0))
    with pytest.raises(ValueError):
        Geofence((0.0, math.nan))
    assert FENCE.clamp((5.0, -9.0, 4.0)) == (3.0, -8.0, 3.0)


def test_speed_and_step_limits():
    assert np.linalg.norm(limit_speed((3.0, 4.0, 0.0), 2.0)) == pytest.approx(2.0)
    assert limit_speed((0.3, 0.4, 0.0), 2.0) == pytest.approx((0.3, 0.4, 0.0))
    assert limit_speed((math.nan, 0, 0), 2.0) == (0.0, 0.0, 0.0)
    assert math.dist(limit_step((0, 0, 0), (10, 0, 0), 1.5), (0, 0, 0)) == pytest.approx(1.5)


def test_downsampler_120_to_30_and_50_hz_without_drift():
    for target in (30.0, 50.0):
        d = Downsampler(target)
        ts = np.arange(0.0, 10.0, 1.0 / 120.0)
        out = [t for t in ts if d.accept(float(t))]
        assert abs(len(out) - 10.0 * target) <= 2
        gaps = np.diff(out)
        assert gaps.min() >= 1.0 / 120.0 - 1e-9
        assert gaps.max() <= 1.0 / target + 1.0 / 120.0 + 1e-9


def test_downsampler_rejects_stale_repeated_and_restarts_after_gap():
    d = Downsampler(50.0)
    assert d.accept(1.0)
    assert not d.accept(1.0) and not d.accept(0.5) and not d.accept(math.nan)
    assert not d.accept(1.01)
    assert d.accept(1.02)
    assert d.accept(5.0)          # after a gap, forward at once, schedule from here
    assert not d.accept(5.005)
    with pytest.raises(ValueError):
        Downsampler(0.0)


def test_pose_to_vision_converts_enu_to_ned_with_origin():
    v = pose_to_vision((1.0, 2.0, 3.0), quat_from_yaw(0.0), origin_enu=(0.5, 0.0, 0.0))
    assert v.position_ned == pytest.approx((2.0, 0.5, -3.0))
    # Facing east in ENU (yaw 0) is heading +90 deg in NED.
    assert v.rpy_ned == pytest.approx((0.0, 0.0, math.pi / 2))
    v = pose_to_vision((0, 0, 0), quat_from_yaw(math.pi / 2))     # facing north
    assert v.rpy_ned[2] == pytest.approx(0.0, abs=1e-9)
    with pytest.raises(BadPose):
        pose_to_vision((0, math.nan, 0), (1, 0, 0, 0))
    with pytest.raises(BadPose):
        pose_to_vision((0, 0, 0), (0, 0, 0, 0))


def test_local_frame_round_trip_and_setpoint():
    f = LocalFrame((1.0, -2.0, 0.0))
    p = (0.3, 4.0, 1.5)
    assert f.to_map(f.to_local(p)) == pytest.approx(p)
    assert f.to_local((1.0, -2.0, 1.0)) == pytest.approx((0.0, 0.0, -1.0))
    pos, yaw, vel = f.setpoint_to_local(Setpoint((1.0, 0.0, 1.0), 0.0, (0.0, 1.0, 0.5)))
    assert pos == pytest.approx((2.0, 0.0, -1.0))
    assert yaw == pytest.approx(math.pi / 2)
    assert vel == pytest.approx((1.0, 0.0, -0.5))
    with pytest.raises(ValueError):
        LocalFrame((0.0, math.nan, 0.0))


def test_local_frame_ground_offset_makes_z_relative_to_the_ground_at_arming():
    f = LocalFrame((0.0, 6.0, 0.0))
    f.ground_offset = -0.4          # PX4's estimate read the ground 0.4 m low at arming
    on_ground = f.to_map((0.0, 0.0, 0.4))           # NED z +0.4: 0.4 m "below" the origin
    assert on_ground == pytest.approx((0.0, 6.0, 0.0))
    pos, _, _ = f.setpoint_to_local(Setpoint((0.0, 6.0, 0.5), 0.0))
    assert pos == pytest.approx((0.0, 0.0, -0.1))   # 0.5 m above that ground
    assert f.to_map(f.to_local((1.0, 2.0, 0.5))) == pytest.approx((1.0, 2.0, 0.5))


def test_local_frame_vehicle_snapshot():
    f = LocalFrame((0.0, 0.0, 0.0))
    s = LinkSnapshot(heartbeat_time=1.0, custom_mode=px4.custom_mode(px4.MAIN_OFFBOARD),
                     armed=True, position_ned=(6.0, 0.5, -1.0), position_time=1.0,
                     attitude=(0.0, 0.0, math.pi))   # heading south
    v = f.vehicle(s)
    assert v.position == pytest.approx((0.5, 6.0, 1.0))
    assert v.yaw == pytest.approx(-math.pi / 2)
    q = f.attitude_enu(s.attitude)
    assert q == pytest.approx(quat_from_yaw(-math.pi / 2), abs=1e-9) or \
        q == pytest.approx(tuple(-x for x in quat_from_yaw(-math.pi / 2)), abs=1e-9)


def test_px4_mode_names():
    assert px4.mode_name(393216) == 'OFFBOARD'
    assert px4.mode_name(50593792) == 'AUTO.LOITER'
    assert px4.mode_name(100925440) == 'AUTO.LAND'
    assert px4.mode_name(84148224) == 'AUTO.RTL'
    assert px4.is_auto_land(100925440) and not px4.is_offboard(100925440)
    assert px4.result_name(1) == 'TEMPORARILY_REJECTED'


def test_norm3_is_numpys_norm_to_the_bit():
    """The plain-float length the executor uses every tick equals np.linalg.norm."""
    from fm_planner_exec.safety import norm3
    rng = np.random.default_rng(3)
    v = rng.normal(size=(5000, 3)) * rng.choice([1e-3, 1.0, 1e3], size=(5000, 1))
    assert all(norm3(tuple(r)) == float(np.linalg.norm(r)) for r in v)
    assert norm3((3.0, 4.0, 12.0)) == 13.0
