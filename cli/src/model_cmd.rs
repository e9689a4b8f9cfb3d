//! The particle model's subcommands (SPEC §8–9): `model` (the collision-state map),
//! `compare` (the model against the simulation, state by state) and `remap` (a row's states
//! against a single post's).

use crate::plot::{Cell as PlotCell, Layer, Plot};
use sim::experiment::trial::Setup;
use sim::model::particle::{self, Cell, Drive, Pair, StateMap};
use sim::model::remap;
use sim::stats::pearson;
use sim::{Ensemble, Histogram};
use std::fmt::Write as _;
use std::path::Path;

/// Colours for posts counted from the one in front: -2, -1, 0, +1, +2; then others.
const POST_COLOURS: [&str; 6] = [
    "#1f77b4", "#2ca02c", "#d62728", "#9467bd", "#ff7f0e", "#8c564b",
];
const FORBIDDEN: [u8; 3] = [205, 205, 205];
const PINNED: [u8; 3] = [255, 255, 255];

/// Writes `name` into `dir`.
fn write(dir: &Path, name: &str, text: &str) -> Result<(), String> {
    std::fs::create_dir_all(dir).map_err(|e| format!("{}: {e}", dir.display()))?;
    let path = dir.join(name);
    std::fs::write(&path, text).map_err(|e| format!("{}: {e}", path.display()))
}

fn json(value: &serde_json::Value) -> Result<String, String> {
    serde_json::to_string_pretty(value).map_err(|e| e.to_string())
}

/// The map's cells as plot cells, `eta` and `phi` in degrees, coloured by `omega tau` over
/// `top`.
fn map_cells(map: &StateMap, top: f64) -> Vec<PlotCell> {
    let (de, dp) = (360.0 / map.eta_bins as f64, 180.0 / map.phi_bins as f64);
    let mut cells = Vec::with_capacity(map.cells.len());
    for row in 0..map.phi_bins {
        for column in 0..map.eta_bins {
            let (e, p) = (map.eta(column).to_degrees(), map.phi(row).to_degrees());
            let rgb = match map.cells[row * map.eta_bins + column] {
                Cell::Forbidden => FORBIDDEN,
                Cell::Pinned => PINNED,
                Cell::Duration(w) => sim::io::palette::ramp(w / top),
            };
            cells.push((e - de / 2.0, e + de / 2.0, p - dp / 2.0, p + dp / 2.0, rgb));
        }
    }
    cells
}

/// The longest finished `omega tau` in a map.
fn map_top(map: &StateMap) -> f64 {
    map.cells
        .iter()
        .filter_map(|c| match c {
            Cell::Duration(w) => Some(*w),
            _ => None,
        })
        .fold(0.0, f64::max)
        .max(1e-9)
}

/// The state-space plot: the map as the background, optionally with simulated states on top
/// as small squares coloured on the same scale.
fn states_plot(
    title: &str,
    map: &StateMap,
    top: f64,
    states: &[[f64; 3]],
    show_map: bool,
) -> String {
    let mut cells = if show_map {
        map_cells(map, top)
    } else {
        // The forbidden region only, so the two panels share their axes and their grey.
        map_cells(map, top)
            .into_iter()
            .map(|(a, b, c, d, rgb)| {
                (
                    a,
                    b,
                    c,
                    d,
                    if rgb == FORBIDDEN { FORBIDDEN } else { PINNED },
                )
            })
            .collect()
    };
    for s in states {
        let (e, p) = (s[0].to_degrees(), s[1].to_degrees());
        cells.push((
            e - 2.5,
            e + 2.5,
            p - 1.5,
            p + 1.5,
            sim::io::palette::ramp(s[2] / top),
        ));
    }
    Plot {
        title: title.into(),
        x_label: "wave phase eta (degrees)".into(),
        y_label: format!(
            "impact location phi (degrees, reflected); colour omega tau 0 to {top:.2} rad"
        ),
        layers: vec![Layer::Cells { cells }],
    }
    .svg()
}

/// `scatter model`: the map of predicted `omega tau` over the collision states of one post.
pub fn model(
    setup: &Setup,
    eta_bins: usize,
    phi_bins: usize,
    out: Option<&Path>,
) -> Result<(), String> {
    let drive = Drive::new(setup).map_err(|e| e.to_string())?;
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
        println!("{}", json(&summary)?);
        return Ok(());
    };
    write(dir, "model.json", &json(&summary)?)?;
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
        &states_plot(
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
        &Plot {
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

/// Root mean square of `values`.
fn rms(values: &[f64]) -> Option<f64> {
    (!values.is_empty())
        .then(|| (values.iter().map(|v| v * v).sum::<f64>() / values.len() as f64).sqrt())
}

/// Median of `values`.
fn median(values: &[f64]) -> Option<f64> {
    let mut v: Vec<f64> = values.to_vec();
    v.sort_by(f64::total_cmp);
    (!v.is_empty()).then(|| sim::stats::quantile(&v, 0.5))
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

/// An identity line across `values`.
fn identity(values: impl Iterator<Item = f64>) -> Layer {
    let (lo, hi) = values.fold((f64::MAX, f64::MIN), |(a, b), v| (a.min(v), b.max(v)));
    Layer::Line {
        points: vec![(lo, lo), (hi, hi)],
        colour: "#555555",
        dashed: true,
        label: "identity".into(),
    }
}

/// Points against the identity line across them: `(x, y)` labels, and the legend from the
/// number of points.
fn against_identity(
    title: String,
    (x_label, y_label): (&str, &str),
    points: &[(f64, f64)],
    colour: &'static str,
    label: impl FnOnce(usize) -> String,
) -> String {
    Plot {
        title,
        x_label: x_label.into(),
        y_label: y_label.into(),
        layers: vec![
            identity(points.iter().flat_map(|p| [p.0, p.1])),
            Layer::Points {
                points: points.iter().map(|&(a, b)| (a, b, None)).collect(),
                colour,
                label: label(points.len()),
            },
        ],
    }
    .svg()
}

/// `scatter compare`: the particle model against the simulated head collisions of an
/// ensemble, trial by trial.
pub fn compare(
    setup: &Setup,
    ensemble: &Ensemble,
    seed: u64,
    out: Option<&Path>,
) -> Result<(), String> {
    let drive = Drive::new(setup).map_err(|e| e.to_string())?;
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
        println!("{}", json(&summary)?);
        return Ok(());
    };
    write(dir, "compare.json", &json(&summary)?)?;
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
        &against_identity(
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
        &against_identity(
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
        &Plot {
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
        &Plot {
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
    let angles = |get: &dyn Fn(&Pair) -> Option<(f64, f64)>| -> Vec<crate::plot::ErrorPoint> {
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
        &Plot {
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
        &states_plot("Collision states: particle model", &map, top, &[], true),
    )?;
    write(
        dir,
        "states_simulated.svg",
        &states_plot(
            "Collision states: simulated head trials",
            &map,
            top,
            &simulated,
            false,
        ),
    )
}

/// Reads a `scatter.ensemble/1` file.
pub fn read_ensemble(path: &Path) -> Result<(Setup, Ensemble), String> {
    let text = std::fs::read_to_string(path).map_err(|e| format!("{}: {e}", path.display()))?;
    let value: serde_json::Value =
        serde_json::from_str(&text).map_err(|e| format!("{}: not JSON: {e}", path.display()))?;
    ensemble_from_value(&value, path)
}

/// The set-up and ensemble of a parsed `scatter.ensemble/1` file read from `path`.
pub fn ensemble_from_value(
    value: &serde_json::Value,
    path: &Path,
) -> Result<(Setup, Ensemble), String> {
    if value["schema"] != "scatter.ensemble/1" {
        return Err(format!("{}: not a scatter.ensemble/1 file", path.display()));
    }
    let setup: Setup = serde_json::from_value(value["setup"].clone())
        .map_err(|e| format!("{}: {e}", path.display()))?;
    let ensemble: Ensemble = serde_json::from_value(value["ensemble"].clone())
        .map_err(|e| format!("{}: {e}", path.display()))?;
    Ok((setup, ensemble))
}

/// `scatter remap`: a row's ensemble against a single post's at the same gait.
pub fn remap(single: &Path, row: &Path, out: Option<&Path>) -> Result<(), String> {
    let (single_setup, single) = read_ensemble(single)?;
    let (row_setup, row) = read_ensemble(row)?;
    let (a, b) = (&single_setup.physics, &row_setup.physics);
    if !matches!(a.posts, sim::PostLayout::Single { .. }) {
        return Err("--single must be an ensemble of a single post".into());
    }
    let sim::PostLayout::Row { gap, radius, .. } = b.posts else {
        return Err("--row must be an ensemble of a row of posts".into());
    };
    if (&a.robot, &a.gait, &a.medium, &a.integrator)
        != (&b.robot, &b.gait, &b.medium, &b.integrator)
        || a.post_friction != b.post_friction
    {
        return Err("the two ensembles differ in more than their posts".into());
    }
    let omega = a.gait.omega();
    let pitch = gap + 2.0 * radius;
    let posts = b.posts.posts();
    let report = remap::report(
        &row.trials,
        &single.trials,
        &posts,
        pitch,
        single_setup.placement_box.size.x,
        omega,
    );
    let distances: Vec<f64> = report.matches.iter().map(|m| m.distance).collect();
    let histogram = Histogram::of(distances.iter().copied(), 0.0, 1.0, 20);
    let replaced: Vec<&remap::Remapped> = report.remapped.iter().filter(|r| r.replaced).collect();
    let row_stats = row.statistics(omega, 1);
    let summary = serde_json::json!({
        "schema": "scatter.remap/1",
        "gap_m": gap,
        "row_head_fraction": row_stats.head_fraction,
        "row_multiple_head_fraction": row_stats.multiple_head_fraction,
        "single_head_fraction": single.statistics(omega, 1).head_fraction,
        "pitch_m": pitch,
        "row_head_collisions": report.matches.len(),
        "identity_fit": report.identity_fit,
        "median_state_distance_rad": median(&distances),
        "distance_histogram": histogram,
        "distance_deviation_correlation": report.distance_deviation_correlation,
        "single_starts": report.remapped.len(),
        "replaced": report.replaced,
        "replaced_longer": report.replaced_longer,
        "median_tau_remap_over_orig": median(
            &replaced.iter().filter(|r| r.tau_orig > 0.0).map(|r| r.nearest.tau_max / r.tau_orig).collect::<Vec<_>>()
        ),
    });
    let Some(dir) = out else {
        println!("{}", json(&summary)?);
        return Ok(());
    };
    write(dir, "remap.json", &json(&summary)?)?;
    let mut csv =
        String::from("row_index,single_index,state_distance_rad,omega_tau_row,omega_tau_single\n");
    for m in &report.matches {
        let _ = writeln!(
            csv,
            "{},{},{:.4},{:.4},{:.4}",
            m.multi, m.single, m.distance, m.omega_tau_multi, m.omega_tau_single
        );
    }
    write(dir, "remap_states.csv", &csv)?;
    let mut csv = String::from(
        "single_index,start_x_m,start_z_m,tau_orig_s,row_index,shift,post,tau_remap_s,distance_m,replaced\n",
    );
    for r in &report.remapped {
        let _ = writeln!(
            csv,
            "{},{:.5},{:.5},{:.4},{},{},{},{:.4},{:.5},{}",
            r.single,
            r.start.x,
            r.start.y,
            r.tau_orig,
            r.nearest.index,
            r.nearest.shift,
            r.nearest.post.map_or(String::new(), |k| k.to_string()),
            r.nearest.tau_max,
            r.distance,
            r.replaced
        );
    }
    write(dir, "remap_starts.csv", &csv)?;
    let pairs: Vec<(f64, f64)> = report
        .matches
        .iter()
        .map(|m| (m.omega_tau_single, m.omega_tau_multi))
        .collect();
    write(
        dir,
        "remap_identity.svg",
        &against_identity(
            format!(
                "Row states against the nearest single-post state (d = {:.1} cm)",
                gap * 100.0
            ),
            ("omega tau_single (rad)", "omega tau_multi (rad)"),
            &pairs,
            POST_COLOURS[0],
            |n| format!("{n} row head collisions"),
        ),
    )?;
    write(
        dir,
        "remap_distance.svg",
        &Plot {
            title: "Distance to the nearest single-post state".into(),
            x_label: "distance in (eta, phi) (rad)".into(),
            y_label: "row head collisions".into(),
            layers: vec![Layer::Bars {
                bars: histogram
                    .edges
                    .windows(2)
                    .zip(&histogram.counts)
                    .map(|(e, c)| (e[0], e[1], *c))
                    .collect(),
                colour: POST_COLOURS[0],
                label: format!(
                    "correlation with |deviation|: {}",
                    report
                        .distance_deviation_correlation
                        .map_or("n/a".into(), |r| format!("{r:.2}"))
                ),
            }],
        }
        .svg(),
    )?;
    write(
        dir,
        "remap_deviation.svg",
        &Plot {
            title: "Does a farther state deviate more?".into(),
            x_label: "distance in (eta, phi) (rad)".into(),
            y_label: "|omega tau_multi - omega tau_single| (rad)".into(),
            layers: vec![Layer::Points {
                points: report
                    .matches
                    .iter()
                    .map(|m| {
                        (
                            m.distance,
                            (m.omega_tau_multi - m.omega_tau_single).abs(),
                            None,
                        )
                    })
                    .collect(),
                colour: POST_COLOURS[0],
                label: String::new(),
            }],
        }
        .svg(),
    )?;
    // Tiled row starts coloured by the post hit longest, single box's width around the post.
    let half = single_setup.placement_box.size.x / 2.0 + pitch / 2.0;
    let centre = single_setup.placement_box.min.x + single_setup.placement_box.size.x / 2.0;
    let mut layers = Vec::new();
    for (k, name) in [
        (-2, "post -2"),
        (-1, "post -1"),
        (0, "post in front"),
        (1, "post +1"),
        (2, "post +2"),
    ] {
        layers.push(Layer::Points {
            points: report
                .tiled
                .iter()
                .filter(|t| t.post == Some(k) && (t.start.x - centre).abs() <= half)
                .map(|t| (t.start.x * 100.0, t.start.y * 100.0, None))
                .collect(),
            colour: POST_COLOURS[(k + 2) as usize],
            label: name.into(),
        });
    }
    layers.push(Layer::Points {
        points: report
            .tiled
            .iter()
            .filter(|t| t.post.is_none() && (t.start.x - centre).abs() <= half)
            .map(|t| (t.start.x * 100.0, t.start.y * 100.0, None))
            .collect(),
        colour: "#cccccc",
        label: "no head collision".into(),
    });
    layers.push(Layer::Points {
        points: replaced
            .iter()
            .map(|r| (r.start.x * 100.0, r.start.y * 100.0, None))
            .collect(),
        colour: "#000000",
        label: "single-post start replaced".into(),
    });
    write(
        dir,
        "remap_tiles.svg",
        &Plot {
            title: format!(
                "Row starts tiled by ±m (d + 2r), by the post hit longest (d = {:.1} cm)",
                gap * 100.0
            ),
            x_label: "start x (cm; the post in front at 0)".into(),
            y_label: "start z (cm)".into(),
            layers,
        }
        .svg(),
    )?;
    let seconds: Vec<(f64, f64)> = row
        .used()
        .filter(|t| t.head_contacts >= 2)
        .map(|t| (t.tau_max, t.tau_second))
        .collect();
    write(
        dir,
        "row_second_vs_longest.svg",
        &against_identity(
            format!(
                "Row trials with two or more head collisions: {:.0} % of head trials",
                row_stats.multiple_head_fraction * 100.0
            ),
            (
                "longest head contact tau_max (s)",
                "second-longest head contact (s)",
            ),
            &seconds,
            POST_COLOURS[0],
            |_| {
                format!(
                    "{:.0} % of trials touch with the head",
                    row_stats.head_fraction * 100.0
                )
            },
        ),
    )?;
    let taus: Vec<(f64, f64)> = replaced
        .iter()
        .map(|r| (r.tau_orig, r.nearest.tau_max))
        .collect();
    write(
        dir,
        "remap_tau.svg",
        &against_identity(
            "Replaced single-post collisions: the replacement against the original".into(),
            (
                "tau_orig, single post (s)",
                "tau_remap, neighbouring post of the row (s)",
            ),
            &taus,
            POST_COLOURS[3],
            |_| {
                format!(
                    "{} replaced, {} longer",
                    report.replaced, report.replaced_longer
                )
            },
        ),
    )
}
