//! What a sweep over the servos writes beside the usual sweep files: `compliance.csv` (every
//! servo point: its servos, theta_70, tau_max,70 and the class fractions) and three figures,
//! each against the stiffness (log scale) or, with one stiffness, against the torque limit:
//! `compliance_theta70.svg`, `compliance_tau70.svg` and `compliance_classes.svg`.

use crate::figures::plot::{ErrorPoint, Layer, Plot};
use crate::output::write;
use crate::physics_args::{limit_label, limit_text};
use crate::results::sweep::{COLOURS, degrees};
use anyhow::Result;
use sim::Servos;
use sim::experiment::sweep::SweepPoint;
use std::path::Path;

/// The x axis of a comparison across servo settings, here and in `scatter field`'s.
#[derive(Clone, Copy, PartialEq)]
pub enum Across {
    /// log10 of the stiffness; one series per torque limit and post set-up.
    Stiffness,
    /// The torque limit; one series per post set-up (unlimited points are left out).
    Limit,
}

impl Across {
    /// Across the stiffness if `settings` have more than one, else across the torque limit.
    pub fn of(settings: impl Iterator<Item = Servos>) -> Self {
        let mut stiffnesses: Vec<f64> = settings.map(|s| s.stiffness).collect();
        stiffnesses.sort_by(f64::total_cmp);
        stiffnesses.dedup();
        if stiffnesses.len() > 1 {
            Across::Stiffness
        } else {
            Across::Limit
        }
    }

    /// Where `servos` sit on the axis, if they have a place there.
    pub fn x(self, servos: &Servos) -> Option<f64> {
        match self {
            Across::Stiffness => Some(servos.stiffness.log10()),
            Across::Limit => servos.torque_limit,
        }
    }

    /// The axis's label.
    pub fn label(self) -> &'static str {
        match self {
            Across::Stiffness => "servo stiffness k, log10 (N m/rad)",
            Across::Limit => "servo torque limit (N m)",
        }
    }
}

fn post_label(gap: Option<f64>) -> String {
    gap.map_or("single post".into(), |g| {
        format!("row, gap {:.1} cm", g * 100.0)
    })
}

/// One point's value on the x axis, if it has one.
fn x_of(across: Across, p: &SweepPoint) -> Option<f64> {
    across.x(&p.servos?)
}

/// Points with servos, grouped into series: (label, points in x order).
fn series(points: &[SweepPoint], across: Across) -> Vec<(String, Vec<&SweepPoint>)> {
    let mut out: Vec<(String, Vec<&SweepPoint>)> = Vec::new();
    for p in points.iter().filter(|p| x_of(across, p).is_some()) {
        let Some(servos) = p.servos else { continue };
        let label = match across {
            Across::Stiffness => format!("{}, {}", post_label(p.gap), limit_label(&servos)),
            Across::Limit => format!("{}, k {} N m/rad", post_label(p.gap), servos.stiffness),
        };
        // The gait only when the sweep has more than one.
        let one_gait = points
            .iter()
            .all(|q| (q.amplitude, q.frequency) == (p.amplitude, p.frequency));
        let label = if one_gait {
            label
        } else {
            format!("{label} (zeta_max {}, f {} Hz)", p.amplitude, p.frequency)
        };
        match out.iter_mut().find(|(l, _)| *l == label) {
            Some((_, members)) => members.push(p),
            None => out.push((label, vec![p])),
        }
    }
    for (_, members) in &mut out {
        members.sort_by(|a, b| {
            x_of(across, a)
                .unwrap_or(0.0)
                .total_cmp(&x_of(across, b).unwrap_or(0.0))
        });
    }
    out
}

/// One figure: `value` of every series against the x axis, each series's points joined.
fn figure(
    points: &[SweepPoint],
    across: Across,
    title: &str,
    y_label: &str,
    value: impl Fn(&SweepPoint) -> Option<(f64, Option<(f64, f64)>)>,
) -> String {
    let series = series(points, across)
        .into_iter()
        .map(|(label, members)| {
            let marks = members
                .iter()
                .filter_map(|p| {
                    let (y, bar) = value(p)?;
                    Some((x_of(across, p)?, y, bar))
                })
                .collect();
            (label, marks)
        })
        .collect();
    across_figure(across, title, y_label, series, true)
}

/// A figure against the servo axis, `scatter sweep`'s and `scatter field`'s alike: a series of
/// points with error bars for each label, in the series colours, joined by lines if `joined`.
pub fn across_figure(
    across: Across,
    title: &str,
    y_label: &str,
    series: Vec<(String, Vec<ErrorPoint>)>,
    joined: bool,
) -> String {
    let layers = series
        .into_iter()
        .enumerate()
        .flat_map(|(k, (label, marks))| {
            let colour = COLOURS[k % COLOURS.len()];
            let line = joined.then(|| Layer::Line {
                points: marks.iter().map(|&(x, y, _)| (x, y)).collect(),
                colour,
                dashed: false,
                label: String::new(),
            });
            line.into_iter().chain([Layer::Points {
                points: marks,
                colour,
                label,
            }])
        })
        .collect();
    Plot {
        title: title.into(),
        x_label: across.label().into(),
        y_label: y_label.into(),
        layers,
    }
    .svg()
}

/// Writes `compliance.csv` and the compliance figures for the servo points of a sweep.
pub fn write_all(dir: &Path, points: &[SweepPoint]) -> Result<()> {
    let mut csv = String::from(
        "stiffness_nm_per_rad,damping_nms_per_rad,torque_limit_nm,amplitude_rad,frequency_hz,gap_cm,used,theta70_deg,theta70_low_deg,theta70_high_deg,theta70_head_deg,tau_max70_s,tau_max70_low_s,tau_max70_high_s,none_fraction,head_fraction,body_only_fraction\n",
    );
    for p in points {
        let Some(servos) = p.servos else { continue };
        let nan3 = (f64::NAN, f64::NAN, f64::NAN);
        let (t, lo, hi) = p.theta_70.as_ref().map_or(nan3, degrees);
        let th = p
            .theta_70_head
            .as_ref()
            .map_or(f64::NAN, |e| e.value.to_degrees());
        let (tau, tau_lo, tau_hi) = p.tau_max_70.map_or(nan3, |e| (e.value, e.low, e.high));
        let [none, head, body] = p.classes.unwrap_or([f64::NAN; 3]);
        let limit = limit_text(&servos);
        let gap = p
            .gap
            .map_or("single".to_string(), |g| format!("{:.2}", g * 100.0));
        csv += &format!(
            "{},{},{limit},{},{},{gap},{},{t:.3},{lo:.3},{hi:.3},{th:.3},{tau:.4},{tau_lo:.4},{tau_hi:.4},{none:.4},{head:.4},{body:.4}\n",
            servos.stiffness, servos.damping, p.amplitude, p.frequency, p.used
        );
    }
    write(dir, "compliance.csv", csv)?;
    let across = Across::of(points.iter().filter_map(|p| p.servos));
    write(
        dir,
        "compliance_theta70.svg",
        figure(
            points,
            across,
            "Spread of the scattering angle as the servos yield",
            "theta_70 (degrees), 95 % CI",
            |p| {
                let (t, lo, hi) = degrees(p.theta_70.as_ref()?);
                Some((t, Some((lo, hi))))
            },
        ),
    )?;
    write(
        dir,
        "compliance_tau70.svg",
        figure(
            points,
            across,
            "Head-post contact time as the servos yield",
            "tau_max,70 over head trials (s), 95 % CI",
            |p| {
                let e = p.tau_max_70?;
                Some((e.value, Some((e.low, e.high))))
            },
        ),
    )?;
    write(
        dir,
        "compliance_classes.svg",
        figure(
            points,
            across,
            "Trials with a head-post collision as the servos yield",
            "fraction of counted trials with a head contact",
            |p| Some((p.classes?[1], None)),
        ),
    )
}
