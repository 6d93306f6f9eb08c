"""The core packages never import Qt, the ALPS packages are layered (import-linter
contracts in pyproject.toml), and no GUI module grows past 500 lines."""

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
