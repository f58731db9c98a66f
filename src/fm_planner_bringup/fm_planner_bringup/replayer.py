"""Replayer node: publish an MCAP recording (ours or rosbag2's) back onto DDS.

Every selected channel gets a publisher with the topic's recorded QoS (from the
``offered_qos_profiles`` channel metadata: transient-local stays latched, best-effort stays
best-effort; mixed offers fall back to reliable/volatile, as rosbag2 does). Raw CDR bytes
are published as they were recorded (``Publisher.publish(bytes)``), in log-time order,
with the original spacing scaled by ``rate`` (2.0 = twice as fast). Optionally publishes
``/clock`` (rosgraph_msgs/Clock) from log_time so nodes can run with ``use_sim_time``.
Before starting it can wait until listed topics have subscribers; afterwards it stays
alive ``linger`` [s] so latched topics reach late subscribers.

Exit codes: 0 played, 2 bad parameters or unreadable bag, 3 subscribers did not appear.
"""

from __future__ import annotations

import sys
import threading
import time
from pathlib import Path
from typing import Dict, Iterator, List, Optional, Tuple

from fm_planner_core.params import ParamSpec
from fm_planner_ros.conversions import time_from_ns
from fm_planner_ros.node import run_node
from fm_planner_ros.params import NodeParameters
from rclpy.duration import Duration
from rclpy.node import Node
from rclpy.qos import (DurabilityPolicy, HistoryPolicy, LivelinessPolicy, QoSProfile,
                       ReliabilityPolicy)
from rosgraph_msgs.msg import Clock

from fm_planner_bringup.mcap_qos import (DURATION_INFINITE_NS, QosFormatError, QosSpec,
                                         parse_offered_qos)
from fm_planner_bringup.mcap_recover import RecoveringReader
from fm_planner_bringup.mcap_schemas import McapIoError
from fm_planner_bringup.recorder import TopicFilter, import_message

#: The replayer's parameters (all read-only).
PARAMS = (
    ParamSpec('bag', '', 'Bag to play: .mcap file or rosbag2 directory', read_only=True),
    ParamSpec('rate', 1.0, 'Playback speed factor (2.0 = twice as fast)', 0.01, 100.0,
              read_only=True),
    ParamSpec('topics', [], 'Topics to play (empty with empty topic_regex: all)',
              read_only=True),
    ParamSpec('topic_regex', '', 'Also play topics matching this regex', read_only=True),
    ParamSpec('exclude_regex', '', 'Never play topics matching this regex', read_only=True),
    ParamSpec('remap', [], "Topic remaps 'from:=to' (recorded name to played name)",
              read_only=True),
    ParamSpec('clock', False, 'Publish /clock from log_time (for use_sim_time nodes)',
              read_only=True),
    ParamSpec('clock_frequency', 100.0, '/clock rate between messages [Hz]', 1.0, 1000.0,
              read_only=True),
    ParamSpec('wait_for_subscribers', [], 'Played topic names that must have a subscriber '
              'before starting', read_only=True),
    ParamSpec('wait_timeout', 10.0, 'Give up waiting for subscribers after [s]', 0.0, 3600.0,
              read_only=True),
    ParamSpec('start_delay', 0.0, 'Sleep before the first message (after the wait) [s]',
              0.0, 3600.0, read_only=True),
    ParamSpec('linger', 1.0, 'Stay alive after the last message so latched topics reach late '
              'subscribers [s]; negative: until shut down', -1.0, 86400.0, read_only=True),
    ParamSpec('qos_depth', 100, 'Keep-last depth of volatile topics [messages]', 1, 100000,
              read_only=True),
    ParamSpec('latched_depth', 1, 'Keep-last depth of transient-local topics (how many a '
              'late subscriber gets) [messages]', 1, 100000, read_only=True),
    ParamSpec('restamp', [], 'Played topics whose header stamps (the message\'s and its '
              'poses\') are set to the publish time: a node that refuses stale messages '
              '(the executor: paths planned before it started) takes them as fresh',
              read_only=True),
)


class ReplayError(RuntimeError):
    """Typed replay failure; ``code`` is the process exit status."""

    def __init__(self, msg: str, code: int = 2):
        super().__init__(msg)
        self.code = code


class BagSource:
    """Channels and log-time-ordered messages of an MCAP file or rosbag2 directory.

    Uses the summary (indexed, streaming) when the file has one; otherwise salvages it with
    RecoveringReader and sorts in memory (a killed recording is replayable too).
    """

    def __init__(self, path):
        path = Path(path).expanduser()
        if path.is_dir():
            files = self._bag_files(path)
            if len(files) != 1:
                raise ReplayError(f'{path}: expected one .mcap file in the bag, found {files}')
            path = files[0]
        if not path.is_file():
            raise ReplayError(f'{path}: no such bag file')
        self.path = path
        self.recovered = False
        self.channels: Dict[int, Tuple[str, str, dict]] = {}  # id -> (topic, type, metadata)
        from mcap.reader import make_reader
        try:
            with open(path, 'rb') as f:
                summary = make_reader(f).get_summary()
        except Exception as exc:  # noqa: BLE001 - any unreadable summary: salvage instead
            summary = None
            self._why = str(exc)
        if summary is None:
            self.recovered = True
            self._salvage()
        else:
            for cid, ch in summary.channels.items():
                sch = summary.schemas.get(ch.schema_id)
                self.channels[cid] = (ch.topic, sch.name if sch else '', dict(ch.metadata))

    @staticmethod
    def _bag_files(directory: Path) -> List[Path]:
        meta = directory / 'metadata.yaml'
        if meta.is_file():
            import yaml
            try:
                info = yaml.safe_load(meta.read_text())['rosbag2_bagfile_information']
                return [directory / p for p in info['relative_file_paths']]
            except (yaml.YAMLError, KeyError, TypeError) as exc:
                raise ReplayError(f'{meta}: not rosbag2 metadata ({exc})') from None
        return sorted(directory.glob('*.mcap'))

    def _salvage(self):
        try:
            reader = RecoveringReader(self.path)
            self._salvaged = sorted(
                ((m.log_time, m.channel_id, m.data) for _, _, m in reader.messages()),
                key=lambda x: x[0])
        except McapIoError as exc:
            raise ReplayError(f'{self.path}: {exc}') from None
        for cid, ch in reader.channels.items():
            sch = reader.schemas.get(ch.schema_id)
            self.channels[cid] = (ch.topic, sch.name if sch else '', dict(ch.metadata))

    def messages(self, channel_ids) -> Iterator[Tuple[int, int, bytes]]:
        """``(log_time [ns], channel id, cdr bytes)`` in log-time order."""
        wanted = set(channel_ids)
        if self.recovered:
            for item in self._salvaged:
                if item[1] in wanted:
                    yield item
            return
        from mcap.reader import make_reader
        topics = [self.channels[c][0] for c in wanted]
        with open(self.path, 'rb') as f:
            for _, ch, m in make_reader(f).iter_messages(topics=topics, log_time_order=True):
                if ch.id in wanted:
                    yield m.log_time, ch.id, m.data


def _duration(ns: int) -> Duration:
    if ns <= 0 or ns >= DURATION_INFINITE_NS or ns // 1_000_000_000 >= 2147483647:
        return Duration()  # "unspecified": the rmw default (infinite)
    return Duration(nanoseconds=ns)


def publisher_qos(offered: List[QosSpec], depth: int, latched_depth: int) -> QoSProfile:
    """QoS to replay a topic with, from its recorded offers (rosbag2's adaptation rule)."""
    rel = {q.reliability for q in offered}
    dur = {q.durability for q in offered}
    reliability = (ReliabilityPolicy.BEST_EFFORT if rel == {'best_effort'}
                   else ReliabilityPolicy.RELIABLE)
    latched = dur == {'transient_local'}
    profile = QoSProfile(
        history=HistoryPolicy.KEEP_LAST,
        depth=max(latched_depth, 1) if latched else depth,
        reliability=reliability,
        durability=DurabilityPolicy.TRANSIENT_LOCAL if latched else DurabilityPolicy.VOLATILE)
    if len(offered) == 1 or len(set(offered)) == 1:
        q = offered[0]
        profile.deadline = _duration(q.deadline_ns)
        profile.lifespan = _duration(q.lifespan_ns)
        profile.liveliness_lease_duration = _duration(q.liveliness_lease_duration_ns)
        if q.liveliness == 'manual_by_topic':
            profile.liveliness = LivelinessPolicy.MANUAL_BY_TOPIC
    return profile


def parse_remaps(items: List[str]) -> Dict[str, str]:
    """``['/from:=/to', ...]`` -> mapping; raises ReplayError on a malformed entry."""
    out = {}
    for item in items:
        if ':=' not in item:
            raise ReplayError(f"remap {item!r} is not 'from:=to'")
        src, dst = (s.strip() for s in item.split(':=', 1))
        if not src or not dst:
            raise ReplayError(f"remap {item!r} is not 'from:=to'")
        src = src if src.startswith('/') else '/' + src
        dst = dst if dst.startswith('/') else '/' + dst
        out[src] = dst
    return out


class Replayer(Node):
    """Plays a bag; see the module docstring."""

    def __init__(self, **kwargs):
        super().__init__('replayer', **kwargs)
        try:
            p = NodeParameters(self, PARAMS).values
        except ValueError as exc:
            raise ReplayError(str(exc)) from None
        self.p = p
        if not p['bag']:
            raise ReplayError('parameter bag (path of a .mcap file or bag directory) is required')
        if not p['rate'] > 0:
            raise ReplayError(f'rate must be > 0, got {p["rate"]}')
        self.remap = parse_remaps(p['remap'])
        try:
            filt = TopicFilter(p['topics'], p['topic_regex'], p['exclude_regex'], hidden=True)
        except ValueError as exc:
            raise ReplayError(str(exc)) from None
        self.bag = BagSource(p['bag'])
        if self.bag.recovered:
            self.get_logger().warning(f'{self.bag.path} has no summary ({self.bag._why}); '
                                      'replaying what could be salvaged')
        self.publishers_: Dict[int, object] = {}
        self.out_topic: Dict[int, str] = {}
        self.counts: Dict[str, int] = {}
        restamp = {t if t.startswith('/') else '/' + t for t in p['restamp'] if t}
        self.restamp_types: Dict[int, type] = {}
        for cid, (topic, type_name, meta) in sorted(self.bag.channels.items()):
            if not filt(topic):
                continue
            try:
                msg_type = import_message(type_name)
            except (ImportError, AttributeError, ValueError) as exc:
                self.get_logger().error(f'skipping {topic}: type {type_name!r} not '
                                        f'importable ({exc})')
                continue
            try:
                offered = parse_offered_qos(meta.get('offered_qos_profiles', ''))
            except QosFormatError as exc:
                self.get_logger().warning(f'{topic}: unreadable QoS metadata ({exc}); '
                                          'replaying reliable/volatile')
                offered = []
            qos = publisher_qos(offered, p['qos_depth'], p['latched_depth'])
            out = self.remap.get(topic, topic)
            self.publishers_[cid] = self.create_publisher(msg_type, out, qos)
            self.out_topic[cid] = out
            if out in restamp or topic in restamp:
                self.restamp_types[cid] = msg_type
            self.counts[out] = 0
            self.get_logger().info(
                f'{topic} -> {out} [{type_name}] {qos.reliability.name.lower()}/'
                f'{qos.durability.name.lower()} depth {qos.depth}')
        if not self.publishers_:
            raise ReplayError(f'{self.bag.path}: no topic selected for replay')
        self.clock_pub = None
        if p['clock']:
            self.clock_pub = self.create_publisher(
                Clock, '/clock', QoSProfile(depth=1, reliability=ReliabilityPolicy.RELIABLE))
        self.done = threading.Event()
        self.error: Optional[ReplayError] = None
        self._stop = threading.Event()
        self._thread = threading.Thread(target=self._run, name='playback', daemon=True)
        self._thread.start()

    # -- parameters

    # -- playback

    def _restamped(self, cid: int, data: bytes) -> bytes:
        from rclpy.serialization import deserialize_message, serialize_message
        msg = deserialize_message(data, self.restamp_types[cid])
        now = self.get_clock().now().to_msg()
        if hasattr(msg, 'header'):
            msg.header.stamp = now
        for pose in getattr(msg, 'poses', ()):
            if hasattr(pose, 'header'):
                pose.header.stamp = now
        return serialize_message(msg)

    def _publish_clock(self, ns: int):
        msg = Clock(clock=time_from_ns(ns))
        self.clock_pub.publish(msg)

    def _wait_for_subscribers(self):
        wanted = [t if t.startswith('/') else '/' + t for t in self.p['wait_for_subscribers']]
        by_topic = {t: self.publishers_[c] for c, t in self.out_topic.items()}
        missing = [t for t in wanted if t not in by_topic]
        if missing:
            raise ReplayError(f'wait_for_subscribers: {missing} not played from this bag '
                              f'(played: {sorted(by_topic)})')
        end = time.monotonic() + self.p['wait_timeout']
        while not self._stop.is_set():
            lacking = [t for t in wanted if by_topic[t].get_subscription_count() == 0]
            if not lacking:
                return
            if time.monotonic() >= end:
                raise ReplayError(f'no subscriber on {lacking} after '
                                  f'{self.p["wait_timeout"]} s', code=3)
            time.sleep(0.05)

    def _run(self):
        try:
            self._wait_for_subscribers()
            if self.p['start_delay'] > 0:
                self._stop.wait(self.p['start_delay'])
            self._play()
            self.get_logger().info('playback finished')
            linger = self.p['linger']
            if linger < 0:
                self._stop.wait()
            else:
                self._stop.wait(linger)
        except ReplayError as exc:
            self.error = exc
        except Exception as exc:  # noqa: BLE001 - reported, not swallowed
            if not self._stop.is_set():
                self.error = ReplayError(f'playback failed: {exc!r}', code=1)
        finally:
            self.done.set()

    def _play(self):
        rate = self.p['rate']
        period = 1.0 / self.p['clock_frequency']
        t0_bag = None
        t0_wall = 0.0
        next_clock = 0.0
        for log_time, cid, data in self.bag.messages(self.publishers_):
            if self._stop.is_set():
                return
            now = time.monotonic()
            if t0_bag is None:
                t0_bag, t0_wall, next_clock = log_time, now, now
            target = t0_wall + (log_time - t0_bag) / 1e9 / rate
            while True:
                now = time.monotonic()
                if self.clock_pub is not None and now >= next_clock and now < target:
                    self._publish_clock(t0_bag + (now - t0_wall) * rate * 1e9)
                    next_clock = now + period
                if now >= target:
                    break
                wake = min(target, next_clock) if self.clock_pub is not None else target
                if self._stop.wait(max(0.0, min(wake - now, 0.05))):
                    return
            if self.clock_pub is not None:
                self._publish_clock(log_time)
            if cid in self.restamp_types:
                data = self._restamped(cid, data)
            self.publishers_[cid].publish(data)
            self.counts[self.out_topic[cid]] += 1

    def stop(self):
        """Ask the playback thread to end and wait for it."""
        self._stop.set()
        self._thread.join(timeout=5.0)

    def stats_table(self) -> str:
        """Markdown table of messages played per topic."""
        rows = ['| topic | played |', '|---|---:|']
        rows += [f'| {t} | {n} |' for t, n in sorted(self.counts.items())]
        return '\n'.join(rows)


def _finish(node: 'Replayer') -> int:
    node.stop()
    code = 0
    if node.error is not None:
        print(f'replayer: {node.error}', file=sys.stderr)
        code = node.error.code
    print(node.stats_table(), flush=True)
    return code


def main(args=None):
    return run_node(Replayer, 'replayer', args=args, fatal=(ReplayError,), on_exit=_finish,
                    until=lambda node: node.done.is_set())


if __name__ == '__main__':
    sys.exit(main())
