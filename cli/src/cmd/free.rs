//! `scatter free`: the gait figures of an unobstructed run.

use crate::checks;
use crate::output::{OutputArgs, emit};
use crate::physics_args::PhysicsArgs;
use anyhow::Result;
use sim::experiment::free_run;
use sim::glam::DVec2;
use sim::{Config, StartPose};

/// The options of `scatter free`.
#[derive(clap::Args)]
pub struct Args {
    #[command(flatten)]
    physics: PhysicsArgs,
    /// Simulated duration, s.
    #[arg(long, default_value_t = 40.0, allow_negative_numbers = true)]
    duration: f64,
    #[command(flatten)]
    output: OutputArgs,
}

/// Runs `scatter free`.
pub fn run(args: &Args) -> Result<()> {
    let duration = checks::duration(args.duration)?;
    let config = args.physics.config(Config::default())?.physics;
    let heading = free_run::calibrate_heading(&config)?;
    let start = StartPose {
        head: DVec2::ZERO,
        heading,
    };
    let run = free_run::simulate(&config, start, duration)?;
    let figures = free_run::measure(&run.tracks, free_run::mid_marker(config.robot.joints))?;
    emit(
        args.output.dir(),
        "free.json",
        &serde_json::json!({
            "schema": "scatter.free/1",
            "config": config,
            "start_heading_rad": heading,
            "figures": figures,
            "tracking": run.tracking,
        }),
    )
}
