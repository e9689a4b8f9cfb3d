"""snake_scatter: active collisions of an undulating snake robot with posts, for notebooks.

The simulation behind the lab and the ``scatter`` command line, with NumPy arrays out. Every
function takes a configuration in the format the app exports and ``scatter --config`` reads:
None (the defaults: the paper's robot on wheels, one post), a dict (what is missing takes its
default), JSON text, or the path of a JSON file. A bad value raises ValueError with the
message ``scatter`` prints.

Units: SI inside the documents and arrays (m, s, rad, N), as ``sim`` has them; the per-trial
tables keep ``trials.csv``'s column names, which carry their unit (``theta_deg``,
``tau_max_s``). Coordinates are the paper's: ``x`` lateral, ``z`` the initial heading.

Runs of many trials (``ensemble``, ``field``, ``sweep``, ``pair``, ``crowd``) release the interpreter's lock, show
a progress bar (tqdm, if installed) and stop at Ctrl-C, raising ``Interrupted`` whose
``result`` holds what finished; so do ``trial`` and ``Simulation.step``. ``model`` and
``track`` take seconds and run to their end.

    >>> import snake_scatter as ss
    >>> e = ss.ensemble({"physics": {"posts": {"kind": "single", "radius": 0.03}}}, trials=50)
    >>> e.statistics["theta_70"]          # rad, with its 95 % interval
    >>> e.trials["theta_deg"].hist()      # with pandas

The guide is docs/python.md in the repository.
"""

from . import _native
from ._config import config_text, normalise, whole
from ._progress import bar
from ._results import Ensemble, Field, Interrupted, Model, Track, Trial, array
from ._crowd import Crowd, crowd
from ._pair import Pair, pair
from ._simulation import Simulation
from ._sweep import sweep
from ._track import track

__all__ = [
    "Crowd",
    "Ensemble",
    "Field",
    "Interrupted",
    "Model",
    "Pair",
    "Simulation",
    "Track",
    "Trial",
    "ensemble",
    "field",
    "model",
    "crowd",
    "normalise",
    "pair",
    "sweep",
    "track",
    "trial",
]


def trial(config=None, start=None, index=0, seed=None):
    """One trial, as ``scatter trial`` runs it.

    ``index``: the trial's number in its ensemble, which with the seed (the configuration's,
    or ``seed``) fixes the head's random start in the placement box; ``start``: the head's
    start ``(x, z)`` in m instead. Returns a ``Trial``: the measures (theta, tau_max,
    tau_body, t_transit, ... in rad and s), the head path as an ``(n, 2)`` array in m and the
    duration in s. Raises ``Interrupted`` at Ctrl-C (with no result)."""
    start = None if start is None else (float(start[0]), float(start[1]))
    index, seed = whole("index", index), whole("seed", seed, optional=True)
    document, path, interrupted = _native.trial(config_text(config), index, start, seed)
    if interrupted:
        raise Interrupted(None)
    import json

    return Trial.of(json.loads(document), path)


def ensemble(config=None, trials=None, seed=None, threads=None, progress=None,
             noise_resamples=10_000):
    """An ensemble of trials, as ``scatter ensemble`` runs it: the same trials, statistics
    and fingerprint.

    ``trials`` and ``seed`` replace the configuration's if given (``scatter ensemble`` takes
    them from its options, and its placement from ``--grid``: give ``"placement": "grid"``
    for that). ``threads``: worker threads (every core if None). ``progress``: None shows a
    tqdm bar if tqdm is installed, False nothing, a callable is called as
    ``progress(done, total)``. ``noise_resamples``: resamples of the placement-noise model
    behind the summary's noisy theta histogram.

    Returns an ``Ensemble``: ``trials`` (one row per trial, a DataFrame with pandas, else a
    dict of arrays), ``summary``, ``statistics``, ``map`` (2-D probability, rows along z),
    ``map_extent`` (m) and ``fingerprint``. At Ctrl-C raises ``Interrupted``, whose
    ``result`` is the ensemble of the trials that finished."""
    text = config_text(config)
    trials, seed, threads = _run_size(trials, seed, threads)
    noise_resamples = whole("noise_resamples", noise_resamples, 0, 10_000_000)
    total = trials if trials is not None else normalise(text)["trials"]
    with bar(progress, total, "trial") as report:
        out = _native.ensemble(text, trials, seed, threads, noise_resamples, report)
    result = Ensemble.of(out)
    if result.interrupted:
        raise Interrupted(result)
    return result


def field(config, trials=None, seed=None, trap_cycles=3, single_trials=400, threads=None,
          progress=None):
    """Trials through the configuration's field of posts (``physics.posts`` a lattice, rows
    or a random field), as ``scatter field --config`` runs one field, with the dilute-limit
    prediction of the heading's spread from ``single_trials`` trials at one post (0: none).

    A trial counts as trapped after ``trap_cycles`` undulations without net progress.
    ``trials``, ``seed``, ``threads`` and ``progress`` as for ``ensemble`` (the single-post
    trials come first). Returns a ``Field``; at Ctrl-C raises ``Interrupted`` with what
    finished."""
    text = config_text(config)
    trials, seed, threads = _run_size(trials, seed, threads)
    trap_cycles = whole("trap_cycles", trap_cycles, 1, 1000)
    single_trials = whole("single_trials", single_trials, 0, 10_000_000)
    total = (trials if trials is not None else normalise(text)["trials"]) + single_trials
    with bar(progress, total, "trial") as report:
        out = _native.field(text, trials, seed, trap_cycles, single_trials, threads, report)
    result = Field.of(out)
    if result.interrupted:
        raise Interrupted(result)
    return result


def model(config=None, eta_bins=400, phi_bins=250):
    """The particle model of a head-post collision at the configuration's first post, as
    ``scatter model`` computes it: the predicted ``omega tau`` (rad) over ``eta_bins`` wave
    phases eta in [-180, 180) degrees by ``phi_bins`` impact locations phi in [-90, 90]
    degrees (4 to 4000 each). Returns a ``Model``."""
    eta_bins, phi_bins = whole("eta_bins", eta_bins), whole("phi_bins", phi_bins)
    return Model.of(_native.model(config_text(config), eta_bins, phi_bins))


def _run_size(trials, seed, threads):
    """A run's trials, seed and threads checked as whole numbers (their ranges are checked
    with the configuration's)."""
    return (whole("trials", trials, optional=True), whole("seed", seed, optional=True),
            whole("threads", threads, optional=True))
