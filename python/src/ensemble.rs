//! One trial and an ensemble of them, as `scatter trial` and `scatter ensemble` run them, and
//! the fits a sweep of ensembles ends with.

use crate::arrays::{Columns, f64_bytes};
use crate::config::{threads as check_threads, value_error, with_run};
use crate::runner::{self, Progress, until_done};
use pyo3::prelude::*;
use pyo3::types::{PyBytes, PyDict};
use sim::experiment::sweep::InverseGapFit;
use sim::glam::DVec2;
use sim::stats::IntervalFit;
use sim::{Ensemble, MapGrid, Placement, Plan, Setup, Summary, TrialRecord};

/// The configuration's plan: its set-up (the free run, calibrated once, with the lock
/// released) and its placement.
pub fn plan_of(
    py: Python<'_>,
    config: &str,
    trials: Option<u64>,
    seed: Option<u64>,
) -> PyResult<Plan> {
    let c = with_run(config, trials, seed)?;
    let setup = py
        .detach(|| Setup::new(c.physics, c.time_cap))
        .map_err(crate::config::sim_error)?;
    Ok(Plan::new(setup, c.placement, c.seed, c.trials))
}

/// Runs trial `index` from `start` to its end, or gives up when `stop` is raised.
pub fn run_trial(
    setup: &Setup,
    index: u64,
    start: DVec2,
    stop: &std::sync::atomic::AtomicBool,
) -> Option<TrialRecord> {
    let mut run = setup.start(index, start);
    until_done(stop, |steps| run.advance(steps)).then(|| run.finish())
}

/// One trial of the configuration `config` (JSON text), as `scatter trial` runs it.
///
/// `index` is the trial's number in its ensemble (it fixes the random placement with the
/// configuration's seed, or `seed` if given; on a grid, one of the configuration's `trials`
/// places); `start` is the head's start `(x, z)` in m, in place of the placement's. Returns `(document, path, interrupted)`: the JSON of
/// `scatter trial` (its `record` without the path), the head path as float64 bytes of `(x, z)`
/// pairs in m (one every 4 steps), and whether Ctrl-C stopped the trial (then there is no
/// document). Raises ValueError for a bad configuration, a start that is not finite, or an
/// index outside the grid.
#[pyfunction]
#[pyo3(signature = (config, index=0, start=None, seed=None))]
pub fn trial<'py>(
    py: Python<'py>,
    config: &str,
    index: u64,
    start: Option<(f64, f64)>,
    seed: Option<u64>,
) -> PyResult<(Option<String>, Bound<'py, PyBytes>, bool)> {
    let plan = plan_of(py, config, None, seed)?;
    let start = match start {
        Some((x, z)) if x.is_finite() && z.is_finite() => DVec2::new(x, z),
        Some((x, z)) => return Err(value_error(format!("start must be finite, got ({x}, {z})"))),
        None if plan.placement == Placement::Grid && index >= plan.trials => {
            return Err(value_error(format!(
                "index {index} is outside a grid of {} trials",
                plan.trials
            )));
        }
        None => plan.start(index),
    };
    let setup = &plan.setup;
    let gathered = runner::run(py, 1, Some(1), None, &|_, stop| {
        run_trial(setup, index, start, stop)
    })?;
    let Some((_, mut record)) = gathered.done.into_iter().next() else {
        return Ok((None, PyBytes::new(py, &[]), true));
    };
    let path = std::mem::take(&mut record.path);
    let mut document = serde_json::json!({
        "schema": "scatter.trial/1",
        "setup": plan.setup,
        "seed": plan.seed,
        "record": record,
    });
    if let Some(record) = document["record"].as_object_mut() {
        record.remove("path");
    }
    let path = path.iter().flat_map(|p| [f64::from(p[0]), f64::from(p[1])]);
    Ok((Some(document.to_string()), f64_bytes(py, path), false))
}

/// An ensemble of the configuration `config` (JSON text), as `scatter ensemble` runs it.
///
/// `trials` and `seed` replace the configuration's if given; `threads` workers run the trials
/// (every core if None); `progress(finished)` is called as trials finish, at most about ten
/// times a second; Ctrl-C stops
/// the run and keeps the trials that finished. `noise_resamples` is the placement-noise
/// model's resample count. Returns a dict: `summary` (the JSON of `summary.json`), `columns`
/// (the per-trial table, `trials.csv`'s columns and units), `map` (the probability of the head
/// crossing each pixel, float64 bytes, rows along z), `map_shape` `(nz, nx)`, `map_extent`
/// `(x_min, x_max, z_min, z_max)` in m, `trials` run and `interrupted`. Raises ValueError for
/// a bad configuration or `threads` of 0.
#[pyfunction]
#[pyo3(signature = (config, trials=None, seed=None, threads=None, noise_resamples=10_000, progress=None))]
pub fn ensemble<'py>(
    py: Python<'py>,
    config: &str,
    trials: Option<u64>,
    seed: Option<u64>,
    threads: Option<usize>,
    noise_resamples: usize,
    progress: Option<Bound<'py, PyAny>>,
) -> PyResult<Bound<'py, PyDict>> {
    let threads = check_threads(threads)?;
    let plan = plan_of(py, config, trials, seed)?;
    let setup = &plan.setup;
    let mut ensemble = Ensemble::new(MapGrid::default());
    let grid = ensemble.grid;
    // Each worker keeps of a trial only what the ensemble counts: its summary and the
    // pixels its head crossed (what `Ensemble::add` takes from the record), not its path.
    let gathered = runner::run(
        py,
        plan.len(),
        threads,
        Progress::of(progress.as_ref()),
        &|i, stop| {
            let record = run_trial(setup, i, plan.start(i), stop)?;
            Some((Summary::of(&record), grid.pixels_crossed(&record.path)))
        },
    )?;
    for (_, (summary, pixels)) in gathered.done {
        ensemble.add_parts(summary, &pixels);
    }
    let summary =
        py.detach(|| sim::io::export::summary_json(setup, &ensemble, plan.seed, noise_resamples));
    let out = PyDict::new(py);
    out.set_item("summary", summary.to_string())?;
    out.set_item("columns", columns(py, &ensemble.trials)?)?;
    out.set_item("map", f64_bytes(py, ensemble.probability()))?;
    out.set_item("map_shape", (grid.nz, grid.nx))?;
    out.set_item("map_extent", extent(&grid))?;
    out.set_item("trials", ensemble.len())?;
    out.set_item("interrupted", gathered.interrupted)?;
    Ok(out)
}

/// The grid's `(x_min, x_max, z_min, z_max)`, m.
pub fn extent(grid: &MapGrid) -> (f64, f64, f64, f64) {
    let (x, z) = (grid.min.x, grid.min.y);
    (
        x,
        x + grid.nx as f64 * grid.pixel,
        z,
        z + grid.nz as f64 * grid.pixel,
    )
}

/// The per-trial table: the columns of `trials.csv` (`sim::io::export::trials_csv`), in its
/// order and units, with NaN (or an empty string) where the file has an empty cell.
fn columns<'py>(py: Python<'py>, trials: &[Summary]) -> PyResult<Bound<'py, pyo3::types::PyList>> {
    let c = Columns::new(py);
    let deg = |v: Option<f64>| v.map_or(f64::NAN, f64::to_degrees);
    let col = |f: &dyn Fn(&Summary) -> f64| trials.iter().map(f).collect::<Vec<f64>>();
    c.int("index", trials.iter().map(|t| t.index as i64))?;
    c.float("start_x_m", col(&|t| t.start.x))?;
    c.float("start_z_m", col(&|t| t.start.y))?;
    c.text(
        "failure",
        trials.iter().map(|t| {
            t.failure
                .as_ref()
                .map_or(String::new(), |f| format!("{f:?}"))
        }),
    )?;
    c.text(
        "interaction",
        trials.iter().map(|t| format!("{:?}", t.interaction)),
    )?;
    c.int("side", trials.iter().map(|t| i64::from(t.side)))?;
    c.bool("attractive", trials.iter().map(|t| t.attractive))?;
    c.float("theta_deg", col(&|t| t.theta.to_degrees()))?;
    c.float("tau_max_s", col(&|t| t.tau_max))?;
    c.float("tau_second_s", col(&|t| t.tau_second))?;
    c.int(
        "head_contacts",
        trials.iter().map(|t| t.head_contacts as i64),
    )?;
    c.float("tau_body_s", col(&|t| t.tau_body))?;
    c.float("t_transit_s", col(&|t| t.t_transit))?;
    c.float("phi_deg", col(&|t| deg(t.phi)))?;
    c.float("eta_deg", col(&|t| deg(t.eta)))?;
    c.bool("unphysical", trials.iter().map(|t| t.unphysical))?;
    c.float("post", col(&|t| t.post.map_or(f64::NAN, |p| p as f64)))?;
    c.float(
        "contact_start_s",
        col(&|t| t.contact.map_or(f64::NAN, |w| w.start)),
    )?;
    c.float(
        "contact_end_s",
        col(&|t| t.contact.map_or(f64::NAN, |w| w.end)),
    )?;
    c.float("alpha_deg", col(&|t| deg(t.alpha)))?;
    c.float("gamma_deg", col(&|t| deg(t.gamma)))?;
    Ok(c.into_list())
}

/// The fit `theta_70 = D / d` through the origin in `1/d`, as `scatter sweep` fits each
/// gait's points: `points` are `(gap in m, theta_70 in rad)`. Returns the fit's JSON (`d` and
/// `d_interval` in m, `residual_sd` in rad), or None with fewer than two points.
#[pyfunction]
pub fn inverse_gap_fit(points: Vec<(f64, f64)>) -> Option<String> {
    InverseGapFit::of(&points).map(|fit| serde_json::json!(fit).to_string())
}

/// A straight-line fit `y = a + b x` with 95 % intervals, as `scatter sweep` fits its collapse
/// (theta_70 / zeta_max against omega tau_max,70) and D against the lateral sweep. Returns
/// its JSON, or None with too few points.
#[pyfunction]
pub fn interval_fit(points: Vec<(f64, f64)>) -> Option<String> {
    IntervalFit::of(&points).map(|fit| serde_json::json!(fit).to_string())
}
