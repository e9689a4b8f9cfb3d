//! The ideal-servo engine's contact search: which parts of the placed body are within
//! [`MARGIN`] of which posts, and where. With many posts it asks a
//! [`crate::world::PostGrid`] for the posts near each segment, so that its cost follows the
//! posts near the robot, not the posts in the field.

use super::convex::{self, Near};
use super::shape::{Kinematics, perp};
use crate::body::Segment;
use crate::world::vector::{distance, length};
use crate::world::{Post, PostGrid};
use glam::DVec2;

/// Contacts are kept from this separation on (m), as speculative rows that let the body come
/// up to the surface within the step but not through it.
pub(crate) const MARGIN: f64 = 0.002;

/// Above this many posts, contacts are searched through a [`PostGrid`].
const GRID_ABOVE: usize = 16;

/// How far (m) a post may move from where the grid put it before the grid is built again:
/// the grid's searches reach this much farther.
const GRID_SLACK: f64 = 0.05;

/// One post contact found at the start of a step.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct Touch {
    pub(crate) segment: usize,
    pub(crate) post: usize,
    /// The point on the post's surface, m.
    pub(crate) point: DVec2,
    /// Unit normal from the post toward the segment.
    pub(crate) normal: DVec2,
    /// Surface separation, m: negative when they overlap.
    pub(crate) separation: f64,
}

/// The posts, and what finding their contacts with a body needs.
pub(crate) struct ContactSearch {
    /// The posts, in layout order.
    pub(crate) posts: Vec<Post>,
    /// The robot's reach from the head segment's centre, m: posts farther than this plus
    /// their radius are skipped.
    pub(crate) reach: f64,
    /// With many posts, a grid to find those near each segment.
    pub(crate) grid: Option<PostGrid>,
    /// Per segment: the radius about its centre that holds all its parts, m.
    pub(crate) bounds: Vec<f64>,
    /// With a grid and posts that move, where the grid has each post and its cells' size.
    binned: Option<(Vec<DVec2>, f64)>,
    /// Each post's outline in place, where it is not a disc (empty when all are discs).
    outlines: Vec<Option<Vec<DVec2>>>,
}

impl ContactSearch {
    /// The search for a body of `shapes` among `posts`, which may move if `movable`
    /// ([`Self::move_post`]); `outlines` has each post's outline where it is not a disc (or
    /// is empty).
    pub(crate) fn new(
        shapes: &[Segment],
        posts: Vec<Post>,
        outlines: Vec<Option<Vec<DVec2>>>,
        movable: bool,
    ) -> Self {
        let reach = body_reach(shapes);
        let bounds: Vec<f64> = shapes.iter().map(Segment::reach).collect();
        let largest = bounds.iter().copied().fold(0.0, f64::max);
        let grid = (posts.len() > GRID_ABOVE).then(|| PostGrid::new(&posts, 2.0 * largest));
        let binned = (grid.is_some() && movable)
            .then(|| (posts.iter().map(|p| p.centre).collect(), 2.0 * largest));
        Self {
            posts,
            reach,
            grid,
            bounds,
            binned,
            outlines,
        }
    }

    /// Moves post `p`'s centre to `centre`, building the grid again once a post has moved
    /// more than [`GRID_SLACK`] from where the grid has it.
    pub(crate) fn move_post(&mut self, p: usize, centre: DVec2) {
        let by = centre - self.posts[p].centre;
        self.posts[p].centre = centre;
        if let Some(Some(outline)) = self.outlines.get_mut(p) {
            outline.iter_mut().for_each(|v| *v += by);
        }
        if let Some((binned, cell)) = &mut self.binned
            && distance(binned[p], centre) > GRID_SLACK
        {
            self.grid = Some(PostGrid::new(&self.posts, *cell));
            binned.clear();
            binned.extend(self.posts.iter().map(|p| p.centre));
        }
    }

    /// The contacts between the body `shapes` placed by `k` and the posts, at most one per
    /// (segment, post) pair, ordered by post and then segment.
    pub(crate) fn touches(
        &self,
        shapes: &[Segment],
        k: &Kinematics,
        out: &mut Vec<Touch>,
        pairs: &mut Vec<(u32, u32)>,
    ) {
        out.clear();
        let Some(grid) = &self.grid else {
            for (p, post) in self.posts.iter().enumerate() {
                if distance(post.centre, k.centres[0]) > self.reach + post.radius + MARGIN {
                    continue;
                }
                // Only the segments whose bounding circle comes within the margin: the others
                // have no part that can (the same contacts, found for less).
                for (s, bound) in self.bounds.iter().enumerate() {
                    if distance(post.centre, k.centres[s]) <= bound + post.radius + MARGIN {
                        out.extend(self.touch(shapes, k, s, p));
                    }
                }
            }
            return;
        };
        // Many posts: only those near each segment, in the order the loop above visits them
        // (post, then segment), so that the contact rows, and so the solve, are the same.
        pairs.clear();
        for (s, bound) in self.bounds.iter().enumerate() {
            // Posts that move may be up to the slack from where the grid has them.
            let slack = if self.binned.is_some() {
                GRID_SLACK
            } else {
                0.0
            };
            grid.near(
                k.centres[s],
                bound + grid.max_radius + MARGIN + slack,
                |p| {
                    pairs.push((p as u32, s as u32));
                },
            );
        }
        pairs.sort_unstable();
        for &(p, s) in pairs.iter() {
            out.extend(self.touch(shapes, k, s as usize, p as usize));
        }
    }

    /// The deepest contact between segment `s` of the body placed by `k` and post `p`, if they
    /// are within [`MARGIN`] of each other.
    fn touch(&self, shapes: &[Segment], k: &Kinematics, s: usize, p: usize) -> Option<Touch> {
        if let Some(Some(outline)) = self.outlines.get(p) {
            return touch_outline(&shapes[s], k, s, (p, outline));
        }
        let (post, shape) = (&self.posts[p], &shapes[s]);
        let (centre, axis) = (k.centres[s], k.axes[s]);
        let mut best: Option<Touch> = None;
        let mut consider = |closest: DVec2, inside: Option<DVec2>, radius: f64| {
            let gap = closest - post.centre;
            let (normal, distance) = match inside {
                Some(n) => (n, -length(gap)),
                None => {
                    let d = length(gap);
                    if d < 1e-12 {
                        return;
                    }
                    (gap / d, d)
                }
            };
            let separation = distance - radius - post.radius;
            if separation > MARGIN {
                return;
            }
            if best.is_none_or(|b| separation < b.separation) {
                best = Some(Touch {
                    segment: s,
                    post: p,
                    point: post.centre + normal * post.radius,
                    normal,
                    separation,
                });
            }
        };
        for disc in &shape.discs {
            consider(centre + axis * disc.offset, None, disc.radius);
        }
        // The box: the closest point to the post's centre.
        let middle = centre + axis * shape.box_offset;
        let rel = post.centre - middle;
        let local = DVec2::new(rel.dot(axis), rel.dot(perp(axis)));
        let half = DVec2::new(shape.box_half_length, shape.half_width);
        let clamped = local.clamp(-half, half);
        if clamped == local {
            // The post's centre is inside the box: push out along the nearer side.
            let room = half - local.abs();
            let out = if room.x < room.y {
                axis * -local.x.signum()
            } else {
                perp(axis) * -local.y.signum()
            };
            let surface = post.centre - out * room.x.min(room.y);
            consider(surface, Some(out), 0.0);
        } else {
            consider(
                middle + axis * clamped.x + perp(axis) * clamped.y,
                None,
                0.0,
            );
        }
        best
    }
}

/// [`ContactSearch::touch`] for post `p` with the outline `outline`: the deepest of segment
/// `s`'s discs and box against it, if within [`MARGIN`].
fn touch_outline(
    shape: &Segment,
    k: &Kinematics,
    s: usize,
    (p, outline): (usize, &[DVec2]),
) -> Option<Touch> {
    let (centre, axis) = (k.centres[s], k.axes[s]);
    let corners = box_corners(shape, k, s);
    let parts = shape
        .discs
        .iter()
        .map(|d| convex::disc(centre + axis * d.offset, d.radius, outline))
        .chain(std::iter::once(convex::polygon(&corners, outline)));
    let deepest = parts.fold(None, |best: Option<Near>, n| match best {
        Some(b) if b.separation <= n.separation => Some(b),
        _ => Some(n),
    })?;
    (deepest.separation <= MARGIN).then_some(Touch {
        segment: s,
        post: p,
        point: deepest.point,
        normal: deepest.normal,
        separation: deepest.separation,
    })
}

/// How far a body of `shapes` reaches from its head segment's centre, at the most, m.
pub(crate) fn body_reach(shapes: &[Segment]) -> f64 {
    shapes.iter().map(|s| s.span).sum::<f64>() + shapes[0].half_width * 2.0
}

/// The corners of segment `s`'s box, of shape `shape`, in the body placed by `k`,
/// counter-clockwise.
pub(crate) fn box_corners(shape: &Segment, k: &Kinematics, s: usize) -> [DVec2; 4] {
    let (centre, axis) = (k.centres[s], k.axes[s]);
    let middle = centre + axis * shape.box_offset;
    let (along, across) = (axis * shape.box_half_length, perp(axis) * shape.half_width);
    [
        middle - along - across,
        middle + along - across,
        middle + along + across,
        middle - along + across,
    ]
}
