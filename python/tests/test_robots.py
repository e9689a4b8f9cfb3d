"""Two robots meeting and crowds of them, from Python against `scatter pair`'s and `scatter
crowd`'s."""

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


def test_an_overtaking_is_scatter_pair_s(scatter, config_file, tmp_path):
    path = config_file({})
    out = tmp_path / "overtake"
    code, _, stderr = scatter("pair", "--config", path, "--beta", "0", "--other-frequency", 0.3,
                              "--trials", 2, "--seed", 2, "--out", out)
    assert code == 0, stderr
    theirs = json.loads((out / "pair.json").read_text())
    p = ss.pair(path, beta=0, trials=2, seed=2, other_frequency=0.3, progress=False)
    assert p.summary == theirs
    assert theirs["angles"][0]["setup"]["robot_1"]["gait"]["frequency"] == 0.3
    x0, x1, z0, z1 = p.map_extents[0.0]
    assert z1 - z0 > 3.0 and x1 - x0 == pytest.approx(z1 - z0)
    with pytest.raises(ValueError, match="overtaking"):
        ss.pair(beta=0, trials=2, progress=False)


def test_a_pair_of_two_bodies_is_scatter_pair_s(scatter, config_file, tmp_path):
    path = config_file({})
    out = tmp_path / "two-bodies"
    code, _, stderr = scatter("pair", "--config", path, "--beta", "90", "--other-body", "robot",
                              "--other-segments", 9, "--trials", 2, "--seed", 2, "--out", out)
    assert code == 0, stderr
    theirs = json.loads((out / "pair.json").read_text())
    p = ss.pair(path, beta=90, trials=2, seed=2, other_body="robot", other_segments=9,
                progress=False)
    assert p.summary == theirs
    robot_1 = theirs["angles"][0]["setup"]["robot_1"]
    assert robot_1["robot"]["joints"] == 8 and robot_1["gait"]["amplitude"] > 0.69
    with pytest.raises(ValueError, match="no body"):
        ss.pair(beta=90, trials=2, other_body="sand", progress=False)


def test_a_bad_angle_is_a_value_error():
    with pytest.raises(ValueError, match="beta"):
        ss.pair(beta=[5], trials=2, progress=False)
    with pytest.raises(ValueError, match="beta"):
        ss.pair(beta="sideways", trials=2, progress=False)


def test_a_crowd_study_is_scatter_crowd_s(scatter, config_file, tmp_path):
    path = config_file({})
    out = tmp_path / "crowd"
    code, _, stderr = scatter("crowd", "--config", path, "--robots", "3,6", "--runs", 2,
                              "--duration", 20, "--pair-trials", 2, "--seed", 2, "--out", out)
    assert code == 0, stderr
    theirs = json.loads((out / "crowd.json").read_text())
    c = ss.crowd(path, robots=[3, 6], runs=2, duration=20, pair_trials=2, seed=2,
                 progress=False)
    assert c.summary == theirs
    assert [d["robots"] for d in c.densities] == [3, 6]
    assert len(c.runs) == 4 and list(c.runs["run"]) == [0, 1, 0, 1]
    csv = (out / "crowd_runs.csv").read_text().splitlines()
    assert len(csv) == 5


def test_a_walled_crowd_among_posts_is_scatter_crowd_s(scatter, config_file, tmp_path):
    path = config_file({})
    out = tmp_path / "posts"
    code, _, stderr = scatter("crowd", "--config", path, "--robots", "3", "--runs", 1,
                              "--edges", "walled", "--side", 2.5, "--post-fraction", 0.03,
                              "--duration", 20, "--pair-trials", 0, "--seed", 4, "--out", out)
    assert code == 0, stderr
    theirs = json.loads((out / "crowd.json").read_text())
    c = ss.crowd(path, robots=[3], runs=1, edges="walled", side=2.5, post_fraction=0.03,
                 duration=20, pair_trials=0, seed=4, progress=False)
    assert c.summary == theirs
    assert c.densities[0]["posts"] == {"area_fraction": 0.03, "radius": 0.0225}
    assert "single_post" not in c.summary, "no dilute limit without pair trials"
    with pytest.raises(ValueError, match="post_trials"):
        ss.crowd(robots=[3], post_fraction=0.03, duration=5, post_trials=1, progress=False)


def test_a_periodic_crowd_among_posts_and_its_dilute_limit_are_scatter_crowd_s(
        scatter, config_file, tmp_path):
    path = config_file({})
    out = tmp_path / "periodic-posts"
    code, _, stderr = scatter("crowd", "--config", path, "--robots", "3", "--runs", 1,
                              "--side", 3.5, "--post-fraction", 0.02, "--duration", 20,
                              "--pair-trials", 2, "--post-trials", 6, "--seed", 4, "--out", out)
    assert code == 0, stderr
    theirs = json.loads((out / "crowd.json").read_text())
    c = ss.crowd(path, robots=[3], runs=1, side=3.5, post_fraction=0.02, duration=20,
                 pair_trials=2, post_trials=6, seed=4, progress=False)
    assert c.summary == theirs
    assert c.summary["single_post"]["width"] > 0
    crowd = c.densities[0]
    assert crowd["posts_per_m2"] > 0
    assert crowd["dilute_post_hits_per_metre"] >= 0


def test_a_floor_too_small_or_bad_edges_is_a_value_error():
    with pytest.raises(ValueError, match="periodic"):
        ss.crowd(robots=[3], side=2.0, duration=5, pair_trials=0, progress=False)
    with pytest.raises(ValueError, match="edges"):
        ss.crowd(robots=[3], edges="round", progress=False)


def test_a_crowd_of_two_bodies_is_scatter_crowd_s(scatter, config_file, tmp_path):
    path = config_file({})
    out = tmp_path / "bodies"
    code, _, stderr = scatter("crowd", "--config", path, "--robots", "4", "--runs", 1,
                              "--other-body", "robot", "--other-segments", 9,
                              "--other-share", 0.5, "--duration", 20, "--seed", 3,
                              "--out", out)
    assert code == 0, stderr
    theirs = json.loads((out / "crowd.json").read_text())
    c = ss.crowd(path, robots=[4], runs=1, other_body="robot", other_segments=9,
                 duration=20, seed=3, progress=False)
    assert c.summary == theirs
    kinds = c.densities[0]["by_gait"]
    assert [k["robots"] for k in kinds] == [2, 2]
    assert [k["robot"]["joints"] for k in kinds] == [12, 8]
    assert c.summary["pair_mean_square_theta"] == []
    with pytest.raises(ValueError, match="no body"):
        ss.crowd(robots=[3], other_body="sand", duration=5, progress=False)
    with pytest.raises(ValueError, match="second kind"):
        ss.crowd(robots=[3], other_segments=1, duration=5, progress=False)


def test_a_crowd_of_two_frequencies_is_scatter_crowd_s(scatter, config_file, tmp_path):
    path = config_file({})
    out = tmp_path / "frequencies"
    code, _, stderr = scatter("crowd", "--config", path, "--robots", "4", "--runs", 1,
                              "--other-frequency", 0.2, "--other-share", 0.5,
                              "--duration", 20, "--seed", 3, "--out", out)
    assert code == 0, stderr
    theirs = json.loads((out / "crowd.json").read_text())
    c = ss.crowd(path, robots=[4], runs=1, other_frequency=0.2, duration=20, seed=3,
                 progress=False)
    assert c.summary == theirs
    kinds = c.densities[0]["by_gait"]
    assert [k["gait"]["frequency"] for k in kinds] == [0.15, 0.2]
