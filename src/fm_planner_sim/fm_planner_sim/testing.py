"""Test helpers: a minimal pymavlink client for the simulator, and a way to start it.

:class:`MavClient` plays the offboard computer on the simulator's send port (like a
client on ``udpin:0.0.0.0:14540``): it records every message with its arrival time in a
background thread and sends commands and setpoints to wherever the vehicle's packets
come from. Not used at run time.
"""

from __future__ import annotations

import math
import os
import socket
import threading
import time
from dataclasses import dataclass
from typing import Callable, Optional

os.environ.setdefault('MAVLINK20', '1')
from pymavlink.dialects.v20 import common as mavlink  # noqa: E402

POS_YAW_MASK = 2552     # position + yaw (0x09F8)
POS_ONLY_MASK = 3576    # position only


@dataclass
class Received:
    t: float          # time.monotonic() at arrival [s]
    msg: object


class MavClient:
    """Offboard-side MAVLink endpoint bound to ``port`` on localhost.

    Args:
        port: local port (the simulator's ``--send-port``).
        vehicle: the vehicle's address; learnt from the first packet when None.
        sysid, compid: our ids (an onboard computer: 1/191; a GCS: 255/190).
        gcs_heartbeat: send a MAV_TYPE_GCS heartbeat at 1 Hz once the vehicle is known
            (PX4, and the simulator, send STATUSTEXT only to links that do).
    """

    def __init__(self, port: int, vehicle: Optional[tuple] = None, sysid: int = 255,
                 compid: int = 190, gcs_heartbeat: bool = True):
        self.sock = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
        self.sock.bind(('127.0.0.1', port))
        self.sock.settimeout(0.1)
        self.mav = mavlink.MAVLink(None, srcSystem=sysid, srcComponent=compid)
        self.mav.robust_parsing = True
        self.vehicle = vehicle
        self.gcs_heartbeat = gcs_heartbeat
        self._next_hb = 0.0
        self.log: list[Received] = []
        self._lock = threading.Lock()
        self._stop = threading.Event()
        self._stream: Optional[threading.Thread] = None
        self._stream_stop = threading.Event()
        self._rx = threading.Thread(target=self._run, daemon=True)
        self._rx.start()

    # -- receiving -------------------------------------------------------------------
    def _run(self) -> None:
        parser = mavlink.MAVLink(None)
        parser.robust_parsing = True
        while not self._stop.is_set():
            if self.gcs_heartbeat and self.vehicle is not None \
                    and time.monotonic() >= self._next_hb:
                self._next_hb = time.monotonic() + 1.0
                try:
                    self.send(mavlink.MAVLink_heartbeat_message(
                        mavlink.MAV_TYPE_GCS, mavlink.MAV_AUTOPILOT_INVALID, 0, 0, 4, 3))
                except OSError:
                    pass
            try:
                data, addr = self.sock.recvfrom(65535)
            except (socket.timeout, OSError):
                continue
            if self.vehicle is None:
                self.vehicle = addr
            t = time.monotonic()
            for m in parser.parse_buffer(data) or []:
                if m.get_type() != 'BAD_DATA':
                    with self._lock:
                        self.log.append(Received(t, m))

    def messages(self, mtype: Optional[str] = None, since: float = 0.0) -> list[Received]:
        with self._lock:
            return [r for r in self.log if r.t >= since
                    and (mtype is None or r.msg.get_type() == mtype)]

    def last(self, mtype: str):
        with self._lock:
            for r in reversed(self.log):
                if r.msg.get_type() == mtype:
                    return r.msg
        return None

    def wait(self, mtype: str, pred: Callable = lambda m: True, timeout: float = 5.0,
             since: Optional[float] = None) -> Optional[Received]:
        """First message of ``mtype`` (arrived after ``since``) satisfying ``pred``."""
        since = time.monotonic() if since is None else since
        end = time.monotonic() + timeout
        while True:
            for r in self.messages(mtype, since):
                if pred(r.msg):
                    return r
            if time.monotonic() > end:
                return None
            time.sleep(0.01)

    def wait_vehicle(self, timeout: float = 10.0) -> bool:
        end = time.monotonic() + timeout
        while self.vehicle is None and time.monotonic() < end:
            time.sleep(0.02)
        return self.vehicle is not None

    # -- sending ---------------------------------------------------------------------
    def send(self, msg) -> None:
        if self.vehicle is None:
            raise RuntimeError('vehicle address unknown (no packet received yet)')
        buf = msg.pack(self.mav)
        self.mav.seq = (self.mav.seq + 1) % 256
        self.sock.sendto(buf, self.vehicle)

    def send_raw(self, data: bytes) -> None:
        self.sock.sendto(data, self.vehicle)

    def command(self, command: int, *params: float, target_system: int = 1,
                target_component: int = 1, timeout: float = 3.0):
        """Send COMMAND_LONG; returns the first matching COMMAND_ACK (or None)."""
        p = (list(params) + [0.0] * 7)[:7]
        t0 = time.monotonic()
        self.send(mavlink.MAVLink_command_long_message(target_system, target_component,
                                                       command, 0, *p))
        r = self.wait('COMMAND_ACK', lambda m: m.command == command, timeout, since=t0)
        return None if r is None else r.msg

    def setpoint(self, x: float, y: float, z: float, yaw: float = 0.0,
                 type_mask: int = POS_YAW_MASK, frame: int = 1, target_system: int = 1,
                 vel=(0.0, 0.0, 0.0)) -> None:
        """One SET_POSITION_TARGET_LOCAL_NED (NED [m])."""
        ms = int(time.monotonic() * 1000) & 0xFFFFFFFF
        self.send(mavlink.MAVLink_set_position_target_local_ned_message(
            ms, target_system, 1, frame, type_mask, x, y, z, vel[0], vel[1], vel[2],
            0.0, 0.0, 0.0, yaw, 0.0))

    def start_stream(self, target: Callable[[], tuple], rate_hz: float = 20.0, **kw) -> None:
        """Stream setpoints ``target()`` -> (x, y, z) NED at ``rate_hz`` until stopped."""
        self.stop_stream()
        self._stream_stop.clear()

        def loop():
            period = 1.0 / rate_hz
            nxt = time.monotonic()
            while not self._stream_stop.is_set():
                x, y, z = target()
                try:
                    self.setpoint(x, y, z, **kw)
                except OSError:
                    pass
                nxt += period
                self._stream_stop.wait(max(0.0, nxt - time.monotonic()))
        self._stream = threading.Thread(target=loop, daemon=True)
        self._stream.start()

    def stop_stream(self) -> None:
        if self._stream is not None:
            self._stream_stop.set()
            self._stream.join(2.0)
            self._stream = None

    def close(self) -> None:
        self.stop_stream()
        self._stop.set()
        self._rx.join(2.0)
        self.sock.close()

    # -- convenience -------------------------------------------------------------------
    def heartbeat(self):
        return self.last('HEARTBEAT')

    def position(self) -> Optional[tuple]:
        m = self.last('LOCAL_POSITION_NED')
        return None if m is None else (m.x, m.y, m.z)

    def statustexts(self, since: float = 0.0) -> list[str]:
        """STATUSTEXT texts, chunks (MAVLink 2 ``id``/``chunk_seq``) joined again."""
        out: list[str] = []
        open_id = None
        for r in self.messages('STATUSTEXT', since):
            m = r.msg
            sid = getattr(m, 'id', 0)
            if sid and sid == open_id and getattr(m, 'chunk_seq', 0) > 0:
                out[-1] += m.text
            else:
                out.append(m.text)
            open_id = sid or None
        return out


def rate(received: list[Received], skip: float = 0.0) -> float:
    """Mean message rate of a list of arrivals [Hz] (after ``skip`` seconds)."""
    if len(received) < 3:
        return 0.0
    t0 = received[0].t + skip
    ts = [r.t for r in received if r.t >= t0]
    if len(ts) < 3:
        return 0.0
    return (len(ts) - 1) / (ts[-1] - ts[0])


def distance(a, b) -> float:
    return math.dist(a, b)
