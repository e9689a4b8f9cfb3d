//! `scatter ensemble`: an ensemble of trials (or one shard of it) and its files; with `--out`,
//! its trials kept in a journal as they finish, from which `--resume` continues (see
//! [`crate::journal`]).

use crate::journal::{self, Journal};
use crate::output::OutputArgs;
use crate::physics_args::PhysicsArgs;
use crate::results::ensemble::write_ensemble;
use crate::trials;
use anyhow::{Result, ensure};
use sim::{MapGrid, Plan, Setup, Shard};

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
    /// Width of the box the heads start in, cm, about the same centre [default: the head's
    /// lateral swing, or for a row its gap and one post]. At least twice the swing, the post
    /// and the body's width together, and every start from which the robot can touch a
    /// single post is in it.
    #[arg(long, allow_negative_numbers = true)]
    box_width: Option<f64>,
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
    /// Continue the run whose journal is in `--out DIR`: skip the trials it holds, run the
    /// rest, and write the files an uninterrupted run writes. Without a journal there, start
    /// from the first trial.
    #[arg(long)]
    resume: bool,
}

/// Runs `scatter ensemble`.
pub fn run(args: &Args) -> Result<()> {
    ensure!(
        !args.resume || args.output.dir().is_some(),
        "--resume needs --out DIR, where the journal is"
    );
    let config = args.physics.run(args.grid, args.trials, args.seed)?;
    trials::limit_threads(args.threads)?;
    let mut setup = Setup::new(config.physics, config.time_cap)?;
    if let Some(cm) = args.box_width {
        ensure!(
            (1.0..=1000.0).contains(&cm),
            "--box-width {cm}: the box must be 1 to 1000 cm wide"
        );
        let b = &mut setup.placement_box;
        b.min.x -= (cm / 100.0 - b.size.x) / 2.0;
        b.size.x = cm / 100.0;
    }
    let plan = Plan::new(setup, config.placement, config.seed, config.trials)
        .sharded(args.shard.unwrap_or_default());
    let out = args.output.dir();
    let journal = match out {
        Some(dir) => {
            let journal = Journal::ensemble(dir, &plan, &MapGrid::default())?;
            journal::check(dir, std::slice::from_ref(&journal), args.resume)?;
            Some(journal)
        }
        None => None,
    };
    let ensemble = trials::run(&plan, "", journal.as_ref())?;
    write_ensemble(out, &plan.setup, &ensemble, plan.seed, args.noise_resamples)
}
