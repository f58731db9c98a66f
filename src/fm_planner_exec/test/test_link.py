"""MavlinkLink over real UDP against a pymavlink 'vehicle' socket in the test."""

import os
import socket
import threading
import time

import pytest

os.environ.setdefault('MAVLINK20', '1')
from pymavlink.dialects.v20 import common as mavlink  # noqa: E402

from fm_planner_ros.testing import free_udp_port, wait_for  # noqa: E402
from fm_planner_exec import px4  # noqa: E402
from fm_planner_exec.mavlink_link import AckTimeout, LinkError, MavlinkLink  # noqa: E402


class Vehicle:
    """A UDP peer that speaks as sysid 1 / compid 1 and answers commands twice."""

    def __init__(self, link_port: int, sysid: int = 1):
        self.sock = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
        self.sock.bind(('127.0.0.1', 0))
        self.sock.settimeout(0.1)
        self.dst = ('127.0.0.1', link_port)
        self.mav = mavlink.MAVLink(None, srcSystem=sysid, srcComponent=1)
        self.parser = mavlink.MAVLink(None)
        self.parser.robust_parsing = True
        self.received = []
        self.datagrams = []     # the message types of each datagram received
        self.acks = 2
        self.stop = threading.Event()
        self.thread = threading.Thread(target=self._rx, daemon=True)
        self.thread.start()

    def send(self, msg, mav=None):
        self.sock.sendto(msg.pack(mav or self.mav), self.dst)

    def raw(self, data: bytes):
        self.sock.sendto(data, self.dst)

    def heartbeat(self, custom_mode, armed=False):
        base = px4.MODE_FLAG_CUSTOM_MODE_ENABLED | (px4.MODE_FLAG_SAFETY_ARMED if armed else 0)
        self.send(mavlink.MAVLink_heartbeat_message(2, 12, base, custom_mode, 3, 3))

    def _rx(self):
        while not self.stop.is_set():
            try:
                data, _ = self.sock.recvfrom(4096)
            except socket.timeout:
                continue
            except OSError:
                return
            msgs = self.parser.parse_buffer(data) or []
            self.datagrams.append([m.get_type() for m in msgs])
            for m in msgs:
                self.received.append((time.monotonic(), m))
                if m.get_type() == 'COMMAND_LONG':
                    for _ in range(self.acks):
                        self.send(mavlink.MAVLink_command_ack_message(
                            m.command, 0, 0, 0, m.get_srcSystem(), m.get_srcComponent()))

    def of_type(self, t):
        return [m for _, m in self.received if m.get_type() == t]

    def close(self):
        self.stop.set()
        self.thread.join(1.0)
        self.sock.close()


@pytest.fixture
def pair():
    port = free_udp_port()
    link = MavlinkLink(f'udpin:127.0.0.1:{port}', heartbeat_period=0.2).open()
    veh = Vehicle(port)
    yield link, veh
    link.close()
    veh.close()


def test_snapshot_from_heartbeat_position_and_landed_state(pair):
    link, veh = pair
    offboard = px4.custom_mode(px4.MAIN_OFFBOARD)
    veh.heartbeat(offboard, armed=True)
    veh.send(mavlink.MAVLink_local_position_ned_message(10, 1.0, 2.0, -3.0, 0.1, 0.2, -0.3))
    veh.send(mavlink.MAVLink_attitude_message(10, 0.01, 0.02, 1.5, 0, 0, 0))
    veh.send(mavlink.MAVLink_extended_sys_state_message(0, px4.LANDED_IN_AIR))
    assert wait_for(lambda: link.snapshot().landed_state == px4.LANDED_IN_AIR, 3.0)
    s = link.snapshot()
    assert s.custom_mode == offboard and s.armed
    assert s.position_ned == (1.0, 2.0, -3.0)
    assert s.velocity_ned == pytest.approx((0.1, 0.2, -0.3))
    assert s.attitude == pytest.approx((0.01, 0.02, 1.5))
    assert s.link_ok(time.monotonic(), 1.0)
    time.sleep(0.6)
    assert not link.snapshot().link_ok(time.monotonic(), 0.5)   # heartbeats stopped


def test_own_heartbeat_is_an_onboard_controller(pair):
    link, veh = pair
    veh.heartbeat(0)    # udpin answers to whoever spoke last
    assert wait_for(lambda: len(veh.of_type('HEARTBEAT')) >= 6, 3.0)
    beats = veh.of_type('HEARTBEAT')
    own = [hb for hb in beats if hb.get_srcComponent() == 191]
    assert own and all(hb.type == 18 and hb.autopilot == 8 and hb.get_srcSystem() == 1
                       for hb in own)
    # ... and a GCS's from component 190, so PX4 sends us its STATUSTEXTs.
    gcs = [hb for hb in beats if hb.get_srcComponent() == 190]
    assert gcs and all(hb.type == 6 and hb.autopilot == 8 and hb.get_srcSystem() == 1
                       for hb in gcs)
    assert {hb.get_srcComponent() for hb in beats} == {190, 191}


def test_gcs_heartbeat_can_be_left_out():
    port = free_udp_port()
    link = MavlinkLink(f'udpin:127.0.0.1:{port}', heartbeat_period=0.2,
                       announce_gcs=False).open()
    veh = Vehicle(port)
    try:
        veh.heartbeat(0)
        assert wait_for(lambda: len(veh.of_type('HEARTBEAT')) >= 3, 3.0)
        assert {hb.get_srcComponent() for hb in veh.of_type('HEARTBEAT')} == {191}
    finally:
        link.close()
        veh.close()


def test_double_ack_and_wait_ack(pair):
    link, veh = pair
    veh.heartbeat(0)
    assert wait_for(lambda: veh.of_type('HEARTBEAT'), 3.0)
    t0 = link.clock()
    link.send_command(px4.CMD_DO_SET_MODE, (1, 6, 0, 0, 0, 0, 0))
    ack = link.wait_ack(px4.CMD_DO_SET_MODE, 2.0, since=t0)
    assert ack.result == px4.RESULT_ACCEPTED and ack.time >= t0
    time.sleep(0.2)     # the duplicate arrives; it refreshes, it does not confuse
    assert link.snapshot().acks[px4.CMD_DO_SET_MODE].result == px4.RESULT_ACCEPTED
    with pytest.raises(AckTimeout):
        link.wait_ack(px4.CMD_COMPONENT_ARM_DISARM, 0.3)
    cmds = veh.of_type('COMMAND_LONG')
    assert cmds[0].target_system == 1 and cmds[0].target_component == 1
    assert (cmds[0].param1, cmds[0].param2) == (1.0, 6.0)


def test_setpoint_encoding(pair):
    link, veh = pair
    veh.heartbeat(0)
    assert wait_for(lambda: veh.of_type('HEARTBEAT'), 3.0)
    link.send_setpoint((1.0, 2.0, -0.5), 0.3)
    link.send_setpoint((1.0, 2.0, -0.5), 0.3, velocity_ned=(0.5, 0.0, 0.0))
    assert wait_for(lambda: len(veh.of_type('SET_POSITION_TARGET_LOCAL_NED')) == 2, 3.0)
    a, b = veh.of_type('SET_POSITION_TARGET_LOCAL_NED')
    assert a.type_mask == 2552 and b.type_mask == 2496
    assert a.coordinate_frame == 1 and (a.x, a.y, a.z) == (1.0, 2.0, -0.5)
    assert a.yaw == pytest.approx(0.3) and b.vx == 0.5
    assert a.target_system == 1 and a.target_component == 1


def test_a_batch_goes_out_as_one_datagram_in_order(pair):
    """A control tick's command, setpoint and lockstep ack: one datagram, the messages in
    the order sent (the simulator parses them in that order); outside a batch each
    message is a datagram of its own."""
    link, veh = pair
    veh.acks = 0
    veh.heartbeat(0)
    assert wait_for(lambda: veh.of_type('HEARTBEAT'), 3.0)
    with link.batch():
        assert link.send_command(400, [1.0] + [0.0] * 6)
        assert link.send_setpoint((1.0, 2.0, -0.5), 0.3)
        assert link.send_lockstep_ack(1.25)
        time.sleep(0.05)    # nothing may leave before the block ends
        assert not [d for d in veh.datagrams if 'SYSTEM_TIME' in d]
    assert wait_for(lambda: [d for d in veh.datagrams if 'SYSTEM_TIME' in d], 3.0)
    batch = [d for d in veh.datagrams if 'SYSTEM_TIME' in d]
    assert [[t for t in d if t != 'HEARTBEAT'] for d in batch] == [
        ['COMMAND_LONG', 'SET_POSITION_TARGET_LOCAL_NED', 'SYSTEM_TIME']]
    assert veh.of_type('SYSTEM_TIME')[-1].time_boot_ms == 1250
    link.send_setpoint((1.0, 2.0, -0.5), 0.3)
    link.send_lockstep_ack(1.3)
    assert wait_for(lambda: len([d for d in veh.datagrams if 'SYSTEM_TIME' in d]) == 2, 3.0)
    assert [d for d in veh.datagrams if 'SYSTEM_TIME' in d][-1] == ['SYSTEM_TIME']
    assert link.tx_errors == 0


def test_junk_and_foreign_systems_are_dropped(pair):
    link, veh = pair
    veh.raw(b'\xfd\x09garbage that is not mavlink \x00\xff' * 3)
    veh.raw(os.urandom(200))

    def beat():
        # A vehicle keeps talking; the parser must resynchronise after the junk.
        veh.heartbeat(px4.custom_mode(px4.MAIN_AUTO, px4.SUB_AUTO_LOITER))
        return link.snapshot().custom_mode is not None
    assert wait_for(beat, 3.0, period=0.05)
    assert link.rx_bad >= 1
    s = link.snapshot()
    assert s.custom_mode == px4.custom_mode(px4.MAIN_AUTO, px4.SUB_AUTO_LOITER)
    assert not s.armed
    # Another system's heartbeat (armed, odd mode) must not change what we see.
    other = mavlink.MAVLink(None, srcSystem=42, srcComponent=1)
    for _ in range(3):
        veh.send(mavlink.MAVLink_heartbeat_message(2, 12, 129, 123, 3, 3), mav=other)
    assert wait_for(lambda: link.rx_foreign >= 1, 3.0)
    assert link.snapshot().custom_mode == px4.custom_mode(px4.MAIN_AUTO, px4.SUB_AUTO_LOITER)
    assert not link.snapshot().armed
    # Still alive after the junk.
    veh.heartbeat(px4.custom_mode(px4.MAIN_OFFBOARD))
    assert wait_for(lambda: px4.is_offboard(link.snapshot().custom_mode), 3.0)
    assert link._threads[0].is_alive()


def test_statustext_chunks_are_joined(pair):
    link, veh = pair
    long = 'Arming denied: Resolve system health failures first, and then some more'
    veh.send(mavlink.MAVLink_statustext_message(2, long[:50].encode(), 7, 0))
    veh.send(mavlink.MAVLink_statustext_message(2, long[50:].encode(), 7, 1))
    veh.send(mavlink.MAVLink_statustext_message(6, b'Takeoff detected', 0, 0))
    assert wait_for(lambda: len(link.snapshot().statustexts) == 2, 3.0)
    texts = [t.text for t in link.snapshot().statustexts]
    assert texts == [long, 'Takeoff detected']


def test_bad_connection_is_a_link_error():
    with pytest.raises(LinkError):
        MavlinkLink('/dev/does-not-exist-ttyFMP', 921600).open()
    with pytest.raises(LinkError):
        MavlinkLink('udpin:300.1.1.1:14540').open()


def test_timesync_requests_are_answered_in_the_vision_stamp_base():
    """PX4's time sync: a TIMESYNC request (tc1 = 0) gets our monotonic time [ns] in tc1
    and its ts1 back; vision stamps use the same clock, minus the sample's age; with
    timesync_rate_hz the vehicle is asked for faster requests on its first heartbeats."""
    port = free_udp_port()
    link = MavlinkLink(f'udpin:127.0.0.1:{port}', heartbeat_period=0.2,
                       timesync_rate_hz=50.0, answer_timesync=True).open()
    veh = Vehicle(port)
    try:
        veh.heartbeat(0)
        t0 = time.monotonic_ns()
        veh.send(mavlink.MAVLink_timesync_message(0, 123456789))
        assert wait_for(lambda: veh.of_type('TIMESYNC'), 3.0)
        reply = veh.of_type('TIMESYNC')[0]
        assert reply.ts1 == 123456789 and t0 <= reply.tc1 <= time.monotonic_ns()
        assert link.timesync_replies == 1
        veh.send(mavlink.MAVLink_timesync_message(5, 1))      # a reply, not a request
        veh.heartbeat(0)
        assert wait_for(lambda: len(veh.of_type('COMMAND_LONG')) >= 2, 3.0)
        req = [c for c in veh.of_type('COMMAND_LONG') if c.command == 511]
        assert req and req[0].param1 == 111 and req[0].param2 == pytest.approx(20000.0)
        assert link.timesync_replies == 1
        now_us = time.monotonic_ns() // 1000
        assert abs(link.stamp_usec(age=0.25) - (now_us - 250000)) < 5000
    finally:
        link.close()
        veh.close()


def test_messages_before_the_clock_has_a_time_are_dropped_not_stamped_zero():
    """Sim time before the first /clock: a heartbeat stamped 0 looked 2.6 s old at the
    first tick of a lockstep executor started late and gave LINK_LOST at once. Until
    the clock has a time nothing is taken; afterwards every message counts."""
    port = free_udp_port()
    now = [None]
    link = MavlinkLink(f'udpin:127.0.0.1:{port}', heartbeat_period=0.2,
                       clock=lambda: now[0]).open()
    veh = Vehicle(port)
    try:
        veh.heartbeat(0)
        assert wait_for(lambda: link.rx_untimed >= 1, 3.0)
        assert link.snapshot().heartbeat_time is None and link.rx_messages == 0
        now[0] = 2.6
        veh.heartbeat(0)
        assert wait_for(lambda: link.snapshot().heartbeat_time == 2.6, 3.0)
        assert link.snapshot().link_ok(2.7, 2.5)
    finally:
        link.close()
        veh.close()


def test_the_simulators_clock_arrives_after_the_telemetry_sent_before_it():
    """Lockstep: SYSTEM_TIME with time_unix_usec 0 is the simulator's clock. The callback
    gets it [ns] on the receive thread once what was sent before it is in the snapshot,
    needs no clock of its own (the first one sets it), and PX4's own SYSTEM_TIME (a
    Unix time) is not taken for it."""
    port = free_udp_port()
    got = []
    link = MavlinkLink(f'udpin:127.0.0.1:{port}', heartbeat_period=0.2, clock=lambda: None)

    def on_time(ns):
        got.append((ns, link.rx_untimed, threading.current_thread().name))

    link.on_sim_time = on_time
    link.open()
    veh = Vehicle(port)
    try:
        veh.send(mavlink.MAVLink_system_time_message(1_798_000_000_000_000, 1234))  # PX4's
        veh.heartbeat(0)
        veh.send(mavlink.MAVLink_local_position_ned_message(10, 1.0, 2.0, -3.0, 0, 0, 0))
        veh.send(mavlink.MAVLink_system_time_message(0, 2050))
        assert wait_for(lambda: got, 3.0)
        veh.send(mavlink.MAVLink_system_time_message(0, 2100))
        assert wait_for(lambda: len(got) >= 2, 3.0)
        # The three before it were handled (untimed: no clock yet) before the first.
        assert got == [(2_050_000_000, 3, 'mavlink-rx'), (2_100_000_000, 3, 'mavlink-rx')]
    finally:
        link.close()
        veh.close()
