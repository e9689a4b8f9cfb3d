//! The lab itself: what it holds, how it is made, and how it draws each frame (the controls,
//! the Learn panel, the arena, the windows and the prompt), then applies what was asked and
//! reports its status.

use super::command::Command;
use super::controls::Controls;
use super::messages::Messages;
use super::remembered::State;
use super::runs::Runs;
use super::scene::{Arena, Follow, Map};
use super::status::Status;
use super::windows::Windows;
use super::{elsewhere, layout, offer, remembered, scene, status};
use crate::host::link::Follower;
use crate::host::share::Share;
use crate::host::snapshot::Snapshot;
use crate::host::startup::{SaveFile, Startup, StatusSink};
use crate::setup::post_editor::PostEditor;
use crate::views::View;

/// A guess made before an ensemble, and once it has finished, what its trials say beside it.
pub(super) struct Guessed {
    /// The ensemble's serial number.
    pub serial: u64,
    /// The guess, if one was made.
    pub guess: Option<crate::views::predict::Guess>,
    /// The guess beside the verdict, once the ensemble has finished.
    pub said: Option<String>,
}

/// The active-collision lab.
pub struct LabApp {
    /// What is remembered between sessions: the camera, the speed, the set-up, Learn.
    pub(super) state: State,
    /// The live run, the ensemble, the sweep and the replay.
    pub(super) runs: Runs,
    /// The windows: which are open, and their own state.
    pub(super) windows: Windows,
    /// The message and the notice beside the controls.
    pub(super) messages: Messages,
    /// The probability map's texture.
    pub(super) map: Map,
    /// The post editor (the set-up panel's and the arena's).
    pub(super) editor: PostEditor,
    /// The share panel's state.
    pub(super) share: Share,
    /// Saves exported files, if the host can.
    pub(super) save: Option<SaveFile>,
    /// The lab's address without its query, for links.
    pub(super) page: Option<String>,
    /// A window being saved as PNG.
    pub(super) snapshot: Snapshot,
    /// The host's status hook.
    pub(super) status: Status,
    /// Keeps the host's copy of the link up to date.
    pub(super) link: Follower,
    /// Whether the controls' sheet is open (narrow screens).
    pub(super) sheet_open: bool,
    /// Whether the camera follows the ensemble's map.
    pub(super) follow: Follow,
    /// The prediction prompt, if it is open: `Some(true)` on the frame it opens.
    pub(super) asking: Option<bool>,
    /// The guess made for an ensemble, if one was asked for.
    pub(super) guess: Option<Guessed>,
}

impl LabApp {
    /// Creates the app, restoring saved state if there is any. `status` receives the ready
    /// hook's values.
    pub fn new(
        cc: &eframe::CreationContext<'_>,
        status: Option<StatusSink>,
        startup: Startup,
    ) -> Self {
        let saved = cc
            .storage
            .and_then(|s| eframe::get_value(s, eframe::APP_KEY));
        Self::start(&cc.egui_ctx, saved, status, startup)
    }

    /// Creates the app on `ctx` with nothing remembered, as on a first visit: for hosts
    /// without eframe's storage, such as tests that drive the whole lab.
    pub fn headless(ctx: &egui::Context, status: Option<StatusSink>, startup: Startup) -> Self {
        Self::start(ctx, None, status, startup)
    }

    /// The guess for the ensemble shown beside what its trials say, once it has finished
    /// (worked out once, when it finishes).
    fn prediction(&mut self) -> Option<String> {
        let guessed = self.guess.as_mut()?;
        let run = self.runs.ensemble.as_ref()?;
        if guessed.serial != self.runs.serial || !run.finished() {
            return None;
        }
        if guessed.said.is_none() {
            guessed.said = crate::views::predict::verdict_of(run.ensemble())
                .map(|v| crate::views::predict::compare(guessed.guess, v));
        }
        guessed.said.clone()
    }

    /// The set-up of the next ensemble.
    pub fn config(&self) -> &sim::Config {
        &self.state.config
    }

    /// The link that reproduces the current set-up (query only, without `run`).
    pub fn query(&self) -> String {
        crate::host::link::to_query(&self.state.config, false)
    }

    /// How many trials the results view's statistics count, once it has shown them.
    pub fn results_used(&self) -> Option<usize> {
        self.windows.results.used()
    }

    /// The sweep's finished gaps so far: the gap between post surfaces (m) and theta_70 (rad)
    /// with its bootstrap interval.
    pub fn sweep_points(&self) -> Vec<(f64, sim::stats::Estimate)> {
        self.windows
            .sweep
            .points()
            .iter()
            .map(|p| (p.gap, p.theta_70))
            .collect()
    }

    /// The query that reproduces the set-up and the open views (it does not run on open).
    pub fn address(&self) -> String {
        self.link.address(
            &self.state.config,
            self.windows.views,
            &self.windows.link_keys(),
        )
    }

    /// Saves a window's snapshot once the host has delivered it.
    fn save_snapshot(&mut self, ctx: &egui::Context) {
        if self.snapshot.waiting() {
            ctx.request_repaint();
        }
        let Some((name, png)) = self.snapshot.take(ctx.pixels_per_point()) else {
            return;
        };
        match png {
            Ok(bytes) => save_file(
                (&mut self.save, &mut self.messages),
                &name,
                &bytes,
                "image/png",
            ),
            Err(why) => self.messages.message = Some(format!("{name} was not saved: {why}")),
        }
    }

    /// One whole frame without eframe: steps what is running, then draws into `ui`.
    pub fn frame(&mut self, ui: &mut egui::Ui) {
        self.advance(ui.ctx());
        self.draw(ui, None);
    }

    /// Steps the replay, the ensemble or the live run, as far as one frame allows.
    fn advance(&mut self, ctx: &egui::Context) {
        self.runs.advance(
            ctx,
            &mut self.state,
            &mut self.windows.sweep,
            &mut self.messages,
        );
        let windows = &mut self.windows;
        windows
            .tracks
            .advance(ctx, &self.state.config.physics, &mut windows.views);
    }

    /// Draws the lab into `ui`, then applies what was asked; `cpu` is the app's own time in
    /// the last frame, s, if known.
    fn draw(&mut self, ui: &mut egui::Ui, cpu: Option<f32>) {
        let mut commands = Vec::new();
        let ctx = ui.ctx().clone();
        self.set_display(&ctx);
        let narrow = layout::is_narrow(&ctx);
        let (width, height) = (ctx.content_rect().width(), ctx.content_rect().height());
        if narrow {
            layout::bar(
                ui,
                &mut self.sheet_open,
                self.state.learn_open,
                &self.runs,
                &mut commands,
            );
        }
        let prediction = self.prediction();
        if !narrow || self.sheet_open {
            self.controls_panel(ui, (narrow, height), prediction.as_deref(), &mut commands);
        }
        if self.state.learn_open && !(narrow && self.sheet_open) {
            self.learn_panel(ui, (width, height), &mut commands);
        }
        self.map.refresh(&ctx, &self.runs);
        let seen = self.arena(ui, &mut commands);
        self.runs.keep_reference();
        let offers = status::Offers {
            kept: self.runs.offer(&self.state.config).map(|kept| {
                let room = self.runs.store_room();
                // Only an ensemble of the set-up can take them, not a pair ensemble.
                let running = self.runs.ensemble.as_ref().is_some_and(|e| !e.finished());
                offer::show(ui.ctx(), kept, running, room, &mut commands)
            }),
            elsewhere: self
                .runs
                .elsewhere
                .as_ref()
                .map(|w| elsewhere::show(ui.ctx(), w.state(), &mut commands)),
        };
        self.show_windows(&ctx, &mut commands);
        self.prompt(&ctx, &mut commands);
        self.apply(ui.ctx(), commands);
        self.save_snapshot(ui.ctx());
        let layout = status::Layout {
            narrow,
            sheet_open: self.sheet_open,
            controls: layout::controls_button_at(&ctx),
            run: layout::run_button_at(&ctx),
            first_guess: crate::views::predict::first_choice_at(&ctx),
            prediction,
        };
        self.status.report(
            &ctx,
            cpu,
            &self.runs,
            &self.windows,
            &self.state.config,
            &self.messages,
            &offers,
            (seen.as_ref(), layout, self.state.camera),
        );
        let keys = self.windows.link_keys();
        self.link
            .follow(ui.ctx(), &self.state.config, (self.windows.views, &keys));
    }

    /// Sets the zoom (the projector's, or none) and whether egui speaks to the screen reader,
    /// as the state asks.
    fn set_display(&self, ctx: &egui::Context) {
        let zoom = if self.state.projector {
            remembered::PROJECTOR_ZOOM
        } else {
            1.0
        };
        if ctx.zoom_factor() != zoom {
            ctx.set_zoom_factor(zoom);
        }
        if ctx.options(|o| o.screen_reader) != self.state.read_aloud {
            let on = self.state.read_aloud;
            ctx.options_mut(|o| o.screen_reader = on);
        }
    }

    /// Shows the controls' panel (the sheet, when `narrow`), scrolling; `height` is the
    /// screen's.
    fn controls_panel(
        &mut self,
        ui: &mut egui::Ui,
        (narrow, height): (bool, f32),
        prediction: Option<&str>,
        commands: &mut Vec<Command>,
    ) {
        layout::controls_panel(narrow, height).show(ui, |ui| {
            egui::ScrollArea::vertical().show(ui, |ui| {
                Controls {
                    prediction,
                    state: &self.state,
                    runs: &self.runs,
                    messages: &self.messages,
                    views: self.windows.views,
                    page: self.page.as_deref(),
                    editor: &mut self.editor,
                    share: &mut self.share,
                    save: self.save.as_mut(),
                }
                .show(ui, commands);
            });
        });
    }

    /// Shows the Learn panel, scrolling under its header.
    fn learn_panel(
        &mut self,
        ui: &mut egui::Ui,
        (width, height): (f32, f32),
        commands: &mut Vec<Command>,
    ) {
        layout::learn_panel(width, height).show(ui, |ui| {
            layout::learn_header(ui, commands);
            egui::ScrollArea::vertical().show(ui, |ui| {
                if let Some(action) = self.windows.learn.ui(ui) {
                    commands.push(Command::SetUpStep(action));
                }
            });
        });
    }

    /// Shows the arena in the middle, and notes where it is; returns what it drew.
    fn arena(&mut self, ui: &mut egui::Ui, commands: &mut Vec<Command>) -> Option<scene::Seen> {
        let arena = egui::CentralPanel::default().show(ui, |ui| {
            Arena {
                runs: &self.runs,
                map: &self.map,
                config: &self.state.config,
                camera: &mut self.state.camera,
                states: &mut self.windows.states,
                editor: &mut self.editor,
                follow: &mut self.follow,
                forces: &self.state.forces,
            }
            .show(ui, commands)
        });
        crate::widgets::noted::note(ui.ctx(), crate::widgets::noted::ARENA, arena.response.rect);
        arena.inner
    }

    /// Shows the open windows, the tracked run's among them, with their exports.
    fn show_windows(&mut self, ctx: &egui::Context, commands: &mut Vec<Command>) {
        let model_setup = self
            .windows
            .views
            .contains(View::States)
            .then(|| self.runs.model_setup(&self.state.config));
        self.windows
            .show(ctx, (&self.runs, &self.state.config), model_setup, commands);
        let mut exports = Vec::new();
        let views = self.windows.views;
        self.windows
            .tracks
            .window(ctx, views, (commands, &mut exports));
        commands.extend(exports.into_iter().map(Command::Export));
    }

    /// Shows the prediction prompt while it is open.
    fn prompt(&mut self, ctx: &egui::Context, commands: &mut Vec<Command>) {
        if let Some(opening) = self.asking {
            if let Some(answer) = crate::views::predict::prompt(ctx, opening) {
                commands.push(Command::Predicted(answer));
            }
            self.asking = Some(false);
        }
    }
}

impl eframe::App for LabApp {
    fn logic(&mut self, ctx: &egui::Context, _frame: &mut eframe::Frame) {
        self.advance(ctx);
    }

    fn ui(&mut self, ui: &mut egui::Ui, frame: &mut eframe::Frame) {
        let cpu = frame.info().cpu_usage;
        self.draw(ui, cpu);
    }

    fn save(&mut self, storage: &mut dyn eframe::Storage) {
        eframe::set_value(storage, eframe::APP_KEY, &self.state);
        self.runs.flush_kept();
    }
}

/// Saves the file `name` through the host's `save`, and says how it went in `said`.
pub(super) fn save_file(
    (save, said): (&mut Option<SaveFile>, &mut Messages),
    name: &str,
    bytes: &[u8],
    mime: &str,
) {
    let saved = match save {
        Some(save) => save(name, bytes, mime),
        None => Err("this host cannot save files".into()),
    };
    match saved {
        Ok(notice) => said.notice = Some(notice),
        Err(why) => said.message = Some(format!("{name} was not saved: {why}")),
    }
}
