"""The executor against a real PX4 SITL (SIH quadrotor): separate processes, real MAVLink.

Each test starts its own PX4 (``run-sih.sh -i N`` from ``$FMP_PX4_SITL``, its own
instance number, see the ``px4_sitl`` fixture) and the executor with
``config/px4_sitl.yaml``; positions are judged from PX4's ground truth (SIH's
HIL_STATE_QUATERNION) with >= 0.5 m tolerance, as PX4's estimate is biased on the ground.
Skipped without ``FMP_PX4_SITL``.
"""

from __future__ import annotations

import math
from pathlib import Path

import pytest

from fm_planner_core.testing import wait_for
from fm_planner_exec.harness import Observer, executor_command

pytestmark = [pytest.mark.px4, pytest.mark.node, pytest.mark.e2e, pytest.mark.slow]

#: A short path at a height no ground-estimate bias can fake (L-shaped, 4 m).
SHORT_PATH = [(0.0, 0.0, 1.5), (2.0, 0.0, 1.5), (2.0, 2.0, 1.5)]


def _config(name: str) -> Path:
    from ament_index_python.packages import get_package_share_directory
    return Path(get_package_share_directory('fm_planner_exec')) / 'config' / name


@pytest.fixture
def px4_flight(px4_sitl, processes, rclpy_context):
    """Factory: PX4 SITL + executor (px4_sitl.yaml) + observer; returns (sitl, ex, obs)."""
    made = []

    def start(params=None, px4_params=None, rate=20.0):
        sitl = px4_sitl(px4_params)
        ex = processes.start(executor_command(
            sitl.offboard_port, rate, {'target_system': sitl.system_id, **(params or {})},
            _config('px4_sitl.yaml')), 'executor')
        obs = Observer(rclpy_context)
        made.append(obs)
        assert wait_for(lambda: obs.state is not None, 30.0), 'no executor/state'
        assert obs.wait_for_subscriber(15.0)
        assert obs.wait_state('IDLE', 30.0), obs.state_names()
        return sitl, ex, obs

    yield start
    for obs in made:
        obs.close()


def _max_height(sitl, since=0.0) -> float:
    return max((t.position[2] for t in sitl.truth_track(since)), default=-math.inf)


def test_px4_takeoff_follow_short_path_land(px4_flight):
    sitl, ex, obs = px4_flight()
    obs.publish_path(SHORT_PATH)
    assert obs.wait_state('LANDED', 150.0), (obs.state_names(), obs.last_state)
    names = obs.state_names()
    for s in ('PRE_STREAM', 'ARMING', 'TAKEOFF', 'FOLLOWING', 'LANDING', 'LANDED'):
        assert s in names, names
    assert names.index('ARMING') < names.index('TAKEOFF') < names.index('FOLLOWING') \
        < names.index('LANDING') < names.index('LANDED'), names
    assert 'ERROR' not in names and 'ABORTED' not in names, names
    # Really flew (truth, not the estimate), landed at the goal and disarmed.
    assert _max_height(sitl) > 1.0, _max_height(sitl)
    assert wait_for(lambda: not sitl.armed(), 15.0), 'PX4 still armed after LANDED'
    end = sitl.truth().position
    goal = SHORT_PATH[-1]
    # goal_tolerance (0.5 m in px4_sitl.yaml) + what the estimate and the descent add
    # (measured 0.55 m: the follower overshoots on PX4, issue 15 item 4).
    assert math.dist(end[:2], goal[:2]) <= 0.9, end
    assert end[2] < 0.3, end
