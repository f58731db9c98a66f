"""Offboard state machine against an in-process PX4 stand-in (simulated time)."""

import math
import sys
from pathlib import Path

import pytest

sys.path.insert(0, str(Path(__file__).parent))

from fakepx4 import LAND, OFFBOARD, POSCTL, RTL, FakePX4, run  # noqa: E402
from fm_planner_exec import px4  # noqa: E402
from fm_planner_exec.offboard import (OffboardConfig, OffboardController, State,  # noqa: E402
                                      VehicleSnapshot)
from fm_planner_exec.safety import PathRejected, RejectReason  # noqa: E402

PATH = [(0.0, 0.0, 1.0), (0.0, 3.0, 1.0), (2.0, 3.0, 1.0)]


def _states(outs):
    seq = []
    for _, o in outs:
        if not seq or seq[-1] != o.state:
            seq.append(o.state)
    return seq


def _ctrl(**kw):
    return OffboardController(OffboardConfig(**kw))


def test_full_mission_order_and_landing():
    fake = FakePX4()
    ctrl = _ctrl()
    outs = run(ctrl, fake, 3.0)
    assert ctrl.state == State.IDLE                   # connected, no path: nothing streamed
    assert all(o.setpoint is None and not o.commands for _, o in outs)
    ctrl.set_path(PATH)
    outs = run(ctrl, fake, 60.0, stop=lambda o: o.state == State.LANDED)
    assert _states(outs) == [State.PRE_STREAM, State.ARMING, State.TAKEOFF,
                             State.FOLLOWING, State.LANDING, State.LANDED]
    # Streamed >= 1 s before the mode switch, mode before arm, land last.
    t_mode = next(t for t, o in outs if any(c.command == px4.CMD_DO_SET_MODE for c in o.commands))
    t_stream = next(t for t, o in outs if o.setpoint is not None)
    assert t_mode - t_stream >= 1.0 - 1e-9
    assert fake.commands == [px4.CMD_DO_SET_MODE, px4.CMD_COMPONENT_ARM_DISARM, px4.CMD_NAV_LAND]
    # Never a gap in the stream while in OFFBOARD before AUTO.LAND was confirmed.
    streaming = [(t, o) for t, o in outs if State.PRE_STREAM <= o.state <= State.FOLLOWING]
    assert all(o.setpoint is not None for _, o in streaming)
    assert math.dist(fake.pos[:2], PATH[-1][:2]) < 0.35
    assert not fake.armed


def test_takeoff_altitude_defaults_to_first_path_z_and_hold_at_goal():
    fake = FakePX4()
    ctrl = _ctrl(land_at_goal=False)
    ctrl.set_path([(0.0, 0.0, 1.7), (0.0, 2.0, 1.7)])
    outs = run(ctrl, fake, 40.0, stop=lambda o: o.state == State.HOLDING)
    assert ctrl.state == State.HOLDING
    takeoff = [o for _, o in outs if o.state == State.TAKEOFF]
    # The height setpoint rises at climb_speed (never a step) up to the path's first z.
    zs = [o.setpoint.position[2] for o in takeoff]
    assert zs[-1] == pytest.approx(1.7)
    assert all(b >= a - 1e-9 for a, b in zip(zs, zs[1:])), zs
    assert max(b - a for a, b in zip(zs, zs[1:])) <= ctrl.config.climb_speed * 0.2, zs
    outs = run(ctrl, fake, fake.t + 3.0)
    assert all(o.setpoint is not None and not o.commands for _, o in outs)
    assert outs[-1][1].setpoint.position == pytest.approx((0.0, 2.0, 1.7))


def test_offboard_refused_ends_in_error_with_vehicle_reason():
    fake = FakePX4(refuse_offboard=True)
    ctrl = _ctrl(max_attempts=3, ready_timeout=1.5)
    ctrl.set_path(PATH)
    run(ctrl, fake, 20.0, stop=lambda o: o.state == State.ERROR)
    assert ctrl.state == State.ERROR
    assert 'TEMPORARILY_REJECTED' in ctrl.detail
    assert 'Offboard is currently not available' in ctrl.detail
    assert fake.commands.count(px4.CMD_DO_SET_MODE) == 3
    assert px4.CMD_COMPONENT_ARM_DISARM not in fake.commands
    later = run(ctrl, fake, fake.t + 2.0)
    assert all(o.setpoint is None and not o.commands for _, o in later)


def test_arming_refused_reports_statustext():
    fake = FakePX4(refuse_arm=True)
    ctrl = _ctrl(max_attempts=2, ready_timeout=0.5)
    ctrl.set_path(PATH)
    run(ctrl, fake, 20.0, stop=lambda o: o.state == State.ERROR)
    assert ctrl.state == State.ERROR
    assert 'ARM refused' in ctrl.detail and 'Arming denied' in ctrl.detail
    assert fake.commands.count(px4.CMD_COMPONENT_ARM_DISARM) == 2


def test_missing_ack_is_retried_then_error():
    fake = FakePX4(silent={px4.CMD_DO_SET_MODE})
    ctrl = _ctrl(max_attempts=3, ack_timeout=0.5)
    ctrl.set_path(PATH)
    run(ctrl, fake, 20.0, stop=lambda o: o.state == State.ERROR)
    assert ctrl.state == State.ERROR
    assert 'no ACK for DO_SET_MODE OFFBOARD after 3 attempts' in ctrl.detail


def test_arm_accepted_but_bit_never_set_is_an_error():
    fake = FakePX4(never_arm_bit=True)
    ctrl = _ctrl(arm_confirm_timeout=2.0)
    ctrl.set_path(PATH)
    run(ctrl, fake, 20.0, stop=lambda o: o.state == State.ERROR)
    assert 'not armed after 2.0 s' in ctrl.detail


def test_unsupported_is_not_retried():
    fake = FakePX4()
    ctrl = _ctrl(land_handover_height=0.0)      # NAV_LAND at once
    ctrl.set_path(PATH)
    run(ctrl, fake, 20.0, stop=lambda o: o.state == State.FOLLOWING)
    fake.silent.add(px4.CMD_NAV_LAND)
    ctrl.request_land()
    # Answer NAV_LAND with UNSUPPORTED ourselves.
    out = ctrl.step(fake.t, fake.snapshot())
    assert out.commands[0].command == px4.CMD_NAV_LAND
    fake.acks[px4.CMD_NAV_LAND] = fakepx4_ack(px4.CMD_NAV_LAND, px4.RESULT_UNSUPPORTED, fake.t)
    fake.handle(out)
    outs = run(ctrl, fake, fake.t + 1.0)
    assert ctrl.state == State.ERROR and 'UNSUPPORTED' in ctrl.detail
    # Still OFFBOARD and armed: keep streaming the hold setpoint, never pause it.
    assert all(o.setpoint is not None for _, o in outs)
    assert fake.mode == OFFBOARD


def fakepx4_ack(cmd, result, t):
    from fm_planner_exec.offboard import Ack
    return Ack(cmd, result, t)


def test_pilot_takeover_stops_commanding():
    fake = FakePX4()
    ctrl = _ctrl()
    ctrl.set_path([(0.0, 0.0, 1.0), (0.0, 8.0, 1.0)])
    run(ctrl, fake, 30.0, stop=lambda o: o.state == State.FOLLOWING)
    n_cmd = len(fake.commands)

    def pilot(f, c):
        f.mode = POSCTL
    outs = run(ctrl, fake, fake.t + 4.0, hooks={fake.t + 0.5: pilot})
    assert ctrl.state == State.ABORTED
    assert 'POSCTL' in ctrl.detail
    first_abort = next(i for i, (_, o) in enumerate(outs) if o.state == State.ABORTED)
    assert all(o.setpoint is None and not o.commands for _, o in outs[first_abort:])
    assert len(fake.commands) == n_cmd and fake.mode == POSCTL
    # A new path while the pilot flies is not taken.
    ctrl.set_path(PATH)
    outs = run(ctrl, fake, fake.t + 3.0)
    assert ctrl.state == State.ABORTED and all(o.setpoint is None for _, o in outs)


def _following_then_rtl(seconds: float):
    """A controller following a path when PX4's failsafe switches to RTL; ``seconds``
    simulated after that."""
    fake = FakePX4()
    ctrl = _ctrl()
    ctrl.set_path([(0.0, 0.0, 1.0), (0.0, 8.0, 1.0)])
    run(ctrl, fake, 30.0, stop=lambda o: o.state == State.FOLLOWING)

    def failsafe(f, c):
        f.mode = RTL
    run(ctrl, fake, fake.t + seconds, hooks={fake.t + 0.2: failsafe})
    return fake, ctrl


def test_failsafe_rtl_is_not_fought():
    fake, ctrl = _following_then_rtl(3.0)
    assert ctrl.state == State.ABORTED and 'AUTO.RTL' in ctrl.detail
    assert fake.mode == RTL


def test_link_loss_and_recovery():
    fake = FakePX4()
    ctrl = _ctrl(link_timeout=1.5)
    ctrl.set_path([(0.0, 0.0, 1.0), (0.0, 6.0, 1.0)])
    run(ctrl, fake, 30.0, stop=lambda o: o.state == State.FOLLOWING)
    t_loss = fake.t

    def cut(f, c):
        f.link_up = False
    outs = run(ctrl, fake, fake.t + 4.0, hooks={t_loss: cut})
    assert ctrl.state == State.LINK_LOST
    assert 'no heartbeat' in ctrl.detail
    lost = [o for _, o in outs if o.state == State.LINK_LOST]
    # While we believe we are in control we keep a hold setpoint going (never pause it).
    assert lost and all(o.setpoint is not None and o.setpoint.velocity is None for o in lost)
    # Link back while still OFFBOARD + armed (fake kept getting nothing, so it went RTL).
    fake.link_up = True
    fake.mode = OFFBOARD
    fake.last_sp_time = fake.t
    run(ctrl, fake, fake.t + 3.0)
    assert ctrl.state == State.FOLLOWING


def test_link_never_up_stays_connecting():
    ctrl = _ctrl()
    out = ctrl.step(10.0, VehicleSnapshot())
    assert out.state == State.CONNECTING and out.setpoint is None


def test_rejected_path_while_following_holds():
    fake = FakePX4()
    ctrl = _ctrl()
    ctrl.set_path([(0.0, 0.0, 1.0), (0.0, 8.0, 1.0)])
    run(ctrl, fake, 30.0, stop=lambda o: o.state == State.FOLLOWING)
    run(ctrl, fake, fake.t + 1.0)
    with pytest.raises(PathRejected) as e:
        ctrl.set_path([(0.0, 0.0, 1.0), (0.0, math.nan, 1.0)])
    assert e.value.reason == RejectReason.NON_FINITE
    assert ctrl.state == State.HOLDING and 'NON_FINITE' in ctrl.detail
    outs = run(ctrl, fake, fake.t + 3.0)
    holds = {o.setpoint.position for _, o in outs}
    assert len(holds) == 1                      # one fixed hold setpoint, streamed on
    with pytest.raises(PathRejected) as e:
        ctrl.set_path([(0.0, 0.0, 1.0), (0.0, 20.0, 1.0)])
    assert e.value.reason == RejectReason.OUT_OF_GEOFENCE
    assert ctrl.state == State.HOLDING
    # A good path afterwards is flown.
    ctrl.set_path([(0.0, 2.0, 1.0), (1.0, 2.0, 1.0)])
    outs = run(ctrl, fake, fake.t + 30.0, stop=lambda o: o.state == State.LANDED)
    assert _states(outs) == [State.FOLLOWING, State.LANDING, State.LANDED]
    assert math.dist(fake.pos[:2], (1.0, 2.0)) < 0.35


def test_rejected_path_before_start_does_not_start():
    fake = FakePX4()
    ctrl = _ctrl()
    run(ctrl, fake, 2.0)
    with pytest.raises(PathRejected):
        ctrl.set_path([(0.0, 0.0, 1.0), (math.inf, 0.0, 1.0)])
    with pytest.raises(PathRejected):
        ctrl.set_path(PATH, frame_id='odom')
    with pytest.raises(PathRejected):
        ctrl.set_path([])
    outs = run(ctrl, fake, 5.0)
    assert ctrl.state == State.IDLE and all(o.setpoint is None for _, o in outs)


def test_new_path_replaces_current_one_smoothly():
    fake = FakePX4()
    ctrl = _ctrl()
    ctrl.set_path([(0.0, 0.0, 1.0), (0.0, 8.0, 1.0)])
    run(ctrl, fake, 30.0, stop=lambda o: o.state == State.FOLLOWING)
    outs = run(ctrl, fake, fake.t + 2.0)
    here = tuple(fake.pos)
    last_sp = outs[-1][1].setpoint.position
    ctrl.set_path([here, (2.0, here[1] + 1.0, 1.0)])
    out = ctrl.step(fake.t, fake.snapshot())
    assert out.state == State.FOLLOWING
    assert math.dist(out.setpoint.position, last_sp) < 1.0
    run(ctrl, fake, fake.t + 30.0, stop=lambda o: o.state == State.LANDED)
    assert ctrl.state == State.LANDED
    assert math.dist(fake.pos[:2], (2.0, here[1] + 1.0)) < 0.35


def test_restart_after_landing_with_a_new_path():
    fake = FakePX4()
    ctrl = _ctrl()
    ctrl.set_path([(0.0, 0.0, 1.0), (0.0, 2.0, 1.0)])
    run(ctrl, fake, 60.0, stop=lambda o: o.state == State.LANDED)
    # After a disarm PX4 returns to OFFBOARD; the next mission must still stream first.
    fake.mode = OFFBOARD
    ctrl.set_path([(0.0, 2.0, 1.0), (0.0, 0.0, 1.0)])
    outs = run(ctrl, fake, fake.t + 60.0, stop=lambda o: o.state == State.LANDED)
    assert _states(outs)[:2] == [State.PRE_STREAM, State.ARMING]
    assert ctrl.state == State.LANDED


def test_without_auto_start_waits_for_request():
    fake = FakePX4()
    ctrl = _ctrl(auto_start=False)
    ctrl.set_path(PATH)
    run(ctrl, fake, 5.0)
    assert ctrl.state == State.IDLE
    ctrl.request_start()
    run(ctrl, fake, 30.0, stop=lambda o: o.state == State.FOLLOWING)
    assert ctrl.state == State.FOLLOWING


def test_disarm_in_flight_aborts():
    fake = FakePX4()
    ctrl = _ctrl()
    ctrl.set_path([(0.0, 0.0, 1.0), (0.0, 8.0, 1.0)])
    run(ctrl, fake, 30.0, stop=lambda o: o.state == State.FOLLOWING)

    def kill(f, c):
        f.armed = False
    run(ctrl, fake, fake.t + 3.0, hooks={fake.t: kill})
    assert ctrl.state == State.ABORTED and 'disarmed' in ctrl.detail


def test_rate_does_not_change_the_mission():
    results = {}
    for rate in (5.0, 50.0, 200.0):
        fake = FakePX4()
        ctrl = _ctrl(setpoint_period=1.0 / rate)
        ctrl.set_path(PATH)
        run(ctrl, fake, 60.0, rate=rate, stop=lambda o: o.state == State.LANDED)
        assert ctrl.state == State.LANDED, rate
        results[rate] = fake.t
    assert max(results.values()) - min(results.values()) < 2.5


def test_link_glitch_before_takeoff_starts_over():
    fake = FakePX4()
    ctrl = _ctrl(link_timeout=1.5)
    run(ctrl, fake, 3.0)
    ctrl.set_path(PATH)
    t = fake.t

    def cut(f, c):
        f.link_up = False

    def back(f, c):
        f.link_up = True
    outs = run(ctrl, fake, 60.0, stop=lambda o: o.state == State.LANDED,
               hooks={t + 0.3: cut, t + 3.5: back})
    names = _states(outs)
    assert State.LINK_LOST in names and names[-1] == State.LANDED
    assert names.index(State.LINK_LOST) < names.index(State.TAKEOFF)


def _airborne_fake(mode=POSCTL):
    fake = FakePX4(start=(0.0, 0.0, 1.0))
    fake.armed = fake.shown_armed = True
    fake.in_air = True
    fake.mode = fake.shown_mode = mode
    return fake


def test_a_path_does_not_take_over_a_vehicle_flown_in_another_mode():
    fake = _airborne_fake()
    ctrl = _ctrl()
    run(ctrl, fake, 2.0)
    ctrl.set_path(PATH)
    outs = run(ctrl, fake, 5.0)
    assert ctrl.state == State.IDLE
    assert all(o.setpoint is None and not o.commands for _, o in outs)
    assert any('call start to take over' in text for _, o in outs for _, text in o.logs)
    assert fake.mode == POSCTL


def test_explicit_start_in_the_air_follows_without_arming_or_takeoff():
    fake = _airborne_fake()
    ctrl = _ctrl()
    run(ctrl, fake, 2.0)
    ctrl.set_path(PATH)
    run(ctrl, fake, 3.0)
    ctrl.request_start()
    outs = run(ctrl, fake, 60.0, stop=lambda o: o.state == State.LANDED)
    names = _states(outs)
    assert names[:3] == [State.PRE_STREAM, State.ARMING, State.FOLLOWING], names
    assert State.TAKEOFF not in names
    assert px4.CMD_COMPONENT_ARM_DISARM not in fake.commands
    assert ctrl.state == State.LANDED


def test_link_loss_while_px4_lands_still_ends_landed():
    fake = FakePX4()
    ctrl = _ctrl(link_timeout=1.5)
    ctrl.set_path([(0.0, 0.0, 1.5), (0.0, 1.0, 1.5)])
    run(ctrl, fake, 60.0, stop=lambda o: o.state == State.LANDING and o.setpoint is None)
    assert fake.mode == LAND

    def cut(f, c):
        f.link_up = False

    def back(f, c):
        f.link_up = True
    outs = run(ctrl, fake, fake.t + 20.0, stop=lambda o: o.state == State.LANDED,
               hooks={fake.t: cut, fake.t + 2.5: back})
    names = _states(outs)
    assert State.LINK_LOST in names and names[-1] == State.LANDED, names
    assert all(o.setpoint is None for _, o in outs)     # AUTO.LAND is PX4's, not ours


def test_pre_arm_hold_is_the_vehicle_position_even_below_the_fence_floor():
    fake = FakePX4(start=(0.0, 0.0, -0.3))        # estimator bias: z reads below ground
    ctrl = _ctrl()
    run(ctrl, fake, 2.0)
    ctrl.set_path(PATH)
    outs = run(ctrl, fake, 10.0, stop=lambda o: o.state == State.TAKEOFF)
    pre = [o for _, o in outs if o.state in (State.PRE_STREAM, State.ARMING)]
    assert pre and all(o.setpoint.position[2] == pytest.approx(-0.3) for o in pre)


# -- a landing ends the flight (issue 15 item 1) ---------------------------------------

def _quiet(outs):
    """Nothing streamed, nothing commanded."""
    return all(o.setpoint is None and not o.commands for _, o in outs)


def _logged(outs, text):
    return any(text in line for _, o in outs for _, line in o.logs)


def test_replan_for_the_reached_goal_after_landing_does_not_fly_again():
    fake = FakePX4()
    ctrl = _ctrl()
    ctrl.set_path(PATH, stamp=0.5)
    run(ctrl, fake, 60.0, stop=lambda o: o.state == State.LANDED)
    assert ctrl.state == State.LANDED and not fake.armed
    n_cmd = len(fake.commands)
    fake.mode = OFFBOARD            # PX4 returns to the last selected mode after a disarm
    # The planner keeps replanning for the same goal from the landed vehicle.
    outs = []
    for k in range(5):
        ctrl.set_path([tuple(fake.pos[:2]) + (1.0,), PATH[-1]], stamp=fake.t)
        outs += run(ctrl, fake, fake.t + 1.0)
    assert ctrl.state == State.LANDED and _quiet(outs)
    assert len(fake.commands) == n_cmd and not fake.armed
    assert _logged(outs, 'a landing ends the flight')
    # Explicit start flies the current path; so does a plan for a new goal.
    ctrl.request_start()
    outs = run(ctrl, fake, fake.t + 2.0)
    assert State.PRE_STREAM in _states(outs)


def test_plan_for_a_new_goal_after_landing_starts_by_itself():
    fake = FakePX4()
    ctrl = _ctrl()
    ctrl.set_path([(0.0, 0.0, 1.0), (0.0, 2.0, 1.0)])
    run(ctrl, fake, 60.0, stop=lambda o: o.state == State.LANDED)
    ctrl.set_path([(0.0, 2.0, 1.0), (0.0, 2.0 + 0.6, 1.0)])     # 0.6 m > new_goal_distance
    outs = run(ctrl, fake, fake.t + 3.0)
    assert State.PRE_STREAM in _states(outs)


def test_after_failsafe_rtl_a_replan_for_the_same_goal_does_not_re_arm():
    fake, ctrl = _following_then_rtl(2.0)
    assert ctrl.state == State.ABORTED
    outs = []
    for k in range(30):             # RTL descends and disarms; the planner keeps replanning
        ctrl.set_path([tuple(fake.pos[:2]) + (1.0,), (0.0, 8.0, 1.0)], stamp=fake.t)
        outs += run(ctrl, fake, fake.t + 0.5)
    assert not fake.armed and ctrl.state == State.ABORTED and _quiet(outs)


def test_executor_restarted_during_rtl_stays_hands_off_and_never_re_arms():
    fake = FakePX4()
    first = _ctrl()
    first.set_path([(0.0, 0.0, 1.0), (0.0, 8.0, 1.0)])
    run(first, fake, 30.0, stop=lambda o: o.state == State.FOLLOWING)
    # The executor dies: no setpoints -> PX4's offboard-loss failsafe (RTL).
    t_dead = fake.t
    while fake.shown_mode != RTL:   # (the restart takes longer than PX4's next heartbeat)
        fake.advance(0.05)
    ctrl = _ctrl()                  # the restarted executor; the latched path comes again
    ctrl.set_path([(0.0, 0.0, 1.0), (0.0, 8.0, 1.0)], stamp=t_dead - 1.0)
    outs = run(ctrl, fake, fake.t + 2.0)
    assert _quiet(outs) and fake.mode == RTL
    for k in range(30):             # replans for the same goal during and after RTL
        ctrl.set_path([tuple(fake.pos[:2]) + (1.0,), (0.0, 8.0, 1.0)], stamp=fake.t)
        outs += run(ctrl, fake, fake.t + 0.5)
    assert not fake.armed and _quiet(outs)
    assert ctrl.state == State.IDLE
    assert _logged(outs, 'call start to take over')


def test_executor_restarted_after_rtl_does_not_fly_the_latched_path():
    fake = FakePX4(start=(0.0, 0.0, 0.0))
    run(_ctrl(), fake, 40.0)        # (the vehicle has flown and landed; it is disarmed)
    ctrl = _ctrl()
    ctrl.step(fake.t, fake.snapshot())          # the executor starts ...
    ctrl.set_path([(0.0, 0.0, 1.0), (0.0, 8.0, 1.0)], stamp=fake.t - 30.0)   # ... latched
    outs = run(ctrl, fake, fake.t + 5.0)
    assert ctrl.state == State.IDLE and _quiet(outs) and not fake.armed
    assert _logged(outs, 'before the executor started')
    # A path published after the start (a new plan) flies.
    ctrl.set_path([(0.0, 0.0, 1.0), (0.0, 8.0, 1.0)], stamp=fake.t)
    outs = run(ctrl, fake, fake.t + 3.0)
    assert State.PRE_STREAM in _states(outs)


# -- altitudes relative to the ground measured at arming (issue 15 item 2) ------------

@pytest.mark.parametrize('bias', [0.45, -0.58, 0.71])
def test_takeoff_is_relative_to_the_ground_measured_at_arming(bias):
    """PX4's ground z estimate is off by -0.58..+0.71 m per boot: at 0.5 m the vehicle
    must really be 0.5 m up when FOLLOWING starts, and fly the path 0.5 m up."""
    fake = FakePX4(z_bias=bias)
    ctrl = _ctrl()
    run(ctrl, fake, 2.0)
    ctrl.set_path([(0.0, 0.0, 0.5), (0.0, 3.0, 0.5)])
    outs = run(ctrl, fake, 30.0, stop=lambda o: o.state == State.FOLLOWING)
    assert ctrl.state == State.FOLLOWING, _states(outs)
    assert ctrl.ground_offset == pytest.approx(bias, abs=1e-6)
    assert fake.pos[2] == pytest.approx(0.5, abs=0.15)           # true height
    outs = run(ctrl, fake, fake.t + 30.0, stop=lambda o: o.state == State.LANDING)
    following = [o for _, o in outs if o.state == State.FOLLOWING and o.setpoint]
    assert all(o.setpoint.position[2] == pytest.approx(0.5) for o in following)
    assert fake.pos[2] == pytest.approx(0.5, abs=0.15)


def test_takeoff_waits_for_the_vehicle_to_settle_and_leave_the_ground():
    ctrl = _ctrl()
    base = dict(heartbeat_time=0.0, custom_mode=OFFBOARD, armed=True, yaw=0.0)
    ctrl.state = State.TAKEOFF
    ctrl._takeoff_alt = 0.5
    ctrl._in_control = True
    ctrl.path = [(0.0, 0.0, 0.5), (0.0, 3.0, 0.5)]
    from fm_planner_exec.offboard import Setpoint
    ctrl._hold = Setpoint((0.0, 0.0, 0.5), 0.0)
    ctrl._climb = (0.0, (0.0, 0.0, 0.0))

    def at(t, z, vz, landed):
        return ctrl.step(t, VehicleSnapshot(position=(0.0, 0.0, z), position_time=t,
                                            velocity=(0.0, 0.0, vz), landed_state=landed,
                                            **{**base, 'heartbeat_time': t}))
    assert at(0.1, 0.45, 0.6, px4.LANDED_IN_AIR).state == State.TAKEOFF      # still climbing
    assert at(0.2, 0.5, 0.0, px4.LANDED_ON_GROUND).state == State.TAKEOFF    # PX4: on ground
    assert at(0.3, 0.5, 0.05, px4.LANDED_IN_AIR).state == State.FOLLOWING


def test_landing_descends_over_the_goal_under_offboard_then_hands_over_to_nav_land():
    """PX4's own descent drifts sideways: the executor first descends straight down over
    the goal itself (height falling at land_descent_speed), settles at
    land_handover_height, and only then sends NAV_LAND."""
    fake = FakePX4()
    ctrl = _ctrl(land_descent_speed=0.5, land_handover_height=0.3)
    ctrl.set_path([(0.0, 0.0, 1.5), (0.0, 2.0, 1.5)])
    outs = run(ctrl, fake, 60.0, stop=lambda o: o.state == State.LANDED)
    assert ctrl.state == State.LANDED
    landing = [(t, o) for t, o in outs if o.state == State.LANDING]
    t_land = next(t for t, o in landing if any(c.command == px4.CMD_NAV_LAND
                                               for c in o.commands))
    lowering = [(t, o) for t, o in landing if t < t_land]
    assert lowering, 'NAV_LAND sent without the offboard descent'
    sps = [o.setpoint for _, o in lowering]
    assert all(s is not None for s in sps)                     # streamed throughout
    # Straight down over the goal, never faster than land_descent_speed, down to 0.3 m.
    assert all(math.dist(s.position[:2], (0.0, 2.0)) < 1e-9 for s in sps)
    zs = [s.position[2] for s in sps]
    assert all(a - b <= 0.5 * 0.05 + 1e-9 for a, b in zip(zs, zs[1:])), zs
    assert zs[-1] == pytest.approx(0.3)
    # NAV_LAND only once the vehicle is down there.
    z_at_land = min(abs(t - t_land) for t, _ in outs)
    assert z_at_land == 0.0
    assert fake.commands[-1] == px4.CMD_NAV_LAND
    assert math.dist(fake.pos[:2], (0.0, 2.0)) < 0.1


def test_takeoff_waits_until_back_over_the_lift_off_point():
    """A vehicle pushed sideways while climbing does not start the path from there."""
    ctrl = _ctrl(takeoff_xy_tolerance=0.3)
    base = dict(custom_mode=OFFBOARD, armed=True, yaw=0.0, landed_state=px4.LANDED_IN_AIR)
    ctrl.state = State.TAKEOFF
    ctrl._takeoff_alt = 0.5
    ctrl._in_control = True
    ctrl.path = [(0.0, 0.0, 0.5), (0.0, 3.0, 0.5)]
    ctrl._climb = (0.0, (0.0, 0.0, 0.0))

    def at(t, x):
        return ctrl.step(t, VehicleSnapshot(position=(x, 0.0, 0.5), position_time=t,
                                            velocity=(0.0, 0.0, 0.0), heartbeat_time=t, **base))
    assert at(5.0, 0.5).state == State.TAKEOFF       # at height, but 0.5 m off to the side
    assert at(5.1, 0.2).state == State.FOLLOWING


class _DownlinkLoss(FakePX4):
    """Only the vehicle -> executor direction fails (``link_up`` False): PX4 still
    receives the setpoint stream, so it keeps OFFBOARD."""

    def handle(self, out):
        up, self.link_up = self.link_up, True
        try:
            super().handle(out)
        finally:
            self.link_up = up


def test_link_lost_during_the_offboard_descent_resumes_it():
    fake = _DownlinkLoss()
    ctrl = _ctrl(land_descent_speed=0.3, land_handover_height=0.3)
    ctrl.set_path([(0.0, 0.0, 1.5), (0.0, 2.0, 1.5)])
    run(ctrl, fake, 60.0, stop=lambda o: o.state == State.LANDING and o.setpoint is not None
        and o.setpoint.position[2] < 1.2)
    fake.link_up = False
    run(ctrl, fake, fake.t + 4.0, stop=lambda o: o.state == State.LINK_LOST)
    assert ctrl.state == State.LINK_LOST
    fake.link_up = True
    outs = run(ctrl, fake, fake.t + 60.0, stop=lambda o: o.state == State.LANDED)
    assert ctrl.state == State.LANDED, _states(outs)
    assert State.HOLDING not in _states(outs)
    assert math.dist(fake.pos[:2], (0.0, 2.0)) < 0.1


def test_a_vehicle_pushed_out_of_the_geofence_stops_and_holds_inside():
    """PX4 overshoot or wind takes the vehicle past the fence: it stops following and
    holds at the nearest point inside; a new path (from there) resumes the flight."""
    from fm_planner_exec.safety import Geofence
    fake = FakePX4()
    fence = Geofence((-3.0, 3.0), (-8.0, 8.0), (0.0, 3.0))
    ctrl = _ctrl(geofence=fence)
    ctrl.set_path([(0.0, 0.0, 1.0), (0.0, 6.0, 1.0)])
    run(ctrl, fake, 60.0, stop=lambda o: o.state == State.FOLLOWING)
    run(ctrl, fake, fake.t + 1.0)
    fake.pos[0] = 3.5                       # pushed 0.5 m past the fence
    outs = run(ctrl, fake, fake.t + 0.2)
    assert ctrl.state == State.HOLDING and ctrl.hold_reason.startswith('geofence'), \
        (ctrl.state, ctrl.hold_reason)
    assert _logged(outs, 'geofence breach')
    assert outs[-1][1].setpoint.position[0] == pytest.approx(2.9)     # inside, nearest
    run(ctrl, fake, fake.t + 5.0)
    assert fake.pos[0] <= 2.95 and ctrl.state == State.HOLDING
    p = tuple(fake.pos[:2]) + (1.0,)
    ctrl.set_path([p, (0.0, 6.0, 1.0)], stamp=fake.t)
    outs = run(ctrl, fake, fake.t + 2.0)
    assert ctrl.state == State.FOLLOWING and not ctrl.hold_reason, _states(outs)


def test_a_px4_not_ready_yet_is_asked_again_until_ready_timeout():
    """PX4 answers ARM with TEMPORARILY_REJECTED while it boots or aligns its estimator:
    the executor keeps asking (every retry_interval) and flies once PX4 is ready."""
    fake = FakePX4(refuse_arm=True)
    ctrl = _ctrl(max_attempts=3, ready_timeout=30.0)
    ctrl.set_path(PATH)
    run(ctrl, fake, 8.0)
    assert ctrl.state == State.ARMING, ctrl.detail
    assert fake.commands.count(px4.CMD_COMPONENT_ARM_DISARM) > 3
    fake.refuse_arm = False
    run(ctrl, fake, fake.t + 30.0, stop=lambda o: o.state == State.FOLLOWING)
    assert ctrl.state == State.FOLLOWING


def test_not_ready_then_silent_is_still_asked_until_ready_timeout():
    """A refusal 'not now', then retries whose ACKs are lost: still 'not now' until
    ready_timeout (not an error after max_attempts), and flown once PX4 answers."""
    fake = FakePX4(refuse_arm=True)
    ctrl = _ctrl(max_attempts=3, ready_timeout=30.0)
    ctrl.set_path(PATH)
    run(ctrl, fake, 30.0, stop=lambda o: px4.CMD_COMPONENT_ARM_DISARM in fake.commands)
    run(ctrl, fake, fake.t + 0.5)
    fake.silent.add(px4.CMD_COMPONENT_ARM_DISARM)       # its answers get lost from here
    run(ctrl, fake, fake.t + 8.0)
    assert ctrl.state == State.ARMING, ctrl.detail
    assert fake.commands.count(px4.CMD_COMPONENT_ARM_DISARM) > 3
    fake.silent.clear()
    fake.refuse_arm = False
    run(ctrl, fake, fake.t + 30.0, stop=lambda o: o.state == State.FOLLOWING)
    assert ctrl.state == State.FOLLOWING


def test_not_ready_then_silent_ends_after_ready_timeout():
    fake = FakePX4(refuse_arm=True)
    ctrl = _ctrl(max_attempts=3, ready_timeout=4.0)
    ctrl.set_path(PATH)
    run(ctrl, fake, 30.0, stop=lambda o: px4.CMD_COMPONENT_ARM_DISARM in fake.commands)
    run(ctrl, fake, fake.t + 0.5)
    fake.silent.add(px4.CMD_COMPONENT_ARM_DISARM)
    run(ctrl, fake, fake.t + 30.0, stop=lambda o: o.state == State.ERROR)
    assert ctrl.state == State.ERROR and 'TEMPORARILY_REJECTED' in ctrl.detail


class _Gusty(FakePX4):
    """A vehicle held 0.4 m east of wherever it is told to be (a steady push)."""

    def move_offboard(self, dt):
        super().move_offboard(dt)
        if self.sp is not None and self.push:
            self.pos[0] = self.sp.position[0] + 0.4

    push = False


def test_nav_land_waits_until_over_the_landing_point_or_the_settle_timeout():
    fake = _Gusty()
    ctrl = _ctrl(land_xy_tolerance=0.15, land_settle_timeout=3.0)
    ctrl.set_path([(0.0, 0.0, 1.0), (0.0, 2.0, 1.0)])
    run(ctrl, fake, 60.0, stop=lambda o: o.state == State.LANDING)
    fake.push = True
    outs = run(ctrl, fake, fake.t + 20.0,
               stop=lambda o: any(c.command == px4.CMD_NAV_LAND for c in o.commands))
    t_land = outs[-1][0]
    at_floor = next(t for t, o in outs if o.setpoint is not None
                    and o.setpoint.position[2] <= 0.3 + 1e-9)
    # Held off while 0.4 m from the point, then sent once the settle timeout ran out.
    assert t_land - at_floor >= 3.0 - 0.1, (at_floor, t_land)
    assert t_land - at_floor <= 3.0 + 0.5, (at_floor, t_land)


def test_touchdown_landing_descends_to_the_ground_under_offboard_then_nav_land():
    fake = FakePX4()
    ctrl = _ctrl(land_mode='touchdown', land_descent_speed=0.5)
    ctrl.set_path([(0.0, 0.0, 1.0), (0.0, 2.0, 1.0)])
    outs = run(ctrl, fake, 60.0, stop=lambda o: any(c.command == px4.CMD_NAV_LAND
                                                    for c in o.commands))
    # NAV_LAND only once the vehicle is on the ground (PX4's land detector) ...
    assert outs[-1][1].state == State.LANDING
    assert not fake.in_air and fake.pos[2] <= 0.05
    # ... after an offboard descent straight down over the goal, aimed below the ground.
    lowering = [o.setpoint for t, o in outs if o.state == State.LANDING and o.setpoint]
    assert all(math.dist(sp.position[:2], (0.0, 2.0)) < 1e-9 for sp in lowering)
    assert min(sp.position[2] for sp in lowering) < 0.0
    run(ctrl, fake, fake.t + 20.0, stop=lambda o: o.state == State.LANDED)
    assert ctrl.state == State.LANDED
    assert not fake.armed and math.dist(fake.pos[:2], (0.0, 2.0)) < 0.1


def _interrupt_landing(step, event):
    """Fly to the goal and, while the landing is still the executor's (``step`` 'lower':
    the offboard descent; 'land': NAV_LAND sent, never answered), let ``event`` happen:
    'pilot' (a switch to POSCTL) or 'disarm' (a kill switch), and run until the state
    leaves LANDING (2.5 s at most: the next heartbeat shows it). Returns (ctrl, fake, the
    number of commands PX4 had received at the event)."""
    if step == 'lower':
        fake = FakePX4()
        ctrl = _ctrl(land_descent_speed=0.3, land_handover_height=0.3)
        reached = (lambda o: o.state == State.LANDING and o.setpoint is not None
                   and o.setpoint.position[2] < 1.2)
    else:
        fake = FakePX4(silent={px4.CMD_NAV_LAND})
        ctrl = _ctrl(land_handover_height=0.0)
        reached = (lambda o: any(c.command == px4.CMD_NAV_LAND for c in o.commands))
    ctrl.set_path([(0.0, 0.0, 1.5), (0.0, 2.0, 1.5)])
    run(ctrl, fake, 60.0, stop=reached)
    assert ctrl.state == State.LANDING and ctrl._step == step, (ctrl.state, ctrl._step)
    if event == 'pilot':
        fake.mode = POSCTL
    else:
        fake.armed = False
    n_cmd = len(fake.commands)
    run(ctrl, fake, fake.t + 2.5, stop=lambda o: o.state != State.LANDING)
    return ctrl, fake, n_cmd


@pytest.mark.parametrize('step', ['lower', 'land'])
def test_a_pilot_taking_over_while_landing_aborts_and_stops_commanding(step):
    ctrl, fake, n_cmd = _interrupt_landing(step, 'pilot')
    assert ctrl.state == State.ABORTED, (ctrl.state, ctrl.detail)
    assert 'left OFFBOARD for POSCTL while landing' in ctrl.detail
    assert not ctrl.in_control
    after = run(ctrl, fake, fake.t + 3.0)
    assert all(o.setpoint is None and not o.commands for _, o in after)
    assert len(fake.commands) == n_cmd and fake.mode == POSCTL


@pytest.mark.parametrize('step', ['lower', 'land'])
def test_a_disarm_while_landing_ends_the_flight_landed(step):
    ctrl, fake, _ = _interrupt_landing(step, 'disarm')
    assert ctrl.state == State.LANDED and ctrl.detail == 'vehicle disarmed', \
        (ctrl.state, ctrl.detail)
    assert not ctrl.in_control
    # The flight is over: the same goal's path again does not start another one.
    ctrl.set_path([(0.0, 2.0, 0.0), (0.0, 2.0, 1.5)], stamp=fake.t)
    after = run(ctrl, fake, fake.t + 3.0)
    assert ctrl.state == State.LANDED
    assert all(o.setpoint is None and not o.commands for _, o in after)
