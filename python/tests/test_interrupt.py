"""Ctrl-C stops a long run cleanly and keeps what finished; the runs release the lock."""

import os
import signal
import threading
import time

import pytest

import snake_scatter as ss


def interrupt_after(seconds):
    timer = threading.Timer(seconds, lambda: os.kill(os.getpid(), signal.SIGINT))
    timer.start()
    return timer


def test_ctrl_c_keeps_the_finished_trials():
    total = 4000
    interrupt_after(1.5)
    with pytest.raises(KeyboardInterrupt) as raised:
        ss.ensemble(trials=total, seed=7, progress=False, noise_resamples=10)
    assert isinstance(raised.value, ss.Interrupted)
    partial = raised.value.result
    assert partial.interrupted
    kept = len(partial.trials)
    assert 0 < kept < total
    # Each kept trial is the one its index runs alone.
    for row in partial.trials.head(3).itertuples():
        alone = ss.trial(index=row.index, seed=7)
        assert alone.measures is None or round(alone.measures["theta"] * 180 / 3.141592653589793,
                                               6) == round(row.theta_deg, 6)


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
