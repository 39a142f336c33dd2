"""Files that appear complete or not at all: written to a temporary file beside the target, renamed over it
when done, removed on error (a reader never sees half a file; an older one survives a failed write)."""
import contextlib
import os
import tempfile
from typing import Iterator, TextIO


def _umask() -> int:
    mask = os.umask(0o022)
    os.umask(mask)
    return mask


# mkstemp makes its files 0600; the target gets what an ordinary open() would have given it.
_FILE_MODE = 0o666 & ~_umask()


@contextlib.contextmanager
def atomic_path(path: str) -> Iterator[str]:
    """A temporary path beside ``path``, ending like it (so that writers that go by the extension, savefig or
    numpy's savez, write the same format), to be written in the ``with`` block: renamed to ``path`` when the
    block ends, removed if it raises."""
    descriptor, temporary = tempfile.mkstemp(dir=os.path.dirname(os.path.abspath(path)), prefix=".tmp-",
                                             suffix=os.path.basename(path))
    os.close(descriptor)
    try:
        yield temporary
        os.chmod(temporary, _FILE_MODE)
        os.replace(temporary, path)
    except BaseException:
        if os.path.exists(temporary):
            os.unlink(temporary)
        raise


@contextlib.contextmanager
def atomic_write(path: str) -> Iterator[TextIO]:
    """``path`` opened for writing text through :func:`atomic_path` (newlines as written)."""
    with atomic_path(path) as temporary, open(temporary, "w", newline="") as handle:
        yield handle
