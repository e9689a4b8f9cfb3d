"""Shared by the tests: the `scatter` binary they compare against ($SCATTER_BIN, which
scripts/test sets to the one `cargo test` built) and small configurations."""

import json
import os
import subprocess

import pytest

@pytest.fixture(scope="session")
def scatter():
    """Runs `scatter ARGS...`; returns (exit code, stdout, stderr)."""
    binary = os.environ.get("SCATTER_BIN")
    if not binary or not os.access(binary, os.X_OK):
        pytest.fail("set SCATTER_BIN to a built scatter (scripts/test does)")

    def run(*args):
        done = subprocess.run([binary, *map(str, args)], capture_output=True, text=True)
        return done.returncode, done.stdout, done.stderr

    return run


@pytest.fixture
def config_file(tmp_path):
    """Writes a configuration dict to a file; returns its path."""

    def write(config, name="config.json"):
        path = tmp_path / name
        path.write_text(json.dumps(config))
        return path

    return write
