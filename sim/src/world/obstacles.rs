//! Obstacles of other shapes than the post's disc: rectangles (boxes), walls, convex polygons
//! and ellipses, each placed at a centre and turned by an angle. The engines take each as its
//! outline, a convex polygon, and lay out the obstacles as posts of their bounding radius for
//! everything that only needs to know where an obstacle is and how far it reaches.

use super::posts::{Give, Post};
use super::vector::length;
use glam::DVec2;
use serde::{Deserialize, Serialize};

/// The vertices an ellipse's outline has: inscribed, within `1 - cos(pi / 64)`, 0.12 %, of
/// each semi-axis.
pub const ELLIPSE_VERTICES: usize = 64;

/// An obstacle's shape about its centre: lengths in m, angles in rad from `+x` toward `+z`.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(tag = "shape", rename_all = "snake_case")]
pub enum Shape {
    /// A disc: a post.
    Disc {
        /// Radius, m.
        radius: f64,
    },
    /// A rectangle, `length` along its angle and `width` across it.
    Rectangle {
        /// Length along `angle`, m.
        length: f64,
        /// Width across it, m.
        width: f64,
        /// Its long side's direction, rad.
        angle: f64,
    },
    /// A wall: a thick line segment with square ends, `length` long and `thickness` thick.
    Wall {
        /// Length, m.
        length: f64,
        /// Thickness, m.
        thickness: f64,
        /// Its direction, rad.
        angle: f64,
    },
    /// A convex polygon: its vertices about the centre, counter-clockwise, m.
    Polygon {
        /// The vertices `(x, z)` about the centre, counter-clockwise.
        vertices: Vec<[f64; 2]>,
    },
    /// An ellipse with semi-axes `a` along its angle and `b` across it (as its inscribed
    /// polygon of [`ELLIPSE_VERTICES`] vertices).
    Ellipse {
        /// Semi-axis along `angle`, m.
        a: f64,
        /// Semi-axis across it, m.
        b: f64,
        /// The direction of `a`, rad.
        angle: f64,
    },
}

/// An obstacle: a shape at a centre, and how it yields if not as every post does.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Obstacle {
    /// Centre `(x, z)`, m.
    pub centre: DVec2,
    /// Its shape about the centre.
    #[serde(flatten)]
    pub shape: Shape,
    /// How this obstacle yields, in place of how every post does (`PhysicsConfig::give`);
    /// `None`: as every post does (unless it is `fixed`).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub give: Option<Give>,
    /// Whether this obstacle stays fixed however every post yields (then it has no `give`).
    #[serde(default, skip_serializing_if = "std::ops::Not::not")]
    pub fixed: bool,
}

impl Shape {
    /// A rectangle's or a wall's length, its size across (width or thickness) with that
    /// size's name, and its angle.
    fn sides(&self) -> Option<(f64, f64, &'static str, f64)> {
        match *self {
            Self::Rectangle {
                length,
                width,
                angle,
            } => Some((length, width, "width", angle)),
            Self::Wall {
                length,
                thickness,
                angle,
            } => Some((length, thickness, "thickness", angle)),
            _ => None,
        }
    }

    /// The outline about the centre, counter-clockwise; none for a disc.
    pub fn outline(&self) -> Option<Vec<DVec2>> {
        if let Some((length, across, _, angle)) = self.sides() {
            let (u, v) = frame(angle);
            let half = DVec2::new(length, across) / 2.0;
            return Some(
                [(-1.0, -1.0), (1.0, -1.0), (1.0, 1.0), (-1.0, 1.0)]
                    .map(|(s, t)| u * (s * half.x) + v * (t * half.y))
                    .to_vec(),
            );
        }
        match self {
            Self::Polygon { vertices } => {
                Some(vertices.iter().map(|&[x, z]| DVec2::new(x, z)).collect())
            }
            Self::Ellipse { a, b, angle } => {
                let (u, v) = frame(*angle);
                Some(
                    (0..ELLIPSE_VERTICES)
                        .map(|k| {
                            let t = std::f64::consts::TAU * k as f64 / ELLIPSE_VERTICES as f64;
                            let (s, c) = libm::sincos(t);
                            u * (a * c) + v * (b * s)
                        })
                        .collect(),
                )
            }
            _ => None,
        }
    }

    /// The radius about the centre that holds the whole shape, m.
    pub fn reach(&self) -> f64 {
        match self {
            Self::Disc { radius } => *radius,
            other => other
                .outline()
                .unwrap_or_default()
                .iter()
                .map(|&v| length(v))
                .fold(0.0, f64::max),
        }
    }

    /// Why this shape cannot be an obstacle, if it cannot: a size out of 1 mm to 2 m, a
    /// polygon that is not convex and counter-clockwise with 3 to 256 vertices, or a shape
    /// that does not fit within 1 m of its centre.
    pub fn check(&self) -> Result<(), String> {
        self.check_sizes()?;
        let reach = self.reach();
        if reach > 1.0 {
            return Err(format!(
                "an obstacle must fit within 1 m of its centre, this one reaches {reach:.3} m"
            ));
        }
        Ok(())
    }

    /// [`Self::check`]'s sizes and vertices.
    fn check_sizes(&self) -> Result<(), String> {
        let size = |name: &str, v: f64| {
            if (0.001..=2.0).contains(&v) {
                Ok(())
            } else {
                Err(format!(
                    "an obstacle's {name} must be 0.001 to 2 m, got {v}"
                ))
            }
        };
        let angle = |v: f64| {
            if v.is_finite() && v.abs() <= 100.0 {
                Ok(())
            } else {
                Err(format!(
                    "an obstacle's angle must be -100 to 100 rad, got {v}"
                ))
            }
        };
        if let Some((length, across, name, a)) = self.sides() {
            return size("length", length).and(size(name, across)).and(angle(a));
        }
        match self {
            Self::Disc { radius } => size("radius", *radius),
            Self::Ellipse { a, b, angle: t } => size("semi-axis a", *a)
                .and(size("semi-axis b", *b))
                .and(angle(*t)),
            Self::Polygon { vertices } => convex(vertices),
            Self::Rectangle { .. } | Self::Wall { .. } => Ok(()),
        }
    }
}

/// The unit vectors along `angle` and a quarter turn from it.
fn frame(angle: f64) -> (DVec2, DVec2) {
    let (sin, cos) = libm::sincos(angle);
    (DVec2::new(cos, sin), DVec2::new(-sin, cos))
}

/// Whether `vertices` make a convex, counter-clockwise polygon of 3 to 256 vertices within
/// 2 m of its centre.
fn convex(vertices: &[[f64; 2]]) -> Result<(), String> {
    let n = vertices.len();
    if !(3..=256).contains(&n) {
        return Err(format!("a polygon needs 3 to 256 vertices, got {n}"));
    }
    let v: Vec<DVec2> = vertices.iter().map(|&[x, z]| DVec2::new(x, z)).collect();
    if v.iter().any(|&p| !p.is_finite() || length(p) > 2.0) {
        return Err("a polygon's vertices must be finite and within 2 m of its centre".into());
    }
    for i in 0..n {
        let (a, b) = (v[i], v[(i + 1) % n]);
        if length(b - a) < 1e-4 {
            return Err(format!(
                "a polygon's edges must be 0.1 mm or longer: edge {i} is not"
            ));
        }
        // Every other vertex strictly to the left of each edge: convex and counter-clockwise
        // (a star's turns are all to the left too, but its vertices are not).
        if let Some(k) = (0..n)
            .filter(|&k| k != i && k != (i + 1) % n)
            .find(|&k| (b - a).perp_dot(v[k] - a) <= 0.0)
        {
            return Err(format!(
                "a polygon must be convex and counter-clockwise: vertex {k} is not left of edge {i}"
            ));
        }
    }
    Ok(())
}

impl Obstacle {
    /// How this obstacle yields if not as every post does: `Some(None)` if it is fixed,
    /// `Some(Some(give))` its own way; `None` as every post does.
    pub fn own_way(&self) -> Option<Option<Give>> {
        if self.fixed {
            Some(None)
        } else {
            self.give.map(Some)
        }
    }

    /// The post that stands for this obstacle where only its place and reach count.
    pub fn bounds(&self) -> Post {
        Post {
            centre: self.centre,
            radius: self.shape.reach(),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn outlines_are_convex_and_reach_their_corners() {
        let shapes = [
            Shape::Rectangle {
                length: 0.2,
                width: 0.1,
                angle: 0.3,
            },
            Shape::Wall {
                length: 0.5,
                thickness: 0.02,
                angle: -1.0,
            },
            Shape::Ellipse {
                a: 0.1,
                b: 0.04,
                angle: 0.7,
            },
        ];
        for shape in shapes {
            let outline = shape.outline().expect("an outline");
            let vertices: Vec<[f64; 2]> = outline.iter().map(|v| [v.x, v.y]).collect();
            assert_eq!(convex(&vertices), Ok(()), "{shape:?}");
        }
        let r = Shape::Rectangle {
            length: 0.06,
            width: 0.08,
            angle: 1.0,
        };
        assert!((r.reach() - 0.05).abs() < 1e-12);
        assert_eq!(Shape::Disc { radius: 0.02 }.reach(), 0.02);
        assert!(
            convex(&[[0.0, 0.0], [0.0, 0.1], [0.1, 0.0]]).is_err(),
            "clockwise"
        );
        assert!(convex(&[[0.0, 0.0], [0.1, 0.0]]).is_err(), "two vertices");
    }
}
