//! Why rows broaden the scattering distribution: remapping (`docs/particle-model.md`).
//!
//! A head collision in a row is still a single-post collision: for each row state `(eta,
//! phi)` the nearest single-post state lasts as long ([`match_states`]). What a row changes
//! is *which* states occur. Tiling the row's start box by shifts of `±m L_x` (the row is
//! periodic with pitch `L_x = d + 2r`, [`tile`]) shows which post each start hits longest;
//! matching each single-post start to the nearest tiled row start ([`remap`]) shows the
//! single-post states that a neighbouring post replaces, and that the replacement lasts
//! longer.

use crate::experiment::ensemble::Summary;
use crate::experiment::measure;
use crate::experiment::trial::Interaction;
use crate::stats::{LineFit, fit, pearson};
use crate::world::posts::Post;
use glam::DVec2;
use serde::{Deserialize, Serialize};

/// A row's head collision beside the nearest single-post one in `(eta, phi)`.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct StateMatch {
    /// Index of the row trial.
    pub multi: u64,
    /// Index of the nearest single-post trial.
    pub single: u64,
    /// Their distance in the reflected `(eta, phi)` plane, rad.
    pub distance: f64,
    /// `omega tau_max` of the row trial, rad.
    pub omega_tau_multi: f64,
    /// `omega tau_max` of the single-post trial, rad.
    pub omega_tau_single: f64,
}

/// A row start, shifted by a whole number of pitches.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct TiledStart {
    /// Index of the row trial.
    pub index: u64,
    /// The shifted start `(x, z)`, m.
    pub start: DVec2,
    /// The shift `m`: the start moved by `m L_x`.
    pub shift: i32,
    /// The post the head hit longest, counted in pitches from the post the tile is centred
    /// on (0 is that post); `None` without a head collision.
    pub post: Option<i32>,
    /// The row trial's `tau_max`, s.
    pub tau_max: f64,
}

/// A single-post start beside the nearest tiled row start.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct Remapped {
    /// Index of the single-post trial.
    pub single: u64,
    /// Its start `(x, z)`, m.
    pub start: DVec2,
    /// Its `tau_max`, s.
    pub tau_orig: f64,
    /// The nearest tiled row start.
    pub nearest: TiledStart,
    /// How far that start is, m.
    pub distance: f64,
    /// Whether a neighbouring post (not the one in front) took the collision.
    pub replaced: bool,
}

/// What remapping found.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Report {
    /// Every row head collision with its nearest single-post state.
    pub matches: Vec<StateMatch>,
    /// `omega tau_multi` against `omega tau_single` (the identity if states set durations).
    pub identity_fit: Option<LineFit>,
    /// Pearson correlation of the state distance with `|omega tau_multi - omega tau_single|`.
    pub distance_deviation_correlation: Option<f64>,
    /// The row's starts, tiled.
    pub tiled: Vec<TiledStart>,
    /// Every counted single-post start, remapped.
    pub remapped: Vec<Remapped>,
    /// Of the single-post starts with a head collision, how many a neighbouring post replaced.
    pub replaced: usize,
    /// Of those, how many last longer than the single-post collision they replaced.
    pub replaced_longer: usize,
}

/// The distance between two collision states after reflection onto the right side, with
/// `eta` periodic, rad.
pub fn state_distance(a: (f64, f64), b: (f64, f64)) -> f64 {
    let a = measure::reflect_state(a.0, a.1);
    let b = measure::reflect_state(b.0, b.1);
    libm::hypot(measure::wrap(a.0 - b.0), a.1 - b.1)
}

/// The collision state and `omega tau_max` of a counted head trial.
fn state(t: &Summary, omega: f64) -> Option<((f64, f64), f64)> {
    (t.counts() && t.interaction == Interaction::Head)
        .then_some(((t.eta?, t.phi?), omega * t.tau_max))
}

/// For each head collision of the row, the nearest single-post head collision in `(eta,
/// phi)`. `omega` is the gait's angular frequency.
pub fn match_states(multi: &[Summary], single: &[Summary], omega: f64) -> Vec<StateMatch> {
    let singles: Vec<(u64, (f64, f64), f64)> = single
        .iter()
        .filter_map(|t| state(t, omega).map(|(s, w)| (t.index, s, w)))
        .collect();
    multi
        .iter()
        .filter_map(|t| {
            let (s, w) = state(t, omega)?;
            let (index, distance, w_single) = singles
                .iter()
                .map(|(i, q, w)| (*i, state_distance(s, *q), *w))
                .min_by(|a, b| a.1.total_cmp(&b.1))?;
            Some(StateMatch {
                multi: t.index,
                single: index,
                distance,
                omega_tau_multi: w,
                omega_tau_single: w_single,
            })
        })
        .collect()
}

/// Tiles the row's counted starts by shifts `m L_x` for `m` in `-shifts..=shifts`, where
/// `pitch` is `L_x`. Posts are numbered in pitches from the one nearest the row's middle.
pub fn tile(multi: &[Summary], posts: &[Post], pitch: f64, shifts: i32) -> Vec<TiledStart> {
    let middle = posts.iter().map(|p| p.centre.x).sum::<f64>() / posts.len().max(1) as f64;
    let centre = posts
        .iter()
        .map(|p| p.centre.x)
        .min_by(|a, b| (a - middle).abs().total_cmp(&(b - middle).abs()))
        .unwrap_or(0.0);
    let mut out = Vec::new();
    for t in multi.iter().filter(|t| t.counts()) {
        let hit = (t.interaction == Interaction::Head)
            .then_some(t.post)
            .flatten()
            .and_then(|k| posts.get(k))
            .map(|p| ((p.centre.x - centre) / pitch).round() as i32);
        for m in -shifts..=shifts {
            out.push(TiledStart {
                index: t.index,
                start: t.start + DVec2::X * (f64::from(m) * pitch),
                shift: m,
                post: hit.map(|k| k + m),
                tau_max: t.tau_max,
            });
        }
    }
    out
}

/// Matches each counted single-post start to the nearest tiled row start.
pub fn remap(single: &[Summary], tiled: &[TiledStart]) -> Vec<Remapped> {
    single
        .iter()
        .filter(|t| t.counts())
        .filter_map(|t| {
            let nearest = tiled
                .iter()
                .min_by(|a, b| {
                    a.start
                        .distance_squared(t.start)
                        .total_cmp(&b.start.distance_squared(t.start))
                })
                .copied()?;
            Some(Remapped {
                single: t.index,
                start: t.start,
                tau_orig: t.tau_max,
                nearest,
                distance: nearest.start.distance(t.start),
                replaced: t.interaction == Interaction::Head
                    && nearest.post.is_some_and(|k| k != 0),
            })
        })
        .collect()
}

/// Remaps a row's ensemble onto a single post's (both at the same gait). `posts`
/// and `pitch` are the row's; the tiling uses as many shifts as cover `single_width`, the
/// single-post box's width.
pub fn report(
    multi: &[Summary],
    single: &[Summary],
    posts: &[Post],
    pitch: f64,
    single_width: f64,
    omega: f64,
) -> Report {
    let matches = match_states(multi, single, omega);
    let xs: Vec<f64> = matches.iter().map(|m| m.omega_tau_single).collect();
    let ys: Vec<f64> = matches.iter().map(|m| m.omega_tau_multi).collect();
    let distances: Vec<f64> = matches.iter().map(|m| m.distance).collect();
    let deviations: Vec<f64> = matches
        .iter()
        .map(|m| (m.omega_tau_multi - m.omega_tau_single).abs())
        .collect();
    let shifts = ((single_width / pitch.max(1e-9)).ceil() as i32).clamp(1, 20);
    let tiled = tile(multi, posts, pitch, shifts);
    let remapped = remap(single, &tiled);
    let replaced: Vec<&Remapped> = remapped.iter().filter(|r| r.replaced).collect();
    Report {
        identity_fit: fit(&xs, &ys),
        distance_deviation_correlation: pearson(&distances, &deviations),
        replaced: replaced.len(),
        replaced_longer: replaced
            .iter()
            .filter(|r| r.nearest.tau_max > r.tau_orig)
            .count(),
        matches,
        tiled,
        remapped,
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::experiment::measure::Window;

    fn trial(index: u64, start: DVec2, state: Option<(f64, f64, usize)>, tau: f64) -> Summary {
        let mut s = Summary::of(&crate::experiment::trial::TrialRecord {
            index,
            start,
            outcome: Err(crate::experiment::trial::Failure::TimedOut),
            path: Vec::new(),
            duration: 0.0,
        });
        s.failure = None;
        if let Some((eta, phi, post)) = state {
            s.interaction = Interaction::Head;
            s.eta = Some(eta);
            s.phi = Some(phi);
            s.post = Some(post);
            s.tau_max = tau;
            s.contact = Some(Window {
                start: 5.0,
                end: 5.0 + tau,
            });
        }
        s
    }

    fn single_ensemble() -> Vec<Summary> {
        (0u32..50)
            .map(|i| {
                let x = -0.09 + 0.18 * f64::from(i % 10) / 9.0;
                let z = -0.6 + 0.04 * f64::from(i / 10);
                let hit = x.abs() < 0.04;
                let state = hit.then_some((0.1 * f64::from(i) - 2.0, -1.5 + x * 10.0, 0));
                trial(u64::from(i), DVec2::new(x, z), state, 1.0 + x.abs() * 10.0)
            })
            .collect()
    }

    #[test]
    fn remapping_a_single_post_onto_itself_maps_every_state_to_itself() {
        let single = single_ensemble();
        let posts = [Post {
            centre: DVec2::ZERO,
            radius: 0.0225,
        }];
        let report = report(&single, &single, &posts, 0.186, 0.186, 0.94);
        assert!(!report.matches.is_empty());
        for m in &report.matches {
            assert_eq!(m.multi, m.single);
            assert_eq!(m.distance, 0.0);
        }
        assert_eq!(report.remapped.len(), single.len());
        for r in &report.remapped {
            assert_eq!(r.nearest.index, r.single);
            assert_eq!(r.nearest.shift, 0);
            assert_eq!(r.distance, 0.0);
            assert!(!r.replaced);
            assert_eq!(r.nearest.tau_max, r.tau_orig);
        }
        assert_eq!(report.replaced, 0);
        let fit = report.identity_fit.expect("the case is built to have it");
        assert!((fit.slope - 1.0).abs() < 1e-12 && fit.intercept.abs() < 1e-12);
    }

    #[test]
    fn a_tiled_start_counts_its_post_from_the_tile_centre() {
        let posts: Vec<Post> = (0..5)
            .map(|k| Post {
                centre: DVec2::new(0.1 * (f64::from(k) - 2.0), 0.0),
                radius: 0.0225,
            })
            .collect();
        // A start that hit the post right of the middle one.
        let t = trial(7, DVec2::new(0.03, -0.5), Some((0.0, -1.0, 3)), 2.0);
        let tiled = tile(&[t], &posts, 0.1, 2);
        assert_eq!(tiled.len(), 5);
        for s in &tiled {
            assert_eq!(s.post, Some(1 + s.shift));
            assert!((s.start.x - (0.03 + 0.1 * f64::from(s.shift))).abs() < 1e-12);
        }
        // A single-post start just left of the shift -1 copy: that copy hit the post in front.
        let single = [trial(
            0,
            DVec2::new(-0.069, -0.5),
            Some((0.0, -1.0, 0)),
            1.0,
        )];
        let r = remap(&single, &tiled);
        assert_eq!(r[0].nearest.shift, -1);
        assert!(!r[0].replaced);
        let single = [trial(0, DVec2::new(0.02, -0.5), Some((0.0, -1.0, 0)), 1.0)];
        let r = remap(&single, &tiled);
        assert!(
            r[0].replaced,
            "the copy at shift 0 hit the neighbouring post"
        );
    }

    #[test]
    fn state_distance_wraps_eta_and_reflects_the_left_side() {
        use std::f64::consts::PI;
        assert!(state_distance((PI - 0.01, -1.0), (-PI + 0.01, -1.0)) < 0.021);
        // A left-side state and its mirror image are the same state.
        let d = state_distance(
            (0.4, -1.2),
            (measure::wrap(0.4 + PI), measure::wrap(PI + 1.2)),
        );
        assert!(d < 1e-12, "{d}");
    }
}
