"""ROS 1 bags (format 2.0) read and written directly: the records of the ROS wiki's Bags/Format/2.0, parsed
and built with :mod:`struct`; chunks uncompressed, bz2 or lz4 (read; written: none or bz2). ROS-free. The
package's one ROS 1 bag reader (ROS 2 bags are rosbags').

rosbags reads and writes these too, at several times the cost per message, and a replay handles tens of
thousands of them (why the package keeps its own). The tests read what :class:`Bag1Writer` writes with rosbag,
rosbags and rostopic, and check that :class:`Bag1Reader` yields what rosbags yields.
"""
import bz2
import heapq
import struct
from typing import BinaryIO, Callable, Dict, Iterator, List, NamedTuple, Optional, Sequence, Set, Tuple

MAGIC = b"#ROSBAG V2.0\n"
OP_MESSAGE, OP_BAG_HEADER, OP_INDEX, OP_CHUNK, OP_CHUNK_INFO, OP_CONNECTION = 2, 3, 4, 5, 6, 7
_U32 = struct.Struct("<I")
_U64 = struct.Struct("<Q")
_TIME = struct.Struct("<II")
_TIME_LENGTH = struct.Struct("<III")
_OP_FIELD = b"\x04\x00\x00\x00op=\x02"          # a message record header's fields, as written
_CONN_FIELD = b"\x09\x00\x00\x00conn="
_TIME_FIELD = b"\x0d\x00\x00\x00time="


class Bag1Error(Exception):
    """Not a ROS 1 bag this module reads (not 2.0, unindexed, a chunk compression other than none, bz2 or lz4,
    or corrupt)."""


class Connection(NamedTuple):
    """One connection of a bag: its id, topic, ROS 1 type (pkg/Name), md5sum, definition, latching, and how many
    messages it has."""

    id: int
    topic: str
    msgtype: str
    md5sum: str
    msgdef: str
    latching: bool
    msgcount: int


def _header_bytes(fields: Sequence[Tuple[str, bytes]]) -> bytes:
    return b"".join(_U32.pack(len(name) + 1 + len(value)) + name.encode() + b"=" + value for name, value in fields)


def _record(header: bytes, data: bytes) -> bytes:
    return _U32.pack(len(header)) + header + _U32.pack(len(data)) + data


def _text(value: bytes) -> str:
    """A header field's bytes as text (UTF-8)."""
    return value.decode()


def parse_header(raw: bytes) -> Dict[str, bytes]:
    """A record header's fields {name: value bytes}."""
    fields: Dict[str, bytes] = {}
    position, end = 0, len(raw)
    while position < end:
        (length,) = _U32.unpack_from(raw, position)
        position += 4
        if length > end - position:
            raise Bag1Error("a header field runs past its header")
        field = raw[position:position + length]
        position += length
        name, equals, value = field.partition(b"=")
        if not equals:
            raise Bag1Error("a header field without '='")
        fields[name.decode("ascii", "replace")] = value
    return fields


class Bag1Writer:
    """A ROS 1 bag (format 2.0, indexed, chunked) written message by message: the records of the ROS wiki's
    Bags/Format/2.0, built with :mod:`struct` (rosbags' writer costs several times as much per message, and a
    replay writes tens of thousands). Read back by rosbag, rosbags and rostopic in the tests."""

    CHUNK_SIZE = 768 * 1024   # bytes of messages per chunk, as rosbag's default

    def __init__(self, path: str, compress: bool = False) -> None:
        self._file = open(path, "wb")   # noqa: SIM115 (closed by close() or abort())
        self._compress = compress
        self._file.write(b"#ROSBAG V2.0\n")
        self._header_pos = self._file.tell()
        self._write_bag_header(0, 0, 0)
        self._connections: List[Tuple[bytes, bytes]] = []   # (record header, connection header) per id
        self._prefix: List[bytes] = []                      # the message record's bytes before its time
        self._chunks: List[Tuple[int, int, int, Dict[int, int]]] = []
        self._new_chunk()

    def _write_bag_header(self, index_pos: int, connections: int, chunks: int) -> None:
        header = _header_bytes([("op", b"\x03"), ("index_pos", struct.pack("<Q", index_pos)),
                               ("conn_count", _U32.pack(connections)), ("chunk_count", _U32.pack(chunks))])
        self._file.write(_record(header, b" " * (4096 - 8 - len(header))))

    def add_connection(self, topic: str, msgtype: str, msgdef: str, md5sum: str, latching: bool) -> int:
        """A connection (topic of a ROS 1 type ``pkg/Name``); returns its id."""
        index = len(self._connections)
        fields = [("topic", topic.encode()), ("type", msgtype.encode()), ("md5sum", md5sum.encode()),
                  ("message_definition", msgdef.encode())]
        if latching:
            fields.append(("latching", b"1"))
        record = _header_bytes([("op", b"\x07"), ("conn", _U32.pack(index)), ("topic", topic.encode())])
        self._connections.append((record, _header_bytes(fields)))
        self._prefix.append(_U32.pack(38) + _header_bytes([("op", b"\x02"), ("conn", _U32.pack(index))])
                            + _U32.pack(13) + b"time=")
        self._chunk.append(_record(*self._connections[index]))
        self._chunk_size += len(self._chunk[-1])
        self._chunk_new_connections.add(index)
        return index

    def _new_chunk(self) -> None:
        self._chunk: List[bytes] = []
        self._chunk_size = 0
        # connection -> its messages' index entries (time secs, nsecs, offset in the chunk), packed as written
        self._chunk_index: Dict[int, List[bytes]] = {}
        self._chunk_start: Optional[int] = None   # the chunk's earliest receive time, ns
        self._chunk_end = 0                       # its latest, ns
        self._chunk_new_connections: set = set()

    def write(self, connection: int, time_ns: int, data: bytes) -> None:
        """One message of ``connection`` received at ``time_ns``, serialised."""
        index = self._chunk_index.get(connection)
        if index is None:
            index = self._chunk_index[connection] = []
            if connection not in self._chunk_new_connections:   # each chunk names the connections it holds
                self._chunk.append(_record(*self._connections[connection]))
                self._chunk_size += len(self._chunk[-1])
                self._chunk_new_connections.add(connection)
        secs, nsecs = divmod(time_ns, 1000000000)
        index.append(_TIME_LENGTH.pack(secs, nsecs, self._chunk_size))
        if self._chunk_start is None or time_ns < self._chunk_start:
            self._chunk_start = time_ns
        if time_ns > self._chunk_end:
            self._chunk_end = time_ns
        record = b"".join((self._prefix[connection], _TIME_LENGTH.pack(secs, nsecs, len(data)), data))
        self._chunk.append(record)
        self._chunk_size += len(record)
        if self._chunk_size >= self.CHUNK_SIZE:
            self._flush_chunk()

    def _flush_chunk(self) -> None:
        if not self._chunk:
            return
        start, end = (self._chunk_start, self._chunk_end) if self._chunk_start is not None else (0, 0)
        data = b"".join(self._chunk)
        stored = bz2.compress(data) if self._compress else data
        position = self._file.tell()
        header = _header_bytes([("op", b"\x05"), ("compression", b"bz2" if self._compress else b"none"),
                               ("size", _U32.pack(len(data)))])
        self._file.write(_record(header, stored))
        counts = {}
        for connection in sorted(self._chunk_index):
            entries = self._chunk_index[connection]
            counts[connection] = len(entries)
            header = _header_bytes([("op", b"\x04"), ("ver", _U32.pack(1)), ("conn", _U32.pack(connection)),
                                   ("count", _U32.pack(len(entries)))])
            self._file.write(_record(header, b"".join(entries)))
        self._chunks.append((position, start, end, counts))
        self._new_chunk()

    def close(self) -> None:
        """The last chunk, the index (connections, chunk infos), and the bag header pointing at it."""
        self._flush_chunk()
        index_pos = self._file.tell()
        for record, connection_header in self._connections:
            self._file.write(_record(record, connection_header))
        for position, start, end, counts in self._chunks:
            header = _header_bytes([("op", b"\x06"), ("ver", _U32.pack(1)), ("chunk_pos", struct.pack("<Q", position)),
                                   ("start_time", _TIME.pack(*divmod(start, 1000000000))),
                                   ("end_time", _TIME.pack(*divmod(end, 1000000000))),
                                   ("count", _U32.pack(len(counts)))])
            body = b"".join(_TIME.pack(connection, count) for connection, count in sorted(counts.items()))
            self._file.write(_record(header, body))
        self._file.seek(self._header_pos)
        self._write_bag_header(index_pos, len(self._connections), len(self._chunks))
        self._file.close()

    def abort(self) -> None:
        self._file.close()


class _ChunkInfo(NamedTuple):
    position: int
    start: int
    end: int
    counts: Dict[int, int]


class Bag1Reader:
    """An indexed ROS 1 bag: its connections (:attr:`connections`), start and end (ns), and its messages in
    receive-time order (:meth:`messages`). A context manager: ``with Bag1Reader(path) as bag:`` closes it."""

    def __init__(self, path: str) -> None:
        self.path = path
        self._file: BinaryIO = open(path, "rb")   # noqa: SIM115 (closed by close())
        try:
            self._open()
        except (struct.error, ValueError, KeyError) as error:
            self._file.close()
            raise Bag1Error("{}: corrupt bag: {}".format(path, error)) from error
        except BaseException:
            self._file.close()
            raise

    def _read_record(self) -> Tuple[Dict[str, bytes], bytes]:
        head = self._file.read(4)
        if len(head) < 4:
            raise Bag1Error("{}: ends in the middle of a record".format(self.path))
        header = self._file.read(_U32.unpack(head)[0])
        size = self._file.read(4)
        if len(size) < 4:
            raise Bag1Error("{}: ends in the middle of a record".format(self.path))
        (length,) = _U32.unpack(size)
        data = self._file.read(length)
        if len(data) < length:
            raise Bag1Error("{}: ends in the middle of a record".format(self.path))
        return parse_header(header), data

    def _open(self) -> None:
        if self._file.read(len(MAGIC)) != MAGIC:
            raise Bag1Error("{}: not a ROS 1 bag of format 2.0".format(self.path))
        header, _ = self._read_record()
        if header.get("op") != bytes([OP_BAG_HEADER]):
            raise Bag1Error("{}: no bag header record".format(self.path))
        (index_position,) = _U64.unpack(header["index_pos"])
        (connection_count,) = _U32.unpack(header["conn_count"])
        (chunk_count,) = _U32.unpack(header["chunk_count"])
        if index_position == 0:
            raise Bag1Error("{}: not indexed (was its recording interrupted? `rosbag reindex` repairs it)".format(
                self.path))
        self._file.seek(index_position)
        found = []
        for _ in range(connection_count):
            record, data = self._read_record()
            if record.get("op") != bytes([OP_CONNECTION]):
                raise Bag1Error("{}: the index lacks a connection record".format(self.path))
            found.append((_U32.unpack(record["conn"])[0], _text(record["topic"]), parse_header(data)))
        self.chunks: List[_ChunkInfo] = []
        for _ in range(chunk_count):
            record, data = self._read_record()
            if record.get("op") != bytes([OP_CHUNK_INFO]):
                raise Bag1Error("{}: the index lacks a chunk info record".format(self.path))
            counts = dict(struct.iter_unpack("<II", data))
            self.chunks.append(_ChunkInfo(_U64.unpack(record["chunk_pos"])[0], _time(record["start_time"]),
                                          _time(record["end_time"]), counts))
        totals: Dict[int, int] = {}
        for chunk in self.chunks:
            for connection, count in chunk.counts.items():
                totals[connection] = totals.get(connection, 0) + count
        self.connections = [Connection(cid, topic, _text(fields["type"]), _text(fields.get("md5sum", b"")),
                                       _text(fields.get("message_definition", b"")), fields.get("latching") == b"1",
                                       totals.get(cid, 0)) for cid, topic, fields in found]
        self.start = min((c.start for c in self.chunks), default=0)
        self.end = max((c.end for c in self.chunks), default=0)
        if self.chunks:   # a bag's chunks share one compression: refuse at once what this module cannot read
            self._file.seek(self.chunks[0].position)
            (length,) = _U32.unpack(self._file.read(4))
            compression = parse_header(self._file.read(length)).get("compression", b"none")
            if compression not in _DECOMPRESSORS:
                raise Bag1Error("{}: chunks compressed with {}".format(self.path, _text(compression)))

    def _chunk_messages(self, chunk: _ChunkInfo, wanted: Set[int]) -> List[Tuple[int, int, int, bytes]]:
        """(time ns, chunk order, connection, data) of the wanted messages of one chunk, sorted by time."""
        self._file.seek(chunk.position)
        header, stored = self._read_record()
        decompress = _DECOMPRESSORS.get(header.get("compression", b"none"))
        if decompress is None:
            raise Bag1Error("{}: chunks compressed with {}".format(self.path, _text(header["compression"])))
        data = decompress(stored)
        found = []
        position, end, view = 0, len(data), memoryview(data)
        base = chunk.position << 32   # orders equal times by chunk, then by position in it
        while position < end:
            (header_length,) = _U32.unpack_from(data, position)
            start = position + 4
            position = start + header_length
            (length,) = _U32.unpack_from(data, position)
            position += 4
            if position + length > end:
                raise Bag1Error("{}: a record runs past its chunk".format(self.path))
            # The two layouts of a message record's header that rosbag writes (Python: op, conn, time; C++:
            # conn, op, time), recognised without parsing; anything else is parsed.
            if header_length == 38 and data.startswith(_TIME_FIELD, start + 21) and (
                    (data.startswith(_OP_FIELD, start) and data.startswith(_CONN_FIELD, start + 8)) or
                    (data.startswith(_CONN_FIELD, start) and data.startswith(_OP_FIELD, start + 13))):
                (connection,) = _U32.unpack_from(data, start + 17 if data[start] == 4 else start + 9)
                if connection in wanted:
                    secs, nsecs = _TIME.unpack_from(data, start + 30)
                    found.append((secs * 1000000000 + nsecs, base + position, connection,
                                  bytes(view[position:position + length])))
            else:
                fields = parse_header(data[start:start + header_length])
                if fields.get("op") == bytes([OP_MESSAGE]):
                    (connection,) = _U32.unpack(fields["conn"])
                    if connection in wanted:
                        found.append((_time(fields["time"]), base + position, connection,
                                      bytes(view[position:position + length])))
            position += length
        found.sort()
        return found

    def messages(self, connections: Sequence[int], start: Optional[int] = None, stop: Optional[int] = None
                 ) -> Iterator[Tuple[int, int, bytes]]:
        """(connection id, time ns, data) of ``connections``' messages with start <= time < stop, in time
        order (at equal times, in the order they were written)."""
        wanted = set(connections)
        chunks = sorted((c for c in self.chunks if wanted & set(c.counts)
                         and (start is None or c.end >= start) and (stop is None or c.start < stop)),
                        key=lambda c: (c.start, c.position))
        heap: List[Tuple[int, int, int, bytes]] = []
        for index, chunk in enumerate(chunks):
            items = self._chunk_messages(chunk, wanted)
            # Messages before the next chunk's start cannot be preceded by any of its own.
            horizon = chunks[index + 1].start if index + 1 < len(chunks) else None
            if not heap and (horizon is None or not items or items[-1][0] < horizon):
                ready: List[Tuple[int, int, int, bytes]] = items     # the usual case: chunks do not overlap
            else:
                for item in items:
                    heapq.heappush(heap, item)
                ready = []
                while heap and (horizon is None or heap[0][0] < horizon):
                    ready.append(heapq.heappop(heap))
            for time, _, connection, data in ready:
                if stop is not None and time >= stop:
                    return
                if start is None or time >= start:
                    yield connection, time, data

    def close(self) -> None:
        self._file.close()

    def __enter__(self) -> "Bag1Reader":
        return self

    def __exit__(self, *exc: object) -> None:
        self.close()


def _lz4(data: bytes) -> bytes:
    # rosbag's lz4 chunks are LZ4 frames (roslz4); the lz4 module comes with rosbags.
    import lz4.frame

    return lz4.frame.decompress(data)


_DECOMPRESSORS: Dict[bytes, Callable[[bytes], bytes]] = {b"none": bytes, b"bz2": bz2.decompress, b"lz4": _lz4}


def _time(raw: bytes) -> int:
    secs, nsecs = _TIME.unpack(raw)
    return secs * 1000000000 + nsecs
