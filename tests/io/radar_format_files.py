"""Small files in the layouts of other radar systems, written from the format descriptions.

Each writer produces a file the way the recording system or program lays it out (see the
docstrings of the reader modules in :mod:`alps_app.io`), with values chosen so that tests can
derive the expected reading by hand.
"""

from __future__ import annotations

from pathlib import Path

import h5py
import numpy as np
import scipy.io

N_SAMPLES, N_TRACES = 24, 7


def amplitudes(n_samples: int = N_SAMPLES, n_traces: int = N_TRACES) -> np.ndarray:
    """Integer amplitudes ``100 * trace + sample`` (so a misplaced trace or sample shows)."""
    return (100 * np.arange(n_traces)[None, :] + np.arange(n_samples)[:, None]).astype(float)


def write_mala(folder: Path, suffix: str = ".rd3", cor: bool = True) -> Path:
    """``prof.rad`` (500 MHz sampling: 2 ns), ``prof.rd3``/``.rd7`` and a ``.cor`` with fixes
    at traces 2 and 6 (1-based): 70 N 40 W, then 70.0004 N 40.0008 W."""
    rad = folder / "prof.rad"
    rad.write_text(
        f"SAMPLES:{N_SAMPLES}\nFREQUENCY:500.0\nANTENNAS:250 MHz shielded\n"
        f"LAST TRACE:{N_TRACES}\nTIME INTERVAL: 0.5\nDISTANCE INTERVAL: 0.000000\n"
    )
    dtype = "<i2" if suffix == ".rd3" else "<i4"
    data = folder / f"prof{suffix}"
    amplitudes().T.astype(dtype).tofile(data)
    if cor:
        (folder / "prof.cor").write_text(
            "2\t2020-01-02\t10:00:00\t70.0000000\tN\t40.0000000\tW\t100.0\tM\t1.0\n"
            "6\t2020-01-02\t10:00:04\t70.0004000\tN\t40.0008000\tW\t104.0\tM\t1.0\n"
        )
    return data


def gga(lat: float, lon: float, hhmmss: str, alt: float) -> str:
    """A ``$GPGGA`` sentence (with checksum) at ``lat`` N / ``lon`` W."""
    from alps_app.io.nmea import nmea_checksum

    la = f"{int(lat):02d}{(lat - int(lat)) * 60:07.4f}"
    lo = f"{int(lon):03d}{(lon - int(lon)) * 60:07.4f}"
    body = f"GPGGA,{hhmmss},{la},N,{lo},W,1,08,0.9,{alt:.1f},M,0.0,M,,"
    return f"${body}*{nmea_checksum(body)}"


def write_pulseekko(folder: Path, gps: bool = True) -> Path:
    """``line.HD``/``line.DT1`` (100 ns window, time zero at point 5, positions 0, 0.5, ... m)
    and a ``.GPS`` with fixes at traces 2 and 4 (1-based)."""
    (folder / "line.HD").write_text(
        "1234\nData Collected with pE PRO\n2021-03-04\n"
        f"NUMBER OF TRACES   = {N_TRACES}\nNUMBER OF PTS/TRC  = {N_SAMPLES}\n"
        "TIMEZERO AT POINT  = 5\nTOTAL TIME WINDOW  = 100.000\nSTEP SIZE USED     = 0.5\n"
        "POSITION UNITS     = m\nNOMINAL FREQUENCY  = 250.00\nANTENNA SEPARATION = 0.38\n"
    )
    records = []
    for j, trace in enumerate(amplitudes().T):
        words = np.zeros(25, "<f4")
        words[[0, 1, 2, 5, 6, 23]] = [j + 1, 0.5 * j, N_SAMPLES, 2, 100.0, 3600.0 + j]
        records.append(words.tobytes() + b" " * 28 + trace.astype("<i2").tobytes())
    (folder / "line.DT1").write_bytes(b"".join(records))
    if gps:
        (folder / "line.GPS").write_text(
            "Trace #2 at position 0.5\n"
            + gga(45.5, 73.25, "120000.00", 50.0)
            + "\nTrace #4 at position 1.5\n"
            + gga(45.5010, 73.2530, "120002.00", 52.0)
            + "\n"
        )
    return folder / "line.DT1"


def _cluster(name: str, values: dict[str, object]) -> str:
    body = "".join(
        f"<String>\r\n<Name>{k}</Name>\r\n<Val>{v}</Val>\r\n</String>\r\n"
        for k, v in values.items()
    )
    return (
        f"<Cluster>\r\n<Name>{name}</Name>\r\n<NumElts>{len(values)}</NumElts>\r\n{body}</Cluster>"
    )


def write_bsi(path: Path, *, new_names: bool = False, gps_lines: tuple[bool, ...] = (True, False)):
    """A BSI file with one line per entry of ``gps_lines`` (False: a line without fixes), 3
    traces each at 250 MHz, trigger 40 ns after the first sample, on 7/14/2018.

    ``new_names`` uses the attribute names of newer IceRadar files (``DigitizerMetaData_xml``,
    ``GPSData_xml``, signed ``Lat``/``Long``)."""
    digitizer = _cluster(
        "Digitizer MetaData",
        {" Sample Rate": "250000000.0", "relativeInitialX": "-4.0E-8", "Stacking": "64"},
    )
    with h5py.File(path, "w") as f:
        for k, with_gps in enumerate(gps_lines):
            for m in range(3):
                group = f.create_group(f"line_{k}/location_{m}/datacapture_0")
                echogram = group.create_dataset("echogram_0", data=amplitudes(N_SAMPLES, 3)[:, m])
                minutes = 43.5 + 0.001 * m
                if new_names:
                    fix = {"Lat": f"{6000 + minutes:.5f}", "Long": f"-{13800 + minutes:.5f}"}
                    names = ("DigitizerMetaData_xml", "GPSData_xml")
                else:
                    fix = {"Lat_N": f"{6000 + minutes:.5f}", "Long_ W": f"{13800 + minutes:.5f}"}
                    names = ("Digitizer-MetaData_xml", "GPS Cluster- MetaData_xml")
                gps = {
                    "GPS_timestamp_UTC": f"{222448.6 + m:.1f}",
                    **fix,
                    "Alt_asl_m": f"{1300 + m}",
                    "GPS Fix valid": "1" if with_gps else "0",
                }
                echogram.attrs[names[0]] = digitizer
                echogram.attrs[names[1]] = _cluster("GPS Cluster", gps)
            location0 = f[f"line_{k}/location_0"]
            h5py.h5g.open(location0.id, b".").set_comment(
                b".", b"location_0[delimiter][delimiter]7/14/2018 3:25:10 PM"
            )
    return path


def cresis_variables() -> dict[str, np.ndarray]:
    """CReSIS echogram variables: 0.1 ns samples starting 1 ns before time zero, surface at
    2 ns (row 30) on every trace but the last."""
    time = (np.arange(N_SAMPLES) * 0.1e-9 - 1e-9)[:, None]
    surface = np.full((1, N_TRACES), 2e-9)
    surface[0, -1] = np.nan
    return {
        "Data": amplitudes(),
        "Time": time,
        "Latitude": np.linspace(-75, -75.01, N_TRACES)[None, :],
        "Longitude": np.linspace(120, 120.02, N_TRACES)[None, :],
        "Elevation": np.linspace(3000, 3006, N_TRACES)[None, :],
        "GPS_time": (1.5e9 + np.arange(N_TRACES))[None, :],
        "Surface": surface,
    }


def write_mat73(path: Path, variables: dict[str, np.ndarray]) -> Path:
    """A MATLAB v7.3 file: a 512-byte user block with the MATLAB header, then HDF5 datasets
    stored transposed (MATLAB is column-major) with a ``MATLAB_class`` attribute."""
    with h5py.File(path, "w", userblock_size=512) as f:
        for name, value in variables.items():
            f.create_dataset(name, data=np.asarray(value, dtype=float).T)
            f[name].attrs["MATLAB_class"] = np.bytes_("double")
    with open(path, "r+b") as fh:
        fh.write(b"MATLAB 7.3 MAT-file, Platform: GLNXA64, HDF5 schema 1.00 .")
    return path


def impdar_variables(n_samples: int = N_SAMPLES, n_traces: int = N_TRACES) -> dict[str, object]:
    """The variables ``RadarData.save`` of ImpDAR writes, for a 0.5 ns, 7-trace profile."""
    return {
        "data": amplitudes(n_samples, n_traces),
        "dt": np.array([[0.5e-9]]),
        "snum": np.array([[n_samples]]),
        "tnum": np.array([[n_traces]]),
        "trace_num": np.arange(1, n_traces + 1)[None, :],
        "travel_time": (np.arange(n_samples) * 0.5e-3)[:, None],
        "lat": np.linspace(-89.9, -89.8, n_traces)[None, :],
        "long": np.linspace(10.0, 10.5, n_traces)[None, :],
        "elev": np.full((1, n_traces), 2800.0),
        "dist": np.linspace(0, 11.1, n_traces)[None, :],
        "chan": np.array([[0]]),
        "decday": np.zeros((1, n_traces)),
        "trig": np.zeros((1, n_traces)),
        "trig_level": np.zeros((1, n_traces)),
        "pressure": np.zeros((1, n_traces)),
        "x_coord": np.zeros((1, n_traces)),
        "y_coord": np.zeros((1, n_traces)),
        "trace_int": np.ones((1, n_traces)),
    }


IMPDAR_PICK_ROWS = np.array(
    [[5, 5, 6, np.nan, 6, 7, 7], [15, 16, 16, 17, 17, 18, np.nan]], dtype=float
)
"""``samp2`` of :func:`write_impdar`: two picks, numbered 3 and 8, with a gap each."""


def write_impdar(path: Path, picks: bool = True) -> Path:
    """An ImpDAR ``.mat`` (MATLAB v5 via savemat, as ImpDAR saves) with a ``picks`` struct."""
    variables = impdar_variables()
    if picks:
        rows = IMPDAR_PICK_ROWS
        variables["picks"] = {
            "samp1": rows - 2,
            "samp2": rows,
            "samp3": rows + 2,
            "time": np.zeros_like(rows),
            "power": np.ones_like(rows),
            "picknums": np.array([3.0, 8.0]),
            "lasttrace": {"snum": np.array([-9999, -9999]), "tnum": np.array([0, 0])},
            "lt": 0,
            "pickparams": {"freq": 4.0, "polarity": 1, "dt": 0.5e-9},
        }
    scipy.io.savemat(path, variables)
    return path


def write_gprmax(path: Path) -> Path:
    """A merged gprMax B-scan: 2 receivers, components Ez and Hy, dt = 2 ps."""
    with h5py.File(path, "w") as f:
        f.attrs["gprMax"] = "3.1.4"
        f.attrs["Title"] = "test"
        f.attrs["Iterations"] = N_SAMPLES
        f.attrs["dt"] = 2e-12
        f.attrs["nrx"] = 2
        for r in (1, 2):
            rx = f.create_group(f"rxs/rx{r}")
            rx.attrs["Position"] = np.array([0.1 * r, 0.2, 0.0])
            rx["Ez"] = (r * amplitudes()).astype(np.float32)
            rx["Hy"] = (-amplitudes()).astype(np.float32)
    return path
