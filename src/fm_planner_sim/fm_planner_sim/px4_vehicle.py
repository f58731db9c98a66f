"""``ros2 run fm_planner_sim px4_vehicle``: a real PX4 SITL as the mission's vehicle.

The drop-in replacement of the embedded ``vehicle`` for a real autopilot. It starts PX4
SITL (SIH quadrotor, :class:`~fm_planner_sim.px4_sitl.Px4Sitl`, found through
``$FMP_PX4_SITL`` or ``--px4``), and from PX4's own ground truth (SIH's
HIL_STATE_QUATERNION) publishes what the embedded simulator publishes:

* ``sim/pose`` (PoseStamped, map ENU): the true pose, which the synthetic camera renders
  from;
* ``sim/obstacles`` (latched): the scenario's true boxes;
* ``sim/report`` (latched MissionReport): the ground-truth judgement (collision with a
  true box within the body radius, arrival, flown length, clearance), published from
  the moment PX4 is ready for takeoff (the mission runner waits for it);

and, with ``--estimator mocap`` (the default), ``mocap/pose``: an emulated OptiTrack
stream (the truth, optionally with noise) that the executor forwards to PX4 as
VISION_POSITION_ESTIMATE, exactly as on the paper's QAV250; PX4 is then configured to
fuse it instead of GPS (:data:`~fm_planner_sim.px4_sitl.MOCAP_PARAMS`). With
``--estimator gps`` PX4 flies on its simulated GPS, baro and magnetometer.

The map position of PX4's spawn point is the scenario start (x, y, 0); the executor's
``local_origin_enu`` must be the same (``mission --autopilot px4-sitl`` sets both).
MAVLink: PX4 instance N sends the executor link to UDP 14540+N, system id N+1.
"""

from __future__ import annotations

import argparse
import math
import random
import signal
import sys
import threading
import time
from typing import Optional

from fm_planner_core.scenarios import load_scenario

from .ground_truth import GroundTruth
from .px4_sitl import MOCAP_PARAMS, Px4Sitl, Truth
from .vehicle import (default_config_path, load_config, obstacle_array_msg, pose_msg,
                      report_msg, split_ros_args)


#: How far below its boot height PX4 SIH's true z may read on the ground [m]: after a
#: landing it read up to 0.41 m below (measured); the floor is no wall to judge by.
FLOOR_SLACK = 0.6


def judged_bounds(bounds):
    """The scenario bounds as walls for judging a PX4 flight: the floor lowered by
    :data:`FLOOR_SLACK` (leaving x, y or the ceiling still counts)."""
    import dataclasses
    return dataclasses.replace(bounds, zmin=bounds.zmin - FLOOR_SLACK)


def px4_judge(scenario, section, arrival_tolerance: float) -> GroundTruth:
    """How a flight on PX4 SITL is judged (this node's ``sim/report``, ``bench_px4``):
    the simulator config's ``ground_truth`` ``section`` against ``scenario`` with the
    floor lowered (:func:`judged_bounds`), arrived within ``arrival_tolerance`` [m]."""
    return GroundTruth.from_config(section, scenario, bounds=judged_bounds(scenario.bounds),
                                   arrival_tolerance=float(arrival_tolerance))


class MocapEmulator:
    """Motion capture from ground truth: the true pose plus seeded white noise [m].

    OptiTrack's position noise is sub-millimetre; ``noise_std`` lets a test make it worse.
    """

    def __init__(self, noise_std: float = 0.0, seed: int = 0):
        if not (math.isfinite(noise_std) and noise_std >= 0.0):
            raise ValueError(f'noise_std must be >= 0, got {noise_std}')
        self.noise_std = float(noise_std)
        self._rng = random.Random(seed)

    def measure(self, truth: Truth) -> tuple[tuple[float, float, float], tuple]:
        p = truth.position
        if self.noise_std > 0.0:
            p = tuple(v + self._rng.gauss(0.0, self.noise_std) for v in p)
        return p, truth.attitude


class TruthPublisher:
    """Publishes PX4's ground truth on ``sim/pose`` (and ``mocap/pose``) from a node.

    Used by the ``px4_vehicle`` node and by the PX4 tests' fixture (one implementation
    of "what the vehicle's truth looks like on ROS").
    """

    def __init__(self, node, frame: str = 'map', pose_rate_hz: float = 50.0,
                 mocap: Optional[MocapEmulator] = None):
        from geometry_msgs.msg import PoseStamped
        from rclpy.qos import qos_profile_sensor_data
        self.node, self.frame = node, frame
        self.period = 1.0 / float(pose_rate_hz)
        self.mocap = mocap
        self._next = 0.0
        self.pose_pub = node.create_publisher(PoseStamped, 'sim/pose', qos_profile_sensor_data)
        self.mocap_pub = (node.create_publisher(PoseStamped, 'mocap/pose',
                                                qos_profile_sensor_data)
                          if mocap is not None else None)
        self.published = 0
        #: Set once publishing failed (node destroyed while PX4 still sends truth).
        self.closed = False

    def on_truth(self, truth: Truth) -> None:
        """Truth listener (PX4's receiver thread): mocap at the truth rate, pose throttled."""
        if self.closed:
            return
        try:
            stamp = self.node.get_clock().now().to_msg()
            if self.mocap_pub is not None:
                pos, quat = self.mocap.measure(truth)
                self.mocap_pub.publish(pose_msg(pos, quat, self.frame, stamp))
            if truth.time >= self._next:
                self._next = max(self._next + self.period, truth.time)
                self.pose_pub.publish(pose_msg(truth.position, truth.attitude, self.frame,
                                               stamp))
                self.published += 1
        except Exception:   # noqa: BLE001 - the node was destroyed before PX4 stopped
            self.closed = True


def build_parser() -> argparse.ArgumentParser:
    ap = argparse.ArgumentParser(prog='px4_vehicle', description=__doc__.split('\n\n')[0])
    ap.add_argument('--scenario', default='s1', help='scenario name or YAML (default s1)')
    ap.add_argument('--instance', type=int, default=None,
                    help='PX4 instance 0..9 (default: the first free one)')
    ap.add_argument('--px4', default=None, help='PX4 SITL folder (default $FMP_PX4_SITL)')
    ap.add_argument('--estimator', choices=('mocap', 'gps'), default='mocap',
                    help="what PX4's EKF2 fuses: emulated motion capture (default) or GPS")
    ap.add_argument('--mocap-noise', type=float, default=0.0,
                    help='std of white noise added to the mocap position [m]')
    ap.add_argument('--truth-rate', type=float, default=100.0,
                    help='ground truth (and mocap) rate requested from PX4 [Hz]')
    ap.add_argument('--pose-rate', type=float, default=50.0, help='sim/pose rate [Hz]')
    ap.add_argument('--arrival-tolerance', type=float, default=0.5,
                    help='arrived within this horizontal distance of the goal [m]')
    ap.add_argument('--param', action='append', default=[], metavar='NAME=VALUE',
                    help='extra PX4 parameter at boot (repeatable)')
    ap.add_argument('--log', default=None, help="file for PX4's console output")
    ap.add_argument('--config', default=None,
                    help="the embedded simulator's YAML (its ground_truth section is used)")
    return ap


def _px4_params(a) -> dict:
    params = dict(MOCAP_PARAMS) if a.estimator == 'mocap' else {}
    for item in a.param:
        name, sep, value = item.partition('=')
        if not sep or not name:
            raise ValueError(f'--param wants NAME=VALUE, got {item!r}')
        params[name] = value
    return params


def main(argv: Optional[list[str]] = None) -> int:
    argv = list(sys.argv[1:] if argv is None else argv)
    ours, ros_args = split_ros_args(argv)
    a = build_parser().parse_args(ours)
    try:
        scenario = load_scenario(a.scenario)
        gt = load_config(a.config if a.config else default_config_path())['ground_truth']
        params = _px4_params(a)
    except (ValueError, FileNotFoundError, OSError) as e:
        print(f'px4_vehicle: {e}', file=sys.stderr)
        return 2
    stop = threading.Event()
    signal.signal(signal.SIGINT, lambda *_: stop.set())
    signal.signal(signal.SIGTERM, lambda *_: stop.set())

    import rclpy
    from rclpy.qos import DurabilityPolicy, QoSProfile, ReliabilityPolicy
    from rclpy.signals import SignalHandlerOptions
    from fm_planner_msgs.msg import MissionReport, ObstacleArray
    from fm_planner_ros.spinner import BackgroundSpinner

    rclpy.init(args=['px4_vehicle', '--ros-args', *ros_args] if ros_args else None,
               signal_handler_options=SignalHandlerOptions.NO)
    node = rclpy.create_node('sim_vehicle')
    log = node.get_logger()
    latched = QoSProfile(depth=1, reliability=ReliabilityPolicy.RELIABLE,
                         durability=DurabilityPolicy.TRANSIENT_LOCAL)
    frame = 'map'
    report_pub = node.create_publisher(MissionReport, 'sim/report', latched)
    obst_pub = node.create_publisher(ObstacleArray, 'sim/obstacles', latched)
    obst_pub.publish(obstacle_array_msg(scenario.obstacles, frame,
                                        node.get_clock().now().to_msg()))
    judge = px4_judge(scenario, gt, a.arrival_tolerance)
    mocap = MocapEmulator(a.mocap_noise) if a.estimator == 'mocap' else None
    truth_pub = TruthPublisher(node, frame, a.pose_rate, mocap)
    lock = threading.Lock()
    t0 = [None]
    ready = threading.Event()

    def on_truth(truth: Truth) -> None:
        truth_pub.on_truth(truth)
        with lock:
            if t0[0] is None:
                t0[0] = truth.time
            rep = judge.update(truth.time - t0[0], truth.position)
        if rep is not None and ready.is_set():
            log.info(rep.log_line())
            report_pub.publish(report_msg(rep, frame, node.get_clock().now().to_msg()))

    start = (scenario.start[0], scenario.start[1], 0.0)
    sitl = Px4Sitl(a.px4, a.instance, params, log_path=a.log, origin_enu=start,
                   truth_rate_hz=a.truth_rate)
    spinner = BackgroundSpinner(node, period=0.1)
    rc = 0
    try:
        sitl.add_truth_listener(on_truth)
        sitl.start()
        log.info(f'PX4 SITL instance {sitl.instance} starting ({a.estimator}); executor: '
                 f'connection {sitl.connection}, target_system {sitl.system_id}, '
                 f'local_origin_enu {list(start)}; scenario {scenario.name}')
        # Mocap flows from boot: with it PX4 has a position estimate and gets ready.
        sitl.wait_ready(120.0)
        log.info('PX4 SITL ready for takeoff')
        ready.set()
        with lock:
            rep = judge.report
        report_pub.publish(report_msg(rep, frame, node.get_clock().now().to_msg()))
        last_report = time.monotonic()
        while not stop.is_set():
            if sitl.proc is not None and sitl.proc.poll() is not None:
                log.error(f'PX4 exited (code {sitl.proc.returncode}): {sitl.log_tail(600)}')
                rc = 1
                break
            if time.monotonic() - last_report >= 0.5:    # the latched report, refreshed
                last_report = time.monotonic()
                with lock:
                    rep = judge.report
                report_pub.publish(report_msg(rep, frame, node.get_clock().now().to_msg()))
            stop.wait(0.1)
    except RuntimeError as e:
        log.error(str(e))
        rc = 1
    finally:
        sitl.stop()
        spinner.stop()
        node.destroy_node()
        rclpy.try_shutdown()
    return rc


if __name__ == '__main__':
    sys.exit(main())
