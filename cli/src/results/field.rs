//! What `scatter field` holds once run: each density's results, and the whole output of one
//! servo setting (`field.json`).

use sim::experiment::{FieldStatistics, SinglePostScattering};
use sim::{Estimate, PostLayout, Servos};

/// A kind of field.
#[derive(Clone, Copy, clap::ValueEnum, serde::Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Kind {
    /// A square lattice, its rows across the heading.
    Square,
    /// A triangular (hexagonal) lattice.
    Triangular,
    /// A random field (random sequential adsorption).
    Random,
}

/// One density's results.
#[derive(serde::Serialize)]
pub struct Point {
    pub area_fraction: f64,
    pub density_per_m2: f64,
    pub posts: usize,
    pub layout: PostLayout,
    pub prediction: Estimate,
    pub statistics: FieldStatistics,
}

/// The whole output of one servo setting.
#[derive(serde::Serialize)]
pub struct Output {
    pub schema: &'static str,
    /// The compliant engine's servos, on a sweep over them.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub servos: Option<Servos>,
    pub kind: Kind,
    pub width_m: f64,
    pub depth_m: f64,
    pub trials_per_density: u64,
    pub seed: u64,
    pub single_post: SinglePostScattering,
    pub points: Vec<Point>,
}
