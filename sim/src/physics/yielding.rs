//! Posts that yield ([`Give`]): each a disc that slides on the floor against Coulomb friction
//! and is held to where it stood by an optional spring and damper, each post in its own way
//! or fixed. A post does not turn.
//!
//! Over a step of `dt` a post's velocity `u'` solves
//!
//! `m (u' - u) = -dt (k (x + dt u') + c u' + D u') + J`,
//!
//! where `x` is its offset from where it stood, `J` the impulse the robot gives it, `k` and
//! `c` the tether's spring and damper, and `D` the floor's secant damping at its speed, capped
//! so that the floor never pushes harder than `mu m g`: the robot's own ground law, with a
//! steep viscous law below [`CREEP`] standing in for static friction. So
//! `u' = free + J / mass`, with the effective `mass = m + dt (c + D) + dt^2 k` and
//! `free = (m u - dt k x) / mass`: the engine couples each contact row to its post through
//! these two numbers, and a very heavy or very stiff post is the fixed one.

use crate::world::vector::length;
use crate::world::{Give, Post};
use glam::DVec2;

/// Standard gravity, m/s^2: the floor's normal force on a post is its weight.
pub(crate) const GRAVITY: f64 = 9.81;

/// Below this speed (m/s) the floor's friction is viscous, `mu m g u / CREEP`: a post pushed
/// by less than its friction creeps at most this fast.
pub(crate) const CREEP: f64 = 1e-3;

/// A post slower than this (m/s), and if tethered nearer than this (m) to where it stood, is
/// at rest, and is put there: still, and on its tether back where it stood.
const REST: f64 = 1e-9;

/// One post that moves over the current step.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct Moving {
    /// The post's index.
    pub(crate) post: usize,
    /// The floor's secant damping, N s/m.
    damping: f64,
    /// The effective mass over the step, kg.
    pub(crate) mass: f64,
    /// The velocity the step gives it without the robot, m/s.
    pub(crate) free: DVec2,
}

/// The posts' motion.
pub(crate) struct Yielding {
    /// How each post yields (`None`: it is fixed).
    gives: Vec<Option<Give>>,
    /// Where each post stood, m.
    anchors: Vec<DVec2>,
    /// Each post's offset from there, m.
    offsets: Vec<DVec2>,
    /// Each post's velocity, m/s.
    velocities: Vec<DVec2>,
    /// The posts not at rest, in order.
    awake: Vec<usize>,
    /// The posts that move over the current step, in order.
    pub(crate) moving: Vec<Moving>,
}

impl Yielding {
    /// `posts` at rest where they stand, each yielding as `gives` says.
    pub(crate) fn new(gives: Vec<Option<Give>>, posts: &[Post]) -> Self {
        Self {
            gives,
            anchors: posts.iter().map(|p| p.centre).collect(),
            offsets: vec![DVec2::ZERO; posts.len()],
            velocities: vec![DVec2::ZERO; posts.len()],
            awake: Vec::new(),
            moving: Vec::new(),
        }
    }

    /// Starts a step of `dt` in which the robot touches the posts `touched` (in order, each
    /// maybe more than once): every post that moves over it, touched (and not fixed) or
    /// awake.
    pub(crate) fn begin(&mut self, touched: impl Iterator<Item = usize>, dt: f64) {
        self.moving.clear();
        let mut touched = touched.peekable();
        let mut awake = self.awake.iter().copied().peekable();
        loop {
            let post = match (touched.peek(), awake.peek()) {
                (None, None) => break,
                (Some(&t), Some(&a)) => t.min(a),
                (Some(&t), None) => t,
                (None, Some(&a)) => a,
            };
            while touched.next_if(|&t| t == post).is_some() {}
            while awake.next_if(|&a| a == post).is_some() {}
            let Some(give) = self.gives[post] else {
                continue;
            };
            let speed = length(self.velocities[post]);
            let damping = friction(&give) / speed.max(CREEP);
            self.moving.push(self.moving_with(post, give, damping, dt));
        }
    }

    /// `post`'s effective mass and free velocity over a step of `dt`, yielding as `g` with
    /// floor damping `damping`.
    fn moving_with(&self, post: usize, g: Give, damping: f64, dt: f64) -> Moving {
        let mass = g.mass + dt * (g.damping + damping) + dt * dt * g.stiffness;
        let momentum = self.velocities[post] * g.mass - self.offsets[post] * (dt * g.stiffness);
        Moving {
            post,
            damping,
            mass,
            free: momentum / mass,
        }
    }

    /// Where `post` is among the moving ones, if it moves.
    pub(crate) fn slot(&self, post: usize) -> Option<usize> {
        self.moving.binary_search_by_key(&post, |m| m.post).ok()
    }

    /// Where the floor's cap binds at the velocities `after` (one per moving post), lowers
    /// its damping to cap / speed. Returns whether any damping changed.
    pub(crate) fn cap(&mut self, after: &[DVec2], dt: f64) -> bool {
        let mut changed = false;
        for (i, &u) in after.iter().enumerate() {
            let (m, speed) = (self.moving[i], length(u));
            let Some(give) = self.gives[m.post] else {
                continue;
            };
            let cap = friction(&give);
            if m.damping * speed > cap * (1.0 + 1e-9) {
                self.moving[i] = self.moving_with(m.post, give, cap / speed, dt);
                changed = true;
            }
        }
        changed
    }

    /// Ends the step: each moving post takes its velocity from `after` and moves by it over
    /// `dt`. Calls `moved` with each post's index and new centre.
    pub(crate) fn finish(&mut self, after: &[DVec2], dt: f64, mut moved: impl FnMut(usize, DVec2)) {
        self.awake.clear();
        for (m, &u) in self.moving.iter().zip(after) {
            let p = m.post;
            let mut x = self.offsets[p] + u * dt;
            let mut u = u;
            let tethered = self.gives[p].is_some_and(|g| g.stiffness > 0.0);
            if length(u) < REST && (!tethered || length(x) < REST) {
                u = DVec2::ZERO;
                if tethered {
                    x = DVec2::ZERO;
                }
            } else {
                self.awake.push(p);
            }
            self.offsets[p] = x;
            self.velocities[p] = u;
            moved(p, self.anchors[p] + x);
        }
    }

    /// Puts every post back at rest where it stood. Calls `moved` for each that had moved.
    pub(crate) fn reset(&mut self, mut moved: impl FnMut(usize, DVec2)) {
        for p in 0..self.anchors.len() {
            if self.offsets[p] != DVec2::ZERO || self.velocities[p] != DVec2::ZERO {
                self.offsets[p] = DVec2::ZERO;
                self.velocities[p] = DVec2::ZERO;
                moved(p, self.anchors[p]);
            }
        }
        self.awake.clear();
        self.moving.clear();
    }

    /// Whether every post is at rest (a tethered one where it stood, a sliding one wherever
    /// it stopped).
    pub(crate) fn at_rest(&self) -> bool {
        self.awake.is_empty()
    }

    /// Each post's velocity, m/s.
    pub(crate) fn velocities(&self) -> &[DVec2] {
        &self.velocities
    }
}

/// The floor's largest force on a post that yields as `give`, N.
fn friction(give: &Give) -> f64 {
    give.floor_friction * give.mass * GRAVITY
}

#[cfg(test)]
mod tests {
    use super::*;

    fn post() -> Vec<Post> {
        vec![Post {
            centre: DVec2::new(1.0, 2.0),
            radius: 0.02,
        }]
    }

    /// Steps the lone post `n` times of `dt` with no robot, returning its offsets.
    fn coast(y: &mut Yielding, n: usize, dt: f64) -> Vec<DVec2> {
        let mut out = Vec::new();
        for _ in 0..n {
            y.begin(std::iter::empty(), dt);
            let mut after: Vec<DVec2> = y.moving.iter().map(|m| m.free).collect();
            for _ in 0..4 {
                if !y.cap(&after, dt) {
                    break;
                }
                after = y.moving.iter().map(|m| m.free).collect();
            }
            y.finish(&after, dt, |_, c| out.push(c - DVec2::new(1.0, 2.0)));
        }
        out
    }

    #[test]
    fn a_sliding_post_stops_where_coulomb_friction_stops_it() {
        // 0.2 kg at 0.3 m/s against mu = 0.4: it stops after u^2 / (2 mu g) = 11.5 mm.
        let mut y = Yielding::new(vec![Some(Give::sliding(0.2, 0.4))], &post());
        y.velocities[0] = DVec2::new(0.3, 0.0);
        y.awake.push(0);
        let path = coast(&mut y, 2000, 1e-4);
        let stop = 0.3 * 0.3 / (2.0 * 0.4 * GRAVITY);
        let end = path.last().expect("it coasted").x;
        assert!((end - stop).abs() < 2e-4, "{end} against {stop}");
    }

    #[test]
    fn a_tethered_post_rings_at_its_frequency_and_comes_to_rest() {
        // 0.1 kg on 40 N/m: 20 rad/s, a period of 0.314 s; lightly damped.
        let mut y = Yielding::new(vec![Some(Give::tethered(0.1, 40.0, 0.02))], &post());
        y.offsets[0] = DVec2::new(0.01, 0.0);
        y.awake.push(0);
        let path = coast(&mut y, 3000, 1e-4);
        // The first return through zero, at a quarter period.
        let quarter = path.iter().position(|x| x.x < 0.0).expect("it swings back") as f64 * 1e-4;
        let expected = std::f64::consts::FRAC_PI_2 / 20.0;
        assert!(
            (quarter - expected).abs() < 2e-3,
            "{quarter} against {expected}"
        );
        let mut y = Yielding::new(vec![Some(Give::tethered(0.1, 40.0, 1.0))], &post());
        y.offsets[0] = DVec2::new(0.01, 0.0);
        y.awake.push(0);
        coast(&mut y, 100_000, 1e-3);
        assert!(y.at_rest(), "{:?}", y.offsets);
    }
}
