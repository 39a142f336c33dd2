#!/usr/bin/env python3
"""docs/modules.md, the module map: every module of src/dynamic_drive/ with the first sentence of its
docstring, package by package.

    python tools/module_map.py            # print the map
    python tools/module_map.py --write    # rewrite docs/modules.md

test/test_architecture.py fails while the page's map differs from this output (a module added, removed or
renamed, or its docstring's first sentence changed), so the page never describes a module that is gone.
"""
import ast
import os
import re
import sys
from typing import List, Tuple

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
SOURCE = os.path.join(ROOT, "src", "dynamic_drive")
PAGE = os.path.join(ROOT, "docs", "modules.md")
BEGIN = "<!-- module map: python tools/module_map.py --write -->"
END = "<!-- end of module map -->"
# A sentence ends at a full stop before a capital letter or the end (not inside "eqs. 4.4" or "2.0").
SENTENCE = re.compile(r"^(.+?)\.(?=\s+[A-Z]|$)", re.DOTALL)


def first_sentence(path: str) -> str:
    """The first sentence of the module's docstring, on one line ("" without a docstring)."""
    with open(path) as handle:
        docstring = ast.get_docstring(ast.parse(handle.read())) or ""
    paragraph = " ".join(docstring.split("\n\n")[0].split())
    match = SENTENCE.match(paragraph)
    return (match.group(1) + ".") if match else paragraph


def modules() -> List[Tuple[str, str]]:
    """(dotted name below dynamic_drive, first sentence) of every module: the top level first, then each
    package (its ``__init__`` first), in name order."""
    found = []
    for folder, subfolders, files in os.walk(SOURCE):
        subfolders[:] = sorted(d for d in subfolders if not d.startswith(("_", ".")))
        package = os.path.relpath(folder, SOURCE).replace(os.sep, ".")
        for name in sorted(f for f in files if f.endswith(".py")):
            stem = name[:-3]
            if stem == "__init__":
                dotted = package if package != "." else "dynamic_drive"
            else:
                dotted = stem if package == "." else package + "." + stem
            found.append((dotted, first_sentence(os.path.join(folder, name))))
    return found


def table() -> str:
    """The module map as a markdown table."""
    rows = ["| module | what it holds |", "|---|---|"]
    for dotted, sentence in modules():
        rows.append("| `{}` | {} |".format(dotted, sentence.replace("|", "\\|")))
    return "\n".join(rows) + "\n"


def page_map(text: str) -> str:
    """The map as it stands in the page's text (between BEGIN and END)."""
    start, end = text.index(BEGIN) + len(BEGIN), text.index(END)
    return text[start:end].strip("\n") + "\n"


def main() -> int:
    if sys.argv[1:] == ["--write"]:
        sys.path.insert(0, os.path.join(ROOT, "src"))
        from dynamic_drive.files import atomic_write

        with open(PAGE) as handle:
            text = handle.read()
        start, end = text.index(BEGIN) + len(BEGIN), text.index(END)
        with atomic_write(PAGE) as handle:
            handle.write(text[:start] + "\n" + table() + text[end:])
        return 0
    sys.stdout.write(table())
    return 0


if __name__ == "__main__":
    sys.exit(main())
