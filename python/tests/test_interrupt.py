"""Ctrl-C stops a long run cleanly and keeps what finished; the runs release the lock."""

import os
import signal
import threading
import time

import numpy as np
import pytest

import snake_scatter as ss


def interrupt_after(seconds):
    timer = threading.Timer(seconds, lambda: os.kill(os.getpid(), signal.SIGINT))
    timer.start()
    return timer


def test_ctrl_c_keeps_the_finished_trials():
    total = 4000
    sent = []

    def progress(done, _):
        # Ctrl-C once some trials have finished, from another thread as a terminal sends it.
        if done > 0 and not sent:
            sent.append(interrupt_after(0.05))

    with pytest.raises(KeyboardInterrupt) as raised:
        ss.ensemble(trials=total, seed=7, progress=progress, noise_resamples=10)
    assert isinstance(raised.value, ss.Interrupted)
    partial = raised.value.result
    assert partial.interrupted
    kept = len(partial.trials)
    assert 0 < kept < total
    # Each kept trial is the one its index runs alone.
    for row in partial.trials.head(3).itertuples():
        alone = ss.trial(index=row.index, seed=7)
        assert (alone.failure is None) == (row.failure == "")
        if alone.measures is not None:
            assert np.degrees(alone.measures["theta"]) == pytest.approx(row.theta_deg, abs=1e-12)


def test_ctrl_c_during_a_field_keeps_what_finished():
    config = {"physics": {"posts": {"kind": "lattice", "symmetry": "square", "gap": 0.25,
                                    "radius": 0.0225, "angle": 0.0, "rows": 2, "columns": 3}}}
    sent = []

    def progress(done, _):
        if done > 0 and not sent:
            sent.append(interrupt_after(0.05))

    with pytest.raises(ss.Interrupted) as raised:
        ss.field(config, trials=2000, single_trials=4000, progress=progress)
    result = raised.value.result
    assert result.interrupted and "trials=0" in repr(result)


def test_a_simulation_stops_at_ctrl_c():
    s = ss.Simulation({"physics": {"posts": {"kind": "none"}}})
    interrupt_after(0.5)
    with pytest.raises(KeyboardInterrupt):
        s.step(100_000_000)
    assert 0 < s.steps < 100_000_000


def test_other_threads_run_while_trials_do():
    ticks = []
    stop = threading.Event()

    def tick():
        while not stop.is_set():
            ticks.append(time.monotonic())
            time.sleep(0.01)

    ticker = threading.Thread(target=tick)
    ticker.start()
    began = time.monotonic()
    try:
        ss.ensemble(trials=400, progress=False, noise_resamples=10)
    finally:
        took = time.monotonic() - began
        stop.set()
        ticker.join()
    # A run that held the lock throughout would have let the ticker tick only at its ends;
    # released, the ticker ticks every 10 ms or so (at least a quarter of that on a busy box).
    assert took > 0.2
    assert len(ticks) > took / 0.04


def test_ctrl_c_inside_the_progress_callback_keeps_the_finished_trials():
    # Ctrl-C while Python code runs (a progress bar drawing, say) reaches the callback.
    calls = []

    def progress(done, total):
        calls.append(done)
        if done > 0:
            raise KeyboardInterrupt

    with pytest.raises(ss.Interrupted) as raised:
        ss.ensemble(trials=4000, progress=progress, noise_resamples=10)
    assert 0 < len(raised.value.result.trials) < 4000


def test_an_error_in_the_progress_callback_stops_the_run_and_is_raised():
    def progress(done, total):
        raise RuntimeError("the bar broke")

    with pytest.raises(RuntimeError, match="the bar broke"):
        ss.ensemble(trials=4000, progress=progress, noise_resamples=10)
