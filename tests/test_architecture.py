"""The core packages never import Qt, the ALPS packages are layered (import-linter
contracts in pyproject.toml), no GUI module grows past 500 lines, and the command line imports
only what the command run uses."""

from __future__ import annotations

import shutil
import subprocess
import sys
from pathlib import Path

import pytest

REPO = Path(__file__).resolve().parents[1]


def test_core_is_free_of_qt() -> None:
    lint = shutil.which("lint-imports") or str(Path(sys.executable).with_name("lint-imports"))
    if not Path(lint).exists():
        pytest.fail("import-linter is part of the [test] extra and must be installed")
    result = subprocess.run(
        [lint, "--config", str(REPO / "pyproject.toml")],
        cwd=REPO,
        capture_output=True,
        text=True,
        check=False,
    )
    assert result.returncode == 0, result.stdout + result.stderr
    assert "Contracts: 3 kept, 0 broken" in result.stdout


def test_core_import_does_not_load_qt() -> None:
    code = (
        "import sys, alps_app.io, alps_app.processing, alps_app.picking, alps_app.cli,"
        " alps_app.synthetic, alps_app.atomic, alps_app.resources,"
        " rover_tools.terramechanics, rover_tools.simulation, rover_tools.idea;"
        " alps_app.cli.build_parser();"
        " bad=[m for m in ('PySide6','pyqtgraph','superqt') if m in sys.modules];"
        " print(bad); sys.exit(1 if bad else 0)"
    )
    result = subprocess.run(
        [sys.executable, "-c", code], capture_output=True, text=True, check=False
    )
    assert result.returncode == 0, result.stdout + result.stderr


def test_no_gui_module_is_over_500_lines():
    gui = REPO / "alps_app" / "gui"
    long = {
        str(p.relative_to(gui)): n
        for p in gui.rglob("*.py")
        if (n := len(p.read_text(encoding="utf-8").splitlines())) > 500
    }
    assert long == {}


@pytest.mark.parametrize(
    "parser", ["alps_app.cli:build_parser", "rover_tools.cli:build_parser"], ids=["alps", "rover"]
)
def test_command_line_help_imports_no_heavy_library(parser: str) -> None:
    module, function = parser.split(":")
    code = (
        f"import sys, {module}; {module}.{function}();"
        " heavy=('scipy.signal','numba','matplotlib','pandas','filterpy','PySide6');"
        " bad=[m for m in heavy if m in sys.modules]; print(bad); sys.exit(1 if bad else 0)"
    )
    result = subprocess.run(
        [sys.executable, "-c", code], capture_output=True, text=True, check=False
    )
    assert result.returncode == 0, result.stdout + result.stderr


def _modules_after(code: str) -> set[str]:
    """The modules a fresh interpreter holds after running ``code`` (which may sys.exit)."""
    script = (
        f"import sys\ntry:\n    {code}\nexcept SystemExit:\n    pass\n"
        "sys.stdout = sys.__stdout__\nprint('MODULES', ' '.join(sorted(sys.modules)))"
    )
    result = subprocess.run(
        [sys.executable, "-c", script], capture_output=True, text=True, check=False, cwd=REPO
    )
    line = next(x for x in result.stdout.splitlines() if x.startswith("MODULES "))
    return set(line.split()[1:])


def test_alps_cli_help_imports_no_command_module() -> None:
    loaded = _modules_after("from alps_app.cli import main; main(['--help'])")
    commands = {m for m in loaded if m.startswith("alps_app.cli.")}
    assert commands == set()
    assert "numpy" not in loaded


def test_info_of_an_hdf5_file_imports_only_its_reader(tmp_path: Path) -> None:
    from alps_app.io import write_radargram
    from alps_app.synthetic import synthetic_radargram

    path = tmp_path / "line.h5"
    write_radargram(path, synthetic_radargram(512, 40, seed=1)[0])
    loaded = _modules_after(f"from alps_app.cli import main; main(['info', {str(path)!r}])")
    assert "alps_app.io.hdf5" in loaded
    others = {"alps_app.cli.export", "alps_app.picking", "alps_app.io.dzt", "alps_app.io.matlab"}
    heavy = {"readgssi", "pandas", "scipy", "psygnal", "numba"}
    assert loaded & (others | heavy) == set()
