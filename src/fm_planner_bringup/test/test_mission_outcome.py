"""The mission runner's verdict from the executor state and the simulator report."""

from fm_planner_bringup.mission import judge_flight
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
