//! What `scatter crowd` writes beside `crowd.json`: `crowd_runs.csv`, a row a run, and
//! `crowd_turn.svg`, the heading's turn per metre, measured (over every robot, and over each
//! kind's robots in a crowd of two kinds) and from the dilute limit, against the area
//! fraction.

use crate::figures::plot::{ErrorPoint, Layer, Plot};
use crate::results::sweep::COLOURS;
use sim::experiment::crowd_stats::{CrowdStatistics, GaitStatistics, Mean};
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

/// A mean turn per metre at `area_fraction`, with its standard error as a bar.
fn point(area_fraction: f64, turn: Option<Mean>) -> Option<ErrorPoint> {
    let t = turn?;
    let bar = t.error.map(|e| (t.mean - e, t.mean + e));
    Some((area_fraction, t.mean, bar))
}

/// Kind `k` of a crowd of the two `kinds`, in words short enough for the legend: its gait's
/// amplitude, and its frequency, waves, segments and segment length where the two kinds'
/// differ.
fn kind(k: usize, kinds: &[GaitStatistics; 2]) -> String {
    let g = &kinds[k];
    let mut words = format!("{}: {:.3} rad", ["crowd's", "second"][k], g.gait.amplitude);
    if kinds[0].gait.frequency != kinds[1].gait.frequency {
        let _ = write!(words, ", {} Hz", g.gait.frequency);
    }
    if kinds[0].gait.waves != kinds[1].gait.waves {
        let _ = write!(words, ", {} waves", g.gait.waves);
    }
    if let ([Some(a), Some(b)], Some(r)) = ([kinds[0].robot, kinds[1].robot], g.robot) {
        let (count, length) = (r.joints + 1, 100.0 * r.segment_length);
        let _ = match (a.joints != b.joints, a.segment_length != b.segment_length) {
            (true, true) => write!(words, ", {count} × {length:.1} cm segments"),
            (true, false) => write!(words, ", {count} segments"),
            (false, true) => write!(words, ", {length:.1} cm segments"),
            (false, false) => Ok(()),
        };
    }
    words
}

/// The turn per metre, measured (mean and standard error over runs; each kind's too in a
/// crowd of two) and from the dilute limit, against the area fraction, as SVG.
pub fn turn(densities: &[CrowdStatistics]) -> String {
    let measured = densities
        .iter()
        .filter_map(|d| point(d.area_fraction, d.turn_per_metre))
        .collect();
    let predicted: Vec<(f64, f64)> = densities
        .iter()
        .filter_map(|d| Some((d.area_fraction, d.dilute_turn_per_metre?)))
        .collect();
    let kinds = densities.first().and_then(|d| d.by_gait.as_ref());
    let label = match kinds {
        Some(_) => "every robot, mean ± s.e.",
        None => "measured, mean ± s.e.",
    };
    let mut layers = vec![Layer::Points {
        points: measured,
        colour: COLOURS[0],
        label: label.into(),
    }];
    if let Some(kinds) = kinds {
        for k in 0..2 {
            let points: Vec<ErrorPoint> = densities
                .iter()
                .filter_map(|d| point(d.area_fraction, d.by_gait.as_ref()?[k].turn_per_metre))
                .collect();
            layers.push(Layer::Points {
                points,
                colour: COLOURS[2 + k],
                label: kind(k, kinds),
            });
        }
    }
    // The turn rises with density, so the densest crowd's points would sit under the legend:
    // room above the highest bar's top, a third of it again, keeps them clear.
    let top = layers
        .iter()
        .flat_map(|l| match l {
            Layer::Points { points, .. } => points.as_slice(),
            _ => &[],
        })
        .map(|&(_, y, e)| e.map_or(y, |e| e.1))
        .chain(predicted.iter().map(|p| p.1))
        .fold(0.0, f64::max);
    let right = densities
        .iter()
        .map(|d| d.area_fraction)
        .fold(0.0, f64::max);
    layers.push(Layer::Room {
        point: (right, 1.45 * top),
    });
    if !predicted.is_empty() {
        let among_posts = densities.iter().any(|d| d.posts.is_some());
        layers.push(Layer::Line {
            points: predicted,
            colour: COLOURS[1],
            dashed: true,
            label: if among_posts {
                "dilute limit (pairs and posts)".into()
            } else {
                "dilute limit (pairs)".into()
            },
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
