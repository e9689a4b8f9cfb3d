//! What a collision left behind, and its measurement (`docs/measurements.md`): a
//! [`Recording`] is the sampled head path, which segments touched a post when, and when the
//! nose entered and the tail left the row. A simulated trial records one step by step
//! (`trial.rs`); a tracked run of the real robot is turned into one from its markers
//! (`tracked.rs`). Both are measured by the one [`Recording::measure`], so the robot and the
//! simulation are read the same way.

use super::free_run;
use super::measure::{self, Window};
use crate::physics::Tracking;
use crate::world::vector::distance;
use crate::world::{Post, polygon};
use glam::DVec2;
use serde::{Deserialize, Serialize};

/// Why a trial has no measurements.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub enum Failure {
    /// The physics went non-finite.
    BlewUp(String),
    /// The robot left the arena.
    Escaped,
    /// The time cap came before the tail had passed the row and three undulations.
    TimedOut,
    /// Too few turning points after the row to fit the final heading.
    NoHeading,
    /// The trial's code stopped on an internal error (a panic), with its message.
    Panicked(String),
}

impl Failure {
    /// What happened, in a few words ("timed out").
    pub fn in_words(&self) -> &'static str {
        match self {
            Self::BlewUp(_) => "blew up",
            Self::Escaped => "left the arena",
            Self::TimedOut => "timed out",
            Self::NoHeading => "had no final heading",
            Self::Panicked(_) => "stopped on an internal error",
        }
    }
}

/// Which parts of the robot touched a post: the trial's interaction class.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Interaction {
    /// No segment touched a post.
    None,
    /// The head touched a post.
    Head,
    /// Some segment touched, never the head.
    BodyOnly,
}

/// What one trial measured.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Measures {
    /// Scattering angle `theta`, rad: final heading minus the free heading; positive toward `+x`.
    pub theta: f64,
    /// Which parts touched.
    pub interaction: Interaction,
    /// Side of the post that was touched: `+1` its `+x` (right) side, `-1` its left, 0 none.
    pub side: i8,
    /// Whether the robot turned toward the side of the post it touched.
    pub attractive: bool,
    /// The head's contact windows, in time order.
    pub head_windows: Vec<Window>,
    /// `tau_max`: the longest head contact, s (0 without one).
    pub tau_max: f64,
    /// The second-longest head contact, s (0 without one).
    pub tau_second: f64,
    /// `tau_body`: the sum of every segment's contact windows, s.
    pub tau_body: f64,
    /// From the nose tip crossing the row's leading edge to the tail tip crossing its trailing
    /// edge, s.
    pub t_transit: f64,
    /// Impact location `phi` at the start of the longest head contact, rad.
    pub phi: Option<f64>,
    /// Wave phase `eta` at the start of the longest head contact, rad.
    pub eta: Option<f64>,
    /// Index of the post of the longest head contact.
    pub post: Option<usize>,
    /// How the head left at the end of its longest contact: the direction of its velocity
    /// (`alpha`) and of the post's tangent at the contact point (`gamma`; on an obstacle's
    /// outline, the tangent where it is nearest the head), rad from `+z` toward `+x`
    /// ([`measure::leave_angles`]).
    #[serde(default)]
    pub alpha: Option<f64>,
    /// See [`Self::alpha`].
    #[serde(default)]
    pub gamma: Option<f64>,
    /// After the head passed the row, its speed (over 0.1 s) reached twice the free maximum
    /// with no force (at most 0.01 N) on the head: the tail snagged and the body whipped
    /// round. Left out of statistics.
    pub unphysical: bool,
    /// Joint tracking over the trial; `None` where the engine follows the gait exactly.
    pub tracking: Option<Tracking>,
}

/// The row's leading and trailing edges, `z` in m: the smallest post `z - r` and the largest
/// `z + r`; `(0, 0)` without posts.
pub fn row_extent(posts: &[Post]) -> (f64, f64) {
    if posts.is_empty() {
        return (0.0, 0.0);
    }
    let front = posts
        .iter()
        .map(|p| p.centre.y - p.radius)
        .fold(f64::INFINITY, f64::min);
    let back = posts
        .iter()
        .map(|p| p.centre.y + p.radius)
        .fold(f64::NEG_INFINITY, f64::max);
    (front, back)
}

/// A collision's samples: everything [`Recording::measure`] reads.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Recording {
    /// Sample times, s, evenly spaced by [`Frame::dt`].
    pub times: Vec<f64>,
    /// The head point `(x, z)` at each sample, m.
    pub head_path: Vec<DVec2>,
    /// Whether the head touched a post at each sample.
    pub head_touch: Vec<bool>,
    /// `segment_touch[k][i]`: whether segment `k` (0 the head) touched a post at sample `i`.
    pub segment_touch: Vec<Vec<bool>>,
    /// Per sample: the head's contact point on a post, the post's index and where the post's
    /// centre was then (a post that yields moves), if the head touched one.
    pub head_contact: Vec<Option<(DVec2, usize, DVec2)>>,
    /// The force on the head at each sample, N (0 where unknown).
    pub head_force: Vec<f64>,
    /// Sum of contact force times the side of the post touched (`+` its `+x` side), for the
    /// side of a body-only touch.
    pub side_weight: f64,
    /// When the nose tip crossed the row's leading edge, s.
    pub nose_in: Option<f64>,
    /// When the tail tip crossed the row's trailing edge, s.
    pub tail_out: Option<f64>,
}

/// The outward normal of the post the head touches at `point` (both about the post's
/// centre, the head's nose disc centred at `head`): a disc's radial one at the contact point,
/// or, where the post has an outline, the normal of the face the contact point lies on, and
/// at a corner the direction from the corner to the head (as the head rounds it).
fn surface_normal(point: DVec2, head: DVec2, outline: Option<&Option<Vec<DVec2>>>) -> DVec2 {
    let Some(Some(outline)) = outline else {
        return point.normalize_or_zero();
    };
    // The outline's feature nearest the contact point: a face, or a corner at either end.
    let Some(near) = polygon::nearest_edge(outline, point) else {
        return point.normalize_or_zero();
    };
    let (a, b) = (outline[near.edge], outline[(near.edge + 1) % outline.len()]);
    let t = near.along;
    // Within a part in 1e6 of an end, the contact is at that corner.
    let corner = if t <= 1e-6 {
        Some(a)
    } else if t >= 1.0 - 1e-6 {
        Some(b)
    } else {
        None
    };
    corner
        .map(|c| (head - c).normalize_or_zero())
        .filter(|v| *v != DVec2::ZERO)
        .unwrap_or_else(|| DVec2::new(b.y - a.y, a.x - b.x).normalize_or_zero())
}

/// What a recording is measured against: the free gait and the row.
#[derive(Clone, Copy, Debug)]
pub struct Frame<'a> {
    /// The free run's direction of travel, rad: `theta` is the final heading minus this.
    pub free_heading: f64,
    /// The sampling interval, s.
    pub dt: f64,
    /// The undulation period, s.
    pub period: f64,
    /// The undulation's angular frequency, rad/s.
    pub omega: f64,
    /// Each post's outline about its centre where it is not a disc
    /// ([`crate::world::PostLayout::local_outlines`]; empty when all are): the head leaves
    /// along its face, not along a circle about its centre.
    pub outlines: &'a [Option<Vec<DVec2>>],
    /// The free head path's mean lateral position `x`, m, for the wave phase `eta`.
    pub mean_x: f64,
    /// `z` of the row's trailing edge, m.
    pub row_back: f64,
    /// The free head's largest speed over 0.1 s, m/s (infinite: no whip test).
    pub max_head_speed: f64,
}

impl Recording {
    /// Measures the collision: the scattering angle from the head's turning points after the
    /// tail has left the row, the head's contact windows and `tau_max`, `tau_body`,
    /// `t_transit`, the collision state at the longest head contact, and the whip test.
    /// `tracking` is passed through to the result.
    pub fn measure(&self, frame: &Frame, tracking: Option<Tracking>) -> Result<Measures, Failure> {
        let (Some(t_in), Some(t_out)) = (self.nose_in, self.tail_out) else {
            return Err(Failure::TimedOut);
        };
        let theta = measure::wrap(self.final_heading(frame, t_out)? - frame.free_heading);
        let dt = frame.dt;
        let (times, segment_touch) = (&self.times, &self.segment_touch);
        let head_windows = measure::windows(times, &self.head_touch, dt);
        let tau_body: f64 = segment_touch
            .iter()
            .flat_map(|touch| measure::windows(times, touch, dt))
            .map(|w| w.duration())
            .sum::<f64>()
            + 0.0; // An empty sum is -0.0.
        let any_touch = segment_touch.iter().any(|t| t.iter().any(|&on| on));
        let interaction = if !head_windows.is_empty() {
            Interaction::Head
        } else if any_touch {
            Interaction::BodyOnly
        } else {
            Interaction::None
        };
        let mut durations: Vec<f64> = head_windows.iter().map(Window::duration).collect();
        durations.sort_by(|a, b| b.total_cmp(a));
        let tau_max = durations.first().copied().unwrap_or(0.0);
        let tau_second = durations.get(1).copied().unwrap_or(0.0);

        let state = self.collision_state(frame, &head_windows, any_touch);
        let attractive = state.side != 0 && theta * f64::from(state.side) < 0.0;
        Ok(Measures {
            theta,
            interaction,
            side: state.side,
            attractive,
            head_windows,
            tau_max,
            tau_second,
            tau_body,
            t_transit: t_out - t_in,
            phi: state.phi,
            eta: state.eta,
            post: state.post,
            alpha: state.alpha,
            gamma: state.gamma,
            unphysical: self.whipped(frame),
            tracking,
        })
    }

    /// The final heading (rad), from the head's turning points after the tail has passed at
    /// `t_out`.
    fn final_heading(&self, frame: &Frame, t_out: f64) -> Result<f64, Failure> {
        let (times, head_path, period) = (&self.times, &self.head_path, frame.period);
        let after: Vec<measure::Sample> = times
            .iter()
            .zip(head_path)
            .filter(|(t, _)| **t >= t_out)
            .map(|(t, p)| (*t, *p))
            .collect();
        let tracks = free_run::Tracks {
            times: after.iter().map(|(t, _)| *t).collect(),
            markers: vec![after.iter().map(|(_, p)| *p).collect()],
        };
        let rough = free_run::heading_between(&tracks, period, t_out, t_out + 3.0 * period)
            .map(|h| DVec2::new(libm::sin(h), libm::cos(h)))
            .ok_or(Failure::NoHeading)?;
        let heading = measure::heading_from_extrema(&after, rough).ok_or(Failure::NoHeading)?;

        Ok(heading)
    }

    /// The collision state at the start of the longest head contact, and how the head left
    /// at its end; with no head contact, the side the body touched on.
    fn collision_state(&self, frame: &Frame, head_windows: &[Window], any_touch: bool) -> State {
        let (times, head_path, head_contact) = (&self.times, &self.head_path, &self.head_contact);
        let dt = frame.dt;
        let longest = head_windows
            .iter()
            .max_by(|a, b| a.duration().total_cmp(&b.duration()));
        let (mut phi, mut eta, mut post, mut side) = (None, None, None, 0i8);
        let (mut alpha, mut gamma) = (None, None);
        if let Some(w) = longest {
            // The last touching sample, and the head's velocity across it.
            let j = times
                .partition_point(|&t| t < w.end - 1e-9)
                .min(times.len() - 1);
            if let Some(&Some((point, p, centre))) = head_contact.get(j) {
                let (a, b) = (j.saturating_sub(1), (j + 1).min(times.len() - 1));
                let velocity = (head_path[b] - head_path[a]) / (times[b] - times[a]).max(dt);
                let normal =
                    surface_normal(point - centre, head_path[j] - centre, frame.outlines.get(p));
                let (va, vg) = measure::leave_angles(velocity, normal);
                (alpha, gamma) = (Some(va), Some(vg));
            }
            let i = times.partition_point(|&t| t < w.start + dt - 1e-9);
            if let Some(&Some((point, p, centre))) = head_contact.get(i) {
                phi = Some(measure::impact_location(point, centre));
                post = Some(p);
                side = if point.x >= centre.x { 1 } else { -1 };
                // Lateral offset from the free mean path, and lateral velocity, just before.
                let before = i.saturating_sub(1);
                let x = head_path[before].x - frame.mean_x;
                let xdot = if before >= 1 {
                    (head_path[before].x - head_path[before - 1].x) / dt
                } else {
                    0.0
                };
                eta = Some(measure::wave_phase(x, xdot, frame.omega));
            }
        } else if any_touch {
            side = if self.side_weight >= 0.0 { 1 } else { -1 };
        }
        State {
            phi,
            eta,
            post,
            side,
            alpha,
            gamma,
        }
    }

    /// Whether the head ever moved at twice its top speed past the row with no force on it:
    /// a whip, which no robot does.
    fn whipped(&self, frame: &Frame) -> bool {
        let (times, head_path, head_force, dt) =
            (&self.times, &self.head_path, &self.head_force, frame.dt);
        // Speeds over 0.1 s, so that a single step's jitter is not read as a whip.
        let lag = ((0.1 / dt).ceil() as usize).max(1);
        (lag..times.len()).any(|i| {
            head_path[i].y > frame.row_back
                && distance(head_path[i], head_path[i - lag]) / (lag as f64 * dt)
                    >= 2.0 * frame.max_head_speed
                && head_force[i - lag..=i].iter().all(|&f| f <= 0.01)
        })
    }
}

/// Where and how the longest head contact began and ended.
struct State {
    phi: Option<f64>,
    eta: Option<f64>,
    post: Option<usize>,
    side: i8,
    alpha: Option<f64>,
    gamma: Option<f64>,
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_normal_is_a_discs_radius_a_faces_or_from_a_corner_to_the_head() {
        let radial = surface_normal(DVec2::new(0.03, 0.04), DVec2::ZERO, None);
        assert!(radial.distance(DVec2::new(0.6, 0.8)) < 1e-12);
        // A 4 cm square, counter-clockwise; the head's centre 1.6 cm out.
        let square = Some(vec![
            DVec2::new(-0.02, -0.02),
            DVec2::new(0.02, -0.02),
            DVec2::new(0.02, 0.02),
            DVec2::new(-0.02, 0.02),
        ]);
        for (point, head, normal) in [
            (DVec2::new(0.02, 0.015), DVec2::new(0.036, 0.015), DVec2::X),
            (
                DVec2::new(0.005, -0.02),
                DVec2::new(0.005, -0.036),
                -DVec2::Y,
            ),
            // On a face, its normal, wherever the nose is.
            (DVec2::new(0.02, 0.0), DVec2::new(0.025, -0.03), DVec2::X),
            // Round the corner, along the diagonal.
            (
                DVec2::new(0.02, 0.02),
                DVec2::new(0.02, 0.02) + DVec2::ONE * (0.016 / 2f64.sqrt()),
                DVec2::ONE / 2f64.sqrt(),
            ),
        ] {
            let got = surface_normal(point, head, Some(&square));
            assert!(got.distance(normal) < 1e-12, "{point}: {got}");
        }
    }
}
