"""Executor vs the embedded simulator: separate processes, real UDP MAVLink and real DDS.

Each test starts ``fm_planner_sim/vehicle`` and ``fm_planner_exec/executor`` on random
ports, publishes a latched Path from the test, and judges by the executor's state and the
simulator's ground-truth report. Real time (speed factor 1): the rates under test are
wall-clock rates, as on a vehicle.
"""

import math
import os
import re
import signal
import time

import pytest

from fm_planner_ros.testing import free_udp_port, wait_for
from fm_planner_exec.harness import Observer, executor_command, sim_command

pytestmark = [pytest.mark.node, pytest.mark.e2e]

# Hand-made collision-free S1 detour (0.87 m surface clearance to both 1 m cubes).
S1_PATH = [(0.0, 6.0, 0.5), (1.4, -0.7, 0.5), (1.4, -6.7, 0.5), (0.0, -7.0, 0.5)]


def _s1_path():
    """S1 from the visibility planner when it is installed, else the hand-made detour."""
    try:
        from fm_planner_core.planning import create_planner, run_planner
        from fm_planner_core.scenarios import load_scenario
        problem = load_scenario('s1').problem()
        res = run_planner(create_planner('visibility'), problem, timeout=5.0)
        if res.ok and problem.checker().path_free(res.waypoints):
            return [tuple(p) for p in res.waypoints]
    except Exception:
        pass
    return S1_PATH


@pytest.fixture
def flight(processes, rclpy_context, tmp_path):
    """Factory: start sim + executor, return (observer, sim proc, executor proc, ports)."""
    made = []

    def start(rate=20.0, params=None, sim_extra=(), sim_config=None, scenario='s1'):
        sp, lp = free_udp_port(), free_udp_port()
        extra = list(sim_extra)
        if sim_config is not None:
            cfg = tmp_path / 'sim_config.yaml'
            cfg.write_text(sim_config)
            extra += ['--config', str(cfg)]
        sim = processes.start(sim_command(sp, lp, scenario, 1.0, extra), 'sim')
        ex = processes.start(executor_command(sp, rate, params), 'executor')
        obs = Observer(rclpy_context)
        made.append(obs)
        assert wait_for(lambda: obs.state is not None, 20.0), 'no executor/state'
        assert obs.wait_for_subscriber(10.0)
        return obs, sim, ex, lp

    yield start
    for obs in made:
        obs.close()


def _fly_s1(obs, timeout=60.0):
    path = _s1_path()
    assert obs.wait_state('IDLE', 15.0), obs.state_names()
    obs.publish_path(path)
    return path


def test_fly_s1_take_off_follow_land(flight, processes):
    obs, sim, ex, _ = flight(rate=20.0)
    _fly_s1(obs)
    assert obs.wait_state('LANDED', 60.0), (obs.state_names(), obs.last_state)
    names = obs.state_names()
    for s in ('PRE_STREAM', 'ARMING', 'TAKEOFF', 'FOLLOWING', 'LANDING', 'LANDED'):
        assert s in names, names
    assert names.index('ARMING') < names.index('TAKEOFF') < names.index('FOLLOWING') \
        < names.index('LANDING') < names.index('LANDED')
    assert wait_for(obs.arrived, 5.0), obs.report()
    assert not obs.collided(), obs.report().detail
    assert not obs.last_state.armed
    # vehicle/pose is the map-frame (ENU) position the sim reports as ground truth.
    assert obs.vehicle_poses and obs.vehicle_poses[-1][2] == 'map'
    vp, sp = obs.vehicle_poses[-1][1], obs.sim_pose()
    assert math.dist(vp, sp) < 0.1
    assert math.dist(vp[:2], (0.0, -7.0)) < 0.5
    log = processes.log(ex)
    assert 'path accepted' in log and 'Traceback' not in log


@pytest.mark.slow
@pytest.mark.parametrize('rate', [20, 40, 60, 100, 200])
def test_every_setpoint_rate_reaches_the_goal(flight, processes, rate):
    # Faster cruise keeps the test short and the follower busy.
    obs, sim, ex, _ = flight(rate=float(rate), params={'cruise_speed': 2.0})
    _fly_s1(obs)
    assert obs.wait_state('LANDED', 50.0), (rate, obs.state_names(), obs.last_state)
    assert wait_for(obs.arrived, 5.0), (rate, obs.report())
    assert not obs.collided(), (rate, obs.report().detail)
    stats = re.findall(r'SETPOINT STATS: n=(\d+) rate=([\d.]+) Hz', processes.log(ex))
    assert stats, 'executor logged no setpoint stats'
    achieved = float(stats[-1][1])
    # Not a speed assertion: the stream must exist at roughly the asked-for rate.
    assert achieved > 0.5 * rate, (rate, achieved)


def test_simulator_killed_mid_flight_reports_link_lost(flight, processes):
    # Two heartbeat periods: one beat late under load (it happened with 1.0 s, equal to
    # the 1 Hz period) must not read as a lost link; a dead simulator still must.
    timeout = 2.0
    obs, sim, ex, _ = flight(rate=20.0, params={'link_timeout': timeout})
    _fly_s1(obs)
    assert obs.wait_state('FOLLOWING', 30.0), obs.state_names()
    assert wait_for(lambda: len(obs.sim_track()) > 10, 5.0)   # flying, link alive
    assert 'LINK_LOST' not in obs.state_names(), obs.state_names()
    os.killpg(sim.pid, signal.SIGKILL)
    sim.wait(5)
    assert obs.wait_state('LINK_LOST', timeout + 5.0), obs.state_names()
    assert not obs.last_state.link_ok
    assert 'no heartbeat' in obs.last_state.detail
    n = len(obs.states)
    time.sleep(2.0)
    assert len(obs.states) >= n + 10          # still publishing its state at ~10 Hz
    assert obs.state == 'LINK_LOST'
    assert ex.poll() is None                  # no crash
    assert processes.stop(ex) == 0
    assert 'Traceback' not in processes.log(ex)


def test_arming_refused_is_reported_with_the_vehicle_reason(flight, processes):
    # A stream timeout shorter than the setpoint period makes the sim see no offboard
    # signal: like PX4 main it accepts OFFBOARD, then refuses ARM, and (as the executor
    # announces itself as a GCS too) says why.
    # (ready_timeout 2 s: "not now" is asked again only that long before it is final.)
    obs, sim, ex, _ = flight(rate=20.0, params={'ready_timeout': 2.0},
                             sim_config='px4:\n  com_of_loss_t: 0.001\n')
    _fly_s1(obs)
    assert obs.wait_state('ERROR', 20.0), obs.state_names()
    detail = obs.last_state.detail
    assert 'ARM refused: TEMPORARILY_REJECTED' in detail, detail
    assert 'Arming denied: Resolve system health failures first' in detail, detail
    assert 'TAKEOFF' not in obs.state_names()
    assert not obs.last_state.armed
    log = processes.log(ex)
    assert 'vehicle: Arming denied' in log


def test_offboard_refused_by_an_older_px4_is_reported_with_the_reason(flight, processes):
    obs, sim, ex, _ = flight(rate=20.0, params={'ready_timeout': 2.0},
                             sim_config='px4:\n  com_of_loss_t: 0.001\n'
                                        '  offboard_needs_signal: true\n')
    _fly_s1(obs)
    assert obs.wait_state('ERROR', 20.0), obs.state_names()
    detail = obs.last_state.detail
    assert 'DO_SET_MODE OFFBOARD refused: TEMPORARILY_REJECTED' in detail, detail
    assert 'Offboard' in detail and 'not possible' in detail, detail
    assert 'vehicle: Switching to Offboard is currently not possible' in processes.log(ex)


def test_bad_paths_are_rejected_and_the_vehicle_holds(flight, processes):
    obs, sim, ex, _ = flight(rate=20.0)
    assert obs.wait_state('IDLE', 15.0)
    obs.publish_path([(0.0, 6.0, 0.5), (0.0, math.nan, 0.5), (0.0, -7.0, 0.5)])
    time.sleep(2.0)
    assert obs.state == 'IDLE'               # nothing armed for a NaN path
    assert wait_for(lambda: 'path REJECTED' in processes.log(ex), 5.0)
    assert 'NON_FINITE: pose 1 is not finite' in processes.log(ex)
    # Fly towards the goal, then send a path leaving the geofence mid-flight.
    obs.publish_path([(0.0, 6.0, 1.0), (2.0, 2.0, 1.0)])
    assert obs.wait_state('FOLLOWING', 30.0), obs.state_names()
    time.sleep(1.5)
    obs.publish_path([(0.0, 4.0, 1.0), (9.0, 4.0, 1.0)])
    assert obs.wait_state('HOLDING', 5.0), obs.state_names()
    assert 'OUT_OF_GEOFENCE' in obs.last_state.detail
    assert 'OUT_OF_GEOFENCE: pose 1 (9.00, 4.00, 1.00) is outside the geofence' \
        in processes.log(ex)
    time.sleep(3.0)                            # let it brake to the hold point
    p0 = obs.sim_pose()
    time.sleep(2.0)
    p1 = obs.sim_pose()
    assert math.dist(p0, p1) < 0.15            # holding still
    assert obs.state == 'HOLDING' and obs.last_state.flight_mode == 'OFFBOARD'
    assert not obs.collided()


def test_pilot_mode_change_stops_commanding(flight, processes):
    from pymavlink import mavutil
    obs, sim, ex, lp = flight(rate=20.0, sim_config='px4:\n  rc_available: true\n')
    _fly_s1(obs)
    assert obs.wait_state('FOLLOWING', 30.0), obs.state_names()
    time.sleep(1.0)
    pilot = mavutil.mavlink_connection(f'udpout:127.0.0.1:{lp}', source_system=255,
                                       source_component=190)
    try:
        pilot.mav.heartbeat_send(6, 8, 0, 0, 4)            # a GCS
        pilot.mav.command_long_send(1, 1, 176, 0, 1, 3, 0, 0, 0, 0, 0)   # POSCTL
        ack = pilot.recv_match(type='COMMAND_ACK', blocking=True, timeout=3.0)
        assert ack is not None and ack.command == 176 and ack.result == 0
        assert obs.wait_state('ABORTED', 5.0), obs.state_names()
        assert 'POSCTL' in obs.last_state.detail
        t_abort = time.monotonic()
        # The executor must not fight: POSCTL stays, no more commands or setpoints.
        time.sleep(3.0)
        hb = None
        end = time.monotonic() + 3.0
        while time.monotonic() < end:
            pilot.mav.heartbeat_send(6, 8, 0, 0, 4)
            m = pilot.recv_match(type='HEARTBEAT', blocking=True, timeout=1.0)
            if m is not None and m.get_srcSystem() == 1:
                hb = m
                break
        assert hb is not None and (hb.custom_mode >> 16) & 0xFF == 3, hb
    finally:
        pilot.close()
    assert obs.state == 'ABORTED'
    assert processes.stop(ex) == 0
    log = processes.log(ex)
    after = log[log.index('ABORTED'):]
    assert 'sending' not in after
    stats = re.findall(r'SETPOINT STATS[^:]*: n=(\d+)', log)
    assert len(stats) >= 2 and stats[-1] == stats[-2], stats   # none sent after ABORTED
    assert time.monotonic() - t_abort > 3.0
