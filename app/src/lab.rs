//! The application: saved state, the live run, and the panels around the arena.

use crate::arena_view::{self, Camera};
use crate::live::LiveRun;
use sim::PhysicsConfig;

/// Receives `(key, value)` status pairs after each frame, for hosts that report them (the web
/// page sets them as `data-` attributes on the canvas; see the README's test hook).
pub type StatusSink = Box<dyn FnMut(&str, &str)>;

/// What the lab remembers between sessions.
#[derive(serde::Serialize, serde::Deserialize)]
#[serde(default)]
struct State {
    camera: Camera,
    /// Playback speed, simulated seconds per real second.
    speed: f64,
}

impl Default for State {
    fn default() -> Self {
        Self {
            camera: Camera::default(),
            speed: 2.0,
        }
    }
}

/// The active-collision lab.
pub struct LabApp {
    state: State,
    live: Option<LiveRun>,
    message: Option<String>,
    paused: bool,
    frames: u64,
    status: Option<StatusSink>,
}

impl LabApp {
    /// Creates the app, restoring saved state if there is any. `status` receives the ready
    /// hook's values.
    pub fn new(cc: &eframe::CreationContext<'_>, status: Option<StatusSink>) -> Self {
        let state = cc
            .storage
            .and_then(|s| eframe::get_value(s, eframe::APP_KEY))
            .unwrap_or_default();
        let mut app = Self {
            state,
            live: None,
            message: None,
            paused: false,
            frames: 0,
            status,
        };
        app.restart();
        app
    }

    fn restart(&mut self) {
        match LiveRun::new(PhysicsConfig::default()) {
            Ok(run) => {
                self.live = Some(run);
                self.message = None;
            }
            Err(err) => {
                self.live = None;
                self.message = Some(format!("Could not start the simulation: {err}"));
            }
        }
    }

    fn controls(&mut self, ui: &mut egui::Ui) {
        ui.heading("Active collisions");
        ui.label(
            "A 13-segment snake robot undulates into a rigid post. Its drive keeps pushing \
             into the post, so the contact lasts until the wave itself turns the head away.",
        );
        ui.separator();
        ui.horizontal(|ui| {
            let label = if self.paused { "Play" } else { "Pause" };
            if ui.button(label).clicked() {
                self.paused = !self.paused;
            }
            if ui.button("Restart").clicked() {
                self.restart();
            }
        });
        ui.add(
            egui::Slider::new(&mut self.state.speed, 1.0..=20.0)
                .text("× real time")
                .logarithmic(true),
        )
        .on_hover_text("Simulated seconds per real second.");
        if let Some(run) = &self.live {
            ui.label(format!("t = {:.1} s", run.sim().time()));
            let tracking = run.sim().tracking();
            ui.label(format!(
                "joint tracking error: {:.2}° rms",
                tracking.rms.to_degrees()
            ));
        }
        if let Some(message) = &self.message {
            ui.colored_label(ui.visuals().error_fg_color, message);
        }
        ui.separator();
        ui.weak("Ensembles, scattering maps and the post editor come next.");
    }

    fn report_status(&mut self) {
        let Some(sink) = &mut self.status else {
            return;
        };
        self.frames += 1;
        sink("frames", &self.frames.to_string());
        if self.frames == 1 {
            sink("ready", "true");
        }
        let time = self.live.as_ref().map_or(0.0, |r| r.sim().time());
        sink("sim-time", &format!("{time:.2}"));
        if let Some(message) = &self.message {
            sink("error", message);
        }
    }
}

impl eframe::App for LabApp {
    fn logic(&mut self, ctx: &egui::Context, _frame: &mut eframe::Frame) {
        if self.paused {
            return;
        }
        let dt = ctx.input(|i| i.stable_dt) as f64;
        if let Some(run) = &mut self.live {
            run.advance(dt * self.state.speed);
            if let Some(err) = run.error.take() {
                self.message = Some(format!("The physics failed: {err}"));
            } else if run.finished() {
                self.restart();
            }
        }
        ctx.request_repaint();
    }

    fn ui(&mut self, ui: &mut egui::Ui, _frame: &mut eframe::Frame) {
        egui::Panel::left("controls")
            .resizable(true)
            .default_size(280.0)
            .show(ui, |ui| self.controls(ui));
        egui::CentralPanel::default().show(ui, |ui| {
            if let Some(run) = &self.live {
                arena_view::show(ui, &mut self.state.camera, run.sim(), run.trail());
            }
        });
        self.report_status();
    }

    fn save(&mut self, storage: &mut dyn eframe::Storage) {
        eframe::set_value(storage, eframe::APP_KEY, &self.state);
    }
}
