//! `scatter ensemble`: an ensemble of trials (or one shard of it) and its files.

use crate::ensemble_io::write_ensemble;
use crate::output::OutputArgs;
use crate::physics_args::PhysicsArgs;
use crate::trials;
use anyhow::Result;
use sim::{Config, Placement, Plan, Setup, Shard};

/// The options of `scatter ensemble`.
#[derive(clap::Args)]
pub struct Args {
    #[command(flatten)]
    physics: PhysicsArgs,
    /// Number of trials.
    #[arg(long, default_value_t = 100)]
    trials: u64,
    /// Seed for random placement and for the bootstrap.
    #[arg(long, default_value_t = 1)]
    seed: u64,
    /// Place on an even grid instead of at random.
    #[arg(long)]
    grid: bool,
    /// Run only shard `i` of `n` (trials with index % n == i), e.g. `--shard 0/4`.
    #[arg(long, value_parser = Shard::parse)]
    shard: Option<Shard>,
    /// Worker threads (default: every core).
    #[arg(long)]
    threads: Option<usize>,
    /// Resamples for the placement-noise model (the paper used 10,000).
    #[arg(long, default_value_t = 10_000)]
    noise_resamples: usize,
    #[command(flatten)]
    output: OutputArgs,
}

/// Runs `scatter ensemble`.
pub fn run(args: &Args) -> Result<()> {
    let placement = if args.grid {
        Placement::Grid
    } else {
        Placement::Random
    };
    let config = args.physics.config(Config {
        placement,
        trials: args.trials,
        seed: args.seed,
        ..Config::default()
    })?;
    trials::limit_threads(args.threads)?;
    let setup = Setup::new(config.physics, config.time_cap)?;
    let plan = Plan::new(setup, config.placement, config.seed, config.trials)
        .sharded(args.shard.unwrap_or_default());
    let ensemble = trials::run(&plan, "");
    write_ensemble(
        args.output.dir(),
        &plan.setup,
        &ensemble,
        plan.seed,
        args.noise_resamples,
    )
}
