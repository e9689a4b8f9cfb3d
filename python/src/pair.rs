//! Two robots meeting at crossing angles, as `scatter pair --config` runs them.

use crate::arrays::{Columns, f64_bytes};
use crate::config::{
    Other, other_kind, sim_error, threads as check_threads, value_error, with_run,
};
use crate::ensemble::extent;
use crate::runner::{self, Progress};
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyList};
use sim::experiment::pair::{PairRecord, PairSetup, map_grid};
use sim::experiment::pair_stats::{self, PairStatistics};

/// Pair trials of the configuration `config` (JSON text; its posts are not laid out) at each
/// crossing angle of `beta_deg` (degrees, 10 to 180 either way), as `scatter pair --config`
/// runs them: `trials` per angle and `seed` replace the configuration's if given; `threads`
/// and `progress(finished)` as for `ensemble`, counted over every angle. `other` is
/// `(amplitude, frequency, waves, body, segments)` of robot 1's own kind, each None for robot
/// 0's: with a gait of its own, an angle may be 0 and robot 1 overtakes robot 0.
///
/// Returns a dict: `summary` (the JSON of `pair.json`, over the angles that finished),
/// `columns` (one row per trial, the columns of `pair_trials.csv`), `maps` (per angle that
/// finished, float64 bytes of its map of head paths), `map_shape`, `map_extent` (about a
/// crossing), `map_extents` (per angle that finished: an overtaking's spans it) and
/// `interrupted`. Raises ValueError for a bad configuration or angle.
#[pyfunction]
#[pyo3(signature = (config, beta_deg, trials=None, seed=None, threads=None, progress=None, other=(None, None, None, None, None)))]
#[allow(clippy::too_many_arguments)]
pub fn pair<'py>(
    py: Python<'py>,
    config: &str,
    beta_deg: Vec<f64>,
    trials: Option<u64>,
    seed: Option<u64>,
    threads: Option<usize>,
    progress: Option<Bound<'py, PyAny>>,
    other: Other,
) -> PyResult<Bound<'py, PyDict>> {
    let c = with_run(config, trials, seed)?;
    let other = other_kind(other)?.of(&c.physics);
    let threads = check_threads(threads)?;
    if beta_deg.is_empty() {
        return Err(value_error("beta_deg needs at least one angle"));
    }
    // Every angle's set-up first, so that a bad one stops the run before any trial.
    let setups = py
        .detach(|| {
            let betas: Vec<f64> = beta_deg.iter().map(|b| b.to_radians()).collect();
            PairSetup::at_angles(&c.physics, &betas, other)
        })
        .map_err(sim_error)?;
    let mut progress = Progress::of(progress.as_ref());
    let mut angles: Vec<(PairSetup, Vec<PairRecord>, PairStatistics)> = Vec::new();
    let mut interrupted = false;
    for setup in setups {
        let (records, stopped) =
            runner::run_whole(py, c.trials, threads, progress, &|i| setup.run(c.seed, i))?;
        if stopped {
            interrupted = true;
            break;
        }
        progress = progress.map(|p| p.after(records.len()));
        let statistics = PairStatistics::of(&records, c.seed);
        angles.push((setup, records, statistics));
    }
    let summary: Vec<_> = angles.iter().map(|(s, _, st)| (s, st)).collect();
    let out = PyDict::new(py);
    out.set_item(
        "summary",
        sim::io::export::pair_json(&c, &summary).to_string(),
    )?;
    out.set_item("columns", columns(py, &angles)?)?;
    let maps = PyList::empty(py);
    for (_, records, _) in &angles {
        maps.append(f64_bytes(py, pair_stats::map(records)))?;
    }
    let grid = map_grid();
    out.set_item("maps", maps)?;
    out.set_item("map_shape", (grid.nz, grid.nx))?;
    out.set_item("map_extent", extent(&grid))?;
    let extents = PyList::empty(py);
    for (setup, _, _) in &angles {
        extents.append(extent(&setup.grid()))?;
    }
    out.set_item("map_extents", extents)?;
    out.set_item("interrupted", interrupted)?;
    Ok(out)
}

/// The per-trial table: the columns of `pair_trials.csv`, in its order and units.
fn columns<'py>(
    py: Python<'py>,
    angles: &[(PairSetup, Vec<PairRecord>, PairStatistics)],
) -> PyResult<Bound<'py, PyList>> {
    let rows: Vec<(f64, &PairRecord)> = angles
        .iter()
        .flat_map(|(s, records, _)| records.iter().map(move |r| (s.beta, r)))
        .collect();
    let col = |f: &dyn Fn(&PairRecord) -> f64| rows.iter().map(|(_, r)| f(r)).collect::<Vec<_>>();
    let c = Columns::new(py);
    c.float("beta_deg", rows.iter().map(|(b, _)| b.to_degrees()))?;
    c.int("index", rows.iter().map(|(_, r)| r.index as i64))?;
    c.float("x0_m", col(&|r| r.starts[0].x))?;
    c.float("z0_m", col(&|r| r.starts[0].y))?;
    c.float("x1_m", col(&|r| r.starts[1].x))?;
    c.float("z1_m", col(&|r| r.starts[1].y))?;
    c.float("theta0_deg", col(&|r| r.theta[0].to_degrees()))?;
    c.float("theta1_deg", col(&|r| r.theta[1].to_degrees()))?;
    c.float("away0_deg", col(&|r| r.away[0].to_degrees()))?;
    c.float("away1_deg", col(&|r| r.away[1].to_degrees()))?;
    c.text("first", rows.iter().map(|(_, r)| r.first.name().to_owned()))?;
    c.float("contact_s", col(&|r| r.contact))?;
    c.float("tau_max0_s", col(&|r| r.tau_max[0]))?;
    c.float("tau_max1_s", col(&|r| r.tau_max[1]))?;
    c.bool("still_touching", rows.iter().map(|(_, r)| r.still_touching))?;
    Ok(c.into_list())
}
