//! The arena's camera (where it looks, and how close) and the box it fits to.

use egui::{Pos2, Rect, Vec2};
use sim::glam::DVec2;

/// The camera's closest and furthest zoom, screen points per m.
pub const SCALES: (f32, f32) = (20.0, 20_000.0);

/// World-to-screen mapping: metres to points, `+z` up the screen.
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(default)]
pub struct Camera {
    /// World point `(x, z)` at the centre of the view, in m.
    pub centre: [f64; 2],
    /// Screen points per metre.
    pub scale: f32,
}

impl Default for Camera {
    fn default() -> Self {
        Self {
            centre: [0.0, -0.1],
            scale: 600.0,
        }
    }
}

impl Camera {
    /// The screen point of the world point `p` in the arena `rect`.
    pub fn to_screen(self, rect: Rect, p: DVec2) -> Pos2 {
        let d = (p - DVec2::from(self.centre)).as_vec2() * self.scale;
        rect.center() + Vec2::new(d.x, -d.y)
    }

    /// The world point under the screen point `p` in the arena `rect`: the inverse of
    /// [`Camera::to_screen`].
    pub fn to_world(self, rect: Rect, p: Pos2) -> DVec2 {
        let d = (p - rect.center()) / self.scale;
        DVec2::from(self.centre) + DVec2::new(f64::from(d.x), f64::from(-d.y))
    }

    /// Looks at the box `bounds` so that it fills `rect` less a strip `right` points wide at
    /// its right (where a key is drawn), with a margin, as near as the zoom's range allows.
    /// The strip is at most half the arena's width, so on a narrow arena the box may reach
    /// under the key.
    pub fn fit_beside(&mut self, rect: Rect, bounds: Bounds, right: f32) {
        let Some((lo, hi)) = bounds.corners() else {
            return;
        };
        let right = right.clamp(0.0, (rect.width() / 2.0).max(0.0));
        let size = (hi - lo).max(DVec2::splat(0.05));
        let width = f64::from(rect.width() - right);
        let fill = (width / size.x).min(f64::from(rect.height()) / size.y);
        self.scale = (0.9 * fill as f32).clamp(SCALES.0, SCALES.1);
        // The box's centre goes to the middle of what the strip leaves.
        let shift = DVec2::new(f64::from(right / 2.0 / self.scale), 0.0);
        self.centre = ((lo + hi) / 2.0 + shift).into();
    }
}

/// The smallest box round some points, in m; empty until a point is added.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Bounds(Option<(DVec2, DVec2)>);

impl Bounds {
    /// Grows the box to hold the disc of `radius` round `p`.
    pub fn add(&mut self, p: DVec2, radius: f64) {
        let (lo, hi) = (p - DVec2::splat(radius), p + DVec2::splat(radius));
        self.0 = Some(match self.0 {
            Some((a, b)) => (a.min(lo), b.max(hi)),
            None => (lo, hi),
        });
    }

    /// The box's lowest and highest corners, if it holds anything.
    pub fn corners(self) -> Option<(DVec2, DVec2)> {
        self.0
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_fit_beside_a_strip_keeps_the_box_out_of_it() {
        let rect = Rect::from_min_size(Pos2::ZERO, Vec2::new(800.0, 600.0));
        let mut bounds = Bounds::default();
        bounds.add(DVec2::new(-0.5, -0.2), 0.0);
        bounds.add(DVec2::new(0.5, 0.2), 0.0);
        let mut camera = Camera::default();
        camera.fit_beside(rect, bounds, 200.0);
        let right = camera.to_screen(rect, DVec2::new(0.5, 0.0)).x;
        let left = camera.to_screen(rect, DVec2::new(-0.5, 0.0)).x;
        assert!(right <= 600.0 && left >= 0.0, "{left}..{right}");
        assert!(
            (left + right - 600.0).abs() < 1.0,
            "centred on what is left: {left}..{right}"
        );
    }

    #[test]
    fn to_world_undoes_to_screen() {
        let camera = Camera {
            centre: [0.1, -0.3],
            scale: 750.0,
        };
        let rect = Rect::from_min_size(Pos2::new(280.0, 20.0), Vec2::new(600.0, 700.0));
        let p = DVec2::new(0.05, -0.12);
        let back = camera.to_world(rect, camera.to_screen(rect, p));
        assert!(back.distance(p) < 1e-6, "{back}");
    }
}
