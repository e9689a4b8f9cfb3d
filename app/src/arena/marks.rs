//! The arena's marks: the grid with its axes in cm, the scale bar, and the map's colour bar.

use super::camera::Camera;
use egui::{Color32, Pos2, Rect, Stroke, Vec2};
use sim::glam::DVec2;

/// Grid spacings to choose from, m: the smallest that leaves [`MIN_GRID_POINTS`] between lines.
const GRID_STEPS: [f64; 9] = [0.01, 0.02, 0.05, 0.1, 0.2, 0.5, 1.0, 2.0, 5.0];
/// The least distance between grid lines on the screen, points.
const MIN_GRID_POINTS: f32 = 48.0;

/// The grid spacing for `camera`, m.
pub fn grid_step(camera: Camera) -> f64 {
    GRID_STEPS
        .into_iter()
        .find(|s| *s as f32 * camera.scale >= MIN_GRID_POINTS)
        .unwrap_or(GRID_STEPS[GRID_STEPS.len() - 1])
}

/// A length in cm as a label: no decimals unless it needs them.
fn cm(metres: f64) -> String {
    let cm = metres * 100.0;
    if (cm - cm.round()).abs() < 1e-6 {
        format!("{cm:.0}")
    } else {
        format!("{cm:.1}")
    }
}

/// The grid over `rect`, with `x` labelled along the bottom edge and `z` up the left edge, in
/// cm. `to` maps world points to the screen.
pub fn grid(
    painter: &egui::Painter,
    rect: Rect,
    camera: Camera,
    to: impl Fn(DVec2) -> Pos2,
    visuals: &egui::Visuals,
) {
    let line = Stroke::new(1.0, visuals.widgets.noninteractive.bg_stroke.color);
    let step = grid_step(camera);
    let half = rect.size() / camera.scale / 2.0;
    let half = DVec2::new(f64::from(half.x), f64::from(half.y));
    let (lo, hi) = (
        DVec2::from(camera.centre) - half,
        DVec2::from(camera.centre) + half,
    );
    let font = egui::FontId::proportional(11.0);
    let text = visuals.weak_text_color();
    let first = |v: f64| (v / step).ceil() as i64;
    let last = |v: f64| (v / step).floor() as i64;
    for i in first(lo.x)..=last(hi.x) {
        let x = i as f64 * step;
        let bottom = to(DVec2::new(x, lo.y));
        painter.line_segment([to(DVec2::new(x, hi.y)), bottom], line);
        painter.text(
            egui::pos2(bottom.x + 2.0, rect.bottom() - 2.0),
            egui::Align2::LEFT_BOTTOM,
            cm(x),
            font.clone(),
            text,
        );
    }
    for i in first(lo.y)..=last(hi.y) {
        let z = i as f64 * step;
        let left = to(DVec2::new(lo.x, z));
        painter.line_segment([left, to(DVec2::new(hi.x, z))], line);
        painter.text(
            egui::pos2(rect.left() + 2.0, left.y - 1.0),
            egui::Align2::LEFT_BOTTOM,
            cm(z),
            font.clone(),
            text,
        );
    }
    painter.text(
        rect.left_bottom() + Vec2::new(2.0, -16.0),
        egui::Align2::LEFT_BOTTOM,
        "x, z in cm",
        font,
        text,
    );
}

/// A scale bar one grid step long, in the arena's lower left corner above the axis labels.
pub fn scale_bar(painter: &egui::Painter, rect: Rect, camera: Camera, visuals: &egui::Visuals) {
    let step = grid_step(camera);
    let length = step as f32 * camera.scale;
    let start = rect.left_bottom() + Vec2::new(40.0, -40.0);
    let end = start + Vec2::new(length, 0.0);
    let back = Rect::from_min_max(start - Vec2::new(8.0, 22.0), end + Vec2::new(8.0, 8.0));
    painter.rect_filled(back, 3.0, visuals.extreme_bg_color.gamma_multiply(0.85));
    let ink = Stroke::new(3.0, visuals.strong_text_color());
    painter.line_segment([start, end], ink);
    for end in [start, end] {
        painter.line_segment([end - Vec2::new(0.0, 5.0), end + Vec2::new(0.0, 5.0)], ink);
    }
    painter.text(
        egui::pos2((start.x + end.x) / 2.0, start.y - 6.0),
        egui::Align2::CENTER_BOTTOM,
        format!("{} cm", cm(step)),
        egui::FontId::proportional(13.0),
        visuals.strong_text_color(),
    );
}

/// How far the map's colour bar reaches in from the arena's right edge, points.
pub const COLOUR_BAR_WIDTH: f32 = 166.0;

/// The map's colour bar in the arena's lower right corner: the fraction of trials whose head
/// crossed a pixel, linear from 0 to `top` (and above: the scale saturates there).
pub fn colour_bar(painter: &egui::Painter, rect: Rect, top: f64, visuals: &egui::Visuals) {
    const STEPS: usize = 40;
    let bar = Rect::from_min_size(
        rect.right_bottom() - Vec2::new(COLOUR_BAR_WIDTH - 16.0, 176.0),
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

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_grid_step_keeps_lines_apart_and_grows_with_distance() {
        let at = |scale| {
            grid_step(Camera {
                centre: [0.0; 2],
                scale,
            })
        };
        assert_eq!(at(600.0), 0.1);
        assert_eq!(at(5000.0), 0.01);
        assert_eq!(at(100.0), 0.5);
        // Past the largest step, it stays there.
        assert_eq!(at(1.0), 5.0);
        for scale in [50.0, 300.0, 600.0, 2000.0, 20_000.0] {
            let step = at(scale) as f32 * scale;
            assert!(step >= MIN_GRID_POINTS, "{scale}: {step} points");
        }
    }

    #[test]
    fn lengths_read_in_whole_cm_where_they_can() {
        assert_eq!(cm(0.1), "10");
        assert_eq!(cm(-0.2), "-20");
        assert_eq!(cm(0.015), "1.5");
    }
}
