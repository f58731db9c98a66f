"""The vehicle process over real UDP MAVLink (pymavlink client, no executor, no ROS)."""

import signal
import socket
import time

import pytest

from fm_planner_ros.testing import executable, free_udp_port, wait_for
from fm_planner_sim.testing import POS_ONLY_MASK, MavClient

pytestmark = pytest.mark.node

LOITER, OFFBOARD, LAND = 50593792, 393216, 100925440


@pytest.fixture
def vehicle(processes):
    """Factory: start ``vehicle --no-ros`` on random ports, return (process, client)."""
    clients = []

    def start(*args, speed=1.0, name='vehicle'):
        send, listen = free_udp_port(), free_udp_port()
        client = MavClient(send)
        clients.append(client)
        p = processes.start([executable('fm_planner_sim', 'vehicle'), '--no-ros',
                             '--send-port', send, '--listen-port', listen,
                             '--speed-factor', speed, *args], name)
        assert client.wait_vehicle(15.0), processes.log(p)
        client.listen_port = listen
        return p, client

    yield start
    for c in clients:
        c.close()


def sim_time(client, wall_t, timeout=3.0):
    """Vehicle sim time [s] at wall time ``wall_t``: the next LOCAL_POSITION_NED stamp."""
    r = client.wait('LOCAL_POSITION_NED', timeout=timeout, since=wall_t)
    assert r is not None, 'no LOCAL_POSITION_NED'
    return r.msg.time_boot_ms / 1000.0


def statustext_time(client, text, since, timeout):
    r = client.wait('STATUSTEXT', lambda m: text in m.text, timeout, since=since)
    assert r is not None, f'no STATUSTEXT {text!r}; got {client.statustexts(since)}'
    return r.t


def test_boot_commands_and_robustness(vehicle, processes):
    p, c = vehicle(speed=2.0)
    hb = c.wait('HEARTBEAT', timeout=5.0, since=0.0).msg
    assert hb.autopilot == 12 and hb.type == 2                    # PX4, quadrotor
    assert hb.custom_mode == LOITER and hb.base_mode == 29        # AUTO.LOITER, disarmed
    # LOCAL_POSITION_NED only once the estimate is valid (1.5 s after boot).
    first = c.wait('LOCAL_POSITION_NED', timeout=5.0, since=0.0).msg
    assert 1.4 <= first.time_boot_ms / 1000.0 <= 1.8
    # s1 starts at map (0, 6): NED x = north = map y.
    assert (first.x, first.y, first.z) == pytest.approx((6.0, 0.0, 0.0), abs=1e-3)
    assert c.command(31000).result == 3                           # UNSUPPORTED
    # Wrong target system: PX4 ignores the command (no ACK at all).
    assert c.command(400, 1, target_system=7, timeout=0.7) is None
    # Garbage, a truncated frame, and a valid frame with a broken CRC: all ignored.
    c.send_raw(b'\x00\xff garbage \xfd\x09')
    good = c.mav.command_long_encode(1, 1, 400, 0, 1, 0, 0, 0, 0, 0, 0).pack(c.mav)
    c.send_raw(good[:7])
    c.send_raw(good[:-1] + bytes([good[-1] ^ 0xFF]))
    time.sleep(0.2)
    assert p.poll() is None
    assert not c.heartbeat().base_mode & 128
    # OFFBOARD without a stream, or with only setpoints PX4 ignores: accepted (PX4 main),
    # but ARM is then refused, with PX4's reason (we announce ourselves as a GCS).
    t0 = time.monotonic()
    assert c.command(176, 1, 6).result == 0
    x, y, z = c.position()
    for _ in range(5):
        c.setpoint(x, y, -1.0, target_system=2)                   # not for us
        c.setpoint(x, y, -1.0, frame=7)                           # unsupported frame
        c.setpoint(x, y, -1.0, type_mask=POS_ONLY_MASK | 512)     # force bit
        time.sleep(0.05)
    assert c.command(400, 1).result == 1                          # TEMPORARILY_REJECTED
    assert wait_for(lambda: any('Arming denied' in t for t in c.statustexts(t0)), 2.0), \
        c.statustexts(t0)
    assert c.command(176, 1, 4, 3).result == 0                    # back to AUTO.LOITER
    # With a live stream: accepted, acknowledged twice a few ms apart, heartbeat follows.
    c.start_stream(lambda: (x, y, -1.0), 20.0)
    time.sleep(0.5)
    t1 = time.monotonic()
    assert c.command(176, 1, 6).result == 0
    assert wait_for(lambda: len(c.messages('COMMAND_ACK', t1)) >= 2, 1.0)
    time.sleep(0.2)
    acks = c.messages('COMMAND_ACK', t1)
    assert len(acks) == 2
    assert acks[0].msg.get_payload() == acks[1].msg.get_payload()  # identical but for seq
    assert 0.0 < acks[1].t - acks[0].t < 0.5                      # 3 ms sim apart
    assert acks[0].msg.target_system == 255                       # addressed to the sender
    assert c.wait('HEARTBEAT', lambda m: m.custom_mode == OFFBOARD, 2.5) is not None
    # Clean shutdown on SIGTERM.
    c.stop_stream()
    assert processes.stop(p, signal.SIGTERM) == 0


def test_offboard_flight_failsafe_landing_and_rearm(vehicle, processes):
    k = 2.0
    p, c = vehicle('--failsafe', 'land', speed=k)     # (PX4 SITL's default is RTL)
    assert c.wait('LOCAL_POSITION_NED', timeout=5.0, since=0.0)
    x, y, _ = c.position()
    target = [x, y, -1.0]
    c.start_stream(lambda: tuple(target), 20.0)
    time.sleep(1.0 / k)
    assert c.command(176, 1, 6).result == 0
    t_arm = time.monotonic()
    ack = c.command(400, 1)
    assert ack is not None and ack.result == 0
    t_ack = c.messages('COMMAND_ACK', t_arm)[0].t
    hb = c.wait('HEARTBEAT', lambda m: m.base_mode & 128, 5.0, since=t_arm)
    assert hb is not None
    s_arm, s_hb = sim_time(c, t_arm), sim_time(c, hb.t)
    # The ACK comes at once, the armed bit 0.5 s (arm_delay) + 0..1 s (heartbeat) later.
    assert sim_time(c, t_ack) - s_arm < 0.1
    assert 0.4 <= s_hb - s_arm <= 1.6
    air = c.wait('EXTENDED_SYS_STATE', lambda m: m.landed_state == 2, 6.0, since=t_arm)
    assert air is not None
    assert 1.4 <= sim_time(c, air.t) - s_arm <= 2.6                # takeoff detected ~2 s
    # Fly to a setpoint 4 m north-west: reached and held.
    target[:] = [x - 3.0, y - 2.0, -1.5]
    assert wait_for(lambda: sum((a - b) ** 2 for a, b in zip(c.position(), target)) < 0.05 ** 2,
                    12.0 / k + 5.0), c.position()
    echo = c.last('POSITION_TARGET_LOCAL_NED')
    assert (echo.x, echo.y, echo.z) == pytest.approx(tuple(target), abs=1e-4)
    # Telemetry rates per second of sim time, within 20 % (sim time from the LPN stamps;
    # wall rates are k times these unless the CPU cannot keep up).
    t_r = time.monotonic()
    time.sleep(2.0)
    t_e = time.monotonic()
    lpn = [r for r in c.messages('LOCAL_POSITION_NED', t_r) if r.t <= t_e]
    span = (lpn[-1].msg.time_boot_ms - lpn[0].msg.time_boot_ms) / 1000.0
    assert span > 2.0
    for name, hz in (('LOCAL_POSITION_NED', 30), ('ATTITUDE', 50), ('EXTENDED_SYS_STATE', 5),
                     ('SYS_STATUS', 5), ('POSITION_TARGET_LOCAL_NED', 10), ('HEARTBEAT', 1)):
        n = len([r for r in c.messages(name, lpn[0].t) if r.t <= lpn[-1].t])
        expected = hz * span
        assert abs(n - expected) <= max(0.2 * expected, 1.0), (name, n, expected)
    # Offboard loss: failsafe 1.2 s (COM_OF_LOSS_T 1.0 + 0.2) after the last setpoint.
    c.stop_stream()
    t_stop = time.monotonic()
    s_stop = sim_time(c, t_stop)
    t_fs = statustext_time(c, 'Failsafe activated', t_stop, 4.0)
    assert sim_time(c, t_fs) - s_stop == pytest.approx(1.2, rel=0.2)
    assert c.wait('HEARTBEAT', lambda m: m.custom_mode == LAND, 2.0, since=t_fs) is not None
    # AUTO.LAND: landing state 4, landed, auto-disarm 2 s after landing.
    assert c.wait('EXTENDED_SYS_STATE', lambda m: m.landed_state == 4, 2.0, since=t_fs)
    t_landed = statustext_time(c, 'Landing detected', t_fs, 10.0)
    t_disarm = statustext_time(c, 'Disarmed by landing', t_landed, 5.0)
    assert sim_time(c, t_disarm) - sim_time(c, t_landed) == pytest.approx(2.0, rel=0.2)
    assert abs(c.position()[2]) < 0.05
    # Back in the last user-selected mode (OFFBOARD), where arming without a stream fails.
    assert c.wait('HEARTBEAT', lambda m: m.custom_mode == OFFBOARD and not m.base_mode & 128,
                  3.0, since=t_disarm) is not None
    t_re = time.monotonic()
    assert c.command(400, 1).result == 1
    # The STATUSTEXT may trail the ACK by a packet: wait for it instead of racing.
    assert wait_for(lambda: 'Arming denied: Resolve system health failures first'
                    in c.statustexts(t_re), 2.0), c.statustexts(t_re)
    assert processes.stop(p) == 0


def test_preflight_auto_disarm_and_nav_land(vehicle, processes):
    k = 5.0
    p, c = vehicle(speed=k)
    assert c.wait('LOCAL_POSITION_NED', timeout=5.0, since=0.0)
    t_arm = time.monotonic()
    assert c.command(400, 1).result == 0                           # armed in AUTO.LOITER
    assert c.wait('HEARTBEAT', lambda m: m.base_mode & 128, 3.0, since=t_arm)
    t_dis = statustext_time(c, 'Disarmed by auto preflight disarming', t_arm, 15.0 / k + 5.0)
    # 10 s after *armed* (0.5 s after the ACK), in sim time.
    assert sim_time(c, t_dis) - sim_time(c, t_arm) == pytest.approx(10.5, rel=0.2)
    # NAV_TAKEOFF, then NAV_LAND -> AUTO.LAND, disarm after touchdown.
    assert c.command(22).result == 0
    assert c.command(400, 1).result == 0
    assert c.wait('EXTENDED_SYS_STATE', lambda m: m.landed_state == 3, 4.0)    # TAKEOFF
    assert wait_for(lambda: c.position()[2] < -1.3, 10.0 / k + 5.0)
    assert c.command(21).result == 0
    assert c.wait('HEARTBEAT', lambda m: m.custom_mode == LAND, 3.0)
    t0 = time.monotonic()
    assert c.wait('HEARTBEAT', lambda m: not m.base_mode & 128, 15.0 / k + 5.0, since=t0)
    assert processes.stop(p) == 0


def test_vision_position_source(vehicle, processes, tmp_path):
    cfg = tmp_path / 'vision.yaml'
    cfg.write_text('px4: {position_source: vision}\n')
    k = 2.0
    p, c = vehicle('--config', cfg, speed=k)
    assert c.wait('HEARTBEAT', timeout=5.0, since=0.0)
    time.sleep(2.0 / k)
    assert c.last('LOCAL_POSITION_NED') is None                     # no position source
    assert c.command(400, 1).result == 1
    stop = []

    def vpe():
        while not stop:
            us = int(time.monotonic() * 1e6)
            c.send(c.mav.vision_position_estimate_encode(us, 6.0, 0.0, 0.0, 0.0, 0.0, 0.0))
            time.sleep(1.0 / 30.0)
    import threading
    th = threading.Thread(target=vpe, daemon=True)
    th.start()
    try:
        assert c.wait('LOCAL_POSITION_NED', timeout=2.0) is not None
        assert c.command(400, 1).result == 0
        assert wait_for(lambda: 'VISION_POSITION_ESTIMATE: ' in processes.log(p), 8.0 / k + 5.0)
    finally:
        stop.append(1)
        th.join(1.0)
    assert processes.stop(p) == 0


def test_collision_log_line(vehicle, processes):
    # Start 2 m south of s1's obstacle o1 (map (0, -1.5)) and fly into it at 0.5 m.
    p, c = vehicle('--start', '0', '-3.5', '0', speed=3.0)
    assert c.wait('LOCAL_POSITION_NED', timeout=5.0, since=0.0)
    c.start_stream(lambda: (-1.5, 0.0, -0.5), 20.0)
    time.sleep(0.4)
    assert c.command(176, 1, 6).result == 0
    assert c.command(400, 1).result == 0
    assert wait_for(lambda: 'SIM REPORT: COLLISION with o1' in processes.log(p), 10.0), \
        processes.log(p)
    c.stop_stream()
    assert processes.stop(p) == 0


def test_second_client_takes_over(vehicle, processes):
    # A "pilot" on another port: gets telemetry once heard, its ACKs, and its mode wins.
    p, c = vehicle(speed=2.0)
    assert c.wait('LOCAL_POSITION_NED', timeout=5.0, since=0.0)
    x, y, _ = c.position()
    c.start_stream(lambda: (x, y, -1.0), 20.0)
    time.sleep(0.5)
    assert c.command(176, 1, 6).result == 0
    pilot = MavClient(free_udp_port(), vehicle=('127.0.0.1', c.listen_port))
    try:
        pilot.send(pilot.mav.heartbeat_encode(6, 8, 0, 0, 0))      # a GCS heartbeat
        assert pilot.wait('HEARTBEAT', timeout=3.0) is not None
        t0 = time.monotonic()
        ack = pilot.command(176, 1, 4, 3)                           # AUTO.LOITER
        assert ack is not None and ack.result == 0
        time.sleep(0.1)
        assert not [a for a in c.messages('COMMAND_ACK', t0)]       # ACKs went to the pilot
        assert c.wait('HEARTBEAT', lambda m: m.custom_mode == LOITER, 2.5, since=t0)
    finally:
        pilot.close()
        c.stop_stream()
    assert processes.stop(p) == 0


def test_nobody_listening(processes):
    # Telemetry into a closed port (ICMP port unreachable) must not hurt the vehicle.
    p = processes.start([executable('fm_planner_sim', 'vehicle'), '--no-ros', '--send-port',
                         free_udp_port(), '--listen-port', free_udp_port(),
                         '--speed-factor', 5], 'lonely')
    time.sleep(3.0)
    assert p.poll() is None, processes.log(p)
    assert processes.stop(p, signal.SIGTERM) == 0


def test_bad_flags_fail_cleanly(processes):
    exe = executable('fm_planner_sim', 'vehicle')
    p = processes.start([exe, '--no-ros', '--scenario', 'no_such_scenario'], 'bad_scenario')
    assert p.wait(20) == 2
    assert 'no_such_scenario' in processes.log(p)
    p = processes.start([exe, '--no-ros', '--speed-factor', 'nan'], 'bad_speed')
    assert p.wait(20) == 2
    # A port in use is reported, not a traceback.
    with socket.socket(socket.AF_INET, socket.SOCK_DGRAM) as s:
        s.bind(('0.0.0.0', 0))
        port = s.getsockname()[1]
        p = processes.start([exe, '--no-ros', '--listen-port', port], 'port_in_use')
        assert p.wait(20) == 2
        assert 'Address already in use' in processes.log(p)


def test_statustext_only_to_a_link_that_announced_a_gcs(vehicle, processes):
    """As PX4's STATUSTEXT stream: a peer that never sent a GCS heartbeat gets no text."""
    p, c = vehicle()
    quiet = MavClient(free_udp_port(), vehicle=('127.0.0.1', c.listen_port),
                      gcs_heartbeat=False)
    try:
        quiet.send(quiet.mav.heartbeat_encode(18, 8, 0, 0, 4))    # an onboard controller
        assert quiet.wait('HEARTBEAT', timeout=5.0) is not None   # the sim answers it
        assert c.wait('LOCAL_POSITION_NED', timeout=5.0, since=0.0)
        t0 = time.monotonic()
        assert quiet.command(176, 1, 6).result == 0
        assert quiet.command(400, 1).result == 1                  # refused ...
        assert wait_for(lambda: any('Arming denied' in t for t in c.statustexts(t0)), 3.0)
        assert quiet.statustexts(t0) == []                        # ... with no reason here
    finally:
        quiet.close()


def test_ground_z_estimate_bias_is_drawn_per_boot_from_the_seed(vehicle, processes, tmp_path):
    cfg = tmp_path / 'bias.yaml'
    cfg.write_text('sim:\n  estimator_bias_z_range: [-0.58, 0.71]\n')
    z = {}
    for seed in (1, 2, 1):
        p, c = vehicle('--config', cfg, '--seed', seed, name=f'vehicle-seed{seed}')
        r = c.wait('LOCAL_POSITION_NED', timeout=5.0, since=0.0)
        assert r is not None
        z.setdefault(seed, []).append(r.msg.z)
        processes.stop(p)
    assert all(-0.58 - 0.01 <= v <= 0.71 + 0.01 for vs in z.values() for v in vs), z
    assert z[1][0] == pytest.approx(z[1][1], abs=1e-3)            # same seed, same bias
    assert abs(z[1][0] - z[2][0]) > 1e-3                          # another boot, another
