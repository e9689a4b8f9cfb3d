//! The files `scatter remap` writes beside `remap.json`: the matched states and the remapped
//! starts as CSV, and the figures: row states against the nearest single-post state, the
//! distances and deviations, the tiled row starts, and the replaced collisions.

use crate::figures::particle::{POST_COLOURS, against_identity};
use crate::figures::plot::{Layer, Plot};
use crate::output::write;
use anyhow::Result;
use sim::experiment::{PlacementBox, Statistics};
use sim::model::remap::{Remapped, Report};
use sim::{Ensemble, Histogram};
use std::fmt::Write as _;
use std::path::Path;

/// A row's head collisions remapped onto a single post's, with what the figures need.
pub struct Remapping<'a> {
    /// The row's gap (m).
    pub gap: f64,
    /// The row's pitch, gap plus a post's diameter (m).
    pub pitch: f64,
    /// The single post's placement box.
    pub placement_box: PlacementBox,
    /// The remapping itself.
    pub report: &'a Report,
    /// The histogram of state distances.
    pub histogram: &'a Histogram,
    /// The single-post starts whose collision a neighbouring post replaced.
    pub replaced: &'a [&'a Remapped],
    /// The row's ensemble.
    pub row: &'a Ensemble,
    /// The row's statistics.
    pub row_stats: &'a Statistics,
}

/// Writes every file of the remapping into `dir`.
pub fn write_all(dir: &Path, r: &Remapping) -> Result<()> {
    write(dir, "remap_states.csv", states_csv(r.report))?;
    write(dir, "remap_starts.csv", starts_csv(r.report))?;
    write(dir, "remap_identity.svg", identity(r))?;
    write(dir, "remap_distance.svg", distances(r).svg())?;
    write(dir, "remap_deviation.svg", deviations(r.report).svg())?;
    write(dir, "remap_tiles.svg", tiles(r).svg())?;
    write(dir, "row_second_vs_longest.svg", second_against_longest(r))?;
    write(dir, "remap_tau.svg", replaced_taus(r))
}

/// `remap_states.csv`: each row head collision and its nearest single-post state.
fn states_csv(report: &Report) -> String {
    let mut csv =
        String::from("row_index,single_index,state_distance_rad,omega_tau_row,omega_tau_single\n");
    for m in &report.matches {
        let _ = writeln!(
            csv,
            "{},{},{:.4},{:.4},{:.4}",
            m.multi, m.single, m.distance, m.omega_tau_multi, m.omega_tau_single
        );
    }
    csv
}

/// `remap_starts.csv`: each single-post start, the row start nearest it and whether a
/// neighbouring post replaced its collision.
fn starts_csv(report: &Report) -> String {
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
    csv
}

/// The row's omega tau against the nearest single-post state's, with the identity line.
fn identity(r: &Remapping) -> String {
    let pairs: Vec<(f64, f64)> = r
        .report
        .matches
        .iter()
        .map(|m| (m.omega_tau_single, m.omega_tau_multi))
        .collect();
    against_identity(
        format!(
            "Row states against the nearest single-post state (d = {:.1} cm)",
            r.gap * 100.0
        ),
        ("omega tau_single (rad)", "omega tau_multi (rad)"),
        &pairs,
        POST_COLOURS[0],
        |n| format!("{n} row head collisions"),
    )
}

/// The histogram of distances to the nearest single-post state.
fn distances(r: &Remapping) -> Plot {
    Plot {
        title: "Distance to the nearest single-post state".into(),
        x_label: "distance in (eta, phi) (rad)".into(),
        y_label: "row head collisions".into(),
        layers: vec![Layer::Bars {
            bars: r
                .histogram
                .edges
                .windows(2)
                .zip(&r.histogram.counts)
                .map(|(e, c)| (e[0], e[1], *c))
                .collect(),
            colour: POST_COLOURS[0],
            label: format!(
                "correlation with |deviation|: {}",
                r.report
                    .distance_deviation_correlation
                    .map_or("n/a".into(), |r| format!("{r:.2}"))
            ),
        }],
    }
}

/// Each row head collision's deviation from its nearest single-post state against the
/// distance to it.
fn deviations(report: &Report) -> Plot {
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
}

/// Tiled row starts coloured by the post hit longest, the single box's width around the post,
/// and the single-post starts that were replaced.
fn tiles(r: &Remapping) -> Plot {
    let placement = r.placement_box;
    let half = placement.size.x / 2.0 + r.pitch / 2.0;
    let centre = placement.min.x + placement.size.x / 2.0;
    let near = |x: f64| (x - centre).abs() <= half;
    let mut layers = Vec::new();
    for (k, name) in [
        (-2, "post -2"),
        (-1, "post -1"),
        (0, "post in front"),
        (1, "post +1"),
        (2, "post +2"),
    ] {
        layers.push(Layer::Points {
            points: r
                .report
                .tiled
                .iter()
                .filter(|t| t.post == Some(k) && near(t.start.x))
                .map(|t| (t.start.x * 100.0, t.start.y * 100.0, None))
                .collect(),
            colour: POST_COLOURS[(k + 2) as usize],
            label: name.into(),
        });
    }
    layers.push(Layer::Points {
        points: r
            .report
            .tiled
            .iter()
            .filter(|t| t.post.is_none() && near(t.start.x))
            .map(|t| (t.start.x * 100.0, t.start.y * 100.0, None))
            .collect(),
        colour: "#cccccc",
        label: "no head collision".into(),
    });
    layers.push(Layer::Points {
        points: r
            .replaced
            .iter()
            .map(|r| (r.start.x * 100.0, r.start.y * 100.0, None))
            .collect(),
        colour: "#000000",
        label: "single-post start replaced".into(),
    });
    Plot {
        title: format!(
            "Row starts tiled by ±m (d + 2r), by the post hit longest (d = {:.1} cm)",
            r.gap * 100.0
        ),
        x_label: "start x (cm; the post in front at 0)".into(),
        y_label: "start z (cm)".into(),
        layers,
    }
}

/// Row trials with two or more head contacts: the second-longest against the longest.
fn second_against_longest(r: &Remapping) -> String {
    let seconds: Vec<(f64, f64)> = r
        .row
        .used()
        .filter(|t| t.head_contacts >= 2)
        .map(|t| (t.tau_max, t.tau_second))
        .collect();
    against_identity(
        format!(
            "Row trials with two or more head collisions: {:.0} % of head trials",
            r.row_stats.multiple_head_fraction * 100.0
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
                r.row_stats.head_fraction * 100.0
            )
        },
    )
}

/// Replaced single-post collisions: the replacement's tau against the original's.
fn replaced_taus(r: &Remapping) -> String {
    let taus: Vec<(f64, f64)> = r
        .replaced
        .iter()
        .map(|r| (r.tau_orig, r.nearest.tau_max))
        .collect();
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
                r.report.replaced, r.report.replaced_longer
            )
        },
    )
}
