//! Where two robots' bodies meet: for each pair of segments, one of each robot, within
//! [`MARGIN`] of each other, the deepest contact between their parts (each segment's discs and
//! box), as the ideal engine's crowd solves it.

use super::contacts::{MARGIN, box_corners};
use super::convex;
use super::shape::Kinematics;
use crate::body::Segment;
use crate::world::vector::{distance, length};
use glam::DVec2;

/// One contact between a segment of robot `a` and one of robot `b`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct Meet {
    /// The robots, `a < b`, and their segments, 0 at the head.
    pub(crate) a: usize,
    pub(crate) segment_a: usize,
    pub(crate) b: usize,
    pub(crate) segment_b: usize,
    /// A point of the contact, on one body's surface, m.
    pub(crate) point: DVec2,
    /// Unit normal from robot `b`'s part toward robot `a`'s.
    pub(crate) normal: DVec2,
    /// Surface separation, m: negative when they overlap.
    pub(crate) separation: f64,
    /// What was added to robot `b`'s positions to meet it (its image across a periodic
    /// floor's edge; zero otherwise): `point` less this is the point on `b` itself.
    pub(crate) shift_b: DVec2,
}

/// A robot placed for a search: its segments' shapes, its shape `k`, and per segment the
/// radius about its centre that holds the whole segment.
pub(crate) struct Placed<'a> {
    pub(crate) shapes: &'a [Segment],
    pub(crate) k: &'a Kinematics,
    pub(crate) bounds: &'a [f64],
}

/// The contacts between robots `a` and `b` (`a < b`), at most one per pair of segments, in
/// the order of `a`'s segments and then `b`'s, into `out` (appended).
pub(crate) fn meets(a: (usize, &Placed), b: (usize, &Placed), out: &mut Vec<Meet>) {
    let ((ia, pa), (ib, pb)) = (a, b);
    for sa in 0..pa.shapes.len() {
        for sb in 0..pb.shapes.len() {
            let gap = distance(pa.k.centres[sa], pb.k.centres[sb]);
            if gap > pa.bounds[sa] + pb.bounds[sb] + MARGIN {
                continue;
            }
            let near = deepest(pa, sa, pb, sb);
            if near.separation <= MARGIN {
                out.push(Meet {
                    a: ia,
                    segment_a: sa,
                    b: ib,
                    segment_b: sb,
                    point: near.point,
                    normal: near.normal,
                    separation: near.separation,
                    shift_b: DVec2::ZERO,
                });
            }
        }
    }
}

/// The deepest contact between segment `sa` of `pa` and segment `sb` of `pb`, over every
/// pair of their parts: the normal from `pb`'s part toward `pa`'s. A box or a disc whose
/// circle is farther than [`MARGIN`] from the other part's circle is not looked at (it cannot
/// be within [`MARGIN`]); if none is near, the separation is infinite.
fn deepest(pa: &Placed, sa: usize, pb: &Placed, sb: usize) -> convex::Near {
    let (shape_a, shape_b) = (&pa.shapes[sa], &pb.shapes[sb]);
    let disc_at = |p: &Placed, s: usize, offset: f64| p.k.centres[s] + p.k.axes[s] * offset;
    // Each box's middle and the radius of the circle through its corners.
    let circle = |p: &Placed, s: usize, shape: &Segment| {
        let middle = disc_at(p, s, shape.box_offset);
        let (l, w) = (shape.box_half_length, shape.half_width);
        (middle, (l * l + w * w).sqrt())
    };
    let (circle_a, circle_b) = (circle(pa, sa, shape_a), circle(pb, sb, shape_b));
    let near = |(c, r): (DVec2, f64), (d, s): (DVec2, f64)| distance(c, d) <= r + s + MARGIN;
    let mut best = convex::Near {
        point: DVec2::ZERO,
        normal: DVec2::X,
        separation: f64::INFINITY,
    };
    let mut keep = |n: convex::Near| {
        if n.separation < best.separation {
            best = n;
        }
    };
    let boxes = std::cell::OnceCell::new();
    let boxes = || {
        *boxes.get_or_init(|| {
            (
                box_corners(shape_a, pa.k, sa),
                box_corners(shape_b, pb.k, sb),
            )
        })
    };
    if near(circle_a, circle_b) {
        let (box_a, box_b) = boxes();
        keep(convex::polygon(&box_a, &box_b));
    }
    for da in &shape_a.discs {
        let ca = disc_at(pa, sa, da.offset);
        if near((ca, da.radius), circle_b) {
            keep(convex::disc(ca, da.radius, &boxes().1));
        }
        for db in &shape_b.discs {
            let cb = disc_at(pb, sb, db.offset);
            let d = length(ca - cb);
            if d > 1e-12 {
                let normal = (ca - cb) / d;
                keep(convex::Near {
                    point: cb + normal * db.radius,
                    normal,
                    separation: d - da.radius - db.radius,
                });
            }
        }
    }
    for db in &shape_b.discs {
        let cb = disc_at(pb, sb, db.offset);
        if near((cb, db.radius), circle_a) {
            // `b`'s disc against `a`'s box: the normal from `a` toward `b`, turned round.
            let n = convex::disc(cb, db.radius, &boxes().0);
            keep(convex::Near {
                normal: -n.normal,
                ..n
            });
        }
    }
    best
}
