//! `scatter design`'s figures: the search's scores per generation, and the map of the fresh
//! trials' head paths through the layout.

use crate::figures::plot::{Layer, Plot};
use crate::search::Generation;
use sim::experiment::TrialRecord;
use sim::experiment::design::Space;
use sim::io::palette::okabe_ito::SERIES_HEX;
use sim::{Ensemble, MapGrid, Setup};

/// Each generation's best and median score, and its mean's on the selection trials, in `unit`
/// (the objective's), as SVG.
pub fn curve(history: &[Generation], unit: &str) -> String {
    let line = |pick: fn(&Generation) -> f64| -> Vec<(f64, f64)> {
        history
            .iter()
            .map(|g| (g.generation as f64, pick(g)))
            .collect()
    };
    Plot {
        title: "The search: each generation's scores (lower is better)".into(),
        x_label: "generation".into(),
        y_label: format!("score ({unit})"),
        layers: vec![
            Layer::Line {
                points: line(|g| g.best),
                colour: SERIES_HEX[0],
                dashed: false,
                label: "best candidate".into(),
            },
            Layer::Line {
                points: line(|g| g.median),
                colour: SERIES_HEX[1],
                dashed: true,
                label: "median candidate".into(),
            },
            Layer::Line {
                points: history
                    .iter()
                    .filter_map(|g| Some((g.generation as f64, g.selection?)))
                    .collect(),
                colour: SERIES_HEX[2],
                dashed: false,
                label: "mean, on the selection trials".into(),
            },
        ],
    }
    .svg()
}

/// The map of `records` (one gait's fresh trials) through `setup`'s posts, over the region
/// with half a metre either side, from 10 cm before the start box (or 60 cm before the region,
/// if that is further) to 1.4 m after the region.
pub fn map_rgb(records: &[TrialRecord], setup: &Setup, space: &Space) -> (usize, usize, Vec<u8>) {
    let region = space.region;
    let pixel = 0.005;
    let front = (setup.placement_box.min.y - 0.1).min(region.min.y - 0.6);
    let min = sim::glam::DVec2::new(region.min.x - 0.5, front);
    let size = sim::glam::DVec2::new(region.size().x + 1.0, region.max.y + 1.4 - front);
    let grid = MapGrid {
        min,
        pixel,
        nx: (size.x / pixel).ceil() as usize,
        nz: (size.y / pixel).ceil() as usize,
    };
    let mut ensemble = Ensemble::new(grid);
    for record in records {
        ensemble.add(record);
    }
    sim::io::export::map_rgb(&ensemble, setup)
}
