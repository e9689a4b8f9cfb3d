//! The snake with compliant servos: the ideal engine's reduced coordinates, with the twelve
//! joint angles as degrees of freedom beside the head segment's position and heading, so the
//! solve is 15 x 15.
//!
//! Each joint's servo is a spring and a damper toward the gait's angle and rate,
//! `tau_j = k (zeta*_j - zeta_j) + c (zetadot*_j - zetadot_j)` ([`Servos`]), taken at the end of
//! the step (implicit, like the ground's resistance), so that a stiff servo is stable at any
//! step. Where `|tau_j|` would pass the torque limit, the servo gives the limit instead, as a
//! known torque, and the step is solved again. Each step solves
//!
//! `sum_i J_i^T M_i (v_i' - v_i) = dt (sum_i J_i^T (F_ground,i(v_i') + F_contact,i) + tau(u'))`
//!
//! for the new generalised velocity `u'` ([`super::chain`]), with the momentum before the step
//! taken at the positions it was at and about the pivots the step ends at, as in the ideal
//! engine. The ground law, the post contacts (and their friction) are the ideal engine's.
//! Segments two or more apart touch through the same soft contact law, as capsules of the
//! body's width along their spans (the joint discs are left out), so a body pushed out of
//! shape does not pass through itself.

use super::chain::{Placed, SelfTouch, Sums, self_touches};
use super::config::{PhysicsConfig, Servos};
use super::contacts::{ContactSearch, Touch};
use super::dense::{Dense, Row, RowScratch, solve_rows};
use super::pgs::RowLaw;
use super::shape::{Kinematics, perp, wheel_velocity};
use super::solver::{Contact, Solver};
use super::sym3::Sym3;
use crate::body::{Gait, Segment};
use crate::world::{GroundModel, Post};
use glam::{DMat2, DVec2, DVec3};

/// The share of an overlap between segments taken out per step.
const SELF_RECOVERY: f64 = 0.2;

/// The re-solves per step in which a servo held at its limit may be let go again.
const RELEASE_ROUNDS: usize = 4;

/// The most re-solves per step as the ground's caps bind, without a torque limit.
const GROUND_ROUNDS: usize = 6;

/// The robot as a chain of rigid segments with sprung joints.
pub(crate) struct CompliantBody {
    shapes: Vec<Segment>,
    joints: usize,
    gait: Gait,
    ground: GroundModel,
    servos: Servos,
    /// The contact law: natural frequency (Hz), damping ratio, post friction.
    contact: (f64, f64, f64),
    search: ContactSearch,
    /// The head segment's centre and axis angle (from `+x`, accumulated), and the joints'.
    origin: DVec2,
    angle: f64,
    zeta: Vec<f64>,
    /// The generalised velocity ([`super::chain`]).
    u: Vec<f64>,
    /// Where the chain is now, with its segments' velocities.
    now: Placed,
    time: f64,
    /// The post forces of the last step, one per (segment, post) pair.
    forces: Vec<Contact>,
    /// Each servo's torque over the last step, joint 1 first, N m.
    torques: Vec<f64>,
    /// A torque applied to each joint from outside, beside its servo's, N m: none (empty)
    /// but in the tests, which push a joint with a known torque.
    applied: Vec<f64>,
    scratch: Scratch,
}

/// What a contact row stands for.
#[derive(Clone, Copy)]
enum RowOf {
    /// The normal of post touch `k`.
    Post(usize),
    /// The friction of post touch `k`.
    Friction(usize),
    /// A self-contact.
    Body,
}

/// The working buffers of one step, kept so that stepping allocates nothing.
#[derive(Default)]
struct Scratch {
    /// Per segment: the ground's damping and force caps at the step's start, and as they bind.
    base: Vec<(DVec2, DVec2)>,
    damping: Vec<(DVec2, DVec2)>,
    /// Per joint: the gait's angle and rate at the step's end, and a torque held at its limit.
    targets: Vec<(f64, f64)>,
    held: Vec<Option<f64>>,
    /// The chain where the step ends.
    end: Placed,
    /// The joints' angles where the step ends.
    angles: Vec<f64>,
    touches: Vec<Touch>,
    pairs: Vec<(u32, u32)>,
    selves: Vec<SelfTouch>,
    rows: Vec<Row>,
    row_of: Vec<RowOf>,
    used: usize,
    a: Dense,
    /// The right-hand side, then the solution.
    u: Vec<f64>,
    rs: RowScratch,
    sums: Vec<Sums>,
}

impl CompliantBody {
    /// The body for `config` (its `shapes`, `posts` and `ground` already worked out) in the
    /// gait's shape at `t = 0`, head segment at `origin` with axis `angle` (from `+x`), at rest.
    pub fn new(
        config: &PhysicsConfig,
        shapes: Vec<Segment>,
        posts: Vec<Post>,
        ground: GroundModel,
        origin: DVec2,
        angle: f64,
    ) -> Self {
        let i = &config.integrator;
        let joints = config.robot.joints;
        let zeta: Vec<f64> = (1..=joints)
            .map(|j| config.gait.angle(j, joints, 0.0))
            .collect();
        let mut now = Placed::default();
        now.place(&shapes, origin, angle, &zeta);
        let u = vec![0.0; 3 + joints];
        now.set_velocities(&u);
        Self {
            search: ContactSearch::new(&shapes, posts, config.posts.outlines(), false),
            shapes,
            joints,
            gait: config.gait,
            ground,
            servos: config.servos,
            contact: (
                i.contact_frequency,
                i.contact_damping_ratio,
                config.post_friction,
            ),
            origin,
            angle,
            zeta,
            u,
            now,
            time: 0.0,
            forces: Vec::new(),
            torques: vec![0.0; joints],
            applied: Vec::new(),
            scratch: Scratch::default(),
        }
    }

    /// Advances by `dt`.
    fn advance(&mut self, dt: f64) {
        let t1 = self.time + dt;
        let mut sc = std::mem::take(&mut self.scratch);
        sc.base.clear();
        let now = &self.now.k;
        sc.base.extend((0..self.shapes.len()).map(|s| {
            let axis = now.axes[s];
            let v = wheel_velocity(now.velocities[s], axis, now.spins[s], self.shapes[s].wheel);
            let r = self
                .ground
                .resistance(DVec2::new(v.dot(axis), v.dot(perp(axis))));
            (r.damping, r.max_force)
        }));
        sc.targets.clear();
        sc.targets
            .extend((1..=self.joints).map(|j| self.gait.angle_and_rate(j, self.joints, t1)));
        self.place_end(&mut sc, dt);
        self.build_rows(&mut sc, dt);
        sc.damping.clone_from(&sc.base);
        // The servos held at their limit start as the last step left them: from step to
        // step they seldom change.
        sc.held.resize(self.joints, None);
        let mut ok = self.solve(&mut sc, dt);
        // Holds may be let go in the first rounds; after that only taken, until nothing
        // changes: the held set only grows, so this ends within a round per joint, and no
        // servo then ends the step past its limit. (Turning a hold round where its spring
        // has reversed made steps of 1/120 s chatter between the two limits.) Without a
        // limit only the ground's caps bind, for at most `GROUND_ROUNDS`.
        let most = match self.servos.torque_limit {
            Some(_) => RELEASE_ROUNDS + self.joints + GROUND_ROUNDS,
            None => GROUND_ROUNDS,
        };
        for round in 0..most {
            if !ok || !self.bind_limits(&mut sc, dt, round < RELEASE_ROUNDS) {
                break;
            }
            ok = self.solve(&mut sc, dt);
        }
        if !ok {
            // Not positive definite: only a non-finite state does this. Let the facade
            // see it, with no impulses left over from an earlier solve.
            sc.u.fill(f64::NAN);
            sc.rs.lambda.clear();
            sc.rs.lambda.resize(sc.used, 0.0);
        }
        self.finish(&mut sc, dt);
        self.time = t1;
        self.scratch = sc;
    }

    /// Places the chain where the current velocity takes it in `dt`: the step is solved once,
    /// about that pose. (The ideal engine solves a second time, about the pose the first
    /// answer gives; here `keep_momentum` corrects for the difference instead, at half the
    /// cost: `docs/compliance.md`.)
    fn place_end(&self, sc: &mut Scratch, dt: f64) {
        let g = &self.u;
        sc.angles.clear();
        sc.angles
            .extend(self.zeta.iter().zip(&g[3..]).map(|(z, r)| z + r * dt));
        sc.end.place(
            &self.shapes,
            self.origin + DVec2::new(g[0], g[1]) * dt,
            self.angle + g[2] * dt,
            &sc.angles,
        );
    }

    /// The contact rows of the chain where the step ends: post normals (and friction), then
    /// self-contacts.
    fn build_rows(&self, sc: &mut Scratch, dt: f64) {
        let n = 3 + self.joints;
        self.search
            .touches(&self.shapes, &sc.end.k, &mut sc.touches, &mut sc.pairs);
        sc.selves.clear();
        if self.servos.self_contact {
            self_touches(&self.shapes, &sc.end.k, &mut sc.selves);
        }
        let (frequency, ratio, friction) = self.contact;
        let omega = std::f64::consts::TAU * frequency;
        let a1 = 2.0 * ratio + dt * omega;
        let a2 = dt * omega * a1;
        let law = |separation: f64| {
            if separation > 0.0 {
                // Speculative: may close the gap, not more.
                (separation / dt, 0.0)
            } else {
                (omega / a1 * separation, 1.0 / a2)
            }
        };
        sc.used = 0;
        sc.row_of.clear();
        let next = |rows: &mut Vec<Row>, used: &mut usize| -> usize {
            if *used == rows.len() {
                rows.push(Row::default());
            }
            let r = &mut rows[*used];
            r.g.clear();
            r.g.resize(n, 0.0);
            r.law = RowLaw::default();
            *used += 1;
            *used - 1
        };
        for (c, t) in sc.touches.iter().enumerate() {
            let i = next(&mut sc.rows, &mut sc.used);
            let (bias, soft) = law(t.separation);
            let row = &mut sc.rows[i];
            sc.end.point_row(t.segment, t.point, t.normal, &mut row.g);
            row.law = RowLaw {
                bias,
                soft,
                friction: None,
            };
            sc.row_of.push(RowOf::Post(c));
            if friction > 0.0 {
                let j = next(&mut sc.rows, &mut sc.used);
                let row = &mut sc.rows[j];
                sc.end
                    .point_row(t.segment, t.point, perp(t.normal), &mut row.g);
                row.law = RowLaw {
                    friction: Some((i, friction)),
                    ..RowLaw::default()
                };
                sc.row_of.push(RowOf::Friction(c));
            }
        }
        for t in &sc.selves {
            let i = next(&mut sc.rows, &mut sc.used);
            // Rigid: the servos may be far stiffer than the posts' soft law, and must not
            // push the body through itself. An overlap is taken out a fifth a step.
            let (bias, soft) = if t.separation > 0.0 {
                (t.separation / dt, 0.0)
            } else {
                (SELF_RECOVERY * t.separation / dt, 0.0)
            };
            let row = &mut sc.rows[i];
            sc.end.point_row(t.front, t.point, t.normal, &mut row.g);
            sc.end
                .add_point_row(t.back, t.point, t.normal, -1.0, &mut row.g);
            row.law = RowLaw {
                bias,
                soft,
                friction: None,
            };
            sc.row_of.push(RowOf::Body);
        }
    }

    /// Solves for the new generalised velocity into `sc.u`, and the rows' impulses into
    /// `sc.rs.lambda`. False if the system is not positive definite.
    fn solve(&self, sc: &mut Scratch, dt: f64) -> bool {
        let n = 3 + self.joints;
        sc.a.zero(n);
        sc.u.clear();
        sc.u.resize(n, 0.0);
        sc.end.assemble(
            &self.shapes,
            &sc.damping,
            dt,
            &self.now.k,
            &mut sc.sums,
            &mut sc.a,
            &mut sc.u,
        );
        let Servos {
            stiffness: k,
            damping: c,
            ..
        } = self.servos;
        for j in 0..self.joints {
            let (target, rate) = sc.targets[j];
            match sc.held[j] {
                None => {
                    sc.a.add(3 + j, 3 + j, dt * dt * k + dt * c);
                    sc.u[3 + j] += dt * (k * (target - self.zeta[j]) + c * rate);
                }
                Some(tau) => sc.u[3 + j] += dt * tau,
            }
        }
        for (j, tau) in self.applied.iter().enumerate() {
            sc.u[3 + j] += dt * tau;
        }
        if !sc.a.factor() {
            return false;
        }
        sc.a.solve(&mut sc.u);
        solve_rows(&sc.a, &sc.rows[..sc.used], &mut sc.u, &mut sc.rs);
        sc.u.iter().all(|x| x.is_finite())
    }

    /// The torque servo `j` (0-based) gives for the solved `u`.
    fn torque(&self, sc: &Scratch, j: usize, dt: f64) -> f64 {
        sc.held[j].unwrap_or_else(|| self.spring_torque(sc, j, dt))
    }

    /// The torque of servo `j`'s spring and damper at the solved `u`, limit or not.
    fn spring_torque(&self, sc: &Scratch, j: usize, dt: f64) -> f64 {
        let (target, rate) = sc.targets[j];
        let rate_new = sc.u[3 + j];
        self.servos.stiffness * (target - self.zeta[j] - dt * rate_new)
            + self.servos.damping * (rate - rate_new)
    }

    /// Lowers the ground's damping where its cap binds and holds servos at their torque limit
    /// where they pass it, and with `release` lets go of those the spring no longer pushes past
    /// it. True if anything changed, so the step must be solved again.
    fn bind_limits(&self, sc: &mut Scratch, dt: f64, release: bool) -> bool {
        let mut changed = false;
        sc.end.set_velocities(&sc.u);
        for (s, (d, cap)) in sc.damping.iter_mut().enumerate() {
            let (k, axis) = (&sc.end.k, sc.end.k.axes[s]);
            let v = wheel_velocity(k.velocities[s], axis, k.spins[s], self.shapes[s].wheel);
            let local = DVec2::new(v.dot(axis), v.dot(perp(axis)));
            for (di, (vi, ci)) in [(&mut d.x, (local.x, cap.x)), (&mut d.y, (local.y, cap.y))] {
                if *di * vi.abs() > ci * (1.0 + 1e-9) {
                    *di = ci / vi.abs();
                    changed = true;
                }
            }
        }
        if let Some(limit) = self.servos.torque_limit {
            for j in 0..self.joints {
                // What the spring and damper would give at the solved velocity.
                let spring = self.spring_torque(sc, j, dt);
                match sc.held[j] {
                    None if spring.abs() > limit => {
                        sc.held[j] = Some(limit.copysign(spring));
                        changed = true;
                    }
                    // Held, but the spring now asks for less than the limit, or the other
                    // way: the joint overshot, so the limit does not bind after all.
                    Some(held) if release && spring * held < limit * limit * (1.0 - 1e-9) => {
                        sc.held[j] = None;
                        changed = true;
                    }
                    _ => {}
                }
            }
        }
        changed
    }

    /// Moves the chain by the solved velocity and keeps the step's forces and torques.
    fn finish(&mut self, sc: &mut Scratch, dt: f64) {
        for j in 0..self.joints {
            self.torques[j] = self.torque(sc, j, dt);
        }
        self.u.clone_from(&sc.u);
        self.origin += DVec2::new(self.u[0], self.u[1]) * dt;
        self.angle += self.u[2] * dt;
        for (z, r) in self.zeta.iter_mut().zip(&self.u[3..]) {
            *z += r * dt;
        }
        self.now
            .place(&self.shapes, self.origin, self.angle, &self.zeta);
        self.keep_momentum(sc);
        self.forces.clear();
        let lambda = &sc.rs.lambda;
        for (i, of) in sc.row_of.iter().enumerate() {
            let (c, tangent) = match *of {
                RowOf::Post(c) => (c, false),
                RowOf::Friction(c) => (c, true),
                RowOf::Body => continue,
            };
            let t = sc.touches[c];
            let along = if tangent { perp(t.normal) } else { t.normal };
            let force = along * lambda.get(i).copied().unwrap_or(0.0) / dt;
            if tangent {
                if let Some(last) = self.forces.last_mut() {
                    last.force += force;
                }
            } else {
                self.forces.push(Contact {
                    segment: t.segment,
                    post: t.post,
                    force,
                    point: t.point,
                });
            }
        }
        self.forces.retain(|f| f.force != DVec2::ZERO);
    }
}

impl CompliantBody {
    /// Sets the segments' velocities from `self.u` on the chain placed `now`, with the head's
    /// velocity and spin corrected so that the linear momentum, and the angular momentum
    /// about the head segment's centre, are those the solve found on the chain placed where
    /// it assumed (`sc.end`). The two placements differ by a step times the change in
    /// velocity; without this, that difference would make momentum from nothing.
    fn keep_momentum(&mut self, sc: &mut Scratch) {
        sc.end.set_velocities(&self.u);
        self.now.set_velocities(&self.u);
        let o = self.now.k.centres[0];
        let momentum = |k: &Kinematics| {
            let (mut p, mut l) = (DVec2::ZERO, 0.0);
            for (s, shape) in self.shapes.iter().enumerate() {
                let mv = k.velocities[s] * shape.mass;
                p += mv;
                l += (k.centres[s] - o).perp_dot(mv) + shape.inertia * k.spins[s];
            }
            (p, l)
        };
        let (want_p, want_l) = momentum(&sc.end.k);
        let (have_p, have_l) = momentum(&self.now.k);
        let (mut mass, mut first, mut second) = (0.0, DVec2::ZERO, 0.0);
        for (s, shape) in self.shapes.iter().enumerate() {
            let r = self.now.k.centres[s] - o;
            mass += shape.mass;
            first += r * shape.mass;
            second += shape.mass * r.length_squared() + shape.inertia;
        }
        let rigid = Sym3::new(
            DMat2::from_diagonal(DVec2::splat(mass)),
            perp(first),
            second,
        );
        let d = want_p - have_p;
        let fix = rigid.solve(DVec3::new(d.x, d.y, want_l - have_l));
        self.u[0] += fix.x;
        self.u[1] += fix.y;
        self.u[2] += fix.z;
        self.now.set_velocities(&self.u);
    }
}

impl Solver for CompliantBody {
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
        (self.now.k.centres[s], self.now.k.axes[s])
    }

    fn velocity(&self, s: usize) -> DVec2 {
        self.now.k.velocities[s]
    }

    fn push(&mut self, velocity: DVec2) {
        self.u.fill(0.0);
        (self.u[0], self.u[1]) = (velocity.x, velocity.y);
        self.now.set_velocities(&self.u);
    }

    fn tracks_joints(&self) -> bool {
        true
    }

    fn servo_torques(&self) -> &[f64] {
        &self.torques
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::physics::Engine;
    use crate::world::{Medium, PostLayout};

    /// Viscous drag scaled to a reference speed of 1e9 m/s: about 1e-10 N s/m, the ground all
    /// but gone.
    const NO_GROUND: Medium = Medium::Viscous {
        reference_speed: 1e9,
    };

    fn config(stiffness: f64) -> PhysicsConfig {
        let mut config = PhysicsConfig {
            posts: PostLayout::None,
            ..Default::default()
        };
        config.integrator.engine = Engine::Compliant;
        config.servos.stiffness = stiffness;
        config
    }

    fn body(config: &PhysicsConfig, angle: f64) -> CompliantBody {
        let ground = GroundModel::new(config.medium, config.integrator.regularization);
        CompliantBody::new(
            config,
            config.robot.segments(),
            config.posts.posts(),
            ground,
            DVec2::ZERO,
            angle,
        )
    }

    /// A straight, still robot (zero amplitude, so every servo holds zero) off the ground,
    /// whose joint 6 is pushed by a constant torque below the limit: it settles where the
    /// spring balances it, `zeta = tau / k`, and the other joints where they were. (On the
    /// wheels the ground's friction holds it short of there.)
    #[test]
    fn a_joint_pushed_by_a_constant_torque_settles_where_the_spring_sets() {
        for (stiffness, tau, limit) in [(0.5, 0.02, None), (2.0, 0.05, Some(0.08))] {
            let mut config = config(stiffness);
            config.gait.amplitude = 0.0;
            config.servos.torque_limit = limit;
            config.medium = NO_GROUND;
            let mut body = body(&config, 0.4);
            body.applied = vec![0.0; config.robot.joints];
            body.applied[5] = tau;
            let dt = config.integrator.dt;
            while body.time < 20.0 {
                body.advance(dt);
            }
            let want = tau / stiffness;
            let got = body.zeta[5];
            assert!(
                (got - want).abs() < 1e-4 * want,
                "k {stiffness}: joint 6 at {got} rad, the spring sets {want}"
            );
            assert!((body.torques[5] + tau).abs() < 1e-6, "{:?}", body.torques);
            for (j, z) in body.zeta.iter().enumerate() {
                if j != 5 {
                    assert!(z.abs() < 1e-6, "joint {} moved to {z}", j + 1);
                }
            }
        }
    }

    /// A torque above the limit is not matched: the servo gives its limit and no more, so
    /// the joint passes the spring's angle and keeps going.
    #[test]
    fn a_torque_above_the_limit_is_not_held() {
        let mut config = config(2.0);
        config.gait.amplitude = 0.0;
        config.servos.torque_limit = Some(0.03);
        config.medium = NO_GROUND;
        let mut body = body(&config, 0.0);
        body.applied = vec![0.0; config.robot.joints];
        body.applied[5] = 0.05;
        while body.time < 5.0 {
            body.advance(config.integrator.dt);
            assert!(body.torques[5].abs() <= 0.03 + 1e-12, "{}", body.torques[5]);
        }
        assert!(
            body.zeta[5] > 2.0 * 0.05 / 2.0,
            "joint 6 at {}",
            body.zeta[5]
        );
    }

    /// Runs 10 s of the gait with the ground all but gone (viscous drag for a reference speed
    /// of 1e9 m/s). Returns the largest linear and angular momentum on the way, how far the
    /// centre of mass drifted, and how far the head swung.
    fn without_ground(stiffness: f64, dt: f64) -> (f64, f64, f64, f64) {
        let mut config = config(stiffness);
        config.medium = NO_GROUND;
        config.integrator.dt = dt;
        let shapes = config.robot.segments();
        let mass: f64 = shapes.iter().map(|s| s.mass).sum();
        let mut body = body(&config, 0.3);
        let centre = |b: &CompliantBody| -> DVec2 {
            (0..shapes.len())
                .map(|k| b.now.k.centres[k] * shapes[k].mass)
                .sum::<DVec2>()
                / mass
        };
        let start = centre(&body);
        let (mut linear, mut angular, mut swing) = (0.0f64, 0.0f64, 0.0f64);
        while body.time < 10.0 {
            body.advance(dt);
            let c = centre(&body);
            let k = &body.now.k;
            let p: DVec2 = (0..shapes.len())
                .map(|s| k.velocities[s] * shapes[s].mass)
                .sum();
            let l: f64 = (0..shapes.len())
                .map(|s| {
                    (k.centres[s] - c).perp_dot(k.velocities[s]) * shapes[s].mass
                        + shapes[s].inertia * k.spins[s]
                })
                .sum();
            linear = linear.max(p.length());
            angular = angular.max(l.abs());
            swing = swing.max(body.now.k.centres[0].distance(start));
        }
        (linear, angular, centre(&body).distance(start), swing)
    }

    /// The servos are internal: with no ground the undulating body keeps zero momentum, and
    /// its centre of mass stays put up to the placement's error, which shrinks with the step.
    #[test]
    fn without_ground_momentum_stays_zero() {
        for stiffness in [50.0, 0.5] {
            let (linear, angular, drift, swing) = without_ground(stiffness, 1.0 / 120.0);
            let (.., fine_drift, _) = without_ground(stiffness, 1.0 / 480.0);
            assert!(swing > 0.02, "the head swings {swing} m");
            assert!(linear < 1e-7, "k {stiffness}: linear momentum {linear}");
            assert!(angular < 1e-8, "k {stiffness}: angular momentum {angular}");
            assert!(drift < 1e-2, "k {stiffness}: the centre drifted {drift} m");
            assert!(
                fine_drift < drift / 3.0,
                "k {stiffness}: {fine_drift} at 1/480 s, {drift} at 1/120 s"
            );
        }
    }

    /// A straight body off the ground, its joint 6 pushed by a torque whose spring angle
    /// (5 rad) is past folding the tail back onto the front: with self-contact the tail
    /// stops on the body, the segments no more than 2 mm into each other; without, it
    /// passes through.
    #[test]
    fn self_contact_stops_a_body_folding_through_itself() {
        let fold = |self_contact: bool| {
            let mut config = config(0.01);
            config.gait.amplitude = 0.0;
            config.medium = NO_GROUND;
            config.servos.self_contact = self_contact;
            config.servos.damping = 0.005;
            let mut body = body(&config, 0.0);
            body.applied = vec![0.0; config.robot.joints];
            body.applied[5] = 0.05;
            let (mut deepest, mut touches) = (0.0f64, Vec::new());
            while body.time < 6.0 {
                body.advance(config.integrator.dt);
                self_touches(&body.shapes, &body.now.k, &mut touches);
                for t in &touches {
                    deepest = deepest.max(-t.separation);
                }
            }
            (deepest, body.zeta[5])
        };
        let (with, folded) = fold(true);
        let (without, through) = fold(false);
        assert!(with < 0.002, "with self-contact, {with} m deep");
        assert!(folded < 3.0, "joint 6 at {folded} rad");
        assert!(
            through > std::f64::consts::PI && without > 0.01,
            "without, joint 6 reaches {through} rad and the segments overlap {without} m"
        );
    }
}
