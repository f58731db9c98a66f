"""The Simulator object stepped directly (no pacing, no peer): config, bias, drift."""

import pytest

from fm_planner_ros.testing import free_udp_port
from fm_planner_sim.vehicle import (ConfigError, Simulator, apply_flags, build_parser,
                                    default_config_path, load_config, split_ros_args)


def make(*flags, **sim):
    cfg = load_config(default_config_path())
    a = build_parser().parse_args(['--send-port', str(free_udp_port()),
                                   '--listen-port', str(free_udp_port()), *flags])
    cfg = apply_flags(cfg, a)
    cfg['sim'].update(sim)
    return Simulator(cfg, log=lambda s: None)


def fly_offboard(sim, target_ned, seconds):
    m = sim.model
    for _ in range(int(seconds / sim.dt)):
        if sim.steps % 12 == 0:
            m.handle_setpoint(1, 2552, target_ned, (0, 0, 0), (0, 0, 0), 0.0, 0.0, sim.t)
        if sim.t > 2.0 and m.mode.main != 6:
            assert m.handle_command(176, (1, 6, 0, 0, 0, 0, 0), sim.t).result == 0
            assert m.handle_command(400, (1, 0, 0, 0, 0, 0, 0), sim.t).result == 0
        sim.step()


def test_shipped_config_matches_code_defaults():
    from fm_planner_sim.vehicle import DEFAULTS
    assert load_config(default_config_path()) == DEFAULTS


def test_estimator_bias_shifts_the_true_altitude():
    sim = make('--estimator-bias-z', '-0.4', '--start', '1', '2', '0')
    try:
        assert sim.est.pos[2] == pytest.approx(-0.4)          # reads -0.4 m on the ground
        fly_offboard(sim, (2.0, 1.0, -1.0), 12.0)
        assert sim.est.pos == pytest.approx((2.0, 1.0, -1.0), abs=0.02)
        assert sim.quad.state.pos[2] == pytest.approx(-0.6, abs=0.02)   # truth: 0.6 m up
        (x, y, z), _ = sim.pose_enu
        assert (x, y, z) == pytest.approx((1.0, 2.0, 0.6), abs=0.02)
    finally:
        sim.close()


def test_drift_is_seeded():
    runs = []
    for seed in (1, 1, 2):
        sim = make('--seed', str(seed), position_noise_std=0.05)
        try:
            for _ in range(500):
                sim.step()
            runs.append(sim.offset)
        finally:
            sim.close()
    assert runs[0] == runs[1] and runs[0] != runs[2]
    assert all(abs(v) < 0.3 for v in runs[0])


def test_config_errors(tmp_path):
    bad = tmp_path / 'bad.yaml'
    bad.write_text('px4: {no_such_param: 1}\n')
    with pytest.raises(ConfigError, match='no_such_param'):
        load_config(bad)
    bad.write_text('nonsense: {}\n')
    with pytest.raises(ConfigError, match='unknown section'):
        load_config(bad)
    bad.write_text('px4: [1, 2]\n')
    with pytest.raises(ConfigError):
        load_config(bad)
    with pytest.raises(ConfigError):
        load_config(tmp_path / 'missing.yaml')
    with pytest.raises(ConfigError, match='physics_rate_hz'):
        make(physics_rate_hz=100.0)
    with pytest.raises(ConfigError, match='speed factor'):
        make('--speed-factor', '0')
    with pytest.raises(FileNotFoundError):
        make('--scenario', 'nope')


def test_split_ros_args():
    ours, ros = split_ros_args(['--no-ros', '--ros-args', '-r', '__ns:=/uav1', '--',
                                '--clock'])
    assert ours == ['--no-ros', '--clock'] and ros == ['-r', '__ns:=/uav1']


def test_telemetry_streams_keep_their_rates_and_a_new_interval_applies_at_once():
    """The server skips the steps with no stream due (a quick exit on the earliest due
    time): every stream still goes out at its rate, and SET_MESSAGE_INTERVAL takes effect
    at the next step, not when the old earliest due time comes."""
    sim = make()
    sent = []
    sim.server.link.send = lambda msg, dst: sent.append((round(sim.t, 6), msg.get_type()))
    sim.server.link.destinations = lambda wall: [('127.0.0.1', 1)]
    try:
        for _ in range(int(2.0 / sim.dt)):
            sim.step()
        counts = {}
        for t, name in sent:
            counts[name] = counts.get(name, 0) + 1
        for name, s in sim.server.streams.items():
            if s.rate > 0.0 and name in ('HEARTBEAT', 'ATTITUDE', 'EXTENDED_SYS_STATE'):
                assert abs(counts.get(name, 0) - 2.0 * s.rate) <= 1, (name, counts)
        # Every stream off but the heartbeat (1 Hz): then ATTITUDE at 100 Hz from now on.
        for name in list(sim.server.streams):
            if name != 'HEARTBEAT':
                sim.server.streams[name].rate = 0.0
        sim.server._soonest = float('-inf')
        sim.step()
        sent.clear()
        t0 = sim.t
        reply = sim.server._set_interval((30, 10_000.0), sim.t)      # ATTITUDE, 10 ms
        assert reply.result == 0
        sim.step()
        assert sent and sent[0][1] == 'ATTITUDE' and sent[0][0] <= t0 + 2 * sim.dt
    finally:
        sim.close()


def test_lockstep_state_goes_with_each_sim_time():
    """lockstep_state_with_time: LOCAL_POSITION_NED and ATTITUDE of the tick's time go
    just before its SYSTEM_TIME (the executor then flies on the state at its tick), all
    three in one datagram; without a valid estimate no position goes out."""
    sim = make()
    sent, datagrams = [], []
    sim.server.link.send = lambda msg, dst: None     # the streams (heartbeat, ...)

    def send_many(msgs, dst):
        msgs = list(msgs)
        datagrams.append(len(msgs))
        sent.extend(msgs)
    sim.server.link.send_many = send_many
    sim.server.link.destinations = lambda wall: [('127.0.0.1', 1)]
    sim.server.state_with_time = True
    try:
        sim.server.send_sim_time(sim.t_ns)
        assert [m.get_type() for m in sent] == ['ATTITUDE', 'SYSTEM_TIME']   # no estimate
        while not sim.model.position_valid:
            sim.step()
        sent.clear()
        sim.server.send_sim_time(sim.t_ns)
        assert [m.get_type() for m in sent] == ['LOCAL_POSITION_NED', 'ATTITUDE',
                                                'SYSTEM_TIME']
        assert datagrams == [2, 3]
        assert sent[0].time_boot_ms == sent[2].time_boot_ms == sim.t_ns // 1_000_000
        assert sent[0].z == sim.est.pos[2]
        sim.server.state_with_time = False
        sent.clear()
        sim.server.send_sim_time(sim.t_ns)
        assert [m.get_type() for m in sent] == ['SYSTEM_TIME']
    finally:
        sim.close()
