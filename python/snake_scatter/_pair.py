"""Two robots meeting at crossing angles, as ``scatter pair`` runs them."""

import dataclasses
import json

import numpy as np

from . import _native
from ._config import config_text, normalise, other_kind, whole
from ._progress import bar
from ._results import Interrupted, array, table


@dataclasses.dataclass
class Pair:
    """Pair trials at several crossing angles.

    ``summary``: ``pair.json`` as ``scatter pair`` writes it (``angles``: per angle its
    ``beta_deg``, its set-up and its ``statistics``: what touched first, and per robot theta_70
    with its interval, ``away`` (positive: the meeting repels), tau_max_70 and the correlation
    of abs(theta) with tau_max; angles in rad, times in s); ``trials``: one row per trial, the
    columns of ``pair_trials.csv``; ``maps``: per angle in degrees, its map of head paths (the
    fraction of trials either head crossed each 1 cm pixel, rows along z); ``map_extent``:
    ``(x_min, x_max, z_min, z_max)`` in m about a crossing; ``map_extents``: per angle, its
    map's (an overtaking's spans the whole overtaking); ``interrupted``: whether Ctrl-C stopped it (the
    angles that finished are kept)."""

    summary: dict
    trials: object
    maps: dict
    map_extent: tuple
    map_extents: dict
    interrupted: bool

    def statistics(self, beta_deg):
        """The statistics at the crossing angle ``beta_deg``."""
        for angle in self.summary["angles"]:
            if abs(angle["beta_deg"] - beta_deg) < 1e-9:
                return angle["statistics"]
        raise KeyError(f"no angle {beta_deg} deg in this pair study")

    @classmethod
    def of(cls, out):
        summary = json.loads(out["summary"])
        angles = [a["beta_deg"] for a in summary["angles"]]
        return cls(
            summary=summary,
            trials=table(out["columns"]),
            maps={b: array(m, shape=out["map_shape"]) for b, m in zip(angles, out["maps"])},
            map_extent=tuple(out["map_extent"]),
            map_extents={b: tuple(e) for b, e in zip(angles, out["map_extents"])},
            interrupted=out["interrupted"],
        )

    def __repr__(self):
        parts = []
        for angle in self.summary["angles"]:
            t70 = angle["statistics"]["robots"][0]["theta_70"]
            value = "-" if t70 is None else f"{np.degrees(t70['value']):.1f}"
            parts.append(f"{angle['beta_deg']:.0f} deg: theta_70 {value} deg")
        done = ", interrupted" if self.interrupted else ""
        return f"Pair({'; '.join(parts)}{done})"


def pair(config=None, beta=(45, 90, 135, 180), trials=None, seed=None, threads=None,
         progress=None, other_frequency=None, other_amplitude=None, other_body=None,
         other_segments=None):
    """Two robots meeting at each crossing angle of ``beta`` (degrees, 10 to 180 either way),
    on an open floor (the configuration's posts are not laid out), as ``scatter pair --config``
    runs them: ``trials`` per angle (the configuration's if None) from ``seed``. ``threads``
    and ``progress`` as for ``ensemble``. With ``other_frequency`` (Hz) or ``other_amplitude``
    (rad), robot 1 runs a gait of its own, and an angle may be 0: robot 1 starts behind robot 0
    and overtakes it, as ``scatter pair --other-frequency`` runs it. With ``other_body``
    (``"paper"`` or ``"robot"``, its amplitude unless ``other_amplitude`` is given) or
    ``other_segments``, robot 1 is built of a body of its own, as ``scatter pair
    --other-body`` builds it. Returns a ``Pair``; at Ctrl-C raises ``Interrupted`` with the
    angles that finished."""
    text = config_text(config)
    trials, seed = whole("trials", trials, optional=True), whole("seed", seed, optional=True)
    threads = whole("threads", threads, optional=True)
    try:
        angles = [float(b) for b in np.atleast_1d(beta)]
    except (TypeError, ValueError):
        raise ValueError(f"beta must be angles in degrees, got {beta!r}") from None
    per_angle = trials if trials is not None else normalise(text)["trials"]
    with bar(progress, per_angle * len(angles), "trial") as report:
        other = other_kind(amplitude=other_amplitude, frequency=other_frequency,
                           body=other_body, segments=other_segments)
        out = _native.pair(text, angles, trials, seed, threads, report, other)
    result = Pair.of(out)
    if result.interrupted:
        raise Interrupted(result)
    return result
