"""Read and write rover logs (:class:`~rover_tools.logs.RoverLog`) as CSV, HDF5 or MATLAB files.

The format is chosen by the file suffix.

CSV (``.csv``)
    A plain table: the first line is the header row of column names
    (:meth:`RoverLog.column_names`: ``t, v_X, dist, wfl, wfr, wrl, wrr, T_fl, ..., slip_fl, ...``
    and any extra channel), then one comma-separated row per sample, so that
    ``pandas.read_csv(path)`` reads it as it is. Slips are in percent as in the FrostyBoy logs.
    The metadata are in a JSON sidecar next to it, the file name with ``.json`` appended
    (``run.csv.json``)::

        {"source": "simulated nominal run", "events": {"start": 12, "stop": 40}}

    Event indices are 0-based sample indices. Without a sidecar the log has no events. Older
    files (and hand-written ones) may instead start with comment lines, which are read too (in
    pandas: ``read_csv(path, comment="#")``)::

        # source: simulated nominal run
        # event start=12

    Other comment lines are ignored; a sidecar's values win over comments. The columns ``t``,
    ``v_X`` and the four wheel speeds and torques are required and must be finite; ``dist`` and
    the slips may be absent or NaN.

HDF5 (``.h5``, ``.hdf5``)
    One 1-D dataset per column at the root, named as in the CSV header (slips in percent), a
    root attribute ``source``, an optional root attribute ``columns`` giving the column order,
    and a group ``events`` whose attributes are the 0-based event indices.

MATLAB (``.mat``, read only)
    The FrostyBoy event format (struct ``e`` with the log channels, plus 1-based sample
    indices ``start``, ``stop``, ``detect_imm``, ``detect_imm2``...), converted to 0-based
    ``events``.

Writes are atomic: the file is written next to its destination and renamed into place; a CSV
log and its sidecar are written as a pair (a failed write leaves both old files as they were).
"""

from __future__ import annotations

import io
import json
from collections.abc import Callable
from os import PathLike
from pathlib import Path

import h5py
import numpy as np
import scipy.io

from alps_app.atomic import atomic_targets
from alps_app.checked_hdf5 import create_dataset, create_file, open_file
from rover_tools.errors import LogFormatError, ParameterError
from rover_tools.logs import SLIP_COLUMNS, SPEED_COLUMNS, TORQUE_COLUMNS, RoverLog

REQUIRED_COLUMNS = ("t", "v_X", *SPEED_COLUMNS, *TORQUE_COLUMNS)
"""Columns every log file must hold."""

_STANDARD_COLUMNS = frozenset(("dist", *REQUIRED_COLUMNS, *SLIP_COLUMNS))
_CSV_SUFFIXES = (".csv",)
_H5_SUFFIXES = (".h5", ".hdf5")
_MAT_SUFFIXES = (".mat",)


def read_log(path: str | PathLike[str]) -> RoverLog:
    """Read a rover log from a ``.csv``, ``.h5``/``.hdf5`` or FrostyBoy ``.mat`` file.

    Parameters
    ----------
    path
        The log file; its suffix selects the format (see the module documentation).

    Returns
    -------
    RoverLog
        The log, with ``source`` set to the path.

    Raises
    ------
    LogFormatError
        When the file is missing, unreadable, lacks required columns, or holds a non-finite
        value in one of them.
    """
    path = Path(path)
    reader = _reader_for(path)
    if not path.is_file():
        raise LogFormatError(path, "no such file")
    try:
        columns, events, source = reader(path)
    except LogFormatError:
        raise
    except (OSError, ValueError, KeyError, TypeError, IndexError) as exc:
        raise LogFormatError(path, f"cannot be read as a rover log ({exc})") from None
    return _assemble(path, columns, events, source or str(path))


def write_log(path: str | PathLike[str], log: RoverLog) -> Path:
    """Write a rover log as ``.csv`` or ``.h5``/``.hdf5`` (chosen by suffix), atomically.

    Parameters
    ----------
    path
        Destination file.
    log
        The log to write.

    Returns
    -------
    Path
        The path written.

    Raises
    ------
    LogFormatError
        When the suffix is not a writable format.
    """
    path = Path(path)
    suffix = path.suffix.lower()
    if suffix in _CSV_SUFFIXES:
        metadata = {"source": log.source, "events": dict(log.events)}
        text = json.dumps(metadata, indent=2) + "\n"
        with atomic_targets(path, csv_sidecar(path)) as (tmp, tmp_sidecar):
            _write_csv(tmp, log)
            tmp_sidecar.write_text(text, encoding="utf-8")
        return path
    if suffix in _H5_SUFFIXES:
        _write_h5(path, log)
        return path
    raise LogFormatError(path, "unknown log format (write .csv, .h5 or .hdf5)")


def csv_sidecar(path: str | PathLike[str]) -> Path:
    """The JSON metadata file of a CSV log: its name with ``.json`` appended."""
    path = Path(path)
    return path.with_name(path.name + ".json")


def _read_sidecar(path: Path) -> tuple[dict[str, int], str | None]:
    sidecar = csv_sidecar(path)
    if not sidecar.is_file():
        return {}, None
    try:
        document = json.loads(sidecar.read_text(encoding="utf-8"))
        events = {str(k): int(v) for k, v in dict(document.get("events", {})).items()}
        source = document.get("source")
    except (OSError, UnicodeDecodeError, ValueError, TypeError, AttributeError) as exc:
        raise LogFormatError(sidecar, f"not a metadata file of a rover log ({exc})") from None
    return events, None if source is None else str(source)


def check_log_suffix(option: str, path: str | PathLike[str]) -> None:
    """Raise :class:`ParameterError` when :func:`write_log` cannot write ``path`` (its suffix)."""
    if Path(path).suffix.lower() not in (*_CSV_SUFFIXES, *_H5_SUFFIXES):
        raise ParameterError(f"{option} {path}: unknown log format (write .csv, .h5 or .hdf5)")


def _reader_for(path: Path) -> Callable[[Path], tuple[dict, dict, str]]:
    suffix = path.suffix.lower()
    if suffix in _CSV_SUFFIXES:
        return _read_csv
    if suffix in _H5_SUFFIXES:
        return _read_h5
    if suffix in _MAT_SUFFIXES:
        return _read_mat
    raise LogFormatError(path, "unknown log format (expected .csv, .h5, .hdf5 or .mat)")


def _assemble(
    path: Path, columns: dict[str, np.ndarray], events: dict[str, int], source: str
) -> RoverLog:
    missing = [c for c in REQUIRED_COLUMNS if c not in columns]
    if missing:
        raise LogFormatError(path, f"missing column(s) {', '.join(missing)}")
    n = columns["t"].shape[0]
    if n == 0:
        raise LogFormatError(path, "the log holds no samples")
    for name, values in columns.items():
        if values.shape != (n,):
            raise LogFormatError(path, f"column {name!r} has shape {values.shape}, expected ({n},)")
    if not np.all(np.isfinite(columns["t"])):
        raise LogFormatError(path, "column 't' holds non-finite times")
    for name in REQUIRED_COLUMNS[1:]:
        bad = np.flatnonzero(~np.isfinite(columns[name]))
        if bad.size:
            reason = f"column {name!r} holds a non-finite value at sample {bad[0]} (0-based)"
            raise LogFormatError(path, reason)
    for name, index in events.items():
        if not 0 <= index < n:
            raise LogFormatError(path, f"event {name!r} at sample {index} is outside 0..{n - 1}")

    def stack(names: tuple[str, ...]) -> np.ndarray:
        """The columns ``names`` side by side (NaN for those the file lacks)."""
        return np.column_stack([columns.get(c, np.full(n, np.nan)) for c in names])

    try:
        return RoverLog(
            t=columns["t"],
            v_x=columns["v_X"],
            wheel_speed=stack(SPEED_COLUMNS),
            torque=stack(TORQUE_COLUMNS),
            slip=stack(SLIP_COLUMNS) / 100.0,
            distance=columns.get("dist", np.full(n, np.nan)),
            channels={k: v for k, v in columns.items() if k not in _STANDARD_COLUMNS},
            events=events,
            source=source,
        )
    except ParameterError as exc:
        raise LogFormatError(path, str(exc)) from None


def _read_csv(path: Path) -> tuple[dict[str, np.ndarray], dict[str, int], str]:
    text = path.read_text(encoding="utf-8")
    lines = text.splitlines()
    events: dict[str, int] = {}
    source = ""
    header_at = None
    for i, line in enumerate(lines):
        stripped = line.strip()
        if not stripped:
            continue
        if not stripped.startswith("#"):
            header_at = i
            break
        body = stripped[1:].strip()
        if body.startswith("source:"):
            source = body[len("source:") :].strip()
        elif body.startswith("event "):
            name, sep, value = body[len("event ") :].partition("=")
            if not sep:
                raise LogFormatError(path, f"line {i + 1}: expected '# event NAME=INDEX'")
            try:
                events[name.strip()] = int(value)
            except ValueError:
                reason = f"line {i + 1}: event index {value!r} is not an integer"
                raise LogFormatError(path, reason) from None
    if header_at is None:
        raise LogFormatError(path, "no header row of column names")
    side_events, side_source = _read_sidecar(path)
    events.update(side_events)
    source = side_source if side_source is not None else source
    names = [c.strip() for c in lines[header_at].split(",")]
    if len(set(names)) != len(names):
        raise LogFormatError(path, "duplicate column names in the header row")
    body = "\n".join(lines[header_at + 1 :])
    if not body.strip():
        return {name: np.empty(0) for name in names}, events, source
    try:
        data = np.loadtxt(io.StringIO(body), delimiter=",", ndmin=2, comments="#")
    except ValueError as exc:
        raise LogFormatError(path, f"malformed data row ({exc})") from None
    if data.shape[1] != len(names):
        raise LogFormatError(
            path, f"{data.shape[1]} values per row but {len(names)} column names in the header"
        )
    return {name: data[:, j] for j, name in enumerate(names)}, events, source


def _write_csv(path: Path, log: RoverLog) -> None:
    names = log.column_names()
    table = np.column_stack([log.column(name) for name in names])
    with path.open("w", encoding="utf-8", newline="\n") as fh:
        fh.write(",".join(names) + "\n")
        np.savetxt(fh, table, delimiter=",", fmt="%.12g")


def _read_h5(path: Path) -> tuple[dict[str, np.ndarray], dict[str, int], str]:
    with open_file(path) as fh:
        order = [str(c) for c in fh.attrs.get("columns", [])]
        names = order + sorted(k for k in fh if k not in order)
        columns = {
            name: np.asarray(fh[name][()], dtype=float)
            for name in names
            if isinstance(fh.get(name), h5py.Dataset)
        }
        events = {}
        if "events" in fh:
            events = {k: int(v) for k, v in fh["events"].attrs.items()}
        source = fh.attrs.get("source", "")
    if isinstance(source, bytes):
        source = source.decode("utf-8")
    return columns, events, str(source)


def _write_h5(path: Path, log: RoverLog) -> None:
    with create_file(path) as fh:
        fh.attrs["source"] = log.source
        fh.attrs["columns"] = log.column_names()
        for name in log.column_names():
            create_dataset(fh, name, log.column(name))
        group = fh.create_group("events")
        for name, index in log.events.items():
            group.attrs[name] = int(index)


def _read_mat(path: Path) -> tuple[dict[str, np.ndarray], dict[str, int], str]:
    try:
        mat = scipy.io.loadmat(path, squeeze_me=True, struct_as_record=False)
    except OSError as exc:
        raise LogFormatError(path, f"cannot read the file ({exc})") from None
    except Exception as exc:  # MatReadError, ValueError, zlib.error... of a damaged file
        raise LogFormatError(path, f"not a MATLAB v5 file ({type(exc).__name__}: {exc})") from None
    if "e" not in mat:
        raise LogFormatError(path, "no FrostyBoy event struct 'e'")
    record = mat["e"]
    if not hasattr(record, "_fieldnames"):
        raise LogFormatError(path, "variable 'e' is not a struct")
    n = np.asarray(getattr(record, "t", [])).shape[0] if hasattr(record, "t") else 0
    columns: dict[str, np.ndarray] = {}
    for name in record._fieldnames:
        values = np.asarray(getattr(record, name))
        if values.dtype.kind in "iuf" and values.shape == (n,):
            columns[name] = values.astype(float)
    events = {}
    for name, value in mat.items():
        if name == "start" or name == "stop" or name.startswith("detect_imm"):
            index = np.asarray(value)
            if index.shape != () or index.dtype.kind not in "iuf":
                raise LogFormatError(path, f"annotation {name!r} is not a single sample index")
            if not (np.isfinite(index) and 1 <= index <= max(n, 1) and index == np.round(index)):
                raise LogFormatError(
                    path, f"annotation {name!r} = {index} is not a sample index in [1, {n}]"
                )
            events[name] = int(index) - 1
    return columns, events, str(path)
