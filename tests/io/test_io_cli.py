"""``alps-cli info`` and ``alps-cli convert``."""

from __future__ import annotations

import json
import os
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

import alps_app.cli as cli
from alps_app.io import read_radargram, write_dzt


@pytest.fixture
def run(capsys):
    """Run the real ``alps-cli`` dispatcher in-process; return (code, out, err)."""

    def _run(*argv: str) -> tuple[int, str, str]:
        code = cli.main(list(argv))
        out, err = capsys.readouterr()
        return code, out, err

    return _run


@pytest.mark.shared
def test_info_json_on_the_impdar_file(run, shared_data):
    code, out, _ = run("info", str(shared_data / "impdar_gssi" / "test_gssi.DZT"), "--json")
    assert code == 0
    info = json.loads(out)
    assert info["n_samples"] == 2047 and info["n_traces"] == 345
    assert info["gps_fraction"] == pytest.approx(313 / 345)
    assert 47.6 < info["lat_min"] <= info["lat_max"] < 47.7
    assert -122.4 < info["lon_min"] <= info["lon_max"] < -122.2
    assert info["length_m"] == pytest.approx(0.0, abs=1.0)  # the receiver never moved
    assert info["header"]["rh_nsamp"] == 2048


def test_info_text_and_length(run, tmp_path, radargram):
    path = tmp_path / "line.DZT"
    write_dzt(path, radargram)
    code, out, _ = run("info", str(path))
    assert code == 0
    assert f"{radargram.n_samples} samples x {radargram.n_traces} traces" in out
    code, out, _ = run("info", str(path), "--json")
    # 0.01 deg of latitude plus 0.02 deg of longitude at 73.3 N on the WGS84 ellipsoid,
    # independent of the code: meridional radius M and prime-vertical radius N
    a, f, phi = 6_378_137.0, 1 / 298.257223563, np.radians(73.305)
    e2 = f * (2 - f)
    w = 1 - e2 * np.sin(phi) ** 2
    dlat = np.radians(0.01) * a * (1 - e2) / w**1.5
    dlon = np.radians(0.02) * a / np.sqrt(w) * np.cos(phi)
    assert json.loads(out)["length_m"] == pytest.approx(np.hypot(dlat, dlon), rel=2e-3)


@pytest.mark.parametrize("content", [b"", b"not a radargram" * 100])
def test_bad_input_is_one_line_and_exit_1(run, tmp_path, content):
    path = tmp_path / "bad.DZT"
    path.write_bytes(content)
    code, out, err = run("info", str(path))
    assert code == 1
    assert out == ""
    assert len(err.strip().splitlines()) == 1 and str(path) in err


@pytest.mark.parametrize("suffix", [".h5", ".mat", ".DZT"])
def test_convert_round_trip(run, tmp_path, radargram, suffix):
    src = tmp_path / "line.DZT"
    write_dzt(src, radargram, bits=16)
    dst = tmp_path / f"out{suffix}"
    code, _, _ = run("convert", str(src), str(dst))
    assert code == 0
    back = read_radargram(dst)
    np.testing.assert_array_equal(back.data, radargram.data)
    np.testing.assert_allclose(back.lat, radargram.lat, atol=1e-7)


def test_convert_refuses_amplitudes_that_do_not_fit(run, tmp_path, radargram):
    src = tmp_path / "line.DZT"
    write_dzt(src, radargram, bits=16)
    code, _, err = run("convert", str(src), str(tmp_path / "o.DZT"), "--bits", "8")
    assert code == 1 and "8-bit range" in err
    assert not (tmp_path / "o.DZT").exists()


def test_info_on_a_2_gb_dzt_reads_its_header_only(tmp_path, radargram_factory):
    """The file is sparse: reading its samples would take 2 GB (4 GB as float32) of memory."""
    rg = radargram_factory(n_samples=2047, n_traces=2, gps=False)
    path = tmp_path / "huge.DZT"
    write_dzt(path, rg)
    header = 1024
    n_scans = 2**31 // (2048 * 2)
    os.truncate(path, header + n_scans * 2048 * 2)
    if path.stat().st_blocks * 512 > 2**24:
        pytest.skip("the temporary folder does not hold sparse files")
    if not Path("/proc/self/status").is_file():
        pytest.skip("the peak memory of a process is read from /proc")
    # VmHWM: the peak resident memory of this program (ru_maxrss would count the test
    # process's memory, shared by the fork before the program starts)
    code = (
        "import sys\n"
        "from alps_app.cli import main\n"
        f"status = main(['info', {str(path)!r}, '--json'])\n"
        "peak = [l for l in open('/proc/self/status') if l.startswith('VmHWM:')]\n"
        "print(peak[0].split()[1], file=sys.stderr)\n"
        "sys.exit(status)\n"
    )
    env = {**os.environ, "PYTHONPATH": str(Path(__file__).resolve().parents[2])}
    done = subprocess.run(
        [sys.executable, "-c", code], capture_output=True, text=True, env=env, timeout=300
    )
    assert done.returncode == 0, done.stderr
    info = json.loads(done.stdout)
    assert (info["n_samples"], info["n_traces"]) == (2047, n_scans)
    peak_mb = int(done.stderr.split()[-1]) / 1024  # kB
    assert peak_mb < 600, f"alps-cli info held {peak_mb:.0f} MB for a 2 GB file"


def test_a_warning_is_one_line_naming_the_command_not_python_source(tmp_path, radargram_factory):
    """A damaged GPS record is ignored with a warning: one line ``alps-cli info: warning: ...``
    naming the file, not Python's module path, line number and repeated source line."""
    path = tmp_path / "line.DZT"
    write_dzt(path, radargram_factory(n_samples=64, n_traces=4, gps=False))
    path.with_suffix(".DZG").write_bytes(b"\x00\xff not a GPS record\n")
    env = {**os.environ, "PYTHONPATH": str(Path(__file__).resolve().parents[2])}
    done = subprocess.run(
        [sys.executable, "-c", "import sys; from alps_app.cli import main; sys.exit(main())"]
        + ["info", str(path)],
        capture_output=True,
        text=True,
        env=env,
        timeout=120,
    )
    assert done.returncode == 0, done.stderr
    lines = done.stderr.splitlines()
    assert any("line.DZG" in line and "GPS record ignored" in line for line in lines), lines
    assert lines and all(line.startswith("alps-cli info: warning: ") for line in lines), lines
    assert ".py:" not in done.stderr and "UserWarning" not in done.stderr
