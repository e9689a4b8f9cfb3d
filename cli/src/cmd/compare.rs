//! `scatter compare`: the particle model (docs/particle-model.md) against the simulation, head trial by head
//! trial: t0, t_f, omega tau, the longest contact per phi, and alpha against gamma as the head
//! leaves.

use crate::figures;
use crate::figures::compare::Comparison;
use crate::figures::particle::{median, rms};
use crate::output::{OutputArgs, emit};
use crate::physics_args::PhysicsArgs;
use crate::results::ensemble::read_ensemble;
use crate::trials;
use anyhow::Result;
use sim::model::particle::{self, Drive, Pair};
use sim::stats::pearson;
use sim::{Ensemble, Plan, Setup};
use std::path::{Path, PathBuf};

/// The summary's file name.
const NAME: &str = "compare.json";

/// The options of `scatter compare`.
#[derive(clap::Args)]
pub struct Args {
    #[command(flatten)]
    physics: PhysicsArgs,
    /// Number of trials, when no --ensemble is given.
    #[arg(long, default_value_t = 300)]
    trials: u64,
    /// Seed for random placement.
    #[arg(long, default_value_t = 1)]
    seed: u64,
    /// Compare an ensemble already run (its `ensemble.json`); the physics options are
    /// then ignored.
    #[arg(long)]
    ensemble: Option<PathBuf>,
    /// Worker threads (default: every core).
    #[arg(long)]
    threads: Option<usize>,
    #[command(flatten)]
    output: OutputArgs,
}

/// Runs `scatter compare`: on the `--ensemble` given, or on one it runs.
pub fn run(args: &Args) -> Result<()> {
    let (setup, ensemble) = match &args.ensemble {
        Some(path) => read_ensemble(path)?,
        None => {
            let config = args.physics.run(false, args.trials, args.seed)?;
            trials::limit_threads(args.threads)?;
            let setup = Setup::new(config.physics, config.time_cap)?;
            let plan = Plan::new(setup, config.placement, config.seed, config.trials);
            let ensemble = trials::run(&plan, "", None)?;
            (plan.setup, ensemble)
        }
    };
    compare(&setup, &ensemble, args.seed, args.output.dir())
}

/// The particle model against the simulated head collisions of an ensemble, trial by trial.
fn compare(setup: &Setup, ensemble: &Ensemble, seed: u64, out: Option<&Path>) -> Result<()> {
    let drive = Drive::new(setup)?;
    let posts = particle::Surface::of_layout(&setup.physics.posts);
    let omega = setup.physics.gait.omega();
    let pairs = particle::compare(&drive, &posts, &ensemble.trials);
    let both: Vec<(&Pair, particle::Contact)> = pairs
        .iter()
        .filter_map(|p| Some((p, p.predicted?)))
        .collect();
    let finished: Vec<(f64, f64)> = both
        .iter()
        .filter_map(|(p, c)| Some((omega * p.simulated.tau()?, omega * c.tau()?)))
        .collect();
    let d_t0: Vec<f64> = both.iter().map(|(p, c)| c.t0 - p.simulated.t0).collect();
    let d_tf: Vec<f64> = both
        .iter()
        .filter_map(|(p, c)| Some(c.t_f? - p.simulated.t_f?))
        .collect();
    let sim_leave: Vec<f64> = pairs
        .iter()
        .filter_map(|p| {
            Some(sim::experiment::measure::wrap(p.simulated.alpha? - p.simulated.gamma?).abs())
        })
        .collect();
    // The map of collision states is a disc's: none for obstacles of other shapes.
    let map = particle::state_map_radius(&setup.physics.posts)
        .ok()
        .map(|radius| drive.state_map(radius, 120, 60));
    let summary = serde_json::json!({
        "schema": "scatter.compare/1",
        "setup": setup,
        "seed": seed,
        "head_trials": pairs.len(),
        "model_misses": pairs.len() - both.len(),
        "model_pinned": both.len() - finished.len(),
        "t0_error_s": {"median": median(&d_t0), "rms": rms(&d_t0)},
        "t_f_error_s": {"median": median(&d_tf), "rms": rms(&d_tf)},
        "omega_tau_correlation": pearson(
            &finished.iter().map(|f| f.0).collect::<Vec<_>>(),
            &finished.iter().map(|f| f.1).collect::<Vec<_>>(),
        ),
        "omega_tau_median_over_prediction": median(&finished.iter().map(|f| f.1 - f.0).collect::<Vec<_>>()),
        "simulated_alpha_minus_gamma_median_abs_deg": median(&sim_leave).map(f64::to_degrees),
        "per_phi": per_phi(&pairs, omega, 10.0),
    });
    let Some(dir) = out else {
        return emit(None, NAME, &summary);
    };
    emit(Some(dir), NAME, &summary)?;
    figures::compare::write_all(
        dir,
        &Comparison {
            pairs: &pairs,
            both: &both,
            finished: &finished,
            map: map.as_ref(),
            omega,
            per_phi: &per_phi(&pairs, omega, 10.0),
        },
    )
}

/// Per reflected-phi bin of `width` degrees over [-90, 90]: the longest simulated and
/// predicted `omega tau`, and the mean of predicted minus simulated.
fn per_phi(pairs: &[Pair], omega: f64, width: f64) -> Vec<serde_json::Value> {
    let bins = (180.0 / width).round() as usize;
    let mut rows = vec![(f64::NAN, f64::NAN, 0.0, 0usize); bins];
    for p in pairs {
        let (_, phi) = sim::experiment::measure::reflect_state(p.simulated.eta, p.simulated.phi);
        let b = (((phi.to_degrees() + 90.0) / width).floor() as usize).min(bins - 1);
        let sim_w = omega * p.simulated.tau().unwrap_or(0.0);
        let row = &mut rows[b];
        row.0 = if row.0.is_nan() {
            sim_w
        } else {
            row.0.max(sim_w)
        };
        if let Some(tau) = p.predicted.and_then(|c| c.tau()) {
            let w = omega * tau;
            row.1 = if row.1.is_nan() { w } else { row.1.max(w) };
            row.2 += w - sim_w;
            row.3 += 1;
        }
    }
    rows.iter()
        .enumerate()
        .filter(|(_, r)| !r.0.is_nan())
        .map(|(b, r)| {
            serde_json::json!({
                "phi_deg": -90.0 + (b as f64 + 0.5) * width,
                "simulated_max_omega_tau": r.0,
                "predicted_max_omega_tau": (!r.1.is_nan()).then_some(r.1),
                "mean_over_prediction": (r.3 > 0).then(|| r.2 / r.3 as f64),
                "pairs": r.3,
            })
        })
        .collect()
}
