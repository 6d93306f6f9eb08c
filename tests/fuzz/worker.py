"""The process that runs fuzz cases for :mod:`tests.fuzz.harness` (one JSON line per case).

A case writes its files into a fresh folder, then either reads one of them with a reader of
the project or runs a command-line verb, and reports ``ok`` (success or a typed error),
``traceback`` (any other exception, or a traceback printed on standard error), ``hang`` (the
alarm fired), ``changed`` (an input file differs afterwards) or, for a case marked
``must_read``, ``refused`` (a typed error where the file must be read). A crash of the process is
seen by the parent as a signal exit.
"""

from __future__ import annotations

import base64
import contextlib
import io
import json
import os
import signal
import sys
import tempfile
import traceback
import warnings
from pathlib import Path

CASE_TIMEOUT_S = 8
"""Alarm of one case in the worker, s (the parent waits a little longer)."""


class _Hang(BaseException):
    pass


def _alarm(_signum, _frame):
    raise _Hang


def _readers():
    from alps_app.io import read_gps, read_radargram
    from alps_app.io.formats import read_radargram_and_format
    from alps_app.picking.session import load_session
    from alps_app.processing import load_recipe
    from rover_tools.idea.bank import load_bank
    from rover_tools.logio import read_log
    from rover_tools.simulation.scenario import load_scenario
    from rover_tools.terramechanics import load_terrain
    from rover_tools.wheel_design.rovers import load_rover

    return {
        "radargram": read_radargram,
        "radargram header": lambda path: read_radargram_and_format(path, header_only=True),
        "gps": read_gps,
        "session": load_session,
        "recipe": load_recipe,
        "bank": load_bank,
        "log": read_log,
        "scenario": load_scenario,
        "terrain": load_terrain,
        "rover": load_rover,
    }


def _typed_errors():
    from alps_app.errors import ALPSError
    from rover_tools.errors import RoverToolsError

    return (ALPSError, RoverToolsError)


def run_case(case: dict, readers: dict, typed: tuple) -> dict:
    with tempfile.TemporaryDirectory(prefix="alps-fuzz-") as tmp:
        folder = Path(tmp)
        for name, data in case.get("files", {}).items():
            (folder / name).write_bytes(base64.b64decode(data))
        before = {p.name: p.read_bytes() for p in folder.iterdir()}
        out, err = io.StringIO(), io.StringIO()
        outcome, detail = "ok", ""
        old = os.getcwd()
        signal.alarm(CASE_TIMEOUT_S)
        try:
            os.chdir(folder)
            with (
                contextlib.redirect_stdout(out),
                contextlib.redirect_stderr(err),
                warnings.catch_warnings(),
            ):
                warnings.simplefilter("ignore")
                if case["kind"] == "read":
                    readers[case["reader"]](folder / case["target"])
                else:
                    _run_cli(case["prog"], case["argv"])
        except typed as exc:
            if case.get("must_read"):  # a file every reader must accept
                outcome, detail = "refused", str(exc)
        except SystemExit as stop:
            if stop.code not in (0, 1, 2, None, 130):
                outcome, detail = "traceback", f"exit code {stop.code!r}"
        except _Hang:
            outcome, detail = "hang", f"no answer in {CASE_TIMEOUT_S} s"
        except BaseException:  # noqa: BLE001 - the point: anything else is a finding
            outcome, detail = "traceback", traceback.format_exc(limit=8)
        finally:
            signal.alarm(0)
            os.chdir(old)
        if outcome == "ok" and "Traceback" in err.getvalue():
            outcome, detail = "traceback", err.getvalue()[-2000:]
        if outcome == "ok":
            for name, data in before.items():
                path = folder / name
                if not path.exists() or path.read_bytes() != data:
                    outcome, detail = "changed", f"input {name} was changed or removed"
                    break
        return {"outcome": outcome, "detail": detail}


def _run_cli(prog: str, argv: list[str]) -> None:
    if prog == "alps-cli":
        from alps_app.cli import main
    else:
        from rover_tools.cli import main
    code = main(argv)
    if code not in (0, 1, 130):
        raise SystemExit(code)


def main() -> None:
    signal.signal(signal.SIGALRM, _alarm)
    readers, typed = _readers(), _typed_errors()
    channel = sys.stdout
    channel.write("ready\n")  # imports done: the parent's case timeout starts counting now
    channel.flush()
    for line in sys.stdin:
        result = run_case(json.loads(line), readers, typed)
        channel.write(json.dumps(result) + "\n")
        channel.flush()


if __name__ == "__main__":
    main()
