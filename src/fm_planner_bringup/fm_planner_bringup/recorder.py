"""Recorder node: every topic (or a list/regex) to one rosbag2-compatible MCAP file.

Raw CDR from raw subscriptions (nothing is deserialized), one schema per type, one channel
per topic with the publishers' ``offered_qos_profiles``; topics that appear later are found
by polling the graph every ``discovery_period`` [s]. The subscription QoS follows the
publishers (reliable / transient-local only when every publisher offers it, as rosbag2
does), so latched topics published before the recorder started are still recorded.

Callbacks only time-stamp and enqueue; a writer thread serializes chunks (and compresses)
so the executor keeps taking samples while zstd runs. Chunks are written through to the OS
when they reach ``chunk_size`` or are ``flush_period`` old, so SIGKILL loses at most that;
SIGINT/SIGTERM/shutdown always finish the file (summary + metadata.yaml) and print stats.
"""

from __future__ import annotations

import importlib
import queue
import re
import sys
import threading
import time
from datetime import datetime
from pathlib import Path
from typing import Dict, List, Optional

from fm_planner_core.params import ParamSpec
from fm_planner_ros.node import FmpNode, run_node
from fm_planner_ros.params import NodeParameters
from rclpy.qos import (DurabilityPolicy, HistoryPolicy, QoSProfile, ReliabilityPolicy)

from fm_planner_bringup.mcap_qos import QosSpec
from fm_planner_bringup.mcap_schemas import McapIoError, SchemaError
from fm_planner_bringup.mcap_writer import BagWriter, TopicInfo

#: The recorder's parameters (all read-only but flush_period).
PARAMS = (
    ParamSpec('output', '', 'Output .mcap path; empty: <directory>/run_YYYYMMDD_HHMMSS/'
              'run_YYYYMMDD_HHMMSS.mcap (a rosbag2 bag directory)', read_only=True),
    ParamSpec('directory', '.', 'Directory for the automatic output name', read_only=True),
    ParamSpec('topics', [], 'Topics to record (empty with empty topic_regex: all)',
              read_only=True),
    ParamSpec('topic_regex', '', 'Also record topics matching this regex (re.search)',
              read_only=True),
    ParamSpec('exclude_regex', '', 'Never record topics matching this regex', read_only=True),
    ParamSpec('include_hidden', False, 'Record hidden topics (a name part starting _)',
              read_only=True),
    ParamSpec('compression', 'zstd', 'Chunk compression', choices=('zstd', 'none'),
              read_only=True),
    ParamSpec('chunk_size', 1 << 20, 'Close a chunk when it exceeds this size [bytes]; a '
              'SIGKILL loses at most the open chunk', 1024, 1 << 30, read_only=True),
    ParamSpec('flush_period', 1.0, 'Close the open chunk when it is this old [s]', 0.05, 60.0),
    ParamSpec('discovery_period', 0.5, 'Graph poll period for new topics [s]', 0.05, 60.0,
              read_only=True),
    ParamSpec('queue_depth', 100, 'Subscription history depth (keep-last) [messages]',
              1, 100000, read_only=True),
    ParamSpec('metadata_yaml', True, 'Write a rosbag2 metadata.yaml beside the file',
              read_only=True),
)


class RecorderConfigError(ValueError):
    """Invalid recorder parameters (bad regex, compression, sizes)."""


def qos_spec_from_rclpy(q: QoSProfile) -> QosSpec:
    """QosSpec (rosbag2 names) from an rclpy QoSProfile as discovery reports it."""
    return QosSpec(
        history=q.history.name.lower(),
        depth=int(q.depth),
        reliability=q.reliability.name.lower(),
        durability=q.durability.name.lower(),
        deadline_ns=q.deadline.nanoseconds,
        lifespan_ns=q.lifespan.nanoseconds,
        liveliness=q.liveliness.name.lower(),
        liveliness_lease_duration_ns=q.liveliness_lease_duration.nanoseconds,
        avoid_ros_namespace_conventions=bool(q.avoid_ros_namespace_conventions),
    )


def subscription_qos(offered: List[QosSpec], depth: int) -> QoSProfile:
    """Request QoS compatible with every offer: reliable/transient-local only if all are."""
    reliable = bool(offered) and all(q.reliability == 'reliable' for q in offered)
    latched = bool(offered) and all(q.durability == 'transient_local' for q in offered)
    return QoSProfile(
        history=HistoryPolicy.KEEP_LAST, depth=depth,
        reliability=ReliabilityPolicy.RELIABLE if reliable else ReliabilityPolicy.BEST_EFFORT,
        durability=DurabilityPolicy.TRANSIENT_LOCAL if latched else DurabilityPolicy.VOLATILE)


def import_message(type_name: str):
    """Message class of ``pkg/msg/Type`` (for its type support)."""
    pkg, kind, name = type_name.split('/')
    return getattr(importlib.import_module(f'{pkg}.{kind}'), name)


class TopicFilter:
    """Which topics to record: explicit list, include regex, exclude regex, hidden topics."""

    def __init__(self, topics: List[str], include: str, exclude: str, hidden: bool):
        self.topics = {t if t.startswith('/') else '/' + t for t in topics if t}
        try:
            self.include = re.compile(include) if include else None
            self.exclude = re.compile(exclude) if exclude else None
        except re.error as exc:
            raise RecorderConfigError(f'bad topic regex: {exc}') from None
        self.hidden = hidden

    def __call__(self, topic: str) -> bool:
        if not self.hidden and any(p.startswith('_') for p in topic.split('/')):
            return False
        if self.exclude and self.exclude.search(topic):
            return False
        if not self.topics and not self.include:
            return True
        return topic in self.topics or bool(self.include and self.include.search(topic))


class Recorder(FmpNode):
    """Records topics to MCAP; see the module docstring."""

    def __init__(self, **kwargs):
        super().__init__('recorder', **kwargs)
        try:
            self.params = NodeParameters(self, PARAMS, on_change=self._on_params)
        except ValueError as exc:
            raise RecorderConfigError(str(exc)) from None
        p = self.params.values
        self.filter = TopicFilter(p['topics'], p['topic_regex'], p['exclude_regex'],
                                  p['include_hidden'])
        self.queue_depth = p['queue_depth']
        self.path = self._output_path(p['output'], p['directory'])
        try:
            self.writer = BagWriter(self.path, compression=p['compression'],
                                    chunk_size=p['chunk_size'], flush_period=p['flush_period'],
                                    metadata_yaml=p['metadata_yaml'],
                                    library='fm_planner_bringup recorder')
        except (ValueError, OSError) as exc:
            raise RecorderConfigError(str(exc)) from None

        self._subs: Dict[str, object] = {}
        self._skipped: Dict[str, str] = {}
        self._seq: Dict[str, List[int]] = {}  # [first, last, count, unordered] seq numbers
        self._max_publishers: Dict[str, int] = {}
        self._known_publishers: Dict[str, int] = {}
        self._sub_qos: Dict[str, QoSProfile] = {}
        self._qos_warned: set = set()
        self._queue: queue.SimpleQueue = queue.SimpleQueue()
        self._closing = False
        self._finished = False
        self.max_backlog = 0
        self._writer_thread = threading.Thread(target=self._write_loop, name='mcap-writer',
                                               daemon=True)
        self._writer_thread.start()
        self._discover()
        self._discovery_timer = self.create_timer(p['discovery_period'], self._discover)
        self.get_logger().info(f'recording to {self.path}')

    # -- parameters

    def _on_params(self, values, changed) -> None:
        self.writer.flush_period = values['flush_period']

    @staticmethod
    def _output_path(output: str, directory: str) -> Path:
        if output:
            path = Path(output).expanduser()
            return path if path.suffix == '.mcap' else path.with_suffix('.mcap')
        stamp = datetime.now().strftime('run_%Y%m%d_%H%M%S')
        return Path(directory).expanduser() / stamp / f'{stamp}.mcap'

    # -- discovery

    def _discover(self):
        if self._closing:
            return
        for topic, types in self.get_topic_names_and_types():
            if topic in self._subs or topic in self._skipped or not self.filter(topic):
                continue
            if len(types) != 1:
                self._skip(topic, f'has several types {types}')
                continue
            infos = self.get_publishers_info_by_topic(topic)
            if not infos:
                continue  # only subscribers so far: wait for a publisher (its QoS matters)
            self._subscribe(topic, types[0], infos)
        for topic in self._subs:
            n = self.count_publishers(topic)
            self._max_publishers[topic] = max(self._max_publishers.get(topic, 0), n)
            if n > self._known_publishers.get(topic, 0):
                self._check_late_publishers(topic)
            self._known_publishers[topic] = n

    def _check_late_publishers(self, topic: str):
        """Warn about a publisher that joined later with QoS our subscription cannot match."""
        sub_qos = self._sub_qos[topic]
        for info in self.get_publishers_info_by_topic(topic):
            q = qos_spec_from_rclpy(info.qos_profile)
            who = f'{info.node_namespace.rstrip("/")}/{info.node_name}'
            if sub_qos.reliability == ReliabilityPolicy.RELIABLE and \
                    q.reliability == 'best_effort':
                reason = 'best_effort (recording reliable)'
            elif sub_qos.durability == DurabilityPolicy.TRANSIENT_LOCAL and \
                    q.durability == 'volatile':
                reason = 'volatile (recording transient_local)'
            else:
                continue
            key = (topic, who, reason)
            if key not in self._qos_warned:
                self._qos_warned.add(key)
                self.get_logger().warning(
                    f'{topic}: publisher {who} offers {reason}: its messages are NOT '
                    'recorded (QoS incompatible with the subscription made for the first '
                    'publishers; restart the recorder to match all)')

    def _skip(self, topic: str, why: str):
        self._skipped[topic] = why
        self.get_logger().error(f'not recording {topic}: {why}')

    def _subscribe(self, topic: str, type_name: str, infos):
        try:
            msg_type = import_message(type_name)
        except (ImportError, AttributeError, ValueError) as exc:
            self._skip(topic, f'type {type_name} not importable ({exc})')
            return
        offered = [qos_spec_from_rclpy(i.qos_profile) for i in infos]
        type_hash = str(infos[0].topic_type_hash) if infos else ''
        try:
            self.writer.add_topic(TopicInfo(topic, type_name, offered, type_hash))
        except SchemaError as exc:
            self._skip(topic, str(exc))
            return
        qos = subscription_qos(offered, self.queue_depth)
        self._seq[topic] = [0, 0, 0, 0]
        self._max_publishers[topic] = len(infos)
        self._known_publishers[topic] = len(infos)
        self._sub_qos[topic] = qos

        def callback(data, info, topic=topic):
            self._on_message(topic, data, info)

        self._subs[topic] = self.create_subscription(msg_type, topic, callback, qos, raw=True)
        self.get_logger().info(
            f'recording {topic} [{type_name}] {qos.reliability.name.lower()}/'
            f'{qos.durability.name.lower()} ({len(infos)} publisher(s))')

    # -- data path

    def _on_message(self, topic: str, data: bytes, info: Optional[dict]):
        recv = time.time_ns()
        src = recv
        if info:
            recv = info.get('received_timestamp') or recv
            src = info.get('source_timestamp') or recv
            seq = info.get('publication_sequence_number')
            if seq:
                s = self._seq[topic]
                if s[2] == 0:
                    s[0] = seq
                elif seq <= s[1]:
                    s[3] += 1
                s[1] = max(s[1], seq)
                s[2] += 1
        self._queue.put((topic, data, recv, src))

    def _write_loop(self):
        while True:
            try:
                item = self._queue.get(timeout=0.1)
            except queue.Empty:
                if self._closing:
                    return
                try:
                    self.writer.maybe_flush()
                except (McapIoError, OSError) as exc:
                    self.get_logger().error(f'flush failed: {exc}')
                continue
            if item is None:
                return
            backlog = self._queue.qsize()
            self.max_backlog = max(self.max_backlog, backlog)
            topic, data, recv, src = item
            try:
                self.writer.write(topic, data, recv, src)
            except (McapIoError, OSError) as exc:
                self.get_logger().error(f'write failed: {exc}')
                return

    # -- end

    def dropped(self, topic: str) -> Optional[int]:
        """Messages missing from the publication sequence (single-publisher topics only)."""
        s = self._seq.get(topic)
        if not s or s[2] == 0 or self._max_publishers.get(topic, 0) != 1 or s[3]:
            return None
        return (s[1] - s[0] + 1) - s[2]

    def finish(self) -> str:
        """Stop subscriptions, drain the queue, finish the file; return the stats table."""
        if self._finished:
            return ''
        self._finished = True
        self._closing = True
        for sub in list(self._subs.values()):
            try:
                self.destroy_subscription(sub)
            except Exception:  # noqa: BLE001 - context may already be gone at shutdown
                pass
        self._queue.put(None)
        self._writer_thread.join()
        # items enqueued after the sentinel (a callback racing the shutdown)
        while True:
            try:
                item = self._queue.get_nowait()
            except queue.Empty:
                break
            if item is not None:
                self.writer.write(*item)
        self.writer.finish()
        return self.stats_table()

    def stats_table(self) -> str:
        """Markdown table: messages, bytes and dropped per topic."""
        rows = ['| topic | type | messages | bytes | dropped |', '|---|---|---:|---:|---:|']
        for t in sorted(self.writer.topics.values(), key=lambda t: t.topic):
            d = self.dropped(t.topic)
            rows.append(f'| {t.topic} | {t.type} | {t.messages} | {t.bytes} | '
                        f'{"?" if d is None else d} |')
        total = self.writer.message_count
        size = self.path.stat().st_size if self.path.exists() else 0
        rows.append(f'| **total** | | {total} | {size} (file) | |')
        for topic, why in self._skipped.items():
            rows.append(f'| {topic} | not recorded: {why} | | | |')
        return '\n'.join(rows)


def _finish(node: 'Recorder') -> None:
    table = node.finish()
    print(table, flush=True)
    print(f'recording: {node.path} ({node.writer.message_count} messages, '
          f'max writer backlog {node.max_backlog})', flush=True)


def main(args=None):
    return run_node(Recorder, 'recorder', args=args,
                    fatal=(RecorderConfigError, McapIoError), on_exit=_finish)


if __name__ == '__main__':
    sys.exit(main())
