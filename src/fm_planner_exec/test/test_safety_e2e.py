"""Executor safety over real DDS against the embedded simulator (separate processes).

The test plays the planner and the detector: it publishes ``planned_path`` and
``obstacles`` itself, so it can be as slow as it likes and publish an obstacle late. The
simulator's ground truth (``sim/pose``, ``sim/report``) judges.
"""

import math
import os
import sys
import threading
import time

import pytest

from fm_planner_core.geometry import CollisionChecker
from fm_planner_core.scenarios import load_scenario
from fm_planner_ros.testing import free_udp_port, wait_for
from fm_planner_exec.harness import Observer, executor_command, sim_command

pytestmark = [pytest.mark.node, pytest.mark.e2e]

BODY = 0.2          # vehicle radius [m]: the simulator's contact distance


@pytest.fixture
def flight(processes, rclpy_context):
    made = []

    def start(scenario='s2', params=None):
        sp, lp = free_udp_port(), free_udp_port()
        sim = processes.start(sim_command(sp, lp, scenario, 1.0), 'sim')
        ex = processes.start(executor_command(sp, 20.0, params), 'executor')
        obs = Observer(rclpy_context)
        made.append(obs)
        assert wait_for(lambda: obs.state is not None, 20.0), 'no executor/state'
        assert obs.wait_for_subscriber(10.0)
        assert wait_for(lambda: obs.obstacle_pub.get_subscription_count() > 0, 10.0)
        return obs, sim, ex

    yield start
    for obs in made:
        obs.close()


def _surface(box, p):
    return CollisionChecker([box], None, 0.0).point_clearance(p)


def _slow_planner(start, goal, obstacles):
    """A* from where the vehicle holds; like the planner node, with the clearance the
    vehicle still has when it stopped inside the 0.7 m zone."""
    from fm_planner_core.planning import PlanningProblem, create_planner, run_planner
    here = CollisionChecker(obstacles, None, 0.0).point_clearance(start)
    problem = PlanningProblem(tuple(start), tuple(goal), tuple(obstacles),
                              load_scenario('s2').bounds, min(0.7, here - 0.05), 'surface',
                              0.5)
    res = run_planner(create_planner('astar'), problem, timeout=10.0)
    assert res.ok, res.message
    return [tuple(p) for p in res.path]


@pytest.mark.parametrize('hog', [False, pytest.param(True, marks=pytest.mark.slow)])
def test_late_obstacle_with_a_slow_planner_brakes_and_never_touches_it(flight, processes,
                                                                      hog):
    """S2 as in the field report: the path was planned through unseen space and runs
    into o3; o3 is seen late; the planner takes 3 s to answer. The executor must stop
    first (within a control period of the message), hold short of o3, then fly the
    replacement; the simulator's ground truth says how close the body ever came. With
    ``hog``, two busy loops saturate both cores of the dev machine throughout."""
    sc = load_scenario('s2')
    o1, o2, o3 = sc.obstacles
    if hog:
        for k in range(os.cpu_count() or 2):
            processes.start([sys.executable, '-c', 'while True: pass'], f'hog{k}')
    obs, sim, ex = flight('s2')
    assert obs.wait_state('IDLE', 15.0), obs.state_names()
    obs.publish_obstacles([o1, o2])
    straight = [sc.start, sc.goal]          # through o3: planned without seeing it
    assert not CollisionChecker([o3], None, BODY).path_free(straight)
    obs.publish_path(straight)
    assert obs.wait_state('FOLLOWING', 30.0), obs.state_names()
    # o3 comes into view when the vehicle is 4.8 m from it (the demo's number).
    assert wait_for(lambda: obs.sim_pose() is not None
                    and _surface(o3, obs.sim_pose()) < 4.8, 40.0)
    t_seen = time.monotonic()
    obs.publish_obstacles([o1, o2, o3])
    assert obs.wait_state('HOLDING', 5.0), obs.state_names()
    latency = time.monotonic() - t_seen
    st = obs.last_state
    assert st.hold_reason.startswith('safety stop:') and 'o3' in st.hold_reason, st
    print(f'obstacle message -> HOLDING seen: {latency * 1e3:.0f} ms (hog: {hog})')
    # The slow planner answers 3 s later, from where the vehicle is then.
    time.sleep(3.0)
    here = obs.sim_pose()
    assert obs.state == 'HOLDING'
    path = _slow_planner(here, sc.goal, [o1, o2, o3])
    obs.publish_path(path)
    assert obs.wait_state('FOLLOWING', 10.0), obs.state_names()
    assert obs.wait_state('LANDED', 90.0), (obs.state_names(), obs.last_state)
    assert wait_for(obs.arrived, 5.0), obs.report()
    assert not obs.collided(), obs.report().detail
    track = obs.sim_track()
    closest = min(_surface(o3, p) for p in track)
    print(f'closest approach to o3 (ground truth, surface to centre): {closest:.2f} m')
    assert closest > BODY, closest
    # The safety stop kept the clearance zone (less the tolerance) with margin to spare.
    assert closest >= 0.5, closest
    assert 'Traceback' not in processes.log(ex)


def test_no_replacement_holds_looks_around_then_lands_with_the_reason(flight, processes):
    """The planner never answers (infinitely slow): hold short, yaw to look, and after
    max_hold_time land with the reason."""
    sc = load_scenario('s2')
    o1, o2, o3 = sc.obstacles
    obs, sim, ex = flight('s2', {'max_hold_time': 8.0})
    assert obs.wait_state('IDLE', 15.0), obs.state_names()
    obs.publish_obstacles([o1, o2])
    obs.publish_path([sc.start, sc.goal])
    assert obs.wait_state('FOLLOWING', 30.0), obs.state_names()
    assert wait_for(lambda: obs.sim_pose() is not None
                    and _surface(o3, obs.sim_pose()) < 3.5, 40.0)
    obs.publish_obstacles([o1, o2, o3])
    assert obs.wait_state('HOLDING', 5.0), obs.state_names()
    assert obs.wait_state('LANDED', 40.0), (obs.state_names(), obs.last_state)
    st = obs.last_state
    assert st.gave_up and 'no safe path for' in st.hold_reason, st
    assert not obs.collided()
    assert min(_surface(o3, p) for p in obs.sim_track()) > 0.5
    log = processes.log(ex)
    assert 'max_hold_time' in log and 'Traceback' not in log


def test_stale_perception_stops_the_vehicle(flight, processes):
    """Camera perception: obstacle messages stop arriving mid-flight -> slow to a stop."""
    obs, sim, ex = flight('s1', {'perception': 'camera', 'perception_timeout': 1.0})
    assert obs.wait_state('IDLE', 15.0), obs.state_names()
    stop = threading.Event()

    def detector():                      # an empty, frame-rate obstacle stream
        while not stop.is_set():
            obs.publish_obstacles([])
            time.sleep(0.1)
    th = threading.Thread(target=detector, daemon=True)
    th.start()
    try:
        # Facing the path (the sim boots facing +x; S1's detour first heads +x-ish).
        path = [(0.0, 6.0, 0.5), (1.4, -0.7, 0.5), (1.4, -6.7, 0.5), (0.0, -7.0, 0.5)]
        obs.publish_path(path)
        assert obs.wait_state('FOLLOWING', 30.0), obs.state_names()
        assert wait_for(lambda: obs.last_state.speed_bound > 0.5, 20.0), obs.last_state
        assert wait_for(lambda: obs.sim_pose()[1] < 3.0, 30.0)
    finally:
        stop.set()
        th.join()
    assert wait_for(lambda: obs.last_state.speed_bound < 0.05, 5.0), obs.last_state
    time.sleep(4.0)                      # braked by now
    p0 = obs.sim_pose()
    time.sleep(2.0)
    assert math.dist(p0, obs.sim_pose()) < 0.1             # stopped
    assert obs.state == 'FOLLOWING'                        # the path is still valid
    assert not obs.collided()


def test_restarted_executor_ignores_the_latched_path(processes, rclpy_context):
    """planned_path is latched: an executor started after it was published must not
    fly it; nor a path for another goal than the latest goal_pose."""
    sp, lp = free_udp_port(), free_udp_port()
    obs = Observer(rclpy_context)
    try:
        obs.publish_path([(0.0, 6.0, 0.5), (0.0, 3.0, 0.5)])     # before the executor
        processes.start(sim_command(sp, lp, 's1', 1.0), 'sim')
        ex = processes.start(executor_command(sp, 20.0, {'max_path_age': 1.0}), 'executor')
        t_ex = time.monotonic()
        assert wait_for(lambda: 'path ignored' in processes.log(ex), 30.0), processes.log(ex)
        assert 'before the executor started' in processes.log(ex)
        assert obs.wait_state('IDLE', 20.0), obs.state_names()
        time.sleep(1.0)
        assert obs.state == 'IDLE' and not obs.last_state.armed
        # A goal, then a path ending elsewhere: ignored too.
        assert wait_for(lambda: obs.goal_pub.get_subscription_count() > 0, 10.0)
        obs.publish_goal((0.0, -7.0, 0.5))
        time.sleep(0.5)
        obs.publish_path([(0.0, 6.0, 0.5), (0.0, 3.0, 0.5)])
        assert wait_for(lambda: 'WRONG_GOAL' in processes.log(ex), 10.0), processes.log(ex)
        time.sleep(1.0)
        assert obs.state == 'IDLE'
        # A path older than max_path_age (stamped after the executor started) as well.
        time.sleep(max(0.0, t_ex + 4.0 - time.monotonic()))
        old = obs.node.get_clock().now().to_msg()
        old.sec -= 2
        obs.publish_path([(0.0, 6.0, 0.5), (0.0, -7.0, 0.5)], stamp=old)
        assert wait_for(lambda: 'old at receipt' in processes.log(ex), 10.0)
        time.sleep(1.0)
        assert obs.state == 'IDLE'
        # A fresh path to the goal flies.
        obs.publish_path([(0.0, 6.0, 0.5), (1.4, -0.7, 0.5), (1.4, -6.7, 0.5),
                          (0.0, -7.0, 0.5)])
        assert obs.wait_state('FOLLOWING', 30.0), obs.state_names()
        assert processes.stop(ex) == 0
    finally:
        obs.close()
