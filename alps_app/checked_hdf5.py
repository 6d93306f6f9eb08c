"""HDF5 files that carry a checksum of their own bytes, so that damage is detected, not parsed.

The HDF5 library trusts the files it opens: a flipped byte in a global heap or an attribute
block can make it loop forever or crash the process, which no Python ``try`` can catch. Every
HDF5 file the project writes (radargrams, picking sessions, rover logs) therefore reserves a
512-byte user block (which HDF5 readers skip, so h5py, MATLAB ``h5read`` and HDFView read the
files as usual) and, once the file is complete, stores in it a SHA-256 digest of everything
after it. :func:`open_file` checks the digest before HDF5 sees the file and raises
:class:`DamagedFileError` when it does not match. Files without the seal (written by other
programs) are opened as they are.

Metadata use the HDF5 1.8 format family (checksummed object headers and B-trees) and every
non-empty dataset carries a Fletcher-32 checksum, so damage is also reported by HDF5 itself
when a sealed file has been edited by another program.
"""

from __future__ import annotations

import contextlib
import hashlib
import os
from collections.abc import Iterator
from pathlib import Path
from typing import Any

import h5py
import numpy as np

LIBVER = ("v108", "latest")
"""Lowest and highest HDF5 format versions used when writing (checksummed metadata)."""

USERBLOCK_BYTES = 512
"""Size of the user block that holds the seal (HDF5 requires a power of two >= 512)."""

SEAL_MAGIC = b"ALPS-HDF5-SEAL v1 sha256="
"""Start of the seal written at the beginning of the user block."""

_CHUNK_BYTES = 1 << 22


class DamagedFileError(OSError):
    """A sealed HDF5 file whose content no longer matches its digest (damaged or truncated)."""


def _digest(path: Path) -> bytes:
    """Hex SHA-256 of the file after the user block."""
    h = hashlib.sha256()
    with open(path, "rb") as fh:
        fh.seek(USERBLOCK_BYTES)
        while chunk := fh.read(_CHUNK_BYTES):
            h.update(chunk)
    return h.hexdigest().encode("ascii")


def _seal(path: Path) -> None:
    seal = SEAL_MAGIC + _digest(path) + b"\n"
    with open(path, "r+b") as fh:
        fh.write(seal.ljust(USERBLOCK_BYTES, b"\0"))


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
    """Create (truncate) an HDF5 file for writing; it is sealed when the block ends."""
    with h5py.File(path, "w", libver=LIBVER, userblock_size=USERBLOCK_BYTES) as f:
        yield f
    _seal(Path(path))


def open_file(path: str | os.PathLike[str]) -> h5py.File:
    """Open an HDF5 file for reading after checking its seal (:func:`verify`).

    Raises
    ------
    DamagedFileError
        A sealed file that is damaged.
    OSError
        A file that HDF5 cannot open.
    """
    verify(path)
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
