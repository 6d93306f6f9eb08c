"""The HDF5 session file of a layer set, and the autosave/recovery store.

Layout (``version`` 1)::

    /                     attrs: format="ALPS session", version, uid, software,
                                 depth_model (optional: JSON of the chosen depth model,
                                 alps_app.depth; absent: constant permittivity)
    /radargram            attrs: source, n_traces, n_samples (-1 unknown), first_sample,
                                 sample_interval_ns (NaN unknown), time_zero_sample,
                                 permittivity, content_hash, history (JSON list)
                          datasets (when known): lat, lon, elevation, distance, surface_row
                          (row of the snow surface per trace, from which twtt/depth count)
    /radargram/data       optional: the picked-on radargram itself (alps_app.io.hdf5)
    /layers               attrs: order (layer ids, in display order)
    /layers/<id>          attrs: id, name, colour (RGB in [0, 1]), N, H, P, mode, polarity,
                                 visible, notes, edited (optional: picks changed by hand
                                 since traced; absent: False)
                          datasets: picks int64, confidence float64, low_confidence bool,
                                    seeds int64 [k, 2] (trace, row)
    /link                 optional, attrs: previous_source, previous_uid;
                          dataset layer_map int64 [k, 2] (this id, previous id)
"""

from __future__ import annotations

import hashlib
import json
import math
import os
import re
import time
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import h5py
import numpy as np

from alps_app import __version__
from alps_app.checked_hdf5 import create_dataset, create_file, open_file
from alps_app.depth import depth_model_from_dict
from alps_app.errors import ALPSFormatError, ALPSParameterError
from alps_app.io.hdf5 import read_radargram_group, write_radargram_group
from alps_app.io.radargram import (
    MAX_FIRST_SAMPLE,
    PERMITTIVITY_RANGE,
    SAMPLE_INTERVAL_RANGE_NS,
    ProcessingStep,
    physical_value,
)
from alps_app.picking.layers import Layer, LayerSet, RadargramRef, TransectLink

SESSION_FORMAT = "ALPS session"
SESSION_VERSION = 1
RECOVERY_SUFFIX = ".alps-recovery.h5"
_PER_TRACE = ("lat", "lon", "elevation", "distance", "surface_row")


# --- writing ---------------------------------------------------------------------------------
def _write_ref(group: h5py.Group, ref: RadargramRef, content_hash: str) -> None:
    group.attrs.update(
        {
            "source": ref.source,
            "n_traces": ref.n_traces,
            "n_samples": -1 if ref.n_samples is None else ref.n_samples,
            "first_sample": ref.first_sample,
            "sample_interval_ns": np.nan
            if ref.sample_interval_ns is None
            else ref.sample_interval_ns,
            "time_zero_sample": ref.time_zero_sample,
            "permittivity": ref.permittivity,
            "content_hash": content_hash,
            "history": json.dumps([step.to_dict() for step in ref.history]),
            "surface_edited": bool(ref.surface_edited),
        }
    )
    for name in _PER_TRACE:
        values = getattr(ref, name)
        if values is not None:
            create_dataset(group, name, np.asarray(values, float))


def _write_layer(group: h5py.Group, layer: Layer) -> None:
    group.attrs.update(
        {
            "id": layer.id,
            "name": layer.name,
            "colour": np.asarray(layer.colour, float),
            "N": layer.N,
            "H": layer.H,
            "P": layer.P,
            "mode": layer.mode,
            "polarity": layer.polarity,
            "visible": layer.visible,
            "notes": layer.notes,
            "edited": layer.edited,
        }
    )
    create_dataset(group, "picks", layer.picks)
    create_dataset(group, "confidence", layer.confidence)
    create_dataset(group, "low_confidence", layer.low_confidence)
    create_dataset(group, "seeds", np.asarray(layer.seeds, np.int64).reshape(-1, 2))


def write_session(h5: h5py.File, layerset: LayerSet, *, include_data: bool = False) -> None:
    """Write ``layerset`` into an open, empty HDF5 file (see the module docstring)."""
    h5.attrs.update(
        {
            "format": SESSION_FORMAT,
            "version": SESSION_VERSION,
            "uid": layerset.uid,
            "software": f"alps-polar {__version__}",
        }
    )
    if layerset.chosen_depth_model is not None:
        h5.attrs["depth_model"] = json.dumps(layerset.chosen_depth_model.to_dict())
    rg_group = h5.create_group("radargram")
    _write_ref(rg_group, layerset.ref, layerset.content_hash())
    if include_data:
        write_radargram_group(rg_group.create_group("data"), layerset.require_radargram())
    layers = h5.create_group("layers")
    layers.attrs["order"] = np.asarray(layerset.ids, np.int64)
    for layer in layerset:
        _write_layer(layers.create_group(str(layer.id)), layer)
    if layerset.link is not None:
        link = h5.create_group("link")
        link.attrs["previous_source"] = layerset.link.previous_source
        link.attrs["previous_uid"] = layerset.link.previous_uid
        pairs = np.array(sorted(layerset.link.layer_map.items()), np.int64).reshape(-1, 2)
        create_dataset(link, "layer_map", pairs)


def save_session(
    path: str | os.PathLike[str], layerset: LayerSet, *, include_data: bool = False
) -> Path:
    """Save ``layerset`` as an HDF5 session file, atomically.

    Parameters
    ----------
    path
        Destination (``.h5``).
    layerset
        The layers and their radargram reference.
    include_data
        Also store the radargram data (processed, as picked on); needs it loaded.
    """
    with create_file(path) as h5:
        write_session(h5, layerset, include_data=include_data)
    return Path(path)


# --- reading ---------------------------------------------------------------------------------
def _text(value: Any) -> str:
    return value.decode() if isinstance(value, bytes) else str(value)


MAX_ROWS = 10_000_000
"""Largest trace length (samples) and trace count a session may describe."""


def _read_ref(group: h5py.Group) -> RadargramRef:
    """The radargram reference, every number checked (ValueError naming the key and range)."""
    a = group.attrs
    n_samples = int(physical_value("n_samples", a["n_samples"], -1, MAX_ROWS))
    dt = float(a["sample_interval_ns"])
    if np.isfinite(dt):
        physical_value("sample_interval_ns", dt, *SAMPLE_INTERVAL_RANGE_NS)
    per_trace = {name: group[name][()] for name in _PER_TRACE if name in group}
    return RadargramRef(
        source=_text(a["source"]),
        n_traces=int(physical_value("n_traces", a["n_traces"], 1, MAX_ROWS)),
        n_samples=None if n_samples < 0 else n_samples,
        first_sample=int(physical_value("first_sample", a["first_sample"], 0, MAX_FIRST_SAMPLE)),
        sample_interval_ns=None if not np.isfinite(dt) else dt,
        time_zero_sample=physical_value("time_zero_sample", a["time_zero_sample"], -1e7, 1e7),
        permittivity=physical_value("permittivity", a["permittivity"], *PERMITTIVITY_RANGE),
        history=tuple(ProcessingStep.from_dict(d) for d in json.loads(_text(a["history"]))),
        content_hash=_text(a["content_hash"]),
        surface_edited=bool(a.get("surface_edited", False)),
        **per_trace,
    )


def _read_layer(group: h5py.Group) -> Layer:
    a = group.attrs
    r, g, b = (float(c) for c in a["colour"])
    return Layer(
        id=int(a["id"]),
        picks=group["picks"][()],
        confidence=group["confidence"][()],
        low_confidence=group["low_confidence"][()],
        name=_text(a["name"]),
        colour=(r, g, b),
        N=int(a["N"]),
        H=int(a["H"]),
        P=int(a["P"]),
        mode=_text(a["mode"]),
        polarity=int(a["polarity"]),
        seeds=[tuple(s) for s in group["seeds"][()].tolist()],
        visible=bool(a["visible"]),
        notes=_text(a["notes"]),
        edited=bool(a.get("edited", False)),
    )


def read_session(h5: h5py.File) -> LayerSet:
    """Read a layer set from an open session file (KeyError/ValueError when malformed)."""
    if _text(h5.attrs.get("format", "")) != SESSION_FORMAT:
        raise ValueError("not an ALPS session file")
    version = int(h5.attrs["version"])
    if version > SESSION_VERSION:
        raise ValueError(f"session version {version} is newer than this ALPS ({SESSION_VERSION})")
    ref = _read_ref(h5["radargram"])
    radargram = None
    if "data" in h5["radargram"]:
        radargram = read_radargram_group(h5["radargram"]["data"])
    layers = h5["layers"]
    ordered = [_read_layer(layers[str(int(i))]) for i in layers.attrs["order"]]
    rows = ref.n_samples or MAX_ROWS
    for layer in ordered:
        if layer.picks.size != ref.n_traces:
            raise ValueError(
                f"layer {layer.id} has {layer.picks.size} picks for {ref.n_traces} traces"
            )
        if layer.picks.size and int(layer.picks.max()) >= rows:
            raise ValueError(
                f"layer {layer.id} picks row {int(layer.picks.max())}, beyond the {rows} samples "
                "of the radargram"
            )
    link = None
    if "link" in h5:
        g = h5["link"]
        link = TransectLink(
            _text(g.attrs["previous_source"]),
            _text(g.attrs["previous_uid"]),
            {int(k): int(v) for k, v in g["layer_map"][()].tolist()},
        )
    depth_model = None
    if "depth_model" in h5.attrs:
        try:
            depth_model = depth_model_from_dict(json.loads(_text(h5.attrs["depth_model"])))
        except ALPSParameterError as exc:
            raise ValueError(f"bad depth model ({exc})") from exc
    layerset = LayerSet(
        ref, layers=ordered, link=link, uid=_text(h5.attrs["uid"]), depth_model=depth_model
    )
    if radargram is not None:
        layerset.attach(radargram, ref=ref)
    return layerset


def load_session(path: str | os.PathLike[str]) -> LayerSet:
    """Load a session file written by :func:`save_session`.

    Raises
    ------
    ALPSFormatError
        When the file is missing, not HDF5, not a session, or inconsistent.
    """
    try:
        with open_file(path) as h5:
            return read_session(h5)
    except FileNotFoundError as exc:
        raise ALPSFormatError(path, "no such session file") from exc
    except OSError as exc:
        raise ALPSFormatError(path, f"not a readable HDF5 file ({exc})") from exc
    except KeyError as exc:
        raise ALPSFormatError(path, f"incomplete session file (missing {exc})") from exc
    except (ValueError, TypeError) as exc:
        raise ALPSFormatError(path, f"malformed session file ({exc})") from exc


# --- autosave / recovery -----------------------------------------------------------------------
@dataclass(frozen=True)
class RecoveryEntry:
    """A recoverable session found by :meth:`RecoveryStore.entries`.

    Attributes
    ----------
    path
        The recovery file.
    uid
        :attr:`LayerSet.uid` of the session.
    source
        Radargram path of the session.
    n_layers
        Number of layers saved.
    saved_at
        POSIX time of the last autosave, s.
    session_path
        The session file the layers belong to (where they were loaded from or last saved), or
        None when they were never saved.
    session_saved_at
        POSIX time of the last change of ``session_path`` when the store was listed (None when
        there is no such file).
    """

    path: Path
    uid: str
    source: str
    n_layers: int
    saved_at: float
    session_path: Path | None = None
    session_saved_at: float | None = None

    @property
    def older_than_session(self) -> bool:
        """True when the session file was saved after this autosave: restoring the recovery
        would replace newer saved layers, so it must not happen without asking."""
        return self.session_saved_at is not None and self.session_saved_at > self.saved_at

    def describe(self) -> str:
        """One line for the restore offer: file, layers, time, and a warning when the saved
        session is newer."""
        when = time.strftime("%Y-%m-%d %H:%M:%S", time.localtime(self.saved_at))
        name = Path(self.source).name if self.source else f"session {self.uid[:8]}"
        text = f"{name}: {self.n_layers} layer(s), autosaved {when}"
        if self.older_than_session and self.session_path is not None:
            saved = time.strftime("%Y-%m-%d %H:%M:%S", time.localtime(self.session_saved_at))
            text += f" (OLDER than {self.session_path.name}, saved {saved})"
        return text


_RECOVERY_GROUP = "recovery"
"""Group of a recovery file with its attributes ``saved_at`` and ``session_path``."""

_RECOVERY_NAME = re.compile(r"^[0-9a-f]{32}" + re.escape(RECOVERY_SUFFIX) + "$")
"""Names the store gives its files (:meth:`RecoveryStore.path_for`); no other file is touched."""


class RecoveryStore:
    """Autosave files of open sessions in one folder, one file per layer set.

    The GUI saves into it on a timer and after each command, lists its entries after a crash
    to offer a restore, and discards a layer set's file after a clean save or exit.

    File names are a hash of the layer set's uid, made by the program: a uid read from a
    (possibly hostile) session file, such as ``../x`` or an absolute path, never leads a save
    or a discard outside the folder. Each file records when it was written and which session
    file its layers belong to, so that the newest state of a radargram wins and a recovery older
    than the saved session is flagged (:attr:`RecoveryEntry.older_than_session`).

    Parameters
    ----------
    directory
        Folder of the recovery files (created when missing).
    """

    def __init__(self, directory: str | os.PathLike[str]) -> None:
        self.directory = Path(directory)

    def path_for(self, uid: str) -> Path:
        """Recovery file of the layer set with ``uid`` (a hash of it, inside the folder)."""
        digest = hashlib.sha256(str(uid).encode("utf-8", "surrogatepass")).hexdigest()[:32]
        return self.directory / f"{digest}{RECOVERY_SUFFIX}"

    def save(self, layerset: LayerSet, session_path: str | os.PathLike[str] | None = None) -> Path:
        """Write (atomically) the recovery file of ``layerset``.

        Parameters
        ----------
        layerset
            The layers with unsaved edits.
        session_path
            The session file these layers belong to (loaded from or last saved to), if any.

        Raises
        ------
        ALPSWriteError
            The file could not be written (a full disk...); the previous recovery file of the
            layer set, if any, is left as it was.
        """
        path = self.path_for(layerset.uid)
        with create_file(path) as h5:
            write_session(h5, layerset)
            group = h5.create_group(_RECOVERY_GROUP)
            group.attrs["saved_at"] = time.time()
            group.attrs["session_path"] = "" if session_path is None else str(session_path)
        return path

    def _files(self) -> list[Path]:
        if not self.directory.is_dir():
            return []
        return [p for p in self.directory.iterdir() if _RECOVERY_NAME.match(p.name)]

    @staticmethod
    def _read_entry(path: Path) -> RecoveryEntry:
        with open_file(path) as h5:
            extra = h5[_RECOVERY_GROUP].attrs if _RECOVERY_GROUP in h5 else {}
            saved_at = float(extra.get("saved_at", path.stat().st_mtime))
            if not math.isfinite(saved_at):
                raise ValueError("saved_at is not a finite time")
            session = _text(extra.get("session_path", ""))
            session_path = Path(session) if session else None
            session_saved_at = None
            if session_path is not None and session_path.is_file():
                session_saved_at = session_path.stat().st_mtime
            return RecoveryEntry(
                path=path,
                uid=_text(h5.attrs["uid"]),
                source=_text(h5["radargram"].attrs["source"]),
                n_layers=len(h5["layers"].attrs["order"]),
                saved_at=saved_at,
                session_path=session_path,
                session_saved_at=session_saved_at,
            )

    def entries(self) -> list[RecoveryEntry]:
        """Readable recovery files, newest first, one per radargram: of several recovery files
        of one radargram (left by successive crashes) only the newest is listed. Unreadable
        files are left out."""
        found = []
        for path in self._files():
            try:
                found.append(self._read_entry(path))
            except (OSError, KeyError, ValueError, TypeError):
                continue
        found.sort(key=lambda e: e.saved_at, reverse=True)
        newest: dict[str, RecoveryEntry] = {}
        for entry in found:
            newest.setdefault(entry.source or entry.uid, entry)
        return list(newest.values())

    def load(self, entry: RecoveryEntry) -> LayerSet:
        """The layer set saved in ``entry``."""
        return load_session(entry.path)

    def discard(self, uid: str) -> None:
        """Delete the recovery file of ``uid`` (no error when there is none)."""
        self.path_for(uid).unlink(missing_ok=True)

    def discard_all(self) -> None:
        """Delete every recovery file of the store (and only those)."""
        for path in self._files():
            path.unlink(missing_ok=True)

    def __repr__(self) -> str:
        return f"RecoveryStore({str(self.directory)!r}, {len(self.entries())} entries)"
