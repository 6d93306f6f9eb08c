"""Rover log I/O: round trips through CSV and HDF5, the FrostyBoy reader, malformed files."""

from __future__ import annotations

import csv
import json

import h5py
import numpy as np
import pytest
import scipy.io

from rover_tools.errors import LogFormatError
from rover_tools.logio import read_log, write_log
from rover_tools.logs import RoverLog


def _log(n: int = 25) -> RoverLog:
    rng = np.random.default_rng(7)
    slip = rng.uniform(-0.2, 1.0, (n, 4))
    slip[n // 2, 2] = np.nan
    return RoverLog(
        t=np.arange(n) * 0.1,
        v_x=rng.normal(1.0, 0.3, n),
        wheel_speed=rng.normal(6.0, 1.0, (n, 4)),
        torque=rng.normal(30.0, 10.0, (n, 4)),
        slip=slip,
        distance=np.cumsum(rng.uniform(0, 0.2, n)),
        channels={"pitch": rng.normal(0, 2, n), "k_fl": rng.uniform(10, 90, n)},
        events={"start": 5, "stop": 20},
        source="unit-test log",
    )


def _assert_same(a: RoverLog, b: RoverLog) -> None:
    for name in a.column_names():
        np.testing.assert_allclose(a.column(name), b.column(name), rtol=1e-11, atol=1e-12)
    assert list(a.channels) == list(b.channels)
    assert a.events == b.events


@pytest.mark.parametrize("suffix", [".csv", ".h5", ".hdf5"])
def test_round_trip(tmp_path, suffix):
    log = _log()
    path = write_log(tmp_path / f"run{suffix}", log)
    back = read_log(path)
    _assert_same(log, back)
    assert back.source == "unit-test log"
    assert not list(tmp_path.glob(".*")), "the temporary file of the atomic write is left over"


def test_csv_layout_is_documented_form(tmp_path):
    """A plain header row first (what pandas.read_csv expects), the metadata in a sidecar."""
    path = write_log(tmp_path / "run.csv", _log(3))
    lines = path.read_text().splitlines()
    assert lines[0].split(",")[:7] == ["t", "v_X", "dist", "wfl", "wfr", "wrl", "wrr"]
    assert len(lines) == 1 + 3 and not any(line.startswith("#") for line in lines)
    sidecar = json.loads((tmp_path / "run.csv.json").read_text(encoding="utf-8"))
    assert sidecar == {"source": "unit-test log", "events": {"start": 5, "stop": 20}}
    rows = list(csv.DictReader(path.open(encoding="utf-8")))
    assert len(rows) == 3 and float(rows[1]["t"]) == pytest.approx(0.1)


def test_old_csv_with_comment_lines_still_reads(tmp_path):
    path = write_log(tmp_path / "run.csv", _log(3))
    (tmp_path / "run.csv.json").unlink()
    text = path.read_text(encoding="utf-8")
    path.write_text("# source: old writer\n# event stop=2\n" + text, encoding="utf-8")
    log = read_log(path)
    assert (log.source, log.events) == ("old writer", {"stop": 2})


def test_a_damaged_sidecar_is_named(tmp_path):
    path = write_log(tmp_path / "run.csv", _log(3))
    (tmp_path / "run.csv.json").write_text("{not json", encoding="utf-8")
    with pytest.raises(LogFormatError, match=r"run\.csv\.json"):
        read_log(path)


def test_minimal_handwritten_csv(tmp_path):
    path = tmp_path / "hand.csv"
    path.write_text(
        "# a comment that is ignored\n# event stop=1\n"
        "t,v_X,wfl,wfr,wrl,wrr,T_fl,T_fr,T_rl,T_rr\n"
        "0,0.5,1,2,3,4,10,20,30,40\n0.1,0.6,1,2,3,4,10,20,30,41\n"
    )
    log = read_log(path)
    assert log.n_samples == 2
    np.testing.assert_array_equal(log.torque[1], [10, 20, 30, 41])
    assert np.isnan(log.slip).all() and np.isnan(log.distance).all()
    assert log.events == {"stop": 1}


def test_frostyboy_event_annotations_become_zero_based(tmp_path):
    n = 6
    fields = {name: np.linspace(0, 1, n) for name in ("t", "v_X", "dist")}
    for w in ("fl", "fr", "rl", "rr"):
        fields[f"w{w}"] = np.full(n, 2.0)
        fields[f"T_{w}"] = np.full(n, 3.0)
        fields[f"slip_{w}"] = np.full(n, 50.0)
    fields["filename"] = "not a channel"
    path = tmp_path / "event.mat"
    scipy.io.savemat(path, {"e": fields, "start": 2, "stop": 6, "detect_imm": 3})
    log = read_log(path)
    assert log.events == {"start": 1, "stop": 5, "detect_imm": 2}
    np.testing.assert_allclose(log.slip, 0.5)
    assert "filename" not in log.channels


@pytest.mark.shared
def test_real_frostyboy_event(frostyboy_dir):
    raw = scipy.io.loadmat(frostyboy_dir / "event_1_7.mat", squeeze_me=True, struct_as_record=False)
    log = read_log(frostyboy_dir / "event_1_7.mat")
    assert log.events["start"] == int(raw["start"]) - 1
    assert log.events["stop"] == int(raw["stop"]) - 1
    np.testing.assert_array_equal(log.wheel_speed[:, 3], raw["e"].wrr)
    np.testing.assert_array_equal(log.torque[:, 0], raw["e"].T_fl)
    np.testing.assert_allclose(log.slip[:, 1], raw["e"].slip_fr / 100)
    np.testing.assert_array_equal(log.channels["pitch"], raw["e"].pitch)


HEADER = "t,v_X,wfl,wfr,wrl,wrr,T_fl,T_fr,T_rl,T_rr\n"
ROW = "0,0.5,1,2,3,4,10,20,30,40\n"


@pytest.mark.parametrize(
    ("text", "reason"),
    [
        ("", "no header"),
        ("t,v_X,wfl\n0,1,2\n", "missing column"),
        (HEADER + ROW + "0.1,0.5,1,2\n", "malformed data row"),
        (HEADER + "0,0.5,1,2,3,4,10,20,30,abc\n", "malformed data row"),
        ("# event start=x\n" + HEADER + ROW, "not an integer"),
        ("# event start\n" + HEADER + ROW, "NAME=INDEX"),
        ("# event stop=9\n" + HEADER + ROW, "outside"),
        (HEADER, "no samples"),
        ("t,t,v_X\n", "duplicate"),
        (HEADER + "nan,0.5,1,2,3,4,10,20,30,40\n", "non-finite"),
        (HEADER + ROW + "0.1,nan,1,2,3,4,10,20,30,40\n", "'v_X' .*sample 1"),
        (HEADER + ROW + "0.1,0.5,1,2,inf,4,10,20,30,40\n", "'wrl' .*sample 1"),
        (HEADER + "0,0.5,1,2,3,4,nan,20,30,40\n", "'T_fl' .*sample 0"),
    ],
)
def test_malformed_csv(tmp_path, text, reason):
    path = tmp_path / "bad.csv"
    path.write_text(text)
    with pytest.raises(LogFormatError, match=reason) as info:
        read_log(path)
    assert info.value.path == str(path)


def test_missing_and_unknown_files(tmp_path):
    with pytest.raises(LogFormatError, match="no such file"):
        read_log(tmp_path / "absent.csv")
    (tmp_path / "x.txt").write_text("1")
    with pytest.raises(LogFormatError, match="unknown log format"):
        read_log(tmp_path / "x.txt")
    with pytest.raises(LogFormatError, match="unknown log format"):
        write_log(tmp_path / "x.json", _log())


def test_malformed_binary_files(tmp_path):
    (tmp_path / "junk.h5").write_bytes(b"not hdf5 at all")
    with pytest.raises(LogFormatError, match="junk.h5"):
        read_log(tmp_path / "junk.h5")
    (tmp_path / "junk.mat").write_bytes(b"not matlab")
    with pytest.raises(LogFormatError, match="junk.mat"):
        read_log(tmp_path / "junk.mat")
    scipy.io.savemat(tmp_path / "other.mat", {"x": np.ones(3)})
    with pytest.raises(LogFormatError, match="struct 'e'"):
        read_log(tmp_path / "other.mat")
    with h5py.File(tmp_path / "short.h5", "w") as fh:
        fh["t"] = np.arange(3.0)
        fh["v_X"] = np.arange(2.0)
    with pytest.raises(LogFormatError, match="missing column"):
        read_log(tmp_path / "short.h5")


def test_a_csv_log_and_its_sidecar_are_written_as_a_pair(tmp_path, monkeypatch):
    # a log that cannot be written (a full disk, a file-size limit) must not leave the sidecar
    # of the new log beside the old one, nor a sidecar without a log
    old = RoverLog(**{k: getattr(_log(), k) for k in ("t", "v_x", "wheel_speed", "torque")})
    old.source = "the recorded run"
    path = write_log(tmp_path / "run.csv", old)
    before = (path.read_bytes(), (tmp_path / "run.csv.json").read_bytes())

    def full_disk(tmp, log):
        tmp.write_text("t,v_X\n0,")
        raise OSError(27, "File too large")

    monkeypatch.setattr("rover_tools.logio._write_csv", full_disk)
    new = _log()
    new.source = "a simulation"
    for target in (path, tmp_path / "new.csv"):
        with pytest.raises(OSError, match="too large"):
            write_log(target, new)
    assert (path.read_bytes(), (tmp_path / "run.csv.json").read_bytes()) == before
    assert sorted(p.name for p in tmp_path.iterdir()) == ["run.csv", "run.csv.json"]


def test_failed_write_keeps_old_file(tmp_path):
    path = write_log(tmp_path / "run.csv", _log())
    before = path.read_bytes()

    class Broken(RoverLog):
        def column_names(self):
            raise RuntimeError("boom")

    broken = Broken(**{k: getattr(_log(), k) for k in ("t", "v_x", "wheel_speed", "torque")})
    with pytest.raises(RuntimeError):
        write_log(path, broken)
    assert path.read_bytes() == before
    assert not list(tmp_path.glob(".*"))
