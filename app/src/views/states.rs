//! The collision-state view (docs/particle-model.md): the particle model's map of `omega tau` over the
//! states `(eta, phi)` of one post, with the forbidden region in grey, and the ensemble's
//! simulated head collisions on the same axes and colour scale, added as trials finish.

use crate::widgets::chart::{Chart, Export, Key, Table};
use egui::Color32;
use egui_plot::{HoverPosition, MarkerShape, PlotImage, PlotPoint, Points};
use sim::experiment::ensemble::Ensemble;
use sim::experiment::trial::{Interaction, Setup};
use sim::glam::DVec2;
use sim::model::particle::{self, Cell, Drive, StateMap, Surface};
use sim::{PhysicsConfig, Post};

/// The map's resolution here: enough to read, cheap enough to build in a frame or two.
const ETA_BINS: usize = 180;
const PHI_BINS: usize = 90;
const FORBIDDEN: Color32 = Color32::from_rgb(150, 150, 150);

/// The model for one set-up.
struct Model {
    drive: Drive,
    /// The map of collision states, or why there is none (about an obstacle that is not a
    /// disc).
    states: Result<Map, String>,
}

/// The model's map of collision states, drawn.
struct Map {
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

/// A simulated head collision's state, in degrees, and its `omega tau_max`.
#[derive(Clone, Copy)]
struct HeadState {
    index: u64,
    eta: f64,
    phi: f64,
    omega_tau: f64,
    /// The trial's turn |theta|, degrees.
    turn: f64,
}

/// The model's cell at `(eta, phi)` in degrees.
fn model_at(map: &StateMap, eta: f64, phi: f64) -> Cell {
    let (column, row) = map.cell_of(eta.to_radians(), phi.to_radians());
    map.cells[row * map.eta_bins + column]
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

/// `map` drawn into a texture, with the top of its colour scale.
fn drawn_map(ctx: &egui::Context, map: StateMap) -> Map {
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
    let texture = ctx.load_texture("collision states", image, egui::TextureOptions::NEAREST);
    Map { map, top, texture }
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
        let model = Drive::new(setup)
            .map_err(|e| format!("The particle model could not be built: {e}"))
            .map(|drive| {
                let states = particle::state_map_radius(&setup.physics.posts)
                    .map(|radius| drawn_map(ctx, drive.state_map(radius, ETA_BINS, PHI_BINS)))
                    .map_err(|e| format!("No map here: {e}."));
                Model { drive, states }
            });
        self.model = Some((setup.physics.clone(), model));
        self.last_path = None;
    }

    /// The fraction of allowed collision states in the model's map, once it is built.
    pub fn allowed_fraction(&self) -> Option<f64> {
        match &self.model {
            Some((_, Ok(Model { states: Ok(m), .. }))) => Some(m.map.allowed_fraction()),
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
            let outlines = crate::setup::posts_cache::outlines(&physics.posts);
            let path = model
                .drive
                .trace(start, &Surface::placed(posts, &outlines))
                .path;
            self.last_path = Some((start, posts.to_vec(), path));
        }
        self.last_path.as_ref().map(|(_, _, path)| path.as_slice())
    }

    /// Shows the view for `setup`, with `ensemble`'s head collisions; returns the index of the
    /// trial whose point was clicked, to replay.
    pub fn ui(
        &mut self,
        ui: &mut egui::Ui,
        (setup, ensemble): (&Setup, Option<&Ensemble>),
        exports: &mut Vec<Export>,
    ) -> Option<u64> {
        self.ensure(ui.ctx(), setup);
        intro(ui);
        self.toggles(ui);
        let Some((_, model)) = &self.model else {
            return None;
        };
        let model = match model {
            Ok(Model {
                states: Ok(map), ..
            }) => map,
            Ok(Model {
                states: Err(why), ..
            }) => {
                ui.label(why);
                return None;
            }
            Err(why) => {
                ui.colored_label(ui.visuals().error_fg_color, why);
                return None;
            }
        };
        let heads = if self.show_trials
            && let Some(ensemble) = ensemble
        {
            head_states(setup, ensemble)
        } else {
            Vec::new()
        };
        let clicked = states_chart(ui, model, (&heads, self.show_model), exports);
        key(ui, model, heads.len());
        turn_fit(ui, &heads);
        clicked
    }

    /// Shows the checkboxes for what is drawn: the model, the trials, the path in the arena.
    fn toggles(&mut self, ui: &mut egui::Ui) {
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
    }
}

/// Says what the plane shows.
fn intro(ui: &mut egui::Ui) {
    ui.label(
        "Each point of the plane is a way a head can meet the post: where on the post \
         (phi, -90° is the point facing the robot) and when in its wave (eta). Colour is \
         how long the drive keeps the head pinned, omega tau. Grey states cannot happen: \
         the head would have to pass through the post or arrive moving away from it.",
    );
}

/// The states of `ensemble`'s head collisions that have them, left hits reflected onto the
/// right.
fn head_states(setup: &Setup, ensemble: &Ensemble) -> Vec<HeadState> {
    let mut heads: Vec<HeadState> = Vec::new();
    let omega = setup.physics.gait.omega();
    for t in ensemble
        .used()
        .filter(|t| t.interaction == Interaction::Head)
    {
        let (Some(eta), Some(phi)) = (t.eta, t.phi) else {
            continue;
        };
        let (eta, phi) = sim::experiment::measure::reflect_state(eta, phi);
        heads.push(HeadState {
            index: t.index,
            eta: eta.to_degrees(),
            phi: phi.to_degrees(),
            omega_tau: omega * t.tau_max,
            turn: t.theta.abs().to_degrees(),
        });
    }
    heads
}

/// The chart of the model's map (when `show_model`) and the trials `heads` over it; returns
/// the index of the trial whose square was clicked.
fn states_chart(
    ui: &mut egui::Ui,
    model: &Map,
    (heads, show_model): (&[HeadState], bool),
    exports: &mut Vec<Export>,
) -> Option<u64> {
    let width = ui.available_width().clamp(240.0, 560.0);
    let (map, top, texture) = (&model.map, model.top, model.texture.id());
    let shown = Chart::new(
        "collision_states",
        "wave phase eta (degrees)",
        "phi (degrees)",
    )
    .height(width / 2.0 + 40.0)
    .keys(if heads.is_empty() {
        Vec::new()
    } else {
        let [r, g, b] = sim::io::palette::ramp(0.6);
        vec![Key::solid(
            "simulated head collisions: squares in the map's colours, by their omega tau_max",
            Color32::from_rgb(r, g, b),
        )]
    })
    .hint("Click a trial's square to replay it.")
    .show(
        ui,
        exports,
        || states_table(map, heads),
        |plot| {
            plot.include_x(-180.0)
                .include_x(180.0)
                .include_y(-90.0)
                .include_y(90.0)
                .show_grid(false)
                .label_formatter(move |at| hover_reading(map, heads, at))
        },
        |plot| {
            if show_model {
                plot.image(PlotImage::new(
                    "particle model",
                    texture,
                    PlotPoint::new(0.0, 0.0),
                    egui::vec2(360.0, 180.0),
                ));
            }
            trial_points(plot, heads, top);
            clicked_trial(plot, heads)
        },
    );
    shown.inner
}

/// The trials' states beside the model's `omega tau` at each, for the CSV.
fn states_table(map: &StateMap, heads: &[HeadState]) -> Table {
    let mut table = Table::new(&[
        "trial",
        "eta_deg",
        "phi_deg",
        "omega_tau_max_rad",
        "model_omega_tau_rad",
    ]);
    for h in heads {
        let model = match model_at(map, h.eta, h.phi) {
            Cell::Duration(w) => w,
            Cell::Forbidden => f64::NAN,
            Cell::Pinned => f64::INFINITY,
        };
        table.row(&[h.index as f64, h.eta, h.phi, h.omega_tau, model]);
    }
    table
}

/// What the model says of the state under the pointer, after the simulated trial there if
/// the pointer is on one of `heads`.
fn hover_reading(map: &StateMap, heads: &[HeadState], at: &HoverPosition<'_>) -> Option<String> {
    let (eta, phi) = match at {
        HoverPosition::NearDataPoint { position, .. } | HoverPosition::Elsewhere { position } => {
            (position.x, position.y)
        }
    };
    let trial = match at {
        HoverPosition::NearDataPoint { .. } => heads.iter().find(|h| h.eta == eta && h.phi == phi),
        HoverPosition::Elsewhere { .. } => None,
    }
    .map_or(String::new(), |h| {
        format!(
            "trial {}: simulated omega tau_max = {:.2} rad\n",
            h.index, h.omega_tau
        )
    });
    let what = match model_at(map, eta, phi) {
        Cell::Forbidden => "forbidden".to_string(),
        Cell::Pinned => "still pinned when the drive ends".to_string(),
        Cell::Duration(w) => format!("model omega tau = {w:.2} rad"),
    };
    Some(format!("{trial}eta = {eta:.0}°, phi = {phi:.0}°: {what}"))
}

/// Draws the trials, coloured by their `omega tau` on the map's scale up to `top`.
fn trial_points(plot: &mut egui_plot::PlotUi<'_>, heads: &[HeadState], top: f64) {
    // The trials in the map's colours, a few shades apart, each over a light
    // square that keeps it visible on the dark end of the map.
    const SHADES: usize = 12;
    let all: Vec<[f64; 2]> = heads.iter().map(|h| [h.eta, h.phi]).collect();
    plot.points(
        Points::new("simulated head collisions", all)
            .shape(MarkerShape::Square)
            .color(Color32::WHITE)
            .radius(6.0)
            .id("trials' outline"),
    );
    let mut by_shade = vec![Vec::new(); SHADES];
    for h in heads {
        let shade = ((h.omega_tau / top).clamp(0.0, 1.0) * (SHADES - 1) as f64).round() as usize;
        by_shade[shade].push([h.eta, h.phi]);
    }
    for (shade, at) in by_shade.into_iter().enumerate() {
        let [r, g, b] = sim::io::palette::ramp(shade as f64 / (SHADES - 1) as f64);
        plot.points(
            Points::new("simulated head collisions", at)
                .shape(MarkerShape::Square)
                .color(Color32::from_rgb(r, g, b))
                .radius(4.2)
                // The outline under every square is read: its nearest point is the trial's.
                .allow_hover(false)
                .id(("trials", shade)),
        );
    }
}

/// The index of the trial whose square was clicked this frame, if one was.
fn clicked_trial(plot: &egui_plot::PlotUi<'_>, heads: &[HeadState]) -> Option<u64> {
    let clicked = plot.response().clicked();
    let pointer = plot.pointer_coordinate();
    pointer.filter(|_| clicked).and_then(|at| {
        let at = plot.screen_from_plot(at);
        heads
            .iter()
            .map(|h| {
                let p = plot.screen_from_plot(PlotPoint::new(h.eta, h.phi));
                (p.distance(at), h.index)
            })
            .filter(|(d, _)| *d <= 8.0)
            .min_by(|a, b| a.0.total_cmp(&b.0))
            .map(|(_, i)| i)
    })
}

/// Says how the trials' turn grows with their contact: the straight line fitted to |theta|
/// against omega tau_max.
fn turn_fit(ui: &mut egui::Ui, heads: &[HeadState]) {
    let xs: Vec<f64> = heads.iter().map(|h| h.omega_tau).collect();
    let ys: Vec<f64> = heads.iter().map(|h| h.turn).collect();
    if let Some(fit) = sim::stats::fit(&xs, &ys) {
        ui.label(format!(
            "The longer the contact, the larger the turn: |theta| = {:.1}° + {:.1}° per rad of \
             omega tau_max (r = {:.2}, {} head collisions; the Results window plots it).",
            fit.intercept, fit.slope, fit.r, fit.n
        ));
    }
}

/// Says what the axes and colours mean, with the colour bar, and how many trials are shown.
fn key(ui: &mut egui::Ui, model: &Map, trials: usize) {
    crate::widgets::colours::colour_bar(
        ui,
        "model omega tau",
        (model.top, "rad"),
        &[
            ("cannot happen", FORBIDDEN),
            ("still pinned", Color32::WHITE),
        ],
    );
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
}
