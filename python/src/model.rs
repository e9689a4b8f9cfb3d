//! The particle model's map of `omega tau` over a post's collision states, as `scatter model`
//! computes it.

use crate::arrays::f64_bytes;
use crate::config::{parse, sim_error, value_error};
use pyo3::prelude::*;
use pyo3::types::PyDict;
use sim::Setup;
use sim::model::particle::{self, Cell, Drive};

/// Columns or rows the map may have.
const BINS: std::ops::RangeInclusive<usize> = 4..=4000;

/// The particle model of the configuration `config` (JSON text) at its first post: the
/// predicted contact duration, as `omega tau` in rad, over the collision states, `eta_bins`
/// wave phases eta in [-180, 180) degrees by `phi_bins` impact locations phi in [-90, 90]
/// degrees, as `scatter model` computes it.
///
/// Returns a dict: `summary` (the JSON of `model.json`), `omega_tau` (float64 bytes,
/// `(phi_bins, eta_bins)`, rows along phi, NaN where the state is forbidden or the head stays
/// pinned), `pinned` (bool bytes, the same shape), `eta_deg` and `phi_deg` (the cells'
/// centres, float64 bytes). Raises ValueError for a bad configuration or bins outside 4 to
/// 4000.
#[pyfunction]
#[pyo3(signature = (config, eta_bins=400, phi_bins=250))]
pub fn model<'py>(
    py: Python<'py>,
    config: &str,
    eta_bins: usize,
    phi_bins: usize,
) -> PyResult<Bound<'py, PyDict>> {
    for (name, value) in [("eta_bins", eta_bins), ("phi_bins", phi_bins)] {
        if !BINS.contains(&value) {
            return Err(value_error(format!(
                "{name} must be {} to {}, got {value}",
                BINS.start(),
                BINS.end()
            )));
        }
    }
    let c = parse(config)?;
    let (setup, drive) = py
        .detach(|| {
            let setup = Setup::new(c.physics, c.time_cap)?;
            particle::state_map_radius(&setup.physics.posts)?;
            let drive = Drive::new(&setup)?;
            Ok((setup, drive))
        })
        .map_err(sim_error)?;
    let post_radius = setup.physics.posts.first_radius();
    let began = std::time::Instant::now();
    let map = py.detach(|| drive.state_map(post_radius, eta_bins, phi_bins));
    let seconds = began.elapsed().as_secs_f64();
    let summary = sim::io::export::model_json(&setup, &drive, post_radius, &map, seconds);
    let out = PyDict::new(py);
    out.set_item("summary", summary.to_string())?;
    let omega_tau = map.cells.iter().map(|c| match c {
        Cell::Duration(w) => *w,
        Cell::Forbidden | Cell::Pinned => f64::NAN,
    });
    out.set_item("omega_tau", f64_bytes(py, omega_tau))?;
    let pinned: Vec<u8> = map
        .cells
        .iter()
        .map(|c| u8::from(*c == Cell::Pinned))
        .collect();
    out.set_item("pinned", pyo3::types::PyBytes::new(py, &pinned))?;
    out.set_item("shape", (phi_bins, eta_bins))?;
    let eta = (0..eta_bins).map(|k| map.eta(k).to_degrees());
    out.set_item("eta_deg", f64_bytes(py, eta))?;
    let phi = (0..phi_bins).map(|r| map.phi(r).to_degrees());
    out.set_item("phi_deg", f64_bytes(py, phi))?;
    Ok(out)
}
