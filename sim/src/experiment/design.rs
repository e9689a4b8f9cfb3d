//! Designed terrain: a number of posts laid out in a region to steer the robots that cross it,
//! or to sort two gaits apart. A layout is a point of the unit cube (two coordinates a post);
//! [`DesignSetup`] runs a beam of robots through it, and [`super::design_score`] scores their
//! exit headings. The search over layouts is the caller's (`scatter design`); this module only
//! says what a layout is, which ones break the constraints, and what its trials give
//! (`docs/design.md`).

use super::plan::Plan;
use super::setup::{Placement, PlacementBox, Setup};
use super::trial::TrialRecord;
use crate::body::Gait;
use crate::physics::{PhysicsConfig, SimError};
use crate::stats::random::splitmix;
use crate::world::{Post, PostLayout};
use glam::DVec2;
use serde::{Deserialize, Serialize};

/// The most posts a design may lay out: beyond this a trial no longer reads its free stretches
/// from the kept free run, and the search's space grows past what a few hundred trials a
/// generation can explore.
pub const MOST_DESIGN_POSTS: usize = 16;

/// How much a broken constraint costs, in the objective's degrees per metre of shortfall: a
/// centimetre short of the smallest gap costs 10 degrees.
pub const PENALTY_PER_METRE: f64 = 1000.0;

/// The shortfall of the smallest gap a design may keep and still count as keeping it, m (a
/// micrometre): [`Space::repair`] moves posts pressed into a corner apart in ever smaller
/// steps, and can stop a fraction of a micrometre short.
pub const GAP_TOLERANCE: f64 = 1e-6;

/// The rectangle the posts must stand in, whole, `(x, z)` in m. The robots come from `-z`.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct Region {
    /// Corner with the smallest `x` and `z`.
    pub min: DVec2,
    /// Corner with the largest `x` and `z`.
    pub max: DVec2,
}

impl Region {
    /// Its middle.
    pub fn centre(&self) -> DVec2 {
        (self.min + self.max) / 2.0
    }

    /// Its sides `(width, depth)`, m.
    pub fn size(&self) -> DVec2 {
        self.max - self.min
    }
}

/// How a layout's coordinates place its posts.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Family {
    /// Each post anywhere: two coordinates a post, its place in the region.
    #[default]
    Free,
    /// The posts strung evenly along a bent line, a wall with gaps: five coordinates, the
    /// line's middle in the region (two), its direction from `+x` (-90 to 90 degrees), the
    /// posts' spacing (from the gap to three times it, centre to centre with the posts'
    /// diameter) and its bend (a curvature of -10 to 10 per metre).
    Chain,
}

/// How far from the origin a region's corners may be, and how wide a beam, m: a trial counts
/// as escaped 5 m from the origin's side of its posts, so everything stays well inside that.
pub const MOST_REACH: f64 = 2.0;

/// The largest curvature of a [`Family::Chain`], 1/m: bent no tighter than a 10 cm radius.
pub const MOST_BEND: f64 = 10.0;

/// What a design may change: `posts` posts of `radius` in `region`, no two surfaces closer
/// than `gap`, placed as `family` has it.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct Space {
    /// How the coordinates place the posts.
    #[serde(default)]
    pub family: Family,
    /// Where the posts stand.
    pub region: Region,
    /// How many posts.
    pub posts: usize,
    /// Every post's radius, m.
    pub radius: f64,
    /// The smallest gap between two posts' surfaces, m.
    pub gap: f64,
}

impl Space {
    /// Whether this space can hold a design, or why not.
    pub fn check(&self) -> Result<(), String> {
        let size = self.region.size();
        if !(self.radius.is_finite() && self.radius > 0.0 && self.radius <= 0.5) {
            return Err(format!(
                "the posts' radius must be in (0, 0.5] m, not {}",
                self.radius
            ));
        }
        if !(self.gap.is_finite() && (0.0..=1.0).contains(&self.gap)) {
            return Err(format!(
                "the smallest gap must be in [0, 1] m, not {}",
                self.gap
            ));
        }
        if !(1..=MOST_DESIGN_POSTS).contains(&self.posts) {
            return Err(format!(
                "a design lays out 1 to {MOST_DESIGN_POSTS} posts, not {}",
                self.posts
            ));
        }
        let corners = [self.region.min, self.region.max];
        if corners
            .iter()
            .any(|c| !c.is_finite() || c.abs().max_element() > MOST_REACH)
        {
            return Err(format!(
                "the region's corners must be finite, within {MOST_REACH} m of the origin"
            ));
        }
        if size.min_element() < 2.0 * self.radius {
            return Err(format!(
                "the region ({:.3} x {:.3} m) must be at least a post across ({:.3} m) each way",
                size.x,
                size.y,
                2.0 * self.radius
            ));
        }
        // Discs of diameter 2r + gap packed no denser than a random layout reaches.
        let footprint = (2.0 * self.radius + self.gap).powi(2);
        let room = (size.x + self.gap) * (size.y + self.gap);
        if self.posts as f64 * footprint > 0.5 * room {
            return Err(format!(
                "{} posts {:.3} m apart do not fit in a {:.3} x {:.3} m region",
                self.posts, self.gap, size.x, size.y
            ));
        }
        Ok(())
    }

    /// How many coordinates a layout has: two a post, or a chain's five.
    pub fn dimension(&self) -> usize {
        match self.family {
            Family::Free => 2 * self.posts,
            Family::Chain => 5,
        }
    }

    /// Where a search starts by default, in the unit cube, for a target on the side `toward`
    /// points to (its sign). Free posts: the lattice drawn in to the middle 60 % of the region,
    /// so that the first generation's candidates do not start on its edges. A chain: a
    /// straight wall through the middle, slanted 45 degrees toward that side, its gaps the
    /// least allowed (kept whole in the region where it is longer than the region is wide).
    pub fn start(&self, toward: f64) -> Vec<f64> {
        match self.family {
            Family::Free => {
                let lattice = self.coordinates(&Baseline::Lattice.posts(self));
                lattice.iter().map(|u| 0.2 + 0.6 * u).collect()
            }
            Family::Chain => vec![0.5, 0.5, if toward < 0.0 { 0.25 } else { 0.75 }, 0.0, 0.5],
        }
    }

    /// The layout at a point a search samples anywhere: [`fold`]ed into the unit cube, laid
    /// out, and [`Self::repair`]ed to keep the smallest gap.
    pub fn candidate(&self, x: &[f64]) -> Vec<Post> {
        self.repair(&self.layout(&fold(x)))
    }

    /// The layout at `x`, a point of the unit cube, as the family places it (each post kept
    /// whole in the region; coordinates outside `[0, 1]` are clamped).
    pub fn layout(&self, x: &[f64]) -> Vec<Post> {
        match self.family {
            Family::Free => self.free_layout(x),
            Family::Chain => self.chain(x),
        }
    }

    /// The chain at `x` ([`Family::Chain`]).
    fn chain(&self, x: &[f64]) -> Vec<Post> {
        let u = |i: usize| x.get(i).copied().unwrap_or(0.5).clamp(0.0, 1.0);
        let middle = self.region.min + self.region.size() * DVec2::new(u(0), u(1));
        let angle = (u(2) - 0.5) * std::f64::consts::PI;
        let spacing = (2.0 * self.radius + self.gap) * (1.0 + 2.0 * u(3));
        let bend = (u(4) - 0.5) * 2.0 * MOST_BEND;
        let (along, across) = (DVec2::from_angle(angle), DVec2::from_angle(angle).perp());
        let low = self.region.min + self.radius;
        let high = (self.region.max - self.radius).max(low);
        (0..self.posts)
            .map(|k| {
                let t = (k as f64 - (self.posts as f64 - 1.0) / 2.0) * spacing;
                let centre = middle + along * t + across * (bend * t * t / 2.0);
                Post {
                    centre: centre.clamp(low, high),
                    radius: self.radius,
                }
            })
            .collect()
    }

    /// The free layout at `x`: post `k` at `(x[2k], x[2k + 1])` of the unit square, scaled to
    /// where a whole post fits in the region.
    fn free_layout(&self, x: &[f64]) -> Vec<Post> {
        let low = self.region.min + self.radius;
        let span = (self.region.size() - 2.0 * self.radius).max(DVec2::ZERO);
        x.chunks_exact(2)
            .take(self.posts)
            .map(|c| Post {
                centre: low + span * DVec2::new(c[0].clamp(0.0, 1.0), c[1].clamp(0.0, 1.0)),
                radius: self.radius,
            })
            .collect()
    }

    /// The point of the unit cube whose free layout is `posts` (each clamped into the region).
    pub fn coordinates(&self, posts: &[Post]) -> Vec<f64> {
        let low = self.region.min + self.radius;
        let span = (self.region.size() - 2.0 * self.radius).max(DVec2::splat(1e-12));
        posts
            .iter()
            .flat_map(|p| {
                let u = ((p.centre - low) / span).clamp(DVec2::ZERO, DVec2::ONE);
                [u.x, u.y]
            })
            .collect()
    }

    /// How far `posts` break the smallest gap, m: for each pair, how much closer than the gap
    /// their surfaces are.
    pub fn shortfall(&self, posts: &[Post]) -> f64 {
        let mut close = 0.0;
        for (i, a) in posts.iter().enumerate() {
            for b in &posts[i + 1..] {
                let surfaces = a.centre.distance(b.centre) - a.radius - b.radius;
                close += (self.gap - surfaces).max(0.0);
            }
        }
        close
    }

    /// `posts` moved apart until no two are closer than the gap, each staying whole in the
    /// region: each pass moves both posts of a pair too close half the shortfall apart along
    /// the line between them (along `x` if they coincide), up to [`REPAIR_PASSES`] passes. A
    /// layout too crowded to repair keeps some [`Self::shortfall`].
    pub fn repair(&self, posts: &[Post]) -> Vec<Post> {
        let low = self.region.min + self.radius;
        let high = self.region.max - self.radius;
        let mut posts = posts.to_vec();
        let least = 2.0 * self.radius + self.gap;
        for _ in 0..REPAIR_PASSES {
            let mut moved = false;
            for i in 0..posts.len() {
                for j in i + 1..posts.len() {
                    let d = posts[j].centre - posts[i].centre;
                    let distance = d.length();
                    let short = least - distance;
                    if short <= 1e-12 {
                        continue;
                    }
                    let along = if distance > 1e-12 {
                        d / distance
                    } else {
                        DVec2::X
                    };
                    posts[i].centre = (posts[i].centre - along * short / 2.0).clamp(low, high);
                    posts[j].centre = (posts[j].centre + along * short / 2.0).clamp(low, high);
                    moved = true;
                }
            }
            if !moved {
                break;
            }
        }
        posts
    }
}

/// How many passes [`Space::repair`] makes at most.
pub const REPAIR_PASSES: usize = 100;

/// The layouts a design is measured against, each of the space's posts (but the first two).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Baseline {
    /// No posts: a free run.
    Empty,
    /// One post in the region's middle.
    Single,
    /// The posts in one row across the region's middle, evenly spaced.
    Row,
    /// The posts on an even rectangular lattice over the region.
    Lattice,
}

impl Baseline {
    /// Every baseline, in the order reports list them.
    pub const ALL: [Self; 4] = [Self::Empty, Self::Single, Self::Row, Self::Lattice];

    /// Its name in reports.
    pub fn name(self) -> &'static str {
        match self {
            Self::Empty => "no posts",
            Self::Single => "one post",
            Self::Row => "a row",
            Self::Lattice => "a lattice",
        }
    }

    /// Its posts in `space`.
    pub fn posts(self, space: &Space) -> Vec<Post> {
        let (n, r) = (space.posts, space.radius);
        let low = space.region.min + r;
        let span = space.region.size() - 2.0 * r;
        let at = |u: f64, v: f64| Post {
            centre: low + span * DVec2::new(u, v),
            radius: r,
        };
        let even = |i: usize, count: usize| {
            if count == 1 {
                0.5
            } else {
                i as f64 / (count - 1) as f64
            }
        };
        match self {
            Self::Empty => Vec::new(),
            Self::Single => vec![at(0.5, 0.5)],
            Self::Row => (0..n).map(|i| at(even(i, n), 0.5)).collect(),
            Self::Lattice => {
                let size = space.region.size();
                let columns = ((n as f64 * size.x / size.y).sqrt().round() as usize).clamp(1, n);
                let rows = n.div_ceil(columns);
                (0..n)
                    .map(|i| at(even(i % columns, columns), even(i / columns, rows)))
                    .collect()
            }
        }
    }
}

/// A design's set-up: the space, the beam of robots that crosses it, and each gait's
/// calibrated free run (one, or two to sort apart).
/// Not `Clone`: a cloned [`Setup`] keeps no free run, so a clone's trials would each run
/// their own (share one behind an `Arc`). Sent to another thread or a worker, it keeps none
/// either: its trials there share the one the first of them runs.
#[derive(Debug, PartialEq, Serialize, Deserialize)]
pub struct DesignSetup {
    /// What the design may change.
    pub space: Space,
    /// The beam's width, m: the heads start spread evenly at random across it, centred on the
    /// region, and over one undulation in front of it.
    pub beam: f64,
    /// The posts every layout has in front of the region, across the beam's middle, that
    /// spread the beam over headings before it reaches the region ([`Self::with_diffuser`]).
    pub diffuser: Vec<Post>,
    /// Each gait's set-up, without posts, its free run kept.
    gaits: Vec<Setup>,
}

impl DesignSetup {
    /// Calibrates `physics` (its posts are not used) and, to sort, `other` gait beside it.
    pub fn new(
        physics: &PhysicsConfig,
        other: Option<Gait>,
        space: Space,
        beam: f64,
        time_cap: f64,
    ) -> Result<Self, SimError> {
        space.check().map_err(SimError::Invalid)?;
        if !(beam.is_finite() && beam > 0.0 && beam <= MOST_REACH) {
            return Err(SimError::Invalid(format!(
                "the beam's width must be in (0, {MOST_REACH}] m, not {beam}"
            )));
        }
        let side = space.region.centre().x.abs() + beam / 2.0;
        if side > MOST_REACH {
            return Err(SimError::Invalid(format!(
                "the beam reaches {side:.2} m from the origin across; it must stay within \
                 {MOST_REACH} m"
            )));
        }
        let mut bare = physics.clone();
        bare.posts = PostLayout::None;
        let mut physics = vec![bare.clone()];
        if let Some(gait) = other {
            let mut second = bare;
            second.gait = gait;
            physics.push(second);
        }
        let gaits = physics
            .into_iter()
            .map(|p| {
                p.validate()?;
                let setup = Setup::new(p, time_cap)?;
                setup.free_run();
                Ok(setup)
            })
            .collect::<Result<Vec<_>, SimError>>()?;
        Ok(Self {
            space,
            beam,
            diffuser: Vec::new(),
            gaits,
        })
    }

    /// This set-up with a diffuser: a row of `count` posts of the space's radius across the
    /// beam's middle, `gap` m between their surfaces, their centres `ahead` m in front of the
    /// region's front edge (at least a radius and the smallest gap, so no post in the region
    /// comes closer than the gap).
    pub fn with_diffuser(mut self, ahead: f64, count: usize, gap: f64) -> Result<Self, SimError> {
        let (r, least) = (self.space.radius, self.space.radius + self.space.gap);
        if !(ahead.is_finite() && ahead >= least && ahead <= MOST_REACH) {
            return Err(SimError::Invalid(format!(
                "the diffuser must stand {least:.3} to {MOST_REACH} m in front of the region, \
                 not {ahead} m"
            )));
        }
        // Beyond this many posts in all, a trial no longer reads the kept free run.
        let room = MOST_DESIGN_POSTS - self.space.posts;
        if !((1..=room).contains(&count) && gap.is_finite() && gap > 0.0) {
            return Err(SimError::Invalid(format!(
                "a diffuser beside {} posts is 1 to {room} posts with a gap above 0 m, not \
                 {count} posts {gap} m apart",
                self.space.posts
            )));
        }
        let region = self.space.region;
        let spacing = 2.0 * r + gap;
        let posts: Vec<Post> = (0..count)
            .map(|k| Post {
                centre: DVec2::new(
                    region.centre().x + (k as f64 - (count as f64 - 1.0) / 2.0) * spacing,
                    region.min.y - ahead,
                ),
                radius: r,
            })
            .collect();
        if posts
            .iter()
            .any(|p| p.centre.abs().max_element() + r > MOST_REACH)
        {
            return Err(SimError::Invalid(format!(
                "the diffuser must stay within {MOST_REACH} m of the origin"
            )));
        }
        self.diffuser = posts;
        Ok(self)
    }

    /// How many gaits cross the region (2 when sorting).
    pub fn gaits(&self) -> usize {
        self.gaits.len()
    }

    /// The second gait, the one sorted against the first, if there is one.
    pub fn other_gait(&self) -> Option<Gait> {
        self.gaits.get(1).map(|s| s.physics.gait)
    }

    /// Every post a layout of `posts` stands with: the diffuser's first, then `posts`.
    pub fn laid(&self, posts: &[Post]) -> Vec<Post> {
        self.diffuser.iter().chain(posts).copied().collect()
    }

    /// Gait `k`'s set-up with `posts` (and the diffuser, if there is one), its heads in the
    /// beam: the box's front edge as far in front of the region (or the diffuser) as a set-up
    /// keeps it in front of its posts, so no layout touches a robot at the start, and every
    /// layout's trials start alike.
    pub fn setup(&self, k: usize, posts: &[Post]) -> Setup {
        let base = &self.gaits[k];
        let b = base.placement_box;
        // Without posts the row's front is at z = 0: the box's back edge is the clearance.
        let clearance = b.min.y + b.size.y;
        let region = self.space.region;
        let front = self
            .diffuser
            .iter()
            .map(|d| d.centre.y - d.radius)
            .fold(region.min.y, f64::min);
        let placement_box = PlacementBox {
            min: DVec2::new(
                region.centre().x - base.mean_offset - self.beam / 2.0,
                front + clearance - b.size.y,
            ),
            size: DVec2::new(self.beam, b.size.y),
        };
        let bare = posts.is_empty() && self.diffuser.is_empty();
        let layout = PostLayout::Custom {
            posts: self.laid(posts),
        };
        let mut setup = base.with_posts(layout, placement_box);
        if bare {
            // No posts: the trial still crosses the region before its run-out counts.
            setup.row_front = region.min.y;
            setup.row_back = region.max.y;
        } else if !self.diffuser.is_empty() {
            // Behind a diffuser every layout's trials cross the whole region, whatever
            // stands in it.
            setup.row_back = setup.row_back.max(region.max.y);
        }
        setup
    }

    /// Each gait's plan of `trials` trials through `posts` from `seed`: trial `i` of every gait
    /// and every layout starts at the same place in the beam (common random numbers).
    pub fn plans(&self, posts: &[Post], seed: u64, trials: u64) -> Vec<Plan> {
        (0..self.gaits.len())
            .map(|k| Plan::new(self.setup(k, posts), Placement::Random, seed, trials))
            .collect()
    }

    /// Runs [`Self::plans`] on this thread, gait by gait, in index order.
    pub fn run(&self, posts: &[Post], seed: u64, trials: u64) -> Vec<Vec<TrialRecord>> {
        self.plans(posts, seed, trials)
            .iter()
            .map(|plan| plan.indices().map(|i| plan.run(i)).collect())
            .collect()
    }
}

/// `x` folded into the unit cube, each coordinate reflected at 0 and 1 as often as it takes:
/// a search samples the whole space, and a point outside the region is the layout at its
/// mirror image rather than a penalty, which would add a cliff to a noisy objective.
pub fn fold(x: &[f64]) -> Vec<f64> {
    x.iter()
        .map(|&u| {
            let t = u.rem_euclid(2.0);
            if t > 1.0 { 2.0 - t } else { t }
        })
        .collect()
}

/// The seed of a search's generation `generation` (from 0): every candidate of a generation
/// runs the same starts, and each generation new ones.
pub fn generation_seed(seed: u64, generation: u64) -> u64 {
    splitmix(seed ^ splitmix(generation.wrapping_add(1)))
}

/// The seed of the trials a search picks its layout on, among the means it went through: none
/// of the first `generations` generations' seeds.
pub fn selection_seed(seed: u64, generations: u64) -> u64 {
    unused(
        splitmix(seed ^ 0x7069_636b_2074_7269),
        &generation_seeds(seed, generations),
    )
}

/// The seed of the fresh trials a design is verified on: none of the first `generations`
/// generations' seeds, nor the selection's ([`selection_seed`]).
pub fn fresh_seed(seed: u64, generations: u64) -> u64 {
    let mut used = generation_seeds(seed, generations);
    used.push(selection_seed(seed, generations));
    unused(splitmix(seed ^ 0x6672_6573_6820_7472), &used)
}

/// The seeds of the first `generations` generations.
fn generation_seeds(seed: u64, generations: u64) -> Vec<u64> {
    (0..generations).map(|g| generation_seed(seed, g)).collect()
}

/// `first`, or the first seed after it (stepping by [`splitmix`]) that is not `used`.
fn unused(first: u64, used: &[u64]) -> u64 {
    let mut seed = first;
    while used.contains(&seed) {
        seed = splitmix(seed);
    }
    seed
}

#[cfg(test)]
mod tests;
