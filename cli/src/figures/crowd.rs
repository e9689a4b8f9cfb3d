//! What `scatter crowd` writes beside `crowd.json`: `crowd_runs.csv`, a row a run, and
//! `crowd_turn.svg`, the heading's turn per metre, measured and from the dilute limit,
//! against the area fraction.

use crate::figures::plot::{Layer, Plot};
use crate::results::sweep::COLOURS;
use sim::experiment::crowd_stats::CrowdStatistics;
use std::fmt::Write as _;

/// Every run of every crowd as CSV.
pub fn runs_csv(densities: &[CrowdStatistics]) -> String {
    let mut csv = String::from(
        "robots,area_fraction,run,distance_m,collisions,wall_hits,collisions_per_metre,\
         mean_free_path_m,turn_per_metre_rad2,polar_order,jammed,jammed_time\n",
    );
    for d in densities {
        for (k, r) in d.runs.iter().enumerate() {
            let _ = writeln!(
                csv,
                "{},{:.5},{k},{:.4},{},{},{:.5},{},{:.6},{:.4},{},{:.4}",
                r.robots,
                r.area_fraction,
                r.distance,
                r.collisions,
                r.wall_hits,
                r.collisions_per_metre,
                r.mean_free_path
                    .map_or(String::new(), |m| format!("{m:.4}")),
                r.turn_per_metre,
                r.polar_order,
                r.jammed,
                r.jammed_time,
            );
        }
    }
    csv
}

/// The turn per metre, measured (mean and standard error over runs) and from the dilute
/// limit, against the area fraction, as SVG.
pub fn turn(densities: &[CrowdStatistics]) -> String {
    let measured = densities
        .iter()
        .filter_map(|d| {
            let t = d.turn_per_metre?;
            let bar = t.error.map(|e| (t.mean - e, t.mean + e));
            Some((d.area_fraction, t.mean, bar))
        })
        .collect();
    let predicted: Vec<(f64, f64)> = densities
        .iter()
        .filter_map(|d| Some((d.area_fraction, d.dilute_turn_per_metre?)))
        .collect();
    let mut layers = vec![Layer::Points {
        points: measured,
        colour: COLOURS[0],
        label: "measured, mean ± s.e.".into(),
    }];
    if !predicted.is_empty() {
        layers.push(Layer::Line {
            points: predicted,
            colour: COLOURS[1],
            dashed: true,
            label: "dilute limit (pairs)".into(),
        });
    }
    Plot {
        title: "A crowd in an arena: the heading's turn per metre".into(),
        x_label: "area fraction of the robots' bodies".into(),
        y_label: "turn per metre (rad^2/m)".into(),
        layers,
    }
    .svg()
}
