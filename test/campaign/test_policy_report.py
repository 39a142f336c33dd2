"""speed_policies.md (campaign.policy_report): line mode on RTK under each speed policy, and issue 28's targets."""
from dynamic_drive.campaign.policy_report import policy_markdown, policy_runs, write_policy_report
from dynamic_drive.campaign.pose_report import pose_runs
from dynamic_drive.campaign.results import RunSummary


def run(location, policy, final, finish, error="", source="gnss-rtk", seed=0):
    return RunSummary("inspection", location, "husky", "line", 1.0718, seed, seed, final_lateral_m=final,
                      max_lateral_m=abs(final) + 0.1, pose_source=source, speed_policy=policy, finish_s=finish,
                      true_slip_max=0.07, slip_max=0.06, error=error)


def test_each_policy_has_its_row_and_the_terrain_targets_are_judged(tmp_path):
    runs = [run("location3", "constant", 0.02, 40.0), run("location3", "terrain", -0.04, 50.0),
            run("location4", "constant", 0.035, 38.0), run("location4", "terrain", 0.06, 38.0),
            run("location2", "constant", 0.01, 70.0), run("location2", "terrain", 0.0, 0.0, error="timed out"),
            run("location4", "constant", 0.3, 38.0, source="odom")]
    chosen = policy_runs(runs)
    assert len(chosen) == 6   # the odometry run is not one of them
    text = policy_markdown(chosen)
    assert "| location3 | terrain | -0.040 | 0.140 | 0.070 / 0.060 | 50.0 | 1.25x |" in text
    assert "| location3 | constant | +0.020 | 0.120 | 0.070 / 0.060 | 40.0 | 1.00x |" in text
    assert ("location3: |final| 0.040 m (target 0.05: met), 1.25x the constant policy's time (target 1.30x: met)"
            in text)
    assert "location4: |final| 0.060 m (target 0.05: NOT met), 1.00x" in text
    assert "location2 terrain: timed out" in text
    assert write_policy_report(chosen, str(tmp_path), "test")
    assert (tmp_path / "speed_policies.md").exists() and (tmp_path / "speed_policies.png").exists()
    # too slow fails the time target
    slow = [run("location3", "constant", 0.02, 40.0), run("location3", "terrain", 0.01, 52.1)]
    assert "1.30x the constant policy's time (target 1.30x: NOT met)" in policy_markdown(slow)


def test_with_seeds_a_cell_is_the_mean_and_sd_of_its_successful_runs_and_judged_on_the_means(tmp_path):
    runs = [run("location3", "constant", 0.02, 40.0), run("location3", "constant", 0.04, 44.0, seed=1),
            run("location3", "terrain", -0.04, 50.0), run("location3", "terrain", 0.08, 54.0, seed=1),
            run("location3", "terrain", 0.0, 0.0, error="stopped 27.37 m along", seed=2)]
    text = policy_markdown(policy_runs(runs))
    assert "| location3 | constant | +0.030 +- 0.014 | 0.130 +- 0.014 | 0.070 +- 0.000 / 0.060 +- 0.000 | " \
           "42.0 +- 2.8 | 1.00x | 2 of 2 |" in text
    assert "| location3 | terrain | +0.020 +- 0.085 | 0.160 +- 0.028 | " in text and "| 1.24x | 2 of 3 |" in text
    assert "location3: mean |final| 0.060 m (target 0.05: NOT met), 1.24x" in text
    assert "location3 terrain seed 2: stopped 27.37 m along" in text
    assert write_policy_report(runs, str(tmp_path), "test")


def test_the_pose_report_keeps_to_the_constant_policy_and_one_policy_gets_no_policy_report(tmp_path):
    runs = [run("location4", "constant", 0.035, 38.0), run("location4", "terrain", 0.02, 45.0),
            run("location4", "constant", 0.3, 38.0, source="odom")]
    assert [r.speed_policy for r in pose_runs(runs)] == ["constant", "constant"]
    assert not write_policy_report(runs[::2], str(tmp_path), "test")
    # a campaign from before the policy was recorded ran the default
    old = run("location4", "", 0.035, 38.0)
    assert policy_runs([old, runs[1]]) == [old, runs[1]]


def test_the_docs_policy_table_is_the_committed_policy_campaigns():
    import os

    from dynamic_drive.campaign.results import load_summary

    root = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
    committed = os.path.join(root, "docs", "results", "policy_campaign")
    table = policy_markdown(policy_runs(load_summary(committed)))
    assert "| location4 | terrain |" in table   # its CSV keeps what the table needs
    with open(os.path.join(committed, "speed_policies.md")) as handle:
        assert table in handle.read()
    with open(os.path.join(committed, "README.md")) as handle:
        assert table.rstrip("\n") in handle.read(), "docs/results/policy_campaign/README.md's table is not its runs'"
