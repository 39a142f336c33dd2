"""replay_bag on damaged bags (a seeded fuzz test): bit flips, zeroed runs, truncations and broken record
lengths in ROS 1 bags (plain and bz2) and in a ROS 2 conversion. Every case ends with exit 0, 2 or 3 and, unless
0, a one-line message; never a traceback or a hang, and never a partial output folder."""
import contextlib
import io
import os
import random
import shutil
import signal
import struct

import pytest
from test_cli import to_ros2

from dynamic_drive.replay import cli
from dynamic_drive.replay.event_bags import read_events, write_events

BAGS = os.path.join(os.path.dirname(os.path.dirname(os.path.abspath(__file__))), "bags")
CASES_PER_BAG = 100   # 300 in all
SECONDS = 0.5      # of the golden bag's inputs in each base bag: small, so that 300 replays stay quick
HANG = 20          # s: a replay of a one-second bag that takes longer has hung
MAGIC = b"#ROSBAG V2.0\n"


def record_lengths(data):
    """Offsets of every ROS 1 record's header and data length fields (u32), walking the records."""
    offsets, position = [], len(MAGIC)
    while position + 4 <= len(data):
        (header_length,) = struct.unpack_from("<I", data, position)
        data_at = position + 4 + header_length
        if data_at + 4 > len(data):
            break
        offsets += [position, data_at]
        (data_length,) = struct.unpack_from("<I", data, data_at)
        position = data_at + 4 + data_length
    return offsets


def damage(data, rng, ros1):
    data = bytearray(data)
    kind = rng.choice(("flip", "zero", "truncate", "length") if ros1 else ("flip", "zero", "truncate"))
    if kind == "flip":
        for _ in range(rng.randint(1, 20)):
            data[rng.randrange(len(data))] ^= 1 << rng.randrange(8)
    elif kind == "zero":
        start = rng.randrange(len(data))
        end = min(len(data), start + rng.randint(1, 2000))
        data[start:end] = bytes(end - start)
    elif kind == "truncate":
        del data[rng.randrange(len(data)):]
    else:
        where = rng.choice(record_lengths(bytes(data)))
        struct.pack_into("<I", data, where, rng.choice((0, 1, 0xFFFFFFFF, rng.randrange(1 << 32),
                                                        struct.unpack_from("<I", data, where)[0] + rng.randint(-9, 9)
                                                        & 0xFFFFFFFF)))
    return bytes(data), kind


def base_bag(name, folder):
    """(path, the file to damage inside it) of a base bag: ``plain``, ``bz2`` or ``ros2``."""
    events = read_events(os.path.join(BAGS, "flat_thesis.bag"), ["imu", "odom", "cmd_vel", "tf_static"])
    first = min(e.time for e in events)
    events = [e for e in events if e.time <= first + SECONDS]
    plain = str(folder / "plain.bag")
    write_events(plain, events, compress=name == "bz2")
    if name != "ros2":
        return plain, plain
    ros2 = str(folder / "ros2")
    to_ros2(plain, ros2, "sqlite3")
    return ros2, next(os.path.join(ros2, n) for n in os.listdir(ros2) if n.endswith(".db3"))


class HangError(Exception):
    pass


def _alarm(*_):
    raise HangError()


@pytest.mark.parametrize("name", ["plain", "bz2", "ros2"])
def test_damaged_bags_end_in_an_exit_status_and_a_one_line_message(name, tmp_path):
    rng = random.Random("{}-20261218".format(name))
    outcomes = {0: 0, 2: 0, 3: 0}
    base = tmp_path / "base"
    base.mkdir()
    path, target = base_bag(name, base)
    with open(target, "rb") as handle:
        original = handle.read()
    previous = signal.signal(signal.SIGALRM, _alarm)
    try:
        for case in range(CASES_PER_BAG):
            work = tmp_path / "case"
            if work.exists():
                shutil.rmtree(str(work))
            work.mkdir()
            bag = str(work / os.path.basename(path))
            if os.path.isdir(path):
                shutil.copytree(path, bag)
                broken = os.path.join(bag, os.path.basename(target))
            else:
                broken = bag
            damaged, kind = damage(original, rng, name != "ros2")
            with open(broken, "wb") as handle:
                handle.write(damaged)
            label = "{} case {} ({})".format(name, case, kind)
            out = str(work / "out")
            err, stdout = io.StringIO(), io.StringIO()
            signal.alarm(HANG)
            try:
                with contextlib.redirect_stderr(err), contextlib.redirect_stdout(stdout):
                    status = cli.main([bag, "--out", out, "--no-progress", "--no-plot"])
            except HangError:
                pytest.fail("{}: replay_bag hung".format(label))
            except BaseException as error:   # a traceback reaches the user
                pytest.fail("{}: {}: {}".format(label, type(error).__name__, error))
            finally:
                signal.alarm(0)
            assert status in outcomes, "{}: exit {}".format(label, status)
            outcomes[status] += 1
            lines = [line for line in err.getvalue().splitlines() if line.startswith("replay_bag: ")]
            assert "Traceback" not in err.getvalue() + stdout.getvalue(), label
            if status:
                assert lines and all(len(line) < 1000 for line in lines), "{}: {!r}".format(label, err.getvalue())
            assert not [n for n in os.listdir(str(work)) if ".partial" in n or ".old-" in n], label
            if status == 2:
                assert not os.path.exists(out), label
            else:
                assert sorted(os.listdir(out)) == ["outputs.bag", "summary.json"], label
    finally:
        signal.signal(signal.SIGALRM, previous)
    assert sum(outcomes.values()) == CASES_PER_BAG
    assert outcomes[2] > 0   # the damage is real: some cases are refused
