"""A structural check of MATLAB v5 files before scipy parses them.

scipy's MAT-file reader trusts the data-type codes of the file: a damaged tag with an unknown
type (a single flipped byte is enough) crashes the process with a segmentation fault, which no
``try`` can catch. :func:`check_mat5` walks every data element first, as laid out in
*MATLAB MAT-File Format* (MathWorks, v5): a 128-byte header ending in the endian indicator
``IM``/``MI``, then elements of an 8-byte tag (type, byte count) or a 4-byte small-element tag
(byte count <= 4 in the upper half of the type word), the data and padding to 8 bytes.
``miMATRIX`` (14) elements hold sub-elements, ``miCOMPRESSED`` (15) a zlib stream of elements.
Every type must be a defined one and every element must fit in its parent.
"""

from __future__ import annotations

import os
import struct
import zlib

from alps_app.errors import ALPSFormatError

HEADER_BYTES = 128
MI_MATRIX, MI_COMPRESSED = 14, 15
VALID_TYPES = frozenset({1, 2, 3, 4, 5, 6, 7, 9, 12, 13, 14, 15, 16, 17, 18})
"""miINT8 ... miSINGLE, miDOUBLE, miINT64, miUINT64, miMATRIX, miCOMPRESSED, miUTF8/16/32."""

MAX_DEPTH = 32
"""Deepest nesting of structs and cells accepted."""

MAX_INFLATED_BYTES = 1 << 31
"""Largest decompressed size of one compressed element, bytes."""


def _walk(
    path: str | os.PathLike[str], buf: bytes, start: int, end: int, order: str, depth: int
) -> None:
    if depth > MAX_DEPTH:
        raise ALPSFormatError(path, "damaged MATLAB file (elements nested too deep)")
    pos = start
    while pos < end:
        if end - pos < 8:
            if depth == 0 and not buf[pos:end].strip(b"\0"):
                return  # trailing padding of the file
            raise ALPSFormatError(path, f"damaged MATLAB file (cut element tag at byte {pos})")
        word, size = struct.unpack_from(order + "II", buf, pos)
        if word >> 16:  # small data element: type in the lower, byte count in the upper half
            kind, size, pos = word & 0xFFFF, word >> 16, pos + 8
            if kind not in VALID_TYPES or kind in (MI_MATRIX, MI_COMPRESSED) or size > 4:
                raise ALPSFormatError(path, f"damaged MATLAB file (bad small element {kind})")
            continue
        kind, data = word, pos + 8
        if kind not in VALID_TYPES:
            raise ALPSFormatError(path, f"damaged MATLAB file (unknown data type {kind})")
        if size > end - data:
            raise ALPSFormatError(path, f"damaged MATLAB file (element at byte {pos} cut short)")
        if kind == MI_COMPRESSED:
            try:
                inflater = zlib.decompressobj()
                inner = inflater.decompress(buf[data : data + size], MAX_INFLATED_BYTES)
            except zlib.error as exc:
                raise ALPSFormatError(path, f"damaged MATLAB file ({exc})") from exc
            _walk(path, inner, 0, len(inner), order, depth + 1)
            pos = data + size
            continue
        if kind == MI_MATRIX:
            _walk(path, buf, data, data + size, order, depth + 1)
        pos = data + size + (-size % 8)


def check_mat5(path: str | os.PathLike[str]) -> None:
    """Walk the elements of a MATLAB v5 file (no-op for other files).

    Raises
    ------
    ALPSFormatError
        An unknown data type, an element that does not fit, a broken compressed stream.
    """
    with open(path, "rb") as fh:
        buf = fh.read()
    if not buf.startswith(b"MATLAB 5.0") or len(buf) < HEADER_BYTES:
        return
    indicator = buf[126:128]
    if indicator not in (b"IM", b"MI"):
        raise ALPSFormatError(path, "damaged MATLAB file (no endian indicator in the header)")
    _walk(path, buf, HEADER_BYTES, len(buf), "<" if indicator == b"IM" else ">", 0)
