//! The files `scatter model` writes beside `model.json`: the state map as CSV, the map as a
//! figure, and the longest predicted contact at each impact location.

use crate::figures::particle::{POST_COLOURS, states_plot};
use crate::figures::plot::{Layer, Plot};
use crate::output::write;
use anyhow::Result;
use sim::model::particle::{Cell, StateMap};
use std::fmt::Write as _;
use std::path::Path;

/// Writes the map (`model_map.csv`) and its figures into `dir`; `coarse` is a coarser map
/// of the same states, drawn to keep the SVG small.
pub fn write_all(dir: &Path, map: &StateMap, coarse: &StateMap) -> Result<()> {
    write(dir, "model_map.csv", csv(map))?;
    write(
        dir,
        "model_map.svg",
        states_plot(
            "Particle model: omega tau over collision states (grey: forbidden)",
            coarse,
            coarse.top(),
            &[],
            true,
        ),
    )?;
    write(dir, "model_max_per_phi.svg", longest_per_phi(map).svg())
}

/// Every state's cell: forbidden, pinned, or allowed with its omega tau.
fn csv(map: &StateMap) -> String {
    let mut csv = String::from("eta_deg,phi_deg,state,omega_tau_rad\n");
    for row in 0..map.phi_bins {
        for column in 0..map.eta_bins {
            let (state, w) = match map.cells[row * map.eta_bins + column] {
                Cell::Forbidden => ("forbidden", String::new()),
                Cell::Pinned => ("pinned", String::new()),
                Cell::Duration(w) => ("allowed", format!("{w:.4}")),
            };
            let _ = writeln!(
                csv,
                "{:.3},{:.3},{state},{w}",
                map.eta(column).to_degrees(),
                map.phi(row).to_degrees()
            );
        }
    }
    csv
}

/// The longest predicted contact at each impact location.
fn longest_per_phi(map: &StateMap) -> Plot {
    let longest = map.max_per_phi();
    Plot {
        title: "Longest predicted contact at each impact location".into(),
        x_label: "impact location phi (degrees, reflected; -90 = leading point)".into(),
        y_label: "max over eta of omega tau (rad)".into(),
        layers: vec![Layer::Line {
            points: (0..map.phi_bins)
                .filter_map(|r| Some((map.phi(r).to_degrees(), longest[r]?)))
                .collect(),
            colour: POST_COLOURS[0],
            dashed: false,
            label: "particle model".into(),
        }],
    }
}
