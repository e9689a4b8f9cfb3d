"""The particle model, a field and a sweep from Python against `scatter`'s."""

import json

import numpy as np
import pytest

import snake_scatter as ss


def test_the_model_is_scatter_model_s(scatter, config_file, tmp_path):
    path = config_file({})
    code, stdout, stderr = scatter("model", "--config", path, "--eta-bins", 40,
                                   "--phi-bins", 25)
    assert code == 0, stderr
    theirs = json.loads(stdout)
    m = ss.model(path, eta_bins=40, phi_bins=25)
    for summary in (theirs, m.summary):
        summary.pop("seconds")
    assert m.summary == theirs
    assert m.omega_tau.shape == (25, 40) and m.pinned.shape == (25, 40)
    assert np.nanmax(m.omega_tau) == pytest.approx(theirs["omega_tau_max_rad"])
    assert m.eta_deg[0] == pytest.approx(-180 + 4.5) and m.phi_deg[-1] < 90
    allowed = np.isfinite(m.omega_tau) | m.pinned
    assert allowed.mean() == pytest.approx(theirs["allowed_fraction"])


FIELD = {
    "physics": {
        "posts": {
            "kind": "lattice", "symmetry": "square", "gap": 0.25, "radius": 0.0225,
            "angle": 0.0, "rows": 2, "columns": 3,
        }
    }
}


def test_a_field_is_scatter_field_s(scatter, config_file, tmp_path):
    path = config_file(ss.normalise(FIELD))
    out = tmp_path / "field"
    code, _, stderr = scatter("field", "--config", path, "--trials", 3, "--single-trials", 3,
                              "--seed", 2, "--out", out)
    assert code == 0, stderr
    theirs = json.loads((out / "field.json").read_text())
    f = ss.field(path, trials=3, seed=2, single_trials=3, progress=False)
    point = theirs["points"][0]
    assert f.point["statistics"] == point["statistics"]
    assert f.point["prediction"] == point["prediction"]
    assert f.single_post == theirs["single_post"]
    assert len(f.trials) == 3 and set(f.trials["outcome"]) <= {
        "crossed", "trapped", "escaped_sideways", "timed_out", "blew_up"}
    assert f.map.ndim == 2


def test_a_sweep_is_scatter_sweep_s(scatter, config_file, tmp_path):
    path = config_file({})
    out = tmp_path / "sweep"
    code, _, stderr = scatter("sweep", "--config", path, "--gaps", "6.9,12", "--trials", 4,
                              "--seed", 3, "--out", out)
    assert code == 0, stderr
    theirs = json.loads((out / "sweep.json").read_text())
    s = ss.sweep(path, gaps_cm=(6.9, 12), trials=4, seed=3, progress=False)
    assert len(s.points) == len(theirs["points"]) == 3
    for row, point in zip(s.points.itertuples(), theirs["points"]):
        theta = point["theta_70"]
        assert (row.theta_70_deg == pytest.approx(np.degrees(theta["value"]))
                if theta else np.isnan(row.theta_70_deg))
    (a, f, fit), = theirs["inverse_gap_fits"]
    assert s.fits[0]["fit"] == fit
    assert s.collapse == theirs["collapse"]
