"""Pure tests of the PX4 commander model: modes, ACK rules, timers, failsafes."""

import math

import pytest

from fm_planner_sim.dynamics import Quadrotor
from fm_planner_sim.px4_model import (ARMING_DENIED_HEALTH, FORCE_MAGIC, LAND, LOITER, OFFBOARD,
                                      POSCTL, RTL, TAKEOFF, FlightMode, LandedState, Px4Model,
                                      Px4Params, Result)

DT = 1.0 / 250.0


class Harness:
    """The model in closed loop with the dynamics, optionally streaming a setpoint."""

    def __init__(self, **params):
        self.m = Px4Model(Px4Params(**params))
        self.q = Quadrotor()
        self.t = 0.0
        self.target = None          # NED position streamed at 20 Hz when set
        self._next_sp = 0.0
        self.m.update(0.0, self.q.state)

    def run(self, seconds, until=None):
        end = self.t + seconds
        while self.t < end - 1e-9:
            self.t += DT
            if self.target is not None and self.t >= self._next_sp:
                self._next_sp = self.t + 0.05
                assert self.sp(*self.target)
            self.m.update(self.t, self.q.state)
            self.q.step(DT, self.m.control())
            if until is not None and until(self):
                return self.t
        return None

    def sp(self, x, y, z, mask=2552, frame=1, yaw=0.0):
        return self.m.handle_setpoint(frame, mask, (x, y, z), (0, 0, 0), (0, 0, 0), yaw, 0.0,
                                      self.t)

    def cmd(self, command, *params):
        # MAVLink always carries seven params; clients send 0 for unused ones.
        return self.m.handle_command(command, (list(params) + [0.0] * 7)[:7], self.t)

    def texts(self):
        return [t for _, t in self.m.pop_statustexts()]

    def takeoff_offboard(self, z=-1.0):
        """The good executor order: stream, OFFBOARD, arm, climb."""
        self.run(2.0)
        self.target = (0.0, 0.0, z)
        self.run(1.0)
        assert self.cmd(176, 1, 6).result == Result.ACCEPTED
        assert self.cmd(400, 1).result == Result.ACCEPTED
        assert self.run(8.0, until=lambda h: abs(h.q.state.pos[2] - z) < 0.05) is not None


def test_custom_mode_encoding_and_boot():
    assert LOITER.custom_mode == 50593792 == 0x03040000
    assert OFFBOARD.custom_mode == 393216
    assert LAND.custom_mode == 100925440
    assert RTL.custom_mode == 84148224
    assert FlightMode.from_custom_mode(84148224) == RTL
    assert RTL.name == 'AUTO.RTL' and OFFBOARD.name == 'OFFBOARD'
    m = Px4Model()
    assert m.mode == LOITER and m.base_mode == 29 and not m.armed     # as PX4: 1|4|8|16
    assert m.landed_state == LandedState.ON_GROUND


def test_position_estimate_needs_init_time_and_gates_arming():
    h = Harness(estimator_init_time=1.5)
    h.run(1.0)
    assert not h.m.position_valid
    assert h.cmd(400, 1).result == Result.TEMPORARILY_REJECTED
    assert ARMING_DENIED_HEALTH in h.texts()
    h.run(0.6)
    assert h.m.position_valid


def test_offboard_without_a_stream_is_accepted_but_arming_is_refused():
    """PX4 main (measured on SITL): OFFBOARD with no setpoint stream is accepted, twice
    acked; ARM then is TEMPORARILY_REJECTED for the missing offboard signal."""
    h = Harness()
    h.run(2.0)
    r = h.cmd(176, 1, 6)
    assert r.result == Result.ACCEPTED and r.acks == 2 and h.m.mode == OFFBOARD
    assert h.cmd(400, 1).result == Result.TEMPORARILY_REJECTED and not h.m.armed
    assert ARMING_DENIED_HEALTH in h.texts()
    h.sp(0, 0, -1)
    assert h.cmd(400, 1).result == Result.ACCEPTED


def test_offboard_needs_a_stream_in_older_px4():
    h = Harness(offboard_needs_signal=True)
    h.run(2.0)
    r = h.cmd(176, 1, 6)
    assert r.result == Result.TEMPORARILY_REJECTED and h.m.mode == LOITER
    h.sp(0, 0, -1)
    r = h.cmd(176, 1, 6)
    assert r.result == Result.ACCEPTED and r.acks == 2 and h.m.mode == OFFBOARD


def test_setpoint_validation():
    h = Harness()
    assert h.sp(0, 0, -1, mask=2552)
    assert h.sp(0, 0, -1, mask=3576)
    assert h.sp(0, 0, -1, frame=8)
    assert not h.sp(0, 0, -1, frame=7)                     # unsupported frame
    assert not h.sp(0, 0, -1, mask=2552 | 512)             # force bit
    assert not h.sp(0, 0, -1, mask=0xFFF)                  # nothing to control
    assert not h.sp(0, 0, -1, mask=2552 | 1)               # x uncontrolled
    assert not h.sp(float('nan'), 0, -1)                   # NaN in a used field
    # NaN in an unused field is fine: x by velocity, position x ignored.
    assert h.sp(float('nan'), 0, -1, mask=(3576 | 1) & ~8)
    assert h.m.setpoint.pos[0] is None and h.m.setpoint.vel[0] == 0.0
    assert h.m.setpoints_accepted == 4 and h.m.setpoints_ignored == 5


def test_body_frame_setpoint_is_relative_to_vehicle():
    h = Harness()
    h.q = Quadrotor(pos=(1.0, 2.0, -1.0), yaw=math.pi / 2)  # facing east
    h.m.update(0.0, h.q.state)
    assert h.sp(1.0, 0.0, 0.0, frame=8)
    x, y, z = h.m.setpoint.pos
    assert (x, y, z) == pytest.approx((1.0, 3.0, -1.0))


def test_arm_in_offboard_without_stream_rejected_and_arm_delay():
    h = Harness(arm_delay=0.5)
    h.run(2.0)
    h.sp(0, 0, -1)
    assert h.cmd(176, 1, 6).result == Result.ACCEPTED
    h.run(1.5)                                            # stream stopped
    assert h.cmd(400, 1).result == Result.TEMPORARILY_REJECTED
    assert ARMING_DENIED_HEALTH in h.texts()
    h.target = (0.0, 0.0, -1.0)
    h.run(0.2)
    t0 = h.t
    assert h.cmd(400, 1).result == Result.ACCEPTED
    assert not h.m.armed
    t = h.run(2.0, until=lambda h: h.m.armed)
    assert t - t0 == pytest.approx(0.5, abs=0.01)
    assert h.m.base_mode == 157 and h.m.base_mode & 128


def test_takeoff_detected_about_two_seconds_after_arming():
    h = Harness()
    h.run(2.0)
    h.target = (0.0, 0.0, -1.0)
    h.run(1.0)
    h.cmd(176, 1, 6)
    t0 = h.t
    h.cmd(400, 1)
    t = h.run(5.0, until=lambda h: h.m.landed_state == LandedState.IN_AIR)
    assert 1.5 <= t - t0 <= 2.5
    assert 'Takeoff detected' in h.texts()


def test_offboard_loss_failsafe_timing_and_actions():
    for action, mode in (('land', LAND), ('rtl', RTL), ('hold', LOITER)):
        h = Harness(failsafe_action=action, com_of_loss_t=1.0, failsafe_delay=0.2)
        h.takeoff_offboard()
        h.target = None
        t_last = h.m.setpoint.time
        t = h.run(3.0, until=lambda h: h.m.failsafe)
        assert t - t_last == pytest.approx(1.2, abs=0.01)
        assert h.m.mode == mode and h.m.user_mode == OFFBOARD
        assert 'Failsafe activated' in h.texts()


def test_offboard_loss_defaults_are_px4_sitl_rtl_then_back_to_offboard():
    """As PX4 SITL without RC: offboard loss -> AUTO.RTL at once (no hold first), and
    OFFBOARD again by itself when the setpoints resume."""
    h = Harness()
    h.takeoff_offboard()
    h.target = None
    modes = set()
    h.run(3.0, until=lambda h: modes.add(h.m.mode) or h.m.failsafe)
    assert h.m.mode == RTL and LOITER not in modes
    h.target = (0.0, 0.0, -1.0)
    assert h.run(2.0, until=lambda h: h.m.mode == OFFBOARD) is not None


def test_failsafe_resume_offboard_option():
    h = Harness(failsafe_action='rtl', failsafe_resume_offboard=True)
    h.takeoff_offboard()
    h.target = None
    h.run(3.0, until=lambda h: h.m.failsafe)
    assert h.m.mode == RTL
    h.target = (0.0, 0.0, -1.0)
    t0 = h.t
    t = h.run(2.0, until=lambda h: h.m.mode == OFFBOARD)
    assert t is not None and t - t0 == pytest.approx(0.25, abs=0.06)
    # Without the option the vehicle stays in the failsafe mode.
    h = Harness(failsafe_action='rtl', failsafe_resume_offboard=False)
    h.takeoff_offboard()
    h.target = None
    h.run(3.0, until=lambda h: h.m.failsafe)
    h.target = (0.0, 0.0, -1.0)
    h.run(1.0)
    assert h.m.mode == RTL


def test_land_landed_auto_disarm_and_return_to_user_mode():
    h = Harness(disarm_land=2.0)
    h.takeoff_offboard()
    assert h.cmd(21).result == Result.ACCEPTED and h.m.mode == LAND
    assert h.m.landed_state == LandedState.LANDING
    t_landed = h.run(10.0, until=lambda h: h.m.landed)
    assert t_landed is not None
    t_disarm = h.run(5.0, until=lambda h: not h.m.armed)
    assert t_disarm - t_landed == pytest.approx(2.0, abs=0.01)
    assert h.m.mode == OFFBOARD                  # the last user-selected mode
    texts = h.texts()
    assert 'Landing detected' in texts and 'Disarmed by landing' in texts


def test_rtl_climbs_returns_and_lands():
    h = Harness(failsafe_action='rtl', rtl_return_alt=1.5)
    h.takeoff_offboard(z=-1.0)                          # home = (0, 0), where it armed
    h.target = (4.0, -3.0, -1.0)
    assert h.run(10.0, until=lambda h: math.dist(h.q.state.pos, (4, -3, -1)) < 0.05)
    h.target = None
    h.run(3.0, until=lambda h: h.m.mode == RTL)
    climbed = []
    h.run(30.0, until=lambda h: climbed.append(h.q.state.pos[2]) or not h.m.armed)
    assert min(climbed) == pytest.approx(-1.5, abs=0.1)   # climbed to the return altitude
    assert not h.m.armed and h.q.state.on_ground
    assert math.hypot(*h.q.state.pos[:2]) < 0.1        # landed at home


def test_land_descends_at_land_speed():
    h = Harness(land_speed=0.7)
    h.takeoff_offboard(z=-2.5)
    h.cmd(21)
    h.run(2.0)
    assert h.q.state.vel[2] == pytest.approx(0.7, abs=0.02)


def test_preflight_auto_disarm():
    h = Harness(disarm_preflight=10.0)
    h.run(2.0)
    assert h.cmd(400, 1).result == Result.ACCEPTED    # in AUTO.LOITER on the ground
    h.run(1.0)
    t0 = h.m.armed_since
    t = h.run(15.0, until=lambda h: not h.m.armed)
    assert t - t0 == pytest.approx(10.0, abs=0.01)
    assert 'Disarmed by auto preflight disarming' in h.texts()
    assert h.m.mode == LOITER


def test_disarm_in_air_needs_force():
    h = Harness()
    h.takeoff_offboard()
    assert h.cmd(400, 0).result == Result.TEMPORARILY_REJECTED
    assert 'Disarming denied: not landed' in h.texts()
    assert h.m.armed
    assert h.cmd(400, 0, FORCE_MAGIC).result == Result.ACCEPTED
    assert not h.m.armed
    h.run(2.0)
    assert h.q.state.on_ground                         # it fell


def test_other_commands():
    h = Harness()
    h.run(2.0)
    assert h.cmd(31337).result == Result.UNSUPPORTED
    assert h.cmd(400, 7).result == Result.DENIED
    assert h.cmd(176, 1, 3).result == Result.TEMPORARILY_REJECTED   # POSCTL needs RC
    assert h.cmd(176, 1, 4, 4).result == Result.TEMPORARILY_REJECTED  # no mission
    assert h.cmd(176, 1, 42).result == Result.TEMPORARILY_REJECTED  # no such mode
    assert h.cmd(176, 0, 6).result == Result.TEMPORARILY_REJECTED   # no custom-mode flag
    assert h.cmd(176, float('nan'), 4, 3).result == Result.DENIED
    assert h.m.mode == LOITER
    h2 = Harness(rc_available=True)
    h2.run(2.0)
    assert h2.cmd(176, 1, 3).result == Result.ACCEPTED and h2.m.mode == POSCTL


def test_nav_takeoff_then_hold():
    h = Harness(takeoff_alt=1.5)
    h.run(2.0)
    assert h.cmd(22).result == Result.ACCEPTED and h.m.mode == TAKEOFF
    assert h.cmd(400, 1).result == Result.ACCEPTED
    t = h.run(10.0, until=lambda h: h.m.mode == LOITER)
    assert t is not None
    h.run(2.0)
    assert h.q.state.pos[2] == pytest.approx(-1.5, abs=0.12)


def test_vision_position_source():
    h = Harness(position_source='vision', estimator_init_time=1.0)
    h.run(2.0)
    assert not h.m.position_valid
    assert h.cmd(400, 1).result == Result.TEMPORARILY_REJECTED
    for _ in range(30):
        h.run(1 / 30)
        h.m.handle_vision(h.t)
    assert h.m.position_valid
    assert h.m.vision_rate(window=1.0) == pytest.approx(30, rel=0.1)
    assert h.cmd(400, 1).result == Result.ACCEPTED
    h.run(1.0)
    assert not h.m.position_valid                     # vision stopped


def test_fault_injection():
    h = Harness(deny_offboard=True, deny_arming=True)
    h.run(2.0)
    h.sp(0, 0, -1)
    assert h.cmd(176, 1, 6).result == Result.TEMPORARILY_REJECTED
    assert h.cmd(400, 1).result == Result.TEMPORARILY_REJECTED
    assert h.m.mode == LOITER and not h.m.armed


def test_params_validation():
    with pytest.raises(ValueError):
        Px4Params(failsafe_action='explode')
    with pytest.raises(ValueError):
        Px4Params(com_of_loss_t=float('nan'))
    with pytest.raises(ValueError):
        Px4Params.from_dict({'com_of_loss': 1.0})
    assert Px4Params.from_dict({'failsafe_resume_offboard': True,
                                'com_of_loss_t': '0.5'}).com_of_loss_t == 0.5
