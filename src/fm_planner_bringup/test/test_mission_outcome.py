"""The mission runner's verdict from the executor state and the simulator report."""

import pytest

from fm_planner_bringup.mission import goal_answered, judge_flight
from fm_planner_msgs.msg import ExecutorState, MissionReport


def _state(name, hold_reason='', gave_up=False, detail=''):
    m = ExecutorState()
    m.state_name, m.hold_reason, m.gave_up, m.detail = name, hold_reason, gave_up, detail
    return m


def _report(result):
    r = MissionReport()
    r.result = result
    return r


def test_a_hold_for_a_safe_path_is_not_the_end():
    st = _state('HOLDING', hold_reason='safety stop: the path passes 0.3 m from o3')
    assert judge_flight(st, _report(MissionReport.RESULT_IN_PROGRESS), True) is None


def test_a_hold_that_ended_in_landing_reports_its_reason_not_a_timeout():
    why = 'no safe path for 61 s (max_hold_time 60 s): safety stop: ...; landing'
    st = _state('LANDED', hold_reason=why, gave_up=True, detail='landed and disarmed')
    assert judge_flight(st, _report(MissionReport.RESULT_IN_PROGRESS), True) == \
        ('NO_SAFE_PATH', why)
    # While it is still landing, the mission goes on.
    st = _state('LANDING', hold_reason=why, gave_up=True)
    assert judge_flight(st, None, True) is None


def test_success_failure_and_collision():
    arrived = _report(MissionReport.RESULT_ARRIVED)
    assert judge_flight(_state('LANDED'), arrived, True)[0] == 'SUCCESS'
    assert judge_flight(_state('HOLDING'), arrived, True)[0] == 'SUCCESS'   # land_at_goal off
    assert judge_flight(_state('ABORTED', detail='pilot'), None, True)[0] == 'FAILED'
    assert judge_flight(_state('FOLLOWING'), _report(MissionReport.RESULT_COLLISION),
                        True)[0] == 'COLLISION'
    assert judge_flight(_state('LANDED'), arrived, False) is None           # not flying yet


class _Monitor:
    """The fields of MissionMonitor that no_path_from_start reads."""

    def __init__(self, empty_since, reports=(), planned=1):
        import threading
        self.lock = threading.Lock()
        self.empty_since = empty_since
        self.plan_reports = list(reports)
        self.planned = [[]] * planned


def test_no_safe_path_from_the_start_ends_the_mission_with_its_reason():
    from fm_planner_bringup.mission import NO_PATH_FROM_START_TIMEOUT, no_path_from_start
    walled = {'error_msg': 'the goal is walled off at this clearance'}
    m = _Monitor(10.0, [walled], planned=30)
    assert no_path_from_start(m, 10.0 + NO_PATH_FROM_START_TIMEOUT - 1.0) is None
    outcome, why = no_path_from_start(m, 10.0 + NO_PATH_FROM_START_TIMEOUT + 1.0)
    assert outcome == 'NO_SAFE_PATH'
    assert 'walled off' in why and '30 answers' in why
    # A real path came last: no verdict, however long ago the first empty one was.
    assert no_path_from_start(_Monitor(None, [walled]), 1e6) is None


def test_missions_started_in_the_same_second_get_their_own_run_directory(tmp_path):
    from fm_planner_bringup.mission import new_run_dir
    dirs = {new_run_dir(tmp_path) for _ in range(5)}
    assert len(dirs) == 5 and all(d.is_dir() and d.parent == tmp_path for d in dirs)


def test_a_ground_truth_lockstep_mission_has_no_camera_and_reads_sim_obstacles(tmp_path):
    import yaml
    from fm_planner_bringup.mission import MissionOptions, build_processes
    specs, info = build_processes(MissionOptions(scenario='s1', obstacles='ground_truth',
                                                 lockstep=True, speed_factor=20.0,
                                                 record=False), tmp_path)
    by = {s.name: s for s in specs}
    assert set(by) == {'vehicle', 'planner', 'executor'}
    assert '--lockstep' in by['vehicle'].cmd and '--clock' in by['vehicle'].cmd
    for node in ('planner', 'executor'):
        cmd = by[node].cmd
        assert cmd[cmd.index('-r') + 1] == 'obstacles:=sim/obstacles'
    # The planner's sim time is the coarse clock; the executor's ticks need /clock.
    assert '/clock:=/clock_coarse' in by['planner'].cmd
    assert '/clock:=/clock_coarse' not in by['executor'].cmd
    sim = yaml.safe_load((tmp_path / 'sim_vehicle.yaml').read_text())
    assert sim['ros']['coarse_clock_rate_hz'] > 0
    # Fewer MAVLink streams, but never fewer of what the executor flies on: position and
    # attitude go with every tick's time instead of as streams.
    from fm_planner_sim.vehicle import load_config
    cfg = load_config(tmp_path / 'sim_vehicle.yaml')
    tel = cfg['telemetry']
    assert tel['position_target_local_ned'] == 0.0 and tel['attitude'] == 0.0
    assert tel['local_position_ned'] == 0.0 and cfg['sim']['lockstep_state_with_time']
    assert tel['heartbeat'] == 1.0 and tel['extended_sys_state'] == 5.0
    params = yaml.safe_load((tmp_path / 'mission_params.yaml').read_text())
    ex = params['executor']['ros__parameters']
    assert ex['lockstep'] is True and ex['perception'] == 'known_map' and ex['use_sim_time']
    assert info['obstacles_topic'] == 'sim/obstacles' and info['use_sim_time']


def test_lockstep_needs_the_embedded_simulator(tmp_path):
    import pytest
    from fm_planner_bringup.mission import MissionOptions, build_processes
    with pytest.raises(ValueError, match='lockstep'):
        build_processes(MissionOptions(lockstep=True, autopilot='px4-sitl'), tmp_path)
    with pytest.raises(ValueError, match='obstacles'):
        build_processes(MissionOptions(obstacles='lidar'), tmp_path)


def test_a_path_the_executor_did_not_take_sends_the_goal_again():
    """In lockstep a just-started executor can receive the planner's latched path late
    in wall time, seconds old in sim time: it ignores it as STALE and stays IDLE (seen
    as TIMEOUTs in the random scenarios). The runner then sends the goal again."""
    from fm_planner_bringup.mission import PATH_NOT_TAKEN_AFTER, path_not_taken
    m = _Monitor(None)
    m.planned, m.plan_times = [[(0.0, 0.0, 0.5), (1.0, 0.0, 0.5)]], [10.0]
    after = 10.0 + PATH_NOT_TAKEN_AFTER + 0.1
    assert path_not_taken(m, _state('IDLE'), after, last_goal=9.0)
    assert not path_not_taken(m, _state('IDLE'), 10.0 + PATH_NOT_TAKEN_AFTER - 0.1, 9.0)
    # Not once more right after a resend, nor when the executor took it, nor for an
    # empty path ("no safe path": no_path_from_start's case).
    assert not path_not_taken(m, _state('IDLE'), after, last_goal=after - 1.0)
    assert not path_not_taken(m, _state('FOLLOWING'), after, last_goal=9.0)
    m.planned = [[]]
    assert not path_not_taken(m, _state('IDLE'), after, last_goal=9.0)


def test_stop_distances_are_measured_on_the_simulators_trajectory():
    from fm_planner_bringup.mission import stop_distances_from_truth
    # 1 m/s along x, braking from t = 1.0 s to a stand at x = 1.3 m at t = 1.6 s.
    ts = [i * 0.05 for i in range(61)]
    xyz = [(min(t, 1.0) + (0.3 * (1 - (1 - min(max(t - 1.0, 0.0), 0.6) / 0.6) ** 2)), 0.0, 0.5)
           for t in ts]
    d = stop_distances_from_truth(ts, xyz, [[1.0, 2.5], [2.7, None]])
    assert d[0] == pytest.approx(0.3, abs=1e-6)
    assert d[1] == pytest.approx(0.0, abs=1e-9)        # still, and lasting to the end
    # A stop starting between samples is measured from the interpolated position.
    assert stop_distances_from_truth(ts, xyz, [[0.975, 1.0]])[0] == pytest.approx(0.025)


def test_a_goal_is_answered_by_a_path_seen_or_by_an_executor_flying_one():
    """The runner sends the goal again only while nobody has a path: not when the
    executor flies one that the runner's own subscription has not delivered yet."""
    assert not goal_answered(False, None)
    assert not goal_answered(False, _state('IDLE'))
    assert not goal_answered(False, _state('CONNECTING'))
    assert goal_answered(True, _state('IDLE'))
    for name in ('PRE_STREAM', 'ARMING', 'TAKEOFF', 'FOLLOWING', 'HOLDING', 'LANDING'):
        assert goal_answered(False, _state(name)), name
