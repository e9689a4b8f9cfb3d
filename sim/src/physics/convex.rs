//! Contacts between a segment's parts (discs and a box) and an obstacle's outline, a convex
//! polygon: the point on the obstacle's surface, the unit normal from the obstacle toward the
//! part, and their separation (negative where they overlap).
//!
//! Apart, the closest points of two convex polygons are a vertex of one and a point on an
//! edge of the other, so the separation is the least vertex-to-edge distance either way. Over
//! each other, the separating-axis test over both polygons' edge normals gives the axis of
//! least overlap, and the deepest vertex along it.

use crate::world::polygon::{closest_on_edge, edges, outward};
use crate::world::vector::length;
use glam::DVec2;

/// A contact between a part and an obstacle.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct Near {
    /// The point on the obstacle's surface, m.
    pub(crate) point: DVec2,
    /// Unit normal from the obstacle toward the part.
    pub(crate) normal: DVec2,
    /// Surface separation, m: negative when they overlap.
    pub(crate) separation: f64,
}

/// A disc of `radius` at `centre` against the obstacle `poly`.
pub(crate) fn disc(centre: DVec2, radius: f64, poly: &[DVec2]) -> Near {
    // The edge the centre is farthest outside of (or least inside of).
    let (mut depth, mut face) = (f64::NEG_INFINITY, (DVec2::ZERO, DVec2::X));
    for (a, b) in edges(poly) {
        let n = outward(a, b);
        let d = (centre - a).dot(n);
        if d > depth {
            (depth, face) = (d, (n, a));
        }
    }
    if depth <= 0.0 {
        // Inside: out through the nearest edge.
        let (n, _) = face;
        return Near {
            point: centre - n * depth,
            normal: n,
            separation: depth - radius,
        };
    }
    let (mut best, mut point) = (f64::INFINITY, centre);
    for (a, b) in edges(poly) {
        let q = closest_on_edge(centre, a, b);
        let d = length(centre - q);
        if d < best {
            (best, point) = (d, q);
        }
    }
    Near {
        point,
        normal: (centre - point) / best,
        separation: best - radius,
    }
}

/// The convex polygon `part` (counter-clockwise: a segment's box) against the obstacle
/// `poly`.
pub(crate) fn polygon(part: &[DVec2], poly: &[DVec2]) -> Near {
    // Least overlap along the obstacle's edge normals: the part's deepest vertex.
    let mut best = Near {
        point: DVec2::ZERO,
        normal: DVec2::X,
        separation: f64::NEG_INFINITY,
    };
    for (a, b) in edges(poly) {
        let n = outward(a, b);
        let (deepest, d) = deepest(part, a, n);
        if d > best.separation {
            // On the edge itself: the part's deepest vertex may lie beyond its ends.
            best = Near {
                point: closest_on_edge(deepest, a, b),
                normal: n,
                separation: d,
            };
        }
    }
    // ... and along the part's: the obstacle's deepest vertex, on its surface.
    for (a, b) in edges(part) {
        let n = outward(a, b);
        let (deepest, d) = deepest(poly, a, n);
        if d > best.separation {
            best = Near {
                point: deepest,
                normal: -n,
                separation: d,
            };
        }
    }
    if best.separation <= 0.0 {
        return best;
    }
    // Apart: the least vertex-to-edge distance, either way.
    let mut apart = Near {
        separation: f64::INFINITY,
        ..best
    };
    // Each candidate pair: a point on the obstacle and one on the part. (Where they touch
    // exactly, the separating axis's normal stands for theirs.)
    let mut consider = |on_obstacle: DVec2, on_part: DVec2| {
        let d = length(on_part - on_obstacle);
        if d < apart.separation {
            apart = Near {
                point: on_obstacle,
                normal: if d > 0.0 {
                    (on_part - on_obstacle) / d
                } else {
                    best.normal
                },
                separation: d,
            };
        }
    };
    for &v in part {
        for (a, b) in edges(poly) {
            consider(closest_on_edge(v, a, b), v);
        }
    }
    for &v in poly {
        for (a, b) in edges(part) {
            consider(v, closest_on_edge(v, a, b));
        }
    }
    apart
}

/// The vertex of `poly` deepest behind the line through `a` with normal `n`, and its signed
/// distance in front of it.
fn deepest(poly: &[DVec2], a: DVec2, n: DVec2) -> (DVec2, f64) {
    poly.iter()
        .map(|&v| (v, (v - a).dot(n)))
        .fold(
            (DVec2::ZERO, f64::INFINITY),
            |m, c| if c.1 < m.1 { c } else { m },
        )
}

#[cfg(test)]
mod tests {
    use super::*;

    fn square(centre: DVec2, half: f64) -> Vec<DVec2> {
        [(-1.0, -1.0), (1.0, -1.0), (1.0, 1.0), (-1.0, 1.0)]
            .map(|(x, y)| centre + DVec2::new(x, y) * half)
            .to_vec()
    }

    #[test]
    fn a_disc_outside_an_edge_a_corner_and_inside() {
        let sq = square(DVec2::ZERO, 0.1);
        // Beside the right edge, 0.05 away from it with radius 0.02: 0.03 apart.
        let near = disc(DVec2::new(0.15, 0.02), 0.02, &sq);
        assert!((near.separation - 0.03).abs() < 1e-12, "{near:?}");
        assert!((near.normal - DVec2::X).length() < 1e-12);
        assert!((near.point - DVec2::new(0.1, 0.02)).length() < 1e-12);
        // Off the corner, along the diagonal.
        let near = disc(DVec2::new(0.2, 0.2), 0.0, &sq);
        assert!((near.separation - 0.1 * 2f64.sqrt()).abs() < 1e-12);
        assert!((near.point - DVec2::new(0.1, 0.1)).length() < 1e-12);
        // Inside, nearer the top: out through the top.
        let near = disc(DVec2::new(0.0, 0.08), 0.01, &sq);
        assert!((near.separation + 0.03).abs() < 1e-12, "{near:?}");
        assert!((near.normal - DVec2::Y).length() < 1e-12);
        assert!((near.point - DVec2::new(0.0, 0.1)).length() < 1e-12);
    }

    #[test]
    fn two_polygons_apart_and_over_each_other() {
        let sq = square(DVec2::ZERO, 0.1);
        // A square above, corner first (a diamond), 0.02 clear of the top edge.
        let diamond: Vec<DVec2> = [(0.0, -0.05), (0.05, 0.0), (0.0, 0.05), (-0.05, 0.0)]
            .map(|(x, y)| DVec2::new(0.01 + x, 0.17 + y))
            .to_vec();
        let near = polygon(&diamond, &sq);
        assert!((near.separation - 0.02).abs() < 1e-12, "{near:?}");
        assert!((near.normal - DVec2::Y).length() < 1e-12);
        assert!((near.point - DVec2::new(0.01, 0.1)).length() < 1e-12);
        // Pushed 0.01 into it: the diamond's tip is 0.01 deep, out through the top.
        let sunk: Vec<DVec2> = diamond.iter().map(|&v| v - DVec2::new(0.0, 0.03)).collect();
        let near = polygon(&sunk, &sq);
        assert!((near.separation + 0.01).abs() < 1e-12, "{near:?}");
        assert!((near.normal - DVec2::Y).length() < 1e-12);
        // The obstacle's corner into the part's flat side: the normal is the part's.
        let beside = square(DVec2::new(0.0, 0.2), 0.05);
        let tipped: Vec<DVec2> = [(0.0, -0.15), (0.15, 0.0), (0.0, 0.16), (-0.15, 0.0)]
            .map(|(x, y)| DVec2::new(x, y))
            .to_vec();
        let near = polygon(&beside, &tipped);
        assert!((near.separation + 0.01).abs() < 1e-12, "{near:?}");
        assert!((near.normal - DVec2::Y).length() < 1e-12);
        assert!((near.point - DVec2::new(0.0, 0.16)).length() < 1e-12);
        // A long part lying along the top face and past its end, a little sunk: the point
        // stays on the face, not beyond its corner.
        let long = [(-0.05, 0.095), (0.3, 0.095), (0.3, 0.12), (-0.05, 0.12)]
            .map(|(x, y)| DVec2::new(x, y))
            .to_vec();
        let near = polygon(&long, &sq);
        assert!((near.separation + 0.005).abs() < 1e-12, "{near:?}");
        assert!((near.normal - DVec2::Y).length() < 1e-12);
        assert!(near.point.x.abs() <= 0.1 + 1e-12, "{near:?}");
    }
}
