"""The example in docs/examples runs, and prints `scatter`'s numbers for the same runs."""

import json
import pathlib
import subprocess
import sys

EXAMPLE = pathlib.Path(__file__).resolve().parents[2] / "docs" / "examples" / "theta.py"


def test_the_example_prints_the_cli_s_numbers(scatter):
    done = subprocess.run(
        [sys.executable, str(EXAMPLE), "--trials", "30", "--sweep-trials", "10", "--no-figure"],
        capture_output=True, text=True, check=True)
    lines = done.stdout.splitlines()
    code, stdout, _ = scatter("ensemble", "--trials", 30, "--seed", 1, "--noise-resamples", 10)
    assert code == 0
    assert lines[0].endswith(f"fingerprint {json.loads(stdout)['fingerprint']}")
    code, stdout, _ = scatter("sweep", "--trials", 10, "--seed", 1)
    fit = json.loads(stdout)["inverse_gap_fits"][0][2]
    assert lines[-1].startswith(f"D = {fit['d'] * 100:.3f} cm")
