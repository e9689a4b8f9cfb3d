//! The ideal engine's contact law and rows, and their solve with the head's momentum balance: a
//! normal row per touch (and a tangent one with friction), each coupled to its post's motion
//! when posts yield ([`Yielding`]).

use crate::physics::contacts::Touch;
use crate::physics::pgs::{RowLaw, project};
use crate::physics::shape::{Kinematics, perp};
use crate::physics::sym3::Sym3;
use crate::physics::yielding::Yielding;
use glam::{DVec2, DVec3};

/// The contact law's settings.
#[derive(Clone, Copy, Debug)]
pub(crate) struct ContactLaw {
    /// Natural frequency, Hz.
    pub(crate) frequency: f64,
    /// Damping ratio.
    pub(crate) damping_ratio: f64,
    /// Coulomb coefficient between robot and posts.
    pub(crate) friction: f64,
}

/// What a step's solve gives.
pub(crate) struct Solution {
    /// The head's new velocity and spin.
    pub(crate) qdot: DVec3,
    /// Per touch: (normal, tangent) impulse.
    pub(crate) impulses: Vec<DVec2>,
    /// Per moving post ([`Yielding::moving`]): its velocity at the step's end.
    pub(crate) posts: Vec<DVec2>,
}

impl Solution {
    /// The head's new velocity and spin, apart.
    pub(crate) fn head_velocity(&self) -> (DVec2, f64) {
        (DVec2::new(self.qdot.x, self.qdot.y), self.qdot.z)
    }

    /// Segment `s`'s new velocity, in the shape `k`.
    pub(crate) fn velocity(&self, k: &Kinematics, s: usize) -> DVec2 {
        DVec2::new(self.qdot.x, self.qdot.y)
            + perp(k.centres[s] - k.centres[0]) * self.qdot.z
            + k.velocities[s]
    }
}

/// A contact row of the ideal engine: `g . qdot + e` is the row's velocity, less its post's
/// along `(g.x, g.y)` when the post moves.
pub(crate) struct Row {
    pub(crate) g: DVec3,
    pub(crate) e: f64,
    pub(crate) law: RowLaw,
    /// The touch it is a row of.
    pub(crate) touch: usize,
    /// Whether it is the touch's tangent (friction) row.
    pub(crate) tangent: bool,
}

impl Row {
    /// The row's direction on the floor: the normal, or the tangent.
    fn direction(&self) -> DVec2 {
        DVec2::new(self.g.x, self.g.y)
    }
}

/// The contact rows: a normal (and, with friction, a tangent) row per touch.
pub(crate) fn contact_rows(
    law: &ContactLaw,
    k: &Kinematics,
    touches: &[Touch],
    dt: f64,
) -> Vec<Row> {
    let mut rows = Vec::new();
    for (c, t) in touches.iter().enumerate() {
        let s = t.segment;
        let arm = t.point - k.centres[0];
        let local_arm = t.point - k.centres[s];
        let shape_velocity = k.velocities[s] + perp(local_arm) * k.spins[s];
        let normal_row = rows.len();
        let mut push = |dirn: DVec2, law: RowLaw, tangent: bool| {
            rows.push(Row {
                g: DVec3::new(dirn.x, dirn.y, perp(arm).dot(dirn)),
                e: dirn.dot(shape_velocity),
                law,
                touch: c,
                tangent,
            });
        };
        push(t.normal, law.normal(t.separation, dt), false);
        if let Some(tangent) = law.tangent(normal_row) {
            push(perp(t.normal), tangent, true);
        }
    }
    rows
}

impl ContactLaw {
    /// The law of a normal row at `separation` (m): speculative while apart (the step may
    /// close the gap, not more), the soft, damped law once they overlap.
    pub(crate) fn normal(&self, separation: f64, dt: f64) -> RowLaw {
        let omega = std::f64::consts::TAU * self.frequency;
        let a1 = 2.0 * self.damping_ratio + dt * omega;
        let a2 = dt * omega * a1;
        let (bias, soft) = if separation > 0.0 {
            (separation / dt, 0.0)
        } else {
            (omega / a1 * separation, 1.0 / a2)
        };
        RowLaw {
            bias,
            soft,
            friction: None,
        }
    }

    /// The law of the tangent row of normal row `normal_row`, if there is friction.
    pub(crate) fn tangent(&self, normal_row: usize) -> Option<RowLaw> {
        (self.friction > 0.0).then(|| RowLaw {
            friction: Some((normal_row, self.friction)),
            ..RowLaw::default()
        })
    }
}

/// The velocities the step gives with no contact: the head's `free`, and each moving post's.
pub(crate) fn without_contacts(
    free: DVec3,
    touches: usize,
    yielding: Option<&Yielding>,
) -> Solution {
    Solution {
        qdot: free,
        impulses: vec![DVec2::ZERO; touches],
        posts: yielding.map_or_else(Vec::new, |y| y.moving.iter().map(|m| m.free).collect()),
    }
}

/// Solves `rows` (of `touches`) for their impulses, given the head's momentum balance
/// `a qdot = a free` without them and the posts' motion: the new head velocity, each touch's
/// impulse and each moving post's velocity.
pub(crate) fn solve(
    a: &Sym3,
    free: DVec3,
    rows: &[Row],
    touches: &[Touch],
    yielding: Option<&Yielding>,
) -> Solution {
    // Delassus operator W = G A^-1 G^T, and the free velocities; a row on a moving post adds
    // that post's inverse effective mass along both rows' directions.
    let inv_g: Vec<DVec3> = rows.iter().map(|r| a.solve(r.g)).collect();
    let slots: Vec<Option<usize>> = rows
        .iter()
        .map(|r| yielding.and_then(|y| y.slot(touches[r.touch].post)))
        .collect();
    let m = rows.len();
    let mut w = vec![0.0; m * m];
    for i in 0..m {
        for j in 0..m {
            w[i * m + j] = rows[i].g.dot(inv_g[j]);
        }
    }
    let mut free_v: Vec<f64> = rows.iter().map(|r| r.g.dot(free) + r.e).collect();
    let mut solution = without_contacts(free, touches.len(), yielding);
    if let Some(y) = yielding {
        for i in 0..m {
            let Some(si) = slots[i] else { continue };
            let moving = &y.moving[si];
            free_v[i] -= rows[i].direction().dot(moving.free);
            for j in 0..m {
                if slots[j] == Some(si) {
                    w[i * m + j] += rows[i].direction().dot(rows[j].direction()) / moving.mass;
                }
            }
        }
    }
    let mut lambda = Vec::new();
    project(&w, &free_v, |i| rows[i].law, &mut lambda);
    for (i, row) in rows.iter().enumerate() {
        solution.qdot += inv_g[i] * lambda[i];
        if let (Some(s), Some(y)) = (slots[i], yielding) {
            solution.posts[s] -= row.direction() * (lambda[i] / y.moving[s].mass);
        }
        let slot = &mut solution.impulses[row.touch];
        if row.tangent {
            slot.y = lambda[i];
        } else {
            slot.x = lambda[i];
        }
    }
    solution
}
