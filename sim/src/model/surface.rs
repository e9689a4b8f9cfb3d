//! What the particle model's head meets: a post's disc, or an obstacle's outline (a convex
//! polygon). The head is a disc of some radius, so it touches a surface when its centre comes
//! within that radius of it, and it slides along the surface offset by its radius: along a
//! polygon's faces, and round its corners on arcs.
//!
//! For a disc the model's geometry is exact (an arc about the post's centre). For a polygon,
//! entry is exact (each face and corner is solved for), and a slide is the tangential step put
//! back on the offset surface, exact along a face and within the step's square round a corner.

use crate::world::{Post, PostLayout, polygon};
use glam::DVec2;

/// A surface the head meets.
#[derive(Clone, Debug, PartialEq)]
pub enum Surface {
    /// A post: a disc.
    Disc(Post),
    /// An obstacle's outline in place: a convex polygon, counter-clockwise, about `centre`
    /// (where its impact location is measured from).
    Polygon {
        /// The obstacle's centre, m.
        centre: DVec2,
        /// Its vertices in place, counter-clockwise, m.
        outline: Vec<DVec2>,
    },
}

impl Surface {
    /// The surfaces of `layout`'s posts, in order: each post's disc, or its outline where it
    /// has one.
    pub fn of_layout(layout: &PostLayout) -> Vec<Self> {
        Self::placed(&layout.posts(), &layout.local_outlines())
    }

    /// The surfaces of `posts`, each with its outline in `outlines` about its centre where it
    /// has one ([`PostLayout::local_outlines`]), a disc where it has none.
    pub fn placed(posts: &[Post], outlines: &[Option<Vec<DVec2>>]) -> Vec<Self> {
        posts
            .iter()
            .enumerate()
            .map(|(k, post)| match outlines.get(k) {
                Some(Some(outline)) => Self::Polygon {
                    centre: post.centre,
                    outline: outline.iter().map(|&v| post.centre + v).collect(),
                },
                _ => Self::Disc(*post),
            })
            .collect()
    }

    /// The centre impact locations are measured from, m.
    pub fn centre(&self) -> DVec2 {
        match self {
            Self::Disc(post) => post.centre,
            Self::Polygon { centre, .. } => *centre,
        }
    }

    /// When, within `h`, a head disc of `radius` at `p` moving at `v` first touches this
    /// surface (`None` if it does not, or touches it moving away).
    pub(crate) fn entry_time(&self, p: DVec2, v: DVec2, radius: f64, h: f64) -> Option<f64> {
        let outline = match self {
            Self::Disc(post) => return disc_entry(p - post.centre, v, radius + post.radius, h),
            Self::Polygon { outline, .. } => outline,
        };
        let (q, d) = closest(outline, p);
        if d <= radius {
            // Touching already (or inside): entering if it moves into the surface.
            let out = if d > 0.0 { p - q } else { p - self.centre() };
            return (out.dot(v) < 0.0).then_some(0.0);
        }
        let faces = polygon::edges(outline).filter_map(|(a, b)| {
            let edge = b - a;
            let out = DVec2::new(edge.y, -edge.x).normalize();
            let closing = v.dot(out);
            let gap = (p - a).dot(out) - radius;
            if closing >= 0.0 || gap < 0.0 {
                return None;
            }
            let s = gap / -closing;
            (0.0..=1.0)
                .contains(&polygon::along(p + v * s, a, b))
                .then_some(s)
        });
        let corners = outline
            .iter()
            .filter_map(|&c| disc_entry(p - c, v, radius, h));
        faces
            .chain(corners)
            .filter(|&s| s <= h)
            .min_by(f64::total_cmp)
    }

    /// The surface's outward normal at the head's centre `p` (on or near it).
    pub(crate) fn normal(&self, p: DVec2) -> DVec2 {
        match self {
            Self::Disc(post) => (p - post.centre).normalize(),
            Self::Polygon { outline, centre } => {
                let (q, d) = closest(outline, p);
                if d > 0.0 {
                    (p - q) / d
                } else {
                    (p - *centre).normalize()
                }
            }
        }
    }

    /// The head of `radius` at `p` on this surface moved for `dt` by the tangential part of
    /// `v`, frictionlessly and never backward (against `+z`); it stays on the surface.
    pub(crate) fn slide(&self, p: DVec2, v: DVec2, radius: f64, dt: f64) -> DVec2 {
        let outline = match self {
            Self::Disc(post) => return disc_slide(p, v, post, radius, dt),
            Self::Polygon { outline, .. } => outline,
        };
        let tangent = self.normal(p).perp();
        let along = v.dot(tangent);
        if along * tangent.y < 0.0 {
            return p;
        }
        let moved = p + tangent * (along * dt);
        let (q, d) = closest(outline, moved);
        if d > 0.0 {
            q + (moved - q) * (radius / d)
        } else {
            moved
        }
    }
}

/// The point of the convex polygon `outline` nearest `p`, and how far it is (0 inside).
fn closest(outline: &[DVec2], p: DVec2) -> (DVec2, f64) {
    if polygon::contains(outline, p) {
        return (p, 0.0);
    }
    polygon::nearest_edge(outline, p).map_or((p, 0.0), |near| (near.point, near.distance))
}

/// When, within `h`, a point at `offset` from a disc's centre moving at `v` first comes
/// within `reach` of it (`None` if it does not, or is on the surface moving away).
pub(crate) fn disc_entry(offset: DVec2, v: DVec2, reach: f64, h: f64) -> Option<f64> {
    let b = offset.dot(v);
    if b >= 0.0 {
        return None;
    }
    let c = offset.length_squared() - reach * reach;
    if c <= 0.0 {
        return Some(0.0);
    }
    let a = v.length_squared();
    let disc = b * b - a * c;
    if disc < 0.0 {
        return None;
    }
    let s = (-b - disc.sqrt()) / a;
    (s <= h).then_some(s)
}

/// The disc at `p` on `post` moved for `dt` by the tangential part of `v`, frictionlessly
/// and never backward (against `+z`); it stays on the surface.
fn disc_slide(p: DVec2, v: DVec2, post: &Post, radius: f64, dt: f64) -> DVec2 {
    let reach = radius + post.radius;
    let offset = p - post.centre;
    let normal = offset.normalize();
    let tangent = normal.perp();
    let along = v.dot(tangent);
    let angle = libm::atan2(normal.y, normal.x);
    let angle = if along * tangent.y < 0.0 {
        angle
    } else {
        angle + along * dt / reach
    };
    post.centre + DVec2::new(libm::cos(angle), libm::sin(angle)) * reach
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A square of side `side` at the origin turned by `angle`.
    fn square(side: f64, angle: f64) -> Surface {
        let (s, c) = libm::sincos(angle);
        let h = side / 2.0;
        let outline = [(-h, -h), (h, -h), (h, h), (-h, h)]
            .map(|(x, z)| DVec2::new(c * x - s * z, s * x + c * z))
            .to_vec();
        Surface::Polygon {
            centre: DVec2::ZERO,
            outline,
        }
    }

    #[test]
    fn a_head_meets_a_face_and_a_corner_when_it_reaches_them() {
        let (r, v) = (0.016, DVec2::new(0.0, 0.05));
        let face = square(0.04, 0.0);
        // Face-on 2 cm right of centre: the face at z = -2 cm, reached at r before it.
        let s = face
            .entry_time(DVec2::new(0.01, -0.2), v, r, 10.0)
            .expect("it hits the face");
        assert!((s - (0.2 - 0.02 - r) / 0.05).abs() < 1e-12, "{s}");
        // Past the side by less than r: the corner's arc, later than the face.
        let x = 0.02 + 0.01;
        let corner = face
            .entry_time(DVec2::new(x, -0.2), v, r, 10.0)
            .expect("it meets the corner");
        let rise = (r * r - 0.01f64.powi(2)).sqrt();
        assert!((corner - (0.2 - 0.02 - rise) / 0.05).abs() < 1e-12);
        // Wide of it: no contact; within the step only.
        assert_eq!(
            face.entry_time(DVec2::new(0.02 + r + 1e-4, -0.2), v, r, 10.0),
            None
        );
        assert_eq!(face.entry_time(DVec2::new(0.01, -0.2), v, r, 1.0), None);
        // Started inside it: in contact at once if it moves inward, not if it moves out.
        let inside = DVec2::new(0.0, -0.01);
        assert_eq!(face.entry_time(inside, v, r, 10.0), Some(0.0));
        assert_eq!(face.entry_time(inside, -v, r, 10.0), None);
    }

    #[test]
    fn a_head_slides_along_a_face_and_round_its_corner_on_the_surface() {
        let r = 0.016;
        // A diamond: the head on its lower-right face slides up it, then round the corner.
        let diamond = square(0.04, std::f64::consts::FRAC_PI_4);
        let v = DVec2::new(0.0, 0.05);
        let start = DVec2::new(0.005, -0.2);
        let s = diamond.entry_time(start, v, r, 10.0).expect("it hits");
        let mut p = start + v * s;
        let Surface::Polygon { outline, .. } = &diamond else {
            unreachable!()
        };
        let mut left = false;
        for _ in 0..2000 {
            if diamond.normal(p).dot(v) > 0.0 {
                left = true;
                break;
            }
            p = diamond.slide(p, v, r, 1.0 / 120.0);
            let (_, d) = closest(outline, p);
            assert!((d - r).abs() < 1e-9, "off the surface by {}", d - r);
        }
        // It leaves where the drive first points out: just past the right corner's side.
        assert!(left, "it never left");
        let corner = DVec2::new(0.02 * std::f64::consts::SQRT_2, 0.0);
        assert!(p.distance(corner + DVec2::X * r) < 2e-3, "{p}");
    }

    #[test]
    fn a_disc_as_a_polygon_of_many_sides_is_met_as_the_disc() {
        let (r, post) = (0.016, 0.0225);
        let disc = Surface::Disc(Post {
            centre: DVec2::ZERO,
            radius: post,
        });
        let gon = Surface::Polygon {
            centre: DVec2::ZERO,
            outline: (0..256)
                .map(|k| {
                    let (s, c) = libm::sincos(std::f64::consts::TAU * k as f64 / 256.0);
                    DVec2::new(c, s) * post
                })
                .collect(),
        };
        let v = DVec2::new(0.01, 0.05);
        for k in 0..9 {
            let start = DVec2::new(-0.06 + 0.01 * k as f64, -0.2);
            let (a, b) = (
                disc.entry_time(start, v, r, 10.0),
                gon.entry_time(start, v, r, 10.0),
            );
            match (a, b) {
                (Some(a), Some(b)) => assert!((a - b).abs() < 2e-3, "{a} against {b}"),
                (a, b) => assert_eq!(a.is_some(), b.is_some(), "start {start}"),
            }
        }
    }
}
