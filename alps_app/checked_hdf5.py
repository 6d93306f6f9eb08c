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
group, attribute and dataset is read there, and a child that does not finish in time or
crashes means a damaged file, reported as :class:`DamagedFileError`, while the application
itself never enters the loop. About 2 in 400 random byte flips of a small foreign file make
the HDF5 library loop forever (tests/io/data/damaged_foreign.h5 is one of them). The walk
costs a process start (about half a second) and a second read of the file.

Metadata use the HDF5 1.8 format family (checksummed object headers and B-trees) and every
non-empty dataset carries a Fletcher-32 checksum, so damage is also reported by HDF5 itself
when a sealed file has been edited by another program.
"""

from __future__ import annotations

import contextlib
import hashlib
import io
import multiprocessing
import os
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
"""Time a child process gets to walk an unsealed file, s, plus :data:`PROBE_BYTES_PER_S`."""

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
        raise DamagedFileError(f"{path}: checksum mismatch, the file is damaged or truncated")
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


def _walk(path: str) -> None:
    """Read every attribute and dataset of ``path``; errors of single objects are skipped (the
    reader reports them), only a hang or a crash matters."""

    def visit(_name: str, obj: Any) -> None:
        with contextlib.suppress(Exception):
            for key in obj.attrs:
                with contextlib.suppress(Exception):
                    obj.attrs[key]
            if isinstance(obj, h5py.Dataset):
                obj[()]

    with h5py.File(path, "r") as f:
        visit("/", f)
        f.visititems(visit)


def probe(path: str | os.PathLike[str], timeout_s: float | None = None) -> None:
    """Walk an HDF5 file in a child process to check that the HDF5 library can read it.

    Parameters
    ----------
    path
        The file.
    timeout_s
        Time allowed, s; by default :data:`PROBE_BASE_TIMEOUT_S` plus the file size at
        :data:`PROBE_BYTES_PER_S`.

    Raises
    ------
    DamagedFileError
        The walk did not finish in time (the child is killed) or crashed the library.
    """
    path = Path(path)
    if timeout_s is None:
        timeout_s = PROBE_BASE_TIMEOUT_S + path.stat().st_size / PROBE_BYTES_PER_S
    child = multiprocessing.get_context("spawn").Process(
        target=_walk, args=(str(path),), daemon=True
    )
    child.start()
    child.join(timeout_s)
    if child.is_alive():
        child.kill()
        child.join()
        raise DamagedFileError(
            f"{path}: the HDF5 library did not finish reading the file in {timeout_s:.0f} s; "
            "the file looks damaged"
        )
    if child.exitcode is not None and child.exitcode < 0:
        raise DamagedFileError(
            f"{path}: the HDF5 library crashed reading the file (signal {-child.exitcode}); "
            "the file is damaged"
        )


def open_file(path: str | os.PathLike[str]) -> h5py.File:
    """Open an HDF5 file for reading after checking its seal (:func:`verify`), or, when it has
    none, after a walk of it in a child process (:func:`probe`).

    Raises
    ------
    DamagedFileError
        A sealed file that is damaged, or an unsealed one that hangs or crashes the HDF5
        library.
    OSError
        A file that HDF5 cannot open.
    """
    if not verify(path):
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
