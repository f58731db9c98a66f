"""Process helpers for the tools that start nodes (mission runner, benchmarks, tests)."""

from __future__ import annotations

import fcntl
import os
import socket
import tempfile
from pathlib import Path

#: Sim time at a few Hz (rosgraph_msgs/Clock) beside /clock, from the embedded simulator
#: when ``ros.coarse_clock_rate_hz`` > 0: nodes that need no finer sim time are remapped
#: to it (``-r /clock:=/clock_coarse``).
COARSE_CLOCK_TOPIC = '/clock_coarse'

#: Locks of the ROS domains this process claimed (held open until it exits).
_DOMAIN_LOCKS: dict[int, object] = {}


def executable(pkg: str, exe: str) -> Path:
    """Path of a node executable as `ros2 run <pkg> <exe>` would find it."""
    from ament_index_python.packages import get_package_prefix
    path = Path(get_package_prefix(pkg)) / 'lib' / pkg / exe
    if not path.exists():
        raise FileNotFoundError(f'{path} is not installed; run `make build`')
    return path


#: Ports :func:`free_udp_port` handed out in this process (never handed out twice).
_HANDED_OUT: set[int] = set()


def free_udp_port() -> int:
    """A UDP port on 127.0.0.1 that is free right now (for a MAVLink link), and not one
    this process was given before: the kernel may pick the port it just freed again, and
    two calls for one link's send and listen ports then collided (EADDRINUSE in a full
    test run)."""
    while True:
        with socket.socket(socket.AF_INET, socket.SOCK_DGRAM) as s:
            s.bind(('127.0.0.1', 0))
            port = s.getsockname()[1]
        if port not in _HANDED_OUT:
            _HANDED_OUT.add(port)
            return port


#: Domain ids safe on Linux: above 101, Fast DDS's ports (7400 + 250 x id + ...) fall in
#: the kernel's ephemeral range (32768-60999), where any UDP socket, e.g. a MAVLink link
#: on a free port, can take them. Tests take 1-50, tools that start graphs 51-101.
TEST_DOMAINS = (1, 50)
TOOL_DOMAINS = (51, 101)


#: Niceness of the processes that stand in for hardware outside the companion computer
#: (the world and autopilot simulators, PX4 SITL, the emulated motion capture): on a real
#: vehicle they never share the companion's CPU, so a loaded test machine must not starve
#: them either (measured: the embedded simulator's heartbeat 3.1 s late; PX4's mocap
#: stream stalled up to 2.1 s).
HARDWARE_NICE = -10
#: Niceness of the executor where it relays the autopilot's position source (PX4 on
#: motion capture: the pose goes through it), as a flight-critical process on a companion
#: computer is run (chrt/nice); the nodes that do heavy work keep the default.
RELAY_NICE = -5
#: Real-time (SCHED_RR) priorities of PX4 SITL with its mocap and judge (HARDWARE_RT) and
#: of the executor relaying that mocap (RELAY_RT). Niceness alone was not enough on a
#: machine at load average 20-25 (2 cores): setpoints at 27 Hz of 50 (p99 interval 466
#: ms), mocap gaps up to 2.9 s, path deviation 1.3-1.7 m; with these, under the same
#: load: 49 Hz (p99 37-48 ms), gaps <= 0.26 s, deviation 0.29 m (3 flights each, S1).
HARDWARE_RT = 10
RELAY_RT = 5


def set_niceness(niceness: int | None, rt_priority: int = 0) -> int:
    """Give this process the niceness ``niceness`` (absolute, -20..19; None: leave it)
    and, with ``rt_priority`` > 0, the round-robin real-time policy at that priority
    (SCHED_RR: it runs before every normal process; Linux's RT throttling still leaves
    the others 5 % of each core; with 0 and a niceness, the normal policy). Best effort:
    a higher priority than the current one needs root or CAP_SYS_NICE, without it the
    process keeps its own. Returns the niceness afterwards."""
    if niceness is not None:
        try:
            os.setpriority(os.PRIO_PROCESS, 0, int(niceness))
        except OSError:
            pass
    try:
        if rt_priority > 0:
            os.sched_setscheduler(0, os.SCHED_RR, os.sched_param(int(rt_priority)))
        elif niceness is not None and os.sched_getscheduler(0) != os.SCHED_OTHER:
            # A normal process at that niceness, even when started by a real-time one.
            os.sched_setscheduler(0, os.SCHED_OTHER, os.sched_param(0))
    except (OSError, AttributeError):
        pass
    return os.getpriority(os.PRIO_PROCESS, 0)


def scheduling() -> str:
    """The calling thread's scheduling in words ("SCHED_RR 5", "nice -10"), for logs: a
    machine without CAP_SYS_NICE silently keeps the default, and a starved relay then
    reads as a bug of its own."""
    try:
        policy = os.sched_getscheduler(0)
        if policy in (os.SCHED_RR, os.SCHED_FIFO):
            name = 'SCHED_RR' if policy == os.SCHED_RR else 'SCHED_FIFO'
            return f'{name} {os.sched_getparam(0).sched_priority}'
    except (OSError, AttributeError):
        pass
    return f'nice {os.getpriority(os.PRIO_PROCESS, 0)}'


def claim_ros_domain(lo: int = TOOL_DOMAINS[0], hi: int = TOOL_DOMAINS[1]) -> int:
    """A ROS domain id in ``[lo, hi]`` no other process on this host has claimed.

    Each id is claimed with an exclusive lock on a file in the temp dir, held until this
    process exits (a crash frees it too). Graphs that must not hear each other (two
    benchmarks, parallel missions, tests beside a demo) each take one. A pid-derived id
    collided: two benchmarks on one domain flew each other's paths.
    """
    d = Path(tempfile.gettempdir()) / 'fm_planner_ros_domains'
    d.mkdir(exist_ok=True)
    span = hi - lo + 1
    start = os.getpid() % span
    for k in range(span):
        dom = lo + (start + k) % span
        if dom in _DOMAIN_LOCKS:
            continue
        f = open(d / f'{dom}.lock', 'w')
        try:
            fcntl.flock(f, fcntl.LOCK_EX | fcntl.LOCK_NB)
        except OSError:
            f.close()
            continue
        _DOMAIN_LOCKS[dom] = f
        return dom
    raise RuntimeError(f'every ROS domain in {lo}..{hi} is claimed by another process')


def release_ros_domain(dom: int) -> None:
    """Give back a domain :func:`claim_ros_domain` returned (for processes that run many
    jobs, one at a time, each in a domain of its own)."""
    f = _DOMAIN_LOCKS.pop(dom, None)
    if f is not None:
        f.close()          # closing the file drops its flock


def ensure_ros_domain(lo: int = TOOL_DOMAINS[0], hi: int = TOOL_DOMAINS[1]) -> int:
    """``ROS_DOMAIN_ID`` as the user set it, else a claimed one (set in the environment,
    so every node this process starts inherits it)."""
    if os.environ.get('ROS_DOMAIN_ID', '').strip():
        return int(os.environ['ROS_DOMAIN_ID'])
    dom = claim_ros_domain(lo, hi)
    os.environ['ROS_DOMAIN_ID'] = str(dom)
    return dom
