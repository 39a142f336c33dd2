"""Running a campaign's runs (campaign.runner)."""


from dynamic_drive.campaign.runner import Runner


def test_a_run_whose_robot_left_the_map_is_marked_failed():
    import io
    import threading

    class FakeLaunch:
        stdout = io.BytesIO(b"[INFO] pybullet_sim: husky on inspection\n"
                            b"[ERROR] [1.2]: pybullet_sim: the robot left the inspection map at (26.1, -27.0), "
                            b"t = 49.3 s; stopping (a heightfield world ends at its edge)\n"
                            b"[INFO] [1.3]: pybullet_sim: simulated 49.30 s in 3.00 s wall\n")

    log, ended, errors = io.StringIO(), threading.Event(), []
    Runner._copy_log(FakeLaunch(), log, ended, errors)
    assert ended.is_set() and "simulated 49.30" in log.getvalue()
    assert errors == ["the robot left the inspection map at (26.1, -27.0), t = 49.3 s; stopping (a heightfield "
                      "world ends at its edge)"]
