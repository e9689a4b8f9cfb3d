"""Tracked robot runs beside their start-matched simulation."""

import io
import os

import numpy as np

from . import _native
from ._config import config_text
from ._results import Track


def _text(data, header):
    """A file's text: from a path, text itself, or a 2-D array whose columns are ``header``'s
    (written out as the CSV the reader expects)."""
    if isinstance(data, os.PathLike) or (isinstance(data, str) and "\n" not in data):
        with open(data, encoding="utf-8") as f:
            return f.read()
    if isinstance(data, str):
        return data
    rows = np.asarray(data, dtype=float)
    if rows.ndim != 2:
        raise ValueError(f"expected a 2-D array of rows, got shape {rows.shape}")
    out = io.StringIO()
    out.write(",".join(header(rows.shape[1])) + "\n")
    for row in rows:
        # A marker not seen in a frame is an empty cell (NaN in the array).
        out.write(",".join("" if np.isnan(v) else repr(float(v)) for v in row) + "\n")
    return out.getvalue()


def _marker_header(columns):
    return ["t_s"] + [f"m{k}_{a}_m" for k in range((columns - 1) // 2) for a in ("x", "z")]


def track(markers, posts, force=None, config=None, body="robot", initial_heading=None,
          sensitivity=True):
    """A tracked run of the real robot past posts, measured as a simulated trial is, beside
    the simulation started to match it, as ``scatter track`` studies it.

    ``markers``: a marker file (path or text: ``t_s``, then ``m0_x_m,m0_z_m`` to
    ``mN_x_m,mN_z_m``, head first), or an array with those columns (s and m); ``posts``:
    ``(x, z, r)`` triples in m; ``force``: the first post's force record (path, text with
    ``t_s,fx_N,fz_N``, or an array of those columns), or None to find contacts from the
    markers. ``config``: the simulation's physics (its posts and gait period are the tracked
    run's); ``body``: ``"robot"`` (the real robot's own body), ``"paper"`` or ``"config"``;
    ``initial_heading``: the direction of travel before the collision, degrees from +z
    toward +x, if known; ``sensitivity``: also run 19 offset starts. Returns a ``Track``."""
    posts = [tuple(float(v) for v in p) for p in posts]
    force_text = None if force is None else _text(force, lambda n: ["t_s", "fx_N", "fz_N"])
    out = _native.track(_text(markers, _marker_header), posts, force_text,
                        None if config is None else config_text(config), body,
                        initial_heading, sensitivity)
    return Track.of(out)
