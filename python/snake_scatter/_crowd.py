"""Crowds of robots in an arena against density, as ``scatter crowd`` runs them."""

import dataclasses
import json

import numpy as np

from . import _native
from ._config import config_text, other_kind, whole
from ._progress import bar
from ._results import table


@dataclasses.dataclass
class Crowd:
    """Crowds at several numbers of robots.

    ``summary``: ``crowd.json`` as ``scatter crowd`` writes it; ``densities``: its crowds, each
    with ``robots``, ``area_fraction``, ``collisions_per_metre``, ``mean_free_path`` (m),
    ``turn_per_metre`` (rad^2/m) beside ``dilute_turn_per_metre``, ``autocorrelation``,
    ``polar_order`` and ``jammed``, each a mean over runs with its standard error (``mean``,
    ``error``), and in a crowd of two kinds ``by_gait``: each kind's ``gait``, ``robot`` (a
    body of its own, beside the crowd's), ``robots``, ``collisions_per_metre`` and
    ``turn_per_metre``, the crowd's kind first; ``runs``: one row per run, the columns of
    ``crowd_runs.csv``."""

    summary: dict
    runs: object

    @property
    def densities(self):
        """The crowds, from the sparsest asked for."""
        return self.summary["densities"]

    @classmethod
    def of(cls, out):
        return cls(summary=json.loads(out["summary"]), runs=table(out["columns"]))

    def __repr__(self):
        parts = []
        for d in self.densities:
            turn = d["turn_per_metre"]
            value = "-" if turn is None else f"{turn['mean']:.3f}"
            parts.append(f"{d['robots']} robots: turn {value} rad^2/m")
        return f"Crowd({'; '.join(parts)})"


def crowd(config=None, robots=(2, 5, 10, 20), side=4.0, edges="periodic", duration=120.0,
          runs=3, seed=None, pair_trials=100, threads=None, progress=None, post_fraction=None,
          post_radius=0.0225, other_amplitude=None, other_waves=None, other_body=None,
          other_segments=None, other_share=0.5, post_trials=400, other_frequency=None):
    """Crowds of ``robots`` robots (each number 1 to 60) on a floor ``side`` m a side
    (``edges`` ``"periodic"``, more than 3.1 m for the paper's body, or ``"walled"``), ``runs``
    runs of ``duration`` s each from ``seed`` on, beside the dilute limit from ``pair_trials``
    pair trials at each of 30 to 180 degrees (0: none), as ``scatter crowd --config`` runs
    them; the configuration's posts are not laid out. ``threads`` and ``progress`` as for
    ``ensemble``. The floor may hold posts: a random field of posts ``post_radius`` m in
    radius covering ``post_fraction`` of it (0.001 to 0.3), laid out afresh for each run (on a
    periodic floor, repeating across its edges), as ``scatter crowd --post-fraction`` lays
    them; the dilute limit then adds the posts' share, from ``post_trials`` trials of a single
    post (``single_post`` in the summary), and predicts the collisions with posts.

    A crowd of two kinds: with any of ``other_amplitude`` (rad; ``other_body``'s by default),
    ``other_frequency`` (Hz, at least the crowd's), ``other_waves``, ``other_body`` (``"paper"`` or ``"robot"``) and
    ``other_segments``, ``other_share`` of the robots (the last placed, 0 to 1) run that gait on
    that body, as ``scatter crowd --other-*`` runs them (each robot's heading read once each of
    the crowd's gait periods, over its own last period); the dilute limit is not predicted
    then. Returns a ``Crowd``; Ctrl-C raises KeyboardInterrupt and keeps nothing."""
    text = config_text(config)
    counts = [whole("robots", n, 1, 60) for n in np.atleast_1d(robots).tolist()]
    runs = whole("runs", runs, 1, 1000)
    seed = whole("seed", seed, optional=True)
    pair_trials = whole("pair_trials", pair_trials, 0, 10_000_000)
    post_trials = whole("post_trials", post_trials, 2, 10_000_000)
    threads = whole("threads", threads, optional=True)
    if edges not in ("periodic", "walled"):
        raise ValueError(f'edges must be "periodic" or "walled", got {edges!r}')
    other = other_kind(amplitude=other_amplitude, frequency=other_frequency, waves=other_waves,
                       body=other_body, segments=other_segments)
    mixed = any(o is not None for o in other)
    single = post_fraction is not None and pair_trials > 0 and not mixed
    total = (0 if mixed else pair_trials * 6) + (post_trials if single else 0) + runs * len(counts)
    with bar(progress, total, "trial or run") as report:
        fraction = None if post_fraction is None else float(post_fraction)
        out = _native.crowd(text, counts, float(side), edges, float(duration), runs, seed,
                            pair_trials, threads, report, fraction, float(post_radius), other,
                            float(other_share), post_trials)
    return Crowd.of(out)
