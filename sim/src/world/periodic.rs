//! Obstacles on a periodic floor: a square about the origin whose edges join, so that a body
//! near one edge meets the obstacles standing near the opposite one. A body's search for
//! obstacles sees the floor's own obstacles and their images across its edges and corners
//! that stand within its reach of the square.

use super::layout::PostLayout;
use super::obstacles::Obstacle;
use glam::DVec2;

/// The displacement `d` (m) on a periodic floor `side` m a side, taken to its nearest image:
/// the shortest way from one point to another across the floor's edges.
pub fn nearest_image(d: DVec2, side: f64) -> DVec2 {
    d - side * (d / side).round()
}

/// A periodic floor's obstacles with their images.
#[derive(Clone, Debug, PartialEq)]
pub struct Imaged {
    /// The floor's obstacles, in layout order, then their images.
    pub layout: PostLayout,
    /// For each obstacle of [`Self::layout`], the floor's obstacle it is (or is an image of).
    pub origin: Vec<usize>,
}

/// The obstacles of `layout`, standing in the square `side` m a side about the origin,
/// followed by each one's images across the square's edges and corners that come within
/// `reach` m of the square (by their own reach as well): every obstacle a body reaching no
/// farther than `reach` from a point in the square can touch ([`PostLayout::obstacles`]: a
/// layout of posts becomes one of discs that yield as every post does).
pub fn with_images(layout: &PostLayout, side: f64, reach: f64) -> Imaged {
    let obstacles = layout.obstacles();
    let mut all = obstacles.clone();
    let mut origin: Vec<usize> = (0..obstacles.len()).collect();
    let shifts = [-1.0, 0.0, 1.0]
        .into_iter()
        .flat_map(|i| [-1.0, 0.0, 1.0].map(|j| side * DVec2::new(i, j)))
        .filter(|s| *s != DVec2::ZERO);
    for shift in shifts {
        for (k, o) in obstacles.iter().enumerate() {
            let centre = o.centre + shift;
            let within = side / 2.0 + reach + o.shape.reach();
            if centre.x.abs() <= within && centre.y.abs() <= within {
                all.push(Obstacle {
                    centre,
                    ..o.clone()
                });
                origin.push(k);
            }
        }
    }
    Imaged {
        layout: PostLayout::Obstacles { obstacles: all },
        origin,
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::world::Post;

    #[test]
    fn images_stand_across_the_edges_within_reach() {
        let posts = PostLayout::Custom {
            posts: vec![
                // Near the right edge: one image across the left.
                Post {
                    centre: DVec2::new(1.8, 0.0),
                    radius: 0.05,
                },
                // Near a corner: images across both edges and the corner.
                Post {
                    centre: DVec2::new(-1.9, -1.9),
                    radius: 0.02,
                },
                // In the middle: none.
                Post {
                    centre: DVec2::ZERO,
                    radius: 0.05,
                },
            ],
        };
        let imaged = with_images(&posts, 4.0, 0.5);
        assert_eq!(imaged.origin, vec![0, 1, 2, 0, 1, 1, 1]);
        let centres: Vec<DVec2> = imaged.layout.posts().iter().map(|p| p.centre).collect();
        assert!(centres[3].distance(DVec2::new(-2.2, 0.0)) < 1e-12);
        assert!(centres[6].distance(DVec2::new(2.1, 2.1)) < 1e-12);
        // Every image is its obstacle moved by whole sides.
        for (c, &k) in centres.iter().zip(&imaged.origin) {
            let by = (*c - centres[k]) / 4.0;
            assert!(by.distance(by.round()) < 1e-12, "{c}");
        }
        // With less reach, the post near the right edge has no image.
        assert_eq!(with_images(&posts, 4.0, 0.1).origin, vec![0, 1, 2, 1, 1, 1]);
    }
}
