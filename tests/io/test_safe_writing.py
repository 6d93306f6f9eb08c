"""Saving that cannot crash the process, and temporaries that do not outlive their writer.

An HDF5 write that fails inside the HDF5 library (disk full, ``ulimit -f``) used to end the
process with a segmentation fault. Each writer here runs in a child process with a file-size
limit (RLIMIT_FSIZE) far below the size of the file: the child must see a typed
:class:`ALPSWriteError`, keep running, and leave the old file and the folder as they were.
"""

from __future__ import annotations

import os
import signal
import subprocess
import sys
import textwrap
import time
from pathlib import Path

import numpy as np
import pytest

from alps_app.atomic import atomic_target, atomic_targets, atomic_write, remove_stale_temporaries
from alps_app.errors import ALPSWriteError

REPO = Path(__file__).resolve().parents[2]

pytestmark = pytest.mark.skipif(sys.platform == "win32", reason="POSIX resource limits")

_WRITERS = {
    "radargram": """
        from alps_app.io.hdf5 import write_radargram_h5
        write = lambda path: write_radargram_h5(path, rg)
    """,
    "session": """
        from alps_app.picking.layers import LayerSet
        from alps_app.picking.session import save_session
        layerset = LayerSet(radargram=rg)
        write = lambda path: save_session(path, layerset, include_data=True)
    """,
    "rover log": """
        from rover_tools.logio import write_log
        from rover_tools.logs import RoverLog
        n = 100_000
        log = RoverLog(np.arange(n) / 10.0, rng.normal(size=n), rng.normal(size=(n, 4)),
                       rng.normal(size=(n, 4)))
        write = lambda path: write_log(path, log)
    """,
    "dzt": """
        from alps_app.io.dzt import write_dzt
        rg = Radargram(np.round(rg.data * 1000), 0.1)
        write = lambda path: write_dzt(path, rg)
    """,
}


def _run_limited(code: str, path: Path, limit_bytes: int) -> subprocess.CompletedProcess:
    script = (
        textwrap.dedent(
            """
        import resource, sys
        import numpy as np
        from alps_app.errors import ALPSWriteError
        from alps_app.io.radargram import Radargram
        rng = np.random.default_rng(0)
        rg = Radargram(rng.normal(size=(512, 1500)).astype(np.float32), 0.1)
        """
        )
        + textwrap.dedent(code)
        + textwrap.dedent(
            f"""
        resource.setrlimit(resource.RLIMIT_FSIZE, ({limit_bytes}, {limit_bytes}))
        try:
            write(sys.argv[1])
        except ALPSWriteError as exc:
            print("typed error:", exc)
        print("alive")
        """
        )
    )
    env = {**os.environ, "PYTHONPATH": str(REPO)}
    return subprocess.run(
        [sys.executable, "-c", script, str(path)],
        capture_output=True,
        text=True,
        timeout=120,
        env=env,
    )


@pytest.mark.parametrize("kind", sorted(_WRITERS))
def test_a_write_over_the_file_size_limit_is_a_typed_error_and_the_process_lives(tmp_path, kind):
    suffix = ".DZT" if kind == "dzt" else ".h5"
    path = tmp_path / f"out{suffix}"
    path.write_bytes(b"old content")
    done = _run_limited(_WRITERS[kind], path, limit_bytes=100_000)
    assert done.returncode == 0, (done.returncode, done.stderr[-2000:])
    assert "typed error:" in done.stdout and str(path) in done.stdout
    assert done.stdout.rstrip().endswith("alive")
    assert "Traceback" not in done.stderr
    assert path.read_bytes() == b"old content"
    assert sorted(p.name for p in tmp_path.iterdir()) == [path.name]


def test_the_same_write_without_the_limit_succeeds(tmp_path):
    """The limit, not the writer, makes the write above fail."""
    path = tmp_path / "out.h5"
    done = _run_limited(_WRITERS["session"], path, limit_bytes=1 << 34)
    assert done.returncode == 0, done.stderr
    assert "typed error" not in done.stdout
    from alps_app.picking.session import load_session

    assert load_session(path).require_radargram().data.shape == (512, 1500)


def test_a_temporary_of_a_killed_writer_is_removed_by_the_next_write_to_the_folder(tmp_path):
    code = textwrap.dedent(
        """
        import os, signal, sys
        from alps_app.atomic import atomic_target
        with atomic_target(sys.argv[1]) as tmp:
            tmp.write_bytes(b"x" * 100_000)
            os.kill(os.getpid(), signal.SIGKILL)
        """
    )
    env = {**os.environ, "PYTHONPATH": str(REPO)}
    done = subprocess.run(
        [sys.executable, "-c", code, str(tmp_path / "a.csv")], env=env, timeout=60
    )
    assert done.returncode == -signal.SIGKILL
    left = [p.name for p in tmp_path.iterdir()]
    assert len(left) == 1 and left[0].startswith(".a.csv.")  # what kill -9 leaves
    unrelated = tmp_path / ".notes.tmp"
    unrelated.write_text("not ours")
    atomic_write(tmp_path / "b.csv", lambda tmp: tmp.write_text("b"))
    assert sorted(p.name for p in tmp_path.iterdir()) == [".notes.tmp", "b.csv"]


def test_temporaries_of_running_writers_and_other_hosts_are_kept(tmp_path):
    with atomic_target(tmp_path / "a.csv") as tmp:
        tmp.write_text("being written")
        other_host = tmp_path / ".b.csv.abcdefgh.00000000-1.tmp.csv"
        other_host.write_text("another machine's writer")
        assert remove_stale_temporaries(tmp_path) == []
        assert tmp.exists() and other_host.exists()
    assert (tmp_path / "a.csv").read_text() == "being written"


def test_a_temporary_is_removed_when_the_writer_is_interrupted(tmp_path):
    path = tmp_path / "a.csv"
    with pytest.raises(KeyboardInterrupt), atomic_target(path) as tmp:
        tmp.write_text("half")
        raise KeyboardInterrupt
    assert list(tmp_path.iterdir()) == []


def test_an_os_error_of_the_writer_is_a_typed_error_naming_the_destination(tmp_path):
    path = tmp_path / "a.csv"

    def fail(tmp: Path) -> None:
        raise OSError(28, "No space left on device")

    with pytest.raises(ALPSWriteError, match="No space left") as info:
        atomic_write(path, fail)
    assert info.value.path == str(path)
    assert list(tmp_path.iterdir()) == []


def test_a_sidecar_left_unwritten_removes_the_old_one_and_a_written_one_replaces_it(tmp_path):
    main, side = tmp_path / "x.DZT", tmp_path / "x.DZG"
    main.write_text("old")
    side.write_text("old track")
    with atomic_targets(main, side) as (tmp_main, tmp_side):
        tmp_main.write_text("new")
        tmp_side.write_text("new track")
    assert (main.read_text(), side.read_text()) == ("new", "new track")
    with atomic_targets(main, side) as (tmp_main, _):
        tmp_main.write_text("newer, no track")
    assert main.read_text() == "newer, no track" and not side.exists()
    assert sorted(p.name for p in tmp_path.iterdir()) == ["x.DZT"]


def test_a_failed_pair_write_keeps_both_old_files(tmp_path):
    main, side = tmp_path / "x.DZT", tmp_path / "x.DZG"
    main.write_text("old")
    side.write_text("old track")
    with pytest.raises(RuntimeError), atomic_targets(main, side) as (tmp_main, _):
        tmp_main.write_text("new")
        raise RuntimeError("amplitudes out of range")
    assert (main.read_text(), side.read_text()) == ("old", "old track")
    assert np.array_equal(sorted(p.name for p in tmp_path.iterdir()), ["x.DZG", "x.DZT"])


def test_a_gps_less_radargram_written_over_a_positioned_dzt_does_not_inherit_its_track(
    tmp_path, radargram_factory
):
    from alps_app.io import read_radargram
    from alps_app.io.dzt import write_dzt

    path = tmp_path / "X.DZT"
    write_dzt(path, radargram_factory(gps=True))
    (tmp_path / "X.kml").write_text("<kml/>")
    assert read_radargram(path).has_gps and (tmp_path / "X.DZG").exists()
    with pytest.warns(UserWarning, match="no usable"):
        write_dzt(path, radargram_factory(gps=False))
        rg = read_radargram(path)
    assert not rg.has_gps
    assert sorted(p.name for p in tmp_path.iterdir()) == ["X.DZT"]
    write_dzt(path, radargram_factory(gps=True))  # and a track comes back with its DZT
    assert sorted(p.name for p in tmp_path.iterdir()) == ["X.DZG", "X.DZT"]
    assert read_radargram(path).has_gps


def test_temporaries_of_earlier_versions_are_removed_once_stale(tmp_path):
    # an earlier version named its temporaries ".NAME.RANDOM.tmp.SUFFIX", without the owner
    old = tmp_path / ".line_layers.h5.k3x_9q2a.tmp.h5"
    recent = tmp_path / ".a.csv.ab12cd34.tmp.csv"
    lookalikes = [tmp_path / ".notes.ab12cd34.tmp.txt", tmp_path / ".b.csv.short.tmp.csv"]
    for path in (old, recent, *lookalikes):
        path.write_bytes(b"x" * 1000)
    an_hour_ago = time.time() - 3600
    for path in (old, *lookalikes):
        os.utime(path, (an_hour_ago, an_hour_ago))
    atomic_write(tmp_path / "c.csv", lambda tmp: tmp.write_text("c"))
    left = sorted(p.name for p in tmp_path.iterdir())
    # the stale one goes; one written minutes ago may still be at work; a suffix that is not
    # the destination's, or no 8-character random part, is not ours
    assert left == sorted([recent.name, *(p.name for p in lookalikes), "c.csv"])
