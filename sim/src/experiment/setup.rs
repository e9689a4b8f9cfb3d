//! A trial's set-up (`docs/measurements.md`): what a configuration's free run says (the
//! calibrated start heading, the placement box in front of the posts, the free head speed),
//! computed once and shared by every trial of the configuration, and where each trial's head
//! starts. [`super::trial`] runs the trials.

use super::free_cache::{FreeCache, MOST_POSTS, Shared};
use super::free_run;
use super::recording::row_extent;
use crate::physics::{PhysicsConfig, SimError, Simulation, StartPose};
use crate::stats::random::{splitmix, unit};
use crate::world::PostLayout;
use crate::world::vector::distance;
use glam::DVec2;
use serde::{Deserialize, Serialize};
use std::sync::Arc;

/// How heads are placed in the box.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Placement {
    /// Uniformly at random, from the seed and the trial's index.
    #[default]
    Random,
    /// On an even grid over the box, in index order.
    Grid,
}

/// The rectangle in front of the posts where heads start, `(x, z)` in m.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct PlacementBox {
    /// Corner with the smallest `x` and `z`.
    pub min: DVec2,
    /// Size `(L_x, L_z)`.
    pub size: DVec2,
}

/// A configuration's free-run figures and placement box, shared by all its trials.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Setup {
    /// The physics every trial runs.
    pub physics: PhysicsConfig,
    /// Start heading that sends a free run along `+z`, rad.
    pub heading: f64,
    /// The calibrated free run's actual travel direction, rad (the calibration's residual).
    pub free_heading: f64,
    /// Advance per undulation cycle of the free run, m (`L_z`).
    pub advance: f64,
    /// Peak-to-peak lateral amplitude of the free head path, m.
    pub lateral_amplitude: f64,
    /// Lateral offset of the free head's mean path from its start, m.
    pub mean_offset: f64,
    /// The free head's largest speed over 0.1 s, m/s (for the unphysical-trial test).
    pub max_head_speed: f64,
    /// Where heads start.
    pub placement_box: PlacementBox,
    /// `z` of the row's leading edge (smallest post `z - r`), m.
    pub row_front: f64,
    /// `z` of the row's trailing edge (largest post `z + r`), m.
    pub row_back: f64,
    /// Longest a trial may run, s.
    pub time_cap: f64,
    /// The free run its trials read where they are out of reach of the posts.
    #[serde(skip)]
    free: Shared,
}

impl Setup {
    /// Runs the free run that calibrates the start heading and sizes the placement box.
    pub fn new(physics: PhysicsConfig, time_cap: f64) -> Result<Self, SimError> {
        let period = physics.gait.period();
        let heading = free_run::calibrate_heading(&physics)?;
        let start = StartPose {
            head: DVec2::ZERO,
            heading,
        };
        let run = free_run::simulate(&physics, start, 4.0 * period)?;
        let figures = free_run::measure(&run.tracks, free_run::mid_marker(physics.robot.joints))
            .map_err(|e| SimError::Invalid(format!("the free run cannot be measured: {e}")))?;
        let free_heading =
            free_run::heading_between(&run.tracks, period, period, 4.0 * period).unwrap_or(0.0);
        let head = &run.tracks.markers[0];
        let times = &run.tracks.times;
        let settled: Vec<(f64, DVec2)> = times
            .iter()
            .zip(head)
            .filter(|(t, _)| **t >= period && **t <= 3.0 * period)
            .map(|(t, p)| (*t, *p))
            .collect();
        let mean_offset =
            settled.iter().map(|(_, p)| p.x).sum::<f64>() / settled.len().max(1) as f64;
        // Over 0.1 s, as the unphysical-trial test measures it.
        let lag = ((0.1 / physics.integrator.dt).ceil() as usize).max(1);
        let max_head_speed = (lag..times.len())
            .filter(|&i| times[i - lag] >= period)
            .map(|i| distance(head[i], head[i - lag]) / (times[i] - times[i - lag]))
            .fold(0.0, f64::max);

        let posts = physics.posts.posts();
        let (row_front, row_back) = row_extent(&posts);
        let row_centre = if posts.is_empty() {
            0.0
        } else {
            posts.iter().map(|p| p.centre.x).sum::<f64>() / posts.len() as f64
        };
        let width = match physics.posts {
            PostLayout::Row { gap, radius, .. } => gap + 2.0 * radius,
            _ => figures.lateral_amplitude,
        };
        // Nothing may touch a post at t = 0: the box's front edge keeps the robot's front-most
        // point (in the start shape) a centimetre short of the row.
        let shape = Simulation::new(physics.clone(), start)?;
        let reach = physics.robot.joint_radius.max(physics.robot.nose_radius);
        let front = (0..shape.shapes().len())
            .map(|k| {
                let s = &shape.shapes()[k];
                shape
                    .segment_point(k, s.span / 2.0)
                    .y
                    .max(shape.segment_point(k, -s.span / 2.0).y)
            })
            .fold(f64::NEG_INFINITY, f64::max)
            + reach
            - shape.head().y;
        let front_z = row_front - front - 0.01;
        let placement_box = PlacementBox {
            min: DVec2::new(
                row_centre - mean_offset - width / 2.0,
                front_z - figures.advance_per_cycle,
            ),
            size: DVec2::new(width, figures.advance_per_cycle),
        };
        Ok(Self {
            physics,
            heading,
            free_heading,
            advance: figures.advance_per_cycle,
            lateral_amplitude: figures.lateral_amplitude,
            mean_offset,
            max_head_speed,
            placement_box,
            row_front,
            row_back,
            time_cap,
            free: Shared::default(),
        })
    }

    /// This set-up with `posts` for its posts and its heads started in `placement_box`. The
    /// calibration runs without posts, so it stands; only the row's extent changes, and the
    /// free run kept so far is shared (when the new posts are few enough for trials to read it).
    /// The caller keeps the box clear of the posts.
    pub fn with_posts(&self, posts: PostLayout, placement_box: PlacementBox) -> Self {
        let mut physics = self.physics.clone();
        physics.posts = posts;
        let laid = physics.posts.posts();
        let (row_front, row_back) = row_extent(&laid);
        let free = if laid.len() <= MOST_POSTS {
            self.free.same_run()
        } else {
            Shared::default()
        };
        Self {
            physics,
            placement_box,
            row_front,
            row_back,
            free,
            ..self.clone()
        }
    }

    /// The free run its trials share, made the first time one asks.
    pub(super) fn free_run(&self) -> Option<Arc<FreeCache>> {
        self.free
            .get(|| FreeCache::build(&self.physics, self.heading, self.time_cap))
    }

    /// The head start of trial `index` of `count`, by `placement` from `seed`.
    pub fn place(&self, placement: Placement, seed: u64, index: u64, count: u64) -> DVec2 {
        let b = self.placement_box;
        let (u, v) = match placement {
            Placement::Random => {
                let h = splitmix(seed ^ splitmix(index));
                (unit(h), unit(splitmix(h)))
            }
            Placement::Grid => {
                // Columns and rows in proportion to the box's sides.
                let count = count.max(1) as f64;
                let aspect = b.size.x / b.size.y.max(1e-9);
                let nx = (count * aspect).sqrt().ceil().max(1.0);
                let nz = (count / nx).ceil().max(1.0);
                let i = index as f64;
                (((i % nx) + 0.5) / nx, ((i / nx).floor() + 0.5) / nz)
            }
        };
        b.min + b.size * DVec2::new(u, v)
    }
}
