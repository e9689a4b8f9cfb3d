//! The files `scatter sweep` writes beside `sweep.json`: `sweep.csv`, theta_70 and phi_85
//! against the gap with the fits, D against the sweep, the collapse, and for a sweep over the
//! servos `compliance.csv` and the compliance figures.

use crate::figures::plot::{Layer, Plot};
use crate::output::write;
use crate::results::sweep::{COLOURS, Group, Populations, Results, degrees};
use anyhow::Result;
use sim::experiment::sweep::{Population, SweepPoint};
use sim::stats::{Estimate, IntervalFit};
use std::path::Path;

/// One group's estimate against the gap, in degrees with its interval, and the single post's
/// value as a dashed reference line across the gaps.
fn against_gap(
    points: &[SweepPoint],
    gaps: &[f64],
    group: &Group,
    colour: &'static str,
    label: String,
    estimate: impl Fn(&SweepPoint) -> Option<Estimate>,
) -> Vec<Layer> {
    let mine = |p: &&SweepPoint| group.holds(p);
    let mut layers = Vec::new();
    if let Some(e) = points
        .iter()
        .filter(mine)
        .find(|p| p.gap.is_none())
        .and_then(&estimate)
    {
        layers.push(Layer::Line {
            points: gaps
                .iter()
                .map(|g| (g * 100.0, e.value.to_degrees()))
                .collect(),
            colour,
            dashed: true,
            label: "single post".into(),
        });
    }
    layers.push(Layer::Points {
        points: points
            .iter()
            .filter(mine)
            .filter_map(|p| {
                let (t, lo, hi) = degrees(&estimate(p)?);
                Some((p.gap? * 100.0, t, Some((lo, hi))))
            })
            .collect(),
        colour,
        label,
    });
    layers
}

/// Writes the sweep's CSV and figures into `dir`.
pub fn write_all(
    dir: &Path,
    results: &Results,
    groups: &[Group],
    gaps: &[f64],
    d_points: &[(f64, f64)],
    collapse_points: &[(f64, f64)],
    populations: Populations,
) -> Result<()> {
    write(dir, "sweep.csv", csv(results))?;
    let theta = theta_against_gap(results, groups, gaps, populations.theta);
    write(dir, "theta70_vs_gap.svg", theta.svg())?;
    write(
        dir,
        "phi85_vs_gap.svg",
        phi_against_gap(results, groups, gaps).svg(),
    )?;
    if let Some(fit) = &results.d_against_sweep {
        write(dir, "d_vs_sweep.svg", d_against_sweep(fit, d_points).svg())?;
    }
    if let Some(fit) = &results.collapse {
        let collapse = collapse(fit, collapse_points, populations.collapse);
        write(dir, "collapse.svg", collapse.svg())?;
    }
    if results.points.iter().any(|p| p.servos.is_some()) {
        crate::figures::compliance::write_all(dir, &results.points)?;
    }
    Ok(())
}

/// `sweep.csv`: a row per point, its gait, gap, theta_70 (all and head trials), tau_max,70
/// and phi_85.
fn csv(results: &Results) -> String {
    let mut csv = String::from(
        "amplitude_rad,frequency_hz,gap_cm,used,theta70_deg,theta70_low_deg,theta70_high_deg,theta70_head_deg,theta70_head_low_deg,theta70_head_high_deg,tau_max70_s,phi85_deg\n",
    );
    for p in &results.points {
        let gap = p
            .gap
            .map_or("single".to_string(), |g| format!("{:.2}", g * 100.0));
        let (t, lo, hi) = p
            .theta_70
            .as_ref()
            .map_or((f64::NAN, f64::NAN, f64::NAN), degrees);
        let (th, th_lo, th_hi) = p
            .theta_70_head
            .as_ref()
            .map_or((f64::NAN, f64::NAN, f64::NAN), degrees);
        let tau = p.tau_max_70.map_or(f64::NAN, |e| e.value);
        let phi = p.phi_85.map_or(f64::NAN, |e| e.value.to_degrees());
        csv += &format!(
            "{},{},{gap},{},{t:.3},{lo:.3},{hi:.3},{th:.3},{th_lo:.3},{th_hi:.3},{tau:.4},{phi:.2}\n",
            p.amplitude, p.frequency, p.used
        );
    }
    csv
}

/// theta_70 against d, with each fit, its band, and the single-post reference.
fn theta_against_gap(
    results: &Results,
    groups: &[Group],
    gaps: &[f64],
    population: Population,
) -> Plot {
    let mut layers = Vec::new();
    for (k, group) in groups.iter().enumerate() {
        let colour = COLOURS[k % COLOURS.len()];
        let label = group.label();
        if let Some(fit) = &group.fit {
            let (g0, g1) = gaps
                .iter()
                .fold((f64::MAX, f64::MIN), |(a, b), &g| (a.min(g), b.max(g)));
            let curve: Vec<(f64, f64, f64, f64)> = (0..=60)
                .map(|i| {
                    let g = g0 + (g1 - g0) * i as f64 / 60.0;
                    let (y, lo, hi) = fit.predict(g);
                    (g * 100.0, y.to_degrees(), lo.to_degrees(), hi.to_degrees())
                })
                .collect();
            layers.push(Layer::Band {
                points: curve.iter().map(|&(g, _, lo, hi)| (g, lo, hi)).collect(),
                colour,
                label: String::new(),
            });
            layers.push(Layer::Line {
                points: curve.iter().map(|&(g, y, _, _)| (g, y)).collect(),
                colour,
                dashed: false,
                label: format!("fit D = {:.2} cm", fit.d * 100.0),
            });
        }
        layers.extend(against_gap(
            &results.points,
            gaps,
            group,
            colour,
            label,
            |p| p.theta_70_of(population),
        ));
    }
    Plot {
        title: "Spread behind a row of five posts".into(),
        x_label: "gap d between post surfaces (cm)".into(),
        y_label: match population {
            Population::All => "theta_70 (degrees), 95 % CI; fit with 95 % prediction band",
            Population::Head => {
                "theta_70 over head trials (degrees), 95 % CI; fit with 95 % prediction band"
            }
        }
        .into(),
        layers,
    }
}

/// phi_85 against d: how far round the posts the longest contacts start.
fn phi_against_gap(results: &Results, groups: &[Group], gaps: &[f64]) -> Plot {
    let mut layers = Vec::new();
    for (k, group) in groups.iter().enumerate() {
        layers.extend(against_gap(
            &results.points,
            gaps,
            group,
            COLOURS[k % COLOURS.len()],
            group.label(),
            |p| p.phi_85,
        ));
    }
    Plot {
        title: "Impact location of the longest head contacts behind a row".into(),
        x_label: "gap d between post surfaces (cm)".into(),
        y_label: "phi_85 (degrees, reflected; -90 = leading point), 95 % CI".into(),
        layers,
    }
}

/// The fitted D against the lateral sweep of a segment, one point per amplitude.
fn d_against_sweep(fit: &IntervalFit, d_points: &[(f64, f64)]) -> Plot {
    let xs: Vec<f64> = d_points.iter().map(|p| p.0).collect();
    let (x0, x1) = xs
        .iter()
        .fold((f64::MAX, f64::MIN), |(a, b), &x| (a.min(x), b.max(x)));
    Plot {
        title: "Fitted D against the lateral sweep of a segment".into(),
        x_label: "2 l sin(zeta_max) (cm)".into(),
        y_label: "D (cm)".into(),
        layers: vec![
            Layer::Line {
                points: [x0, x1]
                    .iter()
                    .map(|&x| (x * 100.0, (fit.fit.intercept + fit.fit.slope * x) * 100.0))
                    .collect(),
                colour: COLOURS[1],
                dashed: false,
                label: format!("slope {:.2} (r = {:.2})", fit.fit.slope, fit.fit.r),
            },
            Layer::Points {
                points: d_points
                    .iter()
                    .map(|&(x, d)| (x * 100.0, d * 100.0, None))
                    .collect(),
                colour: COLOURS[0],
                label: "one fit per amplitude".into(),
            },
        ],
    }
}

/// The collapse of theta_70/zeta_max against omega tau_max,70, with its fit.
fn collapse(fit: &IntervalFit, collapse_points: &[(f64, f64)], population: Population) -> Plot {
    let (x0, x1) = collapse_points
        .iter()
        .fold((f64::MAX, f64::MIN), |(a, b), &(x, _)| (a.min(x), b.max(x)));
    Plot {
        title: "Collapse over amplitude, frequency and gap".into(),
        x_label: "omega tau_max,70 (rad)".into(),
        y_label: match population {
            Population::All => "theta_70 (all trials) / zeta_max",
            Population::Head => "theta_70 (head trials) / zeta_max",
        }
        .into(),
        layers: vec![
            Layer::Line {
                points: [x0, x1]
                    .iter()
                    .map(|&x| (x, fit.fit.intercept + fit.fit.slope * x))
                    .collect(),
                colour: COLOURS[1],
                dashed: false,
                label: format!(
                    "slope {:.3} [{:.3}, {:.3}]",
                    fit.fit.slope, fit.slope_interval.0, fit.slope_interval.1
                ),
            },
            Layer::Points {
                points: collapse_points.iter().map(|&(x, y)| (x, y, None)).collect(),
                colour: COLOURS[0],
                label: "one ensemble".into(),
            },
        ],
    }
}
