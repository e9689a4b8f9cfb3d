//! The files `scatter bodies` writes beside `bodies.json`: `bodies.csv`, theta_70 along each
//! axis of bodies, the best predictor of |theta|, and the collapse across bodies.

use crate::figures::plot::{ErrorPoint, Layer, Plot};
use crate::output::write;
use crate::results::bodies::{
    BodyPoint, BodySpec, Correlation, Results, ground_order, is_amplitude_variant,
};
use crate::results::sweep::{COLOURS, degrees};
use anyhow::Result;
use std::path::Path;

/// `plot`, lifted clear of its legend ([`headroom`]).
fn lifted(mut plot: Plot) -> String {
    if let Some(line) = headroom(&plot.layers) {
        plot.layers.push(line);
    }
    plot.svg()
}

/// Writes the study's table and figures into `dir`.
pub fn write_all(dir: &Path, results: &Results) -> Result<()> {
    write(dir, "bodies.csv", csv(results))?;
    write(
        dir,
        "theta70_vs_length.svg",
        lifted(against_length(results)),
    )?;
    let base = results.base;
    let waves = along(
        results,
        |b| b.segments == base.segments && b.amplitude == base.amplitude,
        |b| b.waves,
    );
    write(
        dir,
        "theta70_vs_waves.svg",
        lifted(theta_plot(
            "theta_70 against the waves on the body",
            "waves on the body, k",
            waves,
        )),
    )?;
    let amplitudes = along(results, |b| is_amplitude_variant(b, &base), |b| b.amplitude);
    write(
        dir,
        "theta70_vs_amplitude.svg",
        lifted(theta_plot(
            "theta_70 against the joint amplitude",
            "joint amplitude zeta_max (rad)",
            amplitudes,
        )),
    )?;
    write(dir, "predictors.svg", lifted(predictors(results)))?;
    write(dir, "collapse.svg", lifted(collapse(results)))
}

/// `bodies.csv`: a row per point.
fn csv(results: &Results) -> String {
    let mut csv = String::from(
        "segments,waves,amplitude_rad,length_cm,tangent_amplitude_deg,medium,gap_cm,trials,used,failed,unphysical,theta70_deg,theta70_low_deg,theta70_high_deg,theta70_head_deg,tau_max70_s,tau_max70_low_s,tau_max70_high_s,none_fraction,head_fraction,body_only_fraction,r_tau_max,r_tau_max_low,r_tau_max_high,r_tau_body,r_tau_body_low,r_tau_body_high,r_transit,r_transit_low,r_transit_high,best_predictor\n",
    );
    let nan3 = (f64::NAN, f64::NAN, f64::NAN);
    let r3 = |c: Option<Correlation>| c.map_or(nan3, |c| (c.r, c.low, c.high));
    for p in &results.points {
        let b = p.body;
        let gap = p
            .gap
            .map_or("single".to_string(), |g| format!("{:.2}", g * 100.0));
        let (t, lo, hi) = p.theta_70.as_ref().map_or(nan3, degrees);
        let th = p.theta_70_head.map_or(f64::NAN, |e| e.value.to_degrees());
        let (tau, tau_lo, tau_hi) = p.tau_max_70.map_or(nan3, |e| (e.value, e.low, e.high));
        let [none, head, body] = p.classes.unwrap_or([f64::NAN; 3]);
        let correlations = [
            p.predictors.tau_max,
            p.predictors.tau_body,
            p.predictors.transit,
        ]
        .map(|c| {
            let (r, lo, hi) = r3(c);
            format!("{r:.3},{lo:.3},{hi:.3}")
        })
        .join(",");
        csv += &format!(
            "{},{},{},{:.1},{:.1},{},{gap},{},{},{},{},{t:.3},{lo:.3},{hi:.3},{th:.3},{tau:.4},{tau_lo:.4},{tau_hi:.4},{none:.4},{head:.4},{body:.4},{correlations},{}\n",
            b.segments,
            b.waves,
            b.amplitude,
            p.length * 100.0,
            p.tangent_amplitude.to_degrees(),
            p.medium,
            p.trials,
            p.used,
            p.failed,
            p.unphysical,
            p.predictors.best().unwrap_or("none"),
        );
    }
    csv
}

/// A series' colour: one per ground and post set-up, in a fixed order.
fn colour(medium: &str, row: bool) -> &'static str {
    let ground = ground_order(medium).unwrap_or(0);
    COLOURS[(2 * ground + usize::from(row)) % COLOURS.len()]
}

/// theta_70 (degrees, with its interval) at `x` of `p`.
fn theta_at(p: &BodyPoint, x: f64) -> Option<ErrorPoint> {
    let (t, lo, hi) = degrees(p.theta_70.as_ref()?);
    Some((x, t, Some((lo, hi))))
}

/// One series per ground and post set-up: theta_70 at `x` of each body `on` holds.
fn along(
    results: &Results,
    on: impl Fn(&BodySpec) -> bool,
    x: impl Fn(&BodySpec) -> f64,
) -> Vec<Layer> {
    let mut layers = Vec::new();
    for medium in media(results) {
        for row in [false, true] {
            let points: Vec<ErrorPoint> = (results.points.iter())
                .filter(|p| p.medium == medium && p.gap.is_some() == row && on(&p.body))
                .filter_map(|p| theta_at(p, x(&p.body)))
                .collect();
            let posts = if row { "row" } else { "single post" };
            layers.push(Layer::Points {
                points,
                colour: colour(&medium, row),
                label: format!("{medium}, {posts}"),
            });
        }
    }
    layers
}

/// The grounds the study ran on, in order.
fn media(results: &Results) -> Vec<String> {
    let mut media: Vec<String> = results.points.iter().map(|p| p.medium.clone()).collect();
    media.dedup();
    media
}

/// An undrawn line that lifts the top of the plot to 1.7 times the highest point, so that the
/// legend (top right) covers none of them.
fn headroom(layers: &[Layer]) -> Option<Layer> {
    let (mut x, mut top) = (f64::NAN, f64::NAN);
    for layer in layers {
        if let Layer::Points { points, .. } = layer {
            for &(px, py, bar) in points {
                x = x.min(px);
                top = top.max(bar.map_or(py, |(_, high)| high.max(py)));
            }
        }
    }
    (x.is_finite() && top > 0.0).then(|| Layer::Line {
        points: vec![(x, 0.0), (x, 1.7 * top)],
        colour: "none",
        dashed: false,
        label: String::new(),
    })
}

fn theta_plot(title: &str, x_label: &str, layers: Vec<Layer>) -> Plot {
    Plot {
        title: title.into(),
        x_label: x_label.into(),
        y_label: "theta_70 over all counted trials (degrees), 95 % CI".into(),
        layers,
    }
}

/// theta_70 at a single post against the body's length: at the base's waves (filled
/// colours of each ground) and at the base's wavelength (the paired colour).
fn against_length(results: &Results) -> Plot {
    let base = results.base;
    let per_joint = base.waves / base.joints() as f64;
    let mut layers = Vec::new();
    for medium in media(results) {
        for same_wavelength in [false, true] {
            let points: Vec<ErrorPoint> = (results.points.iter())
                .filter(|p| p.medium == medium && p.gap.is_none())
                .filter(|p| p.body.amplitude == base.amplitude)
                .filter(|p| {
                    let b = p.body;
                    if same_wavelength {
                        (b.waves / b.joints() as f64 - per_joint).abs() < 1e-3 / b.joints() as f64
                    } else {
                        b.waves == base.waves
                    }
                })
                .filter_map(|p| theta_at(p, p.length * 100.0))
                .collect();
            let held = if same_wavelength {
                "its wavelength"
            } else {
                "k"
            };
            layers.push(Layer::Points {
                points,
                colour: colour(&medium, same_wavelength),
                label: format!("{medium}, {held} held"),
            });
        }
    }
    Plot {
        title: "theta_70 at a single post against the body's length".into(),
        x_label: "body length, nose to tail (cm)".into(),
        y_label: "theta_70 over all counted trials (degrees), 95 % CI".into(),
        layers,
    }
}

/// Each point's r(|theta|, tau_max) against the best of r(|theta|, tau_body) and
/// r(|theta|, t_transit): below the diagonal, tau_max predicts best.
fn predictors(results: &Results) -> Plot {
    let mut layers = vec![Layer::Line {
        points: vec![(-0.2, -0.2), (1.0, 1.0)],
        colour: "#999999",
        dashed: true,
        label: "equal".into(),
    }];
    for medium in media(results) {
        let points = (results.points.iter())
            .filter(|p| p.medium == medium)
            .filter_map(|p| {
                let ours = p.predictors.tau_max?;
                let other = p.predictors.best_other()?;
                Some((ours.r, other.r, Some((other.low, other.high))))
            })
            .collect();
        layers.push(Layer::Points {
            points,
            colour: colour(&medium, false),
            label: format!("{medium}: one body, single post or row"),
        });
    }
    Plot {
        title: "Which contact time predicts |theta|".into(),
        x_label: "r(|theta|, tau_max)".into(),
        y_label: "best of r(|theta|, tau_body), r(|theta|, t_transit), 95 % CI".into(),
        layers,
    }
}

/// theta_70/zeta_max against omega tau_max,70 over every body, per ground, with each
/// ground's fit.
fn collapse(results: &Results) -> Plot {
    let mut layers = Vec::new();
    for medium in media(results) {
        let colour = colour(&medium, false);
        let points: Vec<(f64, f64)> = (results.points.iter())
            .filter(|p| p.medium == medium)
            .filter_map(|p| p.collapse(results.frequency))
            .collect();
        let fit = results
            .collapse
            .iter()
            .find(|c| c.medium == medium && c.bodies == "all")
            .and_then(|c| c.fit.as_ref());
        if let Some(fit) = fit {
            let (x0, x1) = points
                .iter()
                .fold((f64::MAX, f64::MIN), |(a, b), &(x, _)| (a.min(x), b.max(x)));
            layers.push(Layer::Line {
                points: [x0, x1]
                    .iter()
                    .map(|&x| (x, fit.fit.intercept + fit.fit.slope * x))
                    .collect(),
                colour,
                dashed: false,
                label: format!(
                    "{medium}: slope {:.3} [{:.3}, {:.3}]",
                    fit.fit.slope, fit.slope_interval.0, fit.slope_interval.1
                ),
            });
        }
        layers.push(Layer::Points {
            points: points.iter().map(|&(x, y)| (x, y, None)).collect(),
            colour,
            label: format!("{medium}: one body, single post or row"),
        });
    }
    Plot {
        title: "Collapse across bodies".into(),
        x_label: "omega tau_max,70 (rad)".into(),
        y_label: "theta_70 (head trials) / zeta_max".into(),
        layers,
    }
}
