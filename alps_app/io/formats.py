"""Which radargram format a file holds, and reading it: content sniffing first, then suffix.

Content decides where it can: an HDF5 signature (at byte 0 or after a user block, as in
MATLAB v7.3 and the sealed files ALPS writes) or a MATLAB v5 header, whatever the suffix. An
HDF5 file is then told apart by its layout: the native ``alps-radargram`` group, MATLAB v7.3,
BSI (``line_K`` groups), gprMax (``rxs`` and a ``gprMax`` attribute), CReSIS netCDF
(``amplitude``, ``fasttime``). A MATLAB file is ImpDAR (``data``, ``dt``, ``snum``, ``tnum``,
``trace_num``), CReSIS (``Data``, ``Time``) or a plain matrix. Other formats go by suffix:
``.DZT``; ``.rd3``/``.rd7``/``.rad``/``.cor`` (MALA); ``.HD``/``.DT1`` (pulseEKKO);
``.sgy``/``.segy`` (SEG-Y).

Each reader is imported when a file of its format is read (h5py, scipy.io and readgssi only
for the files that need them), so that ``alps-cli info`` on one file starts fast.

A valid file of a layout ALPS does not read gets "not a format ALPS reads" with the top-level
groups/variables it holds; "damaged" is kept for files that are damaged.
"""

from __future__ import annotations

import os
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from alps_app.errors import ALPSFormatError, ALPSParameterError
from alps_app.io.radargram import Radargram

HDF5_SIGNATURE = b"\x89HDF\r\n\x1a\n"
MAT5_MAGIC = b"MATLAB 5.0 MAT-file"

SUFFIX_FORMATS = {
    ".dzt": "GSSI DZT",
    ".mat": "MATLAB",
    ".h5": "HDF5",
    ".hdf5": "HDF5",
    ".nc": "HDF5",
    **dict.fromkeys((".rd3", ".rd7", ".rad", ".cor"), "MALA RAMAC/ProEx"),
    **dict.fromkeys((".hd", ".dt1"), "Sensors & Software pulseEKKO"),
    **dict.fromkeys((".sgy", ".segy"), "SEG-Y"),
}
"""Radargram file suffixes (lower case) and the format family each stands for (a MALA line is
its ``.rd3``/``.rd7`` traces with a ``.rad`` header and maybe a ``.cor`` GPS file, a pulseEKKO
line its ``.HD`` header and ``.DT1`` traces)."""


@dataclass(frozen=True)
class FileFormat:
    """The format of a radargram file and how many lines (profiles) it holds."""

    name: str
    n_lines: int = 1


def _head(path: Path) -> bytes:
    with open(path, "rb") as fh:
        return fh.read(2048)


def _is_hdf5(head: bytes) -> bool:
    return any(head[o : o + 8] == HDF5_SIGNATURE for o in (0, 512, 1024))


def sniff(path: str | os.PathLike[str]) -> str:
    """The format family of ``path``: ``"HDF5"``, ``"MATLAB"`` or the suffix's family.

    Raises
    ------
    ALPSFormatError
        Missing or empty file, or an unknown suffix without a recognised signature.
    """
    p = Path(path)
    if not p.is_file():
        raise ALPSFormatError(path, "no such file")
    head = _head(p)
    if not head:
        raise ALPSFormatError(path, "empty file")
    if _is_hdf5(head):
        return "HDF5"
    if head.startswith(MAT5_MAGIC):
        return "MATLAB"
    family = SUFFIX_FORMATS.get(p.suffix.lower())
    if family is None:
        raise ALPSFormatError(path, f"unsupported file type {p.suffix or '(none)'!r}")
    return family


def not_alps_format(path: str | os.PathLike[str], kind: str, names: list[str]) -> ALPSFormatError:
    """The one-line error for a valid file of a layout ALPS does not read."""
    found = ", ".join(sorted(names)[:20]) + (", ..." if len(names) > 20 else "")
    return ALPSFormatError(
        path, f"not a format ALPS reads ({kind}; its top level holds: {found or 'nothing'})"
    )


def _mat_names(path: Path) -> list[str]:
    import scipy.io

    try:
        return [name for name, _, _ in scipy.io.whosmat(path)]
    except Exception:  # listing is best effort: the caller already knows the file is readable
        return []


def _read_mat(path: Path) -> tuple[Radargram, FileFormat]:
    from alps_app.io import cresis, impdar
    from alps_app.io.matlab import load_mat_variables, radargram_from_variables

    variables = load_mat_variables(path)
    if impdar.is_impdar(variables):
        return impdar.read_impdar_variables(path, variables), FileFormat("ImpDAR")
    if cresis.is_cresis_mat(variables):
        return cresis.read_cresis_variables(path, variables), FileFormat("CReSIS echogram")
    has_matrix = any(
        isinstance(v, np.ndarray) and v.ndim == 2 and min(v.shape) > 1 for v in variables.values()
    )
    if not has_matrix and "final_layers" not in variables:
        names = _mat_names(path) or list(variables)
        raise not_alps_format(path, "a MATLAB file without a 2-D numeric matrix", names)
    return radargram_from_variables(path, variables), FileFormat("MATLAB matrix")


def _is_matlab73(path: Path) -> bool:
    return _head(path)[:10] == b"MATLAB 7.3"


def _read_hdf5(
    path: Path, line: int, channel: int, component: str | None
) -> tuple[Radargram, FileFormat]:
    if _is_matlab73(path):
        return _read_mat(path)
    from alps_app.checked_hdf5 import open_file
    from alps_app.io import bsi, cresis, gprmax
    from alps_app.io.hdf5 import FORMAT_NAME, read_radargram_group

    try:
        f = open_file(path)
    except OSError as exc:
        raise ALPSFormatError(path, f"not a readable HDF5 file ({exc})") from exc
    with f:
        try:
            fmt = f.attrs.get("format")
            fmt = fmt.decode() if isinstance(fmt, bytes) else fmt
            if fmt == FORMAT_NAME:
                return read_radargram_group(f), FileFormat("ALPS HDF5")
            if bsi.bsi_lines(f):
                n = len(bsi.bsi_lines(f))
                return bsi.read_bsi_file(f, line, channel), FileFormat("BSI IceRadar", n)
            if gprmax.is_gprmax(f):
                n = len(gprmax.gprmax_receivers(f))
                return gprmax.read_gprmax_file(f, line, component), FileFormat("gprMax", n)
            if all(k in f for k in cresis.NC_KEYS):
                return cresis.read_cresis_nc(f), FileFormat("CReSIS echogram")
            names = list(f.keys())
        except (ALPSFormatError, ALPSParameterError):
            raise
        except Exception as exc:  # h5py errors (KeyError, OSError, ...) of a damaged object
            raise ALPSFormatError(path, f"damaged file ({type(exc).__name__}: {exc})") from exc
    if all(k in names for k in cresis.MAT_KEYS):
        return _read_mat(path)
    if fmt == "ALPS session":  # alps_app.picking.session.SESSION_FORMAT
        raise ALPSFormatError(path, "an ALPS picking session, not a radargram (Import Layers)")
    kind = f"an HDF5 file with format attribute {fmt!r}" if fmt else "an HDF5 file"
    raise not_alps_format(path, kind, names)


def read_radargram_and_format(
    path: str | os.PathLike[str],
    channel: int = 0,
    line: int = 0,
    component: str | None = None,
    *,
    header_only: bool = False,
) -> tuple[Radargram, FileFormat]:
    """Read the radargram of ``path`` and say which format it was (see the module docstring).

    Parameters
    ----------
    channel
        Channel of a multi-channel DZT or a dual-channel BSI receiver.
    line
        Line of a BSI file, receiver of a gprMax file (0-based); other formats hold one line.
    component
        Field component of a gprMax file (``Ez`` by default).
    header_only
        Only describe the file where the format allows it: a DZT's samples are then not read
        (:func:`~alps_app.io.dzt.read_dzt` with ``header_only``); other formats are read whole.

    Raises
    ------
    ALPSFormatError
        Unknown type, missing or unreadable file, a layout ALPS does not read.
    ALPSParameterError
        ``channel``, ``line`` or ``component`` not in the file.
    """
    p = Path(path)
    family = sniff(p)
    if line < 0 or (line > 0 and family != "HDF5"):
        raise ALPSParameterError(f"{path}: line {line} not in the file (it holds one line)")
    if family == "HDF5":
        return _read_hdf5(p, line, channel, component)
    if family == "MATLAB":
        return _read_mat(p)
    if family == "GSSI DZT":
        from alps_app.io.dzt import read_dzt

        return read_dzt(p, channel, header_only=header_only), FileFormat(family)
    if family == "MALA RAMAC/ProEx":
        from alps_app.io.mala import read_mala

        return read_mala(p), FileFormat(family)
    if family == "Sensors & Software pulseEKKO":
        from alps_app.io.pulseekko import read_pulseekko

        return read_pulseekko(p), FileFormat(family)
    from alps_app.io.segy import read_segy

    return read_segy(p), FileFormat(family)
