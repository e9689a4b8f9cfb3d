//! The collision-state view (SPEC §6 and §8): the particle model's map of `omega tau` over the
//! states `(eta, phi)` of one post, with the forbidden region in grey, and the ensemble's
//! simulated head collisions on the same axes and colour scale, added as trials finish.

use egui::{Color32, Pos2, Rect, Sense, Stroke, StrokeKind, Vec2};
use sim::experiment::ensemble::Ensemble;
use sim::experiment::trial::{Interaction, Setup};
use sim::glam::DVec2;
use sim::model::particle::{Cell, Drive, StateMap};
use sim::{PhysicsConfig, Post};
use std::f64::consts::{FRAC_PI_2, PI, TAU};

/// The map's resolution here: enough to read, cheap enough to build in a frame or two.
const ETA_BINS: usize = 180;
const PHI_BINS: usize = 90;
const FORBIDDEN: Color32 = Color32::from_rgb(150, 150, 150);

/// The model for one set-up.
struct Model {
    drive: Drive,
    map: StateMap,
    /// The longest finished `omega tau`, the top of the colour scale.
    top: f64,
    texture: egui::TextureHandle,
}

/// The collision-state view and the particle model behind it.
pub struct StatesView {
    /// The physics the model was built for, and the model (or why it could not be built).
    model: Option<(PhysicsConfig, Result<Model, String>)>,
    show_model: bool,
    show_trials: bool,
    /// Draw the model's path for the trial being run, over the arena.
    pub show_path: bool,
    /// The last path traced: its start, the posts, the path.
    last_path: Option<(DVec2, Vec<Post>, Vec<DVec2>)>,
}

impl Default for StatesView {
    fn default() -> Self {
        Self {
            model: None,
            show_model: true,
            show_trials: true,
            show_path: true,
            last_path: None,
        }
    }
}

fn colour(cell: Cell, top: f64) -> Color32 {
    match cell {
        Cell::Forbidden => FORBIDDEN,
        Cell::Pinned => Color32::WHITE,
        Cell::Duration(w) => {
            let [r, g, b] = sim::io::palette::ramp(w / top);
            Color32::from_rgb(r, g, b)
        }
    }
}

impl StatesView {
    /// Builds the model for `setup` unless it is already built for it.
    fn ensure(&mut self, ctx: &egui::Context, setup: &Setup) {
        if self
            .model
            .as_ref()
            .is_some_and(|(physics, _)| *physics == setup.physics)
        {
            return;
        }
        let radius = setup
            .physics
            .posts
            .posts()
            .first()
            .map_or(sim::POST_RADIUS, |p| p.radius);
        let model = Drive::new(setup)
            .map_err(|e| format!("The particle model could not be built: {e}"))
            .map(|drive| {
                let map = drive.state_map(radius, ETA_BINS, PHI_BINS);
                let top = map
                    .cells
                    .iter()
                    .filter_map(|c| match c {
                        Cell::Duration(w) => Some(*w),
                        _ => None,
                    })
                    .fold(1e-9, f64::max);
                // Image row 0 is the largest phi: the top of the screen.
                let pixels = (0..PHI_BINS)
                    .rev()
                    .flat_map(|row| {
                        map.cells[row * ETA_BINS..(row + 1) * ETA_BINS]
                            .iter()
                            .map(|c| colour(*c, top))
                            .collect::<Vec<_>>()
                    })
                    .collect();
                let image = egui::ColorImage::new([ETA_BINS, PHI_BINS], pixels);
                let texture =
                    ctx.load_texture("collision states", image, egui::TextureOptions::NEAREST);
                Model {
                    drive,
                    map,
                    top,
                    texture,
                }
            });
        self.model = Some((setup.physics.clone(), model));
        self.last_path = None;
    }

    /// The fraction of allowed collision states in the model's map, once it is built.
    pub fn allowed_fraction(&self) -> Option<f64> {
        match &self.model {
            Some((_, Ok(model))) => Some(model.map.allowed_fraction()),
            _ => None,
        }
    }

    /// The model's path for a head of `physics` starting at `start`, if the model is built
    /// for that physics and the path is wanted. The last path is kept, so a frame that draws
    /// the same trial traces nothing.
    pub fn predicted_path(
        &mut self,
        physics: &PhysicsConfig,
        start: DVec2,
        posts: &[Post],
    ) -> Option<&[DVec2]> {
        let Some((built, Ok(model))) = &self.model else {
            return None;
        };
        if !self.show_path || built != physics {
            return None;
        }
        let fresh = self
            .last_path
            .as_ref()
            .is_some_and(|(s, p, _)| *s == start && p.as_slice() == posts);
        if !fresh {
            let path = model.drive.trace(start, posts).path;
            self.last_path = Some((start, posts.to_vec(), path));
        }
        self.last_path.as_ref().map(|(_, _, path)| path.as_slice())
    }

    /// Shows the view for `setup`, with `ensemble`'s head collisions; returns the index of the
    /// trial whose point was clicked, to replay.
    pub fn ui(
        &mut self,
        ui: &mut egui::Ui,
        setup: &Setup,
        ensemble: Option<&Ensemble>,
    ) -> Option<u64> {
        self.ensure(ui.ctx(), setup);
        ui.label(
            "Each point of the plane is a way a head can meet the post: where on the post \
             (phi, -90° is the point facing the robot) and when in its wave (eta). Colour is \
             how long the drive keeps the head pinned, omega tau. Grey states cannot happen: \
             the head would have to pass through the post or arrive moving away from it.",
        );
        ui.horizontal(|ui| {
            ui.checkbox(&mut self.show_model, "particle model")
                .on_hover_text(
                    "A disc as wide as the body, pushed along its free path; it slides round \
                     the post without friction and leaves once the drive points outward.",
                );
            ui.checkbox(&mut self.show_trials, "simulated trials")
                .on_hover_text("The full simulation's head collisions of the ensemble so far.");
            ui.checkbox(&mut self.show_path, "model path in the arena")
                .on_hover_text("Draws the particle model's path for the trial being run.");
        });
        let Some((_, model)) = &self.model else {
            return None;
        };
        let model = match model {
            Ok(model) => model,
            Err(why) => {
                ui.colored_label(ui.visuals().error_fg_color, why);
                return None;
            }
        };
        let width = ui.available_width().clamp(240.0, 560.0);
        let margin = Vec2::new(44.0, 30.0);
        let size = Vec2::new(width, width / 2.0 + margin.y);
        let (response, painter) = ui.allocate_painter(size, Sense::click());
        let plot = Rect::from_min_max(
            response.rect.min + Vec2::new(margin.x, 4.0),
            response.rect.max - Vec2::new(6.0, margin.y),
        );
        let to = |eta: f64, phi: f64| {
            Pos2::new(
                plot.left() + ((eta + PI) / TAU) as f32 * plot.width(),
                plot.bottom() - ((phi + FRAC_PI_2) / PI) as f32 * plot.height(),
            )
        };
        let visuals = ui.visuals();
        if self.show_model {
            painter.image(
                model.texture.id(),
                plot,
                Rect::from_min_max(Pos2::ZERO, Pos2::new(1.0, 1.0)),
                Color32::WHITE,
            );
        } else {
            painter.rect_filled(plot, 0.0, visuals.extreme_bg_color);
        }
        painter.rect_stroke(
            plot,
            0.0,
            Stroke::new(1.0, visuals.strong_text_color()),
            StrokeKind::Outside,
        );
        let text = visuals.text_color();
        let font = egui::FontId::proportional(11.0);
        for deg in [-180, -90, 0, 90, 180] {
            let p = to(f64::from(deg).to_radians(), -FRAC_PI_2);
            painter.text(
                p + Vec2::new(0.0, 3.0),
                egui::Align2::CENTER_TOP,
                format!("{deg}°"),
                font.clone(),
                text,
            );
        }
        for deg in [-90, -45, 0, 45, 90] {
            let p = to(-PI, f64::from(deg).to_radians());
            painter.text(
                p - Vec2::new(4.0, 0.0),
                egui::Align2::RIGHT_CENTER,
                format!("{deg}°"),
                font.clone(),
                text,
            );
        }
        painter.text(
            Pos2::new(plot.center().x, response.rect.bottom()),
            egui::Align2::CENTER_BOTTOM,
            "wave phase eta",
            font.clone(),
            text,
        );
        let mut trials = 0;
        let mut points: Vec<(Pos2, u64)> = Vec::new();
        if self.show_trials
            && let Some(ensemble) = ensemble
        {
            let omega = setup.physics.gait.omega();
            // A light outline keeps the points visible on the dark end of the map.
            let outline = Stroke::new(1.0, Color32::WHITE);
            for t in ensemble
                .used()
                .filter(|t| t.interaction == Interaction::Head)
            {
                let (Some(eta), Some(phi)) = (t.eta, t.phi) else {
                    continue;
                };
                let (eta, phi) = sim::experiment::measure::reflect_state(eta, phi);
                let [r, g, b] = sim::io::palette::ramp(omega * t.tau_max / model.top);
                let at = to(eta, phi);
                points.push((at, t.index));
                let square = Rect::from_center_size(at, Vec2::splat(6.0));
                painter.rect(
                    square,
                    0.0,
                    Color32::from_rgb(r, g, b),
                    outline,
                    StrokeKind::Middle,
                );
                trials += 1;
            }
        }
        let clicked = response
            .interact_pointer_pos()
            .filter(|_| response.clicked())
            .and_then(|at| {
                points
                    .iter()
                    .map(|(p, i)| (p.distance(at), *i))
                    .filter(|(d, _)| *d <= 8.0)
                    .min_by(|a, b| a.0.total_cmp(&b.0))
                    .map(|(_, i)| i)
            });
        if let Some(pointer) = response.hover_pos()
            && plot.contains(pointer)
        {
            let eta = -PI + f64::from((pointer.x - plot.left()) / plot.width()) * TAU;
            let phi = -FRAC_PI_2 + f64::from((plot.bottom() - pointer.y) / plot.height()) * PI;
            let (column, row) = model.map.cell_of(eta, phi);
            let what = match model.map.cells[row * model.map.eta_bins + column] {
                Cell::Forbidden => "forbidden".to_string(),
                Cell::Pinned => "still pinned when the drive ends".to_string(),
                Cell::Duration(w) => format!("model omega tau = {w:.2} rad"),
            };
            response.on_hover_text(format!(
                "eta = {:.0}°, phi = {:.0}°: {what}. Click a trial's square to replay it.",
                eta.to_degrees(),
                phi.to_degrees()
            ));
        }
        ui.horizontal(|ui| {
            ui.label("phi (vertical): impact location, left hits reflected onto the right.");
        });
        ui.weak(format!(
            "Colour: omega tau from 0 (black) to {:.1} rad (pale yellow). {} of the states \
             are allowed. {trials} simulated head collisions shown. Near the leading edge \
             (phi near -90°) the model keeps the head longer than the simulation does: the \
             real head slips back a little and grazes off.",
            model.top,
            format_args!("{:.0} %", model.map.allowed_fraction() * 100.0)
        ));
        clicked
    }
}
