"""``alps-cli quicklook`` and ``alps-cli process`` on the real GSSI file and the sample transect."""

from __future__ import annotations

import numpy as np
import pytest
from matplotlib.image import imread

from alps_app.cli import main
from alps_app.io.hdf5 import read_radargram_h5
from alps_app.resources import sample_data_path


@pytest.mark.shared
def test_quicklook_writes_full_colour_pngs_and_skips_unreadable_files(
    tmp_path, shared_data, capsys
):
    gssi = shared_data / "impdar_gssi" / "test_gssi.DZT"
    sample = sample_data_path() / "transect_001.DZT"
    bad = tmp_path / "broken.DZT"
    bad.write_bytes(b"not a radargram")
    out = tmp_path / "looks"
    assert main(["quicklook", str(gssi), str(bad), str(sample), "--out-dir", str(out)]) == 1
    err = capsys.readouterr().err
    assert "skipped" in err and "broken.DZT" in err
    assert sorted(p.name for p in out.iterdir()) == ["test_gssi.png", "transect_001.png"]
    for png in out.iterdir():
        image = imread(png)
        assert image.ndim == 3 and image.shape[2] in (3, 4)  # RGB(A), no palette
        grey = image[..., :3].reshape(-1, 3)
        assert len(np.unique(grey, axis=0)) > 256
        # the surface line is drawn in cyan over the grey radargram
        cyan = grey[:, 2] - grey[:, 0] > 0.4
        assert cyan.sum() > 100, (png.name, cyan.sum())


def test_quicklook_with_a_session_draws_its_layers(tmp_path, capsys):
    from alps_app.io import read_radargram
    from alps_app.picking.layers import Layer, LayerSet
    from alps_app.picking.session import save_session

    sample = sample_data_path() / "transect_001.DZT"
    rg = read_radargram(sample)
    red = Layer(1, np.full(rg.n_traces, 600), name="IRH 1", colour=(1.0, 0.0, 0.0))
    session = save_session(tmp_path / "s_layers.h5", LayerSet(radargram=rg, layers=[red]))
    out = tmp_path / "looks"
    assert main(["quicklook", str(sample), "--layers", str(session), "--out-dir", str(out)]) == 0
    image = imread(out / "transect_001.png")[..., :3]
    red_px = (image[..., 0] > 0.9) & (image[..., 1] < 0.2) & (image[..., 2] < 0.2)
    rows = np.flatnonzero(red_px.sum(axis=1) > image.shape[1] // 2)
    assert rows.size  # a red line across the picture


@pytest.mark.shared
def test_default_recipe_processes_the_real_200_mhz_file(tmp_path, shared_data, capsys):
    gssi = shared_data / "impdar_gssi" / "test_gssi.DZT"
    out = tmp_path / "x.h5"
    assert main(["process", str(gssi), "--recipe", "default", "--out", str(out)]) == 0
    err = capsys.readouterr().err
    assert "345 traces -> 50 traces" in err and "skipped distance_normalise" in err
    rg = read_radargram_h5(out)
    assert rg.n_traces == 50
    assert [s.name for s in rg.history][-1] == "stack"
