//! `scatter crowd`: crowds of robots in a square arena, periodic or walled, against density. Per number of
//! robots, `--runs` runs from seeds `--seed`, `--seed + 1`, ...: collisions per robot per
//! metre, the mean free path, the heading's turn per metre and autocorrelation, the polar
//! order and jams, each as the mean over runs with its standard error; beside the turn per
//! metre, the dilute limit's, from a pair ensemble at crossing angles 30 to 180 degrees.
//!
//! With `--post-fraction`, the arena holds a random field of posts as well (each run its own;
//! on a periodic floor, repeating across its edges), and each crowd counts collisions with
//! posts per metre; the dilute limit then adds what the posts turn a robot by, from a
//! single post's ensemble of `--post-trials` trials, and predicts the collisions with posts.
//!
//! With `--other-amplitude`, `--other-frequency`, `--other-waves`, `--other-body` or
//! `--other-segments`, `--other-share` of the robots (the last placed) are of a second kind: a
//! second gait, on a body of their own if one is given. Each crowd then gives each kind's
//! collisions per metre and turn per metre as well; the dilute limit, built from pairs of one
//! kind, is not predicted for it.
//!
//! Writes `crowd.json` to stdout or `--out DIR`; with `--out`, also `crowd_runs.csv` (a row a
//! run) and `crowd_turn.svg` (the turn per metre, measured and predicted, against the area
//! fraction).

use crate::figures::crowd as figures;
use crate::output::{OutputArgs, emit, write};
use crate::physics_args::{PhysicsArgs, parse_body};
use crate::{progress, trials};
use anyhow::{Context as _, Result, ensure};
use rayon::prelude::*;
use sim::Config;
use sim::experiment::arena::{ArenaPosts, ArenaSetup, Edges, PAIR_ANGLES_DEG};
use sim::experiment::crowd_stats::{CrowdStatistics, Dilute};
use sim::experiment::other_kind::OtherKind;
use sim::experiment::pair::PairSetup;
use sim::experiment::pair_stats::mean_square_theta;
use sim::io::export::crowd_json;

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
    /// Posts standing in the arena: their share of its floor (0.001 to 0.3), a random field
    /// laid out afresh for each run (default: none).
    #[arg(long)]
    post_fraction: Option<f64>,
    /// The posts' radius, m (0.005 to 0.1).
    #[arg(long, default_value_t = sim::POST_RADIUS)]
    post_radius: f64,
    /// A second kind of robot: its gait's amplitude zeta_max, rad (default: its body's with
    /// --other-body, otherwise the crowd's).
    #[arg(long, allow_negative_numbers = true)]
    other_amplitude: Option<f64>,
    /// The second kind's gait frequency, Hz, at least the crowd's (default: the crowd's). Each
    /// robot's heading is read once each of the crowd's gait periods, over its own last
    /// period.
    #[arg(long, allow_negative_numbers = true)]
    other_frequency: Option<f64>,
    /// The second kind's waves on the body (default: the crowd's).
    #[arg(long, allow_negative_numbers = true)]
    other_waves: Option<f64>,
    /// The second kind's body, `paper` or `robot`, as --body (default: the crowd's).
    #[arg(long, value_parser = parse_body)]
    other_body: Option<sim::Body>,
    /// The second kind's segments, head and tail included (default: its body's).
    #[arg(long)]
    other_segments: Option<usize>,
    /// The share of robots of the second kind, the last placed (0 to 1).
    #[arg(long, default_value_t = 0.5, allow_negative_numbers = true)]
    other_share: f64,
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
    /// Among posts, trials of the single-post ensemble behind the dilute limit (2 or more).
    #[arg(long, default_value_t = 400)]
    post_trials: u64,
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
    let other = other_kind(args, &config);
    let setups = args
        .robots
        .iter()
        .map(|&n| {
            let edges = match args.edges {
                EdgesArg::Periodic => Edges::Periodic,
                EdgesArg::Walled => Edges::Walled,
            };
            let posts = args.post_fraction.map(|area_fraction| ArenaPosts {
                area_fraction,
                radius: args.post_radius,
            });
            let setup =
                ArenaSetup::new(config.physics.clone(), n, (args.side, edges), args.duration)?
                    .with_posts(posts)?;
            match other {
                Some(kind) => setup.with_mix(kind, args.other_share),
                None => Ok(setup),
            }
        })
        .collect::<Result<Vec<_>, _>>()
        .context("--robots, --side, --duration, the posts or the second kind of robot")?;
    ensure!(
        args.post_trials >= 2,
        "--post-trials must be at least 2, got {}",
        args.post_trials
    );
    // A dilute limit of pairs of one gait says nothing of a crowd of two.
    let pair_trials = if other.is_some() { 0 } else { args.pair_trials };
    let dilute = Dilute {
        pairs: pair_turns(&config, pair_trials)?,
        post: match args.post_fraction {
            Some(_) if pair_trials > 0 => Some(trials::single_post(
                &config.physics,
                config.time_cap,
                (args.post_radius, args.seed, args.post_trials),
            )?),
            _ => None,
        },
    };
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
    let densities: Vec<CrowdStatistics> = setups
        .iter()
        .zip(records.chunks(args.runs as usize))
        .map(|(setup, runs)| CrowdStatistics::of(setup, runs, &dilute))
        .collect();
    let edges = setups.first().map_or(Edges::Periodic, |s| s.edges);
    let json = crowd_json(
        &config,
        (args.side, edges, args.duration),
        &dilute,
        &densities,
    );
    emit(args.output.dir(), "crowd.json", &json)?;
    if let Some(dir) = args.output.dir() {
        write(dir, "crowd_runs.csv", figures::runs_csv(&densities))?;
        write(dir, "crowd_turn.svg", figures::turn(&densities))?;
    }
    Ok(())
}

/// The second kind of robot, if an `--other-` option asks for one ([`OtherKind::of`]).
fn other_kind(args: &Args, config: &Config) -> Option<(sim::Gait, Option<sim::Robot>)> {
    let kind = OtherKind {
        amplitude: args.other_amplitude,
        frequency: args.other_frequency,
        waves: args.other_waves,
        body: args.other_body,
        segments: args.other_segments,
    };
    kind.of(&config.physics)
}

/// Per crossing angle (rad), the mean squared theta of `trials` pair trials that met and
/// parted (none with no trials).
fn pair_turns(config: &Config, trials: u64) -> Result<Vec<(f64, f64)>> {
    if trials == 0 {
        return Ok(Vec::new());
    }
    let mut out = Vec::new();
    for beta in PAIR_ANGLES_DEG {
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
