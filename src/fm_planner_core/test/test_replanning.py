"""ReplanPolicy on synthetic timelines: no ROS, an injected clock."""

import pytest

from fm_planner_core.geometry import Bounds, Box
from fm_planner_core.replanning import (Action, ReplanConfig, ReplanPolicy, closest_segment,
                                        remaining_violation)


class Clock:
    def __init__(self, t=100.0):
        self.t = t

    def __call__(self):
        return self.t


#: A straight path along +y at z = 0.5, flown from (0, -6) to (0, 6).
PATH = [(0.0, float(y), 0.5) for y in range(-6, 7)]
GOAL = PATH[-1]


def policy(**kw):
    clock = Clock()
    p = ReplanPolicy(ReplanConfig(bounds=Bounds(), **kw), clock)
    p.set_goal(GOAL)
    assert p.plan_done(True, PATH, replan=False).action == Action.KEEP
    return p, clock


def test_closest_segment():
    assert closest_segment(PATH, (0.1, -5.6, 0.5)) == 0
    assert closest_segment(PATH, (0.3, 2.4, 0.5)) == 8
    assert closest_segment([(0, 0, 0)], (1, 1, 1)) == 0


def test_clear_path_is_kept():
    p, _ = policy()
    assert p.assess((0.0, -5.0, 0.5), []).action == Action.KEEP
    far = [Box((2.5, 0.0, 0.5), (0.5, 0.5, 1.0))]
    assert p.assess((0.0, -5.0, 0.5), far).action == Action.KEEP


def test_late_obstacle_ahead_replans_now_and_far_one_is_rate_limited():
    p, clock = policy(replan_min_interval=1.0, urgent_distance=2.5, urgent_interval=0.2)
    p.last_replan = clock.t - 0.5          # a replan half a second ago
    near = [Box((0.0, -3.0, 0.5), (1.0, 1.0, 1.0), id='near')]
    d = p.assess((0.0, -5.0, 0.5), near)   # blocked 1.5 m ahead: urgent, interval 0.2 s
    assert d.action == Action.REPLAN_NOW and 'near' in d.reason
    p.last_replan = clock.t - 0.1
    d = p.assess((0.0, -5.0, 0.5), near)
    assert d.action == Action.REPLAN_LATER and d.due == pytest.approx(clock.t + 0.1)
    far = [Box((0.0, 3.0, 0.5), (1.0, 1.0, 1.0), id='far')]
    p.last_replan = clock.t - 0.5
    d = p.assess((0.0, -5.0, 0.5), far)    # 7.5 m ahead: waits the full interval
    assert d.action == Action.REPLAN_LATER and d.due == pytest.approx(clock.t + 0.5)
    clock.t += 0.6
    assert p.poll((0.0, -5.0, 0.5)).action == Action.REPLAN_NOW


def test_obstacle_behind_the_vehicle_is_ignored():
    p, _ = policy()
    behind = [Box((0.0, -5.0, 0.5), (1.0, 1.0, 1.0))]
    assert p.assess((0.0, -1.0, 0.5), behind).action == Action.KEEP
    assert remaining_violation(PATH, (0.0, -1.0, 0.5), behind, p.config) is None


def test_detection_jitter_within_the_tolerance_does_not_replan():
    p, _ = policy(replan_tolerance=0.1)
    # The path passes 0.65 m from this box: inside 0.7, outside 0.7 - 0.1.
    jitter = [Box((1.15, 0.0, 0.5), (1.0, 1.0, 1.0))]
    assert p.assess((0.0, -5.0, 0.5), jitter).action == Action.KEEP
    closer = [Box((1.05, 0.0, 0.5), (1.0, 1.0, 1.0))]   # 0.55 m: invalid
    assert p.assess((0.0, -5.0, 0.5), closer).action in (Action.REPLAN_NOW,
                                                          Action.REPLAN_LATER)


def test_vehicle_inside_the_margin_escapes_then_reduces_then_holds():
    p, _ = policy(escape_distance=2.0, min_replan_clearance=0.35)
    vehicle = (0.0, 0.0, 0.5)
    late = [Box((0.0, 1.0, 0.5), (1.0, 1.0, 1.0), id='late')]   # 0.5 m ahead of the face
    d = p.recovery(vehicle, late)
    assert d.action == Action.ESCAPE and d.point is not None
    d2 = p.recovery(vehicle, late, tried=[Action.ESCAPE])
    assert d2.action == Action.REDUCED and d2.clearance == pytest.approx(0.48, abs=1e-6)
    d3 = p.recovery(vehicle, late, tried=[Action.ESCAPE, Action.REDUCED])
    assert d3.action == Action.HOLD
    # Closer than min_replan_clearance: no reduced plan.
    tight = [Box((0.0, 0.8, 0.5), (1.0, 1.0, 1.0))]
    assert p.recovery(vehicle, tight, tried=[Action.ESCAPE]).action == Action.HOLD


def test_failed_replan_holds_once_then_retries():
    p, clock = policy(replan_min_interval=1.0)
    d = p.plan_done(False, [], replan=True)
    assert d.action == Action.HOLD
    assert p.plan_done(False, [], replan=True).action == Action.KEEP   # already holding
    assert p.poll((0.0, -5.0, 0.5)).action == Action.REPLAN_LATER
    clock.t += 1.01
    assert p.poll((0.0, -5.0, 0.5)).action == Action.REPLAN_NOW
    assert p.plan_done(True, PATH, replan=True).action == Action.KEEP
    assert not p.holding and not p.pending


def test_goal_reached_horizontally_even_when_landed():
    p, _ = policy(goal_tolerance=0.3)
    # On the ground at the goal (z = 0, 0.5 m below the goal): reached.
    assert p.assess((0.1, 5.9, 0.0), []).action == Action.GOAL_REACHED
    p.clear_goal()
    assert p.assess((0.0, 0.0, 0.5), []).action == Action.GOAL_ABANDONED


def test_a_vehicle_taking_off_below_the_floor_margin_keeps_its_path():
    """The envelope is an obstacle too, but like a late obstacle's margin: a vehicle
    still below the floor's body clearance (taking off) may climb on its leg; only a
    leg that sinks nearer the floor, or a path that does, is a violation."""
    p, _ = policy()
    for z in (0.0, 0.05, 0.19):
        assert p.assess((0.0, -5.9, z), []).action == Action.KEEP, z
        assert remaining_violation(PATH, (0.0, -5.9, z), [], p.config) is None
    low = [(0.0, -6.0, 0.5), (0.0, 0.0, 0.1), (0.0, 6.0, 0.5)]   # dips to 0.1 m
    hit = remaining_violation(low, (0.0, -5.9, 0.05), [], p.config)
    assert hit is not None and hit[0].kind == 'out_of_bounds'
    sinking = [(0.0, -6.0, 0.5), (0.0, -5.0, 0.02), (0.0, 6.0, 0.5)]
    hit = remaining_violation(sinking, (0.0, -5.9, 0.05), [], p.config)
    assert hit is not None and hit[0].kind == 'out_of_bounds'
