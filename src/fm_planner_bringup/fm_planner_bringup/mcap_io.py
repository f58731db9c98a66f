"""MCAP I/O in the rosbag2 (`ros2` profile) conventions, without rclpy.

What is here:

* :func:`message_definition` - the full ``ros2msg`` schema text of a type, resolved
  recursively from the installed ``share/<pkg>/msg/*.msg`` files (ament index), in the
  layout rosbag2's LocalMessageDefinitionSource writes: the root .msg text, then each
  dependency once (depth-first, first use) as ``\\n`` + 80 ``=`` + ``\\nMSG: pkg/Type\\n`` + text.
* :class:`QosSpec`, :func:`dump_offered_qos`, :func:`parse_offered_qos` - the
  ``offered_qos_profiles`` YAML of rosbag2 Jazzy (metadata version 9: policy names as
  lower-case strings; version 8 integers are accepted when reading).
* :class:`BagWriter` - thread-safe writer: one schema per type, one channel per topic,
  chunks written through to the OS as soon as they are closed (size or age), ``finish()``
  writes the rosbag2 metadata record, the summary and a ``metadata.yaml`` beside the file.
* :class:`RecoveringReader` / :func:`recover` - reads every complete record/chunk of a file
  whose writer died (no summary, truncated last chunk) and rewrites it as a valid MCAP;
  ``recover`` is also a console script.

The rosbag2 formats here are written from knowledge of rosbag2 Jazzy and of the ``rosbags``
library (which reads and writes them); they are not verified against ``ros2 bag`` on this
machine, where rosbag2 is not installable.
"""

from __future__ import annotations

import argparse
import dataclasses
import io
import os
import re
import struct
import sys
import threading
import time
import zlib
from dataclasses import dataclass, field
from pathlib import Path
from typing import Callable, Dict, Iterator, List, Optional

import yaml

ROS2_PROFILE = 'ros2'
SCHEMA_ENCODING = 'ros2msg'
MESSAGE_ENCODING = 'cdr'
ROSBAG2_VERSION = 9  # rosbag2 Jazzy's metadata version (unverified here, see module doc)
ROS_DISTRO = 'jazzy'
LIBRARY = 'fm_planner_bringup/mcap_io'
MCAP_MAGIC = b'\x89MCAP0\r\n'

PRIMITIVE_TYPES = frozenset({
    'bool', 'byte', 'char', 'float32', 'float64', 'int8', 'uint8', 'int16', 'uint16',
    'int32', 'uint32', 'int64', 'uint64', 'string', 'wstring',
})

# rmw's policy enums: the integer values (rosbag2 metadata <= 8) and their names (>= 9).
_HISTORY = ['system_default', 'keep_last', 'keep_all', 'unknown']
_RELIABILITY = ['system_default', 'reliable', 'best_effort', 'unknown', 'best_available']
_DURABILITY = ['system_default', 'transient_local', 'volatile', 'unknown', 'best_available']
_LIVELINESS = ['system_default', 'automatic', 'manual_by_node', 'manual_by_topic', 'unknown',
               'best_available']
#: RMW_DURATION_INFINITE in ns (what rclpy reports for "no deadline/lifespan/lease")
DURATION_INFINITE_NS = 9223372036854775807


class McapIoError(Exception):
    """Base class of the typed failures of this module."""


class SchemaError(McapIoError):
    """A message type whose definition cannot be resolved from the installed .msg files."""

    def __init__(self, type_name: str, reason: str):
        super().__init__(f'cannot resolve message definition of {type_name!r}: {reason}')
        self.type_name = type_name
        self.reason = reason


class QosFormatError(McapIoError):
    """An ``offered_qos_profiles`` string that is not the rosbag2 YAML format."""


class RecoveryError(McapIoError):
    """A file that is not MCAP at all (no magic, no header)."""


# --------------------------------------------------------------------------- schemas

def normalize_type_name(type_name: str) -> tuple[str, str]:
    """Split ``pkg/msg/Type`` or ``pkg/Type`` into ``(pkg, Type)``; raises SchemaError."""
    parts = type_name.strip().split('/')
    if len(parts) == 3 and parts[1] == 'msg':
        pkg, name = parts[0], parts[2]
    elif len(parts) == 2:
        pkg, name = parts
    else:
        raise SchemaError(type_name, 'expected "pkg/msg/Type" (services/actions are not topics)')
    if not re.fullmatch(r'[A-Za-z][A-Za-z0-9_]*', pkg) or \
            not re.fullmatch(r'[A-Za-z][A-Za-z0-9_]*', name):
        raise SchemaError(type_name, 'not a valid ROS type name')
    return pkg, name


def _default_msg_file(pkg: str, name: str) -> Path:
    from ament_index_python.packages import (PackageNotFoundError,
                                             get_package_share_directory)
    try:
        share = get_package_share_directory(pkg)
    except PackageNotFoundError:
        raise SchemaError(f'{pkg}/msg/{name}', f'package {pkg!r} is not in the ament index '
                          '(is the workspace sourced?)') from None
    path = Path(share) / 'msg' / f'{name}.msg'
    if not path.is_file():
        raise SchemaError(f'{pkg}/msg/{name}', f'{path} does not exist')
    return path


def msg_dependencies(text: str, pkg: str) -> List[str]:
    """Non-primitive field types of a .msg text as ``pkg/Type``, in order of first use."""
    deps: List[str] = []
    for raw in text.splitlines():
        line = raw.split('#', 1)[0].strip()
        if not line:
            continue
        tokens = line.split()
        if len(tokens) < 2:
            continue
        ftype = tokens[0]
        rest = line[len(ftype):].strip()
        # constants ("int32 FOO=1") are primitive by definition
        if re.match(r'^[A-Za-z0-9_]+\s*=', rest):
            continue
        base = re.sub(r'\[.*\]$', '', ftype)           # arrays: T[], T[3], T[<=3]
        base = re.sub(r'<=\d+$', '', base)              # bounded strings: string<=10
        if base in PRIMITIVE_TYPES:
            continue
        if '/' in base:
            dpkg, dname = normalize_type_name(base)
        elif base == 'Header':
            dpkg, dname = 'std_msgs', 'Header'
        else:
            dpkg, dname = pkg, base
        dep = f'{dpkg}/{dname}'
        if dep not in deps:
            deps.append(dep)
    return deps


_DEF_CACHE: Dict[str, str] = {}
_DEF_LOCK = threading.Lock()


def message_definition(type_name: str,
                       msg_file: Callable[[str, str], Path] = _default_msg_file) -> str:
    """Full ``ros2msg`` definition of ``pkg/msg/Type`` with every nested type appended.

    ``msg_file(pkg, Type)`` finds a .msg file (default: the ament index). Raises SchemaError
    when any type in the tree is missing.
    """
    pkg, name = normalize_type_name(type_name)
    key = f'{pkg}/msg/{name}'
    if msg_file is _default_msg_file:
        with _DEF_LOCK:
            if key in _DEF_CACHE:
                return _DEF_CACHE[key]
    seen = {f'{pkg}/{name}'}

    def load(p: str, n: str) -> str:
        try:
            return Path(msg_file(p, n)).read_text()
        except SchemaError as exc:
            raise SchemaError(key, exc.reason) from None
        except OSError as exc:
            raise SchemaError(key, f'reading {p}/msg/{n}.msg: {exc}') from None

    def append(p: str, n: str) -> str:
        text = load(p, n)
        out = text
        for dep in msg_dependencies(text, p):
            if dep in seen:
                continue
            seen.add(dep)
            dp, dn = dep.split('/')
            out += '\n' + '=' * 80 + f'\nMSG: {dep}\n' + append(dp, dn)
        return out

    result = append(pkg, name)
    if msg_file is _default_msg_file:
        with _DEF_LOCK:
            _DEF_CACHE[key] = result
    return result


# --------------------------------------------------------------------------- QoS

@dataclass(frozen=True)
class QosSpec:
    """One offered QoS profile as rosbag2 stores it (policy names as rmw's lower-case strings).

    Durations are in [ns]; ``DURATION_INFINITE_NS`` (or 0, "default") means no limit.
    """

    history: str = 'unknown'
    depth: int = 0
    reliability: str = 'reliable'
    durability: str = 'volatile'
    deadline_ns: int = DURATION_INFINITE_NS
    lifespan_ns: int = DURATION_INFINITE_NS
    liveliness: str = 'automatic'
    liveliness_lease_duration_ns: int = DURATION_INFINITE_NS
    avoid_ros_namespace_conventions: bool = False

    def __post_init__(self):
        for fname, names in (('history', _HISTORY), ('reliability', _RELIABILITY),
                             ('durability', _DURABILITY), ('liveliness', _LIVELINESS)):
            if getattr(self, fname) not in names:
                raise QosFormatError(f'{fname}={getattr(self, fname)!r} is not one of {names}')
        if self.depth < 0:
            raise QosFormatError(f'depth={self.depth} < 0')

    @property
    def latched(self) -> bool:
        """True for transient-local durability (a late subscriber gets the last messages)."""
        return self.durability == 'transient_local'


def _dur(ns: int) -> dict:
    return {'sec': int(ns) // 1_000_000_000, 'nsec': int(ns) % 1_000_000_000}


def qos_to_dict(q: QosSpec) -> dict:
    """The rosbag2 v9 mapping of one profile (key order as rosbag2 writes it)."""
    return {
        'history': q.history,
        'depth': int(q.depth),
        'reliability': q.reliability,
        'durability': q.durability,
        'deadline': _dur(q.deadline_ns),
        'lifespan': _dur(q.lifespan_ns),
        'liveliness': q.liveliness,
        'liveliness_lease_duration': _dur(q.liveliness_lease_duration_ns),
        'avoid_ros_namespace_conventions': bool(q.avoid_ros_namespace_conventions),
    }


def dump_offered_qos(profiles: List[QosSpec]) -> str:
    """``offered_qos_profiles`` channel-metadata string (YAML block list; '' for none)."""
    if not profiles:
        return ''
    return yaml.safe_dump([qos_to_dict(p) for p in profiles], sort_keys=False,
                          default_flow_style=False).strip()


def _policy(item: dict, key: str, names: List[str]) -> str:
    value = item.get(key, 'unknown')
    if isinstance(value, bool):
        raise QosFormatError(f'{key}: {value!r} is not a policy')
    if isinstance(value, int):
        if not 0 <= value < len(names):
            raise QosFormatError(f'{key}: integer {value} out of range')
        return names[value]
    value = str(value).lower()
    if value not in names:
        raise QosFormatError(f'{key}: {value!r} is not one of {names}')
    return value


def _parse_dur(item: dict, key: str) -> int:
    d = item.get(key)
    if d is None:
        return DURATION_INFINITE_NS
    try:
        return int(d['sec']) * 1_000_000_000 + int(d['nsec'])
    except (TypeError, KeyError, ValueError):
        raise QosFormatError(f'{key}: {d!r} is not {{sec, nsec}}') from None


def parse_offered_qos(text) -> List[QosSpec]:
    """Parse ``offered_qos_profiles`` (YAML string or already-loaded list; v8 ints or v9 names)."""
    if text is None or (isinstance(text, str) and not text.strip()):
        return []
    if isinstance(text, str):
        try:
            items = yaml.safe_load(text)
        except yaml.YAMLError as exc:
            raise QosFormatError(f'offered_qos_profiles is not YAML: {exc}') from None
    else:
        items = text
    if items is None:
        return []
    if not isinstance(items, list) or not all(isinstance(i, dict) for i in items):
        raise QosFormatError(f'offered_qos_profiles must be a list of mappings, got {items!r}')
    out = []
    for item in items:
        try:
            depth = int(item.get('depth', 0))
        except (TypeError, ValueError):
            raise QosFormatError(f'depth: {item.get("depth")!r} is not an integer') from None
        out.append(QosSpec(
            history=_policy(item, 'history', _HISTORY),
            depth=depth,
            reliability=_policy(item, 'reliability', _RELIABILITY),
            durability=_policy(item, 'durability', _DURABILITY),
            deadline_ns=_parse_dur(item, 'deadline'),
            lifespan_ns=_parse_dur(item, 'lifespan'),
            liveliness=_policy(item, 'liveliness', _LIVELINESS),
            liveliness_lease_duration_ns=_parse_dur(item, 'liveliness_lease_duration'),
            avoid_ros_namespace_conventions=bool(item.get('avoid_ros_namespace_conventions',
                                                          False)),
        ))
    return out


# --------------------------------------------------------------------------- writing

class _WriteThrough:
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
        self._sink = _WriteThrough(self.path)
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
        self.flushes = 0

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
        self.flushes += 1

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


# --------------------------------------------------------------------------- recovery

@dataclass
class RecoveryReport:
    """What :class:`RecoveringReader` found in a file."""

    path: str
    file_size: int = 0
    profile: str = ''
    library: str = ''
    schemas: int = 0
    channels: int = 0
    messages: int = 0
    chunks_ok: int = 0
    chunks_bad: int = 0
    messages_without_channel: int = 0
    has_footer: bool = False
    truncated_at: Optional[int] = None  # offset of the first incomplete record, if any
    errors: List[str] = field(default_factory=list)

    @property
    def complete(self) -> bool:
        """True when the file ended with a footer and nothing had to be skipped."""
        return self.has_footer and self.truncated_at is None and self.chunks_bad == 0


class RecoveringReader:
    """Sequentially read every complete record of an MCAP file, summary or not.

    Yields ``mcap.records`` objects (Header, Schema, Channel, Message, Metadata,
    Attachment); chunks are opened (CRC-checked when a CRC is present) and their records
    yielded. Reading stops at the first record that is cut short (a killed writer) or at the
    footer; a chunk that fails to decompress or to check is skipped and counted. Index and
    summary records are consumed silently. ``report`` is filled while iterating.
    """

    def __init__(self, path):
        self.path = Path(path)
        self.report = RecoveryReport(path=str(path))
        self.schemas: Dict[int, object] = {}
        self.channels: Dict[int, object] = {}

    def records(self) -> Iterator[object]:
        from mcap.data_stream import ReadDataStream
        from mcap.opcode import Opcode
        from mcap.records import Chunk, Header

        rep = self.report
        with open(self.path, 'rb') as f:
            f.seek(0, os.SEEK_END)
            rep.file_size = size = f.tell()
            f.seek(0)
            if f.read(8) != MCAP_MAGIC:
                raise RecoveryError(f'{self.path}: not an MCAP file (bad magic)')
            while True:
                offset = f.tell()
                head = f.read(9)
                if len(head) == 0:
                    break
                if len(head) < 9:
                    rep.truncated_at = offset
                    break
                opcode, length = struct.unpack('<BQ', head)
                if length > size - offset - 9:
                    rep.truncated_at = offset
                    break
                body = f.read(length)
                if opcode == Opcode.FOOTER:
                    rep.has_footer = True
                    break
                stream = ReadDataStream(io.BytesIO(body))
                try:
                    if opcode == Opcode.HEADER:
                        hdr = Header.read(stream)
                        rep.profile, rep.library = hdr.profile, hdr.library
                        yield hdr
                    elif opcode == Opcode.CHUNK:
                        chunk = Chunk.read(stream)
                        try:
                            inner = self._open_chunk(chunk)
                        except Exception as exc:  # corrupt/unsupported chunk: skip, count
                            rep.chunks_bad += 1
                            rep.errors.append(f'chunk at {offset}: {exc}')
                            continue
                        rep.chunks_ok += 1
                        for rec in self._parse_records(inner, offset):
                            yield from self._track(rec)
                    elif opcode == Opcode.DATA_END:
                        continue
                    else:
                        rec = self._read_one(opcode, stream)
                        if rec is not None:
                            yield from self._track(rec)
                except Exception as exc:
                    rep.errors.append(f'record 0x{opcode:02x} at {offset}: {exc}')

    @staticmethod
    def _open_chunk(chunk) -> bytes:
        if chunk.compression == 'zstd':
            import zstandard
            data = zstandard.ZstdDecompressor().decompress(
                chunk.data, max_output_size=chunk.uncompressed_size)
        elif chunk.compression == 'lz4':
            import lz4.frame  # optional dependency, as in mcap
            data = lz4.frame.decompress(chunk.data)
        elif chunk.compression == '':
            data = chunk.data
        else:
            raise McapIoError(f'unsupported chunk compression {chunk.compression!r}')
        if len(data) != chunk.uncompressed_size:
            raise McapIoError(f'chunk size {len(data)} != {chunk.uncompressed_size}')
        if chunk.uncompressed_crc and zlib.crc32(data) != chunk.uncompressed_crc:
            raise McapIoError('chunk CRC mismatch')
        return data

    def _parse_records(self, data: bytes, chunk_offset: int):
        from mcap.data_stream import ReadDataStream
        pos, n = 0, len(data)
        while pos + 9 <= n:
            opcode, length = struct.unpack_from('<BQ', data, pos)
            if pos + 9 + length > n:
                self.report.errors.append(f'chunk at {chunk_offset}: record overruns chunk')
                return
            body = data[pos + 9:pos + 9 + length]
            pos += 9 + length
            rec = self._read_one(opcode, ReadDataStream(io.BytesIO(body)), length)
            if rec is not None:
                yield rec

    @staticmethod
    def _read_one(opcode, stream, length: int = 0):
        from mcap.opcode import Opcode
        from mcap.records import Attachment, Channel, Message, Metadata, Schema
        if opcode == Opcode.SCHEMA:
            return Schema.read(stream)
        if opcode == Opcode.CHANNEL:
            return Channel.read(stream)
        if opcode == Opcode.MESSAGE:
            return Message.read(stream, length)
        if opcode == Opcode.METADATA:
            return Metadata.read(stream)
        if opcode == Opcode.ATTACHMENT:
            return Attachment.read(stream)
        return None  # indexes, statistics, summary offsets: derived data

    def _track(self, rec):
        from mcap.records import Channel, Message, Schema
        rep = self.report
        if isinstance(rec, Schema):
            if rec.id not in self.schemas:
                rep.schemas += 1
            self.schemas[rec.id] = rec
        elif isinstance(rec, Channel):
            if rec.id not in self.channels:
                rep.channels += 1
            self.channels[rec.id] = rec
        elif isinstance(rec, Message):
            if rec.channel_id not in self.channels:
                rep.messages_without_channel += 1
                return
            rep.messages += 1
        yield rec

    def messages(self) -> Iterator[tuple]:
        """``(schema or None, channel, message)`` for every salvageable message, file order."""
        from mcap.records import Message
        for rec in self.records():
            if isinstance(rec, Message):
                ch = self.channels[rec.channel_id]
                yield self.schemas.get(ch.schema_id), ch, rec


def recover(src, dst, compression: str = 'zstd', metadata_yaml: bool = False,
            progress: bool = False) -> RecoveryReport:
    """Rewrite every salvageable message of ``src`` into a complete MCAP file ``dst``.

    Schemas, channels (with their metadata, e.g. offered_qos_profiles), messages (times,
    sequence) and metadata records other than rosbag2's are kept. Returns the report.
    """
    from mcap.records import Channel, Message, Metadata, Schema
    from mcap.writer import CompressionType, IndexType, Writer

    src, dst = Path(src), Path(dst)
    if src.resolve() == dst.resolve():
        raise McapIoError('recover needs a destination different from the source')
    reader = RecoveringReader(src)
    dst.parent.mkdir(parents=True, exist_ok=True)
    sink = _WriteThrough(dst)
    writer = Writer(sink, compression=CompressionType.ZSTD if compression == 'zstd'
                    else CompressionType.NONE, index_types=IndexType.ALL)
    schema_map: Dict[int, int] = {}
    channel_map: Dict[int, int] = {}
    stats: Dict[int, TopicStats] = {}
    infos: Dict[str, TopicInfo] = {}
    started = False
    bar = None
    if progress:
        from tqdm import tqdm
        bar = tqdm(unit='B', unit_scale=True, desc='recover (message bytes)')
    try:
        for rec in reader.records():
            if not started:
                writer.start(profile=reader.report.profile or ROS2_PROFILE,
                             library=f'{LIBRARY} recover')
                started = True
            if isinstance(rec, Schema):
                if rec.id not in schema_map:
                    schema_map[rec.id] = writer.register_schema(rec.name, rec.encoding, rec.data)
            elif isinstance(rec, Channel):
                if rec.id not in channel_map:
                    channel_map[rec.id] = writer.register_channel(
                        rec.topic, rec.message_encoding, schema_map.get(rec.schema_id, 0),
                        dict(rec.metadata))
                    sch = reader.schemas.get(rec.schema_id)
                    stats[rec.id] = TopicStats(rec.topic, sch.name if sch else '',
                                               channel_map[rec.id])
                    try:
                        qos = parse_offered_qos(rec.metadata.get('offered_qos_profiles', ''))
                    except QosFormatError:
                        qos = []
                    infos[rec.topic] = TopicInfo(rec.topic, stats[rec.id].type, qos,
                                                 rec.metadata.get('topic_type_hash', ''))
            elif isinstance(rec, Message):
                writer.add_message(channel_map[rec.channel_id], rec.log_time, rec.data,
                                   rec.publish_time, rec.sequence)
                st = stats[rec.channel_id]
                st.messages += 1
                st.bytes += len(rec.data)
                if st.first_log_time is None:
                    st.first_log_time = rec.log_time
                st.last_log_time = rec.log_time
                if bar is not None:
                    bar.update(len(rec.data))
            elif isinstance(rec, Metadata) and rec.name != 'rosbag2':
                writer.add_metadata(rec.name, dict(rec.metadata))
        if not started:
            writer.start(profile=ROS2_PROFILE, library=f'{LIBRARY} recover')
        info = bag_metadata(dst.name, list(stats.values()), infos)
        writer.add_metadata('rosbag2', {'serialized_metadata': yaml.safe_dump(info,
                                                                              sort_keys=False),
                                        'ROS_DISTRO': ROS_DISTRO})
        writer.finish()
    finally:
        sink.close()
        if bar is not None:
            bar.close()
    if metadata_yaml:
        write_metadata_yaml(dst.parent, info)
    return reader.report


def main(argv=None) -> int:
    """``recover SRC [DST]``: salvage a recording whose writer was killed."""
    ap = argparse.ArgumentParser(
        prog='recover',
        description='Salvage every complete chunk/message of an MCAP file without summary '
                    '(recorder killed, disk full) into a new, complete MCAP file.')
    ap.add_argument('src', help='damaged .mcap file')
    ap.add_argument('dst', nargs='?', help='output file (default: SRC with .recovered.mcap)')
    ap.add_argument('--compression', choices=['zstd', 'none'], default='zstd')
    ap.add_argument('--metadata-yaml', action='store_true',
                    help="also write a rosbag2 metadata.yaml in DST's directory")
    ap.add_argument('--info', action='store_true', help='only report, write nothing')
    args = ap.parse_args(argv)
    src = Path(args.src)
    if not src.is_file():
        print(f'recover: {src}: no such file', file=sys.stderr)
        return 2
    try:
        if args.info:
            reader = RecoveringReader(src)
            for _ in reader.records():
                pass
            rep = reader.report
        else:
            dst = Path(args.dst) if args.dst else src.with_name(src.stem + '.recovered.mcap')
            rep = recover(src, dst, args.compression, args.metadata_yaml, progress=True)
    except McapIoError as exc:
        print(f'recover: {exc}', file=sys.stderr)
        return 1
    d = dataclasses.asdict(rep)
    errors = d.pop('errors')
    for k, v in d.items():
        print(f'{k}: {v}')
    for e in errors[:20]:
        print(f'error: {e}')
    if not args.info:
        print(f'written: {dst}')
    return 0


if __name__ == '__main__':
    sys.exit(main())
