"""Writing rosbag2-compatible MCAP files (``ros2`` profile), without rclpy.

:class:`BagWriter` is a thread-safe writer: one schema per type (:mod:`.mcap_schemas`),
one channel per topic with its offered QoS (:mod:`.mcap_qos`), chunks written through to
the OS as soon as they are closed (size or age), ``finish()`` writes the rosbag2 metadata
record, the summary and a ``metadata.yaml`` beside the file (:func:`bag_metadata`,
:func:`write_metadata_yaml`, also used by :mod:`.mcap_recover`).

The rosbag2 formats here are written from knowledge of rosbag2 Jazzy and of the ``rosbags``
library (which reads and writes them); they are not verified against ``ros2 bag`` on this
machine, where rosbag2 is not installable.
"""

from __future__ import annotations

import os
import threading
import time
from dataclasses import dataclass, field
from pathlib import Path
from typing import Callable, Dict, List, Optional

import yaml

from .mcap_qos import QosSpec, dump_offered_qos, qos_to_dict
from .mcap_schemas import SCHEMA_ENCODING, McapIoError, message_definition

ROS2_PROFILE = 'ros2'
MESSAGE_ENCODING = 'cdr'
ROSBAG2_VERSION = 9  # rosbag2 Jazzy's metadata version (unverified here, see module doc)
ROS_DISTRO = 'jazzy'
LIBRARY = 'fm_planner_bringup/mcap_writer'  # the MCAP header's library field


class WriteThrough:
    """Unbuffered file sink for mcap.Writer: every closed chunk reaches the OS at once.

    (mcap.Writer wraps raw files in a BufferedWriter, which would keep up to its buffer size
    in process memory, lost on SIGKILL.)
    """

    def __init__(self, path: Path):
        self._f = open(path, 'wb', buffering=0)
        self._pos = 0

    def write(self, data) -> int:
        view = memoryview(data)
        while view:
            n = self._f.write(view)
            view = view[n:]
            self._pos += n
        return len(data)

    def tell(self) -> int:
        return self._pos

    def flush(self) -> None:
        pass

    def fsync(self) -> None:
        os.fsync(self._f.fileno())

    def close(self) -> None:
        self._f.close()


@dataclass
class TopicStats:
    """Per-topic counters of a recording."""

    topic: str
    type: str
    channel_id: int
    messages: int = 0
    bytes: int = 0
    first_log_time: Optional[int] = None
    last_log_time: Optional[int] = None


@dataclass
class TopicInfo:
    """What a channel is: topic, type, offered QoS and the type hash (RIHS01 string)."""

    topic: str
    type: str
    offered_qos: List[QosSpec] = field(default_factory=list)
    type_hash: str = ''


class BagWriter:
    """Write a rosbag2-compatible MCAP file; thread-safe.

    Chunks are closed when they exceed ``chunk_size`` [bytes] or when the oldest unwritten
    message is older than ``flush_period`` [s] (checked on every write and by
    :meth:`maybe_flush`), and written straight to the OS, so a killed process loses at most
    the open chunk. Call :meth:`finish` (idempotent) to write the summary and metadata.yaml.
    """

    def __init__(self, path, compression: str = 'zstd', chunk_size: int = 1 << 20,
                 flush_period: float = 1.0, metadata_yaml: bool = True,
                 library: str = LIBRARY,
                 definition: Callable[[str], str] = message_definition):
        from mcap.writer import CompressionType, IndexType, Writer
        if compression not in ('zstd', 'none'):
            raise ValueError(f"compression must be 'zstd' or 'none', got {compression!r}")
        if chunk_size < 1024:
            raise ValueError(f'chunk_size {chunk_size} < 1024 bytes')
        if not flush_period > 0:
            raise ValueError(f'flush_period {flush_period} must be > 0 s')
        self.path = Path(path)
        self.path.parent.mkdir(parents=True, exist_ok=True)
        self.compression = compression
        self.flush_period = float(flush_period)
        self.metadata_yaml = metadata_yaml
        self._definition = definition
        self._lock = threading.Lock()
        self._sink = WriteThrough(self.path)
        self._writer = Writer(
            self._sink, chunk_size=int(chunk_size),
            compression=CompressionType.ZSTD if compression == 'zstd' else CompressionType.NONE,
            index_types=IndexType.ALL, repeat_channels=True, repeat_schemas=True,
            use_chunking=True, use_statistics=True, use_summary_offsets=True)
        self._writer.start(profile=ROS2_PROFILE, library=library)
        self._schemas: Dict[str, int] = {}
        self.topics: Dict[str, TopicStats] = {}
        self.infos: Dict[str, TopicInfo] = {}
        self._unflushed_since: Optional[float] = None
        self.finished = False

    # -- registration

    def add_topic(self, info: TopicInfo) -> int:
        """Register a topic (its type's schema once); returns the channel id.

        Raises SchemaError if the type's definition cannot be resolved, ValueError if the
        topic was already added with another type.
        """
        with self._lock:
            if info.topic in self.topics:
                st = self.topics[info.topic]
                if st.type != info.type:
                    raise ValueError(f'{info.topic} already recorded as {st.type}, '
                                     f'not {info.type}')
                return st.channel_id
            if info.type not in self._schemas:
                text = self._definition(info.type)
                self._schemas[info.type] = self._writer.register_schema(
                    name=info.type, encoding=SCHEMA_ENCODING, data=text.encode())
            meta = {'offered_qos_profiles': dump_offered_qos(info.offered_qos)}
            if info.type_hash:
                meta['topic_type_hash'] = info.type_hash
            cid = self._writer.register_channel(
                topic=info.topic, message_encoding=MESSAGE_ENCODING,
                schema_id=self._schemas[info.type], metadata=meta)
            self.topics[info.topic] = TopicStats(info.topic, info.type, cid)
            self.infos[info.topic] = info
            return cid

    # -- data

    def write(self, topic: str, data: bytes, log_time: int, publish_time: Optional[int] = None,
              sequence: int = 0) -> None:
        """Append one serialized message; times in [ns] since the epoch."""
        with self._lock:
            if self.finished:
                raise McapIoError(f'{self.path} is finished')
            st = self.topics[topic]
            self._writer.add_message(channel_id=st.channel_id, log_time=int(log_time),
                                     data=data,
                                     publish_time=int(publish_time if publish_time is not None
                                                      else log_time),
                                     sequence=sequence & 0xFFFFFFFF)
            st.messages += 1
            st.bytes += len(data)
            if st.first_log_time is None:
                st.first_log_time = log_time
            st.last_log_time = log_time
            now = time.monotonic()
            if self._unflushed_since is None:
                self._unflushed_since = now
            elif now - self._unflushed_since >= self.flush_period:
                self._flush_locked()

    def maybe_flush(self) -> None:
        """Close the open chunk if it is older than ``flush_period`` (call periodically)."""
        with self._lock:
            if (not self.finished and self._unflushed_since is not None
                    and time.monotonic() - self._unflushed_since >= self.flush_period):
                self._flush_locked()

    def flush(self) -> None:
        """Close the open chunk now and hand it to the OS."""
        with self._lock:
            if not self.finished:
                self._flush_locked()

    def _flush_locked(self) -> None:
        self._writer.flush()
        self._unflushed_since = None

    # -- end

    @property
    def message_count(self) -> int:
        """Messages written so far."""
        return sum(t.messages for t in self.topics.values())

    @property
    def bytes_written(self) -> int:
        """Bytes handed to the OS so far (file size)."""
        return self._sink.tell()

    def bag_metadata(self) -> dict:
        """The ``rosbag2_bagfile_information`` mapping (metadata version 9)."""
        return bag_metadata(self.path.name, list(self.topics.values()), self.infos)

    def finish(self) -> None:
        """Write the rosbag2 metadata record, the summary and metadata.yaml; close. Idempotent."""
        with self._lock:
            if self.finished:
                return
            self.finished = True
            info = self.bag_metadata()
            try:
                self._writer.add_metadata('rosbag2', {
                    'serialized_metadata': yaml.safe_dump(info, sort_keys=False),
                    'ROS_DISTRO': ROS_DISTRO})
                self._writer.finish()
            finally:
                try:
                    self._sink.fsync()
                finally:
                    self._sink.close()
            if self.metadata_yaml:
                write_metadata_yaml(self.path.parent, info)


def bag_metadata(file_name: str, stats: List[TopicStats], infos: Dict[str, TopicInfo]) -> dict:
    """rosbag2 Jazzy ``rosbag2_bagfile_information`` for one MCAP file (best knowledge)."""
    starts = [s.first_log_time for s in stats if s.first_log_time is not None]
    ends = [s.last_log_time for s in stats if s.last_log_time is not None]
    start = min(starts) if starts else 0
    duration = (max(ends) - start) if ends else 0
    count = sum(s.messages for s in stats)
    return {
        'version': ROSBAG2_VERSION,
        'storage_identifier': 'mcap',
        'duration': {'nanoseconds': int(duration)},
        'starting_time': {'nanoseconds_since_epoch': int(start)},
        'message_count': int(count),
        'topics_with_message_count': [
            {
                'topic_metadata': {
                    'name': s.topic,
                    'type': s.type,
                    'serialization_format': MESSAGE_ENCODING,
                    'offered_qos_profiles': [qos_to_dict(q) for q in infos[s.topic].offered_qos]
                    if s.topic in infos else [],
                    'type_description_hash': infos[s.topic].type_hash if s.topic in infos else '',
                },
                'message_count': int(s.messages),
            }
            for s in stats
        ],
        'compression_format': '',
        'compression_mode': '',
        'relative_file_paths': [file_name],
        'files': [{
            'path': file_name,
            'starting_time': {'nanoseconds_since_epoch': int(start)},
            'duration': {'nanoseconds': int(duration)},
            'message_count': int(count),
        }],
        'custom_data': None,
        'ros_distro': ROS_DISTRO,
    }


def write_metadata_yaml(directory, info: dict) -> Path:
    """Write ``metadata.yaml`` (atomically) so the directory is a rosbag2 bag."""
    path = Path(directory) / 'metadata.yaml'
    tmp = path.with_suffix('.yaml.tmp')
    tmp.write_text(yaml.safe_dump({'rosbag2_bagfile_information': info}, sort_keys=False))
    tmp.replace(path)
    return path
