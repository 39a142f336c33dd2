"""``replay_bag`` as a user runs it (replay.cli, replay.robot_inputs, replay.wire, replay.ros1_bag): a real
robot's recording (the Jackal excerpt), ROS 2 bags, the outputs and the summary, --compare, and bad input."""
import json
import os
import shutil
import subprocess
import sys

import pytest
from rosbags.rosbag1 import Reader

from dynamic_drive.replay import cli
from dynamic_drive.replay.event_bags import EventWriter, read_events
from dynamic_drive.replay.events import Event
from dynamic_drive.replay.robot_inputs import open_inputs
from dynamic_drive.replay.ros1_bag import Bag1Reader, Bag1Writer

BAGS = os.path.join(os.path.dirname(os.path.dirname(os.path.abspath(__file__))), "bags")
JACKAL = os.path.join(BAGS, "jackal_excerpt.bag")


def run(tmp_path, *argv, name="out"):
    """(exit status, the output folder) of replay_bag ARGV --out tmp/name."""
    out = str(tmp_path / name)
    return cli.main([*argv, "--out", out, "--no-progress"]), out


def summary(out):
    with open(os.path.join(out, "summary.json")) as handle:
        return json.load(handle)


def test_a_jackal_recording_is_replayed_with_its_topics_found_by_type(tmp_path):
    status, out = run(tmp_path, JACKAL)
    assert status == 0
    assert sorted(os.listdir(out)) == ["outputs.bag", "replay.png", "summary.json"]
    s = summary(out)
    assert s["topics"] == {"imu": "/imu/data", "odom": "/jackal_velocity_controller/odom"}
    assert s["messages"]["imu"] == {"read": 1000, "used": 1000, "dropped": {}}
    assert s["outputs"]["euler"] == 1000 and s["outputs"]["yaw_initial"] == 1
    # control2 ticks at 50 Hz over the excerpt's 19.98 s, from its first message on.
    assert s["outputs"]["state"] == s["outputs"]["cmd_vel"] == 1000
    assert s["parameters"]["control2"]["mode"] == "thesis" and s["parameters"]["euler_angles"]["deadband"] == 1e-5
    assert sum(s["phases"].values()) == pytest.approx(1000 / 50.0)
    assert s["yaw"]["min"] < s["yaw"]["initial"] < s["yaw"]["max"] and s["yaw"]["wraps"] == 0
    outputs = read_events(os.path.join(out, "outputs.bag"))
    euler = [e for e in outputs if e.kind == "euler"]
    imu_stamps = [stamp for _, _, stamp, _ in _imu_stamps(JACKAL)]
    assert [e.stamp for e in euler] == pytest.approx(imu_stamps, abs=0)   # stamped with their inputs' stamps


def _imu_stamps(path):
    with Reader(path) as reader:
        from sensor_msgs.msg import Imu
        for connection, time, raw in reader.messages():
            if connection.topic == "/imu/data":
                msg = Imu().deserialize(raw)
                yield connection.topic, time, msg.header.stamp.to_sec(), msg.header.frame_id


def test_the_window_parameters_and_mode_are_applied(tmp_path):
    status, out = run(tmp_path, JACKAL, "--mode", "line", "--param", "k_cross=2.0", "--param", "deadband=1e-4",
                      "--param", "slip_window=2.0", "--start", "5", "--duration", "4")
    assert status == 0
    s = summary(out)
    assert s["parameters"]["control2"]["mode"] == "line" and s["parameters"]["control2"]["k_cross"] == 2.0
    assert s["parameters"]["control2"]["slip_window"] == 2.0
    assert s["parameters"]["euler_angles"]["deadband"] == 1e-4
    assert 199 <= s["messages"]["imu"]["read"] <= 201 and s["duration"] == pytest.approx(4.0, abs=0.03)


def to_ros2(source, target, storage):
    """The ROS 1 bag ``source`` converted to a ROS 2 bag (CDR) with rosbags, as a user's ROS 2 robot records."""
    from rosbags.rosbag2 import StoragePlugin, Writer
    from rosbags.typesys import Stores, get_typestore

    store = get_typestore(Stores.ROS2_FOXY)
    reader = Bag1Reader(source)
    writer = Writer(target, version=8, storage_plugin=StoragePlugin.MCAP if storage == "mcap" else
                    StoragePlugin.SQLITE3)
    writer.open()
    connections = {}
    for c in reader.connections:
        msgtype = c.msgtype.replace("/", "/msg/")
        connections[c.id] = (writer.add_connection(c.topic, msgtype, typestore=store), msgtype)
    for cid, time, raw in reader.messages([c.id for c in reader.connections]):
        connection, msgtype = connections[cid]
        writer.write(connection, time, bytes(store.ros1_to_cdr(raw, msgtype)))
    writer.close()
    reader.close()


@pytest.mark.parametrize("storage", ["sqlite3", "mcap"])
def test_a_ros2_bag_replays_as_its_ros1_original(tmp_path, storage):
    ros2 = str(tmp_path / "ros2")
    to_ros2(JACKAL, ros2, storage)
    status, out2 = run(tmp_path, ros2, name="two")
    assert status == 0 and summary(out2)["ros2"] is True
    status, out1 = run(tmp_path, JACKAL, "--compare", out2, name="one")
    assert status == 0, "the ROS 2 copy's replay differs from the ROS 1 original's"
    assert summary(out1)["comparison"]["compared"]["euler"] == 1000


def test_the_hand_decoders_read_what_rosbags_deserialises(tmp_path):
    """Both layouts (ROS 1 and CDR) of Imu and Odometry, against rosbags' full deserialisation."""
    ros2 = str(tmp_path / "ros2")
    to_ros2(JACKAL, ros2, "sqlite3")
    for path in (JACKAL, ros2):
        bag = open_inputs([path])
        mine = list(bag.messages())
        bag.close()
        from pathlib import Path

        from rosbags.highlevel import AnyReader
        from rosbags.typesys import Stores, get_typestore
        with AnyReader([Path(path)], default_typestore=get_typestore(Stores.ROS2_FOXY)) as reader:
            theirs = [(c.topic, t, reader.deserialize(raw, c.msgtype)) for c, t, raw in reader.messages()]
        assert len(mine) == len(theirs) == 2000
        decoded = sorted((m.kind, m.time_ns, m.stamp_ns, m.frame, m.values) for m in mine)
        expected = []
        for topic, time, msg in theirs:
            stamp = msg.header.stamp.sec * 10 ** 9 + msg.header.stamp.nanosec
            if topic == "/imu/data":
                o = msg.orientation
                values = (o.x, o.y, o.z, o.w, msg.orientation_covariance[0])
                expected.append(("imu", time, stamp, msg.header.frame_id, values))
            else:
                p, q = msg.pose.pose.position, msg.pose.pose.orientation
                expected.append(("odom", time, stamp, msg.header.frame_id, (p.x, p.y, q.x, q.y, q.z, q.w)))
        assert decoded == sorted(expected)


def test_lz4_chunks_are_read_as_rosbags_reads_them(tmp_path):
    # rosbag record --lz4 writes them; the package's one ROS 1 reader reads them too (not rosbags behind it).
    from rosbags.rosbag1 import Writer

    source, path = Bag1Reader(os.path.join(BAGS, "jackal_excerpt.bag")), tmp_path / "lz4.bag"
    by_id = {c.id: c for c in source.connections}
    messages = [(by_id[c].topic, by_id[c].msgtype.replace("/", "/msg/"), by_id[c].msgdef, by_id[c].md5sum, t, raw)
                for c, t, raw in source.messages(list(by_id))]
    source.close()
    writer = Writer(path)
    writer.set_compression(Writer.CompressionFormat.LZ4)
    with writer:
        connections = {}
        for topic, msgtype, msgdef, md5sum, time, raw in messages:
            if topic not in connections:
                connections[topic] = writer.add_connection(topic, msgtype, msgdef=msgdef, md5sum=md5sum)
            writer.write(connections[topic], time, raw)
    mine_reader = Bag1Reader(str(path))
    topics = {c.id: c.topic for c in mine_reader.connections}
    mine = [(topics[c], t, raw) for c, t, raw in mine_reader.messages(list(topics))]
    mine_reader.close()
    assert mine == [(topic, time, raw) for topic, _, _, _, time, raw in messages] and len(mine) == 2000
    bag = open_inputs([str(path)])
    assert len(list(bag.messages())) == 2000
    bag.close()


def test_bag1_reads_what_rosbags_reads_and_writes_what_it_reads():
    for name in ("jackal_excerpt", "flat_thesis", "hostile"):
        path = os.path.join(BAGS, name + ".bag")
        with Reader(path) as reader:
            theirs = [(c.topic, t, bytes(raw)) for c, t, raw in reader.messages()]
        mine_reader = Bag1Reader(path)
        topics = {c.id: c.topic for c in mine_reader.connections}
        mine = [(topics[c], t, raw) for c, t, raw in mine_reader.messages(list(topics))]
        mine_reader.close()
        assert mine == theirs, name


def test_overlapping_chunks_come_out_in_time_order(tmp_path):
    path = str(tmp_path / "overlap.bag")
    writer = Bag1Writer(path)
    writer.CHUNK_SIZE = 200   # a chunk every few messages
    connection = writer.add_connection("/x", "std_msgs/Float64", "float64 data\n", "fdb28210bfa9d7c91146260178d9a584",
                                       False)
    times = [5, 1, 9, 3, 7, 2, 8, 4, 6, 0] * 3
    for k, t in enumerate(times):
        writer.write(connection, t * 10 ** 9 + k, bytes(8))
    writer.close()
    reader = Bag1Reader(path)
    assert len(reader.chunks) > 3
    got = [t for _, t, _ in reader.messages([connection])]
    assert got == sorted(got) and len(got) == len(times)
    with Reader(path) as theirs:
        assert got == [t for _, t, _ in theirs.messages()]


# -- bad input: a message naming it, exit 2, nothing left behind ----------------------------------------------

def bad(tmp_path, capsys, *argv):
    status, out = run(tmp_path, *argv)
    message = capsys.readouterr().err
    assert status == 2 and not os.path.exists(out), message
    assert not [n for n in os.listdir(str(tmp_path)) if ".partial" in n], "a partial output was left behind"
    return message


def test_an_unreadable_bag(tmp_path, capsys):
    garbage = tmp_path / "garbage.bag"
    garbage.write_bytes(b"not a bag at all" * 100)
    assert "garbage.bag" in bad(tmp_path, capsys, str(garbage))
    assert "no such bag" in bad(tmp_path, capsys, str(tmp_path / "missing.bag"))


def test_a_truncated_bag(tmp_path, capsys):
    truncated = tmp_path / "truncated.bag"
    with open(JACKAL, "rb") as handle:
        data = handle.read()
    truncated.write_bytes(data[:len(data) // 2])
    message = bad(tmp_path, capsys, str(truncated))
    assert "truncated.bag" in message


def test_a_corrupt_chunk(tmp_path, capsys):
    corrupt = tmp_path / "corrupt.bag"
    with open(JACKAL, "rb") as handle:
        data = bytearray(handle.read())
    for k in range(6000, 9000):
        data[k] ^= 0x5A
    corrupt.write_bytes(bytes(data))
    assert "corrupt.bag" in bad(tmp_path, capsys, str(corrupt))


def test_a_topic_without_messages(tmp_path, capsys):
    path = str(tmp_path / "empty_imu.bag")
    writer = EventWriter(path)
    writer.write(Event(1.0, "cmd_vel", (0.5, 0.0)))
    writer.write(Event(1.0, "yaw_initial", (0.0,)))
    writer.close()
    assert "no sensor_msgs/msg/Imu topic" in bad(tmp_path, capsys, path)
    # an Imu connection that holds no message
    path = str(tmp_path / "silent_imu.bag")
    bag1 = Bag1Writer(path)
    bag1.add_connection("/imu/data", "sensor_msgs/Imu", "", "6a62c6daae103f4ff57a132d6f95cec2", False)
    bag1.close()
    assert "/imu/data has no messages" in bad(tmp_path, capsys, path)


def test_ambiguous_and_wrong_topics(tmp_path, capsys):
    two = str(tmp_path / "two_imus.bag")
    reader = Bag1Reader(JACKAL)
    writer = Bag1Writer(two)
    imu = next(c for c in reader.connections if c.topic == "/imu/data")
    ids = [writer.add_connection(t, imu.msgtype, imu.msgdef, imu.md5sum, False) for t in ("/imu/data", "/imu/raw")]
    for _, time, raw in reader.messages([imu.id]):
        for i in ids:
            writer.write(i, time, raw)
    writer.close()
    message = bad(tmp_path, capsys, two)
    assert "/imu/data, /imu/raw" in message and "--imu" in message
    assert run(tmp_path, two, "--imu", "/imu/raw", name="chosen")[0] == 0
    assert "no topic /imu/nope" in bad(tmp_path, capsys, two, "--imu", "/imu/nope")
    assert "is sensor_msgs/msg/Imu, not nav_msgs/msg/Odometry" in bad(tmp_path, capsys, JACKAL, "--odom", "/imu/data")
    no_odom = str(tmp_path / "imu_only.bag")
    subprocess.run([sys.executable, os.path.join(os.path.dirname(BAGS), "..", "tools", "bag_excerpt.py"), JACKAL,
                    no_odom, "--duration", "2", "--topic", "/imu/data"], check=True, stdout=subprocess.PIPE)
    assert "line mode needs odometry" in bad(tmp_path, capsys, no_odom, "--mode", "line")


def test_bad_parameters_are_named(tmp_path, capsys):
    assert "~gain" in bad(tmp_path, capsys, JACKAL, "--param", "gain=-1")
    assert "unknown parameter ~gian" in bad(tmp_path, capsys, JACKAL, "--param", "gian=0.3")
    assert "NAME=VALUE" in bad(tmp_path, capsys, JACKAL, "--param", "gain")
    assert "~euler" in bad(tmp_path, capsys, JACKAL, "--compare", JACKAL, "--tolerance", "euler=-1")


def test_nan_and_bad_messages_are_counted_as_dropped_and_never_passed_on(tmp_path):
    status, out = run(tmp_path, os.path.join(BAGS, "hostile.bag"), "--param", "base_frame=imu_link")
    assert status == 0
    s = summary(out)
    imu = s["messages"]["imu"]
    assert imu["read"] == 1000 and imu["used"] + sum(imu["dropped"].values()) == 1000
    assert set(imu["dropped"]) == {"non_finite", "zero_norm", "norm_off", "no_orientation"}
    assert s["messages"]["cmd"]["dropped"] == {"non_finite": 20}
    assert s["imu_stamps_back"] == 1 and s["yaw"]["wraps"] > 0
    for event in read_events(os.path.join(out, "outputs.bag")):
        assert all(v == v and abs(v) != float("inf") for v in event.values), event


def test_an_imu_in_its_own_frame_is_mounted_by_the_bags_tf_static(tmp_path):
    """The golden bags' IMU is in imu_link with base_link -> imu_link on /tf_static: mounted by it, no drops. An
    excerpt of the IMU alone (tools/bag_excerpt.py) has no transform at all: its IMU is taken as mounted like
    base_link, and recorded so."""
    status, out = run(tmp_path, os.path.join(BAGS, "flat_pid.bag"), name="with_tf")
    assert status == 0 and summary(out)["messages"]["imu"]["dropped"] == {}
    assert summary(out)["imu_mount"]["assumed_like_base_frame"] == []
    stripped = str(tmp_path / "no_tf.bag")
    subprocess.run([sys.executable, os.path.join(os.path.dirname(BAGS), "..", "tools", "bag_excerpt.py"),
                    os.path.join(BAGS, "flat_pid.bag"), stripped, "--duration", "3", "--topic", "/imu/data"],
                   check=True, stdout=subprocess.PIPE)
    status, out = run(tmp_path, stripped, name="stripped")
    imu = summary(out)["messages"]["imu"]
    assert status == 0 and imu["read"] > 100 and imu["used"] == imu["read"]
    assert summary(out)["imu_mount"]["assumed_like_base_frame"] == ["imu_link"]


def test_compare_exits_1_beyond_the_tolerances_and_0_within(tmp_path, capsys):
    status, base = run(tmp_path, JACKAL, "--no-plot", name="base")
    assert status == 0
    assert run(tmp_path, JACKAL, "--no-plot", "--compare", base, name="same")[0] == 0
    status, out = run(tmp_path, JACKAL, "--no-plot", "--param", "gain=0.21", "--compare", base, name="other")
    report = capsys.readouterr().out
    assert status == 1 and "DIFFERENT" in report and summary(out)["comparison"]["same"] is False
    loose = ["--tolerance", "angular=1", "--tolerance", "linear=1", "--tolerance", "lateral_offset=100",
             "--tolerance", "distance=100", "--tolerance", "phase_mismatches=100000"]
    assert run(tmp_path, JACKAL, "--no-plot", "--param", "gain=0.21", "--compare", base, *loose, name="loose")[0] == 0
    # against a bag the nodes' outputs were recorded in: a golden bag
    golden = os.path.join(BAGS, "flat_pid.bag")
    assert run(tmp_path, golden, "--mode", "pid", "--param", "rate=50", "--compare", golden, name="g")[0] == 0


def test_an_interrupted_replay_leaves_the_previous_outputs_alone(tmp_path, monkeypatch):
    _, out = run(tmp_path, JACKAL, "--no-plot")
    before = summary(out)

    def interrupted(*args, **kwargs):
        raise KeyboardInterrupt
    monkeypatch.setattr("dynamic_drive.replay.plot.render", interrupted)
    with pytest.raises(KeyboardInterrupt):
        run(tmp_path, JACKAL, "--param", "gain=0.3")
    assert summary(out) == before
    assert sorted(os.listdir(str(tmp_path))) == ["out"]


def test_the_progress_bar_draws_on_a_terminal_only():
    import io
    stream = io.StringIO()
    bar = cli.Progress(100.0, stream, enabled=True, width=10)
    bar.update(50.0, force=True)
    bar.close()
    assert "[#####.....]  50% 50.0/100.0 s" in stream.getvalue() and stream.getvalue().endswith("100.0/100.0 s\n")
    quiet = io.StringIO()
    cli.Progress(100.0, quiet, enabled=False).update(50.0, force=True)
    assert quiet.getvalue() == ""


@pytest.mark.ros
def test_rosrun_replay_bag_and_rosbag_read_its_outputs(tmp_path):
    out = str(tmp_path / "rosrun")
    done = subprocess.run(["rosrun", "dynamic_drive", "replay_bag", JACKAL, "--out", out], stdout=subprocess.PIPE,
                          stderr=subprocess.STDOUT, text=True, timeout=120)
    assert done.returncode == 0, done.stdout
    info = subprocess.run(["rosbag", "info", os.path.join(out, "outputs.bag")], stdout=subprocess.PIPE, text=True)
    for topic in ("/euler_angles", "/yaw_initial", "/cmd_vel", "/control2/state"):
        assert topic in info.stdout
    shutil.rmtree(out)


def _golden_without(tmp_path, name, keep_tf_static):
    """flat_thesis.bag's inputs (IMU in imu_link) with no /tf_static, or with one for another frame only."""
    import dataclasses

    from dynamic_drive.replay.event_bags import write_events
    events = [e for e in read_events(os.path.join(BAGS, "flat_thesis.bag"), ["imu", "odom", "tf_static"])]
    if keep_tf_static:
        events = [dataclasses.replace(e, frame="camera_link") if e.kind == "tf_static" else e for e in events]
    else:
        events = [e for e in events if e.kind != "tf_static"]
    path = str(tmp_path / name)
    write_events(path, events)
    return path


def test_a_bag_without_transforms_takes_the_imu_as_mounted_like_the_base_and_says_so(tmp_path, capsys):
    bag = _golden_without(tmp_path, "no_tf.bag", keep_tf_static=False)
    status, out = run(tmp_path, bag, "--no-plot")
    err = capsys.readouterr().err
    assert status == 0
    assert "no transforms: the IMU's frame 'imu_link' is taken as mounted like 'base_link'" in err
    assert "--param base_frame=imu_link" in err and "/tf_static" in err
    s = summary(out)
    assert s["imu_mount"]["assumed_like_base_frame"] == ["imu_link"]
    assert s["messages"]["imu"]["used"] == s["messages"]["imu"]["read"] > 500


def test_a_bag_with_transforms_but_not_the_imus_is_refused_by_name_and_exits_3(tmp_path, capsys):
    bag = _golden_without(tmp_path, "other_tf.bag", keep_tf_static=True)
    status, out = run(tmp_path, bag, "--no-plot")
    err = capsys.readouterr().err
    assert status == cli.NO_IMU_USED == 3
    assert "no transform base_link -> imu_link" in err and "no IMU message was used (dropped:" in err
    assert "no_transform" in err
    assert summary(out)["imu_mount"]["without_transform"] == ["imu_link"]


def test_a_silence_longer_than_max_gap_is_not_ticked_through():
    # A corrupt receive time a year ahead (or a recording paused for hours): control2's timer resumes at the
    # next input instead of ticking 50 times a second through the silence.
    from dynamic_drive.replay.offline import MAX_GAP, BagReplay, ReplayConfig
    from dynamic_drive.replay.robot_inputs import InputMessage

    outputs = []
    replay = BagReplay(ReplayConfig(), outputs.append)
    year = 365 * 24 * 3600 * 10 ** 9
    for time_ns in (0, 20_000_000, 40_000_000, year, year + 20_000_000):
        replay.feed(InputMessage("imu", time_ns / 1e9, (0.0, 0.0, 0.0, 1.0, 0.0), time_ns))
    replay.finish()
    assert replay.gaps_skipped == 1 and replay.summary()["gaps_skipped"] == 1
    ticks = [e for e in outputs if e.kind == "state"]
    assert len(ticks) < 2 * (MAX_GAP * 50 + 10)


def _with_fixes(tmp_path, frame="base_link", every=5):
    """inspection_line.bag's inputs, and a second bag of NavSatFix at its odometry's positions (10 Hz)."""
    import io

    from sensor_msgs.msg import NavSatFix

    from dynamic_drive.geodesy import LocalEnu
    from dynamic_drive.replay.event_bags import write_events
    from dynamic_drive.simulation.gnss import WORLD_DATUM

    events = read_events(os.path.join(BAGS, "inspection_line.bag"), ["imu", "odom", "tf_static", "cmd_vel"])
    inputs = str(tmp_path / "inputs.bag")
    write_events(inputs, events)
    datum = LocalEnu(*WORLD_DATUM)
    fixes = str(tmp_path / "fixes.bag")
    writer = Bag1Writer(fixes)
    connection = writer.add_connection("/navsat/fix", NavSatFix._type, NavSatFix._full_text, NavSatFix._md5sum, False)
    for event in [e for e in events if e.kind == "odom"][::every]:
        msg = NavSatFix()
        msg.header.stamp.secs, msg.header.stamp.nsecs = divmod(event.time_ns, 10 ** 9)
        msg.header.frame_id = frame
        msg.status.status = 2
        msg.latitude, msg.longitude, msg.altitude = datum.to_geodetic(event.values[0], event.values[1], 0.0)
        msg.position_covariance = [1e-4, 0, 0, 0, 1e-4, 0, 0, 0, 4e-4]
        msg.position_covariance_type = 2
        buffer = io.BytesIO()
        msg.serialize(buffer)
        writer.write(connection, event.time_ns, buffer.getvalue())
    writer.close()
    return inputs, fixes


def test_line_mode_replays_on_the_bags_fixes_as_on_its_odometry(tmp_path):
    inputs, fixes = _with_fixes(tmp_path)
    status, on_odom = run(tmp_path, inputs, fixes, "--mode", "line", "--no-plot", name="odom")
    assert status == 0
    status, on_gnss = run(tmp_path, inputs, fixes, "--mode", "line", "--param", "pose_source=gnss", "--no-plot",
                          name="gnss")
    assert status == 0
    s = summary(on_gnss)
    # All used but what came before the first orientation (the lever arm needs the attitude).
    assert s["messages"]["gnss"]["read"] > 100 and s["messages"]["gnss"]["dropped"] == {"no_attitude": 1}
    assert s["parameters"]["control2"]["pose_source"] == "gnss"
    # The fixes are odometry's positions: the same line, within what 10 Hz fixes and odometry between them give.
    lateral = {name: [e.values[3] for e in read_events(os.path.join(out, "outputs.bag"), ["state"])]
               for name, out in (("odom", on_odom), ("gnss", on_gnss))}
    assert len(lateral["gnss"]) == len(lateral["odom"]) > 700   # 15 s at 50 Hz
    assert max(abs(a - b) for a, b in zip(lateral["odom"][100:], lateral["gnss"][100:])) < 0.02
    assert summary(on_odom)["messages"]["gnss"]["dropped"] == {"pose_source_is_not_gnss":
                                                                 s["messages"]["gnss"]["read"]}
    # The side slip the fixes show, in outputs.bag and summary.json; none from odometry alone.
    slips = read_events(os.path.join(on_gnss, "outputs.bag"), ["slip"])
    assert len(slips) == len(lateral["gnss"]) and {e.text for e in slips} == {"gnss"}
    assert sum(e.values[3] for e in slips) > 600 and s["slip"]["valid_ticks"] > 600
    assert s["slip"]["max_abs_lateral_velocity"] < 0.2   # the fixes follow the odometry: no sliding
    assert not read_events(os.path.join(on_odom, "outputs.bag"), ["slip"])
    assert summary(on_odom)["slip"] == {"source": "odometry", "valid_ticks": 0, "max_abs_lateral_velocity": 0.0}


def test_fixes_in_a_frame_without_transform_are_refused_by_name(tmp_path):
    inputs, fixes = _with_fixes(tmp_path, frame="gps_antenna")
    status, out = run(tmp_path, inputs, fixes, "--mode", "line", "--param", "pose_source=gnss", "--no-plot")
    assert status == 0
    dropped = summary(out)["messages"]["gnss"]["dropped"]
    assert dropped == {"no_transform": summary(out)["messages"]["gnss"]["read"]}


def test_a_bag_reader_closes_its_file_when_its_with_block_ends_even_on_an_error():
    with pytest.raises(RuntimeError), Bag1Reader(JACKAL) as reader:
        assert reader.connections
        raise RuntimeError("a caller's error")
    assert reader._file.closed   # the file the reader opened
