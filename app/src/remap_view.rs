//! The remapping view (SPEC §9): for a row, which single-post collision states a neighbouring
//! post replaced, and by what. The row's starts are tiled by whole pitches and coloured by the
//! post their head hit longest; each replaced single-post start is joined to the row start
//! that replaced it.

use egui::{Color32, Pos2, Rect, Sense, Stroke, StrokeKind, Vec2};
use sim::experiment::ensemble::Ensemble;
use sim::experiment::trial::Setup;
use sim::model::remap::Report;
use sim::{PhysicsConfig, PostLayout};

/// Post colours, counted from the post in front: -2, -1, 0, +1, +2.
const POSTS: [Color32; 5] = {
    use crate::colours::rgb;
    let s = sim::io::palette::okabe_ito::SERIES;
    [rgb(s[0]), rgb(s[1]), rgb(s[2]), rgb(s[3]), rgb(s[4])]
};

/// The view, with the report cached for the ensembles it was made from.
#[derive(Default)]
pub struct RemapView {
    cached: Option<((usize, usize), Report)>,
}

/// Whether two set-ups differ only in their posts.
pub fn same_gait(a: &PhysicsConfig, b: &PhysicsConfig) -> bool {
    (&a.robot, &a.gait, &a.medium, &a.integrator) == (&b.robot, &b.gait, &b.medium, &b.integrator)
        && a.post_friction == b.post_friction
}

impl RemapView {
    /// Shows the remapping of the row ensemble `row` onto the single-post `single`.
    pub fn ui(&mut self, ui: &mut egui::Ui, single: (&Setup, &Ensemble), row: (&Setup, &Ensemble)) {
        let PostLayout::Row { gap, radius, .. } = row.0.physics.posts else {
            ui.label("Run a row of posts to remap it onto the single post.");
            return;
        };
        let pitch = gap + 2.0 * radius;
        let key = (single.1.len(), row.1.len());
        if self.cached.as_ref().is_none_or(|(k, _)| *k != key) {
            let report = sim::model::remap::report(
                &row.1.trials,
                &single.1.trials,
                &row.0.physics.posts.posts(),
                pitch,
                single.0.placement_box.size.x,
                row.0.physics.gait.omega(),
            );
            self.cached = Some((key, report));
        }
        let Some((_, report)) = &self.cached else {
            return;
        };
        ui.label(format!(
            "A row is periodic, every d + 2r = {:.1} cm. Its starts are repeated by whole \
             pitches to cover the single post's box, and each is coloured by the post its head \
             hit longest. A single-post start whose nearest row start hit a neighbouring post \
             was replaced: black squares, joined to their replacement.",
            pitch * 100.0
        ));
        let head_trials = single
            .1
            .used()
            .filter(|t| t.interaction == sim::experiment::trial::Interaction::Head)
            .count();
        ui.label(format!(
            "{} of {head_trials} single-post head collisions replaced; {} of those last longer.",
            report.replaced, report.replaced_longer
        ));
        if let Some(fit) = &report.identity_fit {
            ui.label(format!(
                "Row collisions against the nearest single-post state: omega tau_multi = \
                 {:.2} omega tau_single + {:.2} (r = {:.2}, {} states): each row collision is \
                 still a one-post collision.",
                fit.slope, fit.intercept, fit.r, fit.n
            ));
        }
        let centre = single.0.placement_box.min + single.0.placement_box.size / 2.0;
        let half = single.0.placement_box.size / 2.0 + sim::glam::DVec2::new(pitch / 2.0, 0.0);
        let width = ui.available_width().clamp(240.0, 520.0);
        let aspect = (half.y / half.x) as f32;
        let (response, painter) = ui.allocate_painter(
            Vec2::new(width, width * aspect.clamp(0.5, 1.0)),
            Sense::hover(),
        );
        let rect = response.rect;
        painter.rect_filled(rect, 0.0, ui.visuals().extreme_bg_color);
        let to = |p: sim::glam::DVec2| {
            let u = (p - (centre - half)) / (half * 2.0);
            Pos2::new(
                rect.left() + u.x as f32 * rect.width(),
                rect.bottom() - u.y as f32 * rect.height(),
            )
        };
        let inside = |p: sim::glam::DVec2| (p - centre).abs().cmple(half).all();
        for t in report.tiled.iter().filter(|t| inside(t.start)) {
            let colour = match t.post {
                Some(k) if (-2..=2).contains(&k) => POSTS[(k + 2) as usize],
                Some(_) => Color32::from_rgb(140, 86, 75),
                None => Color32::from_gray(150),
            };
            painter.circle_filled(to(t.start), 2.5, colour);
        }
        let outline = Stroke::new(1.0, ui.visuals().strong_text_color());
        for r in report.remapped.iter().filter(|r| r.replaced) {
            painter.line_segment([to(r.start), to(r.nearest.start)], outline);
            painter.rect(
                Rect::from_center_size(to(r.start), Vec2::splat(6.0)),
                0.0,
                Color32::BLACK,
                outline,
                StrokeKind::Middle,
            );
        }
        // The single post's box.
        let b = single.0.placement_box;
        painter.rect_stroke(
            Rect::from_two_pos(to(b.min), to(b.min + b.size)),
            0.0,
            Stroke::new(1.5, Color32::from_rgb(80, 200, 255)),
            StrokeKind::Middle,
        );
        ui.horizontal_wrapped(|ui| {
            for (k, name) in ["-2", "-1", "in front", "+1", "+2"].iter().enumerate() {
                ui.colored_label(POSTS[k], format!("• post {name}"));
            }
            ui.colored_label(Color32::from_gray(150), "• no head collision");
        });
        ui.weak("Blue: the single post's start box. Starts advance upward, toward the posts.");
    }
}
