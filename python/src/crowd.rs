//! Crowds of robots in an arena against density, as `scatter crowd --config` runs them.

use crate::arrays::Columns;
use crate::config::{
    Other, other_kind, sim_error, threads as check_threads, value_error, with_run,
};
use crate::runner::{self, Progress};
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyList};
use sim::experiment::arena::{ArenaPosts, ArenaSetup, Edges, PAIR_ANGLES_DEG};
use sim::experiment::crowd_stats::{CrowdStatistics, Dilute};
use sim::experiment::pair::PairSetup;
use sim::experiment::pair_stats::mean_square_theta;

/// Crowds of the configuration `config` (JSON text; its posts are not laid out), one for each
/// number in `robots` (1 to 60), each `runs` runs from seeds `seed`, `seed + 1`, ... (the
/// configuration's seed if None), `duration` s each on a floor `side` m a side with `edges`
/// `"periodic"` or `"walled"` (with a random field of posts of `post_radius` m covering
/// `post_fraction` of it, laid out afresh for each run, if given); beside them the dilute
/// limit from `pair_trials` pair trials at each of 30 to 180 degrees (0: none) and, among
/// posts, `post_trials` trials of a single post, as `scatter crowd --config` runs them.
/// `other` is `(amplitude, frequency, waves, body, segments)` of a second kind of robot, each
/// None for the crowd's (all None: one kind), and `other_share` of the robots are of it, as
/// `scatter crowd --other-*` (no dilute limit then). `threads` and `progress(finished)` as
/// for `ensemble`, counting pair trials, single-post trials and then runs.
///
/// Returns a dict: `summary` (the JSON of `crowd.json`) and `columns` (one row per run, the
/// columns of `crowd_runs.csv`). Raises ValueError for a bad configuration or arena.
#[pyfunction]
#[pyo3(signature = (config, robots, side=4.0, edges="periodic", duration=120.0, runs=3, seed=None, pair_trials=100, threads=None, progress=None, post_fraction=None, post_radius=sim::POST_RADIUS, other=(None, None, None, None, None), other_share=0.5, post_trials=400))]
#[allow(clippy::too_many_arguments)]
pub fn crowd<'py>(
    py: Python<'py>,
    config: &str,
    robots: Vec<usize>,
    side: f64,
    edges: &str,
    duration: f64,
    runs: u64,
    seed: Option<u64>,
    pair_trials: u64,
    threads: Option<usize>,
    progress: Option<Bound<'py, PyAny>>,
    post_fraction: Option<f64>,
    post_radius: f64,
    other: Other,
    other_share: f64,
    post_trials: u64,
) -> PyResult<Bound<'py, PyDict>> {
    // The configuration's trials are the pair trials per angle, as `scatter crowd` has them.
    let c = with_run(config, Some(pair_trials.max(1)), seed)?;
    let threads = check_threads(threads)?;
    let edges = match edges {
        "periodic" => Edges::Periodic,
        "walled" => Edges::Walled,
        other => {
            return Err(value_error(format!(
                "edges must be \"periodic\" or \"walled\", got {other:?}"
            )));
        }
    };
    let kind = other_kind(other)?.of(&c.physics);
    if robots.is_empty() || !(1..=1000).contains(&runs) {
        return Err(value_error(format!(
            "robots needs at least one number and runs must be 1 to 1000, got {} numbers and {runs}",
            robots.len()
        )));
    }
    if post_trials < 2 {
        return Err(value_error(format!(
            "post_trials must be at least 2, got {post_trials}"
        )));
    }
    let setups = py
        .detach(|| {
            robots
                .iter()
                .map(|&n| {
                    let posts = post_fraction.map(|area_fraction| ArenaPosts {
                        area_fraction,
                        radius: post_radius,
                    });
                    let setup = ArenaSetup::new(c.physics.clone(), n, (side, edges), duration)?
                        .with_posts(posts)?;
                    match kind {
                        Some(kind) => setup.with_mix(kind, other_share),
                        None => Ok(setup),
                    }
                })
                .collect::<Result<Vec<_>, _>>()
        })
        .map_err(sim_error)?;
    let mut progress = Progress::of(progress.as_ref());
    let mut pairs = Vec::new();
    // A dilute limit of pairs of one kind says nothing of a crowd of two.
    if pair_trials > 0 && kind.is_none() {
        for beta in PAIR_ANGLES_DEG {
            let setup = py
                .detach(|| PairSetup::new(c.physics.clone(), beta.to_radians()))
                .map_err(sim_error)?;
            let (records, interrupted) =
                runner::run_whole(py, pair_trials, threads, progress, &|i| {
                    setup.run(c.seed, i)
                })?;
            if interrupted {
                return Err(stopped_error());
            }
            progress = progress.map(|p| p.after(records.len()));
            if let Some(m) = mean_square_theta(&records) {
                pairs.push((beta.to_radians(), m));
            }
        }
    }
    let mut dilute = Dilute { pairs, post: None };
    if post_fraction.is_some() && pair_trials > 0 && kind.is_none() {
        let (single, stopped, after) =
            crate::field::single_post(py, &c, (post_radius, post_trials), threads, progress)?;
        if stopped {
            return Err(stopped_error());
        }
        let Some(single) = single else {
            return Err(value_error("the single-post ensemble measured no trials"));
        };
        (dilute.post, progress) = (Some(single), after);
    }
    let jobs: Vec<(usize, u64)> = (0..setups.len())
        .flat_map(|i| (0..runs).map(move |k| (i, k)))
        .collect();
    let (records, interrupted) =
        runner::run_whole(py, jobs.len() as u64, threads, progress, &|j| {
            let (i, k) = jobs[j as usize];
            setups[i].run(c.seed.wrapping_add(k))
        })?;
    if interrupted {
        return Err(stopped_error());
    }
    let crowds: Vec<CrowdStatistics> = setups
        .iter()
        .zip(records.chunks(runs as usize))
        .map(|(setup, runs)| CrowdStatistics::of(setup, runs, &dilute))
        .collect();
    let summary = sim::io::export::crowd_json(&c, (side, edges, duration), &dilute, &crowds);
    let out = PyDict::new(py);
    out.set_item("summary", summary.to_string())?;
    out.set_item("columns", columns(py, &crowds)?)?;
    Ok(out)
}

/// What a crowd study raises at Ctrl-C: it keeps nothing.
fn stopped_error() -> PyErr {
    pyo3::exceptions::PyKeyboardInterrupt::new_err("stopped by Ctrl-C")
}

/// One row per run: the columns of `crowd_runs.csv`.
fn columns<'py>(py: Python<'py>, crowds: &[CrowdStatistics]) -> PyResult<Bound<'py, PyList>> {
    let rows: Vec<(usize, &sim::experiment::arena::ArenaRecord)> = crowds
        .iter()
        .flat_map(|c| c.runs.iter().enumerate())
        .collect();
    let col = |f: &dyn Fn(&sim::experiment::arena::ArenaRecord) -> f64| {
        rows.iter().map(|(_, r)| f(r)).collect::<Vec<_>>()
    };
    let c = Columns::new(py);
    c.int("robots", rows.iter().map(|(_, r)| r.robots as i64))?;
    c.float("area_fraction", col(&|r| r.area_fraction))?;
    c.int("run", rows.iter().map(|(k, _)| *k as i64))?;
    c.float("distance_m", col(&|r| r.distance))?;
    c.int("collisions", rows.iter().map(|(_, r)| r.collisions as i64))?;
    c.int("wall_hits", rows.iter().map(|(_, r)| r.wall_hits as i64))?;
    c.float("collisions_per_metre", col(&|r| r.collisions_per_metre))?;
    c.float(
        "mean_free_path_m",
        col(&|r| r.mean_free_path.unwrap_or(f64::NAN)),
    )?;
    c.float("turn_per_metre_rad2", col(&|r| r.turn_per_metre))?;
    c.float("polar_order", col(&|r| r.polar_order))?;
    c.int("jammed", rows.iter().map(|(_, r)| r.jammed as i64))?;
    c.float("jammed_time", col(&|r| r.jammed_time))?;
    Ok(c.into_list())
}
