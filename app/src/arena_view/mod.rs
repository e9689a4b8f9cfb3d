//! The arena: posts drawn to scale, the probability map as a heat map, the placement box, the
//! snake's segments, nose, tail and joints, and the head trail. Drag to pan, scroll to zoom.

use crate::post_editor::PostEditor;
use egui::{Color32, Pos2, Rect, Sense, Shape, Stroke, Vec2};
use sim::experiment::ensemble::MapGrid;
use sim::experiment::trial::PlacementBox;
use sim::glam::DVec2;
use sim::{Post, Simulation};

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
            centre: [0.0, 0.05],
            scale: 600.0,
        }
    }
}

impl Camera {
    fn to_screen(self, rect: Rect, p: DVec2) -> Pos2 {
        let d = (p - DVec2::from(self.centre)).as_vec2() * self.scale;
        rect.center() + Vec2::new(d.x, -d.y)
    }
}

/// What the arena shows.
pub struct Scene<'a> {
    /// The posts.
    pub posts: &'a [Post],
    /// The robot, if one is moving.
    pub sim: Option<&'a Simulation>,
    /// The head's trail.
    pub trail: &'a [DVec2],
    /// The particle model's path for the same start, drawn dashed (empty for none).
    pub model_path: &'a [DVec2],
    /// The probability map's texture, its grid, and the fraction of trials at the top of its
    /// colour scale.
    pub map: Option<(&'a egui::TextureHandle, MapGrid, f64)>,
    /// The placement box.
    pub placement_box: Option<PlacementBox>,
}

/// Draws `scene` filling `ui`, and handles pan and zoom of `camera`. With an `editor`, the
/// posts can be edited; returns the new layout when an edit is committed.
pub fn show(
    ui: &mut egui::Ui,
    camera: &mut Camera,
    scene: &Scene,
    editor: Option<&mut PostEditor>,
) -> Shown {
    let (response, painter) = ui.allocate_painter(ui.available_size(), Sense::click_and_drag());
    let rect = response.rect;
    let view = *camera;
    let to_world = move |p: Pos2| {
        DVec2::from(view.centre)
            + DVec2::new(
                f64::from((p.x - rect.center().x) / view.scale),
                f64::from(-(p.y - rect.center().y) / view.scale),
            )
    };
    let editing = editor.is_some();
    let (edit, busy, posts, selected) = match editor {
        Some(e) => {
            let (edit, busy) = e.interact(&response, scene.posts, to_world);
            (edit, busy, e.shown(scene.posts), e.selected)
        }
        None => (None, false, scene.posts.to_vec(), None),
    };
    if response.dragged() && !busy {
        let d = response.drag_delta() / camera.scale;
        camera.centre[0] -= d.x as f64;
        camera.centre[1] += d.y as f64;
    }
    if response.hovered() {
        let zoom = ui.input(|i| i.zoom_delta());
        if zoom != 1.0 {
            camera.scale = (camera.scale * zoom).clamp(50.0, 20_000.0);
        }
    }
    let visuals = ui.visuals();
    painter.rect_filled(rect, 0.0, visuals.extreme_bg_color);
    let cam = *camera;
    let to = |p: DVec2| cam.to_screen(rect, p);

    if let Some((texture, grid, _)) = scene.map {
        let size = DVec2::new(grid.nx as f64, grid.nz as f64) * grid.pixel;
        // Image row 0 is the largest z: the top of the screen.
        let corners = Rect::from_two_pos(to(grid.min), to(grid.min + size));
        painter.image(
            texture.id(),
            corners,
            Rect::from_min_max(Pos2::ZERO, Pos2::new(1.0, 1.0)),
            Color32::WHITE,
        );
    }

    // A 10 cm grid, so that sizes read at a glance.
    let grid = Stroke::new(1.0, visuals.widgets.noninteractive.bg_stroke.color);
    let half = rect.size() / cam.scale / 2.0;
    let half = DVec2::new(half.x as f64, half.y as f64);
    let (lo, hi) = (
        DVec2::from(cam.centre) - half,
        DVec2::from(cam.centre) + half,
    );
    let step = 0.1;
    let mut x = (lo.x / step).floor() * step;
    while x <= hi.x {
        painter.line_segment([to(DVec2::new(x, lo.y)), to(DVec2::new(x, hi.y))], grid);
        x += step;
    }
    let mut z = (lo.y / step).floor() * step;
    while z <= hi.y {
        painter.line_segment([to(DVec2::new(lo.x, z)), to(DVec2::new(hi.x, z))], grid);
        z += step;
    }

    if let Some(b) = scene.placement_box {
        let r = Rect::from_two_pos(to(b.min), to(b.min + b.size));
        painter.rect_stroke(
            r,
            0.0,
            Stroke::new(1.5, Color32::from_rgb(80, 200, 255)),
            egui::StrokeKind::Middle,
        );
    }

    let post_colour = visuals.widgets.inactive.fg_stroke.color;
    for (k, post) in posts.iter().enumerate() {
        painter.circle_filled(to(post.centre), post.radius as f32 * cam.scale, post_colour);
        if selected == Some(k) {
            painter.circle_stroke(
                to(post.centre),
                post.radius as f32 * cam.scale + 3.0,
                Stroke::new(2.0, visuals.selection.stroke.color),
            );
        }
    }
    if editing {
        painter.text(
            rect.left_top() + Vec2::new(8.0, 28.0),
            egui::Align2::LEFT_TOP,
            "Editing posts: click to add, drag to move, right-click or Delete to remove.",
            egui::FontId::proportional(13.0),
            visuals.strong_text_color(),
        );
    }

    if scene.model_path.len() > 1 {
        let points: Vec<Pos2> = scene.model_path.iter().map(|p| to(*p)).collect();
        let colour = Color32::from_rgb(60, 190, 120);
        painter.extend(Shape::dashed_line(
            &points,
            Stroke::new(2.0, colour),
            8.0,
            5.0,
        ));
        painter.text(
            rect.left_top() + Vec2::new(8.0, 8.0),
            egui::Align2::LEFT_TOP,
            "dashed: the particle model's head path",
            egui::FontId::proportional(13.0),
            colour,
        );
    }

    // The head's trail, under the robot.
    if scene.trail.len() > 1 {
        let points: Vec<Pos2> = scene.trail.iter().map(|p| to(*p)).collect();
        painter.add(Shape::line(
            points,
            Stroke::new(1.5, Color32::from_rgb(230, 120, 40)),
        ));
    }
    let clicked = (!editing && response.clicked())
        .then(|| response.interact_pointer_pos())
        .flatten()
        .map(to_world);
    let shown = Shown {
        edited: edit,
        clicked,
    };
    if let Some((_, _, top)) = scene.map {
        colour_bar(&painter, rect, top, visuals);
    }
    let Some(sim) = scene.sim else {
        return shown;
    };
    let body = if visuals.dark_mode {
        Color32::from_rgb(90, 160, 220)
    } else {
        Color32::from_rgb(30, 90, 160)
    };
    let outline = Stroke::new(1.0, visuals.strong_text_color());
    for (k, shape) in sim.shapes().iter().enumerate() {
        let (centre, axis) = sim.segment_pose(k);
        let along = axis * shape.box_half_length;
        let across = axis.perp() * shape.half_width;
        let mid = centre + axis * shape.box_offset;
        let corners = [
            mid + along + across,
            mid - along + across,
            mid - along - across,
            mid + along - across,
        ];
        painter.add(Shape::convex_polygon(
            corners.iter().map(|p| to(*p)).collect(),
            body,
            outline,
        ));
        for disc in &shape.discs {
            painter.circle(
                to(centre + axis * disc.offset),
                disc.radius as f32 * cam.scale,
                body,
                outline,
            );
        }
    }
    // The head point, where trails and measurements are taken.
    painter.circle_filled(to(sim.head()), 3.0, Color32::from_rgb(230, 120, 40));
    shown
}

/// The map's colour bar in the arena's lower right corner: the fraction of trials whose head
/// crossed a pixel, linear from 0 to `top` (and above: the scale saturates there).
fn colour_bar(painter: &egui::Painter, rect: Rect, top: f64, visuals: &egui::Visuals) {
    const STEPS: usize = 40;
    let bar = Rect::from_min_size(
        rect.right_bottom() - Vec2::new(150.0, 176.0),
        Vec2::new(14.0, 140.0),
    );
    let back = Rect::from_min_max(
        bar.left_top() - Vec2::new(8.0, 24.0),
        bar.right_bottom() + Vec2::new(130.0, 8.0),
    );
    painter.rect_filled(back, 4.0, visuals.extreme_bg_color.gamma_multiply(0.85));
    let height = bar.height() / STEPS as f32;
    for k in 0..STEPS {
        let v = (k as f64 + 0.5) / STEPS as f64;
        let [r, g, b] = sim::io::palette::ramp(v);
        let y = bar.bottom() - (k as f32 + 1.0) * height;
        painter.rect_filled(
            Rect::from_min_size(
                egui::pos2(bar.left(), y),
                Vec2::new(bar.width(), height + 0.5),
            ),
            0.0,
            Color32::from_rgb(r, g, b),
        );
    }
    let text = visuals.text_color();
    let font = egui::FontId::proportional(12.0);
    let label = |at: Pos2, s: String| {
        painter.text(at, egui::Align2::LEFT_CENTER, s, font.clone(), text);
    };
    label(
        bar.right_top() + Vec2::new(6.0, 0.0),
        format!("{:.1} % or more", top * 100.0),
    );
    label(bar.right_bottom() + Vec2::new(6.0, -4.0), "0 %".into());
    painter.text(
        bar.left_top() - Vec2::new(0.0, 6.0),
        egui::Align2::LEFT_BOTTOM,
        "heads crossing a pixel",
        font,
        text,
    );
}

/// What the user did in the arena this frame.
pub struct Shown {
    /// The custom posts after an edit.
    pub edited: Option<Vec<Post>>,
    /// Where the arena was clicked (not editing), `(x, z)` in m.
    pub clicked: Option<DVec2>,
}

/// The distance (m) from `p` to the polyline `path`.
pub fn distance_to_path(p: DVec2, path: &[DVec2]) -> f64 {
    path.windows(2)
        .map(|w| {
            let (a, b) = (w[0], w[1]);
            let ab = b - a;
            let t = ((p - a).dot(ab) / ab.length_squared().max(1e-18)).clamp(0.0, 1.0);
            p.distance(a + ab * t)
        })
        .fold(f64::INFINITY, f64::min)
}

/// The probability map as an image for a texture, with the shared colour ramp, transparent
/// where no trial passed.
/// Also returns the fraction of trials at the top of the colour scale.
pub fn map_image(ensemble: &sim::experiment::ensemble::Ensemble) -> (egui::ColorImage, f64) {
    let g = ensemble.grid;
    let p = ensemble.probability();
    let top = sim::experiment::ensemble::colour_scale_of(&p);
    let mut pixels = Vec::with_capacity(g.nx * g.nz);
    for j in (0..g.nz).rev() {
        for i in 0..g.nx {
            let v = p[j * g.nx + i];
            pixels.push(if v > 0.0 {
                let [r, gr, b] = sim::io::palette::ramp(v / top);
                Color32::from_rgb(r, gr, b)
            } else {
                Color32::TRANSPARENT
            });
        }
    }
    (egui::ColorImage::new([g.nx, g.nz], pixels), top)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn distance_to_a_path_is_to_its_nearest_piece() {
        let path = [DVec2::ZERO, DVec2::new(1.0, 0.0), DVec2::new(1.0, 1.0)];
        let close = |a: f64, b: f64| (a - b).abs() < 1e-12;
        assert!(close(distance_to_path(DVec2::new(0.5, 0.2), &path), 0.2));
        assert!(close(distance_to_path(DVec2::new(1.3, 0.5), &path), 0.3));
        // Past the ends, the distance is to the end point.
        assert!(close(distance_to_path(DVec2::new(-0.3, -0.4), &path), 0.5));
        assert!(distance_to_path(DVec2::ZERO, &path[..1]).is_infinite());
    }
}
