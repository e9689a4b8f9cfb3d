//! `scatter pair`: two robots meeting at crossing angles beta, on an open floor (the physics
//! options' posts are not laid out). Per angle, an ensemble of
//! trials (both robots' starts spread over one undulation and the free path's lateral swing,
//! from the seed): each robot's theta, what touched first, the contact times; and the
//! ensemble's theta_70 per robot with its interval, whether the meeting repels or attracts,
//! tau_max,70 and the correlation of |theta| with tau_max.
//!
//! With `--other-frequency` or `--other-amplitude`, robot 1 runs a gait of its own, and
//! `--beta 0` has it start behind robot 0 and overtake it; with `--other-body` or
//! `--other-segments`, it is built of a body of its own (and may overtake if faster).
//!
//! Writes `pair.json` (the configuration, each angle's set-up and statistics) to stdout or
//! `--out DIR`; with `--out`, also `pair_trials.csv` (a row a trial), `pair_theta70.svg`
//! (theta_70 per robot against beta), `pair_theta.svg` (theta's distribution at each angle)
//! and `pair_map_<beta>.png` (each angle's map of head paths).

use crate::figures::pair as figures;
use crate::output::{OutputArgs, emit, write};
use crate::physics_args::{PhysicsArgs, parse_body};
use crate::{progress, trials};
use anyhow::{Context as _, Result, ensure};
use rayon::prelude::*;
use sim::Config;
use sim::experiment::other_kind::OtherKind;
use sim::experiment::pair::{PairRecord, PairSetup};
use sim::experiment::pair_stats::PairStatistics;

/// The options of `scatter pair`.
#[derive(clap::Args)]
pub struct Args {
    #[command(flatten)]
    physics: PhysicsArgs,
    /// Crossing angles, degrees (10 to 180 either way): robot 1's path is robot 0's turned by
    /// beta; 180 is head-on.
    #[arg(
        long,
        value_delimiter = ',',
        default_value = "45,90,135,180",
        allow_hyphen_values = true
    )]
    beta: Vec<f64>,
    /// Robot 1's own undulation frequency, Hz (default: robot 0's, the physics options'). With
    /// a gait or body of its own, beta may be 0: robot 1 starts behind robot 0 and overtakes
    /// it, if it is faster.
    #[arg(long, allow_negative_numbers = true)]
    other_frequency: Option<f64>,
    /// Robot 1's own joint amplitude zeta_max, rad (default: its body's with --other-body,
    /// otherwise robot 0's).
    #[arg(long, allow_negative_numbers = true)]
    other_amplitude: Option<f64>,
    /// Robot 1's own body, `paper` or `robot`, as --body (default: robot 0's).
    #[arg(long, value_parser = parse_body)]
    other_body: Option<sim::Body>,
    /// Robot 1's segments, head and tail included (default: its body's).
    #[arg(long)]
    other_segments: Option<usize>,
    /// Trials per angle.
    #[arg(long, default_value_t = 200)]
    trials: u64,
    /// Seed for the starts and the bootstrap, the same at every angle.
    #[arg(long, default_value_t = 1)]
    seed: u64,
    /// Worker threads (default: every core).
    #[arg(long)]
    threads: Option<usize>,
    #[command(flatten)]
    output: OutputArgs,
}

/// One angle's ensemble.
struct Angle {
    setup: PairSetup,
    records: Vec<PairRecord>,
    statistics: PairStatistics,
}

/// Runs `scatter pair`.
pub fn run(args: &Args) -> Result<()> {
    args.physics.no_obstacles("pair")?;
    trials::limit_threads(args.threads)?;
    let config = args.physics.config(Config {
        trials: args.trials,
        seed: args.seed,
        ..Config::default()
    })?;
    ensure!(!args.beta.is_empty(), "--beta needs at least one angle");
    let mut angles = Vec::new();
    let other = OtherKind {
        amplitude: args.other_amplitude,
        frequency: args.other_frequency,
        body: args.other_body,
        segments: args.other_segments,
        ..OtherKind::default()
    };
    let betas: Vec<f64> = args.beta.iter().map(|b| b.to_radians()).collect();
    let setups = PairSetup::at_angles(&config.physics, &betas, other.of(&config.physics))
        .context("--beta or robot 1's own gait or body (--other-*)")?;
    for (setup, beta) in setups.into_iter().zip(&args.beta) {
        let bar = progress::trials(config.trials, &format!("beta {beta} deg"));
        let records = (0..config.trials)
            .into_par_iter()
            .map(|i| {
                let record = setup.run(config.seed, i);
                bar.inc(1);
                record
            })
            .collect::<Result<Vec<_>, _>>()?;
        bar.finish();
        let statistics = PairStatistics::of(&records, config.seed);
        angles.push(Angle {
            setup,
            records,
            statistics,
        });
    }
    let summary: Vec<_> = angles.iter().map(|a| (&a.setup, &a.statistics)).collect();
    let json = sim::io::export::pair_json(&config, &summary);
    emit(args.output.dir(), "pair.json", &json)?;
    if let Some(dir) = args.output.dir() {
        let rows = angles.iter().map(|a| (a.setup.beta, a.records.as_slice()));
        write(dir, "pair_trials.csv", figures::trials_csv(rows))?;
        let points = angles.iter().map(|a| (a.setup.beta, &a.statistics));
        write(dir, "pair_theta70.svg", figures::theta_70(points))?;
        let rows = angles.iter().map(|a| (a.setup.beta, a.records.as_slice()));
        write(dir, "pair_theta.svg", figures::theta_distribution(rows))?;
        for a in &angles {
            let name = format!("pair_map_{:.0}.png", a.setup.beta.to_degrees());
            crate::figures::ensemble::rgb_png(
                figures::map_rgb(&a.records, a.setup.grid()),
                &dir.join(name),
            )?;
        }
    }
    Ok(())
}
