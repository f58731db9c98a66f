"""Lockstep bookkeeping (pure: no sockets, no ROS)."""

from __future__ import annotations

from types import SimpleNamespace

from fm_planner_sim.vehicle import Lockstep


class FakeSim:
    def __init__(self):
        self.t_ns = 0
        self.server = SimpleNamespace(lockstep_due_ms=None)


def make(busy=lambda: False):
    sim = FakeSim()
    logs = []
    return sim, Lockstep(sim, busy, executor_timeout=5.0, planner_timeout=20.0,
                         log=logs.append), logs


def test_runs_freely_until_the_first_ack():
    sim, ls, _ = make()
    sim.t_ns = 10_000_000_000
    assert ls.wait_reason(0.0) == ''


def test_waits_at_the_executor_tick_until_the_next_ack():
    sim, ls, _ = make()
    sim.server.lockstep_due_ms = 50
    sim.t_ns = 48_000_000
    assert ls.wait_reason(0.0) == ''            # before the tick: step on
    sim.t_ns = 52_000_000
    assert ls.wait_reason(0.0) == 'executor'    # at/after it: wait for the ack
    sim.server.lockstep_due_ms = 100
    assert ls.wait_reason(0.1) == ''


def test_exactly_at_the_tick_waits():
    sim, ls, _ = make()
    sim.server.lockstep_due_ms = 52
    sim.t_ns = 52_000_000
    assert ls.wait_reason(0.0) == 'executor'


def test_a_silent_executor_is_released_after_its_timeout_and_waited_for_again():
    sim, ls, logs = make()
    sim.server.lockstep_due_ms = 50
    sim.t_ns = 52_000_000
    assert ls.wait_reason(0.0) == 'executor'
    assert ls.wait_reason(4.9) == 'executor'
    assert ls.wait_reason(5.1) == ''
    assert ls.released == 1 and 'executor' in logs[-1]
    assert ls.wait_reason(6.0) == ''             # still released for that tick
    sim.server.lockstep_due_ms = 100              # it acks again: lockstep again
    sim.t_ns = 100_000_000
    assert ls.wait_reason(7.0) == 'executor'


def test_the_clock_stands_still_while_the_planner_is_busy():
    state = {'busy': True}
    sim, ls, logs = make(lambda: state['busy'])
    assert ls.wait_reason(0.0) == 'planner'
    assert ls.wait_reason(19.0) == 'planner'
    state['busy'] = False
    assert ls.wait_reason(19.5) == ''
    state['busy'] = True                          # a new plan: a new 20 s budget
    assert ls.wait_reason(30.0) == 'planner'
    assert ls.wait_reason(50.1) == ''             # stuck planner: released, logged
    assert 'planner' in logs[-1]


def _handover_bridge():
    """A RosBridge's lockstep hand-over state without ROS (see RosBridge.handover_awaited)."""
    from fm_planner_sim.vehicle import RosBridge
    model = SimpleNamespace(setpoints_accepted=0)
    ros = SimpleNamespace(goals=0, goals_announced=0, goal_at=None, answered_at=None,
                          path_ns=-1, path_acked_ns=-1, sim=SimpleNamespace(model=model))
    ros._unanswered = lambda: RosBridge._unanswered(ros)
    return ros, model, (lambda: RosBridge.handover_awaited(ros))


def test_a_goal_its_plan_and_its_path_each_hold_the_clock_until_handed_over():
    """Lockstep: the clock stands still from the runner's word that it sent a goal until
    the goal is here, from the goal until the planner's answer, and from a path until
    the executor acked it: the take-off costs the same sim time however slow DDS is."""
    ros, model, awaited = _handover_bridge()
    assert awaited() is None                        # nothing on its way: the idle rules
    ros.goals_announced = 1                         # the runner's GOAL_MARK ack came first
    assert awaited() == ('goal', 1)
    ros.goals, ros.goal_at = 1, 10.0                # the goal is here: its plan is due
    assert awaited() == ('answer', 10.0)
    ros.answered_at, ros.path_ns = 10.2, 5_000_000_000   # the path, not yet taken
    assert awaited() == ('path', 5_000_000_000)
    ros.path_acked_ns = 5_000_000_000               # the executor has it
    assert awaited() is None
    # A resent goal (no mark) waits for its own answer, but not once the vehicle flies.
    ros.goals, ros.goal_at = 2, 11.0
    assert awaited() == ('answer', 11.0)
    model.setpoints_accepted = 3
    assert awaited() is None


def test_a_replan_announced_by_the_planner_holds_until_the_executor_acks_it():
    """Mid-flight the planner's ack marks the path it published: the clock waits for the
    executor even when that path has not reached the simulator's own subscription."""
    from fm_planner_ros.lockstep import parse_path_mark, path_mark
    ros, model, awaited = _handover_bridge()
    model.setpoints_accepted = 40
    ros.path_ns = ros.path_acked_ns = 5_000_000_000
    assert awaited() is None
    ros.path_ns = max(ros.path_ns, parse_path_mark(path_mark(7_250_000_000)))
    assert awaited() == ('path', 7_250_000_000)
    ros.path_acked_ns = 7_250_000_000
    assert awaited() is None
    assert parse_path_mark('') is None and parse_path_mark('path x') is None
    assert path_mark(None) == ''


def test_a_goal_not_sent_on_a_frame_runs_the_clock_at_real_time_until_its_plan():
    """Lockstep without the runner's mark (ground truth): from a goal until a path
    comes (or the vehicle takes setpoints), for at most PLAN_AWAIT_WALL_S of wall time,
    the clock runs at real time instead of standing still: a planner still waiting for
    the vehicle's pose (which comes with sim time) is not busy yet."""
    from fm_planner_sim.vehicle import PLAN_AWAIT_WALL_S, RosBridge
    ros, model, awaited = _handover_bridge()
    real_time = lambda now: RosBridge.plan_awaited(ros, now)   # noqa: E731
    assert not real_time(10.0)                      # no goal yet: the idle rules apply
    ros.goals, ros.goal_at = 1, 10.0
    assert awaited() is None and real_time(10.5)    # no hold: real time
    assert not real_time(10.0 + PLAN_AWAIT_WALL_S)  # no answer: the cap again
    ros.answered_at = 10.6
    assert not real_time(10.7)
    ros.goal_at = 11.0
    assert real_time(11.1)                          # a new goal waits for its own answer
    model.setpoints_accepted = 3
    assert not real_time(11.3)                      # flying


def test_a_handover_nobody_completes_is_given_up_after_its_timeout():
    sim = FakeSim()
    logs = []
    pending = {'key': ('path', 7)}
    ls = Lockstep(sim, lambda: False, executor_timeout=5.0, planner_timeout=20.0,
                  log=logs.append, handover_awaited=lambda: pending['key'],
                  handover_timeout=5.0)
    assert ls.wait_reason(0.0) == 'handover'
    assert ls.wait_reason(4.9) == 'handover'
    assert ls.wait_reason(5.1) == ''                # given up, logged, counted
    assert ls.released == 1 and 'handover' in logs[-1]
    pending['key'] = ('path', 8)                    # the next one is waited for again
    assert ls.wait_reason(6.0) == 'handover'
    pending['key'] = None
    assert ls.wait_reason(6.1) == ''


def make_camera(timeout=5.0):
    """A Lockstep with a camera: ``cam['pending']`` the frame out (None: none),
    ``cam['acks']`` how many frames the detector has handled."""
    sim = FakeSim()
    cam = {'pending': None, 'acks': 0}
    logs = []
    ls = Lockstep(sim, lambda: False, executor_timeout=5.0, planner_timeout=20.0,
                  log=logs.append, frame_awaited=lambda: cam['pending'],
                  frame_acks=lambda: cam['acks'], camera_timeout=timeout)
    return sim, cam, ls, logs


def test_the_camera_is_not_waited_for_before_the_detector_handled_a_frame():
    sim, cam, ls, _ = make_camera()
    cam['pending'] = 66_000_000
    assert ls.wait_reason(0.0) == ''          # camera and detector still starting
    cam['acks'] = 1
    assert ls.wait_reason(0.1) == 'camera'    # from the first ack on: every frame
    cam['pending'] = None                     # handled
    assert ls.wait_reason(0.2) == ''


def test_a_silent_detector_is_released_and_waited_for_again_after_its_next_ack():
    sim, cam, ls, logs = make_camera(timeout=5.0)
    cam['acks'], cam['pending'] = 3, 200_000_000
    assert ls.wait_reason(0.0) == 'camera'
    assert ls.wait_reason(4.9) == 'camera'
    assert ls.wait_reason(5.1) == ''
    assert ls.released == 1 and 'camera' in logs[-1]
    cam['pending'] = 266_000_000              # the next frame: not waited for (no ack)
    assert ls.wait_reason(5.2) == ''
    assert ls.wait_reason(20.0) == ''
    cam['acks'] = 4                           # it reacts again: lockstep again
    assert ls.wait_reason(20.1) == 'camera'


def test_the_executor_tick_is_waited_for_before_the_camera():
    sim, cam, ls, _ = make_camera()
    sim.server.lockstep_due_ms = 50
    sim.t_ns = 52_000_000
    cam['acks'], cam['pending'] = 1, 52_000_000
    assert ls.wait_reason(0.0) == 'executor'
    sim.server.lockstep_due_ms = 100
    assert ls.wait_reason(0.0) == 'camera'

