//! A tracked run of the real robot beside its start-matched simulation, as `scatter track`
//! studies it.

use crate::arrays::f64_bytes;
use crate::config::{parse, value_error};
use pyo3::prelude::*;
use pyo3::types::PyDict;
use sim::experiment::free_run::Tracks;
use sim::experiment::matched::Study;
use sim::experiment::tracked::TrackedRun;
use sim::glam::DVec2;
use sim::io::markers;
use sim::world::Post;
use sim::{Body, Config};

/// The posts from `(x, z, r)` triples in m.
fn posts_of(posts: &[(f64, f64, f64)]) -> PyResult<Vec<Post>> {
    posts
        .iter()
        .map(|&(x, z, r)| {
            if x.is_finite() && z.is_finite() && r > 0.0 && r < 1.0 {
                Ok(Post {
                    centre: DVec2::new(x, z),
                    radius: r,
                })
            } else {
                Err(value_error(format!(
                    "each post is (x, z, r) in m with 0 < r < 1, got ({x}, {z}, {r})"
                )))
            }
        })
        .collect()
}

/// The head's path of `tracks`, `(x, z)` pairs in m.
fn head_path(tracks: &Tracks) -> Vec<f64> {
    tracks.markers.first().map_or_else(Vec::new, |head| {
        head.iter().flat_map(|p| [p.x, p.y]).collect()
    })
}

/// A tracked run of the real robot (`markers`, the text of a marker file: `t_s`, then
/// `m0_x_m,m0_z_m` to `mN_x_m,mN_z_m`, head first) past `posts` (`(x, z, r)` in m), with the
/// first post's force record `force` (the text of a `t_s,fx_N,fz_N` file) if there is one,
/// beside its start-matched simulation, as `scatter track` studies it.
///
/// The simulation's physics is `config`'s (JSON text; the defaults if None) with `body`'s
/// robot (`robot`, `paper`, or `config` for the configuration's own); `initial_heading` is
/// the direction of travel before the collision in degrees from +z toward +x, if known;
/// `sensitivity` runs 19 offset starts. Returns a dict: `document` (the JSON of `track.json`),
/// `robot_head` and `simulated_head` (float64 bytes of `(x, z)` pairs, m) and `robot_times`
/// and `simulated_times` (s). Raises ValueError with the reader's message for a bad file.
#[pyfunction]
#[pyo3(signature = (markers, posts, force=None, config=None, body="robot", initial_heading=None, sensitivity=true))]
#[allow(clippy::too_many_arguments)]
pub fn track<'py>(
    py: Python<'py>,
    markers: &str,
    posts: Vec<(f64, f64, f64)>,
    force: Option<&str>,
    config: Option<&str>,
    body: &str,
    initial_heading: Option<f64>,
    sensitivity: bool,
) -> PyResult<Bound<'py, PyDict>> {
    let mut config = match config {
        Some(text) => parse(text)?,
        None => Config::default(),
    };
    if body != "config" {
        let body = Body::from_name(body)
            .ok_or_else(|| value_error(format!("body {body:?}: robot, paper or config")))?;
        config.physics = config.physics.with_body(body);
    }
    config.validate().map_err(value_error)?;
    let tracks = markers::parse(markers).map_err(value_error)?;
    let force = force
        .map(markers::parse_force)
        .transpose()
        .map_err(value_error)?;
    let tracked = TrackedRun {
        tracks,
        posts: posts_of(&posts)?,
        force,
        heading: initial_heading.map(f64::to_radians),
    };
    let physics = &config.physics;
    let study = py
        .detach(|| Study::run(physics, &tracked, sensitivity))
        .map_err(value_error)?;
    let document = sim::io::export::track_json(&study, &tracked);
    let out = PyDict::new(py);
    out.set_item("document", document.to_string())?;
    out.set_item("robot_head", f64_bytes(py, head_path(&tracked.tracks)))?;
    out.set_item("robot_times", f64_bytes(py, tracked.tracks.times.clone()))?;
    let simulated = &study.matched.run.tracks;
    out.set_item("simulated_head", f64_bytes(py, head_path(simulated)))?;
    out.set_item("simulated_times", f64_bytes(py, simulated.times.clone()))?;
    Ok(out)
}
