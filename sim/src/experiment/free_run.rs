//! Figures of an unobstructed gait, measured the same way from a simulation and from the real
//! robot's tracked markers: mean speed, period, advance per cycle, the head path's lateral
//! amplitude and slip.
//!
//! A run is a set of [`Tracks`]: marker 0 is the head, the last marker the tail end. The
//! simulated robot carries the same fourteen markers as the real one: the head point, the
//! twelve joints and the tail tip.

use crate::physics::{PhysicsConfig, SimError, Simulation, StartPose, Tracking};
use glam::DVec2;
use serde::{Deserialize, Serialize};

/// Marker paths sampled at common times. A missing sample is `DVec2::NAN`.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Tracks {
    /// Sample times in s.
    pub times: Vec<f64>,
    /// `markers[k][i]` is marker `k` at `times[i]`, `(x, z)` in m.
    pub markers: Vec<Vec<DVec2>>,
}

/// Why a run could not be measured.
#[derive(Debug, thiserror::Error, Clone, PartialEq)]
pub enum MeasureError {
    /// Not enough of the run to measure what was asked.
    #[error("{0}")]
    TooShort(String),
}

/// The gait figures of one unobstructed run.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct GaitFigures {
    /// Mean speed along the (one-period averaged) head path, m/s.
    pub speed: f64,
    /// Undulation period from the head's lateral oscillation, s.
    pub period: f64,
    /// Distance travelled per undulation cycle, `speed * period`, m.
    pub advance_per_cycle: f64,
    /// Peak-to-peak lateral excursion of the head about its mean path (median over cycles), m.
    pub lateral_amplitude: f64,
    /// Mean direction of travel, rad from `+z` toward `+x`.
    pub heading: f64,
    /// Mean distance of the mid-body marker from the head's path, m.
    pub slip_mid: f64,
    /// Mean distance of the tail marker from the head's path, m.
    pub slip_tail: f64,
    /// Largest distance of the tail marker from the head's path, m.
    pub slip_tail_max: f64,
}

/// A simulated free run: its tracks and how closely the joints followed the gait.
#[derive(Clone, Debug)]
pub struct FreeRun {
    /// Head, joints 1..N, tail tip, sampled every step.
    pub tracks: Tracks,
    /// Joint-tracking error over the run; `None` where the engine follows the gait exactly.
    pub tracking: Option<Tracking>,
}

/// Simulates `duration` s of unobstructed motion from `start` and records the markers.
pub fn simulate(
    config: &PhysicsConfig,
    start: StartPose,
    duration: f64,
) -> Result<FreeRun, SimError> {
    let mut config = config.clone();
    config.posts = crate::world::PostLayout::None;
    record(config, start, duration)
}

/// Simulates `duration` s of `config` as it is, posts included, and records the markers.
pub fn record(config: PhysicsConfig, start: StartPose, duration: f64) -> Result<FreeRun, SimError> {
    let mut sim = Simulation::new(config, start)?;
    let joints = sim.config().robot.joints;
    let mut tracks = Tracks {
        times: Vec::new(),
        markers: vec![Vec::new(); joints + 2],
    };
    let record = |sim: &Simulation, tracks: &mut Tracks| {
        tracks.times.push(sim.time());
        tracks.markers[0].push(sim.head());
        for k in 1..=joints {
            tracks.markers[k].push(sim.joint_position(k));
        }
        tracks.markers[joints + 1].push(sim.tail_tip());
    };
    record(&sim, &mut tracks);
    while sim.time() < duration - 1e-9 {
        sim.step()?;
        record(&sim, &mut tracks);
    }
    Ok(FreeRun {
        tracks,
        tracking: sim.tracking(),
    })
}

/// Each marker's lateral swing, peak to peak, m, head first: measured as [`measure`] measures
/// the head's, each on its own path.
pub fn marker_swings(tracks: &Tracks) -> Result<Vec<f64>, MeasureError> {
    tracks
        .markers
        .iter()
        .map(|marker| {
            let alone = Tracks {
                times: tracks.times.clone(),
                markers: vec![marker.clone()],
            };
            measure(&alone, 0).map(|f| f.lateral_amplitude)
        })
        .collect()
}

/// The mean direction of travel of the head between `t0` and `t1`, in rad from `+z` toward
/// `+x`, for a gait of period `period`.
///
/// It averages the head's displacement over whole periods, `p(s + nT) - p(s)`, for `s` across
/// one period: the undulation cancels exactly, which a straight-line fit over a window does
/// not (the fit's slope picks up the oscillation's phase). Needs `t1 - t0 >= 2 T`.
pub fn heading_between(tracks: &Tracks, period: f64, t0: f64, t1: f64) -> Option<f64> {
    let head = tracks.markers.first()?;
    let (times, points) = finite(&tracks.times, head);
    if times.len() < 2 || period.is_nan() || period <= 0.0 {
        return None;
    }
    // Clamp to the samples, allowing for rounding in the step count.
    let (t0, t1) = (t0.max(times[0]), t1.min(times[times.len() - 1]));
    let whole = ((t1 - t0) / period - 1.0 + 1e-9).floor();
    if whole < 1.0 {
        return None;
    }
    let span = whole * period;
    let samples = 32;
    let travel: DVec2 = (0..samples)
        .map(|k| {
            let s = t0 + period * k as f64 / samples as f64;
            at(&times, &points, s + span) - at(&times, &points, s)
        })
        .sum();
    Some(libm::atan2(travel.x, travel.y))
}

/// The start heading that makes an unobstructed run travel along `+z` on average: the
/// calibrated heading every trial starts from.
///
/// The physics is the same under rotation, so a run from heading 0 that travels at angle
/// `alpha` says the start heading is `-alpha`. The travel direction is measured over periods 2
/// and 3, after the start from rest. Returns the heading, in rad.
pub fn calibrate_heading(config: &PhysicsConfig) -> Result<f64, SimError> {
    let period = config.gait.period();
    let start = StartPose {
        head: DVec2::ZERO,
        heading: 0.0,
    };
    let run = simulate(config, start, 3.0 * period)?;
    let alpha = heading_between(&run.tracks, period, period, 3.0 * period).unwrap_or(0.0);
    Ok(-alpha)
}

/// Least-squares line `y = a + b x`, as `(a, b)`; flat through the mean if `x` has no spread.
fn fit_line(xs: &[f64], ys: &[f64]) -> (f64, f64) {
    crate::stats::least_squares(xs, ys)
        .unwrap_or_else(|| (ys.iter().sum::<f64>() / ys.len().max(1) as f64, 0.0))
}

/// Linear interpolation of a finite-sampled path at time `t`.
fn at(times: &[f64], points: &[DVec2], t: f64) -> DVec2 {
    let i = times.partition_point(|&s| s <= t).clamp(1, times.len() - 1);
    let (t0, t1) = (times[i - 1], times[i]);
    let w = if t1 > t0 { (t - t0) / (t1 - t0) } else { 0.0 };
    points[i - 1].lerp(points[i], w.clamp(0.0, 1.0))
}

/// The head's finite samples.
fn finite(times: &[f64], points: &[DVec2]) -> (Vec<f64>, Vec<DVec2>) {
    times
        .iter()
        .zip(points)
        .filter(|(_, p)| p.is_finite())
        .map(|(t, p)| (*t, *p))
        .unzip()
}

/// Times of the upward zero crossings of `(t, value)` samples, interpolated linearly.
///
/// Hysteresis against noise: a crossing counts once the signal has been below a fifth of its
/// largest magnitude.
fn upward_crossings(signal: &[(f64, f64)]) -> Vec<f64> {
    let h = 0.2 * signal.iter().fold(0.0_f64, |m, (_, v)| m.max(v.abs()));
    let mut armed = false;
    let mut ups = Vec::new();
    for w in signal.windows(2) {
        let ((t0, v0), (t1, v1)) = (w[0], w[1]);
        if v1 < -h {
            armed = true;
        }
        if armed && v0 < 0.0 && v1 >= 0.0 {
            ups.push(t0 + v0 / (v0 - v1) * (t1 - t0));
            armed = false;
        }
    }
    ups
}

/// A rough period from upward zero crossings of the head's lateral offset about a line.
fn period(times: &[f64], head: &[DVec2], dir: DVec2) -> Result<f64, MeasureError> {
    let lateral: Vec<f64> = head.iter().map(|p| dir.perp_dot(*p)).collect();
    // A first estimate: remove a linear trend. `measure` refines it about the mean path.
    let (a, b) = fit_line(times, &lateral);
    let resid: Vec<f64> = lateral
        .iter()
        .zip(times)
        .map(|(l, t)| l - a - b * t)
        .collect();
    let signal: Vec<(f64, f64)> = times.iter().copied().zip(resid).collect();
    let ups = upward_crossings(&signal);
    if ups.len() < 2 {
        return Err(MeasureError::TooShort(
            "the run has fewer than two lateral oscillations".into(),
        ));
    }
    Ok((ups[ups.len() - 1] - ups[0]) / (ups.len() - 1) as f64)
}

/// The mean distance, and the largest, from `marker`'s samples to the head's path.
///
/// Only samples taken once the marker has passed the head's starting point along the travel
/// direction count: before that the head has not been where the marker is.
fn slip(times: &[f64], head: &[DVec2], marker: &[DVec2], dir: DVec2) -> (f64, f64) {
    let start = dir.dot(head[0]);
    let (mut sum, mut count, mut max) = (0.0, 0usize, 0.0_f64);
    let mut first_head = 0;
    for (i, p) in marker.iter().enumerate() {
        if !p.is_finite() || dir.dot(*p) < start + 0.01 {
            continue;
        }
        // The head's path up to this sample.
        let end = head.len().min(times.partition_point(|&t| t <= times[i]));
        let mut best = f64::INFINITY;
        let mut best_j = first_head;
        for j in first_head.max(1)..end {
            let (a, b) = (head[j - 1], head[j]);
            let ab = b - a;
            let w = if ab.length_squared() > 0.0 {
                ((*p - a).dot(ab) / ab.length_squared()).clamp(0.0, 1.0)
            } else {
                0.0
            };
            let d = p.distance(a + ab * w);
            if d < best {
                best = d;
                best_j = j;
            }
        }
        if best.is_finite() {
            sum += best;
            count += 1;
            max = max.max(best);
            // Markers move forward along the path, so earlier head samples far behind the
            // nearest one can be skipped for the next sample.
            first_head = first_head.max(best_j.saturating_sub(200));
        }
    }
    if count == 0 {
        (f64::NAN, f64::NAN)
    } else {
        (sum / count as f64, max)
    }
}

/// The mid-body marker of a body of `joints` joints (its markers are the head point, the
/// joints and the tail tip): marker 7 of the paper's twelve joints.
pub fn mid_marker(joints: usize) -> usize {
    joints / 2 + 1
}

/// Measures the gait figures of `tracks`, with the mid-body marker `mid`.
pub fn measure(tracks: &Tracks, mid: usize) -> Result<GaitFigures, MeasureError> {
    let Some(head) = tracks.markers.first() else {
        return Err(MeasureError::TooShort("no markers".into()));
    };
    if mid >= tracks.markers.len() {
        return Err(MeasureError::TooShort(format!(
            "no marker {mid} among {}",
            tracks.markers.len()
        )));
    }
    let (times, head) = finite(&tracks.times, head);
    if head.len() < 10 {
        return Err(MeasureError::TooShort("too few head samples".into()));
    }
    let xs: Vec<f64> = head.iter().map(|p| p.x).collect();
    let zs: Vec<f64> = head.iter().map(|p| p.y).collect();
    let (_, vx) = fit_line(&times, &xs);
    let (_, vz) = fit_line(&times, &zs);
    let dir = DVec2::new(vx, vz).normalize_or(DVec2::Y);
    let rough = period(&times, &head, dir)?;

    // The one-period moving average of the head is its mean path; the lateral offset about it
    // is free of any drift or gentle curvature, and gives the period precisely.
    let (first, last) = (times[0] + rough / 2.0, times[times.len() - 1] - rough / 2.0);
    if last <= first {
        return Err(MeasureError::TooShort(
            "the run is shorter than a period".into(),
        ));
    }
    let path = HeadPath {
        times: &times,
        head: &head,
        span: (first, last),
        dir,
    };
    let Oscillation {
        period,
        inside,
        ups,
    } = path.oscillation(rough)?;
    let steps = ((last - first) / (period / 32.0)).ceil() as usize;
    let mean_path: Vec<DVec2> = (0..=steps)
        .map(|k| path.mean_at(first + (last - first) * k as f64 / steps as f64, period))
        .collect();
    let length: f64 = mean_path.windows(2).map(|w| w[0].distance(w[1])).sum();
    let speed = length / (last - first);
    let mut amplitudes = swings(&ups, &inside, (first, last))?;

    let tail = tracks.markers.len() - 1;
    let (slip_mid, _) = slip(&tracks.times, &tracks.markers[0], &tracks.markers[mid], dir);
    let (slip_tail, slip_tail_max) = slip(
        &tracks.times,
        &tracks.markers[0],
        &tracks.markers[tail],
        dir,
    );
    Ok(GaitFigures {
        speed,
        period,
        advance_per_cycle: speed * period,
        lateral_amplitude: {
            amplitudes.sort_by(f64::total_cmp);
            crate::stats::quantile(&amplitudes, 0.5)
        },
        heading: {
            let travel = mean_path[mean_path.len() - 1] - mean_path[0];
            libm::atan2(travel.x, travel.y)
        },
        slip_mid,
        slip_tail,
        slip_tail_max,
    })
}

/// The head's finite samples, the span `(first, last)` (s) over which a whole period's mean
/// is defined, and the rough direction of travel.
struct HeadPath<'a> {
    times: &'a [f64],
    head: &'a [DVec2],
    span: (f64, f64),
    dir: DVec2,
}

impl HeadPath<'_> {
    /// The head's mean position over `window` (s) about `t`.
    fn mean_at(&self, t: f64, window: f64) -> DVec2 {
        let samples = 64;
        (0..samples)
            .map(|k| {
                let u = (k as f64 + 0.5) / samples as f64 - 0.5;
                at(self.times, self.head, t + window * u)
            })
            .sum::<DVec2>()
            / samples as f64
    }

    /// The period, the lateral offset about the mean path at each sample inside the span, and
    /// the offset's upward crossings. Two passes: the mean path from the `rough` period gives
    /// the precise period, and that gives the mean path used for everything else.
    fn oscillation(&self, rough: f64) -> Result<Oscillation, MeasureError> {
        let (first, last) = self.span;
        let mut period = rough;
        let mut inside = Vec::new();
        let mut ups = Vec::new();
        for _ in 0..2 {
            let window = period;
            inside = self
                .times
                .iter()
                .zip(self.head)
                .filter(|(t, _)| (first..=last).contains(*t))
                .map(|(&t, &p)| {
                    let ahead = self.mean_at(t + window / 32.0, window);
                    let behind = self.mean_at(t - window / 32.0, window);
                    let tangent = (ahead - behind).normalize_or(self.dir);
                    (t, tangent.perp_dot(p - self.mean_at(t, window)))
                })
                .collect();
            ups = upward_crossings(&inside);
            if ups.len() < 2 {
                return Err(MeasureError::TooShort(
                    "fewer than two whole oscillations about the mean path".into(),
                ));
            }
            period = (ups[ups.len() - 1] - ups[0]) / (ups.len() - 1) as f64;
        }
        Ok(Oscillation {
            period,
            inside,
            ups,
        })
    }
}

/// The head's lateral oscillation about its mean path.
struct Oscillation {
    /// The period (s).
    period: f64,
    /// `(t, lateral offset)` at each sample inside the span (s, m).
    inside: Vec<(f64, f64)>,
    /// The offset's upward crossings (s).
    ups: Vec<f64>,
}

/// The peak-to-peak lateral excursion about the mean path of each whole cycle (between
/// upward crossings `ups`) inside `(first, last)`.
fn swings(
    ups: &[f64],
    inside: &[(f64, f64)],
    (first, last): (f64, f64),
) -> Result<Vec<f64>, MeasureError> {
    let mut amplitudes = Vec::new();
    for w in ups.windows(2) {
        let (t0, t1) = (w[0], w[1]);
        if t0 < first || t1 > last {
            continue;
        }
        let (mut lo, mut hi) = (f64::INFINITY, f64::NEG_INFINITY);
        for &(_, l) in inside.iter().filter(|(t, _)| (t0..=t1).contains(t)) {
            lo = lo.min(l);
            hi = hi.max(l);
        }
        if hi > lo {
            amplitudes.push(hi - lo);
        }
    }
    if amplitudes.is_empty() {
        return Err(MeasureError::TooShort(
            "no whole cycle lies inside the averaged path".into(),
        ));
    }
    Ok(amplitudes)
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::f64::consts::TAU;

    #[test]
    fn heading_between_ignores_the_undulation() {
        let tracks = synthetic();
        for (t0, t1) in [(0.0, 12.0), (1.7, 19.0), (3.0, 30.0)] {
            let h = heading_between(&tracks, 6.0, t0, t1).expect("long enough");
            assert!(
                (h.to_degrees() - 20.0).abs() < 1e-6,
                "{t0}..{t1}: {}",
                h.to_degrees()
            );
        }
        assert!(
            heading_between(&tracks, 6.0, 0.0, 10.0).is_none(),
            "needs two periods"
        );
    }

    /// A head that moves at 5 cm/s along a heading of 20 degrees, swinging 10 cm peak to peak
    /// every 6 s, followed exactly by a tail 60 cm behind on the same path.
    fn synthetic() -> Tracks {
        let heading = 20f64.to_radians();
        let dir = DVec2::new(heading.sin(), heading.cos());
        let path = |s: f64| dir * s + dir.perp() * 0.05 * (TAU * s / 0.30).sin();
        let times: Vec<f64> = (0..=3000).map(|i| i as f64 / 100.0).collect();
        let head: Vec<DVec2> = times.iter().map(|t| path(0.6 + 0.05 * t)).collect();
        let mid: Vec<DVec2> = times.iter().map(|t| path(0.3 + 0.05 * t)).collect();
        let tail: Vec<DVec2> = times.iter().map(|t| path(0.05 * t)).collect();
        Tracks {
            times,
            markers: vec![head, mid, tail],
        }
    }

    #[test]
    fn known_gait_reads_back() {
        let f = measure(&synthetic(), 1).expect("measurable");
        assert!((f.period - 6.0).abs() < 0.01, "period {}", f.period);
        // Along the mean path the head covers 30 cm per 6 s cycle.
        assert!((f.advance_per_cycle - 0.30).abs() < 0.003, "{f:?}");
        assert!(
            (f.lateral_amplitude - 0.10).abs() < 0.002,
            "{}",
            f.lateral_amplitude
        );
        assert!((f.heading.to_degrees() - 20.0).abs() < 0.5, "{}", f.heading);
        // Markers on the head's own path do not slip.
        assert!(f.slip_mid < 1e-3 && f.slip_tail < 1e-3, "{f:?}");
    }

    #[test]
    fn a_tail_off_the_path_reads_as_slip() {
        let mut tracks = synthetic();
        let shift = DVec2::new(0.02, 0.0);
        for p in &mut tracks.markers[2] {
            *p += shift;
        }
        let f = measure(&tracks, 1).expect("measurable");
        // A 2 cm sideways shift is at most 2 cm from the path, and never 0.
        assert!(f.slip_tail > 0.005 && f.slip_tail_max <= 0.0201, "{f:?}");
    }

    #[test]
    fn a_short_run_is_an_error_not_a_panic() {
        let mut tracks = synthetic();
        tracks.times.truncate(50);
        for m in &mut tracks.markers {
            m.truncate(50);
        }
        assert!(measure(&tracks, 1).is_err());
    }

    fn free(engine: crate::physics::Engine, dt: f64) -> PhysicsConfig {
        let mut config = PhysicsConfig {
            posts: crate::world::PostLayout::None,
            ..Default::default()
        };
        config.integrator.engine = engine;
        config.integrator.dt = dt;
        config
    }

    fn figures(config: &PhysicsConfig) -> GaitFigures {
        let start = StartPose {
            head: DVec2::ZERO,
            heading: 0.0,
        };
        let run = simulate(config, start, 37.0).expect("free run");
        measure(&run.tracks, 7).expect("measurable")
    }

    /// Two independent solvers of the same physics agree: rapier's thirteen bodies with stiff
    /// servos, and this 3-degree-of-freedom body.
    #[test]
    fn the_engines_agree_on_the_free_gait() {
        let ideal = figures(&free(crate::physics::Engine::Ideal, 1.0 / 120.0));
        let rapier = figures(&free(crate::physics::Engine::Rapier, 1.0 / 120.0));
        // docs/physics.md: 39.61 against 39.80 cm per cycle; 19.22 against 18.58 cm (rapier's
        // servos lag, which narrows the path by 3 %).
        let advance = ideal.advance_per_cycle / rapier.advance_per_cycle - 1.0;
        assert!(advance.abs() < 0.01, "advance differs by {advance}");
        let amplitude = ideal.lateral_amplitude / rapier.lateral_amplitude - 1.0;
        assert!(
            (0.0..0.06).contains(&amplitude),
            "amplitude differs by {amplitude}"
        );
    }

    /// The point of the implicit solve: a step 16 times the default still gives the converged
    /// advance (docs/physics.md: within 0.1 % at 1/20 s).
    #[test]
    fn a_large_step_keeps_the_advance() {
        let fine = figures(&free(crate::physics::Engine::Ideal, 1.0 / 500.0));
        let coarse = figures(&free(crate::physics::Engine::Ideal, 1.0 / 20.0));
        let advance = coarse.advance_per_cycle / fine.advance_per_cycle - 1.0;
        assert!(advance.abs() < 0.01, "advance off by {advance}");
        let amplitude = coarse.lateral_amplitude / fine.lateral_amplitude - 1.0;
        assert!(amplitude.abs() < 0.02, "amplitude off by {amplitude}");
    }
}
