"""files: a file appears complete or not at all."""
import os
import stat

import pytest

from dynamic_drive.files import atomic_path, atomic_write


def test_a_failed_write_keeps_the_old_file_and_leaves_nothing_behind(tmp_path):
    target = tmp_path / "summary.json"
    target.write_text("old")
    with pytest.raises(RuntimeError), atomic_write(str(target)) as handle:
        handle.write("half")
        raise RuntimeError("interrupted")
    assert target.read_text() == "old"
    assert os.listdir(str(tmp_path)) == ["summary.json"]


def test_a_finished_write_replaces_it_readable_as_an_ordinary_file_would_be(tmp_path):
    target = tmp_path / "tables.md"
    with atomic_write(str(target)) as handle:
        handle.write("new\n")
        assert not target.exists()   # nothing there until the write is complete
    assert target.read_text() == "new\n"
    mask = os.umask(0)
    os.umask(mask)
    assert stat.S_IMODE(target.stat().st_mode) == 0o666 & ~mask   # not mkstemp's 0600


def test_the_temporary_path_ends_like_the_target(tmp_path):
    # savefig and numpy's savez choose the format by the extension.
    with atomic_path(str(tmp_path / "validation.png")) as temporary:
        assert temporary.endswith(".png") and os.path.dirname(temporary) == str(tmp_path)
        open(temporary, "w").close()
    assert os.listdir(str(tmp_path)) == ["validation.png"]
