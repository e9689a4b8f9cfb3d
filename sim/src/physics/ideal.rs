//! The snake with ideal servos: its shape follows the gait exactly, so the whole robot has
//! three degrees of freedom (the head segment's position and heading) and the solve is 3 x 3.
//!
//! Every segment's velocity is linear in the head's velocity `qdot = (V, Omega)`:
//! `v_i = V + Omega perp(c_i - c_0) + w_i`, `omega_i = Omega + phidot_i`, where `w_i` and
//! `phidot_i` come from the gait's joint rates alone. Internal (servo) forces then drop out of
//! the balance of linear momentum and of angular momentum, and each step solves
//!
//! `sum_i J_i^T M_i (v_i' - v_i) = dt sum_i J_i^T (F_ground,i(v_i') + F_post,i)`
//!
//! for the new velocity `qdot'`, with the old momentum taken at the segments' old positions
//! and the new one at the positions the step ends in (solved twice, the second time about the
//! pose the first answer gives), so that no momentum appears from moving the body. The ground
//! force is implicit, as in the rapier engine: per
//! segment and per axis it is `-D v'` at the segment's wheels, with the secant damping `D` of
//! [`GroundModel::resistance`] at the wheels' current velocity, capped at the law's largest value. Post contacts are
//! velocity-level constraints with the same soft, heavily damped law as rapier's
//! (natural frequency and damping ratio), solved by projected Gauss-Seidel on their few rows.
//!
//! The geometry is the rapier engine's: a box and discs per segment, posts as discs.

use super::config::PhysicsConfig;
use super::contacts::{ContactSearch, Touch};
use super::ideal_state::IdealState;
use super::shape::{Kinematics, dir, perp, rotate, wheel_velocity};
use super::solver::{Contact, Solver};
use super::sym3::{Sym3, outer};
use super::yielding::Yielding;
use crate::body::{Segment, Wave};
use crate::world::{GroundModel, Post};
use glam::{DMat2, DVec2, DVec3};
use rows::{ContactLaw, Solution};
use wheels::Moved;

/// Solves per step: the first about the pose the current velocity predicts, the second about
/// the pose the first solve's velocity gives.
pub(crate) const PASSES: usize = 2;

/// The robot as one shape-changing body.
pub(crate) struct IdealBody {
    pub(crate) shapes: Vec<Segment>,
    /// The gait's joints, read once per step.
    wave: Wave,
    ground: GroundModel,
    pub(crate) law: ContactLaw,
    /// Head segment's axis angle (from `+x`), accumulated: its centre is `centres[0]`.
    angle: f64,
    /// Per segment, at the current time: centre, axis direction, velocity, spin.
    pub(crate) centres: Vec<DVec2>,
    axes: Vec<DVec2>,
    pub(crate) velocities: Vec<DVec2>,
    pub(crate) spins: Vec<f64>,
    pub(crate) time: f64,
    /// The post forces of the last step, at most one per (segment, post) pair: the deepest
    /// of the segment's parts.
    forces: Vec<Contact>,
    /// Buffers a step fills and empties again, kept so that stepping allocates nothing.
    pub(crate) scratch: Scratch,
    /// Finds the post contacts.
    pub(crate) search: ContactSearch,
    /// The posts' motion, when they yield.
    yielding: Option<Yielding>,
}

/// The working buffers of one step.
#[derive(Default)]
pub(crate) struct Scratch {
    /// Per segment: the ground's damping and force caps at the step's start.
    pub(crate) base: Vec<(DVec2, DVec2)>,
    /// The same, as the caps bind.
    pub(crate) damping: Vec<(DVec2, DVec2)>,
    /// The joints' angles and rates at the step's end.
    pub(crate) motion: Vec<(f64, f64)>,
    /// The shape they give, with the head segment at the origin along `+x` and still.
    pub(crate) frame: Kinematics,
    /// The shape at the step's end.
    pub(crate) k: Kinematics,
    /// The post contacts of that shape.
    pub(crate) touches: Vec<Touch>,
    /// The (post, segment) pairs the grid says may touch.
    pub(crate) pairs: Vec<(u32, u32)>,
}

impl IdealBody {
    /// The body for `config` (its `shapes`, `posts` and `ground` already worked out) in the
    /// gait's shape at `t = 0`, head segment at `origin` with axis `angle` (from `+x`), at rest.
    pub(crate) fn new(
        config: &PhysicsConfig,
        shapes: Vec<Segment>,
        posts: Vec<Post>,
        ground: GroundModel,
        origin: DVec2,
        angle: f64,
    ) -> Self {
        let i = &config.integrator;
        let law = ContactLaw {
            frequency: i.contact_frequency,
            damping_ratio: i.contact_damping_ratio,
            friction: config.post_friction,
        };
        let wave = config.gait.wave(config.robot.joints);
        let yielding = config
            .post_gives(posts.len())
            .map(|gives| Yielding::new(gives, &posts));
        let outlines = config.posts.outlines();
        let search = ContactSearch::new(&shapes, posts, outlines, yielding.is_some());
        let mut body = Self {
            shapes,
            wave,
            ground,
            search,
            yielding,
            law,
            angle,
            centres: Vec::new(),
            axes: Vec::new(),
            velocities: Vec::new(),
            spins: Vec::new(),
            time: 0.0,
            forces: Vec::new(),
            scratch: Scratch::default(),
        };
        let k = body.kinematics(origin, angle, &body.joint_motion(0.0));
        body.centres = k.centres;
        body.axes = k.axes;
        // At rest: every segment still, whatever the joints' rates.
        body.velocities = vec![DVec2::ZERO; body.shapes.len()];
        body.spins = vec![0.0; body.shapes.len()];
        body
    }

    /// Every joint's commanded angle and rate at `t`, joint 1 first: what [`Self::kinematics`]
    /// needs of the gait, worked out once per step (both passes of a step end at one time).
    fn joint_motion(&self, t: f64) -> Vec<(f64, f64)> {
        let mut motion = Vec::new();
        self.joint_motion_into(t, &mut motion);
        motion
    }

    /// [`Self::joint_motion`] into `motion`, which it clears first.
    fn joint_motion_into(&self, t: f64, motion: &mut Vec<(f64, f64)>) {
        self.wave.motion_into(t, motion);
    }

    /// The shape for the head segment at `origin` with axis `angle`, and the joints' angles
    /// and rates `motion` ([`Self::joint_motion`]).
    fn kinematics(&self, origin: DVec2, angle: f64, motion: &[(f64, f64)]) -> Kinematics {
        let (mut frame, mut k) = (Kinematics::default(), Kinematics::default());
        self.shape_into(motion, &mut frame);
        place_into(&frame, origin, angle, &mut k);
        k
    }

    /// The shape the joints' angles and rates `motion` give, with the head segment at the
    /// origin along `+x` and still, into `frame`'s buffers (cleared first). Both passes of a
    /// step place this one shape ([`place_into`]): a `sincos` per joint once per step.
    fn shape_into(&self, motion: &[(f64, f64)], frame: &mut Kinematics) {
        let n = self.shapes.len();
        frame.clear();
        let (mut c, mut a, mut v, mut w) = (DVec2::ZERO, 0.0, DVec2::ZERO, 0.0);
        let mut d0 = DVec2::X;
        frame.push(c, d0, v, w);
        for i in 1..n {
            let back = self.shapes[i - 1].span / 2.0;
            let front = self.shapes[i].span / 2.0;
            let (joint, joint_v) = (c - d0 * back, v - perp(d0) * (w * back));
            let (zeta, rate) = motion[i - 1];
            a += zeta;
            w += rate;
            let d1 = dir(a);
            c = joint - d1 * front;
            v = joint_v - perp(d1) * (w * front);
            frame.push(c, d1, v, w);
            d0 = d1;
        }
    }

    /// Advances by `dt`.
    pub(crate) fn advance(&mut self, dt: f64) {
        let t1 = self.time + dt;
        // The step's buffers, kept from step to step so that a step allocates nothing.
        let mut scratch = std::mem::take(&mut self.scratch);
        self.begin_step(t1, &mut scratch);
        let mut guess = (self.velocities[0], self.spins[0]);
        let mut pass = 0;
        let solution = loop {
            self.place(guess, dt, &mut scratch);
            if let Some(y) = &mut self.yielding {
                y.begin(scratch.touches.iter().map(|t| t.post), dt);
            }
            let Scratch {
                base,
                damping,
                k,
                touches,
                ..
            } = &mut scratch;
            damping.clear();
            damping.extend_from_slice(base);
            let mut solution = self.solve(k, damping, touches, dt);
            // Where the law's cap binds, the damping becomes cap / |v| on that axis, and
            // again; the same for the floor under posts that move.
            for _ in 0..3 {
                let ground = cap_damping(&self.shapes, k, damping, &solution);
                let floor = (self.yielding.as_mut()).is_some_and(|y| y.cap(&solution.posts, dt));
                if !(ground || floor) {
                    break;
                }
                solution = self.solve(k, damping, touches, dt);
            }
            pass += 1;
            if pass == PASSES {
                break solution;
            }
            guess = solution.head_velocity();
        };
        self.finish_step(&solution, guess, t1, dt, &scratch);
        self.scratch = scratch;
    }

    /// What a step ending at `t1` needs before its solves, into `scratch`: the ground's
    /// resistance at the current velocities, and the shape the gait gives at `t1`.
    pub(crate) fn begin_step(&self, t1: f64, scratch: &mut Scratch) {
        scratch.base.clear();
        scratch.base.extend((0..self.shapes.len()).map(|s| {
            let axis = self.axes[s];
            let v = wheel_velocity(
                self.velocities[s],
                axis,
                self.spins[s],
                self.shapes[s].wheel,
            );
            let r = self
                .ground
                .resistance(DVec2::new(v.dot(axis), v.dot(perp(axis))));
            (r.damping, r.max_force)
        }));
        self.joint_motion_into(t1, &mut scratch.motion);
        self.shape_into(&scratch.motion, &mut scratch.frame);
    }

    /// The shape at the end of the step, with the head where a guess of its velocity and
    /// spin takes it, into `scratch.k`, and its post contacts into `scratch.touches`: the
    /// momentum balance must be taken about the configuration the step ends in, or moving the
    /// body afterwards would change its momentum with no force to do it. The guess is first
    /// the current velocity, then the solved one.
    pub(crate) fn place(&self, (guess_v, guess_w): (DVec2, f64), dt: f64, scratch: &mut Scratch) {
        let Scratch {
            frame,
            k,
            touches,
            pairs,
            ..
        } = scratch;
        place_into(
            frame,
            self.centres[0] + guess_v * dt,
            self.angle + guess_w * dt,
            k,
        );
        self.search.touches(&self.shapes, k, touches, pairs);
    }

    /// Ends the step at `t1`: the pose the solve assumed (`assumed`, the head's velocity and
    /// spin it placed the shape by) moved to the one `solution` gives, the posts moved, and the
    /// step's post forces kept.
    pub(crate) fn finish_step(
        &mut self,
        solution: &Solution,
        assumed: (DVec2, f64),
        t1: f64,
        dt: f64,
        scratch: &Scratch,
    ) {
        self.move_to(&scratch.k, solution, assumed, dt);
        if let Some(y) = &mut self.yielding {
            let search = &mut self.search;
            y.finish(&solution.posts, dt, |p, centre| search.move_post(p, centre));
        }
        self.time = t1;
        self.record_forces(solution, &scratch.touches, dt);
    }

    /// Moves every segment to the end of the step: the solved shape `k`, moved rigidly from
    /// the head pose the solve assumed (`assumed`, its velocity and spin) to the one the
    /// solved velocity gives.
    fn move_to(&mut self, k: &Kinematics, solution: &Solution, assumed: (DVec2, f64), dt: f64) {
        let (old_velocity, old_spin) = assumed;
        let (velocity, spin) = (
            DVec2::new(solution.qdot.x, solution.qdot.y),
            solution.qdot.z,
        );
        // The solved shape moved rigidly from the predicted head pose to the one the new
        // velocity gives: turned about the head segment's centre by (new - old spin) dt, and
        // carried by (new - old velocity) dt. The correction is second order in dt.
        let turn = dir((spin - old_spin) * dt);
        let predicted = k.centres[0];
        let origin = self.centres[0] + velocity * dt;
        self.angle += spin * dt;
        debug_assert!((predicted + (velocity - old_velocity) * dt - origin).length() < 1e-9);
        for s in 0..self.shapes.len() {
            let offset = rotate(turn, k.centres[s] - predicted);
            self.centres[s] = origin + offset;
            self.axes[s] = rotate(turn, k.axes[s]);
            self.velocities[s] = velocity + perp(offset) * spin + rotate(turn, k.velocities[s]);
            self.spins[s] = k.spins[s] + spin;
        }
    }

    /// The post forces of the last step.
    pub(crate) fn forces(&self) -> &[Contact] {
        &self.forces
    }

    /// Keeps the step's contact forces: each touch's impulse over the step, as a force.
    fn record_forces(&mut self, solution: &Solution, touches: &[Touch], dt: f64) {
        self.forces.clear();
        self.forces.extend(
            solution
                .impulses
                .iter()
                .zip(touches.iter())
                .filter(|(j, _)| j.x != 0.0 || j.y != 0.0)
                .map(|(j, t)| Contact {
                    segment: t.segment,
                    post: t.post,
                    force: (t.normal * j.x + perp(t.normal) * j.y) / dt,
                    point: t.point,
                }),
        );
    }

    /// The new head velocity (and posts' velocities) for the given ground damping and
    /// contacts.
    fn solve(
        &self,
        k: &Kinematics,
        damping: &[(DVec2, DVec2)],
        touches: &[Touch],
        dt: f64,
    ) -> Solution {
        let (a, b) = self.momentum_system(k, damping, dt);
        let free = a.solve(b);
        if touches.is_empty() {
            return rows::without_contacts(free, 0, self.yielding.as_ref());
        }
        let rows = rows::contact_rows(&self.law, k, touches, dt);
        rows::solve(&a, free, &rows, touches, self.yielding.as_ref())
    }

    /// The head's momentum balance over the step, `A qdot = b`, without contacts: the ground's
    /// damping taken implicitly, the momentum before the step where the segments were.
    pub(crate) fn momentum_system(
        &self,
        k: &Kinematics,
        damping: &[(DVec2, DVec2)],
        dt: f64,
    ) -> (Sym3, DVec3) {
        // A qdot = b, A = sum J^T (M + dt C) J, b = sum J_old^T M v_old - sum J^T (M + dt C) w.
        let mut a_vv = DMat2::ZERO;
        let mut a_vw = DVec2::ZERO;
        let mut a_ww = 0.0;
        let mut b_v = DVec2::ZERO;
        let mut b_w = 0.0;
        for (s, shape) in self.shapes.iter().enumerate() {
            let axis = k.axes[s];
            let side = perp(axis);
            let (d, _) = damping[s];
            let m = shape.mass;
            let cc = (outer(axis, axis) * d.x + outer(side, side) * d.y) * dt;
            let kk = DMat2::from_diagonal(DVec2::splat(m)) + cc;
            let g = perp(k.centres[s] - k.centres[0]);
            let kg = kk * g;
            // The mass acts at the centre and the ground's damping at the wheels: the terms
            // below take the damping as at the centre, and `moved` carries it to the wheels.
            // Where the two coincide it is exactly zero, so it is not worked out there (the
            // paper's body): the bits are the centre's either way.
            let moved = (shape.wheel != 0.0).then(|| {
                Moved::new(
                    cc,
                    g,
                    perp(k.centres[s] + axis * shape.wheel - k.centres[0]),
                )
            });
            let (vw, ww) = moved.as_ref().map_or((DVec2::ZERO, 0.0), |m| (m.vw, m.ww));
            a_vv += kk;
            a_vw += kg + vw;
            a_ww += g.dot(kg) + ww + shape.inertia;
            // The momentum before the step is taken where the segment was, and the unknown
            // one where the step leaves it, so that the balance of angular momentum is exact
            // for the positions the steps go through.
            let before = self.velocities[s] * m;
            let was = perp(self.centres[s] - k.centres[0]);
            let shape_part = kk * k.velocities[s];
            let (moved_v, moved_w) = moved.as_ref().map_or((DVec2::ZERO, 0.0), |m| {
                let wheels = wheel_velocity(k.velocities[s], axis, k.spins[s], shape.wheel);
                m.momentum(k.velocities[s], wheels)
            });
            b_v += before - shape_part - moved_v;
            b_w += was.dot(before) - g.dot(shape_part) - moved_w
                + shape.inertia * (self.spins[s] - k.spins[s]);
        }
        let a = Sym3::new(a_vv, a_vw, a_ww);
        let b = DVec3::new(b_v.x, b_v.y, b_w);
        (a, b)
    }
}

/// `frame` ([`IdealBody::shape_into`]) with its head segment moved to `origin` and turned to
/// `angle`, into `k`'s buffers (cleared first).
fn place_into(frame: &Kinematics, origin: DVec2, angle: f64, k: &mut Kinematics) {
    let turn = dir(angle);
    k.clear();
    k.centres
        .extend(frame.centres.iter().map(|&c| origin + rotate(turn, c)));
    k.axes.extend(frame.axes.iter().map(|&a| rotate(turn, a)));
    k.velocities
        .extend(frame.velocities.iter().map(|&v| rotate(turn, v)));
    k.spins.extend_from_slice(&frame.spins);
}

impl Solver for IdealBody {
    fn step(
        &mut self,
        config: &PhysicsConfig,
        _ground: &GroundModel,
        _t_next: f64,
        contacts: &mut Vec<Contact>,
    ) {
        self.advance(config.integrator.dt);
        contacts.extend_from_slice(&self.forces);
    }

    fn pose(&self, s: usize) -> (DVec2, DVec2) {
        (self.centres[s], self.axes[s])
    }

    fn velocity(&self, s: usize) -> DVec2 {
        self.velocities[s]
    }

    fn push(&mut self, velocity: DVec2) {
        self.velocities.iter_mut().for_each(|v| *v = velocity);
        self.spins.iter_mut().for_each(|w| *w = 0.0);
    }

    fn tracks_joints(&self) -> bool {
        // The shape is the gait's by construction.
        false
    }

    fn state(&self) -> Option<IdealState> {
        Some(IdealState {
            angle: self.angle,
            centres: self.centres.clone(),
            axes: self.axes.clone(),
            velocities: self.velocities.clone(),
            spins: self.spins.clone(),
            time: self.time,
        })
    }

    fn moving_posts(&self) -> Option<(&[Post], &[DVec2])> {
        let y = self.yielding.as_ref()?;
        Some((&self.search.posts, y.velocities()))
    }

    fn posts_at_rest(&self) -> bool {
        self.yielding.as_ref().is_none_or(Yielding::at_rest)
    }

    fn take_up(&mut self, state: &IdealState, shift: DVec2) -> bool {
        if state.centres.len() != self.centres.len() {
            return false;
        }
        self.angle = state.angle;
        self.centres.clear();
        self.centres
            .extend(state.centres.iter().map(|&c| c + shift));
        self.axes.clone_from(&state.axes);
        self.velocities.clone_from(&state.velocities);
        self.spins.clone_from(&state.spins);
        self.time = state.time;
        self.forces.clear();
        if let Some(y) = &mut self.yielding {
            let search = &mut self.search;
            y.reset(|p, centre| search.move_post(p, centre));
        }
        true
    }
}

/// Where the ground's cap on its force binds at the wheels' velocities `solution` gives, lowers
/// the damping on that axis to cap / |v|. Returns whether any damping changed.
pub(crate) fn cap_damping(
    shapes: &[Segment],
    k: &Kinematics,
    damping: &mut [(DVec2, DVec2)],
    solution: &Solution,
) -> bool {
    let mut changed = false;
    for (s, (d, cap)) in damping.iter_mut().enumerate() {
        let axis = k.axes[s];
        let spin = solution.qdot.z + k.spins[s];
        let v = wheel_velocity(solution.velocity(k, s), axis, spin, shapes[s].wheel);
        let local = DVec2::new(v.dot(axis), v.dot(perp(axis)));
        for (di, (vi, ci)) in [(&mut d.x, (local.x, cap.x)), (&mut d.y, (local.y, cap.y))] {
            if *di * vi.abs() > ci * (1.0 + 1e-9) {
                *di = ci / vi.abs();
                changed = true;
            }
        }
    }
    changed
}

pub(crate) mod rows;
#[cfg(test)]
mod tests;
mod wheels;
