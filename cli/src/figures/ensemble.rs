//! The files of an ensemble the command line draws itself: the map CSV and PNG, and the theta
//! plots (the trials CSV and the summary come from `sim::io::export`).

use crate::figures::plot::{ErrorPoint, Layer, Plot};
use anyhow::{Context as _, Result};
use sim::experiment::trial::{Interaction, Setup};
use sim::io::palette::okabe_ito::SERIES_HEX;
use sim::{Ensemble, Histogram, Statistics};
use std::path::Path;

/// The probability map as CSV: one line per row of pixels, from the smallest `z`, after a
/// comment line giving the grid.
pub fn map_csv(ensemble: &Ensemble) -> String {
    let g = ensemble.grid;
    let p = ensemble.probability();
    let mut out = format!(
        "# probability map: {} x {} pixels of {} m from x = {} m, z = {} m; rows by increasing z\n",
        g.nx, g.nz, g.pixel, g.min.x, g.min.y
    );
    for row in p.chunks(g.nx) {
        let line: Vec<String> = row.iter().map(|v| format!("{v:.4}")).collect();
        out += &line.join(",");
        out.push('\n');
    }
    out
}

/// The probability map as a PNG ([`sim::io::export::map_rgb`]).
pub fn map_png(ensemble: &Ensemble, setup: &Setup, path: &Path) -> Result<()> {
    rgb_png(sim::io::export::map_rgb(ensemble, setup), path)
}

/// Writes an RGB image `(width, height, bytes)` as PNG.
pub fn rgb_png((w, h, image): (usize, usize, Vec<u8>), path: &Path) -> Result<()> {
    let writing = || format!("writing {}", path.display());
    let file = std::fs::File::create(path).with_context(writing)?;
    let mut encoder = png::Encoder::new(std::io::BufWriter::new(file), w as u32, h as u32);
    encoder.set_color(png::ColorType::Rgb);
    encoder.set_depth(png::BitDepth::Eight);
    let mut writer = encoder.write_header().with_context(writing)?;
    writer.write_image_data(&image).with_context(writing)
}

fn bars(h: &Histogram) -> Vec<(f64, f64, f64)> {
    h.edges
        .windows(2)
        .zip(&h.counts)
        .map(|(e, c)| (e[0].to_degrees(), e[1].to_degrees(), *c))
        .collect()
}

/// The theta distributions: every trial, head trials by side hit, body-only trials, and the
/// whole set with the paper's placement noise.
pub fn theta_plot(stats: &Statistics, noisy: &Histogram) -> String {
    let line = |h: &Histogram| -> Vec<(f64, f64)> {
        h.edges
            .windows(2)
            .zip(&h.counts)
            .map(|(e, c)| ((e[0] + e[1]).to_degrees() / 2.0, *c))
            .collect()
    };
    Plot {
        title: format!("Scattering angles ({} trials)", stats.used),
        x_label: "theta (degrees), positive toward +x".into(),
        y_label: "trials per 2-degree bin".into(),
        layers: vec![
            Layer::Bars {
                bars: bars(&stats.theta_all),
                colour: "#999999",
                label: "all trials".into(),
            },
            Layer::Line {
                points: line(&stats.theta_head_left),
                colour: SERIES_HEX[0],
                dashed: false,
                label: "head hit the post's left (-x) side".into(),
            },
            Layer::Line {
                points: line(&stats.theta_head_right),
                colour: SERIES_HEX[1],
                dashed: false,
                label: "head hit the post's right (+x) side".into(),
            },
            Layer::Line {
                points: line(&stats.theta_body_only),
                colour: SERIES_HEX[2],
                dashed: false,
                label: "body only".into(),
            },
            Layer::Line {
                points: line(noisy),
                colour: "#000000",
                dashed: true,
                label: "all, with placement noise".into(),
            },
        ],
    }
    .svg()
}

/// |theta| against omega tau_max over head trials, with the linear fit.
pub fn omega_tau_plot(ensemble: &Ensemble, stats: &Statistics, omega: f64) -> String {
    let points: Vec<ErrorPoint> = ensemble
        .used()
        .filter(|t| t.interaction == Interaction::Head)
        .map(|t| (omega * t.tau_max, t.theta.abs().to_degrees(), None))
        .collect();
    let mut layers = vec![Layer::Points {
        points: points.clone(),
        colour: SERIES_HEX[0],
        label: "head trials".into(),
    }];
    if let Some(fit) = stats.theta_vs_omega_tau {
        let x1 = points.iter().map(|p| p.0).fold(0.0, f64::max);
        layers.push(Layer::Line {
            points: [0.0, x1]
                .iter()
                .map(|&x| (x, (fit.intercept + fit.slope * x).to_degrees()))
                .collect(),
            colour: SERIES_HEX[1],
            dashed: false,
            label: format!(
                "fit: {:.1} deg per rad, r = {:.2}",
                fit.slope.to_degrees(),
                fit.r
            ),
        });
    }
    Plot {
        title: "The turn grows with the head's contact time".into(),
        x_label: "omega tau_max (rad)".into(),
        y_label: "|theta| (degrees)".into(),
        layers,
    }
    .svg()
}
