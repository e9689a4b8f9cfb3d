//! `scatter remap`: remapping (SPEC §9), a row's head collisions against a single post's,
//! from the `ensemble.json` of each (same gait).

use crate::ensemble_io::read_ensemble;
use crate::output::{OutputArgs, emit, write};
use crate::particle_figures::{POST_COLOURS, against_identity, median};
use crate::plot::{Layer, Plot};
use anyhow::{Result, bail};
use sim::Histogram;
use sim::model::remap;
use std::fmt::Write as _;
use std::path::PathBuf;

/// The summary's file name.
const NAME: &str = "remap.json";

/// The options of `scatter remap`.
#[derive(clap::Args)]
pub struct Args {
    /// The single-post ensemble's `ensemble.json`.
    #[arg(long)]
    single: PathBuf,
    /// The row's ensemble's `ensemble.json`.
    #[arg(long)]
    row: PathBuf,
    #[command(flatten)]
    output: OutputArgs,
}

/// Runs `scatter remap`: a row's ensemble against a single post's at the same gait.
pub fn run(args: &Args) -> Result<()> {
    let out = args.output.dir();
    let (single_setup, single) = read_ensemble(&args.single)?;
    let (row_setup, row) = read_ensemble(&args.row)?;
    let (a, b) = (&single_setup.physics, &row_setup.physics);
    if !matches!(a.posts, sim::PostLayout::Single { .. }) {
        bail!("--single must be an ensemble of a single post");
    }
    let sim::PostLayout::Row { gap, radius, .. } = b.posts else {
        bail!("--row must be an ensemble of a row of posts");
    };
    if (&a.robot, &a.gait, &a.medium, &a.integrator)
        != (&b.robot, &b.gait, &b.medium, &b.integrator)
        || a.post_friction != b.post_friction
    {
        bail!("the two ensembles differ in more than their posts");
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
        return emit(None, NAME, &summary);
    };
    emit(Some(dir), NAME, &summary)?;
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
        against_identity(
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
        Plot {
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
        Plot {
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
        Plot {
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
        against_identity(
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
        against_identity(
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
