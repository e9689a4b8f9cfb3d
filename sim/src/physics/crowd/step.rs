//! The step of several robots of the ideal engine on one floor, meeting each other: each robot is the
//! three degrees of freedom of [`IdealBody`], and where two come within reach, one step solves
//! them together: both momentum balances, each robot's post rows, and a normal (and, with
//! friction, a tangent) row per contact between them, whose impulse acts on both robots, equal
//! and opposite at one point, so that what one robot loses in momentum the other gains. A
//! robot within reach of no other steps alone, exactly as it would on its own.

use crate::physics::contacts::MARGIN;
use crate::physics::ideal::rows::{Row, Solution, contact_rows};
use crate::physics::ideal::{IdealBody, PASSES, Scratch, cap_damping};
use crate::physics::meet::{self, Meet, Placed};
use crate::physics::pgs::{RowLaw, project};
use crate::physics::shape::perp;
use crate::physics::sym3::Sym3;
use crate::world::vector::distance;
use glam::{DVec2, DVec3};

/// How far (m) beyond their reaches two robots' head segments may be and still be searched
/// for contacts: more than either moves in a step.
pub(super) const SLACK: f64 = 0.05;

/// Above this many robots, those within reach of each other are found through a grid.
const GRID_ABOVE: usize = 8;

/// The force between two robots over the last step, at one contact.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Meeting {
    /// One robot, the lower index of the two.
    pub a: usize,
    /// Its segment, 0 at the head.
    pub segment_a: usize,
    /// The other robot.
    pub b: usize,
    /// Its segment.
    pub segment_b: usize,
    /// Force on robot `a`, N `(x, z)`; robot `b` feels its opposite.
    pub force: DVec2,
    /// Where it acts, m.
    pub point: DVec2,
    /// The two segments' surface separation in the pose the step's solve assumed, m:
    /// negative where they overlap.
    pub separation: f64,
}

/// The robots, and the contacts between them the last step solved.
pub(crate) struct IdealCrowd {
    pub(crate) bodies: Vec<IdealBody>,
    meetings: Vec<Meeting>,
    /// On a periodic floor, its period (m) in `x` and `z`: a robot whose head segment leaves
    /// the square of that side about the origin comes back in across it, and robots meet
    /// across its edges.
    period: Option<f64>,
    /// Per robot, how far it has been moved back into the square, m.
    pub(crate) wraps: Vec<DVec2>,
}

/// One robot's part of a step solved together: its solve's inputs.
struct Member<'a> {
    body: &'a IdealBody,
    scratch: &'a Scratch,
}

/// A contact row on one or two robots: its velocity is the sum over its parts of
/// `g . qdot` of that robot, plus `e`.
struct Joint {
    parts: [(usize, DVec3); 2],
    /// How many of `parts` it has.
    count: usize,
    e: f64,
    law: RowLaw,
}

impl Joint {
    fn parts(&self) -> &[(usize, DVec3)] {
        &self.parts[..self.count]
    }
}

impl IdealCrowd {
    /// The robots `bodies`, of one configuration but for each one's own gait and body: they
    /// meet each other under its contact law and friction, as they meet posts.
    pub(crate) fn new(bodies: Vec<IdealBody>, period: Option<f64>) -> Self {
        let wraps = vec![DVec2::ZERO; bodies.len()];
        let mut crowd = Self {
            bodies,
            meetings: Vec::new(),
            period,
            wraps,
        };
        // A start outside a periodic floor's square starts in it.
        crowd.wrap();
        crowd
    }

    /// What to add to robot `b`'s positions to bring it to its image nearest robot `a` (zero
    /// off a periodic floor).
    fn image(&self, a: usize, b: usize) -> DVec2 {
        let Some(p) = self.period else {
            return DVec2::ZERO;
        };
        let d = self.bodies[b].centres[0] - self.bodies[a].centres[0];
        -p * DVec2::new((d.x / p).round(), (d.y / p).round())
    }

    /// On a periodic floor, moves each robot whose head segment has left the square back
    /// into it.
    fn wrap(&mut self) {
        let Some(p) = self.period else {
            return;
        };
        for (body, wrapped) in self.bodies.iter_mut().zip(&mut self.wraps) {
            let c = body.centres[0];
            let by = -p * DVec2::new(((c.x + p / 2.0) / p).floor(), ((c.y + p / 2.0) / p).floor());
            if by != DVec2::ZERO {
                body.centres.iter_mut().for_each(|c| *c += by);
                *wrapped += by;
            }
        }
    }

    /// The forces between robots over the last step.
    pub(crate) fn meetings(&self) -> &[Meeting] {
        &self.meetings
    }

    /// Forgets the last step's contacts between robots (a state taken up has none).
    pub(crate) fn forget_meetings(&mut self) {
        self.meetings.clear();
    }

    /// Advances every robot by `dt`.
    pub(crate) fn advance(&mut self, dt: f64) {
        let pairs = self.pairs_within_reach();
        let mut together = vec![false; self.bodies.len()];
        for &(a, b) in &pairs {
            together[a] = true;
            together[b] = true;
        }
        self.meetings.clear();
        for (body, _) in self.bodies.iter_mut().zip(&together).filter(|(_, t)| !**t) {
            body.advance(dt);
        }
        // Each group of robots linked by pairs within reach is solved on its own, so that a
        // solve's rows are those of one group, however many robots the crowd has.
        for (members, group) in groups(self.bodies.len(), &pairs) {
            self.advance_together(&members, &group, dt);
        }
        self.wrap();
    }

    /// The pairs of robots (`a < b`) with a segment each within their reaches, and the slack,
    /// of each other: the only ones that may touch within the step. (The head segments are
    /// looked at first: farther apart than both bodies reach, no segments can be near.) In
    /// order of `a`, then `b`; above [`GRID_ABOVE`] robots through a uniform grid, so that the
    /// search costs O(N), not O(N^2).
    pub(super) fn pairs_within_reach(&self) -> Vec<(usize, usize)> {
        let near = |a: usize, b: usize| {
            let (ra, rb) = (&self.bodies[a], &self.bodies[b]);
            let shift = self.image(a, b);
            let reach = ra.search.reach + rb.search.reach + MARGIN + SLACK;
            distance(ra.centres[0], rb.centres[0] + shift) <= reach && segments_near(ra, rb, shift)
        };
        let n = self.bodies.len();
        // Cells as wide as the farthest two robots can reach: a pair within reach is in one
        // cell or two neighbouring ones. On a periodic floor, a whole number of them across
        // it, wrapping round.
        let widest = self
            .bodies
            .iter()
            .map(|b| b.search.reach)
            .fold(0.0, f64::max);
        let reach = 2.0 * widest + MARGIN + SLACK;
        let (cell, across) = match self.period {
            Some(p) => {
                let across = (p / reach).floor();
                (p / across.max(1.0), Some(across as i64))
            }
            None => (reach, None),
        };
        let mut pairs = Vec::new();
        if n <= GRID_ABOVE || across.is_some_and(|m| m < 3) {
            for a in 0..n {
                pairs.extend((a + 1..n).filter(|&b| near(a, b)).map(|b| (a, b)));
            }
            return pairs;
        }
        let half = self.period.map_or(0.0, |p| p / 2.0);
        let wrapped = |k: i64| across.map_or(k, |m| k.rem_euclid(m));
        let key = |r: usize| {
            let c = (self.bodies[r].centres[0] + DVec2::splat(half)) / cell;
            (wrapped(c.x.floor() as i64), wrapped(c.y.floor() as i64))
        };
        let mut binned: Vec<((i64, i64), usize)> = (0..n).map(|r| (key(r), r)).collect();
        binned.sort_unstable();
        for a in 0..n {
            let (x, z) = key(a);
            for dx in -1..=1 {
                for dz in -1..=1 {
                    let at = (wrapped(x + dx), wrapped(z + dz));
                    let from = binned.partition_point(|&(k, _)| k < at);
                    for &(_, b) in binned[from..].iter().take_while(|&&(k, _)| k == at) {
                        if b > a && near(a, b) {
                            pairs.push((a, b));
                        }
                    }
                }
            }
        }
        pairs.sort_unstable();
        pairs
    }

    /// Steps robots `members` (in order) together, searching the robot pairs `pairs` for
    /// contacts.
    fn advance_together(&mut self, members: &[usize], pairs: &[(usize, usize)], dt: f64) {
        let mut scratches: Vec<Scratch> = members
            .iter()
            .map(|&r| std::mem::take(&mut self.bodies[r].scratch))
            .collect();
        let t1: Vec<f64> = members.iter().map(|&r| self.bodies[r].time + dt).collect();
        for (j, &r) in members.iter().enumerate() {
            self.bodies[r].begin_step(t1[j], &mut scratches[j]);
        }
        let slot = |r: usize| members.binary_search(&r).ok();
        let mut guesses: Vec<(DVec2, f64)> = members
            .iter()
            .map(|&r| (self.bodies[r].velocities[0], self.bodies[r].spins[0]))
            .collect();
        let mut meets = Vec::new();
        let mut pass = 0;
        let (solutions, impulses) = loop {
            for (j, &r) in members.iter().enumerate() {
                self.bodies[r].place(guesses[j], dt, &mut scratches[j]);
                let s = &mut scratches[j];
                s.damping.clear();
                s.damping.extend_from_slice(&s.base);
            }
            meets.clear();
            for &(a, b) in pairs {
                let (ja, jb) = (slot(a).unwrap_or(0), slot(b).unwrap_or(0));
                // Robot b at its image nearest robot a (itself, off a periodic floor).
                let shift = self.image(a, b);
                let mut image = None;
                if shift != DVec2::ZERO {
                    let mut k = scratches[jb].k.clone();
                    k.centres.iter_mut().for_each(|c| *c += shift);
                    image = Some(k);
                }
                let placed = |r: usize, k| Placed {
                    shapes: &self.bodies[r].shapes,
                    k,
                    bounds: &self.bodies[r].search.bounds,
                };
                let from = meets.len();
                meet::meets(
                    (a, &placed(a, &scratches[ja].k)),
                    (b, &placed(b, image.as_ref().unwrap_or(&scratches[jb].k))),
                    &mut meets,
                );
                meets[from..].iter_mut().for_each(|m| m.shift_b = shift);
            }
            let mut solved = self.solve_together(members, &scratches, &meets, &slot, dt);
            for _ in 0..3 {
                let mut changed = false;
                for (j, &r) in members.iter().enumerate() {
                    let s = &mut scratches[j];
                    changed |=
                        cap_damping(&self.bodies[r].shapes, &s.k, &mut s.damping, &solved.0[j]);
                }
                if !changed {
                    break;
                }
                solved = self.solve_together(members, &scratches, &meets, &slot, dt);
            }
            pass += 1;
            if pass == PASSES {
                break solved;
            }
            guesses = solved.0.iter().map(Solution::head_velocity).collect();
        };
        for (j, &r) in members.iter().enumerate() {
            let body = &mut self.bodies[r];
            body.finish_step(&solutions[j], guesses[j], t1[j], dt, &scratches[j]);
            body.scratch = std::mem::take(&mut scratches[j]);
        }
        self.meetings.extend(
            meets
                .iter()
                .zip(impulses)
                .filter(|(_, j)| j.x != 0.0 || j.y != 0.0)
                .map(|(m, j)| Meeting {
                    a: m.a,
                    segment_a: m.segment_a,
                    b: m.b,
                    segment_b: m.segment_b,
                    force: (m.normal * j.x + perp(m.normal) * j.y) / dt,
                    point: m.point,
                    separation: m.separation,
                }),
        );
    }

    /// One solve of robots `members` together, each by its `scratches` entry, with the
    /// contacts `meets` between them (`slot` gives a robot's place in `members`): each
    /// member's solution, and each meet's (normal, tangent) impulse.
    fn solve_together(
        &self,
        members: &[usize],
        scratches: &[Scratch],
        meets: &[Meet],
        slot: &dyn Fn(usize) -> Option<usize>,
        dt: f64,
    ) -> (Vec<Solution>, Vec<DVec2>) {
        let law = &self.bodies[members[0]].law;
        let team: Vec<Member> = members
            .iter()
            .zip(scratches)
            .map(|(&r, scratch)| Member {
                body: &self.bodies[r],
                scratch,
            })
            .collect();
        let systems: Vec<(Sym3, DVec3)> = team
            .iter()
            .map(|m| {
                let (a, b) = m.body.momentum_system(&m.scratch.k, &m.scratch.damping, dt);
                let free = a.solve(b);
                (a, free)
            })
            .collect();
        // Each member's post rows, then two rows (or one) per meet.
        let mut joints = Vec::new();
        let mut post_rows: Vec<Vec<Row>> = Vec::new();
        for (j, m) in team.iter().enumerate() {
            let rows = contact_rows(law, &m.scratch.k, &m.scratch.touches, dt);
            let offset = joints.len();
            joints.extend(rows.iter().map(|row| Joint {
                parts: [(j, row.g), (j, DVec3::ZERO)],
                count: 1,
                e: row.e,
                law: RowLaw {
                    friction: row.law.friction.map(|(n, mu)| (n + offset, mu)),
                    ..row.law
                },
            }));
            post_rows.push(rows);
        }
        let first_meet_row = joints.len();
        for meet in meets {
            let (ja, jb) = (slot(meet.a).unwrap_or(0), slot(meet.b).unwrap_or(0));
            let normal_row = joints.len();
            let mut push = |dirn: DVec2, law: RowLaw| {
                let (ga, ea) = row_on(&team[ja], meet.segment_a, meet.point, dirn);
                // On robot b's own positions, not its image's.
                let (gb, eb) = row_on(&team[jb], meet.segment_b, meet.point - meet.shift_b, dirn);
                joints.push(Joint {
                    parts: [(ja, ga), (jb, -gb)],
                    count: 2,
                    e: ea - eb,
                    law,
                });
            };
            push(meet.normal, law.normal(meet.separation, dt));
            if let Some(tangent) = law.tangent(normal_row) {
                push(perp(meet.normal), tangent);
            }
        }
        let lambda = project_joints(&joints, &systems);
        let mut qdots: Vec<DVec3> = systems.iter().map(|(_, free)| *free).collect();
        for (joint, l) in joints.iter().zip(&lambda) {
            for &(j, g) in joint.parts() {
                qdots[j] += systems[j].0.solve(g) * *l;
            }
        }
        let mut at = 0;
        let solutions = team
            .iter()
            .enumerate()
            .map(|(j, m)| {
                let mut impulses = vec![DVec2::ZERO; m.scratch.touches.len()];
                for row in &post_rows[j] {
                    let slot = &mut impulses[row.touch];
                    if row.tangent {
                        slot.y = lambda[at];
                    } else {
                        slot.x = lambda[at];
                    }
                    at += 1;
                }
                Solution {
                    qdot: qdots[j],
                    impulses,
                    posts: Vec::new(),
                }
            })
            .collect();
        let per_meet = if law.friction > 0.0 { 2 } else { 1 };
        let impulses = (0..meets.len())
            .map(|c| {
                let row = first_meet_row + c * per_meet;
                let tangent = if per_meet == 2 { lambda[row + 1] } else { 0.0 };
                DVec2::new(lambda[row], tangent)
            })
            .collect();
        (solutions, impulses)
    }
}

/// A group of robots linked by pairs within reach: its robots, and its pairs.
type Group = (Vec<usize>, Vec<(usize, usize)>);

/// The groups of robots (of `n`) that `pairs` link, each with its robots in order and its
/// pairs in order, the groups in order of their first robot; robots in no pair are in none.
fn groups(n: usize, pairs: &[(usize, usize)]) -> Vec<Group> {
    let mut root: Vec<usize> = (0..n).collect();
    fn find(root: &mut [usize], mut r: usize) -> usize {
        while root[r] != r {
            root[r] = root[root[r]];
            r = root[r];
        }
        r
    }
    for &(a, b) in pairs {
        let (ra, rb) = (find(&mut root, a), find(&mut root, b));
        root[ra.max(rb)] = ra.min(rb);
    }
    // Per group: its root, robots and pairs.
    let mut out: Vec<(usize, Group)> = Vec::new();
    let mut slot: Vec<Option<usize>> = vec![None; n];
    for &(a, b) in pairs {
        let r = find(&mut root, a);
        let at = *slot[r].get_or_insert_with(|| {
            out.push((r, (Vec::new(), Vec::new())));
            out.len() - 1
        });
        let (members, group) = &mut out[at].1;
        members.extend([a, b]);
        group.push((a, b));
    }
    out.sort_by_key(|(r, _)| *r);
    out.into_iter()
        .map(|(_, (mut members, group))| {
            members.sort_unstable();
            members.dedup();
            (members, group)
        })
        .collect()
}

/// The row of direction `dirn` at `point` on segment `s` of member `m`: `g` (its velocity is
/// `g . qdot + e`) and `e`, the shape's own velocity there.
fn row_on(m: &Member, s: usize, point: DVec2, dirn: DVec2) -> (DVec3, f64) {
    let k = &m.scratch.k;
    let arm = point - k.centres[0];
    let shape_velocity = k.velocities[s] + perp(point - k.centres[s]) * k.spins[s];
    (
        DVec3::new(dirn.x, dirn.y, perp(arm).dot(dirn)),
        dirn.dot(shape_velocity),
    )
}

/// The joints' impulses by projected Gauss-Seidel: their Delassus operator over every
/// member's momentum balance (`systems`: each member's matrix and free velocity).
fn project_joints(joints: &[Joint], systems: &[(Sym3, DVec3)]) -> Vec<f64> {
    let inverse: Vec<Vec<DVec3>> = joints
        .iter()
        .map(|joint| {
            joint
                .parts()
                .iter()
                .map(|&(j, g)| systems[j].0.solve(g))
                .collect()
        })
        .collect();
    let m = joints.len();
    let mut w = vec![0.0; m * m];
    for (i, ji) in joints.iter().enumerate() {
        for (j, jj) in joints.iter().enumerate() {
            let mut sum = 0.0;
            for &(mi, g) in ji.parts() {
                for (&(mj, _), inv) in jj.parts().iter().zip(&inverse[j]) {
                    if mi == mj {
                        sum += g.dot(*inv);
                    }
                }
            }
            w[i * m + j] = sum;
        }
    }
    let free_v: Vec<f64> = joints
        .iter()
        .map(|joint| {
            joint
                .parts()
                .iter()
                .map(|&(j, g)| g.dot(systems[j].1))
                .sum::<f64>()
                + joint.e
        })
        .collect();
    let mut lambda = Vec::new();
    project(&w, &free_v, |i| joints[i].law, &mut lambda);
    lambda
}

/// Whether some segment of `a` and some segment of `b` (moved by `shift`) are within their
/// bounds, [`MARGIN`] and [`SLACK`] of each other. No centre of `b`'s is farther from its
/// head segment's than `b` reaches, so a segment of `a` farther from that than it, `b`'s
/// reach and `b`'s largest bound is near none of `b`'s.
fn segments_near(a: &IdealBody, b: &IdealBody, shift: DVec2) -> bool {
    let head = b.centres[0] + shift;
    let largest = b.search.bounds.iter().copied().fold(0.0, f64::max);
    (a.centres.iter().zip(&a.search.bounds)).any(|(&c, &r)| {
        let within = |d: DVec2, s: f64| {
            let reach = r + s + MARGIN + SLACK;
            (c - d).length_squared() <= reach * reach
        };
        within(head, b.search.reach + largest)
            && (b.centres.iter().zip(&b.search.bounds)).any(|(&d, &s)| within(d + shift, s))
    })
}
