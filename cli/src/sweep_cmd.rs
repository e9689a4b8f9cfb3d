//! `scatter sweep`: the §7 sweeps over gap, amplitude and frequency, with fits and plots.

use crate::plot::{Layer, Plot};
use sim::experiment::sweep::{InverseGapFit, SweepPoint};
use sim::experiment::trial::{Placement, Setup};
use sim::stats::Estimate;
use sim::stats::IntervalFit;
use sim::{PhysicsConfig, PostLayout};
use std::path::Path;

/// Colours for successive amplitudes or frequencies.
const COLOURS: [&str; 6] = [
    "#1f77b4", "#d62728", "#2ca02c", "#9467bd", "#ff7f0e", "#17becf",
];

fn degrees(e: &Estimate) -> (f64, f64, f64) {
    (
        e.value.to_degrees(),
        e.low.to_degrees(),
        e.high.to_degrees(),
    )
}

/// One (amplitude, frequency)'s estimate against the gap, in degrees with its interval, and
/// the single post's value as a dashed reference line across the gaps.
fn against_gap(
    points: &[SweepPoint],
    gaps: &[f64],
    (amplitude, frequency): (f64, f64),
    colour: &'static str,
    label: String,
    estimate: impl Fn(&SweepPoint) -> Option<Estimate>,
) -> Vec<Layer> {
    let mine = |p: &&SweepPoint| p.amplitude == amplitude && p.frequency == frequency;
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

/// Runs one ensemble of `trials` for `physics` and reduces it to a sweep point.
fn point(
    physics: PhysicsConfig,
    gap: Option<f64>,
    trials: u64,
    seed: u64,
    time_cap: f64,
) -> Result<SweepPoint, String> {
    let setup = Setup::new(physics, time_cap).map_err(|e| e.to_string())?;
    let starts: Vec<_> = (0..trials)
        .map(|k| (k, setup.place(Placement::Random, seed, k, trials)))
        .collect();
    let ensemble = crate::run_trials(&setup, &starts);
    let stats = ensemble.statistics(setup.physics.gait.omega(), seed);
    Ok(SweepPoint {
        amplitude: setup.physics.gait.amplitude,
        frequency: setup.physics.gait.frequency,
        gap,
        used: stats.used,
        theta_70: stats.theta_70,
        tau_max_70: stats.tau_max_70,
        phi_85: stats.phi_85,
    })
}

/// The sweep's results, as written to `sweep.json`.
#[derive(serde::Serialize, serde::Deserialize)]
pub struct Results {
    /// `scatter.sweep/1`.
    pub schema: String,
    /// Trials per point.
    pub trials_per_point: u64,
    /// The robot's segment length `l`, m.
    pub segment_length: f64,
    /// Seed.
    pub seed: u64,
    /// One per ensemble.
    pub points: Vec<SweepPoint>,
    /// One fit of theta_70 = (180/pi) D/d per (amplitude, frequency).
    pub inverse_gap_fits: Vec<(f64, f64, Option<InverseGapFit>)>,
    /// D against 2 l sin(zeta_max), over amplitudes (at the first frequency).
    pub d_against_sweep: Option<IntervalFit>,
    /// theta_70 / zeta_max against omega tau_max,70 over every point with head contacts.
    pub collapse: Option<IntervalFit>,
}

/// What to sweep.
pub struct Plan<'a> {
    /// The physics every point starts from.
    pub base: PhysicsConfig,
    /// Gaps, m.
    pub gaps: &'a [f64],
    /// Amplitudes, rad.
    pub amplitudes: &'a [f64],
    /// Frequencies, Hz.
    pub frequencies: &'a [f64],
    /// Trials per point.
    pub trials: u64,
    /// Seed.
    pub seed: u64,
    /// Time cap per trial, s.
    pub time_cap: f64,
    /// Run only the points whose number modulo `n` is `i`: `(i, n)`.
    pub shard: (u64, u64),
}

/// Runs the sweep's points (those of its shard) and writes the results.
pub fn run(plan: &Plan, out: Option<&Path>) -> Result<(), String> {
    let radius = match plan.base.posts {
        PostLayout::Single { radius } | PostLayout::Row { radius, .. } => radius,
        _ => sim::POST_RADIUS,
    };
    let mut points = Vec::new();
    let mut number = 0u64;
    let chatty = std::io::IsTerminal::is_terminal(&std::io::stderr());
    for &frequency in plan.frequencies {
        for &amplitude in plan.amplitudes {
            let gaps = std::iter::once(None).chain(plan.gaps.iter().map(|&g| Some(g)));
            for gap in gaps {
                number += 1;
                if (number - 1) % plan.shard.1 != plan.shard.0 {
                    continue;
                }
                let mut physics = plan.base.clone();
                physics.gait.amplitude = amplitude;
                physics.gait.frequency = frequency;
                physics.posts = match gap {
                    None => PostLayout::Single { radius },
                    Some(gap) => PostLayout::Row {
                        count: 5,
                        gap,
                        radius,
                    },
                };
                if chatty {
                    let what =
                        gap.map_or("single post".into(), |g| format!("gap {:.1} cm", g * 100.0));
                    eprintln!("amplitude {amplitude} rad, f {frequency} Hz: {what}");
                }
                points.push(point(physics, gap, plan.trials, plan.seed, plan.time_cap)?);
            }
        }
    }
    finish(
        points,
        plan.trials,
        plan.seed,
        plan.base.robot.segment_length,
        out,
    )
}

/// Fits and writes the results of `points` (a whole sweep, or merged shards of one).
pub fn finish(
    mut points: Vec<SweepPoint>,
    trials: u64,
    seed: u64,
    segment_length: f64,
    out: Option<&Path>,
) -> Result<(), String> {
    // One order however the points were run or merged: frequency, amplitude, then the single
    // post before the gaps.
    points.sort_by(|a, b| {
        (a.frequency, a.amplitude, a.gap.unwrap_or(-1.0))
            .partial_cmp(&(b.frequency, b.amplitude, b.gap.unwrap_or(-1.0)))
            .unwrap_or(std::cmp::Ordering::Equal)
    });
    let mut combos: Vec<(f64, f64)> = Vec::new();
    for p in &points {
        if !combos.contains(&(p.amplitude, p.frequency)) {
            combos.push((p.amplitude, p.frequency));
        }
    }
    let fits: Vec<(f64, f64, Option<InverseGapFit>)> = combos
        .iter()
        .map(|&(a, f)| {
            let at: Vec<(f64, f64)> = points
                .iter()
                .filter(|p| p.amplitude == a && p.frequency == f)
                .filter_map(|p| Some((p.gap?, p.theta_70?.value)))
                .collect();
            (a, f, InverseGapFit::of(&at))
        })
        .collect();
    let mut gaps: Vec<f64> = points.iter().filter_map(|p| p.gap).collect();
    gaps.sort_by(f64::total_cmp);
    gaps.dedup();
    let gaps = gaps.as_slice();
    let first_frequency = combos.first().map_or(0.0, |c| c.1);
    let l = segment_length;
    let d_points: Vec<(f64, f64)> = fits
        .iter()
        .filter(|(_, f, _)| *f == first_frequency)
        .filter_map(|(a, _, fit)| Some((2.0 * l * a.sin(), fit.as_ref()?.d)))
        .collect();
    let collapse_points: Vec<(f64, f64)> = points
        .iter()
        .filter_map(|p| {
            let omega = std::f64::consts::TAU * p.frequency;
            let tau = p.tau_max_70?.value;
            let theta = p.theta_70?.value;
            (p.amplitude > 0.0).then(|| (omega * tau, theta / p.amplitude))
        })
        .collect();
    let results = Results {
        schema: "scatter.sweep/1".into(),
        trials_per_point: trials,
        segment_length,
        seed,
        points,
        inverse_gap_fits: fits,
        d_against_sweep: IntervalFit::of(&d_points),
        collapse: IntervalFit::of(&collapse_points),
    };
    let json = serde_json::to_string_pretty(&results).map_err(|e| e.to_string())?;
    let Some(dir) = out else {
        println!("{json}");
        return Ok(());
    };
    std::fs::create_dir_all(dir).map_err(|e| format!("{}: {e}", dir.display()))?;
    let write = |name: &str, text: String| {
        let path = dir.join(name);
        std::fs::write(&path, text).map_err(|e| format!("{}: {e}", path.display()))
    };
    write("sweep.json", json)?;
    let mut csv = String::from(
        "amplitude_rad,frequency_hz,gap_cm,used,theta70_deg,theta70_low_deg,theta70_high_deg,tau_max70_s,phi85_deg\n",
    );
    for p in &results.points {
        let gap = p
            .gap
            .map_or("single".to_string(), |g| format!("{:.2}", g * 100.0));
        let (t, lo, hi) = p
            .theta_70
            .as_ref()
            .map_or((f64::NAN, f64::NAN, f64::NAN), degrees);
        let tau = p.tau_max_70.map_or(f64::NAN, |e| e.value);
        let phi = p.phi_85.map_or(f64::NAN, |e| e.value.to_degrees());
        csv += &format!(
            "{},{},{gap},{},{t:.3},{lo:.3},{hi:.3},{tau:.4},{phi:.2}\n",
            p.amplitude, p.frequency, p.used
        );
    }
    write("sweep.csv", csv)?;

    // theta_70 against d, with each fit, its band, and the single-post reference.
    let mut layers = Vec::new();
    for (k, (amplitude, frequency, fit)) in results.inverse_gap_fits.iter().enumerate() {
        let colour = COLOURS[k % COLOURS.len()];
        let label = format!("zeta_max {amplitude} rad, f {frequency} Hz");
        if let Some(fit) = fit {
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
            (*amplitude, *frequency),
            colour,
            label,
            |p| p.theta_70,
        ));
    }
    write(
        "theta70_vs_gap.svg",
        Plot {
            title: "Spread behind a row of five posts".into(),
            x_label: "gap d between post surfaces (cm)".into(),
            y_label: "theta_70 (degrees), 95 % CI; fit with 95 % prediction band".into(),
            layers,
        }
        .svg(),
    )?;
    // phi_85 against d (SPEC §9): how far round the posts the longest contacts start.
    let mut layers = Vec::new();
    for (k, (amplitude, frequency, _)) in results.inverse_gap_fits.iter().enumerate() {
        layers.extend(against_gap(
            &results.points,
            gaps,
            (*amplitude, *frequency),
            COLOURS[k % COLOURS.len()],
            format!("zeta_max {amplitude} rad, f {frequency} Hz"),
            |p| p.phi_85,
        ));
    }
    write(
        "phi85_vs_gap.svg",
        Plot {
            title: "Impact location of the longest head contacts behind a row".into(),
            x_label: "gap d between post surfaces (cm)".into(),
            y_label: "phi_85 (degrees, reflected; -90 = leading point), 95 % CI".into(),
            layers,
        }
        .svg(),
    )?;
    if let Some(fit) = &results.d_against_sweep {
        let xs: Vec<f64> = d_points.iter().map(|p| p.0).collect();
        let (x0, x1) = xs
            .iter()
            .fold((f64::MAX, f64::MIN), |(a, b), &x| (a.min(x), b.max(x)));
        write(
            "d_vs_sweep.svg",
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
            .svg(),
        )?;
    }
    if let Some(fit) = &results.collapse {
        let (x0, x1) = collapse_points
            .iter()
            .fold((f64::MAX, f64::MIN), |(a, b), &(x, _)| (a.min(x), b.max(x)));
        write(
            "collapse.svg",
            Plot {
                title: "Collapse over amplitude, frequency and gap".into(),
                x_label: "omega tau_max,70 (rad)".into(),
                y_label: "theta_70 / zeta_max".into(),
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
            .svg(),
        )?;
    }
    Ok(())
}
