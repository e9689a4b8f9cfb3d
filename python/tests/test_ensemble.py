"""An ensemble and a trial from Python against `scatter`'s for the same set-up."""

import json
import math

import numpy as np
import pandas
import pytest

import snake_scatter as ss

ROW = {"physics": {"posts": {"kind": "row", "count": 5, "gap": 0.069, "radius": 0.0225}}}
# A post that slides against floor friction and is tethered (docs/obstacles.md).
YIELDING = {"physics": {"give": {"mass": 0.2, "floor_friction": 0.3, "stiffness": 20,
                                 "damping": 0.5}}}


@pytest.mark.parametrize("config", [{}, ROW, YIELDING], ids=["single post", "row", "yielding"])
def test_fingerprint_and_summary_are_the_cli_s(scatter, config_file, tmp_path, config):
    path = config_file(config)
    out = tmp_path / "out"
    code, stdout, stderr = scatter("ensemble", "--config", path, "--trials", 8, "--seed", 3,
                                   "--noise-resamples", 10, "--out", out)
    assert code == 0, stderr
    theirs = json.loads((out / "summary.json").read_text())
    mine = ss.ensemble(path, trials=8, seed=3, threads=2, progress=False, noise_resamples=10)
    assert mine.fingerprint == theirs["fingerprint"]
    assert mine.summary == theirs
    # The table has trials.csv's columns and values (the file rounds to 4 or 5 decimals).
    text = {"failure": str, "interaction": str}
    csv = pandas.read_csv(out / "trials.csv", keep_default_na=False, na_values=[""], dtype=text)
    assert list(mine.trials.columns) == list(csv.columns)
    for name in csv.columns:
        if not pandas.api.types.is_numeric_dtype(mine.trials[name]):
            assert list(mine.trials[name]) == [str(v) for v in csv[name].fillna("")], name
        else:
            np.testing.assert_allclose(mine.trials[name].astype(float), csv[name].astype(float),
                                       atol=1e-4, err_msg=name)


def test_a_thread_count_changes_no_bit():
    one = ss.ensemble(trials=6, seed=5, threads=1, progress=False, noise_resamples=10)
    two = ss.ensemble(trials=6, seed=5, threads=2, progress=False, noise_resamples=10)
    assert one.fingerprint == two.fingerprint


def test_the_arrays_shapes_and_units():
    e = ss.ensemble(trials=10, seed=1, progress=False, noise_resamples=10)
    # 5 mm pixels over 1 m across and 2 m along the heading, rows along z.
    assert e.map.shape == (400, 200) and e.map.dtype == np.float64
    assert e.map_extent == pytest.approx((-0.5, 0.5, -0.6, 1.4))
    assert 0 <= e.map.min() and e.map.max() <= 1
    counted = e.trials[(e.trials["failure"] == "") & ~e.trials["unphysical"]]
    assert len(counted) == e.statistics["used"]
    # theta_deg is degrees of each trial's theta (rad), and the times are seconds.
    for row in e.trials.head(3).itertuples():
        alone = ss.trial(index=row.index, seed=1).measures
        assert row.theta_deg == pytest.approx(np.degrees(alone["theta"]), abs=1e-12)
        assert row.tau_max_s == alone["tau_max"] and row.t_transit_s == alone["t_transit"]
        assert row.start_x_m == row.start_x_m  # finite, in m
    assert np.all(np.abs(e.trials["start_x_m"]) < 0.5)
    t70 = e.statistics["theta_70"]
    assert t70["low"] <= t70["value"] <= t70["high"] < np.pi / 2


def test_a_trial_is_scatter_trial_s(scatter, config_file):
    path = config_file({})
    code, stdout, stderr = scatter("trial", "--config", path, "--index", 4, "--seed", 2)
    assert code == 0, stderr
    theirs = json.loads(stdout)
    mine = ss.trial(path, index=4, seed=2)
    path_theirs = np.array(theirs["record"].pop("path"), dtype=np.float32).astype(float)
    assert mine.document == theirs
    np.testing.assert_array_equal(mine.path, path_theirs)
    assert mine.path.shape[1] == 2
    assert mine.start == tuple(theirs["record"]["start"])
    assert mine.measures["theta"] == theirs["record"]["outcome"]["Ok"]["theta"]


def test_a_trial_from_an_explicit_start():
    t = ss.trial(start=(0.01, -0.3))
    assert t.start == (0.01, -0.3)
    np.testing.assert_allclose(t.path[0], (0.01, -0.3), atol=0.02)
    assert t.duration > 10 and math.isfinite(t.measures["theta"])


def test_progress_reaches_the_total():
    seen = []
    ss.ensemble(trials=5, progress=lambda done, total: seen.append((done, total)),
                noise_resamples=10)
    assert seen and seen[-1] == (5, 5)
    assert [d for d, _ in seen] == sorted(d for d, _ in seen)


def test_without_pandas_the_table_is_a_dict_of_arrays(monkeypatch):
    import builtins

    real = builtins.__import__

    def no_pandas(name, *args, **kwargs):
        if name == "pandas":
            raise ImportError("no pandas here")
        return real(name, *args, **kwargs)

    monkeypatch.setattr(builtins, "__import__", no_pandas)
    e = ss.ensemble(trials=3, progress=False, noise_resamples=10)
    assert isinstance(e.trials, dict)
    assert e.trials["theta_deg"].shape == (3,)
    assert e.trials["index"].dtype == np.int64
