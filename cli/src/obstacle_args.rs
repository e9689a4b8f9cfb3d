//! `--obstacle SHAPE`: an obstacle of any shape on the command line, in cm and degrees.
//!
//! `disc:R`, `box:LENGTH,WIDTH[,ANGLE]`, `wall:LENGTH,THICKNESS[,ANGLE]`,
//! `ellipse:A,B[,ANGLE]` (semi-axes) or `polygon:N,R[,ANGLE]` (a regular polygon of `N`
//! vertices on a circle of radius `R`), each optionally followed by `@X,Z`, its centre (the
//! origin, where the single post stands, by default). ANGLE turns the shape's length (or its
//! `A`, or its first vertex) from `+x`, across the robot's heading, toward `+z`.

use sim::glam::DVec2;
use sim::world::{Obstacle, Shape};

/// Reads one `--obstacle`.
pub fn parse(text: &str) -> Result<Obstacle, String> {
    let (shape, centre) = match text.split_once('@') {
        Some((shape, at)) => (shape, numbers(at, "the centre @X,Z")?),
        None => (text, vec![0.0, 0.0]),
    };
    let [x, z] = centre[..] else {
        return Err(format!("{text:?}: the centre is @X,Z, two numbers in cm"));
    };
    let (kind, sizes) = shape.split_once(':').ok_or_else(|| {
        format!("{text:?}: an obstacle is KIND:SIZES, e.g. box:6,4,30 (cm, degrees)")
    })?;
    let v = numbers(sizes, kind)?;
    let cm = |i: usize| v[i] / 100.0;
    let angle = |i: usize| v.get(i).copied().unwrap_or(0.0).to_radians();
    let wants = |lo: usize, hi: usize, form: &str| {
        if (lo..=hi).contains(&v.len()) {
            Ok(())
        } else {
            Err(format!("{text:?}: {kind} takes {form}"))
        }
    };
    let shape = match kind {
        "disc" => {
            wants(1, 1, "R (cm)")?;
            Shape::Disc { radius: cm(0) }
        }
        "box" => {
            wants(2, 3, "LENGTH,WIDTH[,ANGLE] (cm, degrees)")?;
            Shape::Rectangle {
                length: cm(0),
                width: cm(1),
                angle: angle(2),
            }
        }
        "wall" => {
            wants(2, 3, "LENGTH,THICKNESS[,ANGLE] (cm, degrees)")?;
            Shape::Wall {
                length: cm(0),
                thickness: cm(1),
                angle: angle(2),
            }
        }
        "ellipse" => {
            wants(2, 3, "A,B[,ANGLE] (semi-axes in cm, degrees)")?;
            Shape::Ellipse {
                a: cm(0),
                b: cm(1),
                angle: angle(2),
            }
        }
        "polygon" => {
            wants(2, 3, "N,R[,ANGLE] (vertices, cm, degrees)")?;
            regular(v[0], cm(1), angle(2)).map_err(|why| format!("{text:?}: {why}"))?
        }
        other => {
            return Err(format!(
                "{text:?}: no obstacle {other:?}: one of disc, box, wall, ellipse, polygon"
            ));
        }
    };
    Ok(Obstacle {
        centre: DVec2::new(x, z) / 100.0,
        shape,
        give: None,
        fixed: false,
    })
}

/// Comma-separated finite numbers.
fn numbers(text: &str, what: &str) -> Result<Vec<f64>, String> {
    text.split(',')
        .map(|part| match part.trim().parse::<f64>() {
            Ok(v) if v.is_finite() => Ok(v),
            _ => Err(format!("{what}: {part:?} is not a number")),
        })
        .collect()
}

/// The regular polygon of `n` vertices on a circle of `radius` (m), the first at `angle`.
fn regular(n: f64, radius: f64, angle: f64) -> Result<Shape, String> {
    if n.fract() != 0.0 || !(3.0..=256.0).contains(&n) {
        return Err(format!("a polygon has 3 to 256 vertices, got {n}"));
    }
    let n = n as usize;
    let vertices = (0..n)
        .map(|k| {
            let t = angle + std::f64::consts::TAU * k as f64 / n as f64;
            let (sin, cos) = t.sin_cos();
            [radius * cos, radius * sin]
        })
        .collect();
    Ok(Shape::Polygon { vertices })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn each_kind_reads_and_a_bad_one_says_why() {
        let o = parse("box:6,4,30@0,10").expect("a box");
        assert_eq!(o.centre, DVec2::new(0.0, 0.1));
        assert!(
            matches!(o.shape, Shape::Rectangle { length, .. } if (length - 0.06).abs() < 1e-12)
        );
        assert!(
            matches!(parse("polygon:6,3").map(|o| o.shape), Ok(Shape::Polygon { vertices }) if vertices.len() == 6)
        );
        for bad in ["box:6", "star:3", "disc:x", "polygon:2.5,3", "wall:30,2@1"] {
            assert!(parse(bad).is_err(), "{bad}");
        }
    }
}
