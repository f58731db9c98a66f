"""Safety monitor: pure unit tests and synthetic timelines (simulated time, no ROS).

The timelines fly the real OffboardController + PathFollower + SafetyMonitor against a
PX4-like point mass (``dynpx4.DynPX4``: position P loop with velocity feed-forward,
first-order velocity response, acceleration limit 1.5 m/s^2, above the 0.7 m/s^2 the
executor plans its braking with).
"""

import math
import sys
from pathlib import Path

import numpy as np
import pytest

sys.path.insert(0, str(Path(__file__).parent))

from dynpx4 import DynPX4  # noqa: E402
from fakepx4 import run  # noqa: E402
from fm_planner_core.geometry import Box  # noqa: E402
from fm_planner_exec.follower import FollowerConfig  # noqa: E402
from fm_planner_exec.offboard import OffboardConfig, OffboardController, State  # noqa: E402
from fm_planner_exec.safety import (Geofence, PathRejected, RejectReason,  # noqa: E402
                                    check_path_fresh)
from fm_planner_exec.safety_monitor import MonitorConfig, SafetyMonitor  # noqa: E402

START = (0.0, -7.0, 0.0)
LINE = [(0.0, -7.0, 1.0), (0.0, 8.0, 1.0)]      # straight along +y at 1 m
A = 0.7                                          # planned braking [m/s^2]


def _rig(cruise=1.0, perception='known_map', yaw=math.pi / 2, **ctrl_kw):
    fake = DynPX4(start=START, a_max=1.5, yaw=yaw)
    mon = SafetyMonitor(MonitorConfig(perception=perception, max_accel=A))
    ctrl = OffboardController(OffboardConfig(
        follower=FollowerConfig(cruise_speed=cruise, max_speed=2.0, max_accel=A), **ctrl_kw),
        mon)
    return fake, mon, ctrl


def _fly_to(ctrl, fake, y):
    run(ctrl, fake, fake.t + 60.0,
        stop=lambda o: o.state == State.FOLLOWING and fake.pos[1] >= y)
    assert ctrl.state == State.FOLLOWING and fake.pos[1] >= y


def _clearance(box, p):
    q = np.asarray(p, float)
    return float(np.linalg.norm(np.maximum(np.maximum(box.lo - q, 0.0), q - box.hi)))


# -- the late obstacle ------------------------------------------------------------------

@pytest.mark.parametrize('cruise, gap', [(1.0, 0.3), (1.0, 1.0), (1.0, 2.0), (1.0, 5.0),
                                         (2.0, 2.0), (2.0, 3.0), (2.0, 5.0)])
def test_late_obstacle_ahead_brakes_within_one_period_and_holds_short(cruise, gap):
    """An obstacle appears ``gap`` m beyond the clearance zone's edge on the path ahead.

    Every case is one the vehicle (1.5 m/s^2) can physically stop in; those the planned
    0.7 m/s^2 cannot stop in are the 'maximum braking' ones.
    """
    fake, mon, ctrl = _rig(cruise)
    ctrl.set_path(LINE)
    _fly_to(ctrl, fake, -2.0)
    p0, v0 = fake.pos.copy(), float(np.linalg.norm(fake.pm.v))
    thr = mon.config.threshold                           # 0.6 m
    face = p0[1] + gap + thr
    box = Box((0.0, face + 0.5, 1.0), (1.0, 1.0, 1.0), id='late')
    mon.set_obstacles(fake.t, [box])
    ctrl.safety_check(fake.t)                            # what the node does on the message
    # Stop first: HOLDING before the next setpoint goes out, with the reason.
    assert ctrl.state == State.HOLDING
    assert ctrl.hold_reason.startswith('safety stop:') and "'late'" in ctrl.hold_reason
    outs = run(ctrl, fake, fake.t + 12.0)
    sps = [o.setpoint for _, o in outs]
    assert all(sp is not None for sp in sps)
    assert outs[0][1].state == State.HOLDING and outs[0][1].hold_reason
    s_hit = mon.first_violation(np.array([p0, (0.0, 8.0, 1.0)]), thr)[0]
    wanted = s_hit - mon.config.stop_margin
    reach = mon.stopping_distance(v0)
    hold = ctrl.follower.point_at(ctrl.follower.stop)
    assert _clearance(box, hold) >= thr + mon.config.stop_margin - 0.06   # held short
    track = [p for t, p in fake.track if t >= outs[0][0]]
    closest = min(_clearance(box, p) for p in track)
    final = sps[-1].position
    assert np.linalg.norm(fake.pm.v) < 0.05                    # it did stop
    if wanted >= reach:
        # Physically possible with max_accel: the hold point is the zone edge less the
        # stop margin, reachable from v0 with max_accel, and the vehicle stays out.
        assert final[1] - p0[1] == pytest.approx(wanted, abs=0.05)
        assert final[1] - p0[1] >= v0 * v0 / (2.0 * A)
        # The commanded setpoints never enter the clearance zone, nor does the vehicle.
        assert min(_clearance(box, sp.position) for sp in sps) >= thr - 1e-6
        assert closest >= thr - 0.05, (closest, thr)
    else:
        # Too close for max_accel: maximum braking; the hold point stays short of the
        # obstacle and the vehicle (which can brake harder) never touches its body.
        assert final[1] - p0[1] <= max(wanted, 0.0) + 0.05
        assert closest >= mon.config.body_radius, closest


def test_detection_jitter_within_the_tolerance_does_not_brake():
    fake, mon, ctrl = _rig()
    ctrl.set_path(LINE)
    _fly_to(ctrl, fake, -4.0)
    # The path passes 0.70 m from this box's face; jitter moves it 6 cm closer.
    for dx in (0.0, 0.06, 0.0, 0.06):
        mon.set_obstacles(fake.t, [Box((1.2 - dx, 0.0, 1.0), (1.0, 1.0, 1.0), id='j')])
        ctrl.safety_check(fake.t)
        run(ctrl, fake, fake.t + 0.3)
        assert ctrl.state == State.FOLLOWING, ctrl.detail
    # 15 cm closer: past clearance - replan_tolerance: brake.
    mon.set_obstacles(fake.t, [Box((1.05, 0.0, 1.0), (1.0, 1.0, 1.0), id='j')])
    ctrl.safety_check(fake.t)
    assert ctrl.state == State.HOLDING


def test_hold_resumes_only_with_a_path_that_passes_the_check():
    fake, mon, ctrl = _rig()
    ctrl.set_path(LINE)
    _fly_to(ctrl, fake, -3.0)
    box = Box((0.0, 1.0, 1.0), (1.0, 1.0, 1.0), id='b')
    mon.set_obstacles(fake.t, [box])
    ctrl.safety_check(fake.t)
    run(ctrl, fake, fake.t + 8.0)
    assert ctrl.state == State.HOLDING
    here = tuple(fake.pos)
    # A replacement through the obstacle is refused; the vehicle keeps holding.
    with pytest.raises(PathRejected) as e:
        ctrl.set_path([here, (0.0, 8.0, 1.0)])
    assert e.value.reason == RejectReason.UNSAFE
    run(ctrl, fake, fake.t + 1.0)
    assert ctrl.state == State.HOLDING and ctrl.hold_reason
    # A detour with full clearance resumes the flight, no stop, to the goal.
    detour = [here, (2.0, here[1], 1.0), (2.0, 3.0, 1.0), (0.0, 6.0, 1.0)]
    ctrl.set_path(detour)
    outs = run(ctrl, fake, fake.t + 40.0, stop=lambda o: o.state == State.LANDED)
    assert State.FOLLOWING in [o.state for _, o in outs]
    assert ctrl.state == State.LANDED and not ctrl.gave_up
    assert min(_clearance(box, p) for _, p in fake.track) >= 0.6


def test_escape_path_from_inside_the_zone_is_accepted():
    mon = SafetyMonitor(MonitorConfig(perception='known_map'))
    mon.set_obstacles(0.0, [Box((0.0, 0.0, 1.0), (1.0, 1.0, 1.0), id='o')])
    here = (0.0, 0.95, 1.0)                               # 0.45 m from the face
    thr, why = mon.check_new_path([here, (0.0, 2.5, 1.0), (2.0, 4.0, 1.0)], here)
    assert why == '' and thr == pytest.approx(0.45 - mon.config.tolerance)
    # ... but not one that gets closer still.
    _, why = mon.check_new_path([here, (0.0, 0.8, 1.0), (2.0, 4.0, 1.0)], here)
    assert 'passes' in why


# -- known space ------------------------------------------------------------------------

def _straight_ahead(mon, yaw, boxes=(), t_view=0.0, now=0.0):
    mon.add_pose(t_view, (0.0, -7.0, 1.0), yaw)
    mon.set_obstacles(t_view, list(boxes), t_view)
    return mon.known_distance(now, [(0.0, -7.0, 1.0), (0.0, 8.0, 1.0)])


def test_known_space_is_the_frustum_minus_occlusion_within_the_horizon():
    cfg = MonitorConfig(perception='camera')
    reach = SafetyMonitor(cfg).stopping_distance(cfg.max_speed) + cfg.known_margin
    # Looking along the path: known as far as it matters.
    assert _straight_ahead(SafetyMonitor(cfg), math.pi / 2) == math.inf
    # Looking the other way: only the blind zone around the body.
    d = _straight_ahead(SafetyMonitor(cfg), -math.pi / 2)
    assert d == pytest.approx(cfg.blind_radius, abs=cfg.sample_step + 1e-9)
    # A box 1.5 m ahead, beside the path: it hides the path behind it.
    side = Box((0.0, -5.0, 1.0), (1.0, 0.2, 0.2), id='hider')
    d = _straight_ahead(SafetyMonitor(cfg), math.pi / 2, [side])
    assert 1.8 < d < 2.1, d
    assert d < reach
    # An old view does not count.
    d = _straight_ahead(SafetyMonitor(cfg), math.pi / 2, t_view=0.0,
                        now=cfg.known_free_horizon + 0.1)
    assert d == pytest.approx(cfg.blind_radius, abs=cfg.sample_step + 1e-9)
    # Given obstacles (known_map): everything else is known.
    assert _straight_ahead(SafetyMonitor(MonitorConfig(perception='known_map')),
                           -math.pi / 2) == math.inf


def test_views_are_spread_over_the_horizon_at_any_frame_rate():
    cfg = MonitorConfig(perception='camera', known_free_horizon=5.0, max_views=40)
    mon = SafetyMonitor(cfg)
    for k in range(301):                      # 10 s at 30 fps
        t = k / 30.0
        mon.add_pose(t, (0.0, 0.0, 1.0), 0.0)
        assert mon.set_obstacles(t, [], t)
    times = [v.time for v in mon._views]
    assert times[-1] == pytest.approx(10.0)   # the newest frame always counts
    assert times[-1] - times[0] >= cfg.known_free_horizon - 0.2


def _fly_with_camera(fake, mon, ctrl, until, frames_until=math.inf, period=0.1,
                     rate=20.0):
    """Step the controller; a detector frame (no obstacles) every ``period`` s until
    ``frames_until``; returns [(t, out)]."""
    outs, last = [], -math.inf
    dt = 1.0 / rate
    while fake.t < until:
        if fake.t < frames_until and fake.t - last >= period - 1e-9:
            last = fake.t
            mon.set_obstacles(fake.t, [], fake.t)
            ctrl.safety_check(fake.t)
        o = ctrl.step(fake.t, fake.snapshot())
        fake.handle(o)
        outs.append((fake.t, o))
        for _ in range(5):
            fake.advance(dt / 5)
    return outs


def test_camera_looking_away_bounds_the_speed_until_it_has_seen_the_path():
    fake, mon, ctrl = _rig(perception='camera', yaw=-math.pi / 2)   # facing away
    ctrl.set_path(LINE)
    outs = _fly_with_camera(fake, mon, ctrl, 25.0)
    fol = [(t, o) for t, o in outs if o.state == State.FOLLOWING]
    assert fol
    # While it turns to face the path, the bound keeps it able to stop in seen space.
    first = fol[0][1]
    assert first.speed_bound < 1.0
    # Facing along the path it flies at cruise speed, bound reported.
    assert max(o.speed_bound for _, o in fol) == pytest.approx(2.0)
    assert fake.pos[1] > 0.0


def test_stale_perception_slows_to_a_stop():
    fake, mon, ctrl = _rig(perception='camera')
    ctrl.set_path(LINE)
    outs = _fly_with_camera(fake, mon, ctrl, 40.0, frames_until=12.0)
    t_stale = 12.0 + mon.config.perception_timeout
    before = [p for t, p in fake.track if t <= t_stale + 0.05][-1]
    v_stale = 1.0
    after = [p for t, p in fake.track if t > t_stale]
    assert ctrl.state == State.FOLLOWING                  # the path is still valid
    assert np.linalg.norm(fake.pm.v) < 0.05               # but the vehicle stopped
    travelled = after[-1][1] - before[1]
    assert travelled <= mon.stopping_distance(v_stale) + 0.3, travelled
    assert 'perception stale' in ctrl.decision.reason
    assert outs[-1][1].speed_bound < 0.1


def test_a_standstill_that_never_ends_lands_with_the_reason():
    fake, mon, ctrl = _rig(perception='camera', max_hold_time=10.0)
    ctrl.set_path(LINE)
    _fly_with_camera(fake, mon, ctrl, 60.0, frames_until=12.0)
    assert ctrl.state == State.LANDED and ctrl.gave_up
    assert 'stalled for' in ctrl.hold_reason and 'perception stale' in ctrl.hold_reason


# -- hold and look, give up -------------------------------------------------------------

def test_no_safe_path_holds_looks_around_then_lands_with_the_reason():
    fake, mon, ctrl = _rig(max_hold_time=20.0)
    ctrl.set_path(LINE)
    _fly_to(ctrl, fake, -3.0)
    with pytest.raises(PathRejected):
        ctrl.set_path([])                                # the planner: no safe path
    assert ctrl.state == State.HOLDING
    assert ctrl.hold_reason.startswith('no safe path')
    y_at = fake.pos[1]
    outs = run(ctrl, fake, fake.t + 19.0)
    assert all(o.state == State.HOLDING for _, o in outs)
    assert fake.pos[1] - y_at <= mon.stopping_distance(1.0) + 0.05   # braked on the path
    yaws = [o.setpoint.yaw for _, o in outs]
    span = max(yaws) - min(yaws)
    assert span > 2.0, span                                   # it looked around
    assert all(abs(y - math.pi / 2) <= ctrl.config.look_yaw_range + 1e-6 for y in yaws)
    outs = run(ctrl, fake, fake.t + 30.0, stop=lambda o: o.state == State.LANDED)
    assert ctrl.state == State.LANDED
    last = outs[-1][1]
    assert last.gave_up and 'no safe path for' in last.hold_reason
    assert State.LANDING in [o.state for _, o in outs]


# -- stale paths, the fence -------------------------------------------------------------

def test_stale_or_foreign_paths_are_refused():
    check_path_fresh(100.0, 100.5, 50.0, 5.0)                  # fresh: fine
    for args, reason in (((0.0, 100.0, 50.0, 5.0), RejectReason.STALE),
                         ((40.0, 100.0, 50.0, 500.0), RejectReason.STALE),
                         ((90.0, 100.0, 50.0, 5.0), RejectReason.STALE)):
        with pytest.raises(PathRejected) as e:
            check_path_fresh(*args)
        assert e.value.reason == reason
    with pytest.raises(PathRejected) as e:
        check_path_fresh(100.0, 100.1, 50.0, 5.0, end=(0.0, 7.0, 0.5), goal=(0.0, -7.0, 0.5))
    assert e.value.reason == RejectReason.WRONG_GOAL
    check_path_fresh(100.0, 100.1, 50.0, 5.0, end=(0.0, -7.0, 0.5), goal=(0.0, -7.0, 0.5))


def test_geofence_shrunk_by_the_body_radius():
    f = Geofence((-3.5, 3.5), (-8.5, 8.5), (0.0, 3.0)).shrunk(0.2)
    assert f.x == (-3.3, 3.3) and f.z == (0.2, 2.8)
    assert f.clamp((5.0, 0.0, 0.0)) == (3.3, 0.0, 0.2)
    with pytest.raises(ValueError):
        Geofence((0.0, 0.3), (0.0, 1.0), (0.0, 1.0)).shrunk(0.2)


# -- the way onto a new path ---------------------------------------------------------------

def test_a_path_planned_from_where_the_vehicle_was_is_flown_from_where_it_is():
    """random_30022: a replan took 2.5 s while the vehicle braked 2 m on; joining the new
    path at its nearest point cut the corner of a box (1 mm contact). The way from the
    vehicle onto the path is now part of the path: checked, and flown as checked."""
    fake, mon, ctrl = _rig()
    ctrl.set_path(LINE)
    _fly_to(ctrl, fake, -2.0)
    here = tuple(float(v) for v in fake.pos)
    # A path planned from 2 m back, that dog-legs east around nothing.
    stale = [(0.0, here[1] - 2.0, 1.0), (2.0, here[1] - 2.0, 1.0), (2.0, 8.0, 1.0)]
    ctrl.set_path(stale)
    assert ctrl.path[0] == pytest.approx(here) and ctrl.path[1:] == stale
    # With a box across the way back to the planned start, the path is refused: the
    # vehicle holds for a path from where it is.
    box = Box((0.0, here[1] - 1.0, 1.0), (0.6, 0.4, 1.0), id='behind')
    mon.set_obstacles(fake.t, [box])
    with pytest.raises(PathRejected) as err:
        ctrl.set_path(stale)
    assert err.value.reason == RejectReason.UNSAFE and "'behind'" in str(err.value)
    # A path that starts where the vehicle is is flown as it is.
    mon.set_obstacles(fake.t, [])
    fresh = [here, (2.0, here[1] + 1.0, 1.0)]
    ctrl.set_path(fresh)
    assert ctrl.path == [tuple(p) for p in fresh]


def test_segment_memo_gives_the_checker_answers_and_follows_new_obstacles():
    """The monitor memoises exact segment distances per obstacle set: the same answers
    as without, kept when the same set arrives again, dropped when the set changes (a
    stale memo would hide a new obstacle on the path)."""
    cfg = MonitorConfig(perception='known_map')
    path = [(0.0, 0.0, 0.5), (0.0, 4.0, 0.5), (3.0, 4.0, 0.5)]
    far = [Box((1.5, 2.0, 0.5), (1.0, 1.0, 1.0))]       # 1 m from the first leg
    mon, fresh = SafetyMonitor(cfg), SafetyMonitor(cfg)
    mon.set_obstacles(0.0, far)
    assert mon.first_violation(path, 0.7) is None
    filled = dict(mon._seg_memo)
    assert filled, 'nothing memoised'
    mon.set_obstacles(0.1, list(far))              # the same set again: memo kept
    assert mon._seg_memo == filled
    blocking = far + [Box((0.0, 2.0, 0.5), (1.0, 1.0, 1.0), id='new')]
    mon.set_obstacles(0.2, blocking)
    fresh.set_obstacles(0.2, blocking)
    hit, want = mon.first_violation(path, 0.7), fresh.first_violation(path, 0.7)
    assert hit is not None and hit[2] == 'new', hit
    assert hit == want


def test_the_vehicles_leg_is_cleared_from_its_measured_segment_and_still_caught():
    """The leg from the vehicle's projection is new on every tick: on a segment that was
    measured clear with room to spare it is cleared without measuring it again (no
    new exact distances), and it is measured, and caught, where the room is not there
    (the answers are those of a monitor that measures everything)."""
    cfg = MonitorConfig(perception='known_map')
    b = (0.0, 6.0, 0.5)
    seg = np.array([(0.0, 0.0, 0.5), b])
    beside = [Box((1.5, 3.0, 0.5), (1.0, 1.0, 1.0), id='beside')]    # 1 m from the leg
    mon = SafetyMonitor(cfg)
    mon.set_obstacles(0.0, beside)
    assert mon.first_violation(seg, 0.7) is None                    # measured once
    calls = []
    exact = mon._checker.segment_distances
    mon._checker.segment_distances = lambda a, b: calls.append(1) or exact(a, b)
    for y in np.linspace(0.05, 5.5, 12):
        assert mon.first_violation(np.array([(0.0, y, 0.5), b]), 0.7) is None
    assert not calls, 'a leg on the measured segment was measured again'
    # Closer than its measured distance allows: measured, and the answer is exact.
    assert mon.first_violation(np.array([(0.0, 1.0, 0.5), b]), 1.05) is not None
    assert calls
    # A leg off the segment gets no credit beyond its offset.
    assert mon.first_violation(np.array([(0.9, 2.0, 0.5), b]), 0.7) is not None
    # And a monitor that measures everything agrees, tick by tick, on a blocked leg.
    blocked = beside + [Box((0.0, 4.0, 0.5), (0.4, 0.4, 1.0), id='on')]
    mon.set_obstacles(0.1, blocked)
    mon.first_violation(seg, 0.6)
    for y in np.linspace(0.05, 5.5, 12):
        leg = np.array([(0.0, y, 0.5), b])
        fresh = SafetyMonitor(cfg)
        fresh.set_obstacles(0.1, blocked)
        assert mon.first_violation(leg, 0.6) == fresh.first_violation(leg, 0.6)


def test_boxes_away_from_the_sight_lines_change_nothing_and_a_box_between_hides():
    """The occlusion test skips boxes outside the sight lines' bounding box: far boxes
    give the same known distance as none, and a box between the camera and the path
    still hides what is behind it."""
    cfg = MonitorConfig(perception='camera')
    ahead = [(0.0, 0.0, 1.0), (0.0, 6.0, 1.0)]
    far = [Box((3.0, 3.0, 1.0), (0.5, 0.5, 2.0)), Box((-3.0, -6.0, 1.0), (0.5, 0.5, 2.0)),
           Box((0.0, 3.0, 2.9), (0.4, 0.4, 0.1))]     # above the sight lines
    between = Box((0.0, 2.5, 1.0), (0.2, 0.2, 0.2), id='between')

    def known(boxes):
        mon = SafetyMonitor(cfg)
        mon.add_pose(0.0, (0.0, -0.1, 1.0), math.pi / 2)
        mon.set_obstacles(0.0, boxes, 0.0)
        return mon.known_distance(0.0, ahead)

    free = known([])
    assert free > 5.0
    assert known(far) == free
    hidden = known(far + [between])
    assert hidden < free and hidden == known([between])
    assert 2.3 < hidden <= 2.6, hidden        # the samples in and behind it are not known
