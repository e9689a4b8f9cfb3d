//! What the particle model's subcommands (`model`, `compare`, `remap`) share: their colours,
//! the state-map figure, plots against the identity line, and small summaries.

use crate::figures::plot::{Cell as PlotCell, Layer, Plot};
use sim::model::particle::{Cell, StateMap};

/// Colours for posts counted from the one in front: -2, -1, 0, +1, +2; then others.
pub const POST_COLOURS: [&str; 6] = sim::io::palette::okabe_ito::SERIES_HEX;
/// The colour of forbidden states.
const FORBIDDEN: [u8; 3] = [205, 205, 205];
/// The colour of pinned states (and of the blank background).
const PINNED: [u8; 3] = [255, 255, 255];

/// The map's cells as plot cells, `eta` and `phi` in degrees, coloured by `omega tau` over
/// `top`.
fn map_cells(map: &StateMap, top: f64) -> Vec<PlotCell> {
    let (de, dp) = (360.0 / map.eta_bins as f64, 180.0 / map.phi_bins as f64);
    let mut cells = Vec::with_capacity(map.cells.len());
    for row in 0..map.phi_bins {
        for column in 0..map.eta_bins {
            let (e, p) = (map.eta(column).to_degrees(), map.phi(row).to_degrees());
            let rgb = match map.cells[row * map.eta_bins + column] {
                Cell::Forbidden => FORBIDDEN,
                Cell::Pinned => PINNED,
                Cell::Duration(w) => sim::io::palette::ramp(w / top),
            };
            cells.push((e - de / 2.0, e + de / 2.0, p - dp / 2.0, p + dp / 2.0, rgb));
        }
    }
    cells
}

/// The state-space plot: the map as the background, optionally with simulated states on top
/// as small squares coloured on the same scale.
pub fn states_plot(
    title: &str,
    map: &StateMap,
    top: f64,
    states: &[[f64; 3]],
    show_map: bool,
) -> String {
    let mut cells = if show_map {
        map_cells(map, top)
    } else {
        // The forbidden region only, so the two panels share their axes and their grey.
        map_cells(map, top)
            .into_iter()
            .map(|(a, b, c, d, rgb)| {
                (
                    a,
                    b,
                    c,
                    d,
                    if rgb == FORBIDDEN { FORBIDDEN } else { PINNED },
                )
            })
            .collect()
    };
    for s in states {
        let (e, p) = (s[0].to_degrees(), s[1].to_degrees());
        cells.push((
            e - 2.5,
            e + 2.5,
            p - 1.5,
            p + 1.5,
            sim::io::palette::ramp(s[2] / top),
        ));
    }
    Plot {
        title: title.into(),
        x_label: "wave phase eta (degrees)".into(),
        y_label: format!(
            "impact location phi (degrees, reflected); colour omega tau 0 to {top:.2} rad"
        ),
        layers: vec![Layer::Cells { cells }],
    }
    .svg()
}

/// Root mean square of `values`.
pub fn rms(values: &[f64]) -> Option<f64> {
    (!values.is_empty())
        .then(|| (values.iter().map(|v| v * v).sum::<f64>() / values.len() as f64).sqrt())
}

/// Median of `values`.
pub fn median(values: &[f64]) -> Option<f64> {
    let mut v: Vec<f64> = values.to_vec();
    v.sort_by(f64::total_cmp);
    (!v.is_empty()).then(|| sim::stats::quantile(&v, 0.5))
}

/// An identity line across `values`.
pub fn identity(values: impl Iterator<Item = f64>) -> Layer {
    let (lo, hi) = values.fold((f64::MAX, f64::MIN), |(a, b), v| (a.min(v), b.max(v)));
    Layer::Line {
        points: vec![(lo, lo), (hi, hi)],
        colour: "#555555",
        dashed: true,
        label: "identity".into(),
    }
}

/// Points against the identity line across them: `(x, y)` labels, and the legend from the
/// number of points.
pub fn against_identity(
    title: String,
    (x_label, y_label): (&str, &str),
    points: &[(f64, f64)],
    colour: &'static str,
    label: impl FnOnce(usize) -> String,
) -> String {
    Plot {
        title,
        x_label: x_label.into(),
        y_label: y_label.into(),
        layers: vec![
            identity(points.iter().flat_map(|p| [p.0, p.1])),
            Layer::Points {
                points: points.iter().map(|&(a, b)| (a, b, None)).collect(),
                colour,
                label: label(points.len()),
            },
        ],
    }
    .svg()
}
