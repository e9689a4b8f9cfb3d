"""Sweeps of a row of posts over gap, amplitude and frequency, with the fits ``scatter
sweep`` makes: theta_70 = (180/pi) D/d per gait, D against the lateral sweep, and the
collapse of theta_70/zeta_max against omega tau_max,70."""

import dataclasses
import json
import math

from . import _native
from ._config import normalise, whole
import numpy as np

from ._results import Interrupted, frame

# The gaps `scatter sweep` runs by default, cm.
GAPS_CM = (4, 5, 5.7, 6.9, 9, 12, 16, 20)

# The paper's post radius, m.
POST_RADIUS = 0.0225


@dataclasses.dataclass
class Sweep:
    """A sweep's results.

    ``points``: one row per ensemble (amplitude rad, frequency Hz, gap_cm NaN for the single
    post, used trials, theta_70 and theta_70_head in degrees with their 95 % interval,
    tau_max_70 in s, the class fractions); ``fits``: per gait (amplitude, frequency), the
    fit theta_70 = D/d (``d`` and ``d_interval`` in m) over the gaps, or None; ``d_against_sweep``:
    the line D against 2 l sin(zeta_max) over amplitudes at the first frequency, or None;
    ``collapse``: the line theta_70,head/zeta_max against omega tau_max,70, or None;
    ``ensembles``: each point's ``Ensemble``, in the points' order."""

    points: object
    fits: list
    d_against_sweep: object
    collapse: object
    ensembles: list


def _estimate(stats, key, scale):
    e = stats.get(key)
    return (math.nan,) * 3 if e is None else tuple(scale * e[k] for k in ("value", "low", "high"))


def _row(amplitude, frequency, gap, stats):
    """One point's row: its statistics in degrees and seconds."""
    deg = 180 / math.pi
    row = {"amplitude_rad": amplitude, "frequency_hz": frequency,
           "gap_cm": math.nan if gap is None else gap * 100, "used": stats["used"]}
    for key, scale, unit in (("theta_70", deg, "deg"), ("theta_70_head", deg, "deg"),
                             ("tau_max_70", 1.0, "s")):
        row[f"{key}_{unit}"], row[f"{key}_low_{unit}"], row[f"{key}_high_{unit}"] = _estimate(
            stats, key, scale)
    used = stats["used"]
    for name in ("none", "head", "body_only"):
        row[f"fraction_{name}"] = stats[name]["trials"] / used if used else math.nan
    return row


def _fits(points, segment_length):
    """The fits ``scatter sweep`` makes, from ``(amplitude, frequency, gap m or None,
    statistics)`` points."""
    fits, gaits = [], []
    for a, f, _, _ in points:
        if (a, f) not in gaits:
            gaits.append((a, f))
    for a, f in gaits:
        at = [(g, s["theta_70"]["value"]) for a2, f2, g, s in points
              if (a2, f2) == (a, f) and g is not None and s.get("theta_70")]
        fit = _native.inverse_gap_fit(at)
        fits.append({"amplitude": a, "frequency": f,
                     "fit": None if fit is None else json.loads(fit)})
    first = gaits[0][1] if gaits else None
    d_points = [(2 * segment_length * math.sin(x["amplitude"]), x["fit"]["d"]) for x in fits
                if x["frequency"] == first and x["fit"] is not None]
    collapse = [(2 * math.pi * f * s["tau_max_70"]["value"], s["theta_70_head"]["value"] / a)
                for a, f, _, s in points
                if s.get("tau_max_70") and s.get("theta_70_head") and a > 0]
    line = lambda pts: None if (t := _native.interval_fit(pts)) is None else json.loads(t)
    return fits, line(d_points), line(collapse)


def sweep(config=None, gaps_cm=GAPS_CM, amplitudes=None, frequencies=None, trials=200,
          seed=1, threads=None, progress=None):
    """A sweep of ensembles, as ``scatter sweep`` runs one: for each frequency (Hz; the
    configuration's if None), each amplitude (zeta_max, rad; the configuration's if None),
    one post and then a row of five posts at each gap (cm, between post surfaces), each an
    ensemble of ``trials`` trials with ``seed``, the posts of the configuration's radius.

    The points run in ``scatter sweep``'s order (frequencies, amplitudes and gaps sorted), and
    their statistics and fits are its for the same physics (it places heads at random; give
    ``"placement": "random"``). Every point's configuration is checked before any runs. ``threads`` and ``progress`` as for
    ``ensemble`` (a bar per point). Returns a ``Sweep``; at Ctrl-C raises ``Interrupted``
    whose ``result`` is the sweep of the points that finished."""
    from . import ensemble

    base = normalise(config)
    trials = whole("trials", trials, 2, 100_000)
    seed = whole("seed", seed)
    posts = base["physics"]["posts"]
    # A single post's or a row's radius; the paper's for other layouts, as scatter sweep.
    radius = posts["radius"] if posts["kind"] in ("single", "row") else POST_RADIUS
    gait = base["physics"]["gait"]
    # In scatter sweep's order (frequency, amplitude, then the single post and each gap),
    # which its fits sum in.
    frequencies = sorted([gait["frequency"]] if frequencies is None else frequencies)
    amplitudes = sorted([gait["amplitude"]] if amplitudes is None else amplitudes)
    gaps = [None] + [g / 100 for g in sorted(gaps_cm)]
    # Every point checked before any runs.
    runs = []
    for f in frequencies:
        for a in amplitudes:
            for gap in gaps:
                config = json.loads(json.dumps(base))
                config["physics"]["gait"].update(amplitude=a, frequency=f)
                config["physics"]["posts"] = (
                    {"kind": "single", "radius": radius} if gap is None
                    else {"kind": "row", "count": 5, "gap": gap, "radius": radius})
                try:
                    runs.append((a, f, gap, normalise(config)))
                except ValueError as bad:
                    where = "single post" if gap is None else f"gap {gap * 100:g} cm"
                    raise ValueError(
                        f"the sweep point at amplitude {a} rad, f {f} Hz, {where}: {bad}"
                    ) from None
    points, ensembles, rows = [], [], []
    length = base["physics"]["robot"]["segment_length"]
    try:
        for a, f, gap, config in runs:
            e = ensemble(config, trials, seed, threads, progress)
            ensembles.append(e)
            points.append((a, f, gap, e.statistics))
            rows.append(_row(a, f, gap, e.statistics))
    except KeyboardInterrupt as stop:
        fits, d, collapse = _fits(points, length)
        raise Interrupted(Sweep(_frame(rows), fits, d, collapse, ensembles)) from stop
    fits, d, collapse = _fits(points, length)
    return Sweep(_frame(rows), fits, d, collapse, ensembles)


def _frame(rows):
    """The points' rows as a DataFrame, or a dict of arrays without pandas."""
    keys = list(rows[0]) if rows else []
    return frame({k: np.array([r[k] for r in rows]) for k in keys})
