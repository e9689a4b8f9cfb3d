//! `scatter model`: the particle model's map of `omega tau` over the collision states of one
//! post (SPEC §8), with the forbidden region, as JSON, CSV and SVG.

use crate::checks;
use crate::output::{OutputArgs, emit, write};
use crate::particle_figures::{POST_COLOURS, map_top, states_plot};
use crate::physics_args::PhysicsArgs;
use crate::plot::{Layer, Plot};
use anyhow::Result;
use sim::model::particle::{Cell, Drive};
use sim::{Config, Setup};
use std::fmt::Write as _;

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
    let drive = Drive::new(setup)?;
    let post_radius = setup
        .physics
        .posts
        .posts()
        .first()
        .map_or(sim::POST_RADIUS, |p| p.radius);
    let began = std::time::Instant::now();
    let map = drive.state_map(post_radius, eta_bins, phi_bins);
    let seconds = began.elapsed().as_secs_f64();
    let pinned = map.cells.iter().filter(|c| **c == Cell::Pinned).count();
    let longest = map.max_per_phi();
    let summary = serde_json::json!({
        "schema": "scatter.model/1",
        "setup": setup,
        "disc_radius_m": drive.radius(),
        "post_radius_m": post_radius,
        "eta_bins": eta_bins,
        "phi_bins": phi_bins,
        "states": eta_bins * phi_bins,
        "allowed_fraction": map.allowed_fraction(),
        "pinned_states": pinned,
        "omega_tau_max_rad": map_top(&map),
        "seconds": seconds,
        "max_omega_tau_per_phi": (0..map.phi_bins)
            .map(|r| serde_json::json!({"phi_deg": map.phi(r).to_degrees(), "omega_tau": longest[r]}))
            .collect::<Vec<_>>(),
    });
    let Some(dir) = out else {
        return emit(None, NAME, &summary);
    };
    emit(Some(dir), NAME, &summary)?;
    let mut csv = String::from("eta_deg,phi_deg,state,omega_tau_rad\n");
    for row in 0..map.phi_bins {
        for column in 0..map.eta_bins {
            let (state, w) = match map.cells[row * map.eta_bins + column] {
                Cell::Forbidden => ("forbidden", String::new()),
                Cell::Pinned => ("pinned", String::new()),
                Cell::Duration(w) => ("allowed", format!("{w:.4}")),
            };
            let _ = writeln!(
                csv,
                "{:.3},{:.3},{state},{w}",
                map.eta(column).to_degrees(),
                map.phi(row).to_degrees()
            );
        }
    }
    write(dir, "model_map.csv", &csv)?;
    // A coarser copy for the figure keeps the SVG small.
    let coarse = drive.state_map(post_radius, 120, 60);
    write(
        dir,
        "model_map.svg",
        states_plot(
            "Particle model: omega tau over collision states (grey: forbidden)",
            &coarse,
            map_top(&coarse),
            &[],
            true,
        ),
    )?;
    write(
        dir,
        "model_max_per_phi.svg",
        Plot {
            title: "Longest predicted contact at each impact location".into(),
            x_label: "impact location phi (degrees, reflected; -90 = leading point)".into(),
            y_label: "max over eta of omega tau (rad)".into(),
            layers: vec![Layer::Line {
                points: (0..map.phi_bins)
                    .filter_map(|r| Some((map.phi(r).to_degrees(), longest[r]?)))
                    .collect(),
                colour: POST_COLOURS[0],
                dashed: false,
                label: "particle model".into(),
            }],
        }
        .svg(),
    )
}
