"""pymavlink link to a PX4 vehicle: own HEARTBEAT, receive thread, state snapshot, ACKs.

The connection string is pymavlink's: ``udpin:0.0.0.0:14540`` listens for PX4 SITL (or
the embedded simulator) and answers to whoever sends; ``/dev/ttyTHS0`` with
``baud=921600`` is the QAV250's TELEM2. The link sends its own HEARTBEAT at 1 Hz
(MAV_TYPE_ONBOARD_CONTROLLER) from a thread of its own, so nothing the node does can
stall it, and beside it a MAV_TYPE_GCS heartbeat from component 190 (``announce_gcs``):
PX4 sends STATUSTEXT only on links where it has heard a GCS (its STATUSTEXT stream), so
without it a refusal comes with no reason (measured on PX4 SITL: "Arming denied: Resolve
system health failures first" arrives only with the GCS heartbeat). It keeps a thread-safe snapshot of what the vehicle said (mode, armed bit, landed
state, local position/velocity, attitude, STATUSTEXTs, COMMAND_ACKs) and detects link
loss by heartbeat age. Positions here are PX4's local NED; conversion to the map frame
is the caller's (via :mod:`fm_planner_core.frames`).

Robustness: unparseable bytes (BAD_DATA) and messages from other systems are counted and
dropped; PX4's duplicate ACKs simply refresh the latest ACK of that command; socket errors
in the receive loop are logged once per kind and retried.
"""

from __future__ import annotations

import collections
import contextlib
import io
import math
import os
import threading
import time
from dataclasses import dataclass, field
from typing import Callable, Optional

os.environ.setdefault('MAVLINK20', '1')
from pymavlink import mavutil  # noqa: E402

from . import px4  # noqa: E402
from .offboard import Ack, StatusText  # noqa: E402

MAV_TYPE_ONBOARD_CONTROLLER = 18
MAV_AUTOPILOT_INVALID = 8
MAV_STATE_ACTIVE = 4
MAV_TYPE_GCS = 6
MAV_COMP_ID_MISSIONPLANNER = 190
CMD_SET_MESSAGE_INTERVAL = 511
MSG_ID_TIMESYNC = 111


class LinkError(RuntimeError):
    """The connection could not be opened (bad string, port in use, no serial device)."""


class AckTimeout(TimeoutError):
    """No COMMAND_ACK for a command within the wait."""


@dataclass(frozen=True)
class LinkSnapshot:
    """The vehicle as last heard, PX4 local NED; times are the link clock's [s]."""

    heartbeat_time: Optional[float] = None
    custom_mode: Optional[int] = None
    base_mode: int = 0
    armed: bool = False
    system_status: int = 0
    landed_state: int = px4.LANDED_UNDEFINED
    position_ned: Optional[tuple[float, float, float]] = None
    velocity_ned: Optional[tuple[float, float, float]] = None
    position_time: Optional[float] = None
    attitude: Optional[tuple[float, float, float]] = None      # roll, pitch, yaw NED [rad]
    attitude_time: Optional[float] = None
    acks: dict = field(default_factory=dict)
    statustexts: tuple = ()
    rx_messages: int = 0
    rx_bad: int = 0

    def link_ok(self, now: float, timeout: float) -> bool:
        return self.heartbeat_time is not None and now - self.heartbeat_time <= timeout


class MavlinkLink:
    """One MAVLink connection to one vehicle.

    Args:
        connection: pymavlink connection string.
        baud: serial baud rate (ignored for UDP/TCP).
        target_system, target_component: the vehicle's ids (PX4: 1, 1).
        source_system, source_component: ours (companion computer: 1, 191).
        clock: time source for receive stamps [s] (the node's clock, so ACK and heartbeat
            ages compare with the state machine's ``now``); None while it has no time
            yet (sim time before the first ``/clock``): messages then are dropped
            (counted in ``rx_untimed``), never stamped 0.
        log: ``log(level, text)`` for link events.
        on_statustext: called with each complete STATUSTEXT from the vehicle.
        heartbeat_period: own heartbeat period [s, wall].
        answer_timesync: answer the vehicle's TIMESYNC requests (PX4 then maps the stamps
            we send onto its clock, see :meth:`stamp_usec`).
        timesync_rate_hz: > 0 (with ``answer_timesync``): ask the vehicle
            (SET_MESSAGE_INTERVAL) to send its TIMESYNC requests at this rate [Hz].
    """

    def __init__(self, connection: str, baud: int = 921600, target_system: int = 1,
                 target_component: int = 1, source_system: int = 1,
                 source_component: int = 191,
                 clock: Callable[[], float | None] = time.monotonic,
                 log: Callable[[str, str], None] | None = None,
                 on_statustext: Callable[[StatusText], None] | None = None,
                 heartbeat_period: float = 1.0, announce_gcs: bool = True,
                 timesync_rate_hz: float = 0.0, answer_timesync: bool = False,
                 on_sim_time: Callable[[int], None] | None = None):
        self.connection = connection
        self.baud = int(baud)
        self.target_system = int(target_system)
        self.target_component = int(target_component)
        self.source_system = int(source_system)
        self.source_component = int(source_component)
        self.clock = clock
        self._log = log or (lambda level, text: None)
        self._on_statustext = on_statustext
        self.heartbeat_period = float(heartbeat_period)
        self.announce_gcs = bool(announce_gcs)
        self.timesync_rate_hz = float(timesync_rate_hz)
        self.answer_timesync = bool(answer_timesync)
        #: Lockstep with the embedded simulator: called with the sim time [ns] of each
        #: SYSTEM_TIME the vehicle sends with ``time_unix_usec`` 0 (the simulator's clock,
        #: sent where it waits for our next tick), from the receive thread, outside the
        #: parser lock, after every message that came before it was handled.
        self.on_sim_time = on_sim_time
        self._sim_time_ms: int | None = None     # received, not yet delivered
        self._lock = threading.Lock()
        self._send_lock = threading.Lock()
        # pymavlink's parser is not thread-safe: the receive thread and drain() take turns.
        self._rx_lock = threading.Lock()
        self._ack_cv = threading.Condition(self._lock)
        self._stop = threading.Event()
        self._threads: list[threading.Thread] = []
        self._conn = None
        self._boot = time.monotonic()
        self._text_parts: dict[int, list[str]] = {}
        self._errors_seen: set[str] = set()
        # State (guarded by _lock).
        self._hb_time = None
        self._custom_mode = None
        self._base_mode = 0
        self._system_status = 0
        self._landed_state = px4.LANDED_UNDEFINED
        self._pos = None
        self._vel = None
        self._pos_time = None
        self._att = None
        self._att_time = None
        self._acks: dict[int, Ack] = {}
        self._texts: collections.deque = collections.deque(maxlen=32)
        self.rx_messages = 0
        self.rx_bad = 0
        self.rx_foreign = 0
        self.rx_untimed = 0
        self.tx_setpoints = 0
        self.tx_errors = 0
        self.timesync_replies = 0
        self._interval_requests = 0

    # -- lifecycle ----------------------------------------------------------------------

    def open(self) -> 'MavlinkLink':
        """Open the connection and start the receive and heartbeat threads."""
        try:
            self._conn = mavutil.mavlink_connection(
                self.connection, baud=self.baud, source_system=self.source_system,
                source_component=self.source_component, autoreconnect=True)
        except Exception as e:   # pymavlink raises OSError, SerialException, ValueError...
            raise LinkError(f'cannot open MAVLink connection {self.connection!r}: {e}') from e
        self._conn.mav.robust_parsing = True
        for target, name in ((self._rx_loop, 'mavlink-rx'), (self._hb_loop, 'mavlink-hb')):
            t = threading.Thread(target=target, name=name, daemon=True)
            t.start()
            self._threads.append(t)
        self._log('info', f'MAVLink link open on {self.connection} (vehicle '
                          f'{self.target_system}/{self.target_component}, us '
                          f'{self.source_system}/{self.source_component})')
        return self

    def close(self) -> None:
        self._stop.set()
        for t in self._threads:
            t.join(timeout=2.0)
        self._threads = []
        if self._conn is not None:
            try:
                self._conn.close()
            except Exception:
                pass
            self._conn = None

    def __enter__(self):
        return self.open()

    def __exit__(self, *exc):
        self.close()

    # -- threads ------------------------------------------------------------------------

    def _error_once(self, kind: str, text: str) -> None:
        if kind not in self._errors_seen:
            self._errors_seen.add(kind)
            self._log('warn', text)

    def _hb_loop(self) -> None:
        next_t = time.monotonic()
        while not self._stop.is_set():
            self.send_heartbeat()
            next_t += self.heartbeat_period
            delay = next_t - time.monotonic()
            if delay < -self.heartbeat_period:
                next_t = time.monotonic()
                delay = 0.0
            self._stop.wait(max(0.0, delay))

    def _rx_loop(self) -> None:
        while not self._stop.is_set():
            conn = self._conn
            if conn is None:
                return
            try:
                # A sim time parsed by a drain() inside the last delivery is due now.
                self._deliver_sim_time()
                # Wait outside the parser lock (drain() must never wait 0.1 s for it);
                # at most 20 ms, so close() does not wait longer for this thread.
                if not conn.select(0.02):
                    continue
                self._receive_pending(conn)
                self._deliver_sim_time()
            except Exception as e:  # socket errors, serial unplugged, parser exceptions
                self._error_once(type(e).__name__, f'MAVLink receive error: {e!r}')
                self._stop.wait(0.05)

    def _deliver_sim_time(self) -> None:
        """Hand the latest simulator time received to ``on_sim_time`` (the receiver
        ignores one that is no news: the simulator sends it again while it waits)."""
        with self._lock:
            ms, self._sim_time_ms = self._sim_time_ms, None
        if ms is not None and self.on_sim_time is not None:
            self.on_sim_time(ms * 1_000_000)

    def _receive_pending(self, conn) -> int:
        """Parse and handle every message already received (never blocks on the link)."""
        n = 0
        udp = isinstance(conn, mavutil.mavudp)
        with self._rx_lock:
            while True:
                if udp:
                    # A datagram at a time, parsed whole: pymavlink's recv_match loop (its
                    # conditions, a failed recvfrom per call, the per-message bookkeeping
                    # of post_message, whose statistics nothing here reads) cost more
                    # than the parsing in a lockstep executor, 3-4 messages a tick.
                    data = conn.recv()
                    if not data:
                        return n
                    msgs = conn.mav.parse_buffer(data) or ()
                else:
                    msg = conn.recv_match(blocking=False)
                    if msg is None:
                        return n
                    msgs = (msg,)
                for msg in msgs:
                    n += 1
                    try:
                        self._handle(msg)
                    except Exception as e:  # a malformed but CRC-valid message must not kill us
                        self.rx_bad += 1
                        self._error_once('handle-' + type(e).__name__,
                                         f'could not handle {msg.get_type()}: {e!r}')

    def drain(self) -> int:
        """Handle, now, every message the vehicle has already sent; returns how many.

        In lockstep the simulator sends its telemetry for time t before it publishes t on
        ``/clock``, so a tick that drains first sees all of it, however late the receive
        thread runs on a loaded machine (without this, a starved receive thread made a
        lockstep flight report LINK_LOST after 2.5 s of sim time without a parsed
        heartbeat, and fly on stale positions).
        """
        conn = self._conn
        if conn is None:
            return 0
        try:
            return self._receive_pending(conn)
        except Exception as e:
            self._error_once(type(e).__name__, f'MAVLink receive error: {e!r}')
            return 0

    def _handle(self, msg) -> None:
        mtype = msg.get_type()
        if mtype == 'BAD_DATA':
            self.rx_bad += 1
            return
        if msg.get_srcSystem() != self.target_system:
            self.rx_foreign += 1
            return
        if mtype == 'SYSTEM_TIME' and self.on_sim_time is not None \
                and msg.time_unix_usec == 0:
            # The simulator's clock: needs no stamp (before the first one there is none).
            with self._lock:
                self._sim_time_ms = int(msg.time_boot_ms)
            return
        now = self.clock()
        if now is None:
            # Stamped 0, a heartbeat would look seconds old at the first tick of sim time
            # (a lockstep executor started 2.6 s after its simulator reported LINK_LOST
            # at once); the vehicle sends it again within a period.
            self.rx_untimed += 1
            return
        self.rx_messages += 1
        if mtype == 'HEARTBEAT':
            # Only the autopilot's heartbeat counts (not a camera's or a GCS's).
            if (msg.get_srcComponent() != self.target_component
                    or msg.autopilot == MAV_AUTOPILOT_INVALID or msg.type == MAV_TYPE_GCS):
                return
            with self._lock:
                self._hb_time = now
                self._custom_mode = int(msg.custom_mode)
                self._base_mode = int(msg.base_mode)
                self._system_status = int(msg.system_status)
        elif mtype == 'LOCAL_POSITION_NED':
            p = (float(msg.x), float(msg.y), float(msg.z))
            v = (float(msg.vx), float(msg.vy), float(msg.vz))
            if all(math.isfinite(x) for x in p + v):
                with self._lock:
                    self._pos, self._vel, self._pos_time = p, v, now
        elif mtype == 'ATTITUDE':
            a = (float(msg.roll), float(msg.pitch), float(msg.yaw))
            if all(math.isfinite(x) for x in a):
                with self._lock:
                    self._att, self._att_time = a, now
        elif mtype == 'EXTENDED_SYS_STATE':
            with self._lock:
                self._landed_state = int(msg.landed_state)
        elif mtype == 'COMMAND_ACK':
            # An ACK addressed to someone else (e.g. a pilot's GCS) is not ours.
            tgt_sys = getattr(msg, 'target_system', 0)
            if tgt_sys not in (0, self.source_system):
                return
            ack = Ack(int(msg.command), int(msg.result), now)
            with self._ack_cv:
                self._acks[ack.command] = ack
                self._ack_cv.notify_all()
        elif mtype == 'STATUSTEXT':
            self._statustext(msg, now)
        elif mtype == 'TIMESYNC' and int(msg.tc1) == 0 and self.answer_timesync:
            # PX4's request: answer with our time, so PX4 learns the offset of our clock
            # and maps the timestamps we send (VISION_POSITION_ESTIMATE.usec) onto its
            # own. Until its filter has converged PX4 stamps our messages on arrival.
            ts1 = int(msg.ts1)
            if self._send(lambda mav: mav.timesync_send(time.monotonic_ns(), ts1)):
                self.timesync_replies += 1
        if (mtype == 'HEARTBEAT' and self.answer_timesync and self.timesync_rate_hz > 0
                and self._interval_requests < 3):
            # PX4 asks for time sync at 10 Hz and trusts it after 500 good answers (50 s):
            # ask it to ask faster (UDP may lose one: three times, with the first beats).
            self._interval_requests += 1
            self.send_command(CMD_SET_MESSAGE_INTERVAL,
                              (MSG_ID_TIMESYNC, 1e6 / self.timesync_rate_hz, 0, 0, 0, 0, 0))

    def _statustext(self, msg, now: float) -> None:
        text = msg.text if isinstance(msg.text, str) else bytes(msg.text).decode('utf-8', 'replace')
        text = text.rstrip('\x00')
        sid = int(getattr(msg, 'id', 0) or 0)
        if sid:
            parts = self._text_parts.setdefault(sid, [])
            parts.append(text)
            if len(text) >= 50 and len(parts) < 8:
                return                     # more chunks follow
            text = ''.join(self._text_parts.pop(sid)).rstrip()   # PX4 pads the last chunk
        st = StatusText(now, int(msg.severity), text)
        with self._lock:
            self._texts.append(st)
        self._log('warn' if st.severity <= 4 else 'info', f'vehicle: {text}')
        if self._on_statustext is not None:
            self._on_statustext(st)

    # -- reading ------------------------------------------------------------------------

    def snapshot(self) -> LinkSnapshot:
        with self._lock:
            return LinkSnapshot(
                heartbeat_time=self._hb_time, custom_mode=self._custom_mode,
                base_mode=self._base_mode,
                armed=bool(self._base_mode & px4.MODE_FLAG_SAFETY_ARMED),
                system_status=self._system_status, landed_state=self._landed_state,
                position_ned=self._pos, velocity_ned=self._vel, position_time=self._pos_time,
                attitude=self._att, attitude_time=self._att_time, acks=dict(self._acks),
                statustexts=tuple(self._texts), rx_messages=self.rx_messages,
                rx_bad=self.rx_bad)

    def wait_ack(self, command: int, timeout: float, since: float | None = None) -> Ack:
        """Block until an ACK for ``command`` received at or after ``since`` (link clock).

        Raises:
            AckTimeout: none arrived within ``timeout`` [s, wall].
        """
        since = self.clock() if since is None else since
        end = time.monotonic() + timeout
        with self._ack_cv:
            while True:
                ack = self._acks.get(int(command))
                if ack is not None and ack.time >= since:
                    return ack
                left = end - time.monotonic()
                if left <= 0.0:
                    raise AckTimeout(f'no COMMAND_ACK for command {command} within '
                                     f'{timeout:.1f} s')
                self._ack_cv.wait(left)

    # -- sending ------------------------------------------------------------------------

    def _time_boot_ms(self) -> int:
        return int((time.monotonic() - self._boot) * 1000.0) & 0xFFFFFFFF

    def _send(self, fn, *args) -> bool:
        conn = self._conn
        if conn is None:
            return False
        try:
            with self._send_lock:
                fn(conn.mav, *args)
            return True
        except Exception as e:   # no peer yet (udpin), serial gone, ...: count, never raise
            self.tx_errors += 1
            self._error_once('tx-' + type(e).__name__, f'MAVLink send error: {e!r}')
            return False

    @contextlib.contextmanager
    def batch(self):
        """Everything sent inside the block goes out together, as one UDP datagram: a
        control tick's commands, setpoint and lockstep ack were two or three datagrams,
        each a send here and a wake and a receive in the autopilot. PX4 (and the
        embedded simulator) parse every message of a datagram in order, as they come
        from PX4's own mavlink module, which fills datagrams up to its buffer. Other
        links (serial) send as before, message by message. A send failure of the
        datagram is counted in ``tx_errors``; the senders inside the block have already
        reported success (the bytes were queued)."""
        conn = self._conn
        if not isinstance(conn, mavutil.mavudp):
            yield
            return
        queued = io.BytesIO()     # pymavlink's encoder writes each packed message to it
        with self._send_lock:
            conn.mav.file = queued
        try:
            yield
        finally:
            with self._send_lock:
                conn.mav.file = conn
                if queued.tell():
                    try:
                        conn.write(queued.getvalue())
                    except Exception as e:
                        self.tx_errors += 1
                        self._error_once('tx-' + type(e).__name__, f'MAVLink send error: {e!r}')

    def send_heartbeat(self) -> bool:
        ok = self._send(lambda mav: mav.heartbeat_send(
            MAV_TYPE_ONBOARD_CONTROLLER, MAV_AUTOPILOT_INVALID, 0, 0, MAV_STATE_ACTIVE))
        if self.announce_gcs:
            self._send(self._gcs_heartbeat)
        return ok

    @staticmethod
    def _gcs_heartbeat(mav) -> None:
        # Same system, its own component (a GCS's): PX4 then streams STATUSTEXT to us.
        own = mav.srcComponent
        mav.srcComponent = MAV_COMP_ID_MISSIONPLANNER
        try:
            mav.heartbeat_send(MAV_TYPE_GCS, MAV_AUTOPILOT_INVALID, 0, 0, MAV_STATE_ACTIVE)
        finally:
            mav.srcComponent = own

    def send_command(self, command: int, params, confirmation: int = 0) -> bool:
        p = [float(x) for x in params]
        return self._send(lambda mav: mav.command_long_send(
            self.target_system, self.target_component, int(command), int(confirmation) & 0xFF,
            *p))

    def send_setpoint(self, position_ned, yaw_ned: float, velocity_ned=None) -> bool:
        """SET_POSITION_TARGET_LOCAL_NED: position (+ velocity feed-forward) + yaw."""
        if velocity_ned is None:
            mask, vel = px4.TYPE_MASK_POSITION_YAW, (0.0, 0.0, 0.0)
        else:
            mask, vel = px4.TYPE_MASK_POSITION_VELOCITY_YAW, velocity_ned
        x, y, z = (float(v) for v in position_ned)
        vx, vy, vz = (float(v) for v in vel)
        ok = self._send(lambda mav: mav.set_position_target_local_ned_send(
            self._time_boot_ms(), self.target_system, self.target_component,
            px4.FRAME_LOCAL_NED, mask, x, y, z, vx, vy, vz, 0.0, 0.0, 0.0, float(yaw_ned), 0.0))
        if ok:
            self.tx_setpoints += 1
        return ok

    def send_lockstep_ack(self, next_due: float) -> bool:
        """Lockstep with the embedded simulator: SYSTEM_TIME whose ``time_boot_ms`` is
        the sim time [s] of this node's next control tick.

        Sent after the tick's commands and setpoint on the same socket, so the simulator,
        which stops its clock there until the next ack, has them all when it advances.
        ``time_unix_usec`` is 0 ("unknown"): PX4 would otherwise set its clock from it.
        """
        # Rounded up: the simulator stops at the first step at or after it.
        ms = max(math.ceil(next_due * 1000.0 - 1e-6), 0) & 0xFFFFFFFF
        return self._send(lambda mav: mav.system_time_send(0, ms))

    @staticmethod
    def stamp_usec(age: float = 0.0) -> int:
        """A timestamp [us] in the time base of our TIMESYNC answers (this host's
        monotonic clock) for a sample taken ``age`` [s] ago."""
        return time.monotonic_ns() // 1000 - int(round(max(age, 0.0) * 1e6))

    def send_vision(self, usec: int, position_ned, rpy_ned) -> bool:
        """VISION_POSITION_ESTIMATE: position NED [m], roll/pitch/yaw of FRD in NED [rad]."""
        x, y, z = (float(v) for v in position_ned)
        r, p, yw = (float(v) for v in rpy_ned)
        return self._send(lambda mav: mav.vision_position_estimate_send(
            int(usec), x, y, z, r, p, yw))
