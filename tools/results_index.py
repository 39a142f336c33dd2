#!/usr/bin/env python3
"""docs/results/README.md: every committed campaign folder with its provenance, from its campaign.json.

    source env.sh && python tools/results_index.py --write   # renew the index (test/test_docs.py checks it)
"""
import json
import os
import sys

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
RESULTS = os.path.join(ROOT, "docs", "results")
INDEX = os.path.join(RESULTS, "README.md")
INTRO = """# Results

What the campaigns and measurements produced, each folder with its own `campaign.json` (the provenance: the
campaign's kind, robot, physics engine and its settings, rates, seeds, commit, date; `command` and `host` where
the campaign recorded them) beside its `summary.csv`, `summary.json`, tables and plots, and a `README.md` that
shows the results. The reference pages in `docs/` say what the code does; these say what it measured. This
index is written by `python tools/results_index.py --write`. Where `command` and `host` are "not recorded", the
campaign ran before `experiments` wrote them: on the 2-core Debian 12 development host, from a clean clone at
the commit shown, with the command its README gives.

| folder | campaign | robot | engine | runs (failed) | commit | date | command, host |
|---|---|---|---|---|---|---|---|
"""
OUTRO = """
Measurements without a campaign (each with the command that repeats it in its section):
[contacts](contacts/README.md) (the ride on flat ground, rest and turns on slopes, convergence and start
sensitivity, the cross slope by speed); [coverage](coverage/README.md) (one coverage mission in the simulator).
"""


def rows():
    """One table row per folder holding a campaign.json, in path order."""
    found = []
    for folder, _, names in sorted(os.walk(RESULTS)):
        if "campaign.json" not in names:
            continue
        with open(os.path.join(folder, "campaign.json")) as handle:
            meta = json.load(handle)
        relative = os.path.relpath(folder, RESULTS)
        page = next((n for n in ("README.md", "tables.md", "speed_policies.md", "validation.md") if n in names),
                    "campaign.json")   # the page that shows the folder's results
        provenance = "; ".join(meta[key] for key in ("command", "host") if meta.get(key)) or "not recorded"
        robot = meta.get("robot") or "the grid's"
        found.append("| [{0}]({0}/{1}) | {2} | {3} | {4} | {5} ({6}) | {7} | {8} | {9} |".format(
            relative, page, meta.get("kind", ""), robot, meta.get("physics_engine", "bullet"), meta.get("runs", ""),
            meta.get("failed", ""), (meta.get("commit") or "unknown")[:12], meta.get("date", ""), provenance))
    return found


def index() -> str:
    return INTRO + "\n".join(rows()) + "\n" + OUTRO


def main() -> int:
    if "--write" in sys.argv[1:]:
        with open(INDEX, "w") as handle:
            handle.write(index())
        return 0
    sys.stdout.write(index())
    return 0


if __name__ == "__main__":
    sys.exit(main())
