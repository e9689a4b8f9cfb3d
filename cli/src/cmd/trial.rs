//! `scatter trial`: one trial, its measurements and the head's path; with `--out` on an engine
//! whose joints can depart from the gait, each servo's torque and each joint's tracking error
//! over the trial too (`servos.csv`, `servo_torques.svg`, `tracking_errors.svg`).

use crate::checks;
use crate::figures::servo::ServoTrace;
use crate::output::{OutputArgs, emit};
use crate::physics_args::PhysicsArgs;
use anyhow::Result;
use sim::glam::DVec2;
use sim::{Plan, Setup};

/// The options of `scatter trial`.
#[derive(clap::Args)]
pub struct Args {
    #[command(flatten)]
    physics: PhysicsArgs,
    /// Seed for random placement.
    #[arg(long, default_value_t = 1)]
    seed: u64,
    /// Index of the trial within its ensemble.
    #[arg(long, default_value_t = 0)]
    index: u64,
    /// Place on an even grid of `--trials` starts instead of at random.
    #[arg(long)]
    grid: bool,
    /// Ensemble size, for grid placement.
    #[arg(long, default_value_t = 100)]
    trials: u64,
    /// Explicit head start `X,Z` in cm, relative to the first post's centre.
    #[arg(long, value_parser = parse_place, allow_hyphen_values = true)]
    place: Option<DVec2>,
    #[command(flatten)]
    output: OutputArgs,
}

/// Reads `X,Z` in cm as `(x, z)` in m.
fn parse_place(text: &str) -> Result<DVec2, String> {
    let parts: Vec<&str> = text.split(',').collect();
    let [x, z] = parts.as_slice() else {
        return Err("expected X,Z in cm, e.g. --place 3.5,-40".into());
    };
    let number = |s: &str| {
        s.trim()
            .parse::<f64>()
            .ok()
            .filter(|v| v.is_finite())
            .ok_or_else(|| format!("{s:?} is not a number"))
    };
    Ok(DVec2::new(number(x)?, number(z)?) / 100.0)
}

/// Runs `scatter trial`.
pub fn run(args: &Args) -> Result<()> {
    let config = args.physics.run(args.grid, args.trials, args.seed)?;
    // An explicit start needs no place on the grid.
    let on_grid = args.grid && args.place.is_none();
    let index = checks::grid_index(args.index, args.trials, on_grid)?;
    let posts = config.physics.posts.posts();
    let setup = Setup::new(config.physics, config.time_cap)?;
    let plan = Plan::new(setup, config.placement, config.seed, config.trials);
    let start = match args.place {
        Some(offset) => posts.first().map_or(DVec2::ZERO, |p| p.centre) + offset,
        None => plan.start(index),
    };
    // Step by step, keeping the servos' torques and errors (the record is the same bits as
    // `Setup::run`'s: `finish` steps the same way).
    let mut run = plan.setup.start(index, start);
    let mut servos = ServoTrace::default();
    while !run.advance(1) {
        if let Some(sim) = run.sim() {
            servos.push(sim);
        }
    }
    let record = run.finish();
    if let Some(dir) = args.output.dir() {
        servos.write(dir)?;
    }
    emit(
        args.output.dir(),
        "trial.json",
        &serde_json::json!({
            "schema": "scatter.trial/1",
            "setup": plan.setup,
            "seed": config.seed,
            "record": record,
        }),
    )
}
