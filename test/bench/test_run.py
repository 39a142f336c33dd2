"""The benchmark harness (bench/run.py): docs/benchmarks.md is what bench/results.json says."""
import json
import os
import sys

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
sys.path.insert(0, os.path.join(ROOT, "bench"))

import run  # noqa: E402  (bench/run.py)


def test_benchmarks_document_is_generated_from_the_results():
    with open(run.RESULTS) as handle:
        results = json.load(handle)
    with open(run.DOCUMENT) as handle:
        assert handle.read() == run.document(results), "stale: python bench/run.py --render"


def test_every_measured_key_is_explained_and_every_explained_key_measured():
    with open(run.RESULTS) as handle:
        measured = set(json.load(handle)) - {"machine"}
    assert measured == set(run.KEYS)
