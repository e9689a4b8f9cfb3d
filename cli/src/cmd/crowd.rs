//! `scatter crowd`: crowds of robots in a square arena, periodic or walled, against density. Per number of
//! robots, `--runs` runs from seeds `--seed`, `--seed + 1`, ...: collisions per robot per
//! metre, the mean free path, the heading's turn per metre and autocorrelation, the polar
//! order and jams, each as the mean over runs with its standard error; beside the turn per
//! metre, the dilute limit's, from a pair ensemble at crossing angles 30 to 180 degrees.
//!
//! Writes `crowd.json` to stdout or `--out DIR`; with `--out`, also `crowd_runs.csv` (a row a
//! run) and `crowd_turn.svg` (the turn per metre, measured and predicted, against the area
//! fraction).

use crate::figures::crowd as figures;
use crate::output::{OutputArgs, emit, write};
use crate::physics_args::PhysicsArgs;
use crate::results::crowd::{Density, Mean};
use crate::{progress, trials};
use anyhow::{Context as _, Result, ensure};
use rayon::prelude::*;
use sim::Config;
use sim::experiment::arena::{self, ArenaRecord, ArenaSetup, Edges};
use sim::experiment::pair::PairSetup;
use sim::experiment::pair_stats::mean_square_theta;

/// The crossing angles of the pair ensemble behind the dilute limit, degrees.
const PAIR_ANGLES: [f64; 6] = [30.0, 60.0, 90.0, 120.0, 150.0, 180.0];

/// The options of `scatter crowd`.
#[derive(clap::Args)]
pub struct Args {
    #[command(flatten)]
    physics: PhysicsArgs,
    /// Robots in the arena, one crowd for each (1 to 60).
    #[arg(long, value_delimiter = ',', default_value = "2,5,10,20")]
    robots: Vec<usize>,
    /// The arena's inner side, m (0.5 to 20; periodic, more than twice as far as two robots
    /// reach: 3.1 m for the paper's body).
    #[arg(long, default_value_t = 4.0, allow_negative_numbers = true)]
    side: f64,
    /// The arena's edges: periodic (a robot leaving across one side comes back across the
    /// other) or walled.
    #[arg(long, value_enum, default_value = "periodic")]
    edges: EdgesArg,
    /// How long each run lasts, s (1 to 3600).
    #[arg(long, default_value_t = 120.0, allow_negative_numbers = true)]
    duration: f64,
    /// Runs per crowd, from seeds `--seed` on.
    #[arg(long, default_value_t = 3)]
    runs: u64,
    /// The first run's seed.
    #[arg(long, default_value_t = 1)]
    seed: u64,
    /// Pair trials per crossing angle for the dilute limit (0: no prediction).
    #[arg(long, default_value_t = 100)]
    pair_trials: u64,
    /// Worker threads (default: every core).
    #[arg(long)]
    threads: Option<usize>,
    #[command(flatten)]
    output: OutputArgs,
}

/// `--edges`.
#[derive(Clone, Copy, clap::ValueEnum)]
enum EdgesArg {
    Periodic,
    Walled,
}

/// Runs `scatter crowd`.
pub fn run(args: &Args) -> Result<()> {
    args.physics.no_obstacles("crowd")?;
    trials::limit_threads(args.threads)?;
    ensure!(
        !args.robots.is_empty(),
        "--robots needs at least one number"
    );
    ensure!(
        (1..=1000).contains(&args.runs),
        "--runs must be 1 to 1000, got {}",
        args.runs
    );
    let config = args.physics.config(Config {
        trials: args.pair_trials.max(1),
        seed: args.seed,
        ..Config::default()
    })?;
    let setups = args
        .robots
        .iter()
        .map(|&n| {
            let edges = match args.edges {
                EdgesArg::Periodic => Edges::Periodic,
                EdgesArg::Walled => Edges::Walled,
            };
            ArenaSetup::new(config.physics.clone(), n, (args.side, edges), args.duration)
        })
        .collect::<Result<Vec<_>, _>>()
        .context("--robots, --side or --duration")?;
    let pairs = pair_turns(&config, args.pair_trials)?;
    let jobs: Vec<(usize, u64)> = (0..setups.len())
        .flat_map(|i| (0..args.runs).map(move |k| (i, k)))
        .collect();
    let bar = progress::trials(jobs.len() as u64, "crowd runs");
    let records = jobs
        .par_iter()
        .map(|&(i, k)| {
            let record = setups[i].run(args.seed.wrapping_add(k));
            bar.inc(1);
            record.with_context(|| format!("{} robots, seed {}", setups[i].robots, args.seed + k))
        })
        .collect::<Result<Vec<_>>>()?;
    bar.finish();
    let densities: Vec<Density> = setups
        .iter()
        .zip(records.chunks(args.runs as usize))
        .map(|(setup, runs)| density(setup, runs, &pairs))
        .collect();
    emit(
        args.output.dir(),
        "crowd.json",
        &serde_json::json!({
            "schema": "scatter.crowd/1",
            "config": config,
            "side_m": args.side,
            "edges": setups.first().map(|s| s.edges),
            "duration_s": args.duration,
            "pair_mean_square_theta": pairs.iter().map(|&(b, m)| serde_json::json!({
                "beta_deg": b.to_degrees(), "rad2": m,
            })).collect::<Vec<_>>(),
            "densities": densities,
        }),
    )?;
    if let Some(dir) = args.output.dir() {
        write(dir, "crowd_runs.csv", figures::runs_csv(&densities))?;
        write(dir, "crowd_turn.svg", figures::turn(&densities))?;
    }
    Ok(())
}

/// Per crossing angle (rad), the mean squared theta of `trials` pair trials that met and
/// parted (none with no trials).
fn pair_turns(config: &Config, trials: u64) -> Result<Vec<(f64, f64)>> {
    if trials == 0 {
        return Ok(Vec::new());
    }
    let mut out = Vec::new();
    for beta in PAIR_ANGLES {
        let setup = PairSetup::new(config.physics.clone(), beta.to_radians())?;
        let records = (0..trials)
            .into_par_iter()
            .map(|i| setup.run(config.seed, i))
            .collect::<Result<Vec<_>, _>>()?;
        if let Some(m) = mean_square_theta(&records) {
            out.push((beta.to_radians(), m));
        }
    }
    Ok(out)
}

/// The means of one crowd's `runs`.
fn density(setup: &ArenaSetup, runs: &[ArenaRecord], pairs: &[(f64, f64)]) -> Density {
    let rate = Mean::of(runs.iter().map(|r| r.collisions_per_metre));
    let lags = runs
        .iter()
        .map(|r| r.autocorrelation.len())
        .min()
        .unwrap_or(0);
    Density {
        robots: setup.robots,
        area_fraction: setup.area_fraction(),
        collisions_per_metre: rate,
        mean_free_path: {
            let (distance, collisions) = runs
                .iter()
                .fold((0.0, 0), |(d, c), r| (d + r.distance, c + r.collisions));
            (collisions > 0).then(|| distance / collisions as f64)
        },
        turn_per_metre: Mean::of(runs.iter().map(|r| r.turn_per_metre)),
        dilute_turn_per_metre: rate.and_then(|r| arena::dilute_turn_per_metre(r.mean, pairs)),
        autocorrelation: (0..lags)
            .filter_map(|k| Mean::of(runs.iter().map(|r| r.autocorrelation[k])))
            .collect(),
        polar_order: Mean::of(runs.iter().map(|r| r.polar_order)),
        jammed: Mean::of(runs.iter().map(|r| r.jammed as f64 / r.robots as f64)),
        runs: runs.to_vec(),
    }
}
