"""Atomic file replacement: a writer never leaves a half-written file under the final name.

Every writer of the project (radargrams, layer exports, sessions, rover logs, hypothesis banks,
plots) goes through :func:`atomic_target` or :func:`atomic_write`.
"""

from __future__ import annotations

import contextlib
import os
import stat
import tempfile
from collections.abc import Callable, Iterator
from pathlib import Path


def _umask_by_setting() -> int:
    umask = os.umask(0)
    os.umask(umask)
    return umask


_UMASK_AT_IMPORT = _umask_by_setting()
"""The process umask when this module was imported (used where the OS cannot report it)."""


def _process_umask() -> int:
    """The file-creation mask of the process, read without changing it.

    ``os.umask`` can only be read by setting it, and the umask is shared by all threads: a
    writer on a worker thread that set it to 0, even briefly, would let files and folders
    created meanwhile by other threads be world-writable. The mask is read from
    ``/proc/self/status`` where it exists (Linux), else the mask at import time is used.
    """
    try:
        with open("/proc/self/status", encoding="ascii") as status:
            for line in status:
                if line.startswith("Umask:"):
                    return int(line.split()[1], 8)
    except (OSError, ValueError, IndexError):
        pass
    return _UMASK_AT_IMPORT


def _permissions(final: Path) -> int:
    """Mode of the file being replaced, else the default for new files (0o666 minus umask)."""
    if final.exists():
        return stat.S_IMODE(final.stat().st_mode)
    return 0o666 & ~_process_umask()


@contextlib.contextmanager
def atomic_target(path: str | os.PathLike[str]) -> Iterator[Path]:
    """Yield a temporary path next to ``path``; move it onto ``path`` when the block succeeds.

    The temporary file lives in the destination folder (so :func:`os.replace` is an atomic
    rename on the same file system) and keeps the destination's suffix (some writers choose
    the format from it). The result gets the permissions of the file it replaces, or those of
    a newly created file (the temporary file itself is private), and is flushed to disk
    (fsync) before the rename. If the block raises, the temporary file is removed and ``path``
    is left untouched.
    """
    final = Path(path)
    final.parent.mkdir(parents=True, exist_ok=True)
    fd, tmp_name = tempfile.mkstemp(
        dir=final.parent if str(final.parent) else ".",
        prefix=f".{final.name}.",
        suffix=f".tmp{final.suffix}",
    )
    os.close(fd)
    tmp = Path(tmp_name)
    try:
        yield tmp
        with open(tmp, "rb+") as fh:
            os.fsync(fh.fileno())
        os.chmod(tmp, _permissions(final))
        os.replace(tmp, final)
    finally:
        if tmp.exists():
            tmp.unlink()


def atomic_write(path: str | os.PathLike[str], write: Callable[[Path], None]) -> Path:
    """Call ``write(tmp)`` on a temporary file beside ``path``, then rename it onto ``path``.

    Returns the final path. If ``write`` raises, ``path`` keeps its old content.
    """
    final = Path(path)
    with atomic_target(final) as tmp:
        write(tmp)
    return final
