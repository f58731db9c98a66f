"""Pure tests of the point-mass quadrotor and its PX4-like cascaded controller."""

import math

import pytest

from fm_planner_sim.dynamics import GRAVITY, ControlCommand, DynamicsParams, Quadrotor

DT = 1.0 / 250.0


def fly(q, cmd, seconds, record=None):
    for _ in range(int(round(seconds / DT))):
        s = q.step(DT, cmd)
        if record is not None:
            record.append(s)
    return q.state


def test_hover_climb_and_settle_on_setpoint():
    q = Quadrotor(pos=(0.0, 0.0, 0.0))
    s = fly(q, ControlCommand(pos=(0.0, 0.0, -1.0)), 6.0)
    assert s.pos[2] == pytest.approx(-1.0, abs=0.01)
    assert not s.on_ground
    assert s.thrust == pytest.approx(1.0, abs=0.01)   # hover needs thrust = weight
    s = fly(q, ControlCommand(pos=(4.0, -3.0, -1.5)), 10.0)
    assert math.dist(s.pos, (4.0, -3.0, -1.5)) < 0.02
    assert math.hypot(*s.vel) < 0.02


def test_limits_respected():
    p = DynamicsParams()
    q = Quadrotor(p, pos=(0.0, 0.0, -1.0))
    rec = []
    fly(q, ControlCommand(pos=(30.0, 20.0, -1.0)), 8.0, rec)   # far: saturates xy speed
    vxy = max(math.hypot(s.vel[0], s.vel[1]) for s in rec)
    axy = max(math.hypot(s.acc[0], s.acc[1]) for s in rec)
    assert p.xy_vel_max * 0.97 < vxy <= p.xy_vel_max * 1.02
    assert axy <= p.acc_hor_max + 1e-6
    jerk = max(math.dist(a.acc, b.acc) for a, b in zip(rec, rec[1:])) / DT
    assert jerk <= p.jerk_max * 1.001
    rec.clear()
    fly(q, ControlCommand(pos=(30.0, 20.0, -20.0)), 12.0, rec)   # far up
    assert min(s.vel[2] for s in rec) >= -p.z_vel_max_up * 1.02
    assert min(s.vel[2] for s in rec) < -p.z_vel_max_up * 0.97
    rec.clear()
    fly(q, ControlCommand(pos=(30.0, 20.0, -2.0)), 15.0, rec)    # far down
    assert max(s.vel[2] for s in rec) <= p.z_vel_max_dn * 1.02
    assert max(s.vel[2] for s in rec) > p.z_vel_max_dn * 0.97
    # A commanded override (land speed) is a tighter descent limit.
    q = Quadrotor(p, pos=(0.0, 0.0, -3.0))
    rec.clear()
    fly(q, ControlCommand(pos=(0.0, 0.0, None), vel=(None, None, 5.0), z_vel_max_dn=0.7),
        2.0, rec)
    assert max(s.vel[2] for s in rec) <= 0.7 * 1.02


def test_ground_contact_and_gravity():
    q = Quadrotor(pos=(1.0, 2.0, -2.0))
    rec = []
    fly(q, None, 0.3, rec)                       # motors off: free fall
    assert rec[-1].vel[2] == pytest.approx(GRAVITY * 0.3, rel=0.02)
    s = fly(q, None, 2.0)
    assert s.pos[2] == 0.0 and s.on_ground       # stopped by the floor, not below it
    assert s.vel == (0.0, 0.0, 0.0)
    assert s.pos[:2] == (1.0, 2.0)
    # Armed at idle with a setpoint below the floor: stays on the ground.
    s = fly(q, ControlCommand(pos=(1.0, 2.0, 0.5)), 2.0)
    assert s.on_ground and s.pos[2] == 0.0
    assert s.thrust < 1.0


def test_velocity_only_axis_and_yaw():
    q = Quadrotor(pos=(0.0, 0.0, -1.0))
    s = fly(q, ControlCommand(pos=(None, None, -1.0), vel=(1.0, 0.0, None), yaw=1.0), 5.0)
    assert s.vel[0] == pytest.approx(1.0, abs=0.01)
    assert s.yaw == pytest.approx(1.0, abs=0.01)
    assert s.pos[2] == pytest.approx(-1.0, abs=0.01)


def test_tilt_sign_follows_acceleration():
    q = Quadrotor(pos=(0.0, 0.0, -1.0), yaw=0.0)
    s = fly(q, ControlCommand(pos=(10.0, 0.0, -1.0)), 0.5)   # accelerate north = forward
    assert s.pitch < -0.05                                   # nose down
    q = Quadrotor(pos=(0.0, 0.0, -1.0), yaw=0.0)
    s = fly(q, ControlCommand(pos=(0.0, 10.0, -1.0)), 0.5)   # east = to the right
    assert s.roll > 0.05


def test_bad_input():
    with pytest.raises(ValueError):
        DynamicsParams(xy_vel_max=float('nan'))
    with pytest.raises(ValueError):
        DynamicsParams(thrust_to_weight=0.9)
    with pytest.raises(ValueError):
        DynamicsParams.from_dict({'no_such_gain': 1.0})
    with pytest.raises(ValueError):
        Quadrotor().step(0.0, None)
