//! The geometry of convex, counter-clockwise polygons (obstacles' outlines) that the engines,
//! the particle model, the trials' measures and the lab's editor share: a polygon's edges, an
//! edge's outward normal, the point of an edge nearest a point, the polygon's edge nearest a
//! point, and whether it holds a point.

use super::vector::{distance, length};
use glam::DVec2;

/// The edges of a closed polygon, each as its two ends.
pub fn edges(poly: &[DVec2]) -> impl Iterator<Item = (DVec2, DVec2)> + '_ {
    (0..poly.len()).map(|i| (poly[i], poly[(i + 1) % poly.len()]))
}

/// The outward unit normal of the edge from `a` to `b` of a counter-clockwise polygon.
pub fn outward(a: DVec2, b: DVec2) -> DVec2 {
    let e = b - a;
    DVec2::new(e.y, -e.x) / length(e)
}

/// Where along the line from `a` to `b` the point nearest `p` is, as a share of the way (0 at
/// `a`, 1 at `b`; outside them beyond the ends).
pub fn along(p: DVec2, a: DVec2, b: DVec2) -> f64 {
    let e = b - a;
    (p - a).dot(e) / e.dot(e)
}

/// The point of segment `a`-`b` closest to `p`.
pub fn closest_on_edge(p: DVec2, a: DVec2, b: DVec2) -> DVec2 {
    a + (b - a) * along(p, a, b).clamp(0.0, 1.0)
}

/// Whether `p` lies inside `poly` or on its boundary.
pub fn contains(poly: &[DVec2], p: DVec2) -> bool {
    edges(poly).all(|(a, b)| (b - a).perp_dot(p - a) >= 0.0)
}

/// The edge of a polygon nearest a point.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct NearestEdge {
    /// The edge's index: from vertex `edge` to the next.
    pub edge: usize,
    /// [`along`] that edge, unclamped: at or beyond an end, the nearest point is a corner.
    pub along: f64,
    /// The nearest point on the boundary, m.
    pub point: DVec2,
    /// Its distance from the point, m.
    pub distance: f64,
}

/// The edge of `poly`'s boundary nearest `p` (the first of equals), whether `p` is inside or
/// out; none for no vertices.
pub fn nearest_edge(poly: &[DVec2], p: DVec2) -> Option<NearestEdge> {
    edges(poly)
        .enumerate()
        .map(|(edge, (a, b))| {
            let t = along(p, a, b);
            let point = a + (b - a) * t.clamp(0.0, 1.0);
            NearestEdge {
                edge,
                along: t,
                point,
                distance: distance(point, p),
            }
        })
        .min_by(|x, y| x.distance.total_cmp(&y.distance))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn square() -> Vec<DVec2> {
        [(-1.0, -1.0), (1.0, -1.0), (1.0, 1.0), (-1.0, 1.0)]
            .map(|(x, z)| DVec2::new(x, z))
            .to_vec()
    }

    #[test]
    fn a_squares_edges_normals_and_nearest_points() {
        let s = square();
        assert_eq!(outward(s[0], s[1]), -DVec2::Y);
        assert!(contains(&s, DVec2::new(0.5, 1.0)) && !contains(&s, DVec2::new(0.5, 1.01)));
        let near = nearest_edge(&s, DVec2::new(3.0, 0.5)).expect("edges");
        assert_eq!(
            (near.edge, near.point, near.distance),
            (1, DVec2::new(1.0, 0.5), 2.0)
        );
        // Beyond a corner, the corner, and `along` says it is past the end.
        let corner = nearest_edge(&s, DVec2::new(2.0, 3.0)).expect("edges");
        assert_eq!(corner.point, DVec2::ONE);
        assert!(corner.along >= 1.0 || corner.along <= 0.0);
        assert_eq!(closest_on_edge(DVec2::new(5.0, -3.0), s[0], s[1]), s[1]);
    }
}
