"""Atomic file replacement: a writer never leaves a half-written file under the final name.

Every writer of the project (radargrams, layer exports, sessions, rover logs, hypothesis banks,
plots) goes through :func:`atomic_target`, :func:`atomic_targets` or :func:`atomic_write`.

A temporary file is named ``.NAME.RANDOM.HOST-PID.tmp.SUFFIX``: the host and process that own
it. It is removed on every error path of the writer (and on Ctrl-C, and on SIGTERM in the
command-line programs, which turn it into an exception). A process killed outright cannot remove
its temporaries; the next write into the same folder removes those whose owner process no
longer runs on this host (:func:`remove_stale_temporaries`), and those of earlier versions
(``.NAME.RANDOM.tmp.SUFFIX``, no owner in the name) once unmodified for
:data:`LEGACY_STALE_S`. A failure to write, flush or
rename raises :class:`~alps_app.errors.ALPSWriteError` naming the destination; the old file is
left as it was.
"""

from __future__ import annotations

import contextlib
import hashlib
import os
import re
import socket
import stat
import sys
import tempfile
import time
from collections.abc import Callable, Iterator
from pathlib import Path

from alps_app.errors import ALPSWriteError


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


def _host_tag() -> str:
    """Short tag of this host, so that temporaries on a shared folder are told apart."""
    return hashlib.sha256(socket.gethostname().encode("utf-8", "replace")).hexdigest()[:8]


_OWNER = re.compile(r"^\..+\.(?P<host>[0-9a-f]{8})-(?P<pid>[0-9]+)\.tmp(\.[^.]*)?$")
"""Name of a temporary file of :func:`atomic_target`: host tag and process id of its owner."""


_LEGACY = re.compile(r"^\.(?P<final>.+)\.[a-z0-9_]{8}\.tmp(?P<suffix>\.[^.]*)?$")
"""Name of a temporary of an earlier version (``tempfile.mkstemp``'s 8 random characters, then
``.tmp`` and the destination's suffix), which does not record its owner."""

LEGACY_STALE_S = 900.0
"""Age (s since last modified) after which a temporary of an earlier version is stale: a writer
writes its temporary in one go and renames it at once, so none is still at work after 15 min."""


def _legacy_stale(name: str, modified_at: float, now: float) -> bool:
    match = _LEGACY.match(name)
    if match is None or now - modified_at < LEGACY_STALE_S:
        return False
    return (match["suffix"] or "") == Path(match["final"]).suffix


def _process_running(pid: int) -> bool:
    """True when a process ``pid`` runs on this host (or when that cannot be told)."""
    if sys.platform == "win32" or pid <= 0:
        return True  # os.kill(pid, 0) would terminate the process on Windows
    try:
        os.kill(pid, 0)
    except ProcessLookupError:
        return False
    except (PermissionError, OSError):
        return True
    return True


def remove_stale_temporaries(folder: str | os.PathLike[str]) -> list[Path]:
    """Remove the temporaries in ``folder`` left by writers of this host that were killed.

    Only files named by :func:`atomic_target` whose owner process no longer runs on this host
    are removed, and temporaries of earlier versions (named without their owner) unmodified
    for :data:`LEGACY_STALE_S`; files of running writers, of other hosts and every other file
    are kept. Returns the removed paths.
    """
    host = _host_tag()
    removed: list[Path] = []
    now = time.time()
    try:
        entries = list(os.scandir(folder))
    except OSError:
        return removed
    for entry in entries:
        match = _OWNER.match(entry.name)
        if match is None:
            try:
                legacy = _legacy_stale(entry.name, entry.stat(follow_symlinks=False).st_mtime, now)
            except OSError:
                continue
            if not legacy:
                continue
        elif match["host"] != host or _process_running(int(match["pid"])):
            continue
        with contextlib.suppress(OSError):
            if entry.is_file(follow_symlinks=False):
                os.unlink(entry.path)
                removed.append(Path(entry.path))
    return removed


def _new_temporary(final: Path) -> Path:
    folder = final.parent if str(final.parent) else Path(".")
    try:
        folder.mkdir(parents=True, exist_ok=True)
        remove_stale_temporaries(folder)
        fd, name = tempfile.mkstemp(
            dir=folder,
            prefix=f".{final.name}.",
            suffix=f".{_host_tag()}-{os.getpid()}.tmp{final.suffix}",
        )
    except OSError as exc:
        raise ALPSWriteError(final, f"cannot create a file in {folder} ({exc})") from exc
    os.close(fd)
    return Path(name)


def _commit(tmp: Path, final: Path) -> None:
    try:
        with open(tmp, "rb+") as fh:
            os.fsync(fh.fileno())
        os.chmod(tmp, _permissions(final))
        os.replace(tmp, final)
    except OSError as exc:
        raise ALPSWriteError(final, f"could not be written ({exc})") from exc


@contextlib.contextmanager
def atomic_targets(
    path: str | os.PathLike[str], *sidecars: str | os.PathLike[str]
) -> Iterator[tuple[Path, ...]]:
    """Yield temporary paths for a file and its sidecars, moved onto them when the block succeeds.

    The temporaries live in the destination folders (so :func:`os.replace` is an atomic rename
    on the same file system) and keep the destination's suffix (some writers choose the format
    from it). Each result gets the permissions of the file it replaces, or those of a newly
    created file (the temporary itself is private), and is flushed to disk (fsync) before the
    rename. A sidecar temporary left empty by the block means "no such sidecar": the old
    sidecar is removed. The old sidecars are removed before the main file is replaced, so a
    crash in between can leave a file without its sidecar but never with the sidecar of its
    previous content.

    If the block raises (or is interrupted), every temporary is removed and the destinations are
    left untouched; an :class:`OSError` of the block (a full disk, a file-size limit) is raised
    as :class:`~alps_app.errors.ALPSWriteError`.

    Raises
    ------
    ALPSWriteError
        A temporary cannot be created, or a result cannot be flushed or renamed.
    """
    main, *others = finals = [Path(p) for p in (path, *sidecars)]
    temps: list[Path] = []
    try:
        for final in finals:
            temps.append(_new_temporary(final))
        try:
            yield tuple(temps)
        except ALPSWriteError:
            raise
        except OSError as exc:  # a full disk, a file-size limit
            raise ALPSWriteError(main, f"could not be written ({exc})") from exc
        for final in others:
            try:
                final.unlink(missing_ok=True)
            except OSError as exc:
                raise ALPSWriteError(final, f"cannot remove the old file ({exc})") from exc
        _commit(temps[0], main)
        for tmp, final in zip(temps[1:], others):
            if tmp.stat().st_size:
                _commit(tmp, final)
    finally:
        for tmp in temps:
            with contextlib.suppress(OSError):
                tmp.unlink(missing_ok=True)


@contextlib.contextmanager
def atomic_target(path: str | os.PathLike[str]) -> Iterator[Path]:
    """Yield a temporary path next to ``path``; move it onto ``path`` when the block succeeds.

    See :func:`atomic_targets` (this is the case without sidecars). If the block raises, the
    temporary file is removed and ``path`` is left untouched.
    """
    with atomic_targets(path) as (tmp,):
        yield tmp


def atomic_write(path: str | os.PathLike[str], write: Callable[[Path], object]) -> Path:
    """Call ``write(tmp)`` on a temporary file beside ``path`` (its result is not used), then
    rename it onto ``path``.

    Returns the final path. If ``write`` raises, ``path`` keeps its old content.
    """
    final = Path(path)
    with atomic_target(final) as tmp:
        write(tmp)
    return final


def atomic_write_bytes(path: str | os.PathLike[str], data: bytes | memoryview) -> Path:
    """Write ``data`` to ``path`` atomically (see :func:`atomic_target`)."""
    final = Path(path)
    with atomic_target(final) as tmp, open(tmp, "wb") as fh:
        fh.write(data)
    return final
