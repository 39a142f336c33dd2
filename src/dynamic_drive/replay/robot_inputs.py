"""A robot's own recording read as the nodes' inputs: ROS 1 bags (by :mod:`.ros1_bag`) and ROS 2 bags (sqlite3
and mcap, by rosbags). No master, no rospy.

:func:`open_inputs` finds the input topics (by message type when there is one of each, else by the name given)
and :meth:`InputBag.messages` yields them in time order as :class:`InputMessage` s, decoded by :mod:`.wire`
(only the fields the nodes read). A message that does not decode is counted, never passed on; a bag that
cannot be read raises :class:`BagError` naming it.
"""
import heapq
import math
import os
import struct
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, Dict, Iterator, List, NamedTuple, Optional, Sequence, Tuple

from rosbags.highlevel import AnyReader

from dynamic_drive.control.inputs import ODOM
from dynamic_drive.replay import wire
from dynamic_drive.replay.ros1_bag import MAGIC, Bag1Error, Bag1Reader

IMU, CMD, E_STOP, GNSS = "imu", "cmd", "e_stop", "gnss"   # and ODOM: control2's odometry input
INPUTS = (IMU, ODOM, CMD, E_STOP, GNSS)
# The message types of each input; the first is the one a ROS 1 robot records.
TYPES: Dict[str, Tuple[str, ...]] = {
    IMU: (wire.IMU_TYPE,),
    ODOM: (wire.ODOMETRY_TYPE,),
    CMD: (wire.TWIST_TYPE, wire.TWIST_STAMPED_TYPE),
    E_STOP: (wire.BOOL_TYPE,),
    GNSS: (wire.NAVSATFIX_TYPE,),
}
REQUIRED = (IMU,)
FLAGS = {IMU: "--imu", ODOM: "--odom", CMD: "--cmd", E_STOP: "--e-stop", GNSS: "--gnss"}
TF_STATIC = "/tf_static"
# Within one instant the nodes see an e-stop, then odometry and fixes, then the IMU, then the command (what the
# base was told at that instant follows from the IMU sample before it).
ORDER = {E_STOP: 0, ODOM: 1, GNSS: 2, IMU: 3, CMD: 4}
UNDECODABLE = "undecodable"


class BagError(Exception):
    """A bag that cannot be replayed: unreadable, truncated, a topic missing, ambiguous or empty."""


class InputMessage(NamedTuple):
    """One input, received at ``time`` (s, the bag's record time; ``time_ns`` exactly); ``stamp_ns`` its header
    stamp where it has one (a tuple: a replay makes tens of thousands).

    ``values``: imu (x, y, z, w, orientation_covariance[0]); odom (x, y, qx, qy, qz, qw) of the pose;
    cmd (linear.x, angular.z); e_stop (1.0 or 0.0); gnss (latitude, longitude, altitude, status, east and north
    variances, covariance type)."""

    kind: str
    time: float
    values: Tuple[float, ...]
    time_ns: int = 0
    stamp_ns: Optional[int] = None
    frame: str = ""

    @property
    def stamp(self) -> Optional[float]:
        return None if self.stamp_ns is None else self.stamp_ns / 1e9


class Channel(NamedTuple):
    """One connection of an opened bag: a key for reading it, its topic, type (pkg/msg/Name) and message count."""

    key: Any
    topic: str
    msgtype: str
    msgcount: int


class _Ros1Bags:
    """ROS 1 bags read by :mod:`dynamic_drive.replay.ros1_bag` (several merged by receive time)."""

    ros2 = False

    def __init__(self, paths: Sequence[str]) -> None:
        self.readers = []
        try:
            for path in paths:
                self.readers.append(Bag1Reader(path))
        except BaseException:
            self.close()
            raise
        self.channels = [Channel((index, c.id), c.topic, _ros2_name(c.msgtype), c.msgcount)
                         for index, reader in enumerate(self.readers) for c in reader.connections]
        self.start_ns = min(r.start for r in self.readers)
        self.end_ns = max(r.end for r in self.readers)

    def messages(self, keys: Sequence[Any], start: Optional[int], stop: Optional[int]
                 ) -> Iterator[Tuple[Any, int, bytes]]:
        streams = []
        for index, reader in enumerate(self.readers):
            ids = [cid for bag, cid in keys if bag == index]
            if ids:
                streams.append(_keyed(index, reader.messages(ids, start, stop)))
        if len(streams) == 1:
            return streams[0]
        return heapq.merge(*streams, key=lambda item: item[1])

    def close(self) -> None:
        for reader in self.readers:
            reader.close()


def _keyed(index: int, messages: Iterator[Tuple[int, int, bytes]]) -> Iterator[Tuple[Any, int, bytes]]:
    """A bag's messages keyed (bag index, connection id): the index bound now, not when the stream is read."""
    for connection, time, raw in messages:
        yield (index, connection), time, raw


class _AnyBags:
    """ROS 2 bags read by rosbags."""

    def __init__(self, paths: Sequence[str]) -> None:
        self.reader = _any_reader([_bag_path(p) for p in paths])
        self.reader.open()
        self.ros2 = bool(self.reader.is2)
        self.connections = {id(c): c for c in self.reader.connections}   # rosbags' connections are unhashable
        self.channels = [Channel(key, c.topic, c.msgtype, c.msgcount) for key, c in self.connections.items()]
        self.start_ns, self.end_ns = self.reader.start_time, self.reader.end_time

    def messages(self, keys: Sequence[Any], start: Optional[int], stop: Optional[int]
                 ) -> Iterator[Tuple[Any, int, bytes]]:
        connections = [self.connections[key] for key in keys]
        for connection, time, raw in self.reader.messages(connections=connections, start=start, stop=stop):
            yield id(connection), time, raw

    def close(self) -> None:
        self.reader.close()


def _ros2_name(msgtype: str) -> str:
    package, _, name = msgtype.partition("/")
    return package + "/msg/" + name


@dataclass
class InputBag:
    """The bags opened for replay, their chosen topics, and what reading them found."""

    paths: List[str]
    topics: Dict[str, str]             # input kind -> topic
    start_ns: int                      # the first record time of the bags
    end_ns: int                        # the last
    ros2: bool
    frames: List[wire.Transform] = field(default_factory=list)
    undecodable: Dict[str, int] = field(default_factory=dict)   # input kind -> messages that did not decode
    _source: Any = None
    _decoders: Dict[str, wire.Decoder] = field(default_factory=dict)
    _kinds: Dict[Any, str] = field(default_factory=dict)        # channel key -> input kind

    @property
    def start(self) -> float:
        return self.start_ns / 1e9

    @property
    def end(self) -> float:
        return self.end_ns / 1e9

    def messages(self, start: float = 0.0, duration: float = math.inf) -> Iterator[InputMessage]:
        """The inputs from ``start`` s after the bags' start for ``duration`` s, in record-time order (within
        one instant: ORDER). Raises BagError when the bag turns out truncated or corrupt while reading."""
        begin = self.start_ns + max(0, int(round(start * 1e9)))
        stop = begin + int(round(duration * 1e9)) + 1 if math.isfinite(duration) else None
        kinds, decoders = self._kinds, self._decoders
        pending: List[InputMessage] = []
        try:
            for key, timestamp, raw in self._source.messages(list(kinds), begin, stop):
                kind = kinds[key]
                try:
                    values, stamp_ns, frame = decoders[kind](raw)
                except (struct.error, UnicodeDecodeError, IndexError, ValueError):
                    self.undecodable[kind] = self.undecodable.get(kind, 0) + 1
                    continue
                message = InputMessage(kind, timestamp / 1e9, values, timestamp, stamp_ns, frame)
                if pending and timestamp != pending[0].time_ns:
                    if len(pending) == 1:
                        yield pending[0]
                    else:
                        yield from sorted(pending, key=_order)
                    pending = []
                pending.append(message)
        except BagError:
            raise
        except Exception as error:   # rosbags' and ros1_bag's errors, struct/bz2/lz4 errors on corrupt data
            raise BagError("{}: cannot read past {:.3f} s: {}".format(
                ", ".join(self.paths), (pending[-1].time_ns - self.start_ns) / 1e9 if pending else 0.0,
                error)) from error
        yield from sorted(pending, key=_order)

    def close(self) -> None:
        if self._source is not None:
            self._source.close()
            self._source = None


def _order(message: InputMessage) -> int:
    return ORDER[message.kind]


def open_inputs(paths: Sequence[str], chosen: Optional[Dict[str, str]] = None) -> InputBag:
    """Open ``paths`` (ROS 1 .bag files, or ROS 2 bag folders / .db3 / .mcap files) and choose the input
    topics: ``chosen`` {kind: topic} where given, else the one topic of the kind's message type. Raises
    BagError naming the bag and the problem (and, for an ambiguous kind, the candidates and the flag)."""
    chosen = {k: v for k, v in (chosen or {}).items() if v}
    for path in paths:
        if not os.path.exists(path):
            raise BagError("{}: no such bag".format(path))
    source: Any = None
    ros1 = [_is_ros1(p) for p in paths]
    if any(ros1) and not all(ros1):
        raise BagError("{}: ROS 1 and ROS 2 bags together; replay one kind at a time".format(", ".join(paths)))
    if all(ros1):
        try:
            source = _Ros1Bags(paths)
        except Bag1Error as error:
            raise BagError(str(error)) from error
        except (OSError, struct.error, ValueError) as error:
            raise BagError("{}: not a readable ROS 1 bag: {}".format(", ".join(paths), error)) from error
    else:
        try:
            source = _AnyBags(paths)
        except Exception as error:
            raise BagError("{}: not a readable ROS 2 bag: {}".format(", ".join(paths), error)) from error
    try:
        return _choose(source, list(paths), chosen)
    except BaseException:
        source.close()
        raise


def _is_ros1(path: str) -> bool:
    if not os.path.isfile(path):
        return False
    with open(path, "rb") as handle:
        return handle.read(len(MAGIC)) == MAGIC


def _any_reader(paths: List[Path]) -> Any:
    """rosbags' reader of ROS 2 bags, with ROS 2's standard types for bags that do not carry their
    message definitions (rosbags < 0.10, for Python 3.8, has them built in)."""
    try:
        from rosbags.typesys import Stores, get_typestore
    except ImportError:
        return AnyReader(paths)
    return AnyReader(paths, default_typestore=get_typestore(Stores.ROS2_FOXY))


def _bag_path(path: str) -> Path:
    """rosbags opens a ROS 2 bag by its folder; a user may name the .db3 or .mcap file inside it."""
    p = Path(path)
    if p.is_file() and p.suffix in (".db3", ".mcap") and (p.parent / "metadata.yaml").exists():
        return p.parent
    return p


def _choose(source: Any, paths: List[str], chosen: Dict[str, str]) -> InputBag:
    name = ", ".join(paths)
    by_topic: Dict[str, List[Channel]] = {}
    for channel in source.channels:
        by_topic.setdefault(channel.topic, []).append(channel)
    types = {topic: channels[0].msgtype for topic, channels in by_topic.items()}
    counts = {topic: sum(c.msgcount for c in channels) for topic, channels in by_topic.items()}
    topics: Dict[str, str] = {}
    for kind in INPUTS:
        candidates = sorted(t for t, msgtype in types.items() if msgtype in TYPES[kind])
        if kind in chosen:
            topic = chosen[kind]
            if topic not in types:
                raise BagError("{}: no topic {} ({} {}); its topics: {}".format(
                    name, topic, FLAGS[kind], topic, _listing(types)))
            if types[topic] not in TYPES[kind]:
                raise BagError("{}: {} is {}, not {}".format(name, topic, types[topic], " or ".join(TYPES[kind])))
        elif len(candidates) == 1:
            topic = candidates[0]
        elif not candidates:
            if kind in REQUIRED:
                raise BagError("{}: no {} topic; its topics: {}".format(name, TYPES[kind][0], _listing(types)))
            continue
        else:
            raise BagError("{}: {} topics of type {}: {}; choose one with {} TOPIC".format(
                name, len(candidates), " or ".join(TYPES[kind]), ", ".join(candidates), FLAGS[kind]))
        if counts[topic] == 0:
            raise BagError("{}: topic {} has no messages".format(name, topic))
        topics[kind] = topic
    bag = InputBag(paths, topics, source.start_ns, source.end_ns, source.ros2, _source=source)
    for kind, topic in topics.items():
        bag._decoders[kind] = wire.decoder(types[topic], source.ros2)
        for channel in by_topic[topic]:
            bag._kinds[channel.key] = kind
    if TF_STATIC in by_topic:
        bag.frames = _static_frames(source, by_topic[TF_STATIC], name)
    return bag


def _listing(types: Dict[str, str]) -> str:
    return ", ".join("{} ({})".format(t, m) for t, m in sorted(types.items())) or "none"


def _static_frames(source: Any, channels: List[Channel], name: str) -> List[wire.Transform]:
    """The static transforms in the bags: (parent, child, rotation, translation)."""
    found = []
    try:
        for _, _, raw in source.messages([c.key for c in channels], None, None):
            found.extend(wire.static_transforms(raw, source.ros2))
    except Exception as error:
        raise BagError("{}: cannot read {}: {}".format(name, TF_STATIC, error)) from error
    return found
