//! `scatter model`: the particle model's map of `omega tau` over the collision states of one
//! post (docs/particle-model.md), with the forbidden region, as JSON, CSV and SVG.

use crate::checks;
use crate::figures;
use crate::output::{OutputArgs, emit};
use crate::physics_args::PhysicsArgs;
use anyhow::Result;
use sim::model::particle::{self, Drive};
use sim::{Config, Setup};

/// The summary's file name.
const NAME: &str = "model.json";

/// The options of `scatter model`.
#[derive(clap::Args)]
pub struct Args {
    #[command(flatten)]
    physics: PhysicsArgs,
    /// Columns over the wave phase eta.
    #[arg(long, default_value_t = 400)]
    eta_bins: usize,
    /// Rows over the impact location phi.
    #[arg(long, default_value_t = 250)]
    phi_bins: usize,
    #[command(flatten)]
    output: OutputArgs,
}

/// Runs `scatter model`: the map of predicted `omega tau` over the collision states of one
/// post.
pub fn run(args: &Args) -> Result<()> {
    let eta_bins = checks::bins("--eta-bins", args.eta_bins)?;
    let phi_bins = checks::bins("--phi-bins", args.phi_bins)?;
    let config = args.physics.config(Config::default())?;
    let setup = Setup::new(config.physics, config.time_cap)?;
    let setup = &setup;
    let out = args.output.dir();
    let post_radius = particle::state_map_radius(&setup.physics.posts)?;
    let drive = Drive::new(setup)?;
    let began = std::time::Instant::now();
    let map = drive.state_map(post_radius, eta_bins, phi_bins);
    let seconds = began.elapsed().as_secs_f64();
    let summary = sim::io::export::model_json(setup, &drive, post_radius, &map, seconds);
    let Some(dir) = out else {
        return emit(None, NAME, &summary);
    };
    emit(Some(dir), NAME, &summary)?;
    // A coarser copy for the figure keeps the SVG small.
    let coarse = drive.state_map(post_radius, 120, 60);
    figures::model::write_all(dir, &map, &coarse)
}
