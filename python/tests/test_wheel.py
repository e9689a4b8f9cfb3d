"""The built wheel installs and imports in a fresh virtual environment, without pandas or
tqdm. scripts/test builds the wheel and names it in $SNAKE_SCATTER_WHEEL."""

import os
import subprocess
import sys

import pytest


def test_import_in_a_fresh_venv(tmp_path):
    wheel = os.environ.get("SNAKE_SCATTER_WHEEL")
    if not wheel or not os.path.exists(wheel):
        pytest.fail("set SNAKE_SCATTER_WHEEL to the built wheel (scripts/test does)")
    venv = tmp_path / "venv"
    subprocess.run([sys.executable, "-m", "venv", venv], check=True)
    python = venv / "bin" / "python"
    subprocess.run([python, "-m", "pip", "install", "-q", wheel], check=True)
    code = ("import snake_scatter as ss; e = ss.ensemble(trials=3, progress=False); "
            "print(type(e.trials).__name__, e.fingerprint)")
    done = subprocess.run([python, "-c", code], capture_output=True, text=True, cwd=tmp_path)
    assert done.returncode == 0, done.stderr
    kind, fingerprint = done.stdout.split()
    assert kind == "dict" and len(fingerprint) == 16
