"""The executor against a real PX4 SITL (SIH quadrotor): separate processes, real MAVLink.

Each test starts its own PX4 (``run-sih.sh -i N`` from ``$FMP_PX4_SITL``, its own
instance number, see the ``px4_sitl`` fixture) and the executor with
``config/px4_sitl.yaml``; positions are judged from PX4's ground truth (SIH's
HIL_STATE_QUATERNION) with >= 0.5 m tolerance, as PX4's estimate is biased on the ground.
Skipped without ``FMP_PX4_SITL``.
"""

from __future__ import annotations

import math
import signal
import time
from pathlib import Path

import pytest

from fm_planner_ros.runtime import RELAY_NICE, RELAY_RT
from fm_planner_ros.testing import wait_for
from fm_planner_exec import px4
from fm_planner_exec.harness import Observer, executor_command

pytestmark = [pytest.mark.px4, pytest.mark.node, pytest.mark.e2e, pytest.mark.slow]

#: A short path at a height no ground-estimate bias can fake (L-shaped, 4 m).
SHORT_PATH = [(0.0, 0.0, 1.5), (2.0, 0.0, 1.5), (2.0, 2.0, 1.5)]
#: A straight 7 m leg (long enough to kill the executor on the way).
LONG_PATH = [(0.0, 0.0, 1.5), (0.0, 7.0, 1.5)]
RTL = px4.custom_mode(px4.MAIN_AUTO, px4.SUB_AUTO_RTL)
#: RTL returns at 2.5 m (PX4's default climbs to 30 m first: slow, and out of the arena).
LOW_RTL = {'RTL_RETURN_ALT': 2.5, 'RTL_DESCEND_ALT': 2.5}


def _config(name: str) -> Path:
    from ament_index_python.packages import get_package_share_directory
    return Path(get_package_share_directory('fm_planner_exec')) / 'config' / name


def executor_for(sitl, params=None, rate=20.0) -> list[str]:
    """The executor's command line for this PX4 (its port and system id, px4_sitl.yaml)."""
    return executor_command(sitl.offboard_port, rate,
                            {'target_system': sitl.system_id, **(params or {})},
                            _config('px4_sitl.yaml'))


@pytest.fixture
def px4_flight(px4_sitl, processes, rclpy_context):
    """Factory: PX4 SITL + executor (px4_sitl.yaml) + observer; returns (sitl, ex, obs).

    ``estimator``: 'mocap' (emulated OptiTrack, as the QAV250 flies; the default) or
    'gps' (PX4's simulated GPS: its offboard-loss failsafe is RTL).
    """
    made = []

    def start(params=None, px4_params=None, rate=20.0, estimator='mocap'):
        obs = Observer(rclpy_context)
        made.append(obs)
        mocap = estimator == 'mocap'
        sitl = px4_sitl(px4_params, wait=not mocap, mocap_node=obs.node if mocap else None)
        # The executor relays PX4's only position source (mocap): it runs at the relay
        # priority, as the mission and the vehicle run it (starved at normal priority on
        # a busy machine, its setpoints fell to 11 Hz and PX4 failed safe while arming).
        ex = processes.start(executor_for(sitl, params, rate), 'executor',
                             nice=RELAY_NICE, rt_priority=RELAY_RT)
        if mocap:   # PX4 gets ready once the executor forwards the mocap stream
            sitl.wait_ready(120.0, abort=lambda: 'the executor exited'
                            if ex.poll() is not None else '')
        assert wait_for(lambda: obs.state is not None, 30.0), 'no executor/state'
        assert obs.wait_for_subscriber(15.0)
        assert obs.wait_state('IDLE', 30.0), obs.state_names()
        return sitl, ex, obs

    yield start
    # Executors first: a DDS participant leaving while the observer's is destroyed has
    # deadlocked Fast DDS here once.
    processes.stop_all()
    for obs in made:
        obs.close()


def _max_height(sitl, since=0.0) -> float:
    return max((t.position[2] for t in sitl.truth_track(since)), default=-math.inf)


def _truth_summary(sitl) -> str:
    tr = sitl.truth_track()
    if not tr:
        return 'no ground truth received'
    zs = [t.position[2] for t in tr]
    return (f'{len(tr)} truth samples over {tr[-1].time - tr[0].time:.1f} s, last '
            f'{time.monotonic() - tr[-1].time:.1f} s ago, z {min(zs):.2f}..{max(zs):.2f}')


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
    assert _max_height(sitl) > 1.0, _truth_summary(sitl)
    assert wait_for(lambda: not sitl.armed(), 15.0), 'PX4 still armed after LANDED'
    end = sitl.truth().position
    goal = SHORT_PATH[-1]
    # The descent holds the goal; what is left is PX4 SIH's own hold wander on mocap
    # (0.19 m mean, 0.45 m max measured over 30 s, docs/benchmarks/px4_sitl.md) and
    # the estimate; 0.9 m leaves margin for a loaded machine.
    assert math.dist(end[:2], goal[:2]) <= 0.9, end
    assert end[2] < 0.3, end


def _replan_same_goal(obs, sitl, goal, beats: int) -> None:
    """Act as a planner that keeps replanning for ``goal`` from where the vehicle is,
    once per PX4 heartbeat, for ``beats`` heartbeats."""
    for _ in range(beats):
        p = sitl.truth().position
        obs.publish_path([(p[0], p[1], goal[2]), goal])
        assert sitl.wait_beats(1, 10.0), 'PX4 heartbeat lost'


def test_px4_landing_ends_the_flight(px4_flight):
    """LANDED, then the planner replans for the reached goal: PX4 is never armed again."""
    sitl, ex, obs = px4_flight()
    obs.publish_path(SHORT_PATH)
    assert obs.wait_state('LANDED', 150.0), (obs.state_names(), obs.last_state)
    assert wait_for(lambda: not sitl.armed(), 15.0), 'PX4 still armed after LANDED'
    t_landed = time.monotonic()
    _replan_same_goal(obs, sitl, SHORT_PATH[-1], 8)
    assert not any(b.armed for b in sitl.beats(t_landed)), 're-armed after landing'
    assert obs.state == 'LANDED', obs.state_names()


def test_px4_executor_killed_then_restarted_during_and_after_rtl_never_re_arms(
        px4_flight, processes):
    # RTL needs a global position: GPS (on mocap alone PX4 lands instead).
    sitl, ex, obs = px4_flight(px4_params=LOW_RTL, estimator='gps')
    obs.publish_path(LONG_PATH)
    assert obs.wait_state('FOLLOWING', 90.0), obs.state_names()
    assert wait_for(lambda: sitl.truth().position[2] > 1.0, 20.0)
    processes.stop(ex, signal.SIGKILL)
    t_kill = time.monotonic()
    # PX4's offboard-loss failsafe (COM_OF_LOSS_T 1 s, no RC): RTL.
    assert wait_for(lambda: sitl.custom_mode() == RTL, 20.0), px4.mode_name(sitl.custom_mode())
    t_rtl = time.monotonic()
    assert sitl.armed()
    # Restart during RTL: the latched path arrives again, replans keep coming.
    ex2 = processes.start(executor_for(sitl), 'executor-during-rtl')
    assert wait_for(lambda: any(m.state_name == 'IDLE' and t > t_rtl
                                for t, m in list(obs.states)), 30.0), obs.state_names()
    assert sitl.armed(), 'RTL ended before the restarted executor was up (test too slow)'
    t0 = time.monotonic()
    while sitl.armed() and time.monotonic() - t0 < 120.0:
        _replan_same_goal(obs, sitl, LONG_PATH[-1], 1)
    assert not sitl.armed(), 'RTL did not land within 120 s'
    t_disarm = time.monotonic()
    _replan_same_goal(obs, sitl, LONG_PATH[-1], 8)
    modes = {px4.mode_name(b.custom_mode) for b in sitl.beats(t_rtl)}
    assert not any(b.armed for b in sitl.beats(t_disarm)), 're-armed after RTL'
    assert not any(px4.is_offboard(b.custom_mode) and b.armed for b in sitl.beats(t_rtl)), modes
    log2 = processes.log(ex2)
    assert 'sending DO_SET_MODE' not in log2 and 'sending ARM' not in log2, log2[-3000:]
    # Restart after RTL (disarmed on the ground): the latched path is not flown.
    processes.stop(ex2)
    t_stop = time.monotonic()
    ex3 = processes.start(executor_for(sitl), 'executor-after-rtl')
    assert wait_for(lambda: any(m.state_name == 'IDLE' and t > t_stop
                                for t, m in list(obs.states)), 30.0), obs.state_names()
    assert sitl.wait_beats(8, 30.0)
    assert not any(b.armed for b in sitl.beats(t_disarm)), 're-armed after the restart'
    log3 = processes.log(ex3)
    assert 'sending ARM' not in log3 and 'before the executor started' in log3, log3[-3000:]
    print(f'PX4: offboard loss -> RTL {t_rtl - t_kill:.1f} s after SIGKILL; RTL landed and '
          f'disarmed {t_disarm - t_rtl:.1f} s later; modes seen {sorted(modes)}')


def test_px4_sends_refusal_reasons_to_the_executor_link(px4_sitl):
    """PX4 sends STATUSTEXT only on a link where it heard a GCS heartbeat: without it an
    ARM refusal has no reason; with the link's GCS heartbeat the reason arrives."""
    from fm_planner_exec.mavlink_link import MavlinkLink
    sitl = px4_sitl()

    def refused_arm(announce_gcs: bool) -> list[str]:
        link = MavlinkLink(sitl.connection, target_system=sitl.system_id,
                           announce_gcs=announce_gcs).open()
        try:
            assert wait_for(lambda: link.snapshot().heartbeat_time is not None, 20.0)
            assert sitl.wait_beats(2, 10.0)        # PX4 has heard our heartbeats
            t0 = link.clock()
            # OFFBOARD is accepted with no setpoint stream; ARM then is refused.
            link.send_command(px4.CMD_DO_SET_MODE, (1, px4.MAIN_OFFBOARD, 0, 0, 0, 0, 0))
            assert link.wait_ack(px4.CMD_DO_SET_MODE, 5.0, t0).result == px4.RESULT_ACCEPTED
            t1 = link.clock()
            link.send_command(px4.CMD_COMPONENT_ARM_DISARM, (1, 0, 0, 0, 0, 0, 0))
            ack = link.wait_ack(px4.CMD_COMPONENT_ARM_DISARM, 5.0, t1)
            assert ack.result == px4.RESULT_TEMPORARILY_REJECTED, ack
            assert sitl.wait_beats(2, 10.0)        # time for a reason to arrive
            return [s.text for s in link.snapshot().statustexts if s.time >= t1]
        finally:
            link.close()

    assert refused_arm(announce_gcs=False) == []
    texts = refused_arm(announce_gcs=True)
    assert any(t.startswith('Arming denied') for t in texts), texts
    assert not sitl.armed()


def _truth_at(sitl, t: float):
    """The truth sample nearest to monotonic time ``t``."""
    return min(sitl.truth_track(), key=lambda s: abs(s.time - t))


def test_px4_takeoff_at_half_a_metre_is_relative_to_the_ground(px4_flight):
    """At the paper's 0.5 m: FOLLOWING starts only once the vehicle is really 0.5 m up
    (PX4's ground z estimate is off by up to +-0.7 m per boot), and the path is flown at
    0.5 m above the ground, judged from PX4's ground truth."""
    sitl, ex, obs = px4_flight()
    path = [(x, y, 0.5) for x, y, _ in SHORT_PATH]
    obs.publish_path(path)
    assert obs.wait_state('LANDING', 150.0), (obs.state_names(), obs.last_state)
    assert 'ABORTED' not in obs.state_names(), obs.state_names()
    with obs.lock:
        states = list(obs.states)
    t_follow = next(t for t, m in states if m.state_name == 'FOLLOWING')
    t_land = next(t for t, m in states if m.state_name == 'LANDING')
    z_start = _truth_at(sitl, t_follow).position[2]
    assert z_start == pytest.approx(0.5, abs=0.2), _truth_summary(sitl)
    flown = [s.position[2] for s in sitl.truth_track(t_follow) if s.time <= t_land]
    assert min(flown) > 0.25 and max(flown) < 0.8, (min(flown), max(flown))
    print(f'PX4 0.5 m takeoff: truth z {z_start:.2f} m at FOLLOWING, {min(flown):.2f}..'
          f'{max(flown):.2f} m while following')


def test_px4_executor_started_before_px4_waits_then_flies(px4_sitl, processes, rclpy_context):
    sitl = px4_sitl(launch=False)           # its instance (ports) reserved, not started
    processes.start(executor_for(sitl), 'executor')
    obs = Observer(rclpy_context)
    try:
        assert wait_for(lambda: obs.state is not None, 30.0), 'no executor/state'
        assert obs.state == 'CONNECTING'
        assert obs.wait_for_subscriber(15.0)
        sitl.start()
        sitl.wait_ready(120.0)
        assert obs.wait_state('IDLE', 30.0), obs.state_names()
        obs.publish_path(SHORT_PATH)
        assert obs.wait_state('LANDED', 150.0), (obs.state_names(), obs.last_state)
        assert _max_height(sitl) > 1.0, _truth_summary(sitl)
    finally:
        processes.stop_all()
        obs.close()


def test_px4_pilot_mode_change_is_not_fought(px4_flight):
    """A GCS switches PX4 to AUTO.LOITER mid-path: the executor stops commanding (ABORTED),
    PX4 stays in LOITER, hovering; a replan for the same goal does not take it back."""
    from fm_planner_sim.testing import MavClient
    from fm_planner_ros.testing import free_udp_port
    # AUTO.LOITER needs a global position: on mocap alone PX4 ACKs it but stays put.
    sitl, ex, obs = px4_flight(estimator='gps')
    obs.publish_path(LONG_PATH)
    assert obs.wait_state('FOLLOWING', 90.0), obs.state_names()
    assert wait_for(lambda: sitl.truth().position[2] > 1.0, 20.0)
    gcs = MavClient(free_udp_port(), vehicle=('127.0.0.1', 18570 + sitl.instance))
    try:
        loiter = px4.custom_mode(px4.MAIN_AUTO, px4.SUB_AUTO_LOITER)
        ack = gcs.command(px4.CMD_DO_SET_MODE, 1, px4.MAIN_AUTO, px4.SUB_AUTO_LOITER,
                          target_system=sitl.system_id)
        assert ack is not None and ack.result == px4.RESULT_ACCEPTED, ack
        assert obs.wait_state('ABORTED', 15.0), obs.state_names()
        t_abort = time.monotonic()
        _replan_same_goal(obs, sitl, LONG_PATH[-1], 5)
        beats = sitl.beats(t_abort)
        assert beats and all(b.custom_mode == loiter and b.armed for b in beats), \
            [px4.mode_name(b.custom_mode) for b in beats]
        # Hovering, not landing (the beats above say LOITER, not LAND). The loiter holds
        # PX4's own altitude estimate, which on GPS and baro lies off the truth by up to
        # half a metre (the true altitude was 0.968 m after a switch at about 1.5 m).
        z = sitl.truth().position[2]
        assert sitl.wait_beats(2, 10.0), 'PX4 heartbeat lost'
        assert z > 0.6 and sitl.truth().position[2] > 0.6, (z, sitl.truth().position[2])
        assert obs.state == 'ABORTED'
        # The pilot lands it.
        ack = gcs.command(px4.CMD_NAV_LAND, 0, 0, 0, math.nan, math.nan, math.nan, math.nan,
                          target_system=sitl.system_id)
        assert ack is not None and ack.result == px4.RESULT_ACCEPTED, ack
        assert wait_for(lambda: not sitl.armed(), 60.0)
    finally:
        gcs.close()


@pytest.mark.parametrize('scenario', ['s1', 's2'])
def test_px4_mission_planner_known_obstacles(scenario, px4_sitl, processes, rclpy_context):
    """S1 / S2 on PX4 (on emulated mocap): planner (A*) with the scenario's obstacles as
    known obstacles, executor, PX4. Issue 15's criterion from PX4's ground truth: landed within 1 m of the goal, the
    body (0.2 m) never touched a box, and no relaunch after the landing (the planner is
    left running and replanning)."""
    from ament_index_python.packages import get_package_share_directory
    from geometry_msgs.msg import PoseStamped
    from rclpy.qos import QoSProfile, ReliabilityPolicy
    from fm_planner_core.geometry import CollisionChecker
    from fm_planner_core.scenarios import load_scenario
    from fm_planner_ros.testing import executable
    from fm_planner_ros.conversions import obstacles_to_msg
    from fm_planner_msgs.msg import ObstacleArray

    sc = load_scenario(scenario)
    b = sc.bounds
    origin = (sc.start[0], sc.start[1], 0.0)          # PX4 boots at the scenario start
    obs = Observer(rclpy_context)
    sitl = px4_sitl(origin_enu=origin, wait=False, mocap_node=obs.node)
    processes.start(executor_for(sitl, {
        'local_origin_enu': f'[{origin[0]}, {origin[1]}, {origin[2]}]',
        'geofence.x': f'[{b.xmin - 0.5}, {b.xmax + 0.5}]',
        'geofence.y': f'[{b.ymin - 0.5}, {b.ymax + 0.5}]'}), 'executor')
    planner_yaml = Path(get_package_share_directory('fm_planner_server')) / 'config' / 'planner.yaml'
    processes.start([executable('fm_planner_server', 'planner'), '--ros-args', '--params-file',
                     planner_yaml, '-p', 'default_planner:=astar', '-p', 'planners:=[astar]'],
                    'planner')
    reliable = QoSProfile(depth=5, reliability=ReliabilityPolicy.RELIABLE)
    obstacles_pub = obs.node.create_publisher(ObstacleArray, 'obstacles', reliable)
    goal_pub = obs.node.create_publisher(PoseStamped, 'goal_pose', reliable)
    try:
        sitl.wait_ready(120.0)
        assert obs.wait_state('IDLE', 60.0), obs.state_names()
        assert wait_for(lambda: goal_pub.get_subscription_count() > 0
                        and obstacles_pub.get_subscription_count() > 0, 60.0), 'no planner'
        obstacles_pub.publish(obstacles_to_msg(sc.obstacles))
        assert sitl.wait_beats(1, 10.0)
        goal = PoseStamped()
        goal.header.frame_id = 'map'
        goal.pose.position.x, goal.pose.position.y, goal.pose.position.z = sc.goal
        goal.pose.orientation.w = 1.0
        goal_pub.publish(goal)
        t0 = last_goal = time.monotonic()
        while obs.state != 'LANDED' and time.monotonic() - t0 < 240.0:
            obstacles_pub.publish(obstacles_to_msg(sc.obstacles))   # as a detector would
            if obs.state == 'IDLE' and time.monotonic() - last_goal > 5.0:
                # A goal sent before the planner's reader matched our writer is lost (our
                # subscription count is no proof of that; CI lost one): send it again, as
                # the mission does.
                goal_pub.publish(goal)
                last_goal = time.monotonic()
            assert sitl.wait_beats(1, 10.0), 'PX4 heartbeat lost'
            assert obs.state not in ('ABORTED', 'ERROR'), obs.state_names()
        assert obs.state == 'LANDED', (obs.state_names(), obs.last_state)
        t_landed = time.monotonic()
        assert wait_for(lambda: not sitl.armed(), 15.0)
        t_disarm = time.monotonic()
        for _ in range(8):                           # the planner keeps running
            obstacles_pub.publish(obstacles_to_msg(sc.obstacles))
            assert sitl.wait_beats(1, 10.0)
        assert not any(b.armed for b in sitl.beats(t_disarm)), 'relaunched after landing'
        flown = [s.position for s in sitl.truth_track(t0) if s.time <= t_landed]
        airborne = [p for p in flown if p[2] > 0.3]
        assert airborne, _truth_summary(sitl)
        touch = CollisionChecker(sc.obstacles, None, 0.0)
        min_clear = min(touch.point_clearance(p) for p in airborne)
        end = sitl.truth().position
        landing_error = math.dist(end[:2], sc.goal[:2])
        print(f'PX4 {scenario.upper()}: flight {t_landed - t0:.1f} s, min truth clearance {min_clear:.2f} m, '
              f'landing error {landing_error:.2f} m, {len(airborne)} truth samples airborne')
        assert landing_error <= 1.0, end
        assert min_clear >= 0.2, min_clear
    finally:
        processes.stop_all()
        obs.close()


def test_px4_geofence_breach_stops_and_holds_inside(px4_flight):
    """A dash at 2 m/s to a goal 0.05 m inside the (body-shrunk) fence: PX4 overshoots it.
    With no breach margin the executor must catch the overshoot: stop following, hold
    inside; the true position never gets more than 0.5 m past the real fence (3.5 m;
    measured 3.71 and 3.81 m in the first two runs: PX4's ~1 s lag at 2 m/s)."""
    sitl, ex, obs = px4_flight({'fence_breach_margin': 0.0, 'cruise_speed': 2.0,
                                'max_accel': 2.0, 'land_at_goal': False})
    # geofence.x [-3.5, 3.5] shrunk by the 0.2 m body: 3.3.
    obs.publish_path([(0.0, 0.0, 1.5), (3.25, 0.0, 1.5)])
    assert obs.wait_state('HOLDING', 120.0), (obs.state_names(), obs.last_state)
    t_hold = time.monotonic()
    assert sitl.wait_beats(6, 15.0)                     # let the hold settle
    with obs.lock:
        details = [m.hold_reason for t, m in obs.states if m.hold_reason]
    xs = [s.position[0] for s in sitl.truth_track()]
    print(f'PX4 geofence dash: max true x {max(xs):.2f} m; breach held: '
          f'{any(d.startswith("geofence") for d in details)}')
    assert max(xs) <= 3.5 + 0.5, max(xs)
    # Holding inside the fence at the end (the breach hold is 0.1 m inside 3.3).
    assert _truth_at(sitl, time.monotonic()).position[0] <= 3.3 + 0.25
    assert obs.state == 'HOLDING' and t_hold > 0
