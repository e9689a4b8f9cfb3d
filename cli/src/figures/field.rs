//! The files `scatter field` writes beside `field.json`: `field.csv` and the plots against
//! density, and on a sweep over the servos `field_compliance.csv` and the plots against
//! compliance.

use crate::figures::compliance::{Across, across_figure};
use crate::figures::plot::{ErrorPoint, Layer, Plot};
use crate::physics_args::limit_text;
use crate::results::field::{Output, Point};
use sim::Estimate;
use sim::experiment::FieldStatistics;
use std::fmt::Write as _;

const COLOURS: [&str; 6] = sim::io::palette::okabe_ito::SERIES_HEX;

/// Every servo setting and density: crossed, trapped, speed and heading spread, with intervals.
pub fn compliance_csv(outputs: &[Output]) -> String {
    let mut out = String::from(
        "stiffness_nm_per_rad,damping_nms_per_rad,torque_limit_nm,area_fraction,trials,crossed,\
         crossed_fraction,crossed_low,crossed_high,trapped_fraction,trapped_low,trapped_high,\
         speed_ratio,speed_ratio_low,speed_ratio_high,spread_rate,spread_rate_low,spread_rate_high\n",
    );
    for o in outputs {
        let Some(servos) = o.servos else { continue };
        let limit = limit_text(&servos);
        for p in &o.points {
            let s = &p.statistics;
            let crossed = crossed_fraction(s);
            let _ = writeln!(
                out,
                "{},{},{limit},{},{},{},{},{},{},{}",
                servos.stiffness,
                servos.damping,
                p.area_fraction,
                s.trials,
                s.outcomes.crossed,
                cells(&Some(crossed)),
                cells(&Some(s.trapped)),
                cells(&s.speed_ratio),
                cells(&s.spread_rate),
            );
        }
    }
    out
}

/// The fraction of trials that crossed the field, with its Wilson interval.
fn crossed_fraction(s: &FieldStatistics) -> Estimate {
    Estimate::wilson(s.outcomes.crossed, s.trials)
}

/// Crossed, trapped, speed and heading spread against the stiffness (log scale) or, with one
/// stiffness, the torque limit: one series per density.
pub fn compliance_plots(outputs: &[Output]) -> Vec<(&'static str, String)> {
    let across = Across::of(outputs.iter().filter_map(|o| o.servos));
    let fractions: Vec<f64> = outputs
        .first()
        .map(|o| o.points.iter().map(|p| p.area_fraction).collect())
        .unwrap_or_default();
    let plot = |title: &str, y_label: &str, f: &dyn Fn(&FieldStatistics) -> Option<Estimate>| {
        let series = fractions
            .iter()
            .map(|&fraction| {
                let points = outputs
                    .iter()
                    .filter_map(|o| {
                        let x = across.x(&o.servos?)?;
                        let p = o.points.iter().find(|p| p.area_fraction == fraction)?;
                        let e = f(&p.statistics)?;
                        Some((x, e.value, Some((e.low, e.high))))
                    })
                    .collect();
                (format!("area fraction {fraction:.3}"), points)
            })
            .collect();
        across_figure(across, title, y_label, series, false)
    };
    vec![
        (
            "crossed_vs_compliance.svg",
            plot(
                "Trials that cross the field, by servo compliance",
                "fraction crossed, 95 % CI",
                &|s| Some(crossed_fraction(s)),
            ),
        ),
        (
            "trapped_vs_compliance.svg",
            plot(
                "Trials trapped in the field, by servo compliance",
                "fraction trapped, 95 % CI",
                &|s| Some(s.trapped),
            ),
        ),
        (
            "speed_vs_compliance.svg",
            plot(
                "Speed through the field, by servo compliance",
                "speed through the field / free speed, 95 % CI",
                &|s| s.speed_ratio,
            ),
        ),
        (
            "spread_vs_compliance.svg",
            plot(
                "Heading spread per metre, by servo compliance",
                "d<theta^2>/ds (rad^2/m), 95 % CI",
                &|s| s.spread_rate,
            ),
        ),
    ]
}

fn cells(e: &Option<Estimate>) -> String {
    match e {
        Some(e) => format!("{},{},{}", e.value, e.low, e.high),
        None => ",,".into(),
    }
}

/// `field_realisations.csv`, with several fields per density: a row per field (its seed,
/// size, outcomes, spread per metre against its prediction), then a row per density over its
/// fields (`field` = `all`: the mean with its 95 % t interval over fields).
pub fn realisations_csv(points: &[Point]) -> String {
    let mut out = String::from(
        "point_area_fraction,field,field_seed,posts,area_fraction,trials,crossed,trapped,\
         spread_rate,spread_rate_low,spread_rate_high,prediction,prediction_low,prediction_high,ratio,ratio_low,ratio_high\n",
    );
    for p in points {
        for (j, f) in p.fields.iter().enumerate() {
            let s = &f.statistics;
            let ratio = f.ratio().map_or(String::new(), |r| r.to_string());
            let _ = writeln!(
                out,
                "{},{j},{},{},{},{},{},{},{},{},{ratio},,",
                p.area_fraction,
                f.field_seed,
                f.posts,
                f.area_fraction,
                s.trials,
                s.outcomes.crossed,
                s.outcomes.trapped,
                cells(&s.spread_rate),
                cells(&Some(f.prediction)),
            );
        }
        if let Some(o) = &p.over_fields {
            let _ = writeln!(
                out,
                "{},all,,,,,,,{},,,,{}",
                p.area_fraction,
                cells(&Some(o.spread_rate)),
                cells(&Some(o.ratio)),
            );
        }
    }
    out
}

/// `field.csv`: a row per density, its outcomes and every estimate with its interval.
pub fn csv(points: &[Point]) -> String {
    let mut out = String::from(
        "area_fraction,density_per_m2,posts,trials,crossed,trapped,escaped_sideways,timed_out,blew_up,\
         spread_rate,spread_rate_low,spread_rate_high,prediction,prediction_low,prediction_high,\
         collision_rate_per_m,collision_rate_low,collision_rate_high,trapped_fraction,trapped_low,trapped_high,\
         speed_ratio,speed_ratio_low,speed_ratio_high,mean_free_path_m,mean_free_path_low,mean_free_path_high\n",
    );
    for p in points {
        let s = &p.statistics;
        let o = s.outcomes;
        let _ = writeln!(
            out,
            "{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{}",
            p.area_fraction,
            p.density_per_m2,
            p.posts,
            s.trials,
            o.crossed,
            o.trapped,
            o.escaped_sideways,
            o.timed_out,
            o.blew_up,
            cells(&s.spread_rate),
            cells(&Some(p.prediction)),
            cells(&s.collision_rate),
            s.trapped.value,
            s.trapped.low,
            s.trapped.high,
            cells(&s.speed_ratio),
            cells(&s.mean_free_path),
        );
    }
    out
}

/// Points with error bars from estimates, against `x`.
fn error_points(points: &[Point], f: impl Fn(&Point) -> Option<Estimate>) -> Vec<ErrorPoint> {
    points
        .iter()
        .filter_map(|p| f(p).map(|e| (p.area_fraction, e.value, Some((e.low, e.high)))))
        .collect()
}

/// The plots against density: spread with the dilute prediction, trapped, speed, and the
/// mean squared heading against distance.
pub fn plots(points: &[Point]) -> Vec<(&'static str, String)> {
    let spread = Plot {
        title: "Heading spread per metre against density".into(),
        x_label: "area fraction of posts".into(),
        y_label: "d<theta^2>/ds (rad^2/m), 95 % CI".into(),
        layers: vec![
            Layer::Band {
                points: points
                    .iter()
                    .map(|p| (p.area_fraction, p.prediction.low, p.prediction.high))
                    .collect(),
                colour: COLOURS[1],
                label: "dilute prediction n w <theta^2>, 95 % CI".into(),
            },
            Layer::Line {
                points: points
                    .iter()
                    .map(|p| (p.area_fraction, p.prediction.value))
                    .collect(),
                colour: COLOURS[1],
                dashed: true,
                label: "dilute prediction".into(),
            },
            Layer::Points {
                points: error_points(points, |p| p.statistics.spread_rate),
                colour: COLOURS[0],
                label: "simulated".into(),
            },
        ],
    };
    let trapped = Plot {
        title: "Trapped against density".into(),
        x_label: "area fraction of posts".into(),
        y_label: "fraction of trials trapped, 95 % CI".into(),
        layers: vec![Layer::Points {
            points: error_points(points, |p| Some(p.statistics.trapped)),
            colour: COLOURS[2],
            label: "trapped".into(),
        }],
    };
    let speed = Plot {
        title: "Speed through the field against density".into(),
        x_label: "area fraction of posts".into(),
        y_label: "speed through the field / free speed, 95 % CI".into(),
        layers: vec![Layer::Points {
            points: error_points(points, |p| p.statistics.speed_ratio),
            colour: COLOURS[3],
            label: "trials that crossed".into(),
        }],
    };
    let curves = Plot {
        title: "Mean squared heading against distance travelled (while half the trials run)".into(),
        x_label: "distance travelled s (m)".into(),
        y_label: "<theta^2> (rad^2)".into(),
        layers: points
            .iter()
            .enumerate()
            .map(|(k, p)| Layer::Line {
                points: p
                    .statistics
                    .spread
                    .iter()
                    // Where at least half the trials still are: past that, a few wanderers.
                    .filter(|(_, v, n)| 2 * n >= p.statistics.trials && v.is_finite())
                    .map(|&(s, v, _)| (s, v))
                    .collect(),
                colour: COLOURS[k % COLOURS.len()],
                dashed: false,
                label: format!("area fraction {:.3}", p.area_fraction),
            })
            .collect(),
    };
    vec![
        ("spread_vs_density.svg", spread.svg()),
        ("trapped_vs_density.svg", trapped.svg()),
        ("speed_vs_density.svg", speed.svg()),
        ("spread_vs_distance.svg", curves.svg()),
    ]
}
