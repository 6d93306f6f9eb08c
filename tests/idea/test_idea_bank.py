"""Hypothesis banks: the shipped default against p_mult.mat, file round trip, bad files."""

from __future__ import annotations

import json

import numpy as np
import pytest
import scipy.io

from rover_tools.errors import LogFormatError, ParameterError
from rover_tools.idea.bank import HypothesisBank, default_bank, load_bank, save_bank


@pytest.mark.shared
def test_default_bank_is_the_published_one(frostyboy_dir):
    mat = scipy.io.loadmat(frostyboy_dir / "p_mult.mat", squeeze_me=True)
    bank = default_bank()
    np.testing.assert_array_equal(bank.phi, mat["p"][0])
    np.testing.assert_array_equal(bank.gamma, mat["p"][1:].T)
    assert bank.n_nominal == int(mat["J_nom"])


def test_default_bank_shape():
    bank = default_bank()
    assert (bank.size, bank.n_nominal, bank.n_immobilization) == (20, 11, 9)
    assert bank.source


def test_round_trip(tmp_path):
    bank = HypothesisBank(
        phi=[0.5, 0.9, 1.0],
        gamma=[[0.002, 0.1], [-0.003, 0.01], [-0.001, 0.02]],
        n_nominal=1,
        name="mine",
        fit_percent=[91.0, np.nan, 80.5],
    )
    back = load_bank(save_bank(tmp_path / "b.json", bank))
    np.testing.assert_array_equal(back.phi, bank.phi)
    np.testing.assert_array_equal(back.gamma, bank.gamma)
    np.testing.assert_array_equal(back.fit_percent, bank.fit_percent)
    assert (back.n_nominal, back.name) == (1, "mine")


def _hyp(group, phi=0.5):
    return {"group": group, "phi": phi, "gamma": [0.001, 0.1]}


@pytest.mark.parametrize(
    ("content", "reason"),
    [
        ("{not json", "not a JSON"),
        (json.dumps({"x": 1}), "malformed"),
        (json.dumps({"hypotheses": [_hyp("nominal"), _hyp("maybe")]}), "unknown hypothesis group"),
        (
            json.dumps({"hypotheses": [_hyp("immobilization"), _hyp("nominal")]}),
            "must come before",
        ),
        (json.dumps({"hypotheses": [_hyp("nominal")]}), "at least one"),
        (
            json.dumps({"hypotheses": [_hyp("nominal"), {**_hyp("immobilization"), "gamma": [1]}]}),
            "two coefficients",
        ),
        (json.dumps({"hypotheses": [_hyp("nominal"), _hyp("immobilization", "x")]}), "malformed"),
    ],
)
def test_malformed_bank(tmp_path, content, reason):
    path = tmp_path / "bank.json"
    path.write_text(content)
    with pytest.raises(LogFormatError, match=reason) as info:
        load_bank(path)
    assert info.value.path == str(path)


def test_missing_bank_and_bad_values(tmp_path):
    with pytest.raises(LogFormatError, match="no such"):
        load_bank(tmp_path / "absent.json")
    with pytest.raises(ParameterError):
        HypothesisBank(phi=[0.5, np.inf], gamma=[[0, 0], [0, 0]], n_nominal=1)
