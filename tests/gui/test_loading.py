"""The GUI's file loading warms the tracer's compiled kernels before the first click."""

from __future__ import annotations

import subprocess
import sys

from alps_app.gui import loading

WARM_UP_IN_FRESH_PROCESS = """
from alps_app.picking import _asdf_kernels as kernels, tracer
passes = (kernels.forward_pass, kernels.backward_pass)
assert not any(k.signatures for k in passes), "kernels compiled before warm_up"
tracer.warm_up()
assert all(k.signatures for k in passes), "warm_up left a pass kernel uncompiled"
"""


def test_warm_up_compiles_both_pass_kernels_in_a_fresh_process():
    done = subprocess.run(
        [sys.executable, "-c", WARM_UP_IN_FRESH_PROCESS], capture_output=True, text=True
    )
    assert done.returncode == 0, done.stderr


def test_loading_a_file_warms_the_tracer(transect, monkeypatch):
    calls = []
    monkeypatch.setattr(loading, "warm_up", lambda: calls.append("warm"))
    rg, layerset, source = loading.load_file_with_layers(transect[0])
    assert calls == ["warm"]
    assert rg.n_traces == layerset.n_traces and source is None
