"""Replayer over real DDS: installed `replayer` executable -> a test node in this process."""

import signal
import sys
import threading
import time
from pathlib import Path

import pytest
from fm_planner_ros.testing import executable, wait_for

from fm_planner_bringup.mcap_qos import QosSpec
from fm_planner_bringup.mcap_writer import BagWriter, TopicInfo

HERE = Path(__file__).parent
sys.path.insert(0, str(HERE))
pytestmark = pytest.mark.node


class Listener:
    """Test-side node: subscriptions record (receive monotonic time, message)."""

    def __init__(self, ctx):
        import rclpy
        from rclpy.executors import SingleThreadedExecutor
        self.node = rclpy.create_node('listener', context=ctx)
        self.got = {}
        self.executor = SingleThreadedExecutor(context=ctx)
        self.executor.add_node(self.node)
        self._stop = False
        self._thread = threading.Thread(target=self._spin, daemon=True)
        self._thread.start()

    def _spin(self):
        while not self._stop:
            try:
                self.executor.spin_once(timeout_sec=0.05)
            except Exception:  # noqa: BLE001 - context shut down at teardown
                return

    def listen(self, msg_type, topic, qos=None):
        from rclpy.qos import QoSProfile, ReliabilityPolicy
        qos = qos or QoSProfile(depth=1000, reliability=ReliabilityPolicy.RELIABLE)
        self.got.setdefault(topic, [])
        self.node.create_subscription(
            msg_type, topic, lambda m, t=topic: self.got[t].append((time.monotonic(), m)), qos)

    def close(self):
        self._stop = True
        self._thread.join(2)
        self.node.destroy_node()


@pytest.fixture
def listener(rclpy_context):
    lst = Listener(rclpy_context)
    yield lst
    lst.close()


def replayer_args(bag, *params):
    args = [executable('fm_planner_bringup', 'replayer'), '--ros-args', '-p', f'bag:={bag}']
    for p in params:
        args += ['-p', p]
    return args


def synthetic_bag(path: Path, n=21, span=1.0, truncate=False) -> Path:
    """``/tick`` std_msgs/Int32 0..n-1 evenly over ``span`` [s] + a latched ``/map_path``."""
    from nav_msgs.msg import Path as PathMsg
    from rclpy.serialization import serialize_message
    from std_msgs.msg import Int32
    w = BagWriter(path, chunk_size=1024, metadata_yaml=False)
    w.add_topic(TopicInfo('/tick', 'std_msgs/msg/Int32', [QosSpec(reliability='reliable')]))
    w.add_topic(TopicInfo('/map_path', 'nav_msgs/msg/Path',
                          [QosSpec(durability='transient_local')]))
    t0 = 1_700_000_000_000_000_000
    w.write('/map_path', serialize_message(PathMsg()), t0)
    for i in range(n):
        w.write('/tick', serialize_message(Int32(data=i)), t0 + int(i * span / (n - 1) * 1e9))
        if i % 5 == 4:
            w.flush()
    if truncate:  # the last message sits in the open chunk: lost, as after a SIGKILL
        path.write_bytes(path.read_bytes()[:w.bytes_written])  # what a SIGKILL leaves
        w._sink.close()
        return path
    w.finish()
    return path


def test_record_then_replay(processes, listener, tmp_path):
    """Recorded stream comes back in order; remap, /clock, latched topic to a late joiner."""
    from geometry_msgs.msg import PoseStamped
    from nav_msgs.msg import Path as PathMsg
    from rclpy.qos import DurabilityPolicy, QoSProfile, ReliabilityPolicy
    from rosgraph_msgs.msg import Clock
    from std_msgs.msg import String
    from test_recorder import done_counts, start_publisher, start_recorder

    pub = start_publisher(processes, count=25, rate=50.0)
    bag = tmp_path / 'rec' / 'flight.mcap'
    rec = start_recorder(processes, bag)
    counts = done_counts(processes, pub)
    assert processes.stop(rec, signal.SIGINT) == 0
    processes.stop(pub)
    from mcap.reader import make_reader
    with open(bag, 'rb') as f:
        stats = make_reader(f).get_summary().statistics
    bag_start, bag_end = stats.message_start_time, stats.message_end_time

    listener.listen(String, '/talk')
    listener.listen(String, '/chatter')
    listener.listen(PoseStamped, '/pose')
    listener.listen(Clock, '/clock', QoSProfile(depth=1000,
                                                 reliability=ReliabilityPolicy.BEST_EFFORT))
    rep = processes.start(replayer_args(
        tmp_path / 'rec', 'remap:=["/chatter:=/talk"]', 'clock:=true', 'rate:=2.0',
        'wait_for_subscribers:=["/talk", "/pose"]', 'linger:=20.0'), 'replayer')
    assert wait_for(lambda: 'playback finished' in processes.log(rep), 30), processes.log(rep)
    assert wait_for(lambda: len(listener.got['/talk']) >= counts['/chatter'], 5)
    talk = [int(m.data.split()[1]) for _, m in listener.got['/talk']]
    assert talk == list(range(counts['/chatter'])), 'replayed out of order or incomplete'
    assert [m.pose.position.x for _, m in listener.got['/pose']] == \
        [float(i) for i in range(counts['/pose'])]
    assert listener.got['/chatter'] == [], 'remapped topic also played under its old name'
    clocks = [m.clock.sec * 10**9 + m.clock.nanosec for _, m in listener.got['/clock']]
    assert len(clocks) > 10
    assert clocks == sorted(clocks), '/clock went backwards'
    assert bag_start <= clocks[0] and abs(clocks[-1] - bag_end) < 0.2e9

    # a subscriber that joins after the latched message was played still gets it
    listener.listen(PathMsg, '/latched_path', QoSProfile(
        depth=1, reliability=ReliabilityPolicy.RELIABLE,
        durability=DurabilityPolicy.TRANSIENT_LOCAL))
    assert wait_for(lambda: len(listener.got['/latched_path']) == 1, 10), \
        'latched topic not delivered to a late subscriber'
    assert [p.pose.position.x for p in listener.got['/latched_path'][0][1].poses] == \
        [0.0, 1.0, 2.0]
    assert processes.stop(rep, signal.SIGINT) == 0
    assert '| /talk | 25 |' in processes.log(rep)


@pytest.mark.parametrize('rate', [2.0, 0.5])
def test_rate_scales_timing(processes, listener, tmp_path, rate):
    from std_msgs.msg import Int32
    bag = synthetic_bag(tmp_path / 'tick.mcap', n=21, span=1.0)
    listener.listen(Int32, '/tick')
    rep = processes.start(replayer_args(bag, f'rate:={rate}', 'linger:=0.5',
                                        'wait_for_subscribers:=["/tick"]'), 'replayer')
    assert wait_for(lambda: len(listener.got['/tick']) == 21, 20), processes.log(rep)
    rep.wait(10)
    assert rep.returncode == 0, processes.log(rep)
    times = [t for t, _ in listener.got['/tick']]
    assert [m.data for _, m in listener.got['/tick']] == list(range(21))
    span = times[-1] - times[0]
    expected = 1.0 / rate
    assert 0.7 * expected < span < 1.5 * expected, f'span {span:.3f} s, expected {expected} s'


def test_replays_killed_recording(processes, listener, tmp_path):
    from std_msgs.msg import Int32
    bag = synthetic_bag(tmp_path / 'killed.mcap', n=21, span=0.2, truncate=True)
    listener.listen(Int32, '/tick')
    rep = processes.start(replayer_args(bag, 'linger:=0.2', 'wait_for_subscribers:=["/tick"]'),
                          'replayer')
    rep.wait(20)
    assert rep.returncode == 0, processes.log(rep)
    assert 'no summary' in processes.log(rep)
    assert wait_for(lambda: len(listener.got['/tick']) == 20, 5), listener.got['/tick']
    assert [m.data for _, m in listener.got['/tick']] == list(range(20))


def test_bad_inputs(processes, tmp_path):
    bag = synthetic_bag(tmp_path / 'tick.mcap')
    cases = [
        (replayer_args(tmp_path / 'missing.mcap'), 2, 'no such bag'),
        (replayer_args(bag, 'remap:=["/tick"]'), 2, 'from:=to'),
        (replayer_args(bag, 'wait_for_subscribers:=["/nope"]'), 2, 'not played'),
        (replayer_args(bag, 'wait_for_subscribers:=["/tick"]', 'wait_timeout:=0.5'), 3,
         'no subscriber on'),
    ]
    (tmp_path / 'garbage.mcap').write_bytes(b'not an mcap file at all' * 10)
    cases.append((replayer_args(tmp_path / 'garbage.mcap'), 2, 'not an MCAP file'))
    for i, (args, code, text) in enumerate(cases):
        p = processes.start(args, f'replayer_bad{i}')
        p.wait(20)
        log = processes.log(p)
        assert p.returncode == code and text in log, f'case {i}: rc {p.returncode}\n{log}'


def test_replays_a_bag_written_by_rosbags(processes, listener, tmp_path):
    """A rosbag2 MCAP bag from an independent writer (rosbags, v9) plays, latched stays latched."""
    from rclpy.qos import DurabilityPolicy, QoSProfile, ReliabilityPolicy
    from rosbags.interfaces import (Qos, QosDurability, QosHistory, QosLiveliness,
                                    QosReliability, QosTime)
    from rosbags.rosbag2 import StoragePlugin, Writer
    from rosbags.typesys import Stores, get_typestore
    from std_msgs.msg import String
    ts = get_typestore(Stores.ROS2_JAZZY)
    inf = QosTime(9223372036, 854775807)
    latched = Qos(QosHistory.KEEP_LAST, 1, QosReliability.RELIABLE,
                  QosDurability.TRANSIENT_LOCAL, inf, inf, QosLiveliness.AUTOMATIC, inf, False)
    StringT = ts.types['std_msgs/msg/String']
    bag = tmp_path / 'rosbags_bag'
    with Writer(bag, version=9, storage_plugin=StoragePlugin.MCAP) as w:
        chat = w.add_connection('/words', 'std_msgs/msg/String', typestore=ts)
        state = w.add_connection('/state', 'std_msgs/msg/String', typestore=ts,
                                 offered_qos_profiles=[latched])
        w.write(state, 1_000_000_000, ts.serialize_cdr(StringT(data='ready'),
                                                       'std_msgs/msg/String'))
        for i in range(10):
            w.write(chat, 1_000_000_000 + i * 20_000_000,
                    ts.serialize_cdr(StringT(data=f'w{i}'), 'std_msgs/msg/String'))
    listener.listen(String, '/words')
    rep = processes.start(replayer_args(bag, 'linger:=20.0', 'wait_for_subscribers:=["/words"]'),
                          'replayer')
    assert wait_for(lambda: len(listener.got['/words']) == 10, 20), processes.log(rep)
    assert [m.data for _, m in listener.got['/words']] == [f'w{i}' for i in range(10)]
    listener.listen(String, '/state', QoSProfile(
        depth=1, reliability=ReliabilityPolicy.RELIABLE,
        durability=DurabilityPolicy.TRANSIENT_LOCAL))
    assert wait_for(lambda: len(listener.got['/state']) == 1, 10), processes.log(rep)
    assert listener.got['/state'][0][1].data == 'ready'


def test_restamp_plays_a_recorded_path_as_if_planned_now(processes, listener, tmp_path):
    """``restamp``: header stamps (the path's and its poses') become the publish time; the
    other topics keep theirs (the synthetic bag was recorded in 2023)."""
    import rclpy.clock
    from nav_msgs.msg import Path as PathMsg
    from rclpy.qos import DurabilityPolicy, QoSProfile, ReliabilityPolicy
    from std_msgs.msg import Int32
    bag = synthetic_bag(tmp_path / 'tick.mcap', n=3, span=0.2)
    listener.listen(Int32, '/tick')
    listener.listen(PathMsg, '/map_path', QoSProfile(
        depth=1, reliability=ReliabilityPolicy.RELIABLE,
        durability=DurabilityPolicy.TRANSIENT_LOCAL))
    rep = processes.start(replayer_args(bag, 'restamp:=["/map_path"]', 'linger:=2.0',
                                        'wait_for_subscribers:=["/map_path", "/tick"]'),
                          'replayer')
    assert wait_for(lambda: len(listener.got['/map_path']) == 1
                    and len(listener.got['/tick']) == 3, 20), processes.log(rep)
    stamp = listener.got['/map_path'][0][1].header.stamp
    now = rclpy.clock.Clock().now().nanoseconds * 1e-9
    assert abs(now - (stamp.sec + stamp.nanosec * 1e-9)) < 30.0
    rep.wait(10)
    assert rep.returncode == 0, processes.log(rep)
