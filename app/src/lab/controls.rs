//! The controls down the left: the title and Learn toggle, playback, the set-up panel, the
//! ensemble's size, seed and buttons with its progress, the window toggles, share and export,
//! and the theme. They show the lab as it is and push [`Command`]s for what the user asked.

use super::command::Command;
use super::messages::Messages;
use super::remembered::State;
use super::runs::Runs;
use crate::host::share::Share;
use crate::host::startup::SaveFile;
use crate::live::ensemble::{LiveEnsemble, LiveFigures};
use crate::setup::post_editor::PostEditor;
use crate::views::{View, Views};
use sim::Placement;

/// The window toggles under the ensemble's buttons: the view, its label and its tooltip.
const TOGGLES: [(View, &str, &str); 7] = [
    (
        View::States,
        "Collision states and the particle model",
        "Where and when heads meet the post, and how long a simple particle model \
                 says they stay pinned, beside the simulated trials.",
    ),
    (
        View::Results,
        "Results: distributions and fits",
        "The theta distribution by side hit, theta_70 with its interval, the classes, \
                 the turn against the contact time, and the contact times, as trials arrive.",
    ),
    (
        View::Sweep,
        "Sweep: theta_70 against the gap",
        "Run a row of five at several gaps in turn and watch theta_70 follow D/d.",
    ),
    (
        View::Remap,
        "Remapping: a row against one post",
        "Which single-post collisions a row's neighbouring posts replace, and by what. \
                 Run a single post first, then a row at the same gait.",
    ),
    (
        View::Track,
        "Tracked run: the robot beside the simulation",
        "Bring a real robot's tracked collision (markers, force record) and compare it \
                 with a simulation started the same way.",
    ),
    (
        View::Robots,
        "Robots meeting robots",
        "Two robots meeting at a crossing angle, or a crowd of them, live: an active \
                 collision between like individuals.",
    ),
    (
        View::Design,
        "Design: posts that steer robots",
        "Search for the layout of a few posts that steers, sorts, collimates or gates the \
                 robots crossing it, then prove it on fresh trials against plain layouts.",
    ),
];

/// The controls, over the lab as it is this frame.
pub(super) struct Controls<'a> {
    /// The guess beside what the finished ensemble's trials say, if one was asked for.
    pub prediction: Option<&'a str>,
    /// The remembered state: the set-up, the speed, whether Learn is open.
    pub state: &'a State,
    /// What runs.
    pub runs: &'a Runs,
    /// The message and the notice.
    pub messages: &'a Messages,
    /// The open views.
    pub views: Views,
    /// The lab's address without its query, for the share panel's link.
    pub page: Option<&'a str>,
    /// The post editor's own state (custom posts).
    pub editor: &'a mut PostEditor,
    /// The share panel's own state.
    pub share: &'a mut Share,
    /// Saves exported files, if the host can.
    pub save: Option<&'a mut SaveFile>,
}

impl Controls<'_> {
    /// Shows the controls in `ui`.
    pub fn show(self, ui: &mut egui::Ui, commands: &mut Vec<Command>) {
        let Self {
            prediction,
            state,
            runs,
            messages,
            views,
            page,
            editor,
            share,
            save,
        } = self;
        ui.horizontal(|ui| {
            ui.heading("Active collisions");
            let mut learn_open = state.learn_open;
            if ui
                .toggle_value(&mut learn_open, "Learn")
                .on_hover_text(
                    "Short guided steps: each sets up the scene and says what to look for.",
                )
                .changed()
            {
                commands.push(Command::ShowLearn(learn_open));
            }
        });
        ui.label(
            "A 13-segment snake robot undulates into a rigid post. Its drive keeps pushing \
             into the post, so the contact lasts until the wave itself turns the head away.",
        );
        ui.separator();
        playback(ui, state, runs, commands);
        // Messages come and go in scopes of their own, which keeps the ids after them.
        ui.scope(|ui| {
            if let Some(message) = &messages.message {
                ui.colored_label(ui.visuals().error_fg_color, message);
            }
        });
        ui.separator();
        let mut physics = state.config.physics.clone();
        let changed = ui
            .add_enabled_ui(!runs.running(), |ui| {
                crate::setup::panel::ui(ui, &mut physics, editor)
            })
            .inner;
        if changed {
            commands.push(Command::SetPhysics(physics));
        }
        ui.scope(|ui| {
            if let Some(notice) = &messages.notice {
                ui.colored_label(ui.visuals().warn_fg_color, notice);
            }
        });
        ui.separator();
        ensemble_controls(ui, (state, runs, prediction), views, commands);
        let mut ask = state.ask_first;
        if ui
            .checkbox(&mut ask, "Ask me to predict first")
            .on_hover_text(
                "Before each ensemble, say where you think the heads will go; the result is \
                 shown beside your guess.",
            )
            .changed()
        {
            commands.push(Command::AskFirst(ask));
        }
        ui.separator();
        egui::CollapsingHeader::new("Share and export").show(ui, |ui| {
            let results = runs.ensemble.as_ref().map(|r| (r.setup(), r.ensemble()));
            if let Some(config) = share.ui(ui, &state.config, page, results, save) {
                commands.push(Command::Import(config));
            }
        });
        theme(ui);
        let mut projector = state.projector;
        if ui
            .checkbox(&mut projector, "Projector: large text, thick lines")
            .on_hover_text("Everything half as large again, to read from the back of a room.")
            .changed()
        {
            commands.push(Command::Projector(projector));
        }
        let mut read_aloud = state.read_aloud;
        if ui
            .checkbox(&mut read_aloud, "Read aloud what has the focus")
            .on_hover_text(
                "Speaks each control as Tab reaches it or its value changes: its name, its \
                 value and its unit (the browser's speech; a screen reader cannot read the \
                 canvas itself).",
            )
            .changed()
        {
            commands.push(Command::ReadAloud(read_aloud));
        }
    }
}

/// Where *Pause* (or *Play*), *Restart*, *Step* and *Clear* were drawn, noted for the status hook.
pub(super) const PLAYBACK_BUTTONS: [(&str, &str); 4] = [
    ("pause-at", "pause button"),
    ("restart-at", "restart button"),
    ("step-at", "step button"),
    ("clear-at", "clear button"),
];

/// Play or pause, step, restart, the speed, and the live run's time and joint tracking.
fn playback(ui: &mut egui::Ui, state: &State, runs: &Runs, commands: &mut Vec<Command>) {
    ui.horizontal(|ui| {
        let label = if runs.paused { "Play" } else { "Pause" };
        let pause = ui.button(label);
        crate::widgets::noted::note(ui.ctx(), PLAYBACK_BUTTONS[0].1, pause.rect);
        if pause.clicked() {
            commands.push(Command::Pause(!runs.paused));
        }
        let dt = state.config.physics.integrator.dt;
        let step = ui.add_enabled(runs.paused, egui::Button::new("Step"));
        crate::widgets::noted::note(ui.ctx(), PLAYBACK_BUTTONS[2].1, step.rect);
        if step
            .on_hover_text(format!(
                "One physics step ({:.1} ms of simulated time): the replayed trial, or \
                 else the live run.",
                dt * 1e3
            ))
            .on_disabled_hover_text("Pause first, then step one physics step at a time.")
            .clicked()
        {
            commands.push(Command::Step);
        }
        let restart = ui.button("Restart");
        crate::widgets::noted::note(ui.ctx(), PLAYBACK_BUTTONS[1].1, restart.rect);
        if restart.clicked() {
            commands.push(Command::Restart);
        }
    });
    let mut forces = state.forces;
    if ui
        .checkbox(&mut forces, "Show forces")
        .on_hover_text(
            "Arrows on the robot: each segment's velocity and the ground's force on it, and \
             the force on the post with its size. Pause to read them.",
        )
        .changed()
    {
        commands.push(Command::ShowForces(forces));
    }
    let mut speed = state.speed;
    if ui
        .add(
            egui::Slider::new(&mut speed, 1.0..=20.0)
                .text("playback speed (× real time)")
                .logarithmic(true),
        )
        .on_hover_text("Simulated seconds per real second.")
        .changed()
    {
        commands.push(Command::SetSpeed(speed));
    }
    if let Some(run) = &runs.live {
        // Paused, single steps show in the third decimal.
        let digits = if runs.paused { 3 } else { 1 };
        ui.label(format!("t = {:.digits$} s", run.sim().time()));
        // Always one line, so that nothing below it moves while the user aims at it.
        let slowed = run.head_contact().is_some() && state.speed > super::runs::CONTACT_SPEED;
        ui.add(
            egui::Label::new(
                egui::RichText::new(if slowed {
                    "Slowed to real time: head on a post."
                } else {
                    "Plays at real time while the head is on a post."
                })
                .weak(),
            )
            .truncate(),
        );
        if let Some(tracking) = run.sim().tracking() {
            ui.label(format!(
                "joint tracking error: {:.2}° rms",
                tracking.rms.to_degrees()
            ));
        } else {
            ui.label("joints: exactly the gait (ideal servos)");
        }
    }
}

/// The ensemble's size, seed and placement, its buttons, the window toggles, its progress,
/// the guess beside the result, and its quick figures.
fn ensemble_controls(
    ui: &mut egui::Ui,
    (state, runs, prediction): (&State, &Runs, Option<&str>),
    views: Views,
    commands: &mut Vec<Command>,
) {
    ui.heading("Scattering ensemble");
    ui.label(
        "Run many trials from starts spread over the blue box, one undulation deep and one \
         swing wide, and watch where the heads go.",
    );
    let running = runs.running();
    ui.add_enabled_ui(!running, |ui| plan_controls(ui, &state.config, commands));
    run_buttons(ui, runs, running, commands);
    view_toggles(ui, views, commands);
    if let Some(field) = &runs.field {
        crate::views::field::progress(ui, field, runs.workers());
        return;
    }
    let Some(run) = &runs.ensemble else {
        return;
    };
    ensemble_progress(ui, (run, runs), prediction, commands);
}

/// The ensemble's plan: its number of trials, its seed and whether its starts are on a grid.
fn plan_controls(ui: &mut egui::Ui, config: &sim::Config, commands: &mut Vec<Command>) {
    let (mut trials, mut seed) = (config.trials, config.seed);
    let mut grid = config.placement == Placement::Grid;
    let mut placement = config.placement;
    // Up to a long run's 100,000 (or the set-up's own, if a link asked for more), on a log
    // scale so that the classroom's hundreds stay easy to pick.
    let most = config.trials.max(100_000);
    let mut changed = ui
        .add(
            egui::Slider::new(&mut trials, 10..=most)
                .logarithmic(true)
                .text("trials"),
        )
        .on_hover_text("How many collisions to run. More trials, smoother maps.")
        .changed();
    ui.horizontal(|ui| {
        let seed_box = ui
            .add(egui::DragValue::new(&mut seed).range(0..=u64::MAX))
            .on_hover_text("The same seed places the robot at the same starts.");
        changed |= seed_box.changed();
        seed_box.labelled_by(ui.label("seed").id);
        if ui
            .checkbox(&mut grid, "even grid")
            .on_hover_text("Starts on an even grid over the box instead of at random.")
            .changed()
        {
            placement = if grid {
                Placement::Grid
            } else {
                Placement::Random
            };
            changed = true;
        }
    });
    if changed {
        commands.push(Command::SetPlan {
            trials,
            seed,
            placement,
        });
    }
}

/// The run button, and *Clear* once a run has stopped.
fn run_buttons(ui: &mut egui::Ui, runs: &Runs, running: bool, commands: &mut Vec<Command>) {
    ui.horizontal(|ui| {
        super::layout::run_button(ui, running, commands);
        if !running && (runs.ensemble.is_some() || runs.field.is_some()) {
            let clear = ui.button("Clear");
            crate::widgets::noted::note(ui.ctx(), PLAYBACK_BUTTONS[3].1, clear.rect);
            if clear.clicked() {
                commands.push(Command::Clear);
            }
        }
    });
}

/// The toggles that open and close the views' windows.
fn view_toggles(ui: &mut egui::Ui, views: Views, commands: &mut Vec<Command>) {
    for (view, label, tip) in TOGGLES {
        let mut open = views.contains(view);
        if ui
            .toggle_value(&mut open, label)
            .on_hover_text(tip)
            .changed()
        {
            commands.push(if open {
                Command::Open(view)
            } else {
                Command::Close(view)
            });
        }
    }
}

/// The name the guess beside the result is noted under, where it was drawn (for the status
/// hook).
pub(super) const PREDICTION: &str = "prediction";

/// The ensemble's progress, the guess beside its result, *Stop replay*, where it runs, its
/// quick figures and what the map shows.
fn ensemble_progress(
    ui: &mut egui::Ui,
    (run, runs): (&LiveEnsemble, &Runs),
    prediction: Option<&str>,
    commands: &mut Vec<Command>,
) {
    let f = run.figures();
    crate::widgets::progress::trials_bar(ui, (f.done, run.total()), f.rate, ("trials", 1));
    // The guess beside what the trials say, once they are in, scrolled into view when it
    // first shows.
    ui.scope(|ui| {
        if let Some(text) = prediction {
            let said = ui.label(egui::RichText::new(text).strong());
            let id = egui::Id::unique("prediction scrolled to");
            let first = ui.data(|d| d.get_temp::<String>(id)).as_deref() != Some(text);
            if first {
                said.scroll_to_me(Some(egui::Align::Center));
                ui.data_mut(|d| d.insert_temp(id, text.to_owned()));
            }
            crate::widgets::noted::note(ui.ctx(), PREDICTION, said.rect);
        }
    });
    if runs.replay.is_some() && ui.button("Stop replay").clicked() {
        commands.push(Command::StopReplay);
    }
    where_it_runs(ui, runs.workers(), &f);
    if f.used > 0 {
        ui.label(format!(
            "theta_70 = {:.1}° (spread of |theta|)",
            f.theta_70_deg
        ));
        ui.label(format!(
            "no contact {:.0} %, head {:.0} %, body only {:.0} %",
            f.fractions[0] * 100.0,
            f.fractions[1] * 100.0,
            f.fractions[2] * 100.0
        ));
    }
    ui.weak(
        "Map: the fraction of trials whose head crossed each 5 mm pixel, dark purple (few) \
         to pale yellow (most). Behind the post, empty 'images' of it repeat every cycle.",
    );
}

/// Says where the trials run: in how many background workers, or on the page's own thread.
fn where_it_runs(ui: &mut egui::Ui, workers: Option<usize>, f: &LiveFigures) {
    match workers {
        Some(size) => {
            let per = f
                .worker_ms
                .map_or(String::new(), |ms| format!(", {ms:.0} ms per trial"));
            ui.weak(format!(
                "Running in {size} background worker{}{per}.",
                if size == 1 { "" } else { "s" }
            ));
        }
        None => {
            ui.weak("Running on the page's own thread, a few milliseconds each frame.");
        }
    }
}

/// The theme's three choices (egui's own setting).
fn theme(ui: &mut egui::Ui) {
    ui.horizontal(|ui| {
        ui.label("Theme:");
        let mut theme = ui.ctx().options(|o| o.theme_preference);
        for (choice, name, tip) in [
            (
                egui::ThemePreference::System,
                "System",
                "Follow the system's setting.",
            ),
            (
                egui::ThemePreference::Light,
                "Light",
                "Dark text on light: best on a projector.",
            ),
            (egui::ThemePreference::Dark, "Dark", "Light text on dark."),
        ] {
            if ui
                .selectable_value(&mut theme, choice, name)
                .on_hover_text(tip)
                .changed()
            {
                ui.ctx().set_theme(theme);
            }
        }
    });
}
