"""HDF5 files that carry a checksum of their own bytes, so that damage is detected, not parsed.

The HDF5 library trusts the files it opens: a flipped byte in a global heap or an attribute
block can make it loop forever or crash the process, which no Python ``try`` can catch. Every
HDF5 file the project writes (radargrams, picking sessions, rover logs) therefore reserves a
512-byte user block (which HDF5 readers skip, so h5py, MATLAB ``h5read`` and HDFView read the
files as usual) and, once the file is complete, stores in it a SHA-256 digest of everything
after it. :func:`open_file` checks the digest before HDF5 sees the file and raises
:class:`DamagedFileError` when it does not match.

Writing goes through :func:`create_file` only: the file is built in memory and written to disk
by Python, so a full disk or a file-size limit is an exception, never a crash of the HDF5
library inside the process.

Files without the seal (written by other programs: MATLAB v7.3, other radar software) cannot be
checked that way. :func:`open_file` first walks them in a child process (:func:`probe`): every
group, attribute and dataset is read there, and a child that stops making progress, crashes
or fails means a damaged file, reported as :class:`DamagedFileError`, while the application
itself never enters the loop. A file the user trusts (:func:`trust`, the ``ALPS_TRUSTED_HDF5``
environment variable, ``alps-cli --trust``) is opened without either check. About 2 in 400
random byte flips of a small foreign file make the HDF5 library loop forever
(tests/io/data/damaged_foreign.h5 is one of them). The walk costs a process start (about half
a second) and a second read of the file.

Metadata use the HDF5 1.8 format family (checksummed object headers and B-trees) and every
non-empty dataset carries a Fletcher-32 checksum, so damage is also reported by HDF5 itself
when a sealed file has been edited by another program.
"""

from __future__ import annotations

import contextlib
import hashlib
import io
import os
import subprocess
import sys
import threading
import time
from collections.abc import Iterator
from pathlib import Path
from typing import Any

import h5py
import numpy as np

from alps_app.atomic import atomic_write_bytes
from alps_app.errors import ALPSWriteError

LIBVER = ("v108", "latest")
"""Lowest and highest HDF5 format versions used when writing (checksummed metadata)."""

USERBLOCK_BYTES = 512
"""Size of the user block that holds the seal (HDF5 requires a power of two >= 512)."""

SEAL_MAGIC = b"ALPS-HDF5-SEAL v1 sha256="
"""Start of the seal written at the beginning of the user block."""

_CHUNK_BYTES = 1 << 22


PROBE_BASE_TIMEOUT_S = 15.0
"""Time each step of the walk of an unsealed file may take without progress, s (plus the size
of a dataset being read at :data:`PROBE_BYTES_PER_S`)."""

PROBE_STARTUP_S = 30.0
"""Time the child of :func:`probe` may take to start (Python and h5py imports) and open the file."""

PROBE_BYTES_PER_S = 20e6
"""Slowest read rate allowed for the walk of an unsealed file, bytes/s."""


class DamagedFileError(OSError):
    """An HDF5 file found damaged: a sealed file that no longer matches its digest, or an
    unsealed one whose walk hangs or crashes the HDF5 library."""


def _digest(path: Path) -> bytes:
    """Hex SHA-256 of the file after the user block."""
    h = hashlib.sha256()
    with open(path, "rb") as fh:
        fh.seek(USERBLOCK_BYTES)
        while chunk := fh.read(_CHUNK_BYTES):
            h.update(chunk)
    return h.hexdigest().encode("ascii")


def verify(path: str | os.PathLike[str]) -> bool:
    """Check the seal of ``path``; True when sealed and intact, False when it has no seal.

    Raises
    ------
    DamagedFileError
        The file is sealed but its content does not match the digest.
    """
    path = Path(path)
    with open(path, "rb") as fh:
        head = fh.read(USERBLOCK_BYTES)
    if not head.startswith(SEAL_MAGIC):
        return False
    stored = head[len(SEAL_MAGIC) :].split(b"\n", 1)[0]
    if stored != _digest(path):
        raise DamagedFileError(
            f"{path}: checksum mismatch, the file is damaged or truncated (if another program "
            "changed it on purpose, trust it: alps-cli --trust FILE, or ALPS_TRUSTED_HDF5)"
        )
    return True


@contextlib.contextmanager
def create_file(path: str | os.PathLike[str]) -> Iterator[h5py.File]:
    """Build an HDF5 file in memory; when the block ends it is sealed and written to ``path``.

    This is the one way the project writes HDF5. The HDF5 library is only ever given a memory
    buffer, so a full disk or a file-size limit (``ulimit -f``) cannot make it fail in the
    middle of a write, which crashes the process with a segmentation fault (the library's
    clean-up after a failed write is not safe). The finished bytes are then written by Python
    through :func:`~alps_app.atomic.atomic_write_bytes`: a failure there is an
    :class:`~alps_app.errors.ALPSWriteError` and ``path`` keeps its old content. The cost is
    one in-memory copy of the (compressed) file while it is written.

    Raises
    ------
    ALPSWriteError
        The file could not be written (``path`` is left as it was), or there is not enough
        memory to build it.
    """
    buffer = io.BytesIO()
    try:
        with h5py.File(buffer, "w", libver=LIBVER, userblock_size=USERBLOCK_BYTES) as f:
            yield f
    except MemoryError as exc:
        raise ALPSWriteError(path, "not enough memory to build the file") from exc
    image = buffer.getbuffer()
    try:
        digest = hashlib.sha256(image[USERBLOCK_BYTES:]).hexdigest().encode("ascii")
        image[:USERBLOCK_BYTES] = (SEAL_MAGIC + digest + b"\n").ljust(USERBLOCK_BYTES, b"\0")
        atomic_write_bytes(path, image)
    finally:
        image.release()


_WALK = r"""
import sys
import h5py
import numpy as np

count = 0


def say(pending):
    sys.stdout.write(f"{count} {pending}\n")
    sys.stdout.flush()


def read_all(obj):
    if obj.chunks:
        for part in obj.iter_chunks():
            obj[part]
    elif obj.ndim and obj.size:
        rows = max(1, (1 << 26) // max(1, obj.size // obj.shape[0] * obj.dtype.itemsize))
        for start in range(0, obj.shape[0], rows):
            obj[start : start + rows]
    else:
        obj[()]


def visit(_name, obj):
    global count
    count += 1
    try:
        for key in obj.attrs:
            try:
                obj.attrs[key]
            except Exception:
                pass
        if isinstance(obj, h5py.Dataset):
            say(obj.size * obj.dtype.itemsize)
            read_all(obj)
    except Exception:
        pass
    if count % 100 == 0:
        say(0)


try:
    f = h5py.File(sys.argv[1], "r")
except Exception as exc:
    sys.stdout.write(f"error {type(exc).__name__}: {exc}\n")
    sys.exit(3)
with f:
    say(0)
    visit("/", f)
    f.visititems(visit)
say(0)
sys.stdout.write("done\n")
"""
"""The walk run by the child of :func:`probe`, a stand-alone program (``python -c``): it reports
``COUNT PENDING_BYTES`` lines as it goes, ``done`` at the end, or ``error ...`` when the file is
not HDF5. Errors of single objects are skipped (the reader reports them); only a hang or a
crash matters."""

_TRUSTED_ENV = "ALPS_TRUSTED_HDF5"
"""Environment variable: files (separated by :data:`os.pathsep`) opened without checks."""

_trusted: set[tuple[str, int, int]] = set()


def _identity(path: Path) -> tuple[str, int, int]:
    st = path.stat()
    return (str(path.resolve()), st.st_size, st.st_mtime_ns)


def trust(path: str | os.PathLike[str]) -> None:
    """Open ``path`` without the seal check or the walk from now on in this process (a file the
    user vouches for: one edited on purpose by another program, or a large trusted archive).
    The trust ends when the file changes (size or modification time)."""
    _trusted.add(_identity(Path(path)))


def is_trusted(path: str | os.PathLike[str]) -> bool:
    """True when ``path`` was passed to :func:`trust` (unchanged since) or is listed in the
    ``ALPS_TRUSTED_HDF5`` environment variable."""
    path = Path(path)
    try:
        if _identity(path) in _trusted:
            return True
        listed = [p for p in os.environ.get(_TRUSTED_ENV, "").split(os.pathsep) if p]
        return any(Path(p).resolve() == path.resolve() for p in listed)
    except OSError:
        return False


def _progress_reader(stream: Any, state: dict[str, Any]) -> None:
    for line in stream:
        state["last"] = time.monotonic()
        state["line"] = line.strip()
        fields = state["line"].split()
        if len(fields) == 2 and fields[1].isdigit():
            state["pending"] = int(fields[1])


def probe(path: str | os.PathLike[str], timeout_s: float | None = None) -> None:
    """Walk an HDF5 file in a child process to check that the HDF5 library can read it.

    The child is a separate Python program (``python -P -c``), so the caller's script is never
    run again in it (scripts need no ``if __name__ == "__main__"`` guard), and it is silent: its
    standard error is discarded. Every step of the walk has its own time budget: ``timeout_s``
    for each object, plus the size of a dataset being read at :data:`PROBE_BYTES_PER_S`; the
    whole walk therefore gets a budget that grows with the number and size of the objects, and
    only a step that makes no progress is taken for a loop.

    Parameters
    ----------
    path
        The file.
    timeout_s
        Time allowed to each step without progress, s (default :data:`PROBE_BASE_TIMEOUT_S`).

    Raises
    ------
    DamagedFileError
        The walk stalled (the child is killed), crashed the library, or ended with any other
        non-zero exit status; or the file is not an HDF5 file the library can open.
    """
    path = Path(path)
    step_s = PROBE_BASE_TIMEOUT_S if timeout_s is None else timeout_s
    child = subprocess.Popen(
        [sys.executable, "-P", "-c", _WALK, str(path)],
        stdin=subprocess.DEVNULL,
        stdout=subprocess.PIPE,
        stderr=subprocess.DEVNULL,
        text=True,
    )
    state: dict[str, Any] = {"last": time.monotonic(), "line": "", "pending": 0}
    started = state["last"]
    reader = threading.Thread(target=_progress_reader, args=(child.stdout, state), daemon=True)
    reader.start()
    try:
        while child.poll() is None:
            allowed = step_s + state["pending"] / PROBE_BYTES_PER_S
            if state["last"] == started:  # the child is still starting (Python, h5py)
                allowed = max(allowed, PROBE_STARTUP_S)
            if time.monotonic() - state["last"] > allowed:
                child.kill()
                child.wait()
                raise DamagedFileError(
                    f"{path}: the HDF5 library made no progress reading the file for "
                    f"{allowed:.0f} s (it did not finish); the file looks damaged"
                )
            time.sleep(0.02)
    finally:
        if child.poll() is None:
            child.kill()
            child.wait()
        reader.join(5.0)
        if child.stdout is not None:
            child.stdout.close()
    code = child.returncode
    if code < 0:
        raise DamagedFileError(
            f"{path}: the HDF5 library crashed reading the file (signal {-code}); "
            "the file is damaged"
        )
    if state["line"].startswith("error "):
        raise DamagedFileError(f"{path}: not a readable HDF5 file ({state['line'][6:]})")
    if code != 0 or state["line"] != "done":
        raise DamagedFileError(
            f"{path}: the HDF5 library failed reading the file (exit status {code}); "
            "the file looks damaged"
        )


def open_file(path: str | os.PathLike[str]) -> h5py.File:
    """Open an HDF5 file for reading after checking its seal (:func:`verify`), or, when it has
    none, after a walk of it in a child process (:func:`probe`). Both are skipped for a file
    the user trusts (:func:`is_trusted`).

    Raises
    ------
    DamagedFileError
        A sealed file that is damaged (or was changed by another program: :func:`trust` it to
        open it anyway), or an unsealed one that hangs or crashes the HDF5 library.
    OSError
        A file that HDF5 cannot open.
    """
    if not is_trusted(path) and not verify(path):
        probe(path)
    return h5py.File(path, "r")


def create_dataset(group: h5py.Group, name: str, data: Any, **kwargs: Any) -> h5py.Dataset:
    """``group.create_dataset`` with a Fletcher-32 checksum on the data of non-empty arrays.

    Extra keyword arguments (``chunks``, ``compression``...) are passed on; without ``chunks``
    h5py chooses a chunk shape, which the checksum filter needs.
    """
    array = np.asarray(data)
    if array.size and array.ndim:
        kwargs.setdefault("fletcher32", True)
    return group.create_dataset(name, data=array, **kwargs)
