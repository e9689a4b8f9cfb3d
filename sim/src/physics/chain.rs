//! The compliant engine's geometry: the chain placed by its coordinates (the head segment's
//! centre and axis angle, and the twelve joint angles), the rows that turn a point's velocity
//! into the generalised velocities, and the contacts between segments that are not neighbours.
//!
//! The generalised velocity is `u = (V_x, V_z, Omega, zetadot_1 .. zetadot_N)`: the head
//! segment's centre velocity and spin, then the joints' rates. Joint `j` turns segments `j`
//! and behind about its own point `p_j`, so a material point `x` on segment `s` moves at
//! `V + Omega perp(x - c_0) + sum_{j <= s} zetadot_j perp(x - p_j)`, and segment `s` spins at
//! `Omega + sum_{j <= s} zetadot_j`.

use super::contacts::MARGIN;
use super::dense::Dense;
use super::shape::{Kinematics, dir, perp};
use super::sym3::outer;
use crate::body::Segment;
use crate::world::vector::length;
use glam::{DMat2, DVec2};

/// Where the chain is: every segment's centre and axis, and every joint's point.
#[derive(Default)]
pub(crate) struct Placed {
    /// Centres and axes (the velocities and spins are filled by whoever knows `u`).
    pub(crate) k: Kinematics,
    /// `joints[j - 1]` is joint `j`'s point, between segments `j - 1` and `j`.
    pub(crate) joints: Vec<DVec2>,
}

impl Placed {
    /// Places `shapes` with the head segment's centre at `origin`, its axis at `angle` (from
    /// `+x`) and the joints at `zeta` (joint 1 first). The velocities and spins are cleared.
    pub(crate) fn place(&mut self, shapes: &[Segment], origin: DVec2, angle: f64, zeta: &[f64]) {
        let k = &mut self.k;
        k.centres.clear();
        k.axes.clear();
        k.velocities.clear();
        k.spins.clear();
        self.joints.clear();
        let (mut c, mut a) = (origin, angle);
        let mut d = dir(a);
        k.centres.push(c);
        k.axes.push(d);
        for (i, &z) in zeta.iter().enumerate() {
            let joint = c - d * (shapes[i].span / 2.0);
            a += z;
            d = dir(a);
            c = joint - d * (shapes[i + 1].span / 2.0);
            self.joints.push(joint);
            k.centres.push(c);
            k.axes.push(d);
        }
    }

    /// The row `g` with `g . u` the velocity along `direction` of the point `x` on segment
    /// `s`, written into `g` (as long as `u`, zeroed here).
    pub(crate) fn point_row(&self, s: usize, x: DVec2, direction: DVec2, g: &mut [f64]) {
        g.fill(0.0);
        self.add_point_row(s, x, direction, 1.0, g);
    }

    /// Adds `sign` times [`Self::point_row`] to `g`.
    pub(crate) fn add_point_row(
        &self,
        s: usize,
        x: DVec2,
        direction: DVec2,
        sign: f64,
        g: &mut [f64],
    ) {
        g[0] += sign * direction.x;
        g[1] += sign * direction.y;
        g[2] += sign * (x - self.k.centres[0]).perp_dot(direction);
        for j in 1..=s {
            g[2 + j] += sign * (x - self.joints[j - 1]).perp_dot(direction);
        }
    }

    /// Fills the velocities and spins of every segment for the generalised velocity `u`.
    pub(crate) fn set_velocities(&mut self, u: &[f64]) {
        let k = &mut self.k;
        k.velocities.clear();
        k.spins.clear();
        let head = DVec2::new(u[0], u[1]);
        for (s, &c) in k.centres.iter().enumerate() {
            // perp is linear: sum the lever arms first.
            let mut arm = (c - k.centres[0]) * u[2];
            let mut spin = u[2];
            for j in 1..=s {
                arm += (c - self.joints[j - 1]) * u[2 + j];
                spin += u[2 + j];
            }
            k.velocities.push(head + perp(arm));
            k.spins.push(spin);
        }
    }
}

/// Sums over the segments from one on to the tail, of what the generalised mass matrix and the
/// momentum need ([`Placed::assemble`]).
#[derive(Clone, Copy)]
pub(crate) struct Sums {
    /// Of `K_s`: the segment's mass plus `dt` times its ground damping, world frame (the
    /// mass taken at the centre `c_s`, the damping at the wheels; below, `c_s` stands for
    /// whichever point each part acts at).
    k: DMat2,
    /// Of `K_s R` and `K_s R c_s`, with `R` the quarter turn.
    n: DMat2,
    z: DVec2,
    /// Of `K'_s = R^T K_s R`, `K'_s c_s`, and `c_s . K'_s c_s + I_s`.
    y: DMat2,
    x: DVec2,
    w: f64,
    /// Of the momentum before the step, `m_s v_s`, and its moment about the origin plus
    /// the spin's, `was_s x m_s v_s + I_s omega_s`.
    g: DVec2,
    h: f64,
}

impl Sums {
    /// Nothing summed. (glam's default matrix is the identity, not zero.)
    const ZERO: Sums = Sums {
        k: DMat2::ZERO,
        n: DMat2::ZERO,
        z: DVec2::ZERO,
        y: DMat2::ZERO,
        x: DVec2::ZERO,
        w: 0.0,
        g: DVec2::ZERO,
        h: 0.0,
    };
}

impl Placed {
    /// The generalised mass matrix `sum_s J_s^T diag(K_s, I_s) J_s` of the chain placed here,
    /// with `K_s` the mass plus `dt` times the ground `damping` of segment `s` (per segment,
    /// along its axis and its axle), into `a` (lower triangle, zeroed first); and the
    /// momentum of the chain `before` (centres, velocities and spins where the step began),
    /// taken about this placement's pivots, into `b`.
    ///
    /// Joint `j` turns segments `j` on about `p_j`, so every entry is a sum over a tail of the
    /// chain: with suffix sums the matrix costs `O(n^2)`, not `O(n^3)`.
    #[allow(clippy::too_many_arguments)]
    pub(crate) fn assemble(
        &self,
        shapes: &[Segment],
        damping: &[(DVec2, DVec2)],
        dt: f64,
        before: &Kinematics,
        sums: &mut Vec<Sums>,
        a: &mut Dense,
        b: &mut Vec<f64>,
    ) {
        let count = shapes.len();
        let n = count + 2;
        let quarter = DMat2::from_cols(DVec2::Y, DVec2::NEG_X);
        sums.clear();
        sums.resize(count + 1, Sums::ZERO);
        for s in (0..count).rev() {
            let (axis, side, c) = (self.k.axes[s], perp(self.k.axes[s]), self.k.centres[s]);
            let d = damping[s].0;
            let m = shapes[s].mass;
            let mass = DMat2::from_diagonal(DVec2::splat(m));
            let (along, across) = (outer(axis, axis), outer(side, side));
            let ground = (along * d.x + across * d.y) * dt;
            // R^T K R turns the axis onto minus the side: the dampings change places.
            let ground_p = (across * d.x + along * d.y) * dt;
            let k = mass + ground;
            let kp = mass + ground_p;
            let kr = k * quarter;
            // The mass acts at the centre `c` and the ground's damping at the wheels `w`: the
            // sums take both at `c`, and these terms carry the damping to `w` (exactly zero
            // where the two coincide, so they are not worked out there, and the bits are then
            // the centre's).
            let (moved_z, moved_x, moved_w) = if shapes[s].wheel == 0.0 {
                (DVec2::ZERO, DVec2::ZERO, 0.0)
            } else {
                let w = c + axis * shapes[s].wheel;
                let gr = ground * quarter;
                (
                    gr * w - gr * c,
                    ground_p * w - ground_p * c,
                    w.dot(ground_p * w) - c.dot(ground_p * c),
                )
            };
            let mv = before.velocities[s] * m;
            let inertia = shapes[s].inertia;
            let next = sums[s + 1];
            sums[s] = Sums {
                k: next.k + k,
                n: next.n + kr,
                z: next.z + kr * c + moved_z,
                y: next.y + kp,
                x: next.x + kp * c + moved_x,
                w: next.w + c.dot(kp * c) + moved_w + inertia,
                g: next.g + mv,
                h: next.h + before.centres[s].perp_dot(mv) + inertia * before.spins[s],
            };
        }
        a.zero(n);
        b.clear();
        b.resize(n, 0.0);
        let all = sums[0];
        a.add(0, 0, all.k.x_axis.x);
        a.add(1, 0, all.k.x_axis.y);
        a.add(1, 1, all.k.y_axis.y);
        (b[0], b[1]) = (all.g.x, all.g.y);
        // Row p >= 2 turns segments from `first` on about `pivot(p)`.
        let pivot = |p: usize| {
            if p == 2 {
                self.k.centres[0]
            } else {
                self.joints[p - 3]
            }
        };
        for (p, slot) in b.iter_mut().enumerate().skip(2) {
            let t = sums[p - 2];
            let pp = pivot(p);
            let lin = t.z - t.n * pp;
            a.add(p, 0, lin.x);
            a.add(p, 1, lin.y);
            let tail = t.x.dot(pp);
            let ypp = t.y * pp;
            for q in 2..=p {
                let pq = pivot(q);
                a.add(p, q, t.w - tail - pq.dot(t.x) + pq.dot(ypp));
            }
            *slot = t.h - pp.perp_dot(t.g);
        }
    }
}

/// A contact between two segments that are not neighbours: `front` is the one nearer the
/// head. The normal points from `back` toward `front`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct SelfTouch {
    pub(crate) front: usize,
    pub(crate) back: usize,
    /// The middle of the gap between the two surfaces, m.
    pub(crate) point: DVec2,
    pub(crate) normal: DVec2,
    /// Surface separation, m: negative when they overlap.
    pub(crate) separation: f64,
}

/// The capsule each segment is for self-contact: its axis over the span less the body's half
/// width at each end, with that radius, so the capsule covers the span.
fn capsule(shape: &Segment, k: &Kinematics, s: usize) -> (DVec2, DVec2) {
    let reach = (shape.span / 2.0 - shape.half_width).max(0.0);
    (
        k.centres[s] + k.axes[s] * reach,
        k.centres[s] - k.axes[s] * reach,
    )
}

/// The contacts within [`MARGIN`] between segments two or more apart, in `(front, back)`
/// order, into `out` (cleared first).
pub(crate) fn self_touches(shapes: &[Segment], k: &Kinematics, out: &mut Vec<SelfTouch>) {
    out.clear();
    for a in 0..shapes.len() {
        for b in a + 2..shapes.len() {
            let (sa, sb) = (&shapes[a], &shapes[b]);
            let radii = sa.half_width + sb.half_width;
            let reach = (sa.span + sb.span) / 2.0 + radii + MARGIN;
            if (k.centres[a] - k.centres[b]).length_squared() > reach * reach {
                continue;
            }
            let (p1, q1) = capsule(sa, k, a);
            let (p2, q2) = capsule(sb, k, b);
            let (ca, cb) = closest_points(p1, q1, p2, q2);
            let gap = ca - cb;
            let d = length(gap);
            let separation = d - radii;
            if separation > MARGIN || d < 1e-12 {
                continue;
            }
            let normal = gap / d;
            out.push(SelfTouch {
                front: a,
                back: b,
                point: cb + normal * (sb.half_width + separation / 2.0),
                normal,
                separation,
            });
        }
    }
}

/// The closest points of the segments `p1 q1` and `p2 q2`.
pub(crate) fn closest_points(p1: DVec2, q1: DVec2, p2: DVec2, q2: DVec2) -> (DVec2, DVec2) {
    let (d1, d2, r) = (q1 - p1, q2 - p2, p1 - p2);
    let (a, e, f) = (d1.dot(d1), d2.dot(d2), d2.dot(r));
    let tiny = 1e-18;
    let (s, t) = if a <= tiny && e <= tiny {
        (0.0, 0.0)
    } else if a <= tiny {
        (0.0, (f / e).clamp(0.0, 1.0))
    } else {
        let c = d1.dot(r);
        if e <= tiny {
            ((-c / a).clamp(0.0, 1.0), 0.0)
        } else {
            let b = d1.dot(d2);
            let denom = a * e - b * b;
            let mut s = if denom > tiny {
                ((b * f - c * e) / denom).clamp(0.0, 1.0)
            } else {
                0.0
            };
            let mut t = (b * s + f) / e;
            if t < 0.0 {
                t = 0.0;
                s = (-c / a).clamp(0.0, 1.0);
            } else if t > 1.0 {
                t = 1.0;
                s = ((b - c) / a).clamp(0.0, 1.0);
            }
            (s, t)
        }
    };
    (p1 + d1 * s, p2 + d2 * t)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn closest_points_of_crossing_parallel_and_apart_segments() {
        let o = DVec2::ZERO;
        // Crossing: the same point.
        let (a, b) = closest_points(
            DVec2::new(-1.0, 0.0),
            DVec2::new(1.0, 0.0),
            DVec2::new(0.5, -1.0),
            DVec2::new(0.5, 1.0),
        );
        assert!((a - DVec2::new(0.5, 0.0)).length() < 1e-12 && (a - b).length() < 1e-12);
        // End to side.
        let (a, b) = closest_points(
            o,
            DVec2::new(1.0, 0.0),
            DVec2::new(2.0, 1.0),
            DVec2::new(2.0, -1.0),
        );
        assert!((a - DVec2::new(1.0, 0.0)).length() < 1e-12);
        assert!((b - DVec2::new(2.0, 0.0)).length() < 1e-12);
        // Parallel, offset by 0.3.
        let (a, b) = closest_points(
            o,
            DVec2::new(1.0, 0.0),
            DVec2::new(0.5, 0.3),
            DVec2::new(3.0, 0.3),
        );
        assert!(((a - b).length() - 0.3).abs() < 1e-12);
    }

    /// The suffix-sum assembly against the plain sum over segments of `J^T K J`, built from
    /// point rows.
    #[test]
    fn the_assembly_is_the_sum_over_segments() {
        let robot = crate::body::Robot::default();
        let shapes = robot.segments();
        let zeta: Vec<f64> = (0..robot.joints)
            .map(|j| 0.5 * (j as f64 * 0.9).sin())
            .collect();
        let mut placed = Placed::default();
        placed.place(&shapes, DVec2::new(0.3, 0.1), -0.7, &zeta);
        let mut before = Placed::default();
        before.place(&shapes, DVec2::new(0.29, 0.12), -0.69, &zeta);
        let u: Vec<f64> = (0..3 + robot.joints)
            .map(|i| 0.2 * (i as f64 * 0.4).sin())
            .collect();
        before.set_velocities(&u);
        let damping: Vec<(DVec2, DVec2)> = (0..shapes.len())
            .map(|s| {
                (
                    DVec2::new(0.5 + s as f64 * 0.1, 7.0 - s as f64 * 0.3),
                    DVec2::ONE,
                )
            })
            .collect();
        let dt = 0.01;
        let (mut a, mut b, mut sums) = (Dense::default(), Vec::new(), Vec::new());
        placed.assemble(&shapes, &damping, dt, &before.k, &mut sums, &mut a, &mut b);
        let n = u.len();
        let (mut want_a, mut want_b) = (vec![0.0; n * n], vec![0.0; n]);
        let (mut gx, mut gy) = (vec![0.0; n], vec![0.0; n]);
        for (s, shape) in shapes.iter().enumerate() {
            let c = placed.k.centres[s];
            placed.point_row(s, c, DVec2::X, &mut gx);
            placed.point_row(s, c, DVec2::Y, &mut gy);
            let (axis, side) = (placed.k.axes[s], perp(placed.k.axes[s]));
            let d = damping[s].0;
            let k = DMat2::from_diagonal(DVec2::splat(shape.mass))
                + (outer(axis, axis) * d.x + outer(side, side) * d.y) * dt;
            let spin = |p: usize| if p >= 2 && p <= 2 + s { 1.0 } else { 0.0 };
            for p in 0..n {
                let lp = DVec2::new(gx[p], gy[p]);
                for q in 0..n {
                    let lq = DVec2::new(gx[q], gy[q]);
                    want_a[p * n + q] += lp.dot(k * lq) + shape.inertia * spin(p) * spin(q);
                }
                // The momentum where the segment was, about this placement's pivots.
                let was = before.k.centres[s];
                let mv = before.k.velocities[s] * shape.mass;
                let arm = if p < 2 {
                    lp
                } else if p == 2 {
                    perp(was - placed.k.centres[0])
                } else if p - 2 <= s {
                    perp(was - placed.joints[p - 3])
                } else {
                    DVec2::ZERO
                };
                want_b[p] += arm.dot(mv) + shape.inertia * before.k.spins[s] * spin(p);
            }
        }
        for p in 0..n {
            for q in 0..=p {
                let got = a.a[p * n + q];
                let want = want_a[p * n + q];
                assert!(
                    (got - want).abs() < 1e-12 * (1.0 + want.abs()),
                    "A[{p}][{q}]: {got} against {want}"
                );
            }
            assert!(
                (b[p] - want_b[p]).abs() < 1e-12,
                "b[{p}]: {} against {}",
                b[p],
                want_b[p]
            );
        }
    }

    #[test]
    fn a_point_row_is_the_derivative_of_the_placement() {
        let robot = crate::body::Robot::default();
        let shapes = robot.segments();
        let zeta: Vec<f64> = (0..robot.joints)
            .map(|j| 0.4 * (j as f64 * 0.7).sin())
            .collect();
        let u: Vec<f64> = (0..3 + robot.joints)
            .map(|i| 0.3 * (i as f64 * 1.3).cos())
            .collect();
        let (origin, angle) = (DVec2::new(0.1, -0.2), 0.5);
        let mut placed = Placed::default();
        placed.place(&shapes, origin, angle, &zeta);
        placed.set_velocities(&u);
        // A point on the tail segment, 1 cm off its axis, and its velocity by finite difference.
        let s = robot.joints;
        let local = |p: &Placed| p.k.centres[s] + perp(p.k.axes[s]) * 0.01;
        let x = local(&placed);
        let h = 1e-7;
        let mut later = Placed::default();
        let zeta2: Vec<f64> = zeta.iter().zip(&u[3..]).map(|(z, r)| z + r * h).collect();
        later.place(
            &shapes,
            origin + DVec2::new(u[0], u[1]) * h,
            angle + u[2] * h,
            &zeta2,
        );
        let velocity = (local(&later) - x) / h;
        let mut g = vec![0.0; u.len()];
        for direction in [DVec2::X, DVec2::Y] {
            placed.point_row(s, x, direction, &mut g);
            let got: f64 = g.iter().zip(&u).map(|(a, b)| a * b).sum();
            assert!(
                (got - velocity.dot(direction)).abs() < 1e-6,
                "{got} against {velocity}"
            );
        }
        // The centre's velocity from set_velocities agrees too.
        let centre_v = (later.k.centres[s] - placed.k.centres[s]) / h;
        assert!((placed.k.velocities[s] - centre_v).length() < 1e-6);
        let spin = u[2] + u[3..].iter().sum::<f64>();
        assert!((placed.k.spins[s] - spin).abs() < 1e-12);
    }
}
