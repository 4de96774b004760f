"""Small helpers shared by every layer (this module imports nothing from :mod:`hybrid_rrt`).

They sit at the bottom of the layer order with :mod:`hybrid_rrt.checks`, so a map, a model and
a gateware unit can all size things the same way without importing each other, and the two
caches (Verilator builds, Yosys results) lock their entries the same way.
"""

import contextlib
import fcntl
import os
import tempfile

__all__ = ["bits_for", "pow2_ceil", "file_lock", "write_atomic"]


def pow2_ceil(n: int) -> int:
    """The smallest power of two that is at least ``n`` (1 for ``n <= 1``)."""
    return 1 << max(0, int(n - 1).bit_length())


def bits_for(n: int) -> int:
    """Unsigned bits needed for values 0 .. n - 1 (at least 1)."""
    return max(1, (int(n) - 1).bit_length())


@contextlib.contextmanager
def file_lock(path):
    """Hold an exclusive ``flock`` on ``path`` (created if missing) while the block runs: how
    parallel processes take turns at one cache entry (the second waits, then finds it made)."""
    with open(os.fspath(path), "w") as f:
        fcntl.flock(f, fcntl.LOCK_EX)
        yield


def write_atomic(path, text: str | bytes) -> None:
    """Write ``text`` (or bytes) to ``path`` through a temporary file beside it and a rename, so
    that a parallel reader of a shared cache sees the whole file or none."""
    path = os.fspath(path)
    fd, tmp = tempfile.mkstemp(dir=os.path.dirname(path) or ".", prefix=os.path.basename(path))
    try:
        with os.fdopen(fd, "wb" if isinstance(text, bytes) else "w") as f:
            f.write(text)
        os.replace(tmp, path)
    except BaseException:
        with contextlib.suppress(OSError):
            os.unlink(tmp)
        raise
