"""Two robots meeting, from Python against `scatter pair`'s."""

import json

import numpy as np
import pytest

import snake_scatter as ss


def test_a_pair_study_is_scatter_pair_s(scatter, config_file, tmp_path):
    path = config_file({})
    out = tmp_path / "pair"
    code, _, stderr = scatter("pair", "--config", path, "--beta", "90,180", "--trials", 4,
                              "--seed", 2, "--out", out)
    assert code == 0, stderr
    theirs = json.loads((out / "pair.json").read_text())
    p = ss.pair(path, beta=[90, 180], trials=4, seed=2, progress=False)
    assert p.summary == theirs
    assert len(p.trials) == 8 and set(p.trials["beta_deg"]) == {90.0, 180.0}
    assert p.statistics(90)["met"] == theirs["angles"][0]["statistics"]["met"]
    assert set(p.maps) == {90.0, 180.0} and p.maps[90.0].shape == (240, 240)
    assert 0 < p.maps[90.0].max() <= 1 and not p.interrupted
    assert p.map_extent == pytest.approx((-1.2, 1.2, -1.2, 1.2))
    csv = (out / "pair_trials.csv").read_text().splitlines()
    assert len(csv) == 9
    theta = [float(line.split(",")[6]) for line in csv[1:]]
    assert np.allclose(theta, p.trials["theta0_deg"], atol=1e-4)


def test_a_bad_angle_is_a_value_error():
    with pytest.raises(ValueError, match="beta"):
        ss.pair(beta=[5], trials=2, progress=False)
    with pytest.raises(ValueError, match="beta"):
        ss.pair(beta="sideways", trials=2, progress=False)
