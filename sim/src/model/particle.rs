//! The self-propelled particle model of a head-post collision (`docs/particle-model.md`).
//!
//! The head is a disc as wide as the body, driven at the velocity of its own unobstructed
//! path. Touching a post (or an obstacle of another convex shape, [`Surface`]), it slides
//! frictionlessly along the surface with the drive's
//! tangential part, never backward (it waits instead), and leaves at the first moment the
//! drive points out of the post. From geometry and the gait alone, with no forces and no body,
//! the model says when the head arrives (`t0`), where (`phi`) and at which phase (`eta`), and
//! how long the drive keeps it pinned (`tau = t_f - t0`).
//!
//! A [`Drive`] is the free head path, recorded once per configuration. It predicts the contact
//! of any start ([`Drive::predict`]), the whole path of the particle ([`Drive::trace`]), and
//! the map of `omega tau` over every collision state `(eta, phi)` ([`Drive::state_map`]).
//!
//! Time is sampled at the recorded path's step: `t0` is exact (the entry point is solved on
//! each straight piece of the path), `t_f` is the start of the first step whose drive points
//! outward, so it is late by less than one step.

pub use super::state_map::{Cell, StateMap};
pub use super::surface::Surface;
use crate::experiment::ensemble::Summary;
use crate::experiment::free_run;
use crate::experiment::measure;
use crate::experiment::trial::{Interaction, Setup};
use crate::physics::{SimError, StartPose};
use crate::world::PostLayout;
use crate::world::posts::Post;
use glam::DVec2;
use serde::{Deserialize, Serialize};
use std::f64::consts::TAU;

/// Undulation periods of free head path a [`Drive`] records from the configuration.
pub const DRIVE_PERIODS: f64 = 6.0;

/// How far behind the post (m) a state's approach path is checked for overlap: the head
/// advances along `+z`, so once its path is this far back it cannot have touched the post.
const BEHIND: f64 = 0.1;

/// The drive: the unobstructed head path, relative to the head's start, sampled evenly.
#[derive(Clone, Debug, PartialEq)]
pub struct Drive {
    times: Vec<f64>,
    path: Vec<DVec2>,
    mean_offset: f64,
    omega: f64,
    period: f64,
    radius: f64,
}

/// One head-post contact of the particle.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct Contact {
    /// Index of the post in the list the particle was given.
    pub post: usize,
    /// When the disc first touches the post, s.
    pub t0: f64,
    /// Impact location `phi` at `t0`, rad ([`measure::impact_location`]).
    pub phi: f64,
    /// Wave phase `eta` at `t0`, rad ([`measure::wave_phase`]).
    pub eta: f64,
    /// When the drive first points out of the post, s; `None` if the drive ended first.
    pub t_f: Option<f64>,
    /// The drive's direction at `t_f`, rad from `+z` toward `+x`.
    pub alpha: Option<f64>,
    /// The post tangent's direction at the contact point at `t_f`, rad from `+z` toward `+x`.
    pub gamma: Option<f64>,
}

impl Contact {
    /// The predicted contact duration `tau = t_f - t0`, s.
    pub fn tau(&self) -> Option<f64> {
        self.t_f.map(|t| t - self.t0)
    }
}

/// The particle's path and its contacts.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Trace {
    /// Sample times, s.
    pub times: Vec<f64>,
    /// The disc's centre at each time, `(x, z)` in m.
    pub path: Vec<DVec2>,
    /// Contacts in time order.
    pub contacts: Vec<Contact>,
}

impl Drive {
    /// Records the drive of `setup`'s configuration: [`DRIVE_PERIODS`] periods of the free run
    /// from the calibrated start heading. The disc's radius is half the body width.
    pub fn new(setup: &Setup) -> Result<Self, SimError> {
        let physics = &setup.physics;
        let start = StartPose {
            head: DVec2::ZERO,
            heading: setup.heading,
        };
        let run = free_run::simulate(physics, start, DRIVE_PERIODS * physics.gait.period())?;
        let head = &run.tracks.markers[0];
        let origin = head[0];
        Ok(Self::from_path(
            run.tracks.times.clone(),
            head.iter().map(|p| *p - origin).collect(),
            setup.mean_offset,
            physics.gait.omega(),
            physics.robot.width / 2.0,
        ))
    }

    /// A drive from any evenly sampled head path that starts at the origin (for tests and
    /// idealised gaits). `mean_offset` is the lateral offset of the path's mean from its start,
    /// `omega` the gait's angular frequency, `radius` the disc's.
    pub fn from_path(
        times: Vec<f64>,
        path: Vec<DVec2>,
        mean_offset: f64,
        omega: f64,
        radius: f64,
    ) -> Self {
        Self {
            times,
            path,
            mean_offset,
            omega,
            period: TAU / omega,
            radius,
        }
    }

    /// The disc's radius, m.
    pub fn radius(&self) -> f64 {
        self.radius
    }

    /// The recorded duration, s.
    pub fn duration(&self) -> f64 {
        self.times.last().copied().unwrap_or(0.0)
    }

    /// The first contact of a head starting at `start` among `posts`, if it touches one
    /// before the drive ends.
    pub fn predict(&self, start: DVec2, posts: &[Surface]) -> Option<Contact> {
        let mut contacts = Vec::new();
        self.follow(
            start,
            0,
            posts,
            start.x + self.mean_offset,
            None,
            true,
            &mut contacts,
            None,
        );
        contacts.into_iter().next()
    }

    /// The particle's whole path from `start`, through every contact, to the end of the drive.
    pub fn trace(&self, start: DVec2, posts: &[Surface]) -> Trace {
        let mut trace = Trace::default();
        let mut path = Vec::with_capacity(self.path.len());
        self.follow(
            start,
            0,
            posts,
            start.x + self.mean_offset,
            None,
            false,
            &mut trace.contacts,
            Some(&mut path),
        );
        trace.times = self.times.clone();
        trace.path = path;
        trace
    }

    /// The map of predicted `omega tau` over `eta_bins x phi_bins` collision states of one post
    /// of radius `post_radius` (the paper used 85,000 states).
    ///
    /// A state puts the disc on the post at `phi` at the moment of a settled cycle when the
    /// drive's phase is `eta`. It is allowed when the drive points into the post there and the
    /// path the head came along (one period back) never overlapped the post; the model then
    /// runs the contact from that moment.
    pub fn state_map(&self, post_radius: f64, eta_bins: usize, phi_bins: usize) -> StateMap {
        let eta_bins = eta_bins.max(1);
        let phi_bins = phi_bins.max(1);
        let post = [Surface::Disc(Post {
            centre: DVec2::ZERO,
            radius: post_radius,
        })];
        let reach = self.radius + post_radius;
        let mut map = StateMap {
            eta_bins,
            phi_bins,
            cells: Vec::with_capacity(eta_bins * phi_bins),
        };
        // The sample of the settled third cycle at each column's phase.
        let step = self.times.get(1).copied().unwrap_or(1.0);
        let first = (2.0 * self.period / step).round() as usize;
        let last = ((3.0 * self.period / step).round() as usize).min(self.path.len() - 2);
        let back = (self.period / step).round() as usize;
        let phases: Vec<(usize, f64)> = (first..last)
            .map(|i| (i, self.phase_at(i, self.path[i].x - self.mean_offset)))
            .collect();
        let sample_of: Vec<usize> = (0..eta_bins)
            .map(|c| {
                let eta = map.eta(c);
                phases
                    .iter()
                    .min_by(|a, b| {
                        measure::wrap(a.1 - eta)
                            .abs()
                            .total_cmp(&measure::wrap(b.1 - eta).abs())
                    })
                    .map_or(first, |p| p.0)
            })
            .collect();
        let mut contacts = Vec::with_capacity(1);
        for row in 0..phi_bins {
            let phi = map.phi(row);
            let normal = DVec2::new(libm::cos(phi), libm::sin(phi));
            let at = normal * reach;
            for &i in &sample_of {
                let v = self.velocity(i);
                // Back along the path until it is well behind the post.
                let came_through = (i.saturating_sub(back)..i)
                    .rev()
                    .map(|j| at - (self.path[i] - self.path[j]))
                    .take_while(|q| q.y > -(reach + BEHIND))
                    .any(|q| q.length_squared() < reach * reach * (1.0 - 1e-9));
                if v.dot(normal) >= 0.0 || came_through {
                    map.cells.push(Cell::Forbidden);
                    continue;
                }
                let touching = Contact {
                    post: 0,
                    t0: self.times[i],
                    phi,
                    eta: self.phase_at(i, self.path[i].x - self.mean_offset),
                    t_f: None,
                    alpha: None,
                    gamma: None,
                };
                contacts.clear();
                // The start is whatever puts the disc at `at` at sample `i`.
                self.follow(
                    at - self.path[i],
                    i,
                    &post,
                    at.x - (self.path[i].x - self.mean_offset),
                    Some(touching),
                    true,
                    &mut contacts,
                    None,
                );
                let cell = match contacts.first().and_then(Contact::tau) {
                    Some(tau) => Cell::Duration(self.omega * tau),
                    None => Cell::Pinned,
                };
                map.cells.push(cell);
            }
        }
        map
    }

    /// The drive over the step from sample `i` to `i + 1`, m/s.
    fn velocity(&self, i: usize) -> DVec2 {
        (self.path[i + 1] - self.path[i]) / (self.times[i + 1] - self.times[i])
    }

    /// The wave phase at sample `i` for a lateral offset `lateral` from the mean path.
    fn phase_at(&self, i: usize, lateral: f64) -> f64 {
        measure::wave_phase(lateral, self.velocity(i).x, self.omega)
    }

    /// Moves the particle from sample `from`, where it is at `start + path[from]` unless
    /// `touching` (then it is on that post), to the end of the drive, or to the end of the
    /// first contact if `first_only`. Pushes each contact, and each position if asked.
    /// `lateral_origin` is the `x` of the free path's mean line.
    #[expect(
        clippy::too_many_arguments,
        reason = "one private engine for three callers"
    )]
    fn follow(
        &self,
        start: DVec2,
        from: usize,
        posts: &[Surface],
        lateral_origin: f64,
        mut touching: Option<Contact>,
        first_only: bool,
        contacts: &mut Vec<Contact>,
        mut positions: Option<&mut Vec<DVec2>>,
    ) {
        let mut p = start + self.path[from];
        if let Some(out) = positions.as_deref_mut() {
            out.push(p);
        }
        for i in from..self.path.len().saturating_sub(1) {
            let h = self.times[i + 1] - self.times[i];
            let v = self.velocity(i);
            let mut left = h;
            if let Some(mut contact) = touching {
                let normal = posts[contact.post].normal(p);
                if v.dot(normal) > 0.0 {
                    let (alpha, gamma) = measure::leave_angles(v, normal);
                    contact.t_f = Some(self.times[i]);
                    contact.alpha = Some(alpha);
                    contact.gamma = Some(gamma);
                    contacts.push(contact);
                    touching = None;
                    if first_only {
                        return;
                    }
                }
            }
            if touching.is_none() {
                let entry = posts
                    .iter()
                    .enumerate()
                    .filter_map(|(k, post)| post.entry_time(p, v, self.radius, h).map(|s| (k, s)))
                    .min_by(|a, b| a.1.total_cmp(&b.1));
                match entry {
                    Some((k, s)) => {
                        p += v * s;
                        left = h - s;
                        let centre = posts[k].centre();
                        touching = Some(Contact {
                            post: k,
                            t0: self.times[i] + s,
                            phi: measure::impact_location(p, centre),
                            eta: measure::wave_phase(p.x - lateral_origin, v.x, self.omega),
                            t_f: None,
                            alpha: None,
                            gamma: None,
                        });
                    }
                    None => {
                        p += v * h;
                        left = 0.0;
                    }
                }
            }
            if let Some(contact) = touching {
                p = posts[contact.post].slide(p, v, self.radius, left);
            }
            if let Some(out) = positions.as_deref_mut() {
                out.push(p);
            }
        }
        if let Some(contact) = touching {
            contacts.push(contact);
        }
    }
}

/// A simulated head collision beside the model's prediction for the same start.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct Pair {
    /// Index of the trial.
    pub index: u64,
    /// Its head start `(x, z)`, m.
    pub start: DVec2,
    /// The simulation's longest head contact: its window, state and leaving angles.
    pub simulated: Contact,
    /// The model's first contact from the same start (`None`: the model misses the post).
    pub predicted: Option<Contact>,
}

/// Pairs every counted head trial of `trials` with the model's prediction for its start.
pub fn compare(drive: &Drive, posts: &[Surface], trials: &[Summary]) -> Vec<Pair> {
    trials
        .iter()
        .filter(|t| t.counts() && t.interaction == Interaction::Head)
        .filter_map(|t| {
            let window = t.contact?;
            let simulated = Contact {
                post: t.post?,
                t0: window.start,
                phi: t.phi?,
                eta: t.eta?,
                t_f: Some(window.end),
                alpha: t.alpha,
                gamma: t.gamma,
            };
            Some(Pair {
                index: t.index,
                start: t.start,
                simulated,
                predicted: drive.predict(t.start, posts),
            })
        })
        .collect()
}

/// The post radius the map of collision states ([`Drive::state_map`]) is drawn for: the
/// layout's first post. The map is a disc's; a layout with obstacles of other shapes is
/// refused.
pub fn state_map_radius(layout: &PostLayout) -> Result<f64, SimError> {
    if layout.outlines().is_empty() {
        Ok(layout.first_radius())
    } else {
        Err(SimError::Invalid(
            "the map of collision states is drawn about a disc, and this set-up has obstacles \
             of other shapes (its head paths and contacts are predicted all the same)"
                .into(),
        ))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::f64::consts::{FRAC_PI_2, PI};

    const STEP: f64 = 1.0 / 120.0;

    /// A straight drive along `+z` at `speed` for `duration`.
    fn straight(speed: f64, duration: f64) -> Drive {
        let n = (duration / STEP).round() as usize;
        let times: Vec<f64> = (0..=n).map(|i| i as f64 * STEP).collect();
        let path = times.iter().map(|t| DVec2::new(0.0, speed * t)).collect();
        Drive::from_path(times, path, 0.0, TAU / 6.67, 0.016)
    }

    /// A sinusoidal drive: `x = a sin(omega t + phase)` about its mean, advancing at `speed`.
    fn wave(phase: f64) -> Drive {
        let (a, speed, omega) = (0.09, 0.06, TAU / 6.67);
        let n = (DRIVE_PERIODS * 6.67 / STEP).round() as usize;
        let times: Vec<f64> = (0..=n).map(|i| i as f64 * STEP).collect();
        let x0 = a * phase.sin();
        let path = times
            .iter()
            .map(|t| DVec2::new(a * (omega * t + phase).sin() - x0, speed * t))
            .collect();
        Drive::from_path(times, path, -x0, omega, 0.016)
    }

    fn post(x: f64, z: f64) -> Surface {
        Surface::Disc(Post {
            centre: DVec2::new(x, z),
            radius: 0.0225,
        })
    }

    #[test]
    fn a_head_aimed_at_the_centre_stays_pinned_at_the_leading_point() {
        let drive = straight(0.05, 10.0);
        let contact = drive
            .predict(DVec2::new(0.0, -0.2), &[post(0.0, 0.0)])
            .expect("the case is built to have it");
        let reach = 0.016 + 0.0225;
        assert!((contact.t0 - (0.2 - reach) / 0.05).abs() < 1e-9);
        assert!((contact.phi + FRAC_PI_2).abs() < 1e-9);
        // Straight on, the drive has no tangential part: it never turns away.
        assert_eq!(contact.t_f, None);
        let trace = drive.trace(DVec2::new(0.0, -0.2), &[post(0.0, 0.0)]);
        let end = *trace.path.last().expect("the case is built to have it");
        assert!((end - DVec2::new(0.0, -reach)).length() < 1e-9);
    }

    #[test]
    fn a_grazing_miss_never_touches() {
        let drive = straight(0.05, 10.0);
        let reach = 0.016 + 0.0225;
        assert_eq!(
            drive.predict(DVec2::new(reach + 1e-4, -0.2), &[post(0.0, 0.0)]),
            None
        );
        let just = drive.predict(DVec2::new(reach - 1e-3, -0.2), &[post(0.0, 0.0)]);
        assert!(just.is_some());
    }

    #[test]
    fn an_off_centre_hit_slides_round_to_the_side_in_the_analytic_time() {
        // Sliding at dphi/dt = u cos(phi) / R from phi0 to 0 takes
        // (R/u) ln((1 + sin phi0) / cos phi0) with the sign flipped.
        let (u, reach) = (0.05, 0.016 + 0.0225);
        let drive = straight(u, 20.0);
        for offset in [0.002, 0.01, 0.025] {
            let contact = drive
                .predict(DVec2::new(offset, -0.2), &[post(0.0, 0.0)])
                .expect("the case is built to have it");
            let phi0 = -(1.0 - (offset / reach).powi(2))
                .sqrt()
                .atan2(offset / reach);
            assert!((contact.phi - phi0).abs() < 1e-9);
            let expected = -(reach / u) * ((1.0 + phi0.sin()) / phi0.cos()).ln();
            let tau = contact.tau().expect("the case is built to have it");
            assert!(
                (tau - expected).abs() < 2.0 * STEP + 0.01 * expected,
                "offset {offset}: tau {tau} s, expected {expected} s"
            );
            // It leaves along the tangent.
            assert!(
                (contact.alpha.expect("the case is built to have it")
                    - contact.gamma.expect("the case is built to have it"))
                .abs()
                    < 0.05
            );
        }
        // Nearer the leading point, longer.
        let near = drive.predict(DVec2::new(0.002, -0.2), &[post(0.0, 0.0)]);
        let far = drive.predict(DVec2::new(0.025, -0.2), &[post(0.0, 0.0)]);
        assert!(
            near.expect("the case is built to have it")
                .tau()
                .expect("the case is built to have it")
                > 2.0
                    * far
                        .expect("the case is built to have it")
                        .tau()
                        .expect("the case is built to have it")
        );
    }

    #[test]
    fn the_model_is_symmetric_under_mirroring() {
        // Mirroring x -> -x is the same wave half a cycle on.
        let (drive, mirror) = (wave(0.3), wave(0.3 + PI));
        for k in 0..40 {
            let x = -0.08 + 0.004 * k as f64;
            let start = DVec2::new(x, -0.35);
            let a = drive.predict(start, &[post(0.0, 0.0)]);
            let b = mirror.predict(DVec2::new(-x, -0.35), &[post(0.0, 0.0)]);
            match (a, b) {
                (None, None) => {}
                (Some(a), Some(b)) => {
                    assert!((a.t0 - b.t0).abs() < 1e-9, "t0 at x = {x}");
                    assert_eq!(a.t_f, b.t_f, "t_f at x = {x}");
                    assert!((measure::wrap(a.phi - (PI - b.phi))).abs() < 1e-9);
                    assert!((measure::wrap(a.eta - b.eta - PI)).abs() < 1e-6);
                    let (ea, pa) = measure::reflect_state(a.eta, a.phi);
                    let (eb, pb) = measure::reflect_state(b.eta, b.phi);
                    assert!((ea - eb).abs() < 1e-6 && (pa - pb).abs() < 1e-9);
                }
                (a, b) => panic!("x = {x}: {a:?} against mirrored {b:?}"),
            }
        }
    }

    #[test]
    fn the_state_map_forbids_states_behind_the_post_and_lengthens_toward_the_leading_edge() {
        let drive = wave(0.0);
        let map = drive.state_map(0.0225, 72, 36);
        // The back of the post (phi > 0 well past the side) cannot be reached moving forward.
        let back = map.cell_of(0.0, 1.4);
        assert_eq!(map.cells[back.1 * map.eta_bins + back.0], Cell::Forbidden);
        let allowed = map.allowed_fraction();
        assert!(allowed > 0.2 && allowed < 0.8, "allowed fraction {allowed}");
        // The longest duration per phi grows toward the leading point (phi = -pi/2).
        let longest = map.max_per_phi();
        let near = longest[1].expect("the case is built to have it");
        let side = longest[map.phi_bins / 2 - 2].expect("the case is built to have it");
        assert!(
            near > side,
            "near the leading edge {near}, near the side {side}"
        );
    }

    #[test]
    fn a_map_state_matches_the_trial_that_reaches_it() {
        // Predict trials, then look their states up in a fine map: the same durations.
        let drive = wave(0.0);
        let map = drive.state_map(0.0225, 720, 360);
        let mut checked = 0;
        for k in 0..30 {
            let start = DVec2::new(-0.09 + 0.006 * f64::from(k), -0.45);
            let Some(contact) = drive.predict(start, &[post(0.0, 0.0)]) else {
                continue;
            };
            let Some(tau) = contact.tau() else {
                continue;
            };
            let (c, r) = map.cell_of(contact.eta, contact.phi);
            let Cell::Duration(w) = map.cells[r * map.eta_bins + c] else {
                panic!("the state of {contact:?} is not allowed in the map");
            };
            let expected = drive.omega * tau;
            assert!(
                (w - expected).abs() < 0.1 * expected + 0.05,
                "start {start}: map {w}, trial {expected}"
            );
            checked += 1;
        }
        assert!(checked >= 5, "only {checked} trials touched");
    }

    #[test]
    fn the_post_as_a_64_gon_is_predicted_as_the_disc() {
        let drive = wave(0.0);
        let gon = Surface::Polygon {
            centre: DVec2::ZERO,
            outline: (0..64)
                .map(|k| {
                    let (s, c) = libm::sincos(TAU * k as f64 / 64.0);
                    DVec2::new(c, s) * 0.0225
                })
                .collect(),
        };
        let mut checked = 0;
        for k in 0..30 {
            let start = DVec2::new(-0.09 + 0.006 * f64::from(k), -0.45);
            let (a, b) = (
                drive.predict(start, &[post(0.0, 0.0)]),
                drive.predict(start, std::slice::from_ref(&gon)),
            );
            let (Some(a), Some(b)) = (a, b) else {
                assert_eq!(a.is_some(), b.is_some(), "start {start}");
                continue;
            };
            assert!((a.t0 - b.t0).abs() < 0.01, "t0 {} against {}", a.t0, b.t0);
            assert!(
                (a.phi - b.phi).abs() < 0.01,
                "phi {} against {}",
                a.phi,
                b.phi
            );
            if let (Some(ta), Some(tb)) = (a.tau(), b.tau()) {
                let (wa, wb) = (drive.omega * ta, drive.omega * tb);
                assert!(
                    (wa - wb).abs() < 0.05 + 0.05 * wa,
                    "omega tau {wa} against {wb}"
                );
                checked += 1;
            }
        }
        assert!(checked >= 5, "only {checked} finished contacts");
    }
}
