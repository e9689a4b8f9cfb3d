"""Bad input raises ValueError with the message `scatter` prints, and nothing breaks."""

import json

import pytest

import snake_scatter as ss


def cli_message(scatter, *args):
    code, _, stderr = scatter(*args)
    assert code == 2
    return stderr.strip().splitlines()[-1]


@pytest.mark.parametrize(
    "config",
    [
        {"trials": "many"},
        {"physics": {"gait": {"frequency": -1}}},
        {"physics": {"posts": {"kind": "row", "count": 5, "gap": -0.1, "radius": 0.02}}},
        {"time_cap": 0.5},
        {"no_such_field": 1},
    ],
    ids=["type", "negative frequency", "negative gap", "time cap", "unknown field"],
)
def test_a_bad_config_raises_the_cli_s_message(scatter, config_file, config):
    path = config_file(config)
    line = cli_message(scatter, "ensemble", "--config", path, "--trials", 2)
    with pytest.raises(ValueError) as raised:
        ss.ensemble(path, trials=2, progress=False)
    # The command line adds where the value came from in front.
    assert line == f"error: reading {path}: {raised.value}" or line.endswith(str(raised.value))
    assert str(raised.value)


def test_bad_json_text_says_where():
    with pytest.raises(ValueError, match="line 1 column"):
        ss.trial('{"seed": 1,')


def test_out_of_range_arguments():
    with pytest.raises(ValueError, match="trials must be 1 to 10000000, got 0"):
        ss.ensemble(trials=0, progress=False)
    with pytest.raises(ValueError, match="threads must be at least 1"):
        ss.ensemble(trials=2, threads=0, progress=False)
    with pytest.raises(ValueError, match="eta_bins must be 4 to 4000, got 2"):
        ss.model(eta_bins=2)
    with pytest.raises(ValueError, match="must be a field"):
        ss.field({}, trials=2, progress=False)
    with pytest.raises(ValueError, match="trials must be 2 to 100000"):
        ss.sweep(trials=1)
    with pytest.raises(TypeError, match="config must be"):
        ss.trial(42)


def test_a_bad_marker_file_names_its_line(tmp_path):
    markers = tmp_path / "markers.csv"
    markers.write_text("t_s,m0_x_m,m0_z_m\n0,0,nope\n")
    with pytest.raises(ValueError, match="line 2"):
        ss.track(markers, posts=[(0, 0.5, 0.02)])


def test_the_package_keeps_working_after_an_error():
    with pytest.raises(ValueError):
        ss.trial({"physics": {"gait": {"amplitude": 99}}})
    assert json.loads(json.dumps(ss.normalise()))["trials"] == 200
    assert ss.trial(index=1).duration > 0


def test_whole_numbers_out_of_range_or_of_the_wrong_kind():
    with pytest.raises(ValueError, match="seed must be 0 to"):
        ss.ensemble(trials=2, seed=-1, progress=False)
    with pytest.raises(ValueError, match="trials must be 0 to"):
        ss.ensemble(trials=2**70, progress=False)
    with pytest.raises(TypeError, match="trials must be a whole number, got 2.5"):
        ss.ensemble(trials=2.5, progress=False)
    with pytest.raises(ValueError, match="threads must be at most 1024"):
        ss.ensemble(trials=2, threads=100_000, progress=False)
    with pytest.raises(ValueError, match="steps must be 0 to"):
        ss.Simulation().step(-5)
    with pytest.raises(ValueError, match="trap_cycles must be 1 to 1000, got 0"):
        ss.field({}, trap_cycles=0)


def test_a_start_that_is_not_finite_or_off_the_grid():
    with pytest.raises(ValueError, match="start must be finite"):
        ss.trial(start=(float("nan"), 0.0))
    with pytest.raises(ValueError, match="index 30 is outside a grid of 20 trials"):
        ss.trial({"placement": "grid", "trials": 20}, index=30)


def test_a_bad_sweep_point_is_refused_before_any_runs():
    ran = []
    with pytest.raises(ValueError, match="the sweep point at .* gap -3 cm"):
        ss.sweep(gaps_cm=(6.9, -3), trials=2, progress=lambda d, t: ran.append(d))
    assert ran == []
