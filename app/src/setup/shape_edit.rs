//! What the editor does to one obstacle's shape: the kinds it adds, where a shape's handles
//! are, how a handle turns or sizes it, and whether a point is on it. Lengths in m, angles in
//! rad from `+x` toward `+z`, points about the obstacle's centre.

use sim::glam::DVec2;
use sim::world::{Shape, polygon};

/// The smallest size the editor gives a shape's side, radius or semi-axis, m.
const SMALLEST: f64 = 0.005;
/// The largest side the editor gives a box or a wall, m (so that it fits within 1 m of its
/// centre).
const LONGEST: f64 = 1.0;
/// The largest radius, semi-axis or polygon reach the editor gives, m.
const WIDEST: f64 = 0.5;

/// The kinds of obstacle the editor adds.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum Kind {
    /// A post: a disc.
    #[default]
    Disc,
    /// A rectangle, 10 x 5 cm.
    Box,
    /// A wall, 20 cm long and 1 cm thick, across the path.
    Wall,
    /// A regular hexagon 4 cm from centre to corner.
    Polygon,
}

impl Kind {
    /// Every kind, with its button's name and what it adds.
    pub const ALL: [(Self, &'static str, &'static str); 4] = [
        (Self::Disc, "Disc", "A post, of the radius set below."),
        (Self::Box, "Box", "A box 10 cm long and 5 cm wide."),
        (
            Self::Wall,
            "Wall",
            "A wall 20 cm long and 1 cm thick, across the path.",
        ),
        (
            Self::Polygon,
            "Polygon",
            "A regular hexagon, 4 cm from its centre to a corner.",
        ),
    ];

    /// The shape an added obstacle of this kind has; a disc has radius `radius`.
    pub fn shape(self, radius: f64) -> Shape {
        match self {
            Self::Disc => Shape::Disc { radius },
            Self::Box => Shape::Rectangle {
                length: 0.10,
                width: 0.05,
                angle: 0.0,
            },
            Self::Wall => Shape::Wall {
                length: 0.20,
                thickness: 0.01,
                angle: 0.0,
            },
            Self::Polygon => {
                let vertices = (0..6)
                    .map(|k| {
                        let (s, c) = (std::f64::consts::TAU * k as f64 / 6.0).sin_cos();
                        [0.04 * c, 0.04 * s]
                    })
                    .collect();
                Shape::Polygon { vertices }
            }
        }
    }
}

/// The word for `shape` in the editor's controls.
pub fn name(shape: &Shape) -> &'static str {
    match shape {
        Shape::Disc { .. } => "disc",
        Shape::Rectangle { .. } => "box",
        Shape::Wall { .. } => "wall",
        Shape::Polygon { .. } => "polygon",
        Shape::Ellipse { .. } => "ellipse",
    }
}

/// The direction the shape points in: its own angle, a polygon's farthest vertex's
/// ([`far_vertex`]), none for a disc (turning one changes nothing).
pub fn angle(shape: &Shape) -> Option<f64> {
    match shape {
        Shape::Disc { .. } => None,
        Shape::Rectangle { angle, .. }
        | Shape::Wall { angle, .. }
        | Shape::Ellipse { angle, .. } => Some(*angle),
        Shape::Polygon { vertices } => far_vertex(vertices).map(|v| v.y.atan2(v.x)),
    }
}

/// A polygon's vertex that its handles hold: the first as far from its centre as any (to a
/// part in 1e9, so that turning a regular polygon keeps the same one).
fn far_vertex(vertices: &[[f64; 2]]) -> Option<DVec2> {
    let far = vertices
        .iter()
        .map(|&[x, z]| x.hypot(z))
        .fold(0.0, f64::max);
    vertices
        .iter()
        .map(|&[x, z]| DVec2::new(x, z))
        .find(|v| far > 0.0 && v.length() >= far * (1.0 - 1e-9))
}

/// `shape` turned by `by` about its centre.
pub fn turned(shape: &Shape, by: f64) -> Shape {
    let mut turned = shape.clone();
    match &mut turned {
        Shape::Disc { .. } => {}
        Shape::Rectangle { angle, .. }
        | Shape::Wall { angle, .. }
        | Shape::Ellipse { angle, .. } => {
            *angle = wrap(*angle + by);
        }
        Shape::Polygon { vertices } => {
            let (s, c) = by.sin_cos();
            for v in vertices {
                *v = [c * v[0] - s * v[1], s * v[0] + c * v[1]];
            }
        }
    }
    turned
}

/// `shape` with its direction set to `to`.
pub fn turned_to(shape: &Shape, to: f64) -> Shape {
    angle(shape).map_or_else(|| shape.clone(), |now| turned(shape, to - now))
}

/// A box's, a wall's or an ellipse's two sizes, along its direction and across it.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Sizes {
    /// Along its direction, m.
    pub along: f64,
    /// Across it, m.
    pub across: f64,
    /// Their names in the panel.
    pub names: [&'static str; 2],
    /// Whether they are half-sizes from the centre (an ellipse's semi-axes), not whole ones.
    pub halves: bool,
    /// Its direction, rad.
    pub angle: f64,
}

/// `shape`'s two sizes, if it is a box, a wall or an ellipse.
pub fn sizes(shape: &Shape) -> Option<Sizes> {
    let (along, across, names, halves, angle) = match *shape {
        Shape::Rectangle {
            length,
            width,
            angle,
        } => (length, width, ["length", "width"], false, angle),
        Shape::Wall {
            length,
            thickness,
            angle,
        } => (length, thickness, ["length", "thickness"], false, angle),
        Shape::Ellipse { a, b, angle } => (a, b, ["semi-axis a", "semi-axis b"], true, angle),
        Shape::Disc { .. } | Shape::Polygon { .. } => return None,
    };
    Some(Sizes {
        along,
        across,
        names,
        halves,
        angle,
    })
}

/// `shape` (a box, a wall or an ellipse) with its two sizes set to `along` and `across`;
/// another shape as it is.
pub fn with_sizes(shape: &Shape, along: f64, across: f64) -> Shape {
    match *shape {
        Shape::Rectangle { angle, .. } => Shape::Rectangle {
            length: along,
            width: across,
            angle,
        },
        Shape::Wall { angle, .. } => Shape::Wall {
            length: along,
            thickness: across,
            angle,
        },
        Shape::Ellipse { angle, .. } => Shape::Ellipse {
            a: along,
            b: across,
            angle,
        },
        Shape::Disc { .. } | Shape::Polygon { .. } => shape.clone(),
    }
}

/// Where the size handle of `shape` is: a disc's rim, a box's or a wall's corner, the corner
/// of an ellipse's box, a polygon's farthest vertex.
pub fn size_handle(shape: &Shape) -> DVec2 {
    if let Some(s) = sizes(shape) {
        let (u, v) = frame(s.angle);
        let k = if s.halves { 1.0 } else { 2.0 };
        return u * (s.along / k) + v * (s.across / k);
    }
    match shape {
        Shape::Disc { radius } => DVec2::new(*radius, 0.0),
        Shape::Polygon { vertices } => far_vertex(vertices).unwrap_or(DVec2::ZERO),
        _ => DVec2::ZERO,
    }
}

/// The largest a side (a whole size, or a half one if `halves`) may be in the editor, m.
pub fn largest(halves: bool) -> f64 {
    if halves { WIDEST } else { LONGEST }
}

/// `shape` with its size handle moved to `at`, each size kept within the editor's bounds
/// (its direction kept: sizing does not turn it).
pub fn sized(shape: &Shape, at: DVec2) -> Shape {
    let semi = |v: f64| v.abs().clamp(SMALLEST, WIDEST);
    if let Some(s) = sizes(shape) {
        let l = local(at, s.angle);
        let size = |v: f64| {
            if s.halves {
                semi(v)
            } else {
                (2.0 * v.abs()).clamp(SMALLEST, LONGEST)
            }
        };
        return with_sizes(shape, size(l.x), size(l.y));
    }
    match shape {
        Shape::Disc { .. } => Shape::Disc {
            radius: semi(at.length()),
        },
        Shape::Polygon { vertices } => {
            let now = size_handle(shape).length();
            let reach = shape.reach();
            if now <= 0.0 || reach <= 0.0 {
                return shape.clone();
            }
            // Scaled so that the farthest vertex goes as far out as `at`, within bounds.
            let scale = at.length() / now;
            let scale = scale.clamp(SMALLEST / reach, WIDEST / reach);
            Shape::Polygon {
                vertices: vertices
                    .iter()
                    .map(|v| [v[0] * scale, v[1] * scale])
                    .collect(),
            }
        }
        // Sized above, by their two sizes.
        Shape::Rectangle { .. } | Shape::Wall { .. } | Shape::Ellipse { .. } => shape.clone(),
    }
}

/// Whether `at` lies on `shape` or within `slack` of it.
pub fn holds(shape: &Shape, at: DVec2, slack: f64) -> bool {
    let Some(outline) = shape.outline() else {
        return at.length() <= shape.reach() + slack;
    };
    polygon::contains(&outline, at)
        || polygon::nearest_edge(&outline, at).is_some_and(|near| near.distance <= slack)
}

/// `at` in the frame of a shape pointing along `angle`.
fn local(at: DVec2, angle: f64) -> DVec2 {
    let (u, v) = frame(angle);
    DVec2::new(at.dot(u), at.dot(v))
}

/// The unit vectors along `angle` and a quarter turn from it.
fn frame(angle: f64) -> (DVec2, DVec2) {
    let (s, c) = angle.sin_cos();
    (DVec2::new(c, s), DVec2::new(-s, c))
}

/// `angle` in `(-pi, pi]`.
fn wrap(angle: f64) -> f64 {
    let a = angle.rem_euclid(std::f64::consts::TAU);
    if a > std::f64::consts::PI {
        a - std::f64::consts::TAU
    } else {
        a
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::f64::consts::FRAC_PI_2;

    #[test]
    fn every_added_kind_is_an_obstacle_the_engines_take() {
        for (kind, _, _) in Kind::ALL {
            let shape = kind.shape(0.0225);
            assert_eq!(shape.check(), Ok(()), "{kind:?}");
            // Sized out to the editor's largest and in to its smallest, it still is.
            for far in [10.0, 0.0] {
                let s = sized(&shape, size_handle(&shape) * far);
                assert_eq!(s.check(), Ok(()), "{kind:?} sized by {far}");
            }
        }
    }

    #[test]
    fn a_box_turns_a_quarter_and_sizes_from_its_corner() {
        let b = Kind::Box.shape(0.02);
        let t = turned_to(&b, FRAC_PI_2);
        assert!((angle(&t).expect("a box points") - FRAC_PI_2).abs() < 1e-12);
        // Its corner is now at (-width/2, length/2).
        let corner = size_handle(&t);
        assert!(
            corner.distance(DVec2::new(-0.025, 0.05)) < 1e-12,
            "{corner}"
        );
        // Dragging that corner to (-0.1, 0.2) makes it 40 cm long and 20 cm wide.
        let Shape::Rectangle { length, width, .. } = sized(&t, DVec2::new(-0.1, 0.2)) else {
            panic!("still a box");
        };
        assert!((length - 0.4).abs() < 1e-12 && (width - 0.2).abs() < 1e-12);
    }

    #[test]
    fn a_polygon_turns_and_scales_about_its_centre() {
        let p = Kind::Polygon.shape(0.02);
        let t = turned(&p, 0.3);
        assert!((angle(&t).expect("it points") - 0.3).abs() < 1e-12);
        assert!((t.reach() - p.reach()).abs() < 1e-12);
        let s = sized(&t, size_handle(&t) * 2.0);
        assert!((s.reach() - 2.0 * p.reach()).abs() < 1e-12);
        assert_eq!(s.check(), Ok(()));
    }

    #[test]
    fn a_polygon_is_held_by_its_farthest_vertex() {
        // Its first vertex at the centre: the handles take the farthest one.
        let p = Shape::Polygon {
            vertices: vec![[0.0, 0.0], [0.03, -0.01], [0.04, 0.02], [-0.01, 0.03]],
        };
        assert!((angle(&p).expect("it points") - 0.02f64.atan2(0.04)).abs() < 1e-12);
        assert!(size_handle(&p).distance(DVec2::new(0.04, 0.02)) < 1e-12);
        let s = sized(&p, size_handle(&p) * 1.5);
        assert!((s.reach() - 1.5 * p.reach()).abs() < 1e-12);
    }

    #[test]
    fn a_point_is_on_a_wall_only_near_it() {
        let w = Kind::Wall.shape(0.02);
        assert!(holds(&w, DVec2::new(0.09, 0.004), 0.0));
        assert!(!holds(&w, DVec2::new(0.0, 0.02), 0.005));
        assert!(holds(&w, DVec2::new(0.0, 0.008), 0.005));
        assert!(!holds(&w, DVec2::new(0.12, 0.0), 0.005));
        let d = Kind::Disc.shape(0.02);
        assert!(holds(&d, DVec2::new(0.0, 0.021), 0.002) && !holds(&d, DVec2::X * 0.03, 0.002));
    }
}
