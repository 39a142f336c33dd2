"""The campaign's tables (campaign.report)."""
import json
import os

from dynamic_drive.campaign.report import deviation_markdown, tables_markdown
from dynamic_drive.campaign.results import RunSummary, load_summary, summarise


def test_failed_runs_are_reported_not_hidden():
    failed = RunSummary("inspection", "location3", "husky", "line", -1.0718, 0, 0, error="timed out")
    assert "timed out" in tables_markdown([failed])
    assert summarise(RunSummary("e", "l", "husky", "pid", 1.0, 0, 0), [], (0, 0, 0)).error


def test_sweeps_get_their_own_table_and_stay_out_of_the_location_tables():
    start = (0.0, 0.0, 0.0)
    regular = summarise(RunSummary("empty", "location1", "husky", "thesis", 0.25, 0, 0),
                        [(0.0, 0.0, 0.0, 0.0), (200.0, 50.0, 0.02, 0.0)], start)
    sweep = summarise(RunSummary("empty", "location1", "husky", "thesis", 0.25, 0, 0, sweep="gain", sweep_value=0.7),
                      [(0.0, 0.0, 0.0, 0.0), (200.0, 50.0, 3.0, 0.0)], start)
    table = tables_markdown([regular, sweep])
    location_part, sweep_part = table.split("### Sweep")
    assert "| final lateral m | 0.020 |" in location_part and "3.000" not in location_part
    assert "Fig 5.4" in sweep_part and "| 0.7 | 3.000 |" in sweep_part


def test_deviation_table_gives_mean_range_and_count_of_repeats():
    start = (0.0, 0.0, 0.0)

    def run(mode, repeat, lateral, robot="husky"):
        return summarise(RunSummary("empty", "location1", robot, mode, 0.25, repeat, repeat),
                         [(0.0, 0.0, 0.0, 0.0), (200.0, 50.0, lateral, 0.0)], start)

    runs = [run("thesis", 0, 0.01, "turtlebot3"), run("thesis", 1, 0.03, "turtlebot3"),
            run("teleop", 0, 4.0, "turtlebot3"), run("line", 0, -0.002, "husky")]
    table = deviation_markdown(runs + [RunSummary("empty", "location1", "turtlebot3", "pid", 0.25, 0, 0, error="x")])
    lines = table.splitlines()
    assert lines[0] == "| robot | location | speed m/s | thesis | pid | line | listing | teleop |"
    assert lines[2] == "| turtlebot3 | location1 | 0.25 | +0.020 (+0.010..+0.030, n=2) | - | - | - | +4.000 |"
    assert lines[3] == "| husky | location1 | 0.25 | - | - | -0.002 | - | - |"   # after the thesis's robot
    assert len(lines) == 4   # the failed pid run is not a row of its own
    assert table in tables_markdown(runs)


def test_the_docs_deviation_table_is_the_one_of_the_committed_campaign():
    docs = os.path.join(os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__)))), "docs")
    table = deviation_markdown(load_summary(os.path.join(docs, "results", "campaign")))
    with open(os.path.join(docs, "results", "campaign", "README.md")) as handle:
        assert table in handle.read(), "docs/results/campaign/README.md's table is not its summary.csv's"


def test_the_docs_validation_tables_are_the_ones_of_the_committed_thesis_campaign():
    from dynamic_drive.campaign.validation import validation_markdown

    docs = os.path.join(os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__)))), "docs")
    tables = validation_markdown(load_summary(os.path.join(docs, "results", "thesis_campaign")))
    with open(os.path.join(docs, "results", "thesis_campaign", "README.md")) as handle:
        assert tables in handle.read(), "docs/results/thesis_campaign/README.md's tables are not its summary.csv's"


def test_the_docs_engine_comparison_is_the_one_of_the_committed_engine_campaigns():
    from dynamic_drive.campaign.validation import _agreement_markdown, agreements, validation_rows

    docs = os.path.join(os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__)))), "docs")
    with open(os.path.join(docs, "results", "engine_campaign", "README.md")) as handle:
        text = handle.read()
    # Bullet's slope cells are the thesis campaign's own (the default engine); ODE's a run of those cells of its own
    for engine, folder in (("bullet", os.path.join(docs, "results", "thesis_campaign")),
                           ("ode", os.path.join(docs, "results", "engine_campaign", "ode"))):
        with open(os.path.join(folder, "campaign.json")) as handle:
            assert json.load(handle)["physics_engine"] == engine
        runs = load_summary(folder)
        table = "\n".join(_agreement_markdown(agreements(validation_rows(runs))))
        assert table in text, "docs/results/engine_campaign/README.md's {} table is not {}'s".format(engine, folder)


def test_the_docs_monte_carlo_intervals_are_the_committed_runs():
    from dynamic_drive.campaign.validation import _intervals_markdown

    docs = os.path.join(os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__)))), "docs")
    for engine, name in (("ode", "montecarlo_teleop"), ("bullet", "montecarlo_teleop_bullet")):
        folder = os.path.join(docs, "results", name)
        with open(os.path.join(folder, "campaign.json")) as handle:
            assert json.load(handle)["physics_engine"] == engine
        with open(os.path.join(folder, "README.md")) as handle:
            text = handle.read()
        table = "\n".join(_intervals_markdown(load_summary(folder))).strip()
        assert table and table in text, "docs/results/{}/README.md's intervals are not its runs'".format(name)


def test_the_readme_agreement_counts_are_the_committed_campaigns():
    """README's one-line verdict against the thesis: the criterion's counts per column and engine, and the
    Monte Carlo's cells inside our interval, as docs/validation.md's committed campaigns give them."""
    import re

    from dynamic_drive.campaign.validation import CODE, TELEOP_COLUMN, _intervals_markdown, agreements, validation_rows

    root = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
    results = os.path.join(root, "docs", "results")

    def counts(folder, column):
        runs = load_summary(os.path.join(results, folder))
        rows = [a for a in agreements(validation_rows(runs)) if a.column == column]
        return sum(a.agrees for a in rows), len(rows)

    def inside(folder):
        line = next(t for t in _intervals_markdown(load_summary(os.path.join(results, folder))) if "inside at" in t)
        return tuple(int(n) for n in re.search(r"inside at (\d+) of (\d+)", line).groups())

    with open(os.path.join(root, "README.md")) as handle:
        readme = " ".join(handle.read().split())
    said = re.search(r"the listing Code agrees at (\d+) of (\d+) (?:judged )?slope locations on Bullet, (\d+) of "
                     r"(\d+) (?:judged )?on ODE; Teleop at (\d+) of (\d+) on Bullet, (\d+) of (\d+) on ODE; over 20 "
                     r"seeds the thesis's Teleop lateral is inside our 95 % interval at (\d+) of (\d+) cells on "
                     r"Bullet, (\d+) of (\d+) on ODE", readme)
    assert said, "README's verdict against the thesis is not in the form this test reads"
    numbers = tuple(int(n) for n in said.groups())
    ode = os.path.join("engine_campaign", "ode")
    assert numbers == (counts("thesis_campaign", CODE) + counts(ode, CODE) + counts("thesis_campaign", TELEOP_COLUMN)
                       + counts(ode, TELEOP_COLUMN) + inside("montecarlo_teleop_bullet") + inside("montecarlo_teleop"))
