#!/usr/bin/env python3
"""A time window of a ROS 1 bag, messages copied byte for byte with their connections (bz2 chunks).

    source env.sh && python tools/bag_excerpt.py SRC.bag DST.bag --start S --duration S [--topic T ...]

Made test/bags/jackal_excerpt.bag from shared/reference/bags/jackal_imu_odom.bag (test/bags/README.md).
"""
import argparse

from dynamic_drive.files import atomic_path
from dynamic_drive.replay.ros1_bag import Bag1Reader, Bag1Writer


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("source")
    parser.add_argument("target")
    parser.add_argument("--start", type=float, default=0.0, help="s after the bag's start")
    parser.add_argument("--duration", type=float, required=True, help="s")
    parser.add_argument("--topic", action="append", default=[], help="only these topics (default: all)")
    args = parser.parse_args()
    reader = Bag1Reader(args.source)
    connections = [c for c in reader.connections if not args.topic or c.topic in args.topic]
    begin = reader.start + int(round(args.start * 1e9))
    count = 0
    with atomic_path(args.target) as partial:
        writer = Bag1Writer(partial, compress=True)
        ids = {c.id: writer.add_connection(c.topic, c.msgtype, c.msgdef, c.md5sum, c.latching) for c in connections}
        for connection, time, data in reader.messages(list(ids), begin, begin + int(round(args.duration * 1e9))):
            writer.write(ids[connection], time, data)
            count += 1
        writer.close()
    reader.close()
    print("{}: {} messages".format(args.target, count))


if __name__ == "__main__":
    main()
