"""What a campaign runs (campaign.grid)."""


from dynamic_drive.campaign.grid import grid


def test_full_campaign_is_the_thesis_grid_and_the_sweeps_are_separate():
    full = grid("full", "husky", 0)
    sweeps = grid("sweeps", "husky", 0)
    assert len(full) == 74 and not any(run.sweep for run in full)
    assert len(sweeps) == 16 and all(run.sweep for run in sweeps)
    assert len(grid("all", "husky", 0)) == len(full) + len(sweeps)
    # Table 6's grid: 3 speeds x 3 repeats x (Code, Teleop) on the empty world
    empty = [r for r in full if r.location == "location1" and r.driver in ("thesis", "teleop")]
    assert sorted({r.speed for r in empty}) == [0.11, 0.15, 0.25] and len(empty) == 18
