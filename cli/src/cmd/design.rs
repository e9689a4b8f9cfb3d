//! `scatter design`: search for the layout of `--count` posts in a region that best steers a
//! beam of robots to a target heading (`--objective steer --target DEG`), or sorts two gaits
//! apart (`--objective sort` with `--other-amplitude` or `--other-frequency`), sends them off
//! as nearly parallel as it can (`--objective collimate`, behind a `--diffuser` that spreads
//! them first), or sends as many as it can off inside a window of headings (`--objective gate
//! --target DEG --window DEG`); then verify it
//! on fresh trials beside the baselines (no posts, one post, a row, a lattice).
//!
//! The search is CMA-ES ([`crate::search`]); each generation's candidates run the same starts.
//! Writes `design.json` (the space, every generation's scores, the layout, and the fresh
//! trials' objective with its interval beside each baseline's) to stdout or `--out DIR`; with
//! `--out`, also `design_curve.svg` (the search's scores per generation), `design_map.png` (the
//! fresh trials' head paths through the layout; to sort, `design_map_1.png` is the second
//! gait's) and `design_config.json` (the layout as a
//! configuration, for `scatter ensemble --config`). With `--out`, the search keeps a journal
//! there (`crate::design_journal`), and `--resume` goes on with it.

use crate::design_journal::Journal;
use crate::figures::design as figures;
use crate::output::{emit, write};
use crate::search::{self, Generation, Options, Searched};
use crate::{progress, trials};
use anyhow::{Result, ensure};
pub use options::Args;
use options::{check_search, design_setup, objective, space, start, start_point};
use rayon::prelude::*;
use serde::Serialize;
use sim::Shard;
use sim::experiment::TrialRecord;
use sim::experiment::design::{Baseline, DesignSetup, Space, fresh_seed};
use sim::experiment::design_score::{Objective, beats_every_baseline, lost, mean_headings};
use sim::stats::quantile::Estimate;
use sim::world::{Post, PostLayout};

mod options;

/// One layout's fresh trials, summed up.
#[derive(Serialize)]
struct Verified {
    name: String,
    posts: Vec<Post>,
    /// The objective (degrees; for gate, percent), with its 95 % interval (lower is better).
    objective: Option<Estimate>,
    /// Each gait's mean exit heading, degrees.
    mean_headings: Vec<Option<f64>>,
    /// Trials not measured or unphysical, each gait.
    lost: Vec<usize>,
}

/// What `design.json` holds.
#[derive(Serialize)]
struct Report<'a> {
    objective: Objective,
    space: Space,
    beam: f64,
    physics: &'a sim::PhysicsConfig,
    other_gait: Option<sim::Gait>,
    /// The posts every layout has in front of the region.
    diffuser: &'a [Post],
    search: SearchReport<'a>,
    fresh: FreshReport,
}

#[derive(Serialize)]
struct SearchReport<'a> {
    seed: u64,
    trials: u64,
    evaluations: usize,
    stopped: &'a str,
    generations: &'a [Generation],
    /// The layout's point in the unit cube (its family's coordinates).
    coordinates: &'a [f64],
    /// The generation after which the layout was the search's mean (`null`: the start).
    picked: Option<usize>,
    /// The layout's score on the selection trials (with no generations, the start's on the
    /// first generation's trials), in the objective's unit.
    score: f64,
    /// The start's score on the selection trials.
    start_score: Option<f64>,
}

#[derive(Serialize)]
struct FreshReport {
    seed: u64,
    trials: u64,
    /// How far the design's posts break the smallest gap, m (a design counts only at 0).
    shortfall: f64,
    design: Verified,
    baselines: Vec<Verified>,
    /// The best baseline's name (lowest objective).
    best_baseline: Option<String>,
    /// Whether the design keeps the gap (to [`sim::experiment::design::GAP_TOLERANCE`]) and its interval lies wholly
    /// below every baseline's.
    beats_every_baseline: bool,
}

/// Runs `scatter design`.
pub fn run(args: &Args) -> Result<()> {
    args.physics.no_obstacles("design")?;
    trials::limit_threads(args.threads)?;
    let config = args.physics.config(sim::Config::default())?;
    let (objective, other) = objective(args, &config.physics)?;
    let space = space(args)?;
    check_search(args)?;
    let design = design_setup(args, &config, space, other)?;
    let given = args
        .start
        .as_deref()
        .map(|f| start(f, &space, &design.diffuser))
        .transpose()?;
    let options = Options {
        generations: args.generations,
        population: args.population,
        trials: args.trials,
        seed: args.seed,
        sigma: args.sigma,
        shard: shard(args),
    };
    let start = start_point(given.as_deref(), &space, objective);
    let journal = open_journal(args, &config, &design, objective, &start)?;
    if let Some(j) = journal.as_ref().filter(|j| j.len() > 0) {
        eprintln!("resuming: {} candidates' scores from the journals", j.len());
    }
    let searched = search::search(&design, objective, start, options, journal.as_ref(), |g| {
        eprintln!(
            "generation {:>3}: best {:8.3}, median {:8.3}, sigma {:.3}",
            g.generation, g.best, g.median, g.sigma
        );
    })?;
    let mut found = match (searched, args.shard) {
        (
            Searched::Waiting {
                generation,
                waiting,
            },
            Some(shard),
        ) => {
            eprintln!(
                "shard {}/{}: its share of generation {generation} is scored; {waiting} of its \
                 candidates are other shards': run again with --resume once they have scored \
                 them",
                shard.index, shard.count
            );
            return Ok(());
        }
        (Searched::Waiting { .. }, None) => {
            anyhow::bail!("the search waited for a shard although it is not cut into shards")
        }
        (Searched::Found(_), Some(shard)) => {
            eprintln!(
                "shard {}/{}: every generation is scored; run once more without --shard, \
                 with --resume, to verify the layout and write its files",
                shard.index, shard.count
            );
            return Ok(());
        }
        (Searched::Found(found), None) => found,
    };
    if let Some(journal) = journal {
        journal.finish()?;
    }
    if let (0, Some(posts)) = (args.generations, given) {
        // Verifying a layout: its own posts, not their round trip through the unit cube.
        found.posts = posts;
    }
    report(args, &config, &design, objective, &found)
}

/// The share of the search this run scores: `--shard`'s, or the whole.
fn shard(args: &Args) -> Shard {
    args.shard.unwrap_or(Shard::WHOLE)
}

/// Verifies `found` on fresh trials beside the baselines, and writes `design.json` (and with
/// `--out`, the curve, the maps and the layout).
fn report(
    args: &Args,
    config: &sim::Config,
    design: &DesignSetup,
    objective: Objective,
    found: &search::Found,
) -> Result<()> {
    let space = design.space;
    let fresh = fresh_seed(args.seed, args.generations as u64);
    let (verified, records) = verify(design, objective, "design", &found.posts, fresh, args);
    let baselines: Vec<Verified> = Baseline::ALL
        .iter()
        .map(|b| verify(design, objective, b.name(), &b.posts(&space), fresh, args).0)
        .collect();
    let shortfall = space.shortfall(&found.posts);
    let report = Report {
        objective,
        space,
        beam: design.beam,
        physics: &config.physics,
        other_gait: design.other_gait(),
        diffuser: &design.diffuser,
        search: SearchReport {
            seed: args.seed,
            trials: args.trials,
            evaluations: found.evaluations,
            stopped: &found.stopped,
            generations: &found.history,
            coordinates: &found.x,
            picked: found.picked,
            score: found.score,
            start_score: found.start_score,
        },
        fresh: FreshReport::of(fresh, args.fresh, verified, baselines, shortfall),
    };
    emit(args.output.dir(), "design.json", &report)?;
    if let Some(dir) = args.output.dir() {
        write_files(dir, design, found, &records, config, objective)?;
    }
    Ok(())
}

impl FreshReport {
    /// The fresh trials' report: the best baseline, and whether the design beats them all.
    fn of(
        seed: u64,
        trials: u64,
        design: Verified,
        baselines: Vec<Verified>,
        shortfall: f64,
    ) -> Self {
        // A baseline with no objective let fewer than two robots through: the worst score
        // there is, which any design with one beats.
        let best = baselines
            .iter()
            .filter_map(|b| Some((b, b.objective?)))
            .min_by(|a, b| a.1.value.total_cmp(&b.1.value))
            .map(|(b, _)| b.name.clone());
        let estimates: Vec<_> = baselines.iter().map(|b| b.objective).collect();
        let beats = beats_every_baseline(design.objective.as_ref(), &estimates, shortfall);
        Self {
            seed,
            trials,
            shortfall,
            design,
            baselines,
            best_baseline: best,
            beats_every_baseline: beats,
        }
    }
}

/// The design's files beside `design.json`: the curve, each gait's map, the layout.
fn write_files(
    dir: &std::path::Path,
    design: &DesignSetup,
    found: &search::Found,
    records: &[Vec<TrialRecord>],
    config: &sim::Config,
    objective: Objective,
) -> Result<()> {
    write(
        dir,
        "design_curve.svg",
        figures::curve(&found.history, objective.unit()),
    )?;
    for (k, gait) in records.iter().enumerate() {
        let name = if k == 0 {
            "design_map.png".to_string()
        } else {
            format!("design_map_{k}.png")
        };
        let setup = design.setup(k, &found.posts);
        crate::figures::ensemble::rgb_png(
            figures::map_rgb(gait, &setup, &design.space),
            &dir.join(name),
        )?;
    }
    let mut layout = config.clone();
    // The diffuser first, as `start` reads it back.
    layout.physics.posts = PostLayout::Custom {
        posts: design.laid(&found.posts),
    };
    write(dir, "design_config.json", layout.to_json())
}

/// The search's journal in `--out`, if there is one: everything that decides its candidates
/// and their scores, but the number of generations, names it.
fn open_journal(
    args: &Args,
    config: &sim::Config,
    design: &DesignSetup,
    objective: Objective,
    start: &[f64],
) -> Result<Option<Journal>> {
    let Some(dir) = args.output.dir() else {
        ensure!(!args.resume, "--resume needs --out, where the journal is");
        return Ok(None);
    };
    if args.generations == 0 {
        // Only verifying: nothing to keep.
        return Ok(None);
    }
    let search = serde_json::json!({
        "scatter": env!("CARGO_PKG_VERSION"),
        "records_version": sim::experiment::trial::RECORDS_VERSION,
        "objective": objective,
        "space": design.space,
        "beam": design.beam,
        "physics": config.physics,
        "time_cap": config.time_cap,
        "other_gait": design.other_gait(),
        "diffuser": design.diffuser,
        "seed": args.seed,
        "trials": args.trials,
        "population": args.population,
        "sigma": args.sigma,
        "start": start,
    });
    Journal::open(dir, search, args.resume, shard(args)).map(Some)
}

/// `posts`' fresh trials, summed up, and the trials.
fn verify(
    design: &DesignSetup,
    objective: Objective,
    name: &str,
    posts: &[Post],
    seed: u64,
    args: &Args,
) -> (Verified, Vec<Vec<TrialRecord>>) {
    let records = run_fresh(design, posts, seed, args.fresh, name);
    let verified = Verified {
        name: name.into(),
        posts: posts.to_vec(),
        objective: objective.estimate(&records, args.seed),
        mean_headings: mean_headings(&records),
        lost: lost(&records),
    };
    (verified, records)
}

/// Each gait's `trials` fresh trials through `posts`, on every thread, in index order.
fn run_fresh(
    design: &DesignSetup,
    posts: &[Post],
    seed: u64,
    trials: u64,
    name: &str,
) -> Vec<Vec<TrialRecord>> {
    let plans = design.plans(posts, seed, trials);
    let bar = progress::trials(trials * plans.len() as u64, &format!("fresh: {name}"));
    let records = plans
        .iter()
        .map(|plan| {
            (0..trials)
                .into_par_iter()
                .map(|i| {
                    let record = plan.run(i);
                    bar.inc(1);
                    record
                })
                .collect()
        })
        .collect();
    bar.finish();
    records
}
