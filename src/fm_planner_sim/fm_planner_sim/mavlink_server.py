"""The simulator's MAVLink 2 link over UDP, shaped like PX4 SITL's offboard (onboard) link.

One UDP socket bound to the listen port (PX4: 14580) sends to the offboard API port
(PX4: 14540), so a client on ``udpin:0.0.0.0:14540`` that answers to where packets come
from reaches the vehicle, exactly as with PX4 SITL. COMMAND_ACKs go to the address the
command came from; telemetry and STATUSTEXT go to the configured partner and to every
address heard from in the last few seconds (e.g. a second "pilot" client).

:class:`MavlinkServer` translates between MAVLink messages and :class:`Px4Model`; it
schedules the telemetry streams in sim time. Nothing here touches rclpy.
"""

from __future__ import annotations

import errno
import math
import os
import socket
from dataclasses import dataclass
from typing import Callable, Iterable, Optional

os.environ.setdefault('MAVLINK20', '1')
from pymavlink.dialects.v20 import common as mavlink  # noqa: E402

from .dynamics import ControlCommand, VehicleState  # noqa: E402
from .px4_model import MAV_FRAME_LOCAL_NED, CommandReply, Px4Model, Result  # noqa: E402

MAV_AUTOPILOT_PX4 = mavlink.MAV_AUTOPILOT_PX4
MAV_TYPE_QUADROTOR = mavlink.MAV_TYPE_QUADROTOR
MAV_TYPE_GCS = mavlink.MAV_TYPE_GCS

#: Default stream rates [Hz, sim time]. PX4's onboard link sends ATTITUDE at 100 Hz;
#: 50 Hz is the default here to spare the CPU (set ``attitude: 100`` to match).
DEFAULT_RATES = {
    'HEARTBEAT': 1.0,
    'LOCAL_POSITION_NED': 30.0,
    'ATTITUDE': 50.0,
    'EXTENDED_SYS_STATE': 5.0,
    'SYS_STATUS': 5.0,
    'POSITION_TARGET_LOCAL_NED': 10.0,
}
PEER_TIMEOUT = 5.0  # [s wall] an address that sent nothing this long gets no telemetry

CMD_SET_MESSAGE_INTERVAL = 511
CMD_REQUEST_MESSAGE = 512

# SYS_STATUS sensor bits a healthy quad reports: gyro, accel, mag, baro, rate/attitude/
# z-altitude/xy-position control, motor outputs, AHRS.
_SENSORS = (1 | 2 | 4 | 8 | 1024 | 2048 | 4096 | 8192 | 32768 | 2097152)


class MavlinkLink:
    """A UDP socket speaking MAVLink 2 with a pymavlink encoder/decoder.

    Args:
        host: partner address telemetry goes to.
        send_port: partner port (PX4 SITL: 14540).
        listen_port: local port to bind (PX4 SITL: 14580).
        bind_address: local address to bind.
        sysid, compid: our system and component ids.
    """

    def __init__(self, host: str = '127.0.0.1', send_port: int = 14540,
                 listen_port: int = 14580, bind_address: str = '0.0.0.0', sysid: int = 1,
                 compid: int = 1):
        for name, port in (('send_port', send_port), ('listen_port', listen_port)):
            if not (isinstance(port, int) and 0 < port < 65536):
                raise ValueError(f'{name} must be a UDP port 1..65535, got {port!r}')
        self.target = (socket.gethostbyname(host), int(send_port))
        self.sock = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
        self.sock.bind((bind_address, int(listen_port)))
        self.sock.setblocking(False)
        self.mav = mavlink.MAVLink(None, srcSystem=sysid, srcComponent=compid)
        self.mav.robust_parsing = True
        self._parsers: dict[tuple, mavlink.MAVLink] = {}
        self.peers: dict[tuple, float] = {}
        self.rx_packets = 0
        self.rx_bad = 0
        self.tx_errors = 0

    def fileno(self) -> int:
        return self.sock.fileno()

    def close(self) -> None:
        self.sock.close()

    def receive(self, wall_now: float) -> list[tuple[object, tuple]]:
        """All messages waiting on the socket, as ``(message, sender address)``."""
        out = []
        while True:
            try:
                data, addr = self.sock.recvfrom(65535)
            except (BlockingIOError, InterruptedError):
                break
            except OSError as e:
                # ICMP port-unreachable from an earlier send surfaces here on Linux.
                if e.errno in (errno.ECONNREFUSED, errno.ECONNRESET):
                    continue
                raise
            self.rx_packets += 1
            # One decoder per sender: a packet from one peer must not corrupt another's
            # partial frame, and sequence numbers are per sender.
            parser = self._parsers.get(addr)
            if parser is None:
                parser = mavlink.MAVLink(None)
                parser.robust_parsing = True
                self._parsers[addr] = parser
            try:
                msgs = parser.parse_buffer(data) or []
            except Exception:  # pymavlink raises assorted errors on garbage
                self.rx_bad += 1
                parser.buf = bytearray()
                parser.buf_index = 0
                continue
            for m in msgs:
                if m.get_type() == 'BAD_DATA':
                    self.rx_bad += 1
                    continue
                self.peers[addr] = wall_now
                out.append((m, addr))
        return out

    def destinations(self, wall_now: float) -> list[tuple]:
        """The partner plus recently heard peers."""
        if not self.peers:
            return [self.target]
        stale = [a for a, t in self.peers.items() if wall_now - t > PEER_TIMEOUT]
        for a in stale:
            del self.peers[a]
            self._parsers.pop(a, None)
        dst = [self.target]
        dst += [a for a in self.peers if a != self.target]
        return dst

    def send(self, msg, addrs: Iterable[tuple]) -> None:
        """Pack ``msg`` once and send it to each of ``addrs``; nobody listening is fine."""
        self.send_many((msg,), addrs)

    def send_many(self, msgs: Iterable, addrs: Iterable[tuple]) -> None:
        """Pack ``msgs`` in order into one datagram for each of ``addrs`` (as PX4's
        mavlink module fills its datagrams): one send, and one wake of the receiver,
        instead of one per message."""
        parts = []
        for msg in msgs:
            parts.append(msg.pack(self.mav))
            self.mav.seq = (self.mav.seq + 1) % 256
        buf = b''.join(parts)
        for a in addrs:
            try:
                self.sock.sendto(buf, a)
            except OSError:
                # ECONNREFUSED / ENETUNREACH: no listener yet; UDP just drops it.
                self.tx_errors += 1


@dataclass
class _Stream:
    rate: float
    next_due: float = 0.0


class MavlinkServer:
    """PX4-like MAVLink endpoint on top of a :class:`MavlinkLink` and a :class:`Px4Model`.

    Args:
        link: the UDP link.
        model: the commander model.
        rates: stream rates [Hz, sim time]; 0 disables a stream.
        log: callable for one-line log messages.
    """

    def __init__(self, link: MavlinkLink, model: Px4Model, rates: dict | None = None,
                 log: Callable[[str], None] = print, statustext_to_gcs_only: bool = True):
        self.link = link
        self.model = model
        self.sysid = link.mav.srcSystem
        self.compid = link.mav.srcComponent
        rates = {**DEFAULT_RATES, **{k.upper(): float(v) for k, v in (rates or {}).items()}}
        unknown = set(rates) - set(DEFAULT_RATES)
        if unknown:
            raise ValueError(f'unknown telemetry streams: {", ".join(sorted(unknown))}')
        for k, v in rates.items():
            if not (math.isfinite(v) and v >= 0.0):
                raise ValueError(f'telemetry rate {k} must be >= 0, got {v}')
        self.streams = {k: _Stream(v) for k, v in rates.items()}
        self.log = log
        self.pending: list[tuple[float, object, tuple]] = []  # delayed sends (sim time)
        self.commands_ignored = 0
        self.counts: dict[str, int] = {}
        self._wall = 0.0
        #: PX4 streams STATUSTEXT only on links where it heard a GCS heartbeat
        #: (its STATUSTEXT stream); False sends them to every peer.
        self.statustext_to_gcs_only = statustext_to_gcs_only
        self.gcs_peers: set[tuple] = set()
        #: Lockstep: the sim time [ms] of the offboard node's next tick (the
        #: ``time_boot_ms`` of its latest SYSTEM_TIME); None until one arrives.
        self.lockstep_due_ms: int | None = None
        #: The earliest ``next_due`` of the enabled streams [s, sim] (-inf: look again):
        #: most physics steps (250 Hz) have no stream due, and :meth:`tick` ends there.
        self._soonest = -math.inf
        #: Lockstep: the position and attitude go with each sim time sent
        #: (:meth:`send_sim_time`), i.e. once per tick of the offboard node and of the
        #: tick's time, where their streams would give it a sample up to a period old
        #: and 1.5 more messages a tick to parse (their stream rates are then set to 0).
        self.state_with_time = False

    # -- inbound ---------------------------------------------------------------------
    def _for_us(self, target_system: int, target_component: int, allow_broadcast: bool) -> bool:
        sys_ok = target_system == self.sysid or (allow_broadcast and target_system == 0)
        comp_ok = target_component in (0, self.compid)
        return sys_ok and comp_ok

    def handle(self, msg, addr: tuple, now: float) -> None:
        """Dispatch one received message at sim time ``now`` [s]."""
        t = msg.get_type()
        self.counts[t] = self.counts.get(t, 0) + 1
        m = self.model
        if t == 'COMMAND_LONG':
            if not self._for_us(msg.target_system, msg.target_component, True):
                self.commands_ignored += 1
                return
            params = (msg.param1, msg.param2, msg.param3, msg.param4, msg.param5, msg.param6,
                      msg.param7)
            self._command(msg.command, params, msg, addr, now)
        elif t == 'COMMAND_INT':
            if not self._for_us(msg.target_system, msg.target_component, True):
                self.commands_ignored += 1
                return
            params = (msg.param1, msg.param2, msg.param3, msg.param4, float(msg.x),
                      float(msg.y), msg.z)
            self._command(msg.command, params, msg, addr, now)
        elif t == 'SET_POSITION_TARGET_LOCAL_NED':
            # PX4 takes setpoints only when addressed to it exactly (no broadcast).
            if not self._for_us(msg.target_system, msg.target_component, False):
                m.setpoints_ignored += 1
                return
            m.handle_setpoint(msg.coordinate_frame, msg.type_mask, (msg.x, msg.y, msg.z),
                              (msg.vx, msg.vy, msg.vz), (msg.afx, msg.afy, msg.afz), msg.yaw,
                              msg.yaw_rate, now)
        elif t == 'SET_MODE':
            if msg.target_system == self.sysid:
                m.set_mode(msg.base_mode, msg.custom_mode, now)
        elif t in ('VISION_POSITION_ESTIMATE', 'ODOMETRY'):
            m.handle_vision(now)
        elif t == 'SYSTEM_TIME':
            due = int(msg.time_boot_ms)
            if self.lockstep_due_ms is None or due > self.lockstep_due_ms:
                self.lockstep_due_ms = due
        elif t == 'HEARTBEAT' and msg.type == MAV_TYPE_GCS:
            self.gcs_peers.add(addr)

    def _command(self, command: int, params, msg, addr, now: float) -> None:
        if command == CMD_SET_MESSAGE_INTERVAL:
            reply = self._set_interval(params, now)
        elif command == CMD_REQUEST_MESSAGE:
            reply = self._request_message(params, addr, now)
        else:
            reply = self.model.handle_command(command, params, now)
        ack = mavlink.MAVLink_command_ack_message(
            command, int(reply.result), 0, 0, msg.get_srcSystem(), msg.get_srcComponent())
        self.link.send(ack, [addr])
        for k in range(1, reply.acks):
            # PX4 SITL answers DO_SET_MODE twice, a few ms apart.
            self.pending.append((now + 0.003 * k, ack, addr))
        self.flush_statustexts()

    def _stream_for_msgid(self, msgid: float) -> Optional[str]:
        if not math.isfinite(msgid):
            return None
        cls = mavlink.mavlink_map.get(int(msgid))
        if cls is None:
            return None
        name = cls.msgname
        return name if name in self.streams else None

    def _set_interval(self, params, now: float) -> CommandReply:
        name = self._stream_for_msgid(params[0])
        if name is None or not math.isfinite(params[1]):
            return CommandReply(Result.DENIED)
        us = params[1]
        if us == -1:
            rate = 0.0
        elif us == 0:
            rate = DEFAULT_RATES[name]
        elif us > 0:
            rate = 1e6 / us
        else:
            return CommandReply(Result.DENIED)
        self.streams[name] = _Stream(rate, now)
        self._soonest = -math.inf
        return CommandReply(Result.ACCEPTED)

    def _request_message(self, params, addr, now: float) -> CommandReply:
        name = self._stream_for_msgid(params[0])
        if name is None:
            return CommandReply(Result.DENIED)
        msg = self._build(name, now)
        if msg is not None:
            self.link.send(msg, [addr])
        return CommandReply(Result.ACCEPTED)

    # -- outbound --------------------------------------------------------------------
    def send_sim_time(self, t_ns: int) -> None:
        """Lockstep: the sim time [ns] as SYSTEM_TIME (``time_unix_usec`` 0: "unknown",
        ``time_boot_ms`` the sim time, floored), sent after that time's telemetry. The
        offboard node (the executor) takes its clock from it and runs its tick.

        With :attr:`state_with_time`, LOCAL_POSITION_NED and ATTITUDE of that time go
        just before it."""
        msgs = []
        if self.state_with_time:
            for name in ('LOCAL_POSITION_NED', 'ATTITUDE'):
                msg = self._build(name, t_ns * 1e-9)
                if msg is not None:
                    msgs.append(msg)
        msgs.append(mavlink.MAVLink_system_time_message(
            0, (int(t_ns) // 1_000_000) & 0xFFFFFFFF))
        self.link.send_many(msgs, self.link.destinations(self._wall))

    def set_wall(self, wall_now: float) -> None:
        self._wall = wall_now

    def flush_statustexts(self) -> None:
        """Send STATUSTEXT for everything the model said since the last call."""
        if not self.model.statustexts:
            return  # the usual physics step (this runs after each)
        for sev, text in self.model.pop_statustexts():
            data = text.encode('utf-8')
            chunks = [data[i:i + 50] for i in range(0, max(len(data), 1), 50)]
            # MAVLink 2: multi-chunk texts share an id; a one-chunk text uses id 0.
            sid = (self.link.mav.seq + 1) if len(chunks) > 1 else 0
            dst = [a for a in self.link.destinations(self._wall)
                   if not self.statustext_to_gcs_only or a in self.gcs_peers]
            for k, c in enumerate(chunks):
                if dst:
                    self.link.send(mavlink.MAVLink_statustext_message(sev, c, sid, k), dst)
            self.log(f'STATUSTEXT [{sev}] {text}')

    def tick(self, now: float, est: VehicleState, cmd: ControlCommand) -> None:
        """Send delayed packets and every stream that is due at sim time ``now`` [s]."""
        if self.pending:
            due = [p for p in self.pending if p[0] <= now]
            if due:
                self.pending = [p for p in self.pending if p[0] > now]
                for _, msg, addr in due:
                    self.link.send(msg, [addr])
        self._est, self._cmd = est, cmd
        if now < self._soonest:
            return
        dst = None
        soonest = math.inf
        for name, s in self.streams.items():
            if s.rate <= 0.0:
                continue
            due = s.next_due
            if now >= due:
                period = 1.0 / s.rate
                # Keep the phase; if far behind (e.g. a stall), restart from now.
                due = s.next_due = due + period if now - due < period else now + period
                msg = self._build(name, now)
                if msg is not None:
                    if dst is None:
                        dst = self.link.destinations(self._wall)
                    self.link.send(msg, dst)
            if due < soonest:
                soonest = due
        self._soonest = soonest

    def _build(self, name: str, now: float):
        m = self.model
        est: VehicleState = getattr(self, '_est', m.state)
        ms = int(round(now * 1000.0)) & 0xFFFFFFFF   # nearest: a float sum of steps
        if name == 'HEARTBEAT':
            return mavlink.MAVLink_heartbeat_message(MAV_TYPE_QUADROTOR, MAV_AUTOPILOT_PX4,
                                                     m.base_mode, m.custom_mode,
                                                     m.system_status, 3)
        if name == 'LOCAL_POSITION_NED':
            if not m.position_valid:
                return None
            p, v = est.pos, est.vel
            return mavlink.MAVLink_local_position_ned_message(ms, p[0], p[1], p[2], v[0], v[1],
                                                              v[2])
        if name == 'ATTITUDE':
            r = est.rates
            return mavlink.MAVLink_attitude_message(ms, est.roll, est.pitch, est.yaw, r[0], r[1],
                                                    r[2])
        if name == 'EXTENDED_SYS_STATE':
            return mavlink.MAVLink_extended_sys_state_message(0, int(m.landed_state))
        if name == 'SYS_STATUS':
            return mavlink.MAVLink_sys_status_message(_SENSORS, _SENSORS, _SENSORS, 250, 16000,
                                                      -1, 100, 0, 0, 0, 0, 0, 0)
        if name == 'POSITION_TARGET_LOCAL_NED':
            cmd: ControlCommand = getattr(self, '_cmd', None)
            if cmd is None or not cmd.motors:
                return None
            mask = 0
            vals = []
            for bits, vec in (((1, 2, 4), cmd.pos), ((8, 16, 32), cmd.vel),
                              ((64, 128, 256), cmd.acc)):
                for b, v in zip(bits, vec):
                    if v is None:
                        mask |= b
                    vals.append(0.0 if v is None else float(v))
            if cmd.yaw is None:
                mask |= 1024
            if cmd.yaw_rate is None:
                mask |= 2048
            return mavlink.MAVLink_position_target_local_ned_message(
                ms, MAV_FRAME_LOCAL_NED, mask, *vals, cmd.yaw or 0.0, cmd.yaw_rate or 0.0)
        return None
