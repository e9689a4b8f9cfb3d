//! The files `scatter compare` writes beside `compare.json`: every head trial's simulated and
//! predicted contact as CSV, and the figures of the model against the simulation (t0, t_f,
//! omega tau, the longest contact per phi, alpha against gamma, and the collision states).

use crate::figures::particle::{POST_COLOURS, against_identity, identity, states_plot};
use crate::figures::plot::{ErrorPoint, Layer, Plot};
use crate::output::write;
use anyhow::Result;
use sim::model::particle::{Contact, Pair, StateMap};
use std::fmt::Write as _;
use std::path::Path;

/// A head trial the model predicts a contact for, with that contact.
pub type Both<'a> = (&'a Pair, Contact);

/// The particle model against an ensemble's head trials, with what the figures need.
pub struct Comparison<'a> {
    /// Every head trial, simulated and (where the model has one) predicted.
    pub pairs: &'a [Pair],
    /// The head trials the model predicts a contact for, with that contact.
    pub both: &'a [Both<'a>],
    /// `(simulated, predicted)` omega tau of the contacts both finish.
    pub finished: &'a [(f64, f64)],
    /// The model's map of omega tau over the collision states (none about an obstacle that
    /// is not a disc).
    pub map: Option<&'a StateMap>,
    /// The gait's angular frequency (rad/s).
    pub omega: f64,
    /// The rows per reflected-phi bin, as `compare.json` has them.
    pub per_phi: &'a [serde_json::Value],
}

/// Writes every file of the comparison into `dir`.
pub fn write_all(dir: &Path, c: &Comparison) -> Result<()> {
    write(dir, "compare.csv", csv(c.pairs, c.omega))?;
    let pairs = |get: &dyn Fn(&Both) -> Option<(f64, f64)>| -> Vec<(f64, f64)> {
        c.both.iter().filter_map(get).collect()
    };
    write(
        dir,
        "compare_t0.svg",
        against_identity(
            "Contact start: model against simulation".into(),
            ("t0 simulated (s)", "t0 predicted (s)"),
            &pairs(&|(p, m)| Some((p.simulated.t0, m.t0))),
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
            &pairs(&|(p, m)| Some((p.simulated.t_f?, m.t_f?))),
            POST_COLOURS[0],
            |n| format!("{n} head trials"),
        ),
    )?;
    write(dir, "compare_tau.svg", tau_cells(c.finished).svg())?;
    write(dir, "compare_max_per_phi.svg", longest_per_phi(c).svg())?;
    write(
        dir,
        "compare_alpha_gamma.svg",
        leaving_angles(c.pairs).svg(),
    )?;
    write_states(dir, c)
}

/// `compare.csv`: a row per head trial, simulated beside predicted.
fn csv(pairs: &[Pair], omega: f64) -> String {
    let mut csv = String::from(
        "index,start_x_m,start_z_m,phi_deg,eta_deg,t0_sim_s,t0_model_s,tf_sim_s,tf_model_s,omega_tau_sim,omega_tau_model,alpha_sim_deg,gamma_sim_deg,alpha_model_deg,gamma_model_deg\n",
    );
    let opt = |v: Option<f64>, scale: f64| v.map_or(String::new(), |v| format!("{:.4}", v * scale));
    let deg = 180.0 / std::f64::consts::PI;
    for p in pairs {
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
    csv
}

/// The 2-D histogram of omega tau, predicted against simulated, with the identity line.
fn tau_cells(finished: &[(f64, f64)]) -> Plot {
    let top = finished
        .iter()
        .flat_map(|f| [f.0, f.1])
        .fold(0.0, f64::max)
        .max(1e-9);
    let bins = 24;
    let mut counts = vec![0.0; bins * bins];
    let bin = |w: f64| ((w / top * bins as f64).floor() as usize).min(bins - 1);
    for &(s, m) in finished {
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
    Plot {
        title: format!("omega tau, predicted against simulated (most in one cell: {most})"),
        x_label: "omega tau simulated (rad)".into(),
        y_label: "omega tau predicted (rad)".into(),
        layers: vec![Layer::Cells { cells }, identity([0.0, top].into_iter())],
    }
}

/// The longest contact at each impact location: the model over every allowed state and over
/// the trials' starts, and the simulation.
fn longest_per_phi(c: &Comparison) -> Plot {
    let curve = |key: &str| -> Vec<(f64, f64)> {
        c.per_phi
            .iter()
            .filter_map(|r| Some((r["phi_deg"].as_f64()?, r[key].as_f64()?)))
            .collect()
    };
    let every_state = c.map.map(|map| {
        let longest = map.max_per_phi();
        Layer::Line {
            points: (0..map.phi_bins)
                .filter_map(|r| Some((map.phi(r).to_degrees(), longest[r]?)))
                .collect(),
            colour: "#999999",
            dashed: true,
            label: "model, every allowed state".into(),
        }
    });
    Plot {
        title: "Longest contact at each impact location".into(),
        x_label: "impact location phi (degrees, reflected; -90 = leading point)".into(),
        y_label: "max omega tau (rad)".into(),
        layers: every_state
            .into_iter()
            .chain([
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
            ])
            .collect(),
    }
}

/// How the head leaves: its velocity's angle against the post tangent's, model and simulation.
fn leaving_angles(pairs: &[Pair]) -> Plot {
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
}

/// The model's collision-state map, alone and with the simulated head trials on it; without
/// a map, none (and an earlier run's are taken away, so that no stale map is left beside
/// these results).
fn write_states(dir: &Path, c: &Comparison) -> Result<()> {
    let Some(map) = c.map else {
        for name in ["states_model.svg", "states_simulated.svg"] {
            match std::fs::remove_file(dir.join(name)) {
                Err(e) if e.kind() != std::io::ErrorKind::NotFound => {
                    return Err(anyhow::anyhow!("{}: {e}", dir.join(name).display()));
                }
                _ => {}
            }
        }
        return Ok(());
    };
    let top = map.top();
    let simulated: Vec<[f64; 3]> = c
        .pairs
        .iter()
        .filter_map(|p| {
            let (e, f) = sim::experiment::measure::reflect_state(p.simulated.eta, p.simulated.phi);
            Some([e, f, c.omega * p.simulated.tau()?])
        })
        .collect();
    write(
        dir,
        "states_model.svg",
        states_plot("Collision states: particle model", map, top, &[], true),
    )?;
    write(
        dir,
        "states_simulated.svg",
        states_plot(
            "Collision states: simulated head trials",
            map,
            top,
            &simulated,
            false,
        ),
    )
}
