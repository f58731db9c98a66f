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


def test_a_planned_path_holds_the_clock_at_real_time_until_the_vehicle_takes_it():
    """Lockstep: from a planned path (not empty) until the first setpoint is accepted,
    for at most PATH_TAKE_WALL_S of wall time, the simulator runs at real time (the
    path's way to a just-started executor takes wall time; at the speed cap it aged
    past max_path_age)."""
    from types import SimpleNamespace
    from fm_planner_sim.vehicle import PATH_TAKE_WALL_S, RosBridge
    model = SimpleNamespace(setpoints_accepted=0)
    ros = SimpleNamespace(path_at=None, sim=SimpleNamespace(model=model))
    waiting = lambda now: RosBridge.path_not_taken(ros, now)   # noqa: E731
    assert not waiting(10.0)                       # no path (or an empty one)
    ros.path_at = 10.0
    assert waiting(10.5)
    assert not waiting(10.0 + PATH_TAKE_WALL_S)    # refused or lost: the cap again
    model.setpoints_accepted = 3
    assert not waiting(10.5)                       # taken: flying


def test_a_goal_holds_the_clock_at_real_time_until_its_path_comes():
    """Lockstep: from a goal until a path comes (or the vehicle takes setpoints), for at
    most PATH_TAKE_WALL_S of wall time, the simulator runs at real time: a planner still
    waiting for the vehicle's pose is not busy yet, and at the speed cap the runner sent
    the goal again before the first plan (two plans for one goal)."""
    from fm_planner_sim.vehicle import PATH_TAKE_WALL_S, RosBridge
    model = SimpleNamespace(setpoints_accepted=0)
    ros = SimpleNamespace(goal_at=None, answered_at=None, sim=SimpleNamespace(model=model))
    awaited = lambda now: RosBridge.plan_awaited(ros, now)   # noqa: E731
    assert not awaited(10.0)                        # no goal yet: the idle rules apply
    ros.goal_at = 10.0
    assert awaited(10.5)
    assert not awaited(10.0 + PATH_TAKE_WALL_S)     # no answer: the cap again
    ros.answered_at = 10.6
    assert not awaited(10.7)     # answered (a path, or "no path": its retries hold busy)
    ros.goal_at = 11.0
    assert awaited(11.1)                            # a new goal waits for its own answer
    ros.answered_at, model.setpoints_accepted = 11.2, 3
    assert not awaited(11.3)                        # flying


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
