//! Per-trial measurements (`docs/measurements.md`) on recorded trajectories: the scattering
//! angle from line fits through the head path's turning points, contact windows, and the
//! collision state.
//!
//! Everything here is a pure function of recorded data, so each is tested on trajectories built
//! with a known answer.
//!
//! Conventions: angles are in rad; a heading is measured from `+z` toward `+x`, so a positive
//! scattering angle `theta` is a turn toward `+x`. Looking along `+z`, the robot's travel,
//! `+x` is on the right: the **right** side of a post is its `+x` side.

use crate::stats::least_squares;
use glam::DVec2;

/// One timed sample of a point's path.
pub type Sample = (f64, DVec2);

/// A contiguous time window of contact, `[start, end]` in s.
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Window {
    /// First time the force was non-zero, s.
    pub start: f64,
    /// Last time the force was non-zero, s.
    pub end: f64,
}

impl Window {
    /// Duration in s. A window seen in one sample lasts one sample interval (see
    /// [`windows`]), never zero.
    pub fn duration(&self) -> f64 {
        self.end - self.start
    }
}

/// The windows in which `touching` holds, from samples taken every `dt` at `times`.
///
/// A run of consecutive touching samples from `t_a` to `t_b` is the window
/// `[t_a - dt, t_b]`: each sample reports the step that ended at its time.
pub fn windows(times: &[f64], touching: &[bool], dt: f64) -> Vec<Window> {
    let mut out = Vec::new();
    let mut open: Option<f64> = None;
    for (i, (&t, &on)) in times.iter().zip(touching).enumerate() {
        match (on, open) {
            (true, None) => open = Some(t - dt),
            (false, Some(start)) => {
                out.push(Window {
                    start,
                    end: times[i - 1],
                });
                open = None;
            }
            _ => {}
        }
    }
    if let (Some(start), Some(&end)) = (open, times.last()) {
        out.push(Window { start, end });
    }
    out
}

fn slope(xs: &[f64], ys: &[f64]) -> Option<f64> {
    least_squares(xs, ys).map(|(_, b)| b)
}

/// The turning points (lateral extrema) of `path` about the direction `dir`: `(maxima,
/// minima)`, as positions.
///
/// The lateral offset is detrended with a straight line; an extremum is the farthest sample
/// between two consecutive crossings of the trend, and a crossing needs the offset to have
/// swung past a fifth of its largest magnitude (hysteresis against noise).
pub fn turning_points(path: &[Sample], dir: DVec2) -> (Vec<DVec2>, Vec<DVec2>) {
    let ts: Vec<f64> = path.iter().map(|(t, _)| *t).collect();
    let lateral: Vec<f64> = path.iter().map(|(_, p)| dir.perp_dot(*p)).collect();
    let b = slope(&ts, &lateral).unwrap_or(0.0);
    let n = ts.len() as f64;
    let a = (lateral.iter().sum::<f64>() - b * ts.iter().sum::<f64>()) / n;
    let offset: Vec<f64> = ts
        .iter()
        .zip(&lateral)
        .map(|(t, l)| l - a - b * t)
        .collect();
    let h = 0.2 * offset.iter().fold(0.0_f64, |m, v| m.max(v.abs()));
    let (mut maxima, mut minima) = (Vec::new(), Vec::new());
    // Track the current lobe: its sign and its farthest sample.
    let mut lobe: Option<(bool, usize)> = None;
    let mut started = false;
    for (i, &v) in offset.iter().enumerate() {
        if v.abs() < h {
            continue;
        }
        let up = v > 0.0;
        match lobe {
            Some((sign, best)) if sign == up => {
                if v.abs() > offset[best].abs() {
                    lobe = Some((sign, i));
                }
            }
            Some((sign, best)) => {
                // The lobe closed. The first lobe may be cut off by the window's start.
                if started {
                    if sign {
                        maxima.push(path[best].1);
                    } else {
                        minima.push(path[best].1);
                    }
                }
                started = true;
                lobe = Some((up, i));
            }
            None => lobe = Some((up, i)),
        }
    }
    (maxima, minima)
}

/// The direction (unit vector) of the straight line through `points`, oriented along `dir`.
fn line_direction(points: &[DVec2], dir: DVec2) -> Option<DVec2> {
    if points.len() < 2 {
        return None;
    }
    let along: Vec<f64> = points.iter().map(|p| dir.dot(*p)).collect();
    let across: Vec<f64> = points.iter().map(|p| dir.perp_dot(*p)).collect();
    let m = slope(&along, &across)?;
    Some((dir + dir.perp() * m).normalize())
}

/// The heading (rad from `+z` toward `+x`) of `path`, from straight lines fitted through its
/// left and right turning points, as the paper measures it, averaged. `rough` is any direction
/// within a few tens of degrees of the travel, to tell lateral from longitudinal.
///
/// Needs at least two turning points on one side; `None` otherwise.
pub fn heading_from_extrema(path: &[Sample], rough: DVec2) -> Option<f64> {
    let dir = rough.try_normalize()?;
    let (maxima, minima) = turning_points(path, dir);
    let lines: Vec<DVec2> = [line_direction(&maxima, dir), line_direction(&minima, dir)]
        .into_iter()
        .flatten()
        .collect();
    let mean = lines.iter().copied().sum::<DVec2>();
    (!lines.is_empty()).then(|| libm::atan2(mean.x, mean.y))
}

/// Wraps an angle to `(-pi, pi]`.
pub fn wrap(angle: f64) -> f64 {
    if angle > -std::f64::consts::PI && angle <= std::f64::consts::PI {
        return angle;
    }
    let a = angle.rem_euclid(std::f64::consts::TAU);
    if a > std::f64::consts::PI {
        a - std::f64::consts::TAU
    } else {
        a
    }
}

/// The impact location `phi`: the polar angle of the contact point about the post centre,
/// with `-pi/2` at the leading point (the one facing a robot coming along `+z`).
pub fn impact_location(contact: DVec2, post: DVec2) -> f64 {
    let d = contact - post;
    libm::atan2(d.y, d.x)
}

/// Reflects a left-side `phi` onto the right about `-pi/2`, for distributions, as the paper does.
/// The right side is `phi` in `[-pi/2, pi/2]`.
pub fn reflect_phi(phi: f64) -> f64 {
    let phi = wrap(phi);
    if (-std::f64::consts::FRAC_PI_2..=std::f64::consts::FRAC_PI_2).contains(&phi) {
        phi
    } else {
        // Mirror x -> -x: (cos, sin) -> (-cos, sin), i.e. phi -> pi - phi.
        wrap(std::f64::consts::PI - phi)
    }
}

/// Reflects a left-side collision state `(eta, phi)` onto the right side: `phi` as
/// [`reflect_phi`], and `eta` by half a cycle, because the mirror image `x -> -x` of a head at
/// phase `eta` has both its lateral offset and its lateral velocity negated. Right-side states
/// are returned unchanged.
pub fn reflect_state(eta: f64, phi: f64) -> (f64, f64) {
    let phi = wrap(phi);
    if (-std::f64::consts::FRAC_PI_2..=std::f64::consts::FRAC_PI_2).contains(&phi) {
        (wrap(eta), phi)
    } else {
        (wrap(eta + std::f64::consts::PI), reflect_phi(phi))
    }
}

/// The angles that say how a head leaves a post, which the particle model's comparison plots
/// (`docs/particle-model.md`): `alpha`, the direction of the head's velocity, and `gamma`, the
/// direction of the post's tangent at the contact point, both as headings (rad from `+z`
/// toward `+x`). `normal` points out of the post at the contact. Of the two tangent
/// directions, `gamma` is the one the velocity runs along (`t . v >= 0`), so a head sliding
/// off along the surface has `alpha = gamma`.
pub fn leave_angles(velocity: DVec2, normal: DVec2) -> (f64, f64) {
    let mut tangent = normal.perp();
    if tangent.dot(velocity) < 0.0 {
        tangent = -tangent;
    }
    (
        libm::atan2(velocity.x, velocity.y),
        libm::atan2(tangent.x, tangent.y),
    )
}

/// The wave phase `eta = atan2(xdot, omega x)`, from the head's lateral offset `x` from its
/// mean path and its lateral velocity `xdot`. Unlike the velocity's direction, it fixes the
/// place in the cycle uniquely.
pub fn wave_phase(lateral: f64, lateral_velocity: f64, omega: f64) -> f64 {
    libm::atan2(lateral_velocity, omega * lateral)
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::f64::consts::{PI, TAU};

    /// A head path at 5 cm/s along heading `deg`, swinging 10 cm peak to peak every 40 cm.
    fn undulating(deg: f64, from: f64, to: f64) -> Vec<Sample> {
        let h = deg.to_radians();
        let dir = DVec2::new(h.sin(), h.cos());
        let n = ((to - from) * 100.0) as usize;
        (0..=n)
            .map(|i| {
                let t = from + i as f64 / 100.0;
                let s = 0.05 * t;
                (
                    t,
                    DVec2::new(0.3, -0.2) + dir * s + dir.perp() * 0.05 * (TAU * s / 0.4).sin(),
                )
            })
            .collect()
    }

    #[test]
    fn a_path_turned_by_20_degrees_reads_as_20() {
        // Three undulations and a bit, starting at an arbitrary phase; the rough direction is
        // off by 15 degrees.
        let path = undulating(20.0, 1.3, 1.3 + 3.3 * 8.0);
        let rough = DVec2::new(5f64.to_radians().sin(), 5f64.to_radians().cos());
        let heading = heading_from_extrema(&path, rough).expect("enough extrema");
        assert!(
            (heading.to_degrees() - 20.0).abs() < 0.05,
            "{}",
            heading.to_degrees()
        );
        let path = undulating(-35.0, 0.0, 30.0);
        let heading = heading_from_extrema(&path, DVec2::Y).expect("enough extrema");
        assert!(
            (heading.to_degrees() + 35.0).abs() < 0.05,
            "{}",
            heading.to_degrees()
        );
    }

    #[test]
    fn turning_points_alternate_and_sit_on_the_extrema() {
        let path = undulating(0.0, 0.0, 32.0);
        let (maxima, minima) = turning_points(&path, DVec2::Y);
        // The lateral offset is -0.05 * sin(...) about x = 0.3 for heading 0: extrema at
        // x = 0.25 and 0.35.
        assert!(
            maxima.len() >= 3 && minima.len() >= 3,
            "{maxima:?} {minima:?}"
        );
        for p in maxima.iter().chain(&minima) {
            assert!(((p.x - 0.3).abs() - 0.05).abs() < 1e-4, "{p:?}");
        }
    }

    #[test]
    fn a_straight_path_has_no_heading_from_extrema() {
        let path: Vec<Sample> = (0..100)
            .map(|i| (i as f64, DVec2::new(0.0, i as f64)))
            .collect();
        assert_eq!(heading_from_extrema(&path, DVec2::Y), None);
    }

    #[test]
    fn a_constructed_contact_window_gives_its_duration() {
        let dt = 0.01;
        let times: Vec<f64> = (1..=100).map(|i| i as f64 * dt).collect();
        // Touching in the steps ending at 0.21 ..= 0.50 and 0.71 ..= 0.75.
        let touching: Vec<bool> = times
            .iter()
            .map(|t| (0.205..0.505).contains(t) || (0.705..0.755).contains(t))
            .collect();
        let w = windows(&times, &touching, dt);
        assert_eq!(w.len(), 2);
        assert!((w[0].duration() - 0.30).abs() < 1e-9, "{w:?}");
        assert!((w[1].duration() - 0.05).abs() < 1e-9, "{w:?}");
        // A window still open at the end is closed there.
        let w = windows(&times, &vec![true; times.len()], dt);
        assert!((w[0].duration() - 1.0).abs() < 1e-9, "{w:?}");
    }

    #[test]
    fn phi_is_minus_half_pi_at_the_leading_point_and_reflects() {
        let post = DVec2::new(0.1, 0.0);
        let leading = impact_location(post + DVec2::new(0.0, -0.0225), post);
        assert!((leading + std::f64::consts::FRAC_PI_2).abs() < 1e-12);
        // A left-side hit 30 degrees from the leading point reflects onto the right side.
        let left = -std::f64::consts::FRAC_PI_2 - 30f64.to_radians();
        let right = -std::f64::consts::FRAC_PI_2 + 30f64.to_radians();
        assert!((reflect_phi(left) - right).abs() < 1e-12);
        assert!((reflect_phi(right) - right).abs() < 1e-12);
    }

    #[test]
    fn a_mirrored_state_reflects_onto_the_original() {
        let (eta, phi) = (0.7, -1.2);
        // The mirror image: x -> -x negates the offset and velocity, and sends phi to pi - phi.
        let (x, xdot, omega) = (0.03, -0.02, 0.9);
        let mirrored_eta = wave_phase(-x, -xdot, omega);
        assert!((wrap(mirrored_eta - wave_phase(x, xdot, omega) - PI)).abs() < 1e-12);
        let (e, p) = reflect_state(wrap(eta + PI), wrap(PI - phi));
        assert!((e - eta).abs() < 1e-12 && (p - phi).abs() < 1e-12);
        assert_eq!(reflect_state(eta, phi), (eta, phi));
    }

    #[test]
    fn a_head_sliding_along_the_surface_leaves_at_alpha_equal_gamma() {
        // On the post's +x side, sliding toward +z.
        let (alpha, gamma) = leave_angles(DVec2::new(0.0, 0.05), DVec2::X);
        assert!(alpha.abs() < 1e-12 && gamma.abs() < 1e-12);
        // Leaving 20 degrees outward of the tangent.
        let v = DVec2::new(20f64.to_radians().sin(), 20f64.to_radians().cos());
        let (alpha, gamma) = leave_angles(v, DVec2::X);
        assert!((alpha - 20f64.to_radians()).abs() < 1e-12 && gamma.abs() < 1e-12);
    }

    #[test]
    fn eta_fixes_the_place_in_the_cycle() {
        let omega = 0.94;
        // x = A cos(omega t): at t = 0, eta = 0; a quarter period later, eta = -pi/2.
        assert!(wave_phase(0.05, 0.0, omega).abs() < 1e-12);
        let quarter = wave_phase(0.0, -0.05 * omega, omega);
        assert!((quarter + std::f64::consts::FRAC_PI_2).abs() < 1e-12);
    }
}
