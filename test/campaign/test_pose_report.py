"""pose_sources.md (campaign.pose_report): line mode by pose source, and the RTK target's verdict."""
from dynamic_drive.campaign.pose_report import pose_markdown, pose_runs, write_pose_report
from dynamic_drive.campaign.results import RunSummary


def run(location, source, final, error=""):
    return RunSummary("inspection", location, "husky", "line", 1.0718, 0, 0, final_lateral_m=final,
                      max_lateral_m=abs(final) + 0.1, rms_lateral_m=abs(final) / 2, pose_source=source, error=error)


def test_each_pose_source_has_its_row_and_the_rtk_target_is_judged(tmp_path):
    runs = [run("location3", "gnss-rtk", 0.04), run("location4", "gnss-rtk", -0.12), run("location4", "odom", 0.3),
            run("location3", "odom", 0.2, error="stopped 41.94 m along of its 43.02 m (the run's sim-time cap)"),
            run("location4", "gnss-sps", 0.0, error="roslaunch failed")]
    text = pose_markdown(runs)
    assert "| location4 | EKF odometry (odometry/filtered) | line | 1.0718 | +0.300 |" in text
    assert "location3: |final| 0.040 m, target 0.10 m (stretch 0.05): met, stretch met" in text
    assert "location4: |final| 0.120 m, target 0.10 m (stretch 0.05): NOT met" in text
    assert "location4 gnss-sps: roslaunch failed" in text
    # a run the cap ended short of its distance failed: listed, not tabled
    assert "location3 odom: stopped 41.94 m along" in text and "+0.200" not in text
    assert write_pose_report(runs, str(tmp_path), "test")
    assert (tmp_path / "pose_sources.md").exists() and (tmp_path / "pose_sources.png").exists()


def test_a_campaign_of_one_pose_source_gets_no_pose_report(tmp_path):
    teleop = RunSummary("empty", "location1", "turtlebot3", "teleop", 0.25, 0, 0, pose_source="")
    assert pose_runs([run("location1", "odom", 0.0), teleop]) == []
    assert not write_pose_report([run("location1", "odom", 0.0)], str(tmp_path), "test")


def test_the_docs_pose_table_is_the_committed_pose_campaigns():
    import os

    from dynamic_drive.campaign.results import load_summary

    root = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
    committed = os.path.join(root, "docs", "results", "pose_campaign")
    table = pose_markdown(pose_runs(load_summary(committed)))
    with open(os.path.join(committed, "pose_sources.md")) as handle:
        assert table in handle.read()
    with open(os.path.join(committed, "README.md")) as handle:
        assert table in handle.read(), "docs/results/pose_campaign/README.md's table is not its runs'"
