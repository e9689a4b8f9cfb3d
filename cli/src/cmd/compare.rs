//! `scatter compare`: the particle model (SPEC §8) against the simulation, head trial by head
//! trial: t0, t_f, omega tau, the longest contact per phi, and alpha against gamma as the head
//! leaves.

use crate::ensemble_io::read_ensemble;
use crate::output::{OutputArgs, emit, write};
use crate::particle_figures::{
    POST_COLOURS, against_identity, identity, map_top, median, rms, states_plot,
};
use crate::physics_args::PhysicsArgs;
use crate::plot::{ErrorPoint, Layer, Plot};
use crate::trials;
use anyhow::Result;
use sim::model::particle::{self, Drive, Pair};
use sim::stats::pearson;
use sim::{Ensemble, Plan, Setup};
use std::fmt::Write as _;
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
    let posts = setup.physics.posts.posts();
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
    let post_radius = posts.first().map_or(sim::POST_RADIUS, |p| p.radius);
    let map = drive.state_map(post_radius, 120, 60);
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
    let mut csv = String::from(
        "index,start_x_m,start_z_m,phi_deg,eta_deg,t0_sim_s,t0_model_s,tf_sim_s,tf_model_s,omega_tau_sim,omega_tau_model,alpha_sim_deg,gamma_sim_deg,alpha_model_deg,gamma_model_deg\n",
    );
    let opt = |v: Option<f64>, scale: f64| v.map_or(String::new(), |v| format!("{:.4}", v * scale));
    let deg = 180.0 / std::f64::consts::PI;
    for p in &pairs {
        let s = &p.simulated;
        let m = p.predicted.as_ref();
        let _ = writeln!(
            csv,
            "{},{:.5},{:.5},{:.3},{:.3},{:.4},{},{},{},{},{},{},{},{},{}",
            p.index,
            p.start.x,
            p.start.y,
            s.phi.to_degrees(),
            s.eta.to_degrees(),
            s.t0,
            opt(m.map(|c| c.t0), 1.0),
            opt(s.t_f, 1.0),
            opt(m.and_then(|c| c.t_f), 1.0),
            opt(s.tau(), omega),
            opt(m.and_then(|c| c.tau()), omega),
            opt(s.alpha, deg),
            opt(s.gamma, deg),
            opt(m.and_then(|c| c.alpha), deg),
            opt(m.and_then(|c| c.gamma), deg),
        );
    }
    write(dir, "compare.csv", &csv)?;

    write(
        dir,
        "compare_t0.svg",
        against_identity(
            "Contact start: model against simulation".into(),
            ("t0 simulated (s)", "t0 predicted (s)"),
            &both
                .iter()
                .map(|(p, c)| (p.simulated.t0, c.t0))
                .collect::<Vec<_>>(),
            POST_COLOURS[0],
            |n| format!("{n} head trials"),
        ),
    )?;
    write(
        dir,
        "compare_tf.svg",
        against_identity(
            "Contact end: model against simulation".into(),
            ("t_f simulated (s)", "t_f predicted (s)"),
            &both
                .iter()
                .filter_map(|(p, c)| Some((p.simulated.t_f?, c.t_f?)))
                .collect::<Vec<_>>(),
            POST_COLOURS[0],
            |n| format!("{n} head trials"),
        ),
    )?;
    // The 2-D histogram of omega tau, predicted against simulated.
    let top = finished
        .iter()
        .flat_map(|f| [f.0, f.1])
        .fold(0.0, f64::max)
        .max(1e-9);
    let bins = 24;
    let mut counts = vec![0.0; bins * bins];
    let bin = |w: f64| ((w / top * bins as f64).floor() as usize).min(bins - 1);
    for &(s, m) in &finished {
        counts[bin(m) * bins + bin(s)] += 1.0;
    }
    let most = counts.iter().copied().fold(1.0, f64::max);
    let size = top / bins as f64;
    let mut cells = Vec::new();
    for (k, &n) in counts.iter().enumerate() {
        if n > 0.0 {
            let (i, j) = ((k % bins) as f64, (k / bins) as f64);
            let rgb = sim::io::palette::ramp(0.15 + 0.85 * n / most);
            cells.push((i * size, (i + 1.0) * size, j * size, (j + 1.0) * size, rgb));
        }
    }
    write(
        dir,
        "compare_tau.svg",
        Plot {
            title: format!("omega tau, predicted against simulated (most in one cell: {most})"),
            x_label: "omega tau simulated (rad)".into(),
            y_label: "omega tau predicted (rad)".into(),
            layers: vec![Layer::Cells { cells }, identity([0.0, top].into_iter())],
        }
        .svg(),
    )?;
    let rows = per_phi(&pairs, omega, 10.0);
    let curve = |key: &str| -> Vec<(f64, f64)> {
        rows.iter()
            .filter_map(|r| Some((r["phi_deg"].as_f64()?, r[key].as_f64()?)))
            .collect()
    };
    let longest = map.max_per_phi();
    write(
        dir,
        "compare_max_per_phi.svg",
        Plot {
            title: "Longest contact at each impact location".into(),
            x_label: "impact location phi (degrees, reflected; -90 = leading point)".into(),
            y_label: "max omega tau (rad)".into(),
            layers: vec![
                Layer::Line {
                    points: (0..map.phi_bins)
                        .filter_map(|r| Some((map.phi(r).to_degrees(), longest[r]?)))
                        .collect(),
                    colour: "#999999",
                    dashed: true,
                    label: "model, every allowed state".into(),
                },
                Layer::Line {
                    points: curve("predicted_max_omega_tau"),
                    colour: POST_COLOURS[4],
                    dashed: false,
                    label: "model, the trials' starts".into(),
                },
                Layer::Line {
                    points: curve("simulated_max_omega_tau"),
                    colour: POST_COLOURS[0],
                    dashed: false,
                    label: "simulation".into(),
                },
            ],
        }
        .svg(),
    )?;
    let angles = |get: &dyn Fn(&Pair) -> Option<(f64, f64)>| -> Vec<ErrorPoint> {
        pairs
            .iter()
            .filter_map(get)
            .map(|(a, g)| (g.to_degrees(), a.to_degrees(), None))
            .collect()
    };
    let sim_angles = angles(&|p| Some((p.simulated.alpha?, p.simulated.gamma?)));
    let model_angles = angles(&|p| {
        let c = p.predicted?;
        Some((c.alpha?, c.gamma?))
    });
    write(
        dir,
        "compare_alpha_gamma.svg",
        Plot {
            title: "How the head leaves: velocity angle against post tangent angle".into(),
            x_label: "gamma, post tangent at the contact (degrees from +z)".into(),
            y_label: "alpha, head velocity (degrees from +z)".into(),
            layers: vec![
                identity(sim_angles.iter().flat_map(|p| [p.0, p.1])),
                Layer::Points {
                    points: model_angles,
                    colour: POST_COLOURS[4],
                    label: "model".into(),
                },
                Layer::Points {
                    points: sim_angles,
                    colour: POST_COLOURS[0],
                    label: "simulation".into(),
                },
            ],
        }
        .svg(),
    )?;
    let top = map_top(&map);
    let simulated: Vec<[f64; 3]> = pairs
        .iter()
        .filter_map(|p| {
            let (e, f) = sim::experiment::measure::reflect_state(p.simulated.eta, p.simulated.phi);
            Some([e, f, omega * p.simulated.tau()?])
        })
        .collect();
    write(
        dir,
        "states_model.svg",
        states_plot("Collision states: particle model", &map, top, &[], true),
    )?;
    write(
        dir,
        "states_simulated.svg",
        states_plot(
            "Collision states: simulated head trials",
            &map,
            top,
            &simulated,
            false,
        ),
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
