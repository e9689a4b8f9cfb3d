//! The windows over the arena: the collision states, remapping, results, the sweep, the trial
//! inspector. Each shows what the runs hold and pushes [`Command`]s for
//! what the user asked; only the windows' own view state changes here.

use super::command::Command;
use super::layout::{TALL, placed};
use super::runs::{Reference, Runs};
use crate::learn::Learn;
use crate::live::ensemble::LiveEnsemble;
use crate::views::design::DesignView;
use crate::views::inspector::Inspector;
use crate::views::remap::RemapView;
use crate::views::results::ResultsView;
use crate::views::robots::{RobotsAsk, RobotsView};
use crate::views::states::StatesView;
use crate::views::sweep::{SweepAction, SweepView};
use crate::views::{View, Views};
use crate::widgets::chart::Export;
use sim::Setup;

/// The windows: which are open, and each one's own state.
pub(super) struct Windows {
    /// The open views (the link names them).
    pub views: Views,
    /// The collision-state view and its particle model.
    pub states: StatesView,
    remap: RemapView,
    /// The results view.
    pub results: ResultsView,
    /// The sweep view and its points.
    pub sweep: SweepView,
    /// The Learn panel's step.
    pub learn: Learn,
    /// The tracked run and its window.
    pub tracks: super::tracks::Tracks,
    /// The robots window's own state.
    pub robots: RobotsView,
    /// The design window's own state.
    pub design: DesignView,
}

/// A button that saves its window as the PNG `name`; returns whether it was pressed. Where
/// it was drawn is noted for the status hook ([`save_button_at`]).
fn save_png_button(ui: &mut egui::Ui, enabled: bool, name: &str) -> bool {
    let button = ui
        .add_enabled(enabled, egui::Button::new("Save as PNG"))
        .on_hover_text(format!("This window's plots as drawn, as {name}."))
        .on_disabled_hover_text("Nothing to save yet.");
    crate::widgets::noted::note(ui.ctx(), &format!("save {name}"), button.rect);
    button.clicked()
}

/// Where the window's *Save as PNG* button for the file `name` was drawn this frame, if it was.
pub(super) fn save_button_at(ctx: &egui::Context, name: &str) -> Option<egui::Rect> {
    crate::widgets::noted::take(ctx, &format!("save {name}"))
}

impl Windows {
    /// The windows, with `views` open, and the tracked run's.
    pub fn new(views: Views, tracks: super::tracks::Tracks) -> Self {
        Self {
            views,
            states: StatesView::default(),
            remap: RemapView::default(),
            results: ResultsView::default(),
            sweep: SweepView::default(),
            learn: Learn::default(),
            tracks,
            robots: RobotsView::default(),
            design: DesignView::default(),
        }
    }

    /// The open windows' own keys for the link (each with its leading `&`): the *Robots*
    /// window's settings while it is open.
    pub fn link_keys(&self) -> String {
        let mut keys = String::new();
        if self.views.contains(View::Robots) {
            keys.push_str(&self.robots.link_keys());
        }
        if self.views.contains(View::Design) {
            keys.push_str(&self.design.link_keys());
        }
        keys
    }

    /// Shows every open window over what `runs` holds (`config` is the next run's set-up).
    /// `model_setup` is the particle model's set-up (given while the state view is open). Learn is not a window: it docks beside
    /// the arena (see `super::layout`).
    pub fn show(
        &mut self,
        ctx: &egui::Context,
        (runs, config): (&Runs, &sim::Config),
        model_setup: Option<Result<Setup, String>>,
        commands: &mut Vec<Command>,
    ) {
        let ensemble = runs.ensemble.as_ref();
        // What the windows' charts asked to save, carried out as commands after them.
        let mut exports = Vec::new();
        if let Some(setup) = model_setup.filter(|_| self.views.contains(View::States)) {
            self.states_window(ctx, &setup, ensemble, (&mut *commands, &mut exports));
        }
        if self.views.contains(View::Remap) {
            self.remap_window(
                ctx,
                runs.reference.as_ref(),
                ensemble,
                (&mut *commands, &mut exports),
            );
        }
        if self.views.contains(View::Results) {
            self.results_window(ctx, ensemble, (&mut *commands, &mut exports));
        }
        if self.views.contains(View::Sweep) {
            self.sweep_window(ctx, runs.sweep_progress(), (&mut *commands, &mut exports));
        }
        if self.views.contains(View::Robots) {
            self.robots_window(ctx, (runs, config), commands);
        } else {
            self.robots.stop();
        }
        if self.views.contains(View::Design) {
            self.design_window(ctx, runs, (&mut *commands, &mut exports));
        }
        if let Some(replay) = &runs.replay {
            inspector_window(ctx, replay, (&mut *commands, &mut exports));
        }
        if let Some(field) = &runs.field {
            crate::views::field::window(ctx, (field, config.trials), &mut exports);
        }
        commands.extend(exports.into_iter().map(Command::Export));
    }

    fn states_window(
        &mut self,
        ctx: &egui::Context,
        setup: &Result<Setup, String>,
        ensemble: Option<&LiveEnsemble>,
        (commands, exports): (&mut Vec<Command>, &mut Vec<Export>),
    ) {
        let mut open = true;
        // Over the arena's right-hand side, clear of the controls.
        let picked = placed(
            "Collision states",
            ctx,
            (egui::Align2::RIGHT_TOP, egui::vec2(-12.0, 12.0)),
            egui::vec2(400.0, 620.0),
            &mut open,
        )
        .show(ctx, |ui| match setup {
            Ok(setup) => self
                .states
                .ui(ui, (setup, ensemble.map(LiveEnsemble::ensemble)), exports),
            Err(why) => {
                ui.colored_label(ui.visuals().error_fg_color, why);
                None
            }
        })
        .and_then(|r| r.inner)
        .flatten();
        if !open {
            commands.push(Command::Close(View::States));
        }
        if let Some(index) = picked {
            commands.push(Command::Replay(index));
        }
    }

    fn robots_window(
        &mut self,
        ctx: &egui::Context,
        (runs, config): (&Runs, &sim::Config),
        commands: &mut Vec<Command>,
    ) {
        let mut open = true;
        let asked = placed(
            "Robots meeting robots",
            ctx,
            (egui::Align2::RIGHT_TOP, egui::vec2(-12.0, 12.0)),
            egui::vec2(420.0, TALL),
            &mut open,
        )
        .show(ctx, |ui| {
            let pairs = (runs.pairs.as_ref(), config.trials, config.seed);
            self.robots.ui(ui, &config.physics, pairs)
        });
        if !open {
            commands.push(Command::Close(View::Robots));
        }
        match asked.and_then(|r| r.inner).flatten() {
            Some(RobotsAsk::RunPairs(setup)) => commands.push(Command::RunPairs(setup)),
            Some(RobotsAsk::StopPairs) => commands.push(Command::StopEnsemble),
            None => {}
        }
    }

    fn design_window(
        &mut self,
        ctx: &egui::Context,
        runs: &Runs,
        (commands, exports): (&mut Vec<Command>, &mut Vec<Export>),
    ) {
        let mut open = true;
        let asked = placed(
            "Design",
            ctx,
            (egui::Align2::RIGHT_TOP, egui::vec2(-12.0, 12.0)),
            egui::vec2(420.0, TALL),
            &mut open,
        )
        .show(ctx, |ui| {
            egui::ScrollArea::vertical()
                .show(ui, |ui| self.design.ui(ui, runs.design.as_ref(), exports))
                .inner
        });
        if !open {
            commands.push(Command::Close(View::Design));
        }
        if let Some(ask) = asked.and_then(|r| r.inner).flatten() {
            commands.push(Command::Design(ask));
        }
    }

    fn remap_window(
        &mut self,
        ctx: &egui::Context,
        reference: Option<&Reference>,
        ensemble: Option<&LiveEnsemble>,
        (commands, exports): (&mut Vec<Command>, &mut Vec<Export>),
    ) {
        let mut open = true;
        placed(
            "Remapping",
            ctx,
            (egui::Align2::RIGHT_BOTTOM, egui::vec2(-12.0, -12.0)),
            egui::vec2(420.0, 600.0),
            &mut open,
        )
        .show(ctx, |ui| {
            let row =
                ensemble.filter(|r| matches!(r.setup().physics.posts, sim::PostLayout::Row { .. }));
            match (reference, row) {
                (Some(single), Some(run))
                    if crate::views::remap::same_gait(
                        &single.setup.physics,
                        &run.setup().physics,
                    ) =>
                {
                    self.remap.ui(
                        ui,
                        (&single.setup, &single.ensemble),
                        (run.setup(), run.ensemble()),
                        exports,
                    );
                }
                (Some(_), Some(_)) => {
                    ui.label(
                        "The row's gait, ground or robot differs from the single post's: \
                             run both with the same settings but the posts.",
                    );
                }
                (None, _) => {
                    ui.label(
                        "First run an ensemble at a single post: when it finishes, the lab \
                             keeps it as the reference. Then run a row of five at the same \
                             gait, and this view shows which single-post collisions the row's \
                             neighbouring posts replace.",
                    );
                }
                (Some(_), None) => {
                    ui.label(
                        "The reference single-post ensemble is kept. Now run a row of five \
                             (set-up: Row of five) at the same gait.",
                    );
                }
            }
        });
        if !open {
            commands.push(Command::Close(View::Remap));
        }
    }

    fn results_window(
        &mut self,
        ctx: &egui::Context,
        ensemble: Option<&LiveEnsemble>,
        (commands, exports): (&mut Vec<Command>, &mut Vec<Export>),
    ) {
        let mut open = true;
        let mut save_png = false;
        let window = placed(
            "Results",
            ctx,
            (egui::Align2::CENTER_TOP, egui::vec2(60.0, 12.0)),
            egui::vec2(420.0, TALL),
            &mut open,
        );
        let shown = window.show(ctx, |ui| {
            save_png = save_png_button(ui, ensemble.is_some(), "results.png");
            match ensemble {
                Some(run) => {
                    self.results
                        .ui(ui, (run.setup(), run.ensemble()), run.finished(), exports)
                }
                None => {
                    ui.label("Run an ensemble: its distributions build up here as trials finish.");
                    None
                }
            }
        });
        if save_png && let Some(window) = &shown {
            exports.push(Export::Png {
                name: "results.png".into(),
                rect: window.response.rect,
            });
        }
        let picked = shown.and_then(|r| r.inner).flatten();
        if !open {
            commands.push(Command::Close(View::Results));
        }
        if let Some(index) = picked {
            commands.push(Command::Replay(index));
        }
    }

    fn sweep_window(
        &mut self,
        ctx: &egui::Context,
        running: Option<(f64, f64, u64, u64)>,
        (commands, exports): (&mut Vec<Command>, &mut Vec<Export>),
    ) {
        let mut open = true;
        let mut save_png = false;
        let shown = placed(
            "Sweep",
            ctx,
            (egui::Align2::CENTER_BOTTOM, egui::vec2(60.0, -12.0)),
            egui::vec2(420.0, 560.0),
            &mut open,
        )
        .show(ctx, |ui| {
            save_png = save_png_button(ui, !self.sweep.points().is_empty(), "sweep.png");
            self.sweep.ui(ui, running, exports)
        });
        if save_png && let Some(window) = &shown {
            exports.push(Export::Png {
                name: "sweep.png".into(),
                rect: window.response.rect,
            });
        }
        let action = shown.and_then(|r| r.inner).flatten();
        if !open {
            commands.push(Command::Close(View::Sweep));
        }
        match action {
            Some(SweepAction::Start { gaps, trials }) => {
                commands.push(Command::StartSweep { gaps, trials });
            }
            Some(SweepAction::Stop) => commands.push(Command::StopEnsemble),
            None => {}
        }
    }
}

/// The replayed trial's inspector; closing it stops the replay.
fn inspector_window(
    ctx: &egui::Context,
    replay: &Inspector,
    (commands, exports): (&mut Vec<Command>, &mut Vec<Export>),
) {
    let mut open = true;
    placed(
        "Trial inspector",
        ctx,
        (egui::Align2::RIGHT_BOTTOM, egui::vec2(-12.0, -12.0)),
        egui::vec2(460.0, 640.0),
        &mut open,
    )
    .show(ctx, |ui| replay.ui(ui, exports));
    if !open {
        commands.push(Command::StopReplay);
    }
}
