"""The child that walks foreign HDF5 files: silent, strict about its exit status, safe for user
scripts without a main guard, with a budget that grows with the file, and skippable for a file
the user trusts."""

from __future__ import annotations

import os
import subprocess
import sys
import textwrap
from pathlib import Path

import h5py
import numpy as np
import pytest

from alps_app import checked_hdf5
from alps_app.checked_hdf5 import DamagedFileError, create_file, open_file, probe, trust
from alps_app.cli import main as alps_cli

REPO = Path(__file__).resolve().parents[2]
ENV = {**os.environ, "PYTHONPATH": str(REPO)}


@pytest.mark.parametrize("content", [b"", b"\x89HDF\r\n\x1a\n" + b"\0" * 40, b"not hdf5 at all"])
def test_an_unreadable_foreign_file_is_reported_once_and_silently(tmp_path, content):
    path = tmp_path / "foreign.h5"
    path.write_bytes(content)
    code = textwrap.dedent(
        """
        import sys
        from alps_app.errors import ALPSFormatError
        from alps_app.io import read_radargram
        try:
            read_radargram(sys.argv[1])
        except ALPSFormatError as exc:
            print("refused:", exc)
        """
    )
    done = subprocess.run(
        [sys.executable, "-c", code, str(path)], capture_output=True, text=True, env=ENV
    )
    assert done.returncode == 0
    assert done.stderr == ""  # no "Process SpawnProcess-1: Traceback"
    assert done.stdout.count("refused:") == 1 and str(path) in done.stdout


def test_a_child_exiting_with_a_non_zero_status_is_a_failure(tmp_path, monkeypatch):
    path = tmp_path / "foreign.h5"
    with h5py.File(path, "w") as f:
        f["x"] = np.arange(4)
    monkeypatch.setattr(checked_hdf5, "_WALK", "import sys; sys.exit(1)")
    with pytest.raises(DamagedFileError, match="exit status 1"):
        probe(path)


def test_a_script_without_a_main_guard_runs_once(tmp_path):
    data = tmp_path / "foreign.h5"
    with h5py.File(data, "w") as f:
        f["x"] = np.arange(4)
    script = tmp_path / "unguarded.py"
    script.write_text(
        "import sys\n"
        "from alps_app.checked_hdf5 import open_file\n"
        "print('script ran')\n"
        f"with open_file({str(data)!r}) as f:\n"
        "    print(int(f['x'][3]))\n"
    )
    done = subprocess.run(
        [sys.executable, str(script)], capture_output=True, text=True, env=ENV, timeout=120
    )
    assert done.returncode == 0, done.stderr
    assert done.stdout.split() == ["script", "ran", "3"]


def test_a_large_valid_file_passes_though_its_walk_outlasts_one_step_budget(tmp_path):
    path = tmp_path / "many_objects.h5"
    with h5py.File(path, "w") as f:
        for g in range(40):
            group = f.create_group(f"g{g}")
            for d in range(100):
                group.create_dataset(f"d{d}", data=np.arange(8.0)).attrs["unit"] = "m"
    # 4,000 datasets; each step (100 objects, or one dataset read) gets 1 s: the whole walk is
    # allowed to take as long as it keeps making progress
    probe(path, timeout_s=1.0)


def test_a_sealed_file_edited_by_another_program_opens_when_trusted(tmp_path, monkeypatch):
    path = tmp_path / "session.h5"
    with create_file(path) as f:
        f["x"] = np.arange(4)
    with h5py.File(path, "a") as f:
        f.attrs["note"] = "added by the user"
    with pytest.raises(DamagedFileError, match="trust"):
        open_file(path)
    trust(path)
    with open_file(path) as f:
        assert f.attrs["note"] == "added by the user"
    with h5py.File(path, "a") as f:  # changed again: the trust ends
        f.attrs["note"] = "changed"
    with pytest.raises(DamagedFileError):
        open_file(path)
    monkeypatch.setenv("ALPS_TRUSTED_HDF5", str(path))
    with open_file(path) as f:
        assert f.attrs["note"] == "changed"


def test_alps_cli_trust_opens_an_edited_file(tmp_path, capsys):
    from alps_app.io.hdf5 import write_radargram_h5
    from alps_app.io.radargram import Radargram

    path = tmp_path / "rg.h5"
    write_radargram_h5(path, Radargram(np.ones((16, 8), np.float32), 0.1))
    with h5py.File(path, "a") as f:
        f.attrs["operator"] = "edited in HDFView"
    assert alps_cli(["info", str(path)]) == 1
    assert "trust" in capsys.readouterr().err
    assert alps_cli(["--trust", str(path), "info", str(path)]) == 0
    assert "16" in capsys.readouterr().out
