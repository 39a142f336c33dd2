"""The user's guide and the reference pages: every relative link and image resolves to a file of the package,
and each page stays a reference page's size."""
import os
import re

import pytest

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
LINK = re.compile(r"\]\(([^)\s#]+)(?:#[^)]*)?\)")
README_LIMIT = 15000   # bytes: README.md is the user's guide, not a reference


def _pages():
    pages = [os.path.join(ROOT, "README.md"), os.path.join(ROOT, "CHANGELOG.md")]
    for folder, _, names in os.walk(os.path.join(ROOT, "docs")):
        pages += [os.path.join(folder, name) for name in names if name.endswith(".md")]
    return sorted(pages)


def broken_links(path):
    """The relative links of a markdown page that name no file or folder."""
    with open(path) as handle:
        text = handle.read()
    text = re.sub(r"```.*?```", "", text, flags=re.S)   # code blocks are not links
    broken = []
    for target in LINK.findall(text):
        if re.match(r"[a-z]+:", target):
            continue   # http:, https:, mailto:
        if not os.path.exists(os.path.normpath(os.path.join(os.path.dirname(path), target))):
            broken.append(target)
    return broken


@pytest.mark.parametrize("page", _pages(), ids=lambda p: os.path.relpath(p, ROOT))
def test_every_relative_link_resolves(page):
    assert not broken_links(page), "{}: {}".format(os.path.relpath(page, ROOT), broken_links(page))


def test_a_broken_link_is_found(tmp_path):
    page = tmp_path / "page.md"
    (tmp_path / "there.md").write_text("x")
    page.write_text("[a](there.md) [b](missing.md#part) [c](https://example.org)\n```\n[d](inside_code.md)\n```\n")
    assert broken_links(str(page)) == ["missing.md"]


def test_the_readme_is_a_guide_not_a_reference():
    assert os.path.getsize(os.path.join(ROOT, "README.md")) <= README_LIMIT


def test_the_results_index_is_every_committed_campaign_with_its_provenance():
    import sys

    sys.path.insert(0, os.path.join(ROOT, "tools"))
    import results_index

    with open(results_index.INDEX) as handle:
        assert handle.read() == results_index.index(), "docs/results/README.md is stale: tools/results_index.py --write"
    assert len(results_index.rows()) >= 11


def anchors(path):
    """GitHub's anchors of a markdown page's headings: lower case, punctuation but - and _ dropped, spaces -."""
    with open(path) as handle:
        text = re.sub(r"```.*?```", "", handle.read(), flags=re.S)
    found = set()
    for heading in re.findall(r"^#+ (.*)$", text, flags=re.M):
        found.add(re.sub(r"[^\w\- ]", "", heading.lower()).replace(" ", "-"))
    return found


def broken_anchors(path):
    """The links of a page into another page's (or its own) headings that name no heading there."""
    with open(path) as handle:
        text = re.sub(r"```.*?```", "", handle.read(), flags=re.S)
    broken = []
    for target, anchor in re.findall(r"\]\(([^)\s#]*)#([^)\s]+)\)", text):
        if re.match(r"[a-z]+:", target):
            continue
        page = os.path.normpath(os.path.join(os.path.dirname(path), target)) if target else path
        if page.endswith(".md") and os.path.exists(page) and anchor not in anchors(page):
            broken.append(target + "#" + anchor)
    return broken


@pytest.mark.parametrize("page", _pages(), ids=lambda p: os.path.relpath(p, ROOT))
def test_every_link_into_a_heading_finds_it(page):
    assert not broken_anchors(page), "{}: {}".format(os.path.relpath(page, ROOT), broken_anchors(page))


def test_a_link_to_a_heading_that_is_gone_is_found(tmp_path):
    (tmp_path / "there.md").write_text("# Slower on hard ground: `~speed_policy terrain`\n")
    page = tmp_path / "page.md"
    page.write_text("[a](there.md#slower-on-hard-ground-speed_policy-terrain) [b](there.md#results)\n")
    assert broken_anchors(str(page)) == ["there.md#results"]
