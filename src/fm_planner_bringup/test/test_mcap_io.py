"""Pure tests of the MCAP modules (no DDS): mcap_schemas, mcap_qos (QoS YAML), mcap_writer,
mcap_recover."""

import struct

import pytest
import yaml

from fm_planner_bringup import mcap_recover
from fm_planner_bringup.mcap_qos import (QosFormatError, QosSpec, dump_offered_qos,
                                         parse_offered_qos)
from fm_planner_bringup.mcap_recover import RecoveringReader, RecoveryError, recover
from fm_planner_bringup.mcap_schemas import (McapIoError, SchemaError, message_definition,
                                             msg_dependencies)
from fm_planner_bringup.mcap_writer import BagWriter, TopicInfo

SEP = '\n' + '=' * 80 + '\n'


def test_definition_resolves_nested_types_once_in_rosbag2_layout():
    text = message_definition('nav_msgs/msg/Odometry')
    root, *deps = text.split(SEP)
    assert 'geometry_msgs/PoseWithCovariance pose' in root
    names = [d.splitlines()[0] for d in deps]
    assert all(n.startswith('MSG: ') for n in names)
    names = [n[5:] for n in names]
    assert len(names) == len(set(names)), 'a dependency appears twice'
    # depth-first in order of first use, as rosbag2's LocalMessageDefinitionSource writes
    assert names[:3] == ['std_msgs/Header', 'builtin_interfaces/Time',
                         'geometry_msgs/PoseWithCovariance']
    assert set(names) >= {'geometry_msgs/Pose', 'geometry_msgs/Point',
                          'geometry_msgs/Quaternion', 'geometry_msgs/TwistWithCovariance',
                          'geometry_msgs/Twist', 'geometry_msgs/Vector3'}


def test_definition_of_project_messages_parses_with_mcap_ros2():
    from mcap_ros2._dynamic import generate_dynamic
    for t in ('fm_planner_msgs/msg/ObstacleArray', 'fm_planner_msgs/msg/ExecutorState',
              'sensor_msgs/msg/Image', 'visualization_msgs/msg/MarkerArray'):
        decoders = generate_dynamic(t, message_definition(t))
        assert t in decoders


def test_definition_errors_are_typed():
    with pytest.raises(SchemaError, match='not in the ament index'):
        message_definition('no_such_pkg/msg/Thing')
    with pytest.raises(SchemaError, match='does not exist'):
        message_definition('std_msgs/msg/NoSuchType')
    with pytest.raises(SchemaError, match='services'):
        message_definition('std_srvs/srv/Trigger/Request')
    with pytest.raises(SchemaError, match='valid'):
        message_definition('std_msgs/msg/1bad')


def test_missing_nested_type_names_the_root(tmp_path):
    (tmp_path / 'A.msg').write_text('B b\nint32 x\n')

    def finder(pkg, name):
        if name == 'B':
            raise SchemaError(f'{pkg}/msg/B', 'gone')
        return tmp_path / f'{name}.msg'
    with pytest.raises(SchemaError) as exc:
        message_definition('p/msg/A', msg_file=finder)
    assert exc.value.type_name == 'p/msg/A' and 'gone' in str(exc.value)


def test_dependency_parsing_edge_cases():
    text = '\n'.join([
        '# comment Foo/Bar', 'int32 FOO=1', 'string NAME="x#y"', 'string<=10 bounded',
        'uint8[] data', 'Point[<=3] pts', 'other_pkg/Thing[4] things', 'Header h',
        'float64 x 0.5  # default value', 'Point again', 'wstring w', 'pkg2/msg/Explicit e',
    ])
    assert msg_dependencies(text, 'geometry_msgs') == [
        'geometry_msgs/Point', 'other_pkg/Thing', 'std_msgs/Header', 'pkg2/Explicit']


def test_qos_yaml_round_trip_and_rosbag2_v9_names():
    q = QosSpec(history='keep_last', depth=5, reliability='best_effort',
                durability='transient_local', deadline_ns=1_500_000_000)
    text = dump_offered_qos([q, QosSpec()])
    items = yaml.safe_load(text)
    assert items[0]['reliability'] == 'best_effort' and items[0]['deadline'] == \
        {'sec': 1, 'nsec': 500_000_000}
    assert list(items[0]) == ['history', 'depth', 'reliability', 'durability', 'deadline',
                              'lifespan', 'liveliness', 'liveliness_lease_duration',
                              'avoid_ros_namespace_conventions']
    assert parse_offered_qos(text) == [q, QosSpec()]
    assert dump_offered_qos([]) == '' and parse_offered_qos('') == []


def test_qos_parses_rosbag2_v8_integers_and_rejects_garbage():
    v8 = ('- history: 3\n  depth: 0\n  reliability: 2\n  durability: 1\n'
          '  deadline: {sec: 2147483647, nsec: 4294967295}\n'
          '  lifespan: {sec: 2147483647, nsec: 4294967295}\n  liveliness: 1\n'
          '  liveliness_lease_duration: {sec: 2147483647, nsec: 4294967295}\n'
          '  avoid_ros_namespace_conventions: false\n')
    (q,) = parse_offered_qos(v8)
    assert (q.history, q.reliability, q.durability, q.liveliness) == \
        ('unknown', 'best_effort', 'transient_local', 'automatic')
    assert q.latched
    for bad in ('[: nope', '{a: 1}', '- reliability: 9', '- durability: sometimes',
                '- deadline: 5', '- depth: many', '- reliability: true'):
        with pytest.raises(QosFormatError):
            parse_offered_qos(bad)


def test_rosbags_reads_our_qos_strings():
    from rosbags.interfaces import QosDurability, QosReliability
    from rosbags.rosbag2.metadata import parse_qos
    (q,) = parse_qos(dump_offered_qos([QosSpec(reliability='best_effort',
                                               durability='transient_local')]))
    assert q.reliability == QosReliability.BEST_EFFORT
    assert q.durability == QosDurability.TRANSIENT_LOCAL


def _int32_bag(path, n, chunk_size=1024, compression='zstd', finish=True, flush_every=0):
    w = BagWriter(path, compression=compression, chunk_size=chunk_size, metadata_yaml=False,
                  definition=lambda t: 'int32 data\n')
    w.add_topic(TopicInfo('/n', 'std_msgs/msg/Int32', [QosSpec()]))
    for i in range(n):
        w.write('/n', struct.pack('<4xi', i), log_time=1000 + i, publish_time=900 + i)
        if flush_every and i % flush_every == flush_every - 1:
            w.flush()
    if finish:
        w.finish()
    return w


def test_writer_output_is_standard_mcap(tmp_path):
    from mcap.reader import make_reader
    _int32_bag(tmp_path / 'a.mcap', 300, compression='none')
    with open(tmp_path / 'a.mcap', 'rb') as f:
        r = make_reader(f)
        s = r.get_summary()
        msgs = list(r.iter_messages())
        meta = {m.name: m.metadata for m in r.iter_metadata()}
    assert len(msgs) == 300 and len(s.chunk_indexes) > 1
    assert [m.log_time for *_, m in msgs] == list(range(1000, 1300))
    assert [m.publish_time for *_, m in msgs] == list(range(900, 1200))
    assert all(ci.message_index_offsets for ci in s.chunk_indexes)
    info = yaml.safe_load(meta['rosbag2']['serialized_metadata'])
    assert info['message_count'] == 300 and info['version'] == 9
    assert info['topics_with_message_count'][0]['message_count'] == 300


def test_writer_rejects_bad_use(tmp_path):
    with pytest.raises(ValueError):
        BagWriter(tmp_path / 'x.mcap', compression='lz77')
    with pytest.raises(ValueError):
        BagWriter(tmp_path / 'y.mcap', chunk_size=10)
    w = _int32_bag(tmp_path / 'z.mcap', 3)
    with pytest.raises(McapIoError):
        w.write('/n', b'\0' * 8, 1)
    w.finish()  # idempotent
    w2 = BagWriter(tmp_path / 'w.mcap', metadata_yaml=False, definition=lambda t: 'int32 d\n')
    w2.add_topic(TopicInfo('/n', 'std_msgs/msg/Int32'))
    assert w2.add_topic(TopicInfo('/n', 'std_msgs/msg/Int32')) == 1
    with pytest.raises(ValueError, match='already recorded'):
        w2.add_topic(TopicInfo('/n', 'std_msgs/msg/String'))
    w2.finish()


def test_unflushed_writer_file_is_salvaged_up_to_last_flush(tmp_path):
    w = _int32_bag(tmp_path / 'k.mcap', 103, chunk_size=1 << 20, finish=False, flush_every=10)
    on_disk = (tmp_path / 'k.mcap').read_bytes()  # what a SIGKILL leaves: 100 flushed
    assert len(on_disk) == w.bytes_written
    (tmp_path / 'copy.mcap').write_bytes(on_disk)
    r = RecoveringReader(tmp_path / 'copy.mcap')
    assert [struct.unpack('<4xi', m.data)[0] for *_, m in r.messages()] == list(range(100))
    assert r.report.chunks_ok == 10 and not r.report.has_footer and not r.report.complete
    rep = recover(tmp_path / 'copy.mcap', tmp_path / 'fixed.mcap', metadata_yaml=True)
    assert rep.messages == 100
    from rosbags.highlevel import AnyReader
    with AnyReader([tmp_path / 'fixed.mcap']) as ar:
        assert [c.msgcount for c in ar.connections] == [100]


def test_corrupt_chunk_is_skipped_and_counted(tmp_path):
    _int32_bag(tmp_path / 'c.mcap', 200, compression='none', chunk_size=1024)
    data = bytearray((tmp_path / 'c.mcap').read_bytes())
    from mcap.reader import make_reader
    with open(tmp_path / 'c.mcap', 'rb') as f:
        ci = make_reader(f).get_summary().chunk_indexes[1]
    data[ci.chunk_start_offset + ci.chunk_length - 20] ^= 0xFF  # flip a byte in chunk 2
    (tmp_path / 'd.mcap').write_bytes(bytes(data))
    r = RecoveringReader(tmp_path / 'd.mcap')
    vals = [struct.unpack('<4xi', m.data)[0] for *_, m in r.messages()]
    assert r.report.chunks_bad == 1 and 'CRC' in r.report.errors[0]
    assert len(vals) < 200 and vals[0] == 0 and vals[-1] == 199


def test_not_mcap_is_a_clear_error(tmp_path):
    (tmp_path / 'junk.mcap').write_bytes(b'hello world' * 20)
    with pytest.raises(RecoveryError, match='not an MCAP'):
        list(RecoveringReader(tmp_path / 'junk.mcap').records())
    with pytest.raises(McapIoError):
        recover(tmp_path / 'junk.mcap', tmp_path / 'junk.mcap')


def test_recover_cli(tmp_path, capsys):
    _int32_bag(tmp_path / 'k.mcap', 50, finish=False, flush_every=25)
    assert mcap_recover.main([str(tmp_path / 'k.mcap'), '--info']) == 0
    assert 'messages: 50' in capsys.readouterr().out
    assert mcap_recover.main([str(tmp_path / 'k.mcap')]) == 0
    assert (tmp_path / 'k.recovered.mcap').is_file()
    assert mcap_recover.main([str(tmp_path / 'nope.mcap')]) == 2
