//! Where the posts stand: none, one, a row, a custom list, a field of them, or obstacles of any shape
//! ([`super::fields`]).

use super::fields::{Lattice, RandomField, Rows};
use super::obstacles::{Obstacle, Shape};
use super::posts::{Give, POST_RADIUS, Post};
use glam::DVec2;
use serde::{Deserialize, Serialize};

/// Where the posts stand. Rows run along `x`, perpendicular to the robot's initial heading.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(tag = "kind", rename_all = "snake_case")]
pub enum PostLayout {
    /// No posts: a free run.
    None,
    /// One post at the origin.
    Single {
        /// Radius in m.
        radius: f64,
    },
    /// `count` evenly spaced posts centred on the origin.
    Row {
        /// Number of posts (the paper's row has five).
        count: usize,
        /// The gap `d` between neighbouring post *surfaces*, in m; centre to centre is
        /// `d + 2 r`.
        gap: f64,
        /// Radius in m.
        radius: f64,
    },
    /// Any posts, each with its own position and radius.
    Custom {
        /// The posts.
        posts: Vec<Post>,
    },
    /// Several rows, one behind another, optionally staggered.
    Rows(Rows),
    /// A square or triangular lattice.
    Lattice(Lattice),
    /// A random field (random sequential adsorption).
    Random(RandomField),
    /// Obstacles of any shape (discs, rectangles, walls, convex polygons, ellipses), each
    /// laid out as a post of its reach ([`Obstacle::bounds`]).
    Obstacles {
        /// The obstacles.
        obstacles: Vec<Obstacle>,
    },
}

impl Default for PostLayout {
    fn default() -> Self {
        Self::Single {
            radius: POST_RADIUS,
        }
    }
}

impl PostLayout {
    /// The paper's five-post row with gap `gap` (m) and the standard radius.
    pub fn row_of_five(gap: f64) -> Self {
        Self::Row {
            count: 5,
            gap,
            radius: POST_RADIUS,
        }
    }

    /// The first post's radius, m, or the paper's [`POST_RADIUS`] if there is none: the
    /// post the particle model collides with.
    pub fn first_radius(&self) -> f64 {
        self.posts().first().map_or(POST_RADIUS, |p| p.radius)
    }

    /// The posts of this layout.
    pub fn posts(&self) -> Vec<Post> {
        match self {
            Self::None => Vec::new(),
            Self::Single { radius } => vec![Post {
                centre: DVec2::ZERO,
                radius: *radius,
            }],
            Self::Row { count, gap, radius } => {
                let pitch = gap + 2.0 * radius;
                let middle = (*count as f64 - 1.0) / 2.0;
                (0..*count)
                    .map(|i| Post {
                        centre: DVec2::new((i as f64 - middle) * pitch, 0.0),
                        radius: *radius,
                    })
                    .collect()
            }
            Self::Custom { posts } => posts.clone(),
            Self::Rows(rows) => rows.posts(),
            Self::Lattice(lattice) => lattice.posts(),
            Self::Random(field) => field.posts(),
            Self::Obstacles { obstacles } => obstacles.iter().map(Obstacle::bounds).collect(),
        }
    }

    /// The obstacles of this layout: its obstacles as they are, or its posts as discs that
    /// yield as every post does.
    pub fn obstacles(&self) -> Vec<Obstacle> {
        match self {
            Self::Obstacles { obstacles } => obstacles.clone(),
            other => other
                .posts()
                .into_iter()
                .map(|p| Obstacle {
                    centre: p.centre,
                    shape: Shape::Disc { radius: p.radius },
                    give: None,
                    fixed: false,
                })
                .collect(),
        }
    }

    /// Each post's outline in place (a convex polygon, counter-clockwise), where it is not a
    /// disc; empty when every post is one.
    pub fn outlines(&self) -> Vec<Option<Vec<DVec2>>> {
        let Self::Obstacles { obstacles } = self else {
            return Vec::new();
        };
        self.local_outlines()
            .into_iter()
            .zip(obstacles)
            .map(|(outline, o)| Some(outline?.into_iter().map(|v| o.centre + v).collect()))
            .collect()
    }

    /// [`Self::outlines`] about each post's centre (where a post that yields takes it along).
    pub fn local_outlines(&self) -> Vec<Option<Vec<DVec2>>> {
        match self {
            Self::Obstacles { obstacles }
                if obstacles
                    .iter()
                    .any(|o| !matches!(o.shape, Shape::Disc { .. })) =>
            {
                obstacles.iter().map(|o| o.shape.outline()).collect()
            }
            _ => Vec::new(),
        }
    }

    /// How each obstacle yields of its own, in place of how every post does
    /// ([`Obstacle::own_way`]: `None` as every post does); empty for a layout of posts,
    /// which all yield alike.
    pub fn own_ways(&self) -> Vec<Option<Option<Give>>> {
        match self {
            Self::Obstacles { obstacles } => obstacles.iter().map(Obstacle::own_way).collect(),
            _ => Vec::new(),
        }
    }

    /// Whether this is a field of posts (several rows, a lattice or a random field), made by
    /// a recipe rather than listed.
    pub fn is_field(&self) -> bool {
        matches!(self, Self::Rows(_) | Self::Lattice(_) | Self::Random(_))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn row_gap_is_between_surfaces() {
        let posts = PostLayout::row_of_five(0.069).posts();
        assert_eq!(posts.len(), 5);
        let pitch = posts[1].centre.x - posts[0].centre.x;
        assert!((pitch - (0.069 + 2.0 * POST_RADIUS)).abs() < 1e-12);
        assert!(
            posts[2].centre.length() < 1e-12,
            "the middle post is at the origin"
        );
    }
}
