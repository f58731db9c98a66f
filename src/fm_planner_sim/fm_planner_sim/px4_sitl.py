"""A real PX4 SITL autopilot (SIH quadrotor) for tests and tools: start, wait, truth, stop.

The PX4 build is an external folder (with ``run-sih.sh``, ``bin/px4``, ``etc/``) found
through the environment variable ``FMP_PX4_SITL`` only; nothing here knows where it is.
:class:`Px4Sitl` starts ``run-sih.sh -i N`` with its own instance number N (so several
test runs can each fly their own autopilot), waits for "Ready for takeoff!" and PX4's
heartbeat, records PX4's ground truth and stops it, removing its working directory.

PX4's system id is N+1 (its rcS). Ports of instance N (PX4's ``px4-rc.mavlink``): the offboard link is sent to UDP 14540+N
(where the executor listens) from 14580+N; the SIH display link sends HEARTBEAT and
HIL_STATE_QUATERNION (the simulator's true state, 25 Hz) to 19410+N, which this module
listens on; PX4 also binds 18570+N, 14280+N, 13030+N and 19450+N.

Pure Python (sockets, subprocess, pymavlink): no rclpy.
"""

from __future__ import annotations

import ctypes
import fcntl
import functools
import math
import os
import shutil
import signal
import socket
import subprocess
import tempfile
import threading
import time
from dataclasses import dataclass
from pathlib import Path

from fm_planner_core.frames import quat_ned_frd_to_enu_flu
from fm_planner_core.processes import kill_group
from fm_planner_ros.runtime import scheduling, set_niceness
from typing import Optional, Sequence

os.environ.setdefault('MAVLINK20', '1')
from pymavlink.dialects.v20 import common as mavlink  # noqa: E402

#: The environment variable naming the PX4 SITL folder.
ENV = 'FMP_PX4_SITL'
#: PX4 SITL instances (PX4 shifts every port by the instance; 0..9 keep them distinct).
INSTANCES = range(10)
READY_TEXT = 'Ready for takeoff'
PX4_CUSTOM_MODE_OFFBOARD = 6 << 16
_EARTH_RADIUS = 6378137.0   # [m], WGS-84 equatorial; flat-earth over a few metres

#: PX4 parameters for flying on motion capture (external vision) instead of GPS, as the
#: paper's QAV250 does with OptiTrack: EKF2 fuses vision position, height and yaw only,
#: at mocap-grade noise, and follows it closely; the SIH quadrotor's horizontal position
#: loop is stiffened. Without GPS there is no global position: PX4's offboard-loss
#: failsafe lands instead of RTL, and AUTO modes are refused.
#:
#: Why the EKF settings (measured 2026-12-22 on an idle machine, PX4 SIH at 0.5 m, constant
#: hold setpoint, 30 s; PX4's own ulog, ``vehicle_local_position`` against
#: ``vehicle_local_position_groundtruth``): with EKF2's defaults beside the vision noise
#: the estimate *lagged* the truth by 0.20 s (east), 0.21 s (north) and 0.35 s (height)
#: while the vision samples reaching EKF2 were 3 mm and 0 ms from the truth. SIH's IMU is
#: noisy (1.2 m/s^2 standard deviation at hover), so the filter leaned on the vision through
#: its 0.25 s output-predictor time constants, and the position loop, acting on a position
#: 0.2 s old, swung the vehicle slowly (0.12 Hz, +-0.28 m). Tighter output predictor (0.1 s,
#: PX4's minimum), the accelerometer trusted less, the mocap's real noise: lag 0.06-0.17 s,
#: true hold error mean / max 0.13 / 0.30 m -> 0.06 / 0.19 m (docs/benchmarks/px4_sitl.md).
MOCAP_PARAMS = {
    'EKF2_EV_CTRL': 11,        # horizontal position + vertical position + yaw
    'EKF2_HGT_REF': 3,         # height reference: vision
    'EKF2_GPS_CTRL': 0,
    'EKF2_BARO_CTRL': 0,
    'EKF2_MAG_TYPE': 5,        # no magnetometer: heading from the mocap
    'EKF2_EV_NOISE_MD': 1,     # use the noise parameters below, not the message's
    'EKF2_EVP_NOISE': 0.01,    # [m] PX4's minimum; OptiTrack is sub-millimetre
    'EKF2_EVA_NOISE': 0.02,    # [rad]
    'EKF2_TAU_POS': 0.1,       # [s] output predictor (default 0.25): see above
    'EKF2_TAU_VEL': 0.1,       # [s]
    'EKF2_ACC_NOISE': 1.0,     # [m/s^2] (default 0.35): SIH's accelerometer is noisier
    # SIH's range finder, fused as height near the ground, held the estimate 0.3-0.5 m
    # above a vehicle still on the ground for 12 s (measured): off.
    'EKF2_RNG_CTRL': 0,
    # PX4's defaults 0.95, 1.8, 0.4 held 0.13 / 0.34 m (mean / max) with the EKF settings
    # above, these 0.07 / 0.20 m (same 30 s hold, measured 2026-12-22).
    'MPC_XY_P': 1.8,
    'MPC_XY_VEL_P_ACC': 3.0,
    'MPC_XY_VEL_I_ACC': 1.0,
}
#: MAVLink message id of HIL_STATE_QUATERNION (PX4's ground truth on the SIH link).
_HIL_STATE_QUATERNION = 115


def offboard_port(instance: int) -> int:
    """UDP port PX4 sends its offboard link to (the executor's ``udpin`` port)."""
    return 14540 + instance


def truth_port(instance: int) -> int:
    """UDP port PX4's SIH display link sends HEARTBEAT + HIL_STATE_QUATERNION to."""
    return 19410 + instance


def truth_command_port(instance: int) -> int:
    """UDP port PX4's SIH display link listens on (commands for that link)."""
    return 19450 + instance


def instance_ports(instance: int) -> tuple[int, ...]:
    """Every UDP port an instance binds or is sent to (all must be free to run it)."""
    i = instance
    return (14540 + i, 14580 + i, 18570 + i, 14280 + i, 13030 + i, 19450 + i, 19410 + i)


def sitl_folder() -> Optional[Path]:
    """The folder ``$FMP_PX4_SITL`` names, if it holds ``run-sih.sh`` (else None)."""
    value = os.environ.get(ENV, '').strip()
    if not value:
        return None
    p = Path(value).expanduser().resolve()
    return p if (p / 'run-sih.sh').is_file() and (p / 'bin' / 'px4').is_file() else None


def unavailable_reason() -> str:
    """Why PX4 SITL cannot be used here ('' when it can)."""
    value = os.environ.get(ENV, '').strip()
    if not value:
        return (f'PX4 SITL not available: set {ENV}=<folder with run-sih.sh> '
                '(e.g. ../shared/px4-sitl; .ci/run does when it exists)')
    if sitl_folder() is None:
        return f'PX4 SITL not available: {ENV}={value} holds no run-sih.sh and bin/px4'
    return ''


def _stop_with_parent(priority: Optional[tuple] = None) -> None:
    """(In the child, before exec) SIGTERM when the starting process dies, so a killed
    test run leaves no PX4 behind: run-sih.sh's trap then stops PX4 itself. With
    ``priority`` (niceness, rt_priority) PX4 runs at it; else it inherits the starting
    thread's priority."""
    try:
        ctypes.CDLL(None, use_errno=True).prctl(1, signal.SIGTERM)   # PR_SET_PDEATHSIG
    except (OSError, AttributeError):
        pass
    if priority is not None:
        set_niceness(*priority)


def _port_free(port: int) -> bool:
    with socket.socket(socket.AF_INET, socket.SOCK_DGRAM) as s:
        try:
            s.bind(('0.0.0.0', port))
        except OSError:
            return False
    return True


class _InstanceClaim:
    """An instance number held through a lock file (other test processes skip it)."""

    def __init__(self, preferred: Optional[int] = None):
        start = os.getpid() % len(INSTANCES) if preferred is None else preferred
        order = [INSTANCES[(start + k) % len(INSTANCES)] for k in range(len(INSTANCES))]
        if preferred is not None:
            order = [preferred]
        self.instance = -1
        self._fd = None
        for i in order:
            fd = os.open(os.path.join(tempfile.gettempdir(), f'fmp-px4-sitl-{i}.lock'),
                         os.O_RDWR | os.O_CREAT, 0o644)
            try:
                fcntl.flock(fd, fcntl.LOCK_EX | fcntl.LOCK_NB)
            except OSError:
                os.close(fd)
                continue
            # The lock keeps our own runs apart; the ports catch anyone else's PX4.
            if all(_port_free(p) for p in instance_ports(i)):
                self.instance, self._fd = i, fd
                return
            fcntl.flock(fd, fcntl.LOCK_UN)
            os.close(fd)
        raise RuntimeError('no free PX4 SITL instance (0..9): every one is locked or its '
                           'UDP ports are in use')

    def release(self) -> None:
        if self._fd is not None:
            fcntl.flock(self._fd, fcntl.LOCK_UN)
            os.close(self._fd)
            self._fd = None


def runnable_view(folder: Path, into: Path) -> Path:
    """A folder that runs ``folder``'s PX4: ``folder`` itself, or a view of links.

    PX4's shell commands (``px4-param``, ...) are symlinks to ``bin/px4``. A copy that
    flattened them into small text files (not executable: every startup command fails
    with "Permission denied") is run through a view in ``into``: ``run-sih.sh`` and
    ``etc`` linked, ``bin/px4-*`` re-made as links to ``px4``. The original is not
    touched (it may be read-only).
    """
    bin_dir = folder / 'bin'
    flattened = any(f.name.startswith('px4-') and not f.name.endswith('.sh')
                    and not f.is_symlink() and not os.access(f, os.X_OK)
                    for f in bin_dir.iterdir())
    if not flattened:
        return folder
    view = into / 'px4-sitl'
    (view / 'bin').mkdir(parents=True)
    (view / 'run-sih.sh').symlink_to(folder / 'run-sih.sh')
    (view / 'etc').symlink_to(folder / 'etc')
    for f in bin_dir.iterdir():
        if f.name.startswith('px4-') and not f.name.endswith('.sh'):
            (view / 'bin' / f.name).symlink_to('px4')
        else:
            (view / 'bin' / f.name).symlink_to(f)
    return view


@dataclass(frozen=True)
class Truth:
    """The SIH vehicle's true state from HIL_STATE_QUATERNION.

    ``position`` is map ENU [m]: ``origin_enu`` plus the displacement from where the
    vehicle was first seen (on the ground at boot), so z is the true height above the
    ground; ``velocity`` ENU [m/s]; ``time`` is ``time.monotonic()`` at arrival [s].
    """

    time: float
    position: tuple[float, float, float]
    velocity: tuple[float, float, float]
    #: Attitude of the FLU body in ENU, quaternion (w, x, y, z).
    attitude: tuple[float, float, float, float] = (1.0, 0.0, 0.0, 0.0)


@dataclass(frozen=True)
class Beat:
    """One PX4 HEARTBEAT: arrival ``time.monotonic()`` [s], custom mode, armed bit."""

    time: float
    custom_mode: int
    armed: bool


class Px4Sitl:
    """One PX4 SITL (SIH) process with its own instance number and working directory.

    Args:
        folder: the PX4 SITL folder (default: ``$FMP_PX4_SITL``).
        instance: PX4 instance (default: the first free one from ``pid % 10``).
        params: PX4 parameters set at boot, e.g. ``{'COM_OBL_RC_ACT': 4}``.
        log_path: where PX4's console output goes (default: in the working directory,
            removed by :meth:`stop`; pass a path in the test's tmp dir to keep it).
        origin_enu: map position of the vehicle's spawn point [m] (for :class:`Truth`).
        keep_workdir: leave the working directory (parameters, ulogs) after stop.
        truth_rate_hz: ask PX4 for ground truth at this rate [Hz] (default: PX4's 25 Hz);
            an emulated motion-capture stream needs more.
        priority: (niceness, rt_priority) of PX4 and of the truth receiver thread (which
            calls the truth listeners: an emulated mocap relay is one), as
            :func:`fm_planner_ros.runtime.set_niceness` (best effort); None: both keep the
            starting thread's. A process that relays PX4's mocap from a thread of its own
            at normal priority (a test) passes HARDWARE_NICE/HARDWARE_RT, as the mission
            runs PX4: on a loaded CI machine a normal PX4 and relay starved (mocap gaps
            0.47 s, setpoints at 9 Hz) and PX4 failed safe right after arming.
    """

    def __init__(self, folder: Optional[Path] = None, instance: Optional[int] = None,
                 params: Optional[dict] = None, log_path: Optional[Path] = None,
                 origin_enu: Sequence[float] = (0.0, 0.0, 0.0), keep_workdir: bool = False,
                 truth_rate_hz: Optional[float] = None, priority: Optional[tuple] = None):
        folder = Path(folder) if folder is not None else sitl_folder()
        if folder is None:
            raise RuntimeError(unavailable_reason())
        self.folder = folder
        self.params = dict(params or {})
        self.origin = tuple(float(v) for v in origin_enu)
        self.keep_workdir = keep_workdir
        self.truth_rate_hz = truth_rate_hz
        self.priority = tuple(priority) if priority is not None else None
        #: The truth receiver thread's scheduling in words, once it runs.
        self.rx_scheduling = ''
        self._rate_requests = 0
        self._preferred = instance
        self._claim: Optional[_InstanceClaim] = None
        self.instance = -1
        self.base: Optional[Path] = None
        self.workdir: Optional[Path] = None
        self.log_path = Path(log_path) if log_path is not None else None
        self.proc: Optional[subprocess.Popen] = None
        self._log_file = None
        self._sock: Optional[socket.socket] = None
        self._rx: Optional[threading.Thread] = None
        self._stop_rx = threading.Event()
        self._lock = threading.Lock()
        self._geo0: Optional[tuple[float, float, float]] = None
        self._truth: list[Truth] = []
        self._truth_listeners: list = []
        self._hb_time: Optional[float] = None
        self._hb: Optional[object] = None
        self._beats: list[Beat] = []
        self.started_at = math.nan

    # -- ports --------------------------------------------------------------------------

    @property
    def offboard_port(self) -> int:
        return offboard_port(self.instance)

    @property
    def system_id(self) -> int:
        """PX4's MAVLink system id: its rcS sets MAV_SYS_ID = instance + 1."""
        return self.instance + 1

    @property
    def connection(self) -> str:
        """The executor's ``connection`` parameter for this instance."""
        return f'udpin:127.0.0.1:{self.offboard_port}'

    # -- life cycle ---------------------------------------------------------------------

    def reserve(self) -> 'Px4Sitl':
        """Claim the instance number (its ports are then known) without starting PX4."""
        if self._claim is None:
            self._claim = _InstanceClaim(self._preferred)
            self.instance = self._claim.instance
        return self

    def start(self) -> 'Px4Sitl':
        """Claim an instance, start ``run-sih.sh`` and the truth receiver (no wait)."""
        self.reserve()
        try:
            self.base = Path(tempfile.mkdtemp(prefix=f'fmp-px4-{self.instance}-'))
            self.workdir = self.base / 'wd'
            self.workdir.mkdir()
            if self.log_path is None:
                self.log_path = self.base / 'px4.log'
            view = runnable_view(self.folder, self.base)
            self._open_truth()
            args = [str(view / 'run-sih.sh'), '-i', str(self.instance), '-w', str(self.workdir)]
            args += [f'{k}={v}' for k, v in self.params.items()]
            self._log_file = open(self.log_path, 'w')
            self.started_at = time.monotonic()
            self.proc = subprocess.Popen(args, stdout=self._log_file, stderr=subprocess.STDOUT,
                                         stdin=subprocess.DEVNULL, cwd=str(self.base),
                                         start_new_session=True,
                                         preexec_fn=functools.partial(
                                             _stop_with_parent, self.priority))
        except BaseException:
            self.stop()
            raise
        return self

    def _open_truth(self) -> None:
        self._sock = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
        self._sock.bind(('127.0.0.1', truth_port(self.instance)))
        self._sock.settimeout(0.1)
        self._stop_rx.clear()
        self._rx = threading.Thread(target=self._rx_loop, daemon=True,
                                    name=f'px4-truth-{self.instance}')
        self._rx.start()

    def _rx_loop(self) -> None:
        if self.priority is not None:
            set_niceness(*self.priority)     # this thread only (Linux: per thread)
        self.rx_scheduling = scheduling()
        parser = mavlink.MAVLink(None)
        parser.robust_parsing = True
        while not self._stop_rx.is_set():
            try:
                data = self._sock.recv(65535)
            except (socket.timeout, OSError):
                continue
            now = time.monotonic()
            for m in parser.parse_buffer(data) or []:
                t = m.get_type()
                if t == 'HIL_STATE_QUATERNION':
                    self._on_state(m, now)
                elif t == 'HEARTBEAT' and m.autopilot == mavlink.MAV_AUTOPILOT_PX4:
                    armed = bool(m.base_mode & mavlink.MAV_MODE_FLAG_SAFETY_ARMED)
                    with self._lock:
                        self._hb_time, self._hb = now, m
                        self._beats.append(Beat(now, int(m.custom_mode), armed))
                    self._request_truth_rate()

    def _request_truth_rate(self) -> None:
        """Ask for HIL_STATE_QUATERNION at ``truth_rate_hz`` on the truth link (UDP may
        lose it: repeated with the first heartbeats; PX4 takes a repeat as a no-op)."""
        if self.truth_rate_hz is None or self._rate_requests >= 10 or self._sock is None:
            return
        self._rate_requests += 1
        mav = mavlink.MAVLink(None, srcSystem=255, srcComponent=190)
        msg = mav.command_long_encode(self.system_id, 1,
                                      mavlink.MAV_CMD_SET_MESSAGE_INTERVAL, 0,
                                      _HIL_STATE_QUATERNION, 1e6 / float(self.truth_rate_hz),
                                      0, 0, 0, 0, 0)
        try:
            self._sock.sendto(msg.pack(mav), ('127.0.0.1', truth_command_port(self.instance)))
        except OSError:
            pass

    def _on_state(self, m, now: float) -> None:
        geo = (m.lat * 1e-7, m.lon * 1e-7, m.alt * 1e-3)
        with self._lock:
            if self._geo0 is None:
                self._geo0 = geo
            lat0, lon0, alt0 = self._geo0
            north = math.radians(geo[0] - lat0) * _EARTH_RADIUS
            east = math.radians(geo[1] - lon0) * _EARTH_RADIUS * math.cos(math.radians(lat0))
            up = geo[2] - alt0
            o = self.origin
            truth = Truth(now, (o[0] + east, o[1] + north, o[2] + up),
                          (m.vy * 0.01, m.vx * 0.01, -m.vz * 0.01),
                          quat_ned_frd_to_enu_flu(tuple(m.attitude_quaternion)))
            self._truth.append(truth)
            listeners = list(self._truth_listeners)
        for fn in listeners:
            fn(truth)

    def add_truth_listener(self, fn) -> None:
        """Call ``fn(truth)`` for every ground-truth sample (on the receiver thread; keep
        it short)."""
        with self._lock:
            self._truth_listeners.append(fn)

    def wait_ready(self, timeout: float = 120.0, abort=None) -> None:
        """Block until PX4 logged "Ready for takeoff!" and its heartbeat arrived.

        ``abort()``, polled meanwhile, returns why waiting is pointless ('' to go on), e.g.
        the process PX4 needs (the one forwarding its motion capture) died.

        Raises:
            RuntimeError: PX4 exited, ``abort`` said so, or PX4 was not ready within
                ``timeout`` [s].
        """
        end = time.monotonic() + timeout
        while time.monotonic() < end:
            if self.proc is None or self.proc.poll() is not None:
                raise RuntimeError(f'PX4 SITL exited before it was ready: {self.log_tail()}')
            why = abort() if abort is not None else ''
            if why:
                raise RuntimeError(f'PX4 SITL will not get ready: {why}')
            if self.heartbeat() is not None and READY_TEXT in self.log_text():
                return
            time.sleep(0.1)
        raise RuntimeError(f'PX4 SITL not ready within {timeout:.0f} s: {self.log_tail()}')

    def stop(self, timeout: float = 15.0) -> Optional[int]:
        """Stop PX4 (SIGTERM to run-sih.sh, which SIGINTs PX4; SIGKILL after ``timeout``),
        close the truth receiver, remove the working directory, release the instance."""
        rc = None
        if self.proc is not None:
            if self.proc.poll() is None:
                try:
                    # The script's trap stops PX4 cleanly; a group kill would race it.
                    os.kill(self.proc.pid, signal.SIGTERM)
                    self.proc.wait(timeout)
                except subprocess.TimeoutExpired:
                    pass
                except ProcessLookupError:
                    pass
            try:
                os.killpg(self.proc.pid, signal.SIGKILL)   # whatever is left of the group
            except (ProcessLookupError, PermissionError):
                pass
            try:
                self.proc.wait(5.0)
            except subprocess.TimeoutExpired:
                pass
            rc = self.proc.returncode
        self._stop_rx.set()
        if self._rx is not None:
            self._rx.join(2.0)
            self._rx = None
        if self._sock is not None:
            self._sock.close()
            self._sock = None
        if self._log_file is not None:
            self._log_file.close()
            self._log_file = None
        if self.base is not None and not self.keep_workdir:
            log_inside = self.log_path is not None and self.base in self.log_path.parents
            shutil.rmtree(self.base, ignore_errors=True)
            if log_inside:
                self.log_path = None
            self.base = None
        if self._claim is not None:
            self._claim.release()
            self._claim = None
        return rc

    def kill(self) -> None:
        """SIGKILL PX4 and its script at once (a crash of the autopilot)."""
        kill_group(self.proc, 5.0)

    def __enter__(self) -> 'Px4Sitl':
        return self.start()

    def __exit__(self, *exc) -> None:
        self.stop()

    # -- what PX4 says ------------------------------------------------------------------

    def log_text(self) -> str:
        if self.log_path is None or not self.log_path.exists():
            return ''
        return self.log_path.read_text(errors='replace')

    def log_tail(self, n: int = 2000) -> str:
        return self.log_text()[-n:]

    def heartbeat(self):
        """The latest PX4 HEARTBEAT on the truth link (None: none yet)."""
        with self._lock:
            return self._hb

    def beats(self, since: float = 0.0) -> list[Beat]:
        """Every PX4 heartbeat that arrived at or after ``since`` (time.monotonic()) [s]."""
        with self._lock:
            return [b for b in self._beats if b.time >= since]

    def wait_beats(self, n: int, timeout: float) -> bool:
        """Wait until ``n`` more heartbeats arrived (PX4 beats at 1 Hz of its own time:
        a window measured in the autopilot's time, however slowly it runs)."""
        with self._lock:
            start = len(self._beats)
        end = time.monotonic() + timeout
        while time.monotonic() < end:
            with self._lock:
                if len(self._beats) - start >= n:
                    return True
            time.sleep(0.05)
        return False

    def heartbeat_age(self) -> float:
        with self._lock:
            return math.inf if self._hb_time is None else time.monotonic() - self._hb_time

    def armed(self) -> bool:
        hb = self.heartbeat()
        return bool(hb is not None and hb.base_mode & mavlink.MAV_MODE_FLAG_SAFETY_ARMED)

    def custom_mode(self) -> Optional[int]:
        hb = self.heartbeat()
        return None if hb is None else int(hb.custom_mode)

    def truth(self) -> Optional[Truth]:
        with self._lock:
            return self._truth[-1] if self._truth else None

    def truth_track(self, since: float = 0.0) -> list[Truth]:
        """Every truth sample that arrived at or after ``since`` (time.monotonic()) [s]."""
        with self._lock:
            return [t for t in self._truth if t.time >= since]

    def ulogs(self) -> list[Path]:
        """PX4's flight logs (.ulg) in the working directory."""
        if self.workdir is None:
            return []
        return sorted(self.workdir.glob('log/**/*.ulg'))
