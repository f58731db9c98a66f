"""Recorder round trip over real DDS: publisher process -> installed recorder -> MCAP.

The file is re-read with the mcap reader + mcap_ros2 decoder and, independently, with the
pure-Python rosbags library (bare .mcap and the bag directory with metadata.yaml).
"""

import json
import signal
import struct
import sys
import time
from pathlib import Path

import pytest
from fm_planner_ros.testing import executable, wait_for

from fm_planner_bringup.mcap_qos import parse_offered_qos
from fm_planner_bringup.mcap_recover import RecoveringReader, recover

HERE = Path(__file__).parent
pytestmark = pytest.mark.node

EXPECTED_TYPES = {
    '/chatter': 'std_msgs/msg/String',
    '/pose': 'geometry_msgs/msg/PoseStamped',
    '/obstacles': 'fm_planner_msgs/msg/ObstacleArray',
    '/camera/image': 'sensor_msgs/msg/Image',
    '/odom': 'nav_msgs/msg/Odometry',
    '/late': 'std_msgs/msg/Int32',
    '/latched_path': 'nav_msgs/msg/Path',
}


def start_publisher(processes, count=30, rate=50.0):
    pub = processes.start([sys.executable, HERE / 'pub_helper.py', '--count', count,
                           '--rate', rate], 'pub_helper')
    assert wait_for(lambda: 'LATCHED' in processes.log(pub), 20), processes.log(pub)
    return pub


def start_recorder(processes, out: Path, *params):
    args = [executable('fm_planner_bringup', 'recorder'), '--ros-args',
            '-p', f'output:={out}', '-p', 'exclude_regex:=^/(rosout|parameter_events)$']
    for p in params:
        args += ['-p', p]
    return processes.start(args, 'recorder')


def done_counts(processes, pub, timeout=45):
    assert wait_for(lambda: 'DONE' in processes.log(pub), timeout), processes.log(pub)
    line = [ln for ln in processes.log(pub).splitlines() if ln.startswith('DONE')][0]
    return json.loads(line[5:])


@pytest.fixture(scope='module')
def recording(tmp_path_factory):
    """One recording shared by the read-back tests (the expensive part, ~10 s)."""
    from fm_planner_ros.testing import Processes
    tmp = tmp_path_factory.mktemp('rec')
    procs = Processes(tmp)
    try:
        pub = start_publisher(procs)
        t_start = time.time_ns()
        out = tmp / 'bag' / 'flight.mcap'
        rec = start_recorder(procs, out, 'compression:=zstd')
        counts = done_counts(procs, pub)
        rc = procs.stop(rec, signal.SIGINT)
        t_end = time.time_ns()
        log = procs.log(rec)
    finally:
        procs.stop_all()
    assert rc == 0, log
    return {'path': out, 'counts': counts, 'log': log, 't_start': t_start, 't_end': t_end}


def test_mcap_reader_and_ros2_decoder(recording):
    from mcap.reader import make_reader
    from mcap_ros2.decoder import DecoderFactory
    path, counts = recording['path'], recording['counts']
    with open(path, 'rb') as f:
        reader = make_reader(f, decoder_factories=[DecoderFactory()])
        header = reader.get_header()
        summary = reader.get_summary()
        assert header.profile == 'ros2'
        got, order, types = {}, {}, {}
        for schema, channel, message, decoded in reader.iter_decoded_messages():
            assert schema.encoding == 'ros2msg' and channel.message_encoding == 'cdr'
            got[channel.topic] = got.get(channel.topic, 0) + 1
            types[channel.topic] = schema.name
            assert recording['t_start'] <= message.log_time <= recording['t_end']
            assert 0 < message.publish_time <= message.log_time
            if channel.topic == '/chatter':
                order.setdefault('chatter', []).append(int(decoded.data.split()[1]))
            if channel.topic == '/obstacles':
                assert len(decoded.obstacles) == len(order.setdefault('obst', [])) % 3 + 1
                order['obst'].append(1)
            if channel.topic == '/latched_path':
                assert [p.pose.position.x for p in decoded.poses] == [0.0, 1.0, 2.0]
    assert got == counts, f'recorded {got} != published {counts}'
    assert {t: types[t] for t in EXPECTED_TYPES} == EXPECTED_TYPES
    assert order['chatter'] == list(range(counts['/chatter']))
    # one schema per type, one channel per topic
    assert len(summary.schemas) == len(set(EXPECTED_TYPES.values()))
    assert sorted(c.topic for c in summary.channels.values()) == sorted(EXPECTED_TYPES)
    assert summary.statistics.message_count == sum(counts.values())
    assert summary.chunk_indexes and summary.chunk_indexes[0].message_index_offsets, \
        'first chunk has no message index'
    assert all(ci.compression == 'zstd' for ci in summary.chunk_indexes)
    # nested types resolved in the schema text
    path_schema = next(s for s in summary.schemas.values() if s.name == 'nav_msgs/msg/Path')
    text = path_schema.data.decode()
    for dep in ('MSG: std_msgs/Header', 'MSG: geometry_msgs/PoseStamped',
                'MSG: geometry_msgs/Pose', 'MSG: builtin_interfaces/Time'):
        assert dep in text, f'{dep} missing from Path schema'


def test_qos_metadata(recording):
    from mcap.reader import make_reader
    with open(recording['path'], 'rb') as f:
        channels = {c.topic: c for c in make_reader(f).get_summary().channels.values()}
    latched = parse_offered_qos(channels['/latched_path'].metadata['offered_qos_profiles'])
    assert len(latched) == 1
    assert latched[0].durability == 'transient_local' and latched[0].reliability == 'reliable'
    image = parse_offered_qos(channels['/camera/image'].metadata['offered_qos_profiles'])
    assert image[0].reliability == 'best_effort' and image[0].durability == 'volatile'
    chatter = parse_offered_qos(channels['/chatter'].metadata['offered_qos_profiles'])
    assert chatter[0].reliability == 'reliable' and chatter[0].durability == 'volatile'
    for c in channels.values():
        assert c.metadata['topic_type_hash'].startswith('RIHS01_')


@pytest.mark.parametrize('as_directory', [False, True], ids=['mcap-file', 'bag-directory'])
def test_rosbags_reads_it(recording, as_directory):
    from mcap.reader import make_reader
    from rosbags.highlevel import AnyReader
    from rosbags.interfaces import QosDurability, QosReliability
    path = recording['path']
    with open(path, 'rb') as f:
        ref = [(c.topic, m.log_time) for _, c, m in make_reader(f).iter_messages()]
    target = path.parent if as_directory else path
    if as_directory:
        assert (path.parent / 'metadata.yaml').is_file()
    with AnyReader([target]) as reader:
        conns = {c.topic: c for c in reader.connections}
        assert {t: c.msgtype for t, c in conns.items()} == EXPECTED_TYPES
        assert {t: c.msgcount for t, c in conns.items()} == recording['counts']
        q = conns['/latched_path'].ext.offered_qos_profiles[0]
        assert q.durability == QosDurability.TRANSIENT_LOCAL
        assert q.reliability == QosReliability.RELIABLE
        assert conns['/camera/image'].ext.offered_qos_profiles[0].reliability == \
            QosReliability.BEST_EFFORT
        got = []
        for conn, stamp, raw in reader.messages():
            msg = reader.deserialize(raw, conn.msgtype)  # rosbags' own CDR decoder
            if conn.topic == '/pose':
                assert msg.header.frame_id == 'map'
            got.append((conn.topic, stamp))
    assert sorted(got) == sorted(ref), 'rosbags sees other messages/timestamps than mcap'


def test_stats_printed(recording):
    log = recording['log']
    assert '| /chatter | std_msgs/msg/String | 30 |' in log
    assert f'recording: {recording["path"]}' in log


def test_sigkill_recovery(processes, tmp_path):
    """SIGKILL mid-recording: recover salvages every chunk flushed before the kill."""
    pub = start_publisher(processes, count=60, rate=40.0)
    out = tmp_path / 'killed.mcap'
    rec = start_recorder(processes, out, 'flush_period:=0.2', 'compression:=none',
                         'chunk_size:=4096')
    assert wait_for(lambda: 'LATE_CREATED' in processes.log(pub), 40), processes.log(pub)
    # what the file holds on disk just before the kill = messages in closed chunks
    time.sleep(0.5)
    before = RecoveringReader(out)
    n_before = sum(1 for _ in before.messages())
    processes.stop(rec, signal.SIGKILL)
    assert n_before > 0 and before.report.chunks_ok > 1
    raw = out.read_bytes()
    assert raw[-8:] != b'\x89MCAP0\r\n', 'a killed writer cannot have written the footer'
    # the standard reader needs the summary; recover does not
    dst = tmp_path / 'recovered.mcap'
    rep = recover(out, dst)
    assert rep.messages >= n_before and not rep.has_footer and rep.chunks_bad == 0
    from mcap.reader import make_reader
    from mcap_ros2.decoder import DecoderFactory
    with open(dst, 'rb') as f:
        r = make_reader(f, decoder_factories=[DecoderFactory()])
        msgs = [(c.topic, d) for _, c, _, d in r.iter_decoded_messages()]
        chans = {c.topic: c for c in r.get_summary().channels.values()}
    assert len(msgs) == rep.messages
    chatter = [int(d.data.split()[1]) for t, d in msgs if t == '/chatter']
    assert chatter == list(range(len(chatter))), 'salvaged messages out of order or holed'
    assert parse_offered_qos(chans['/latched_path'].metadata['offered_qos_profiles'])[0] \
        .durability == 'transient_local'


def test_truncated_inside_chunk_is_dropped_cleanly(tmp_path):
    """A file cut in the middle of a chunk keeps every earlier chunk (pure, no DDS)."""
    from fm_planner_bringup.mcap_writer import BagWriter, TopicInfo
    w = BagWriter(tmp_path / 'a.mcap', compression='zstd', chunk_size=2048,
                  metadata_yaml=False, definition=lambda t: 'int32 data\n')
    w.add_topic(TopicInfo('/n', 'std_msgs/msg/Int32'))
    for i in range(500):
        w.write('/n', struct.pack('<4xi', i), log_time=i + 1)
    w.finish()
    data = (tmp_path / 'a.mcap').read_bytes()
    full = RecoveringReader(tmp_path / 'a.mcap')
    assert sum(1 for _ in full.messages()) == 500 and full.report.complete
    for cut in (len(data) // 3, len(data) // 2 + 7, len(data) - 40):
        (tmp_path / 'b.mcap').write_bytes(data[:cut])
        r = RecoveringReader(tmp_path / 'b.mcap')
        vals = [struct.unpack('<4xi', m.data)[0] for _, _, m in r.messages()]
        assert vals == list(range(len(vals))), 'salvage must be a prefix'
        assert 0 < len(vals) <= 500
        assert r.report.chunks_bad == 0


def test_bad_parameters_fail_clearly(processes, tmp_path):
    rec = processes.start([executable('fm_planner_bringup', 'recorder'), '--ros-args',
                           '-p', f'output:={tmp_path / "x.mcap"}', '-p', 'compression:=lz9'],
                          'recorder_bad')
    rec.wait(20)
    assert rec.returncode == 2
    assert 'compression' in processes.log(rec)
    rec = processes.start([executable('fm_planner_bringup', 'recorder'), '--ros-args',
                           '-p', f'output:={tmp_path / "y.mcap"}', '-p', 'topic_regex:=(['],
                          'recorder_bad2')
    rec.wait(20)
    assert rec.returncode == 2 and 'regex' in processes.log(rec)


def test_sigterm_topic_list_and_incompatible_late_publisher(processes, tmp_path,
                                                             rclpy_context):
    """SIGTERM finishes the file; `topics` limits recording; a late QoS mismatch is reported."""
    import rclpy
    from rclpy.qos import QoSProfile, ReliabilityPolicy
    from std_msgs.msg import String
    node = rclpy.create_node('term_pub', context=rclpy_context)
    try:
        pub = node.create_publisher(String, '/thing', QoSProfile(
            depth=10, reliability=ReliabilityPolicy.RELIABLE))
        other = node.create_publisher(String, '/other', 10)
        out = tmp_path / 'term' / 'term.mcap'
        rec = processes.start([executable('fm_planner_bringup', 'recorder'), '--ros-args',
                               '-p', f'output:={out}', '-p', 'topics:=["/thing"]'], 'recorder')
        assert wait_for(lambda: pub.get_subscription_count() > 0, 20), processes.log(rec)
        time.sleep(0.5)
        for i in range(5):
            pub.publish(String(data=str(i)))
            other.publish(String(data='x'))
        node.create_publisher(String, '/thing', QoSProfile(
            depth=10, reliability=ReliabilityPolicy.BEST_EFFORT))
        assert wait_for(lambda: 'offers best_effort' in processes.log(rec), 10), \
            processes.log(rec)
        time.sleep(0.3)
        assert processes.stop(rec, signal.SIGTERM) == 0
    finally:
        node.destroy_node()
    from mcap.reader import make_reader
    with open(out, 'rb') as f:
        r = make_reader(f)
        topics = [c.topic for _, c, _ in r.iter_messages()]
    assert topics == ['/thing'] * 5
    assert (out.parent / 'metadata.yaml').is_file()
