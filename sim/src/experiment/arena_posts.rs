//! Posts standing in a crowd's arena (`super::arena`, `docs/many-robots.md`): a random field of
//! equal posts over the floor (less a margin along the walls, if walled; repeating across
//! the edges, if periodic), laid out for each run once its robots are placed, less the posts
//! within reach of their starts.

use crate::physics::SimError;
use crate::physics::config::MOST_OBSTACLES;
use crate::world::periodic::nearest_image;
use crate::world::vector::length;
use crate::world::{Density, Obstacle, Post, PostLayout, RandomField, Shape};
use glam::DVec2;
use serde::{Deserialize, Serialize};

/// The least gap between two posts' surfaces in an arena, m: room for a robot's body.
pub const POST_GAP: f64 = 0.1;
/// How far (m) posts' centres keep from the walls: room for a robot to pass.
const CLEAR_OF_WALLS: f64 = 0.15;
/// The share of a floor that discs placed at random, each where it overlaps none before it,
/// cover once no more fit (random sequential adsorption's jamming limit).
const JAMMING: f64 = 0.547;

/// Posts standing in an arena: a random field of equal posts (random sequential adsorption,
/// [`POST_GAP`] apart at the least, across a periodic floor's edges too), laid out afresh for
/// each run's seed.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct ArenaPosts {
    /// The posts' cross-sections' share of the floor they stand on.
    pub area_fraction: f64,
    /// Their radius, m.
    pub radius: f64,
}

impl ArenaPosts {
    /// Whether they can stand in an arena `side` m a side (periodic or not) with `walls`
    /// pieces of wall, or why not: 0.1 to 30 % of its floor, and no more than random
    /// placement [`POST_GAP`] apart can cover; each 0.5 to 10 cm in radius; and with the walls
    /// no more obstacles than a layout may hold.
    pub fn check(&self, arena: (f64, bool), walls: usize) -> Result<(), SimError> {
        if !(0.001..=0.3).contains(&self.area_fraction) {
            return Err(SimError::Invalid(format!(
                "the posts' area fraction must be 0.001 to 0.3, got {}",
                self.area_fraction
            )));
        }
        if !(0.005..=0.1).contains(&self.radius) {
            return Err(SimError::Invalid(format!(
                "the posts' radius must be 0.005 to 0.1 m, got {}",
                self.radius
            )));
        }
        // Each post keeps a disc of half the least gap about it clear of every other's.
        let room = self.radius / (self.radius + POST_GAP / 2.0);
        let most = JAMMING * room * room;
        if self.area_fraction > most {
            return Err(SimError::Invalid(format!(
                "posts of {} m at least {POST_GAP} m apart cover at most {most:.3} of a floor at \
                 random, not {}",
                self.radius, self.area_fraction
            )));
        }
        let inner = floor_side(arena);
        let most = MOST_OBSTACLES.saturating_sub(walls);
        let asked =
            self.area_fraction * inner * inner / (std::f64::consts::PI * self.radius * self.radius);
        if asked > most as f64 {
            return Err(SimError::Invalid(format!(
                "{asked:.0} posts would stand in the arena, and it holds at most {most} (with its \
                 walls, {MOST_OBSTACLES} obstacles): fewer or larger posts, or a smaller arena"
            )));
        }
        Ok(())
    }

    /// The share of an arena `side` m a side (periodic or not) that `posts` (laid out by
    /// [`Self::field`]) cover of the floor they stand on.
    pub fn covered(arena: (f64, bool), posts: &[Post]) -> f64 {
        let inner = floor_side(arena);
        posts
            .iter()
            .map(|p| std::f64::consts::PI * p.radius * p.radius)
            .sum::<f64>()
            / (inner * inner)
    }

    /// The posts in an arena `side` m a side about the origin (periodic or not), from `seed`,
    /// less those within `clear` m of a post's surface of any of `starts` (the robots'
    /// segment centres; across a periodic floor's edges too).
    pub fn field(
        &self,
        (side, periodic): (f64, bool),
        seed: u64,
        (starts, clear): (&[DVec2], f64),
    ) -> Vec<Post> {
        let inner = floor_side((side, periodic));
        let field = RandomField {
            density: Density::AreaFraction(self.area_fraction),
            radius_min: self.radius,
            radius_max: self.radius,
            min_gap: POST_GAP,
            width: inner,
            depth: inner,
            seed,
        };
        // The field fills z from 0 to its depth; the arena is centred on the origin.
        let posts = if periodic {
            field.periodic_posts()
        } else {
            field.posts()
        };
        posts
            .into_iter()
            .map(|post| Post {
                centre: post.centre - DVec2::new(0.0, inner / 2.0),
                ..post
            })
            .filter(|post| {
                starts
                    .iter()
                    .all(|c| apart(*c, post.centre, periodic.then_some(side)) > post.radius + clear)
            })
            .collect()
    }
}

/// The side of the square an arena's posts stand in, m: the floor less a margin along its
/// walls, or the whole of a periodic floor.
fn floor_side((side, periodic): (f64, bool)) -> f64 {
    if periodic {
        side
    } else {
        side - 2.0 * CLEAR_OF_WALLS
    }
}

/// How far apart two points are on an arena's floor, m: across its edges, if it is periodic
/// with that side.
pub(crate) fn apart(a: DVec2, b: DVec2, periodic: Option<f64>) -> f64 {
    let d = b - a;
    length(periodic.map_or(d, |side| nearest_image(d, side)))
}

/// Stands `posts` in `layout` (an arena's walls, or none), after the walls: the layout
/// becomes one of obstacles if it has posts to stand.
pub fn stand(layout: &mut PostLayout, posts: &[Post]) {
    if posts.is_empty() {
        return;
    }
    if *layout == PostLayout::None {
        *layout = PostLayout::Obstacles {
            obstacles: Vec::new(),
        };
    }
    if let PostLayout::Obstacles { obstacles } = layout {
        obstacles.extend(posts.iter().map(|p| Obstacle {
            centre: p.centre,
            shape: Shape::Disc { radius: p.radius },
            give: None,
            fixed: true,
        }));
    }
}

/// The walls' thickness, m.
const WALL: f64 = 0.02;
/// The longest piece of wall, m (an obstacle reaches at most 1 m from its centre).
const WALL_PIECE: f64 = 1.9;

/// The four walls of an arena `side` m a side inside, in pieces of at most [`WALL_PIECE`].
pub(crate) fn walls(side: f64) -> PostLayout {
    let pieces = (side / WALL_PIECE).ceil().max(1.0) as usize;
    let piece = side / pieces as f64;
    let out = (side + WALL) / 2.0;
    let mut obstacles = Vec::new();
    for k in 0..pieces {
        let along = -side / 2.0 + piece * (k as f64 + 0.5);
        for (centre, angle) in [
            (DVec2::new(along, -out), 0.0),
            (DVec2::new(along, out), 0.0),
            (DVec2::new(-out, along), std::f64::consts::FRAC_PI_2),
            (DVec2::new(out, along), std::f64::consts::FRAC_PI_2),
        ] {
            obstacles.push(Obstacle {
                centre,
                shape: Shape::Wall {
                    length: piece + WALL,
                    thickness: WALL,
                    angle,
                },
                give: None,
                fixed: true,
            });
        }
    }
    PostLayout::Obstacles { obstacles }
}
