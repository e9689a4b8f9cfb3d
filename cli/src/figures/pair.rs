//! What `scatter pair` writes beside `pair.json`: `pair_trials.csv`, a row a trial,
//! `pair_theta70.svg`, each robot's theta_70 against the crossing angle, `pair_theta.svg`,
//! the distribution of theta at each angle, and `pair_map_<beta>.png`, each angle's map of
//! head paths.

use crate::figures::plot::{Layer, Plot};
use crate::results::sweep::{COLOURS, degrees};
use sim::Histogram;
use sim::experiment::pair::PairRecord;
use sim::experiment::pair_stats::PairStatistics;
use std::fmt::Write as _;

/// The trials of every angle (`(beta, records)`, beta in rad) as CSV, angles in degrees.
pub fn trials_csv<'a>(angles: impl Iterator<Item = (f64, &'a [PairRecord])>) -> String {
    let mut csv = String::from(
        "beta_deg,index,x0_m,z0_m,x1_m,z1_m,theta0_deg,theta1_deg,away0_deg,away1_deg,\
         first,contact_s,tau_max0_s,tau_max1_s,still_touching\n",
    );
    for (beta, records) in angles {
        for r in records {
            let first = r.first.name();
            let _ = writeln!(
                csv,
                "{},{},{:.5},{:.5},{:.5},{:.5},{:.4},{:.4},{:.4},{:.4},{first},{:.4},{:.4},{:.4},{}",
                beta.to_degrees(),
                r.index,
                r.starts[0].x,
                r.starts[0].y,
                r.starts[1].x,
                r.starts[1].y,
                r.theta[0].to_degrees(),
                r.theta[1].to_degrees(),
                r.away[0].to_degrees(),
                r.away[1].to_degrees(),
                r.contact,
                r.tau_max[0],
                r.tau_max[1],
                r.still_touching,
            );
        }
    }
    csv
}

/// The distribution of theta (both robots, the trials that parted) at each angle
/// (`(beta, records)`, beta in rad), as SVG: a line per angle, counts per 4-degree bin.
pub fn theta_distribution<'a>(angles: impl Iterator<Item = (f64, &'a [PairRecord])>) -> String {
    let layers = angles
        .enumerate()
        .map(|(k, (beta, records))| {
            let thetas = records
                .iter()
                .filter(|r| !r.still_touching)
                .flat_map(|r| r.theta.map(f64::to_degrees));
            let h = Histogram::of(thetas, -90.0, 90.0, 45);
            Layer::Line {
                points: h
                    .edges
                    .windows(2)
                    .zip(&h.counts)
                    .map(|(e, c)| ((e[0] + e[1]) / 2.0, *c))
                    .collect(),
                colour: COLOURS[k % COLOURS.len()],
                dashed: false,
                label: format!("beta {:.0}°", beta.to_degrees()),
            }
        })
        .collect();
    Plot {
        title: "Two robots meeting: theta of both robots, the trials that parted".into(),
        x_label: "theta (deg)".into(),
        y_label: "robots per 4° bin".into(),
        layers,
    }
    .svg()
}

/// A pair ensemble's map of head paths ([`sim::experiment::pair_stats::map`]) as an RGB
/// image, `z` up, with its colour bar.
pub fn map_rgb(records: &[PairRecord], grid: sim::MapGrid) -> (usize, usize, Vec<u8>) {
    let nowhere = sim::experiment::PlacementBox {
        min: sim::glam::DVec2::splat(f64::INFINITY),
        size: sim::glam::DVec2::ZERO,
    };
    sim::io::export::map_rgb_of(
        grid,
        &sim::experiment::pair_stats::map(records),
        &[],
        nowhere,
    )
}

/// Each robot's theta_70 over every trial, with its 95 % interval, against beta (rad), as SVG.
pub fn theta_70<'a>(angles: impl Iterator<Item = (f64, &'a PairStatistics)>) -> String {
    let angles: Vec<_> = angles.collect();
    let layers = (0..2)
        .map(|k| Layer::Points {
            points: angles
                .iter()
                .filter_map(|(beta, s)| {
                    let (v, lo, hi) = degrees(s.robots[k].theta_70.as_ref()?);
                    Some((beta.to_degrees(), v, Some((lo, hi))))
                })
                .collect(),
            colour: COLOURS[k],
            label: format!("robot {k}"),
        })
        .collect();
    Plot {
        title: "Two robots meeting: theta_70 against the crossing angle".into(),
        x_label: "crossing angle beta (deg)".into(),
        y_label: "theta_70 (deg), 95 % interval".into(),
        layers,
    }
    .svg()
}
