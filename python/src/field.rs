//! Field trials through a configuration's field of posts, as `scatter field --config` runs
//! them, with the dilute-limit prediction from a single-post ensemble of the same gait.

use crate::arrays::{Columns, f64_bytes};
use crate::config::{sim_error, threads as check_threads, with_run};
use crate::ensemble::{extent, run_trial};
use crate::runner::{self, Progress, until_done};
use pyo3::prelude::*;
use pyo3::types::PyDict;
use sim::experiment::{FieldEnsemble, FieldRecord, FieldSetup, SinglePostScattering};
use sim::{Ensemble, MapGrid, PostLayout};

/// The posts' middle radius, m, which the single post of the prediction has.
fn middle_radius(posts: &PostLayout) -> f64 {
    match posts {
        PostLayout::Random(f) => (f.radius_min + f.radius_max) / 2.0,
        other => other.first_radius(),
    }
}

/// Field trials of the configuration `config` (JSON text), whose posts must be a field (a
/// lattice, rows or a random field), as `scatter field --config` runs them.
///
/// `trials` and `seed` replace the configuration's if given; a trial counts as trapped after
/// `trap_cycles` undulations without net progress; `single_trials` trials of one post (of the
/// field's middle radius) give the dilute-limit prediction (0: none). `threads` and
/// `progress(finished)` are as for `ensemble`, the single-post trials counted first. Returns
/// a dict: `point` (the JSON of one point of `field.json`: area fraction, density per m^2,
/// statistics with intervals, the prediction), `single_post` (its JSON, or None), `columns`
/// (one row per field trial), `map`, `map_shape`, `map_extent` and `interrupted`. Raises
/// ValueError if the posts are not a field or a value is out of range.
#[pyfunction]
#[pyo3(signature = (config, trials=None, seed=None, trap_cycles=3, single_trials=400, threads=None, progress=None))]
#[allow(clippy::too_many_arguments)]
pub fn field<'py>(
    py: Python<'py>,
    config: &str,
    trials: Option<u64>,
    seed: Option<u64>,
    trap_cycles: usize,
    single_trials: u64,
    threads: Option<usize>,
    progress: Option<Bound<'py, PyAny>>,
) -> PyResult<Bound<'py, PyDict>> {
    let c = with_run(config, trials, seed)?;
    let threads = check_threads(threads)?;
    if !c.physics.posts.is_field() {
        return Err(crate::config::value_error(
            "physics.posts must be a field (a lattice, rows or a random field) for field trials",
        ));
    }
    // The field's set-up first, so that a bad value stops the run before any trial.
    let setup = py
        .detach(|| FieldSetup::new(c.physics.clone(), c.time_cap, trap_cycles))
        .map_err(sim_error)?;
    let mut progress = Progress::of(progress.as_ref());
    let mut interrupted = false;
    let single = if single_trials > 0 {
        let radius = middle_radius(&c.physics.posts);
        let (single, stopped, after) =
            single_post(py, &c, (radius, single_trials), threads, progress)?;
        (interrupted, progress) = (stopped, after);
        single
    } else {
        None
    };
    let records: Vec<FieldRecord> = if interrupted {
        Vec::new()
    } else {
        let gathered = runner::run(py, c.trials, threads, progress, &|i, stop| {
            let mut run = setup.start(i, setup.place(c.seed, i));
            until_done(stop, |steps| run.advance(steps)).then(|| run.finish())
        })?;
        interrupted = gathered.interrupted;
        gathered.done.into_iter().map(|(_, r)| r).collect()
    };
    let mut ensemble = FieldEnsemble::new(setup.map_grid());
    for record in records {
        ensemble.add(record);
    }
    let entry = (setup.min.y - setup.start_box.min.y - setup.start_box.size.y / 2.0).max(0.0);
    let statistics = py.detach(|| ensemble.statistics(c.seed, entry));
    let point = serde_json::json!({
        "area_fraction": setup.area_fraction,
        "density_per_m2": setup.density,
        "posts": c.physics.posts.posts().len(),
        "prediction": single.map(|s| s.spread_rate(setup.density)),
        "layout": c.physics.posts,
        "statistics": statistics,
    });
    let out = PyDict::new(py);
    out.set_item("point", point.to_string())?;
    out.set_item(
        "single_post",
        single.map(|s| serde_json::json!(s).to_string()),
    )?;
    out.set_item("columns", columns(py, &ensemble.trials)?)?;
    out.set_item("map", f64_bytes(py, ensemble.probability()))?;
    out.set_item("map_shape", (ensemble.grid.nz, ensemble.grid.nx))?;
    out.set_item("map_extent", extent(&ensemble.grid))?;
    out.set_item("interrupted", interrupted)?;
    Ok(out)
}

/// A single-post ensemble of `trials` trials of the configuration `c` with one post of
/// `radius` m ([`SinglePostScattering::plan`]) and what it says: the post's scattering (None
/// if no trial was measured), whether Ctrl-C stopped it, and the progress after it.
pub(crate) fn single_post<'a, 'py>(
    py: Python<'py>,
    c: &sim::Config,
    (radius, trials): (f64, u64),
    threads: Option<usize>,
    progress: Option<Progress<'a, 'py>>,
) -> PyResult<(
    Option<SinglePostScattering>,
    bool,
    Option<Progress<'a, 'py>>,
)> {
    let (plan, width) = py
        .detach(|| SinglePostScattering::plan(&c.physics, c.time_cap, radius, c.seed, trials))
        .map_err(sim_error)?;
    let setup = &plan.setup;
    let gathered = runner::run(py, plan.len(), threads, progress, &|i, stop| {
        run_trial(setup, i, plan.start(i), stop)
    })?;
    let progress = progress.map(|p| p.after(gathered.done.len()));
    let mut ensemble = Ensemble::new(MapGrid::default());
    for (_, record) in &gathered.done {
        ensemble.add(record);
    }
    let single = SinglePostScattering::of(&ensemble, width, c.seed);
    Ok((single, gathered.interrupted, progress))
}

/// One row per field trial.
fn columns<'py>(
    py: Python<'py>,
    trials: &[FieldRecord],
) -> PyResult<Bound<'py, pyo3::types::PyList>> {
    let c = Columns::new(py);
    let col = |f: &dyn Fn(&FieldRecord) -> f64| trials.iter().map(f).collect::<Vec<f64>>();
    c.int("index", trials.iter().map(|t| t.index as i64))?;
    c.float("start_x_m", col(&|t| t.start.x))?;
    c.float("start_z_m", col(&|t| t.start.y))?;
    c.text(
        "outcome",
        trials.iter().map(|t| t.outcome.name().to_string()),
    )?;
    c.int(
        "collisions",
        trials.iter().map(|t| t.collisions.len() as i64),
    )?;
    c.float("field_distance_m", col(&|t| t.field_distance))?;
    c.float(
        "exit_heading_deg",
        col(&|t| t.exit_heading.map_or(f64::NAN, f64::to_degrees)),
    )?;
    c.float("speed_ratio", col(&|t| t.speed_ratio.unwrap_or(f64::NAN)))?;
    c.float("duration_s", col(&|t| t.duration))?;
    Ok(c.into_list())
}
