"""What the functions return: small classes over NumPy arrays and the documents ``scatter``
writes, and the per-trial table as a pandas DataFrame (or a dict of arrays without pandas)."""

import dataclasses
import json
from typing import Optional

import numpy as np


class Interrupted(KeyboardInterrupt):
    """Ctrl-C stopped a run. ``result`` holds what finished before it: an ``Ensemble`` or
    ``Field`` of the trials that ended (its fingerprint is theirs), or a partial ``Sweep``."""

    def __init__(self, result):
        super().__init__("stopped by Ctrl-C; what finished is in .result")
        self.result = result


def array(data, dtype="<f8", shape=None):
    """Little-endian bytes from the native module as a NumPy array (a copy, writable)."""
    out = np.frombuffer(data, dtype=dtype).copy()
    return out if shape is None else out.reshape(shape)


def table(columns):
    """The native module's ``(name, dtype, data)`` columns as a DataFrame, or as a dict of
    NumPy arrays when pandas is not installed."""
    return frame({
        name: np.array(values, dtype=object) if dtype == "str" else array(values, dtype)
        for name, dtype, values in columns
    })


def frame(data):
    """A dict of equal-length arrays as a DataFrame, or as it is when pandas is not
    installed."""
    try:
        import pandas
    except ImportError:
        return data
    return pandas.DataFrame(data)


def _short(summary):
    """theta_70 and the class counts of a summary's statistics, for a repr."""
    stats = summary.get("statistics", {})
    theta = stats.get("theta_70")
    text = f"used={stats.get('used')}"
    if theta:
        text += (
            f", theta_70={np.degrees(theta['value']):.1f} deg "
            f"[{np.degrees(theta['low']):.1f}, {np.degrees(theta['high']):.1f}]"
        )
    return text


@dataclasses.dataclass
class Trial:
    """One trial.

    ``measures``: the collision's measures (angles in rad, times in s; docs/measurements.md),
    or None if it failed; ``failure``: why it failed, or None; ``path``: the head path, an
    ``(n, 2)`` array of ``(x, z)`` in m, one point every 4 steps; ``start``: the head's start
    ``(x, z)``, m; ``duration``: simulated time, s; ``document``: ``scatter trial``'s JSON as a
    dict (without the path)."""

    measures: Optional[dict]
    failure: Optional[object]
    path: np.ndarray
    start: tuple
    duration: float
    document: dict

    @classmethod
    def of(cls, document, path):
        record = document["record"]
        outcome = record["outcome"]
        return cls(
            measures=outcome.get("Ok"),
            failure=outcome.get("Err"),
            path=array(path, shape=(-1, 2)),
            start=tuple(record["start"]),
            duration=record["duration"],
            document=document,
        )

    def __repr__(self):
        if self.measures is None:
            return f"Trial(failure={self.failure!r}, duration={self.duration:.2f} s)"
        m = self.measures
        return (
            f"Trial(theta={np.degrees(m['theta']):.2f} deg, interaction={m['interaction']}, "
            f"tau_max={m['tau_max']:.3f} s, duration={self.duration:.2f} s)"
        )


@dataclasses.dataclass
class Ensemble:
    """An ensemble of trials.

    ``trials``: one row per trial, with ``trials.csv``'s columns and units (``theta_deg``,
    ``tau_max_s``, ...; NaN where there is no value); ``summary``: ``summary.json`` as a dict
    (statistics with 95 % intervals, angles in rad); ``map``: the probability that a head path
    crosses each pixel, a 2-D array with rows along z (``imshow(map, origin="lower",
    extent=map_extent)``); ``map_extent``: ``(x_min, x_max, z_min, z_max)`` in m;
    ``fingerprint``: the 16-hex-digit hash of the results, equal to ``scatter ensemble``'s;
    ``interrupted``: whether Ctrl-C stopped the run early."""

    trials: object
    summary: dict
    map: np.ndarray
    map_extent: tuple
    fingerprint: str
    interrupted: bool

    @property
    def statistics(self):
        """The summary's statistics (angles in rad, times in s)."""
        return self.summary["statistics"]

    @classmethod
    def of(cls, out):
        summary = json.loads(out["summary"])
        return cls(
            trials=table(out["columns"]),
            summary=summary,
            map=array(out["map"], shape=out["map_shape"]),
            map_extent=tuple(out["map_extent"]),
            fingerprint=summary["fingerprint"],
            interrupted=out["interrupted"],
        )

    def __repr__(self):
        return (
            f"Ensemble({len(self.trials['index'])} trials, {_short(self.summary)}, "
            f"fingerprint={self.fingerprint}{', interrupted' if self.interrupted else ''})"
        )


@dataclasses.dataclass
class Field:
    """Trials through a field of posts.

    ``point``: the field's results as ``field.json`` has one point (``area_fraction``,
    ``density_per_m2``, ``statistics``: the spread rate in rad^2/m, collisions per m, trapped
    fraction, speed ratio, with intervals; ``prediction``: the dilute-limit spread rate from
    the single post); ``single_post``: the single-post scattering behind it, or None;
    ``trials``: one row per trial; ``map``, ``map_extent``, ``interrupted`` as for
    ``Ensemble``."""

    point: dict
    single_post: Optional[dict]
    trials: object
    map: np.ndarray
    map_extent: tuple
    interrupted: bool

    @property
    def statistics(self):
        """The field's statistics."""
        return self.point["statistics"]

    @classmethod
    def of(cls, out):
        single = out["single_post"]
        return cls(
            point=json.loads(out["point"]),
            single_post=None if single is None else json.loads(single),
            trials=table(out["columns"]),
            map=array(out["map"], shape=out["map_shape"]),
            map_extent=tuple(out["map_extent"]),
            interrupted=out["interrupted"],
        )

    def __repr__(self):
        s = self.statistics
        number = lambda e, form: "none" if not e or e.get("value") is None else format(
            e["value"], form)
        return (
            f"Field(area_fraction={self.point['area_fraction']:.3g}, trials={s['trials']}, "
            f"spread_rate={number(s.get('spread_rate'), '.3g')} rad^2/m, "
            f"trapped={number(s.get('trapped'), '.2f')}"
            f"{', interrupted' if self.interrupted else ''})"
        )


@dataclasses.dataclass
class Model:
    """The particle model's map over one post's collision states.

    ``omega_tau``: the predicted contact duration times omega, rad, a ``(phi_bins, eta_bins)``
    array (NaN where the state is forbidden or pinned); ``pinned``: where the head stays
    pinned, the same shape; ``eta_deg``, ``phi_deg``: the cells' centres, degrees;
    ``summary``: ``model.json`` as a dict."""

    omega_tau: np.ndarray
    pinned: np.ndarray
    eta_deg: np.ndarray
    phi_deg: np.ndarray
    summary: dict

    @classmethod
    def of(cls, out):
        shape = out["shape"]
        return cls(
            omega_tau=array(out["omega_tau"], shape=shape),
            pinned=array(out["pinned"], "?", shape),
            eta_deg=array(out["eta_deg"]),
            phi_deg=array(out["phi_deg"]),
            summary=json.loads(out["summary"]),
        )


@dataclasses.dataclass
class Track:
    """A tracked robot run beside its start-matched simulation.

    ``document``: ``track.json`` as a dict (the robot's measures, the fitted start, the
    simulation's measures, the sensitivity study); ``robot_head``, ``simulated_head``: the
    head paths, ``(n, 2)`` arrays of ``(x, z)`` in m; ``robot_times``, ``simulated_times``: s."""

    document: dict
    robot_head: np.ndarray
    robot_times: np.ndarray
    simulated_head: np.ndarray
    simulated_times: np.ndarray

    @classmethod
    def of(cls, out):
        return cls(
            document=json.loads(out["document"]),
            robot_head=array(out["robot_head"], shape=(-1, 2)),
            robot_times=array(out["robot_times"]),
            simulated_head=array(out["simulated_head"], shape=(-1, 2)),
            simulated_times=array(out["simulated_times"]),
        )
