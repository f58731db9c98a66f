"""Salvaging MCAP files whose writer died, and the ``recover`` console script.

:class:`RecoveringReader` reads every complete record/chunk of a file whose writer died
(no summary, truncated last chunk); :func:`recover` rewrites what it found as a valid
MCAP (with the rosbag2 metadata of :mod:`.mcap_writer`); :func:`main` is ``ros2 run
fm_planner_bringup recover``. No rclpy.
"""

from __future__ import annotations

import argparse
import dataclasses
import io
import os
import struct
import sys
import zlib
from dataclasses import dataclass, field
from pathlib import Path
from typing import Dict, Iterator, List, Optional

import yaml

from .mcap_qos import QosFormatError, parse_offered_qos
from .mcap_schemas import McapIoError
from .mcap_writer import (LIBRARY, ROS2_PROFILE, ROS_DISTRO, TopicInfo, TopicStats,
                          WriteThrough, bag_metadata, write_metadata_yaml)

MCAP_MAGIC = b'\x89MCAP0\r\n'


class RecoveryError(McapIoError):
    """A file that is not MCAP at all (no magic, no header)."""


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
    sink = WriteThrough(dst)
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
