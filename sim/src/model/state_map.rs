//! The particle model's map of collision states ([`crate::model::particle::Drive::state_map`]):
//! the predicted `omega tau` over every state `(eta, phi)` in which a head can meet a post,
//! and the states it cannot reach.

use crate::experiment::measure;
use std::f64::consts::{FRAC_PI_2, PI, TAU};

/// What one state of the collision-state map holds.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Cell {
    /// Reaching this state would need the head to pass through the post, or to arrive moving
    /// away from it.
    Forbidden,
    /// Allowed: the predicted `omega tau`, rad.
    Duration(f64),
    /// Allowed, but the drive ended with the head still pinned.
    Pinned,
}

/// The model's `omega tau` over the collision states `(eta, phi)` of one post, on the right
/// side of the post (left-side states reflect onto it, [`measure::reflect_state`]).
#[derive(Clone, Debug, PartialEq)]
pub struct StateMap {
    /// Columns, over `eta` in `[-pi, pi)`.
    pub eta_bins: usize,
    /// Rows, over `phi` in `[-pi/2, pi/2]`.
    pub phi_bins: usize,
    /// `cells[row * eta_bins + column]`.
    pub cells: Vec<Cell>,
}

impl StateMap {
    /// The largest predicted `omega tau` over the allowed states, rad (at least 1e-9, so that
    /// it can scale a colour ramp).
    pub fn top(&self) -> f64 {
        self.cells
            .iter()
            .filter_map(|c| match c {
                Cell::Duration(w) => Some(*w),
                _ => None,
            })
            .fold(0.0, f64::max)
            .max(1e-9)
    }

    /// The `eta` at the centre of `column`, rad.
    pub fn eta(&self, column: usize) -> f64 {
        -PI + (column as f64 + 0.5) * TAU / self.eta_bins as f64
    }

    /// The `phi` at the centre of `row`, rad.
    pub fn phi(&self, row: usize) -> f64 {
        -FRAC_PI_2 + (row as f64 + 0.5) * PI / self.phi_bins as f64
    }

    /// The cell holding state `(eta, phi)` after reflection onto the right side.
    pub fn cell_of(&self, eta: f64, phi: f64) -> (usize, usize) {
        let (eta, phi) = measure::reflect_state(eta, phi);
        let column = ((eta + PI) / TAU * self.eta_bins as f64).floor() as usize;
        let row = ((phi + FRAC_PI_2) / PI * self.phi_bins as f64).floor() as usize;
        (column.min(self.eta_bins - 1), row.min(self.phi_bins - 1))
    }

    /// The fraction of states that are allowed.
    pub fn allowed_fraction(&self) -> f64 {
        let allowed = self
            .cells
            .iter()
            .filter(|c| !matches!(c, Cell::Forbidden))
            .count();
        allowed as f64 / self.cells.len().max(1) as f64
    }

    /// For each row, the longest predicted `omega tau` over `eta` (`None` for a row with no
    /// finished contact).
    pub fn max_per_phi(&self) -> Vec<Option<f64>> {
        self.cells
            .chunks(self.eta_bins)
            .map(|row| {
                row.iter()
                    .filter_map(|c| match c {
                        Cell::Duration(w) => Some(*w),
                        _ => None,
                    })
                    .reduce(f64::max)
            })
            .collect()
    }
}
