//! The application: what the lab remembers, what it runs, and the panels and windows around
//! the arena.
//!
//! Each frame [`LabApp`] steps what runs ([`runs`]), then draws the controls ([`controls`]),
//! the arena ([`scene`]) and the open windows ([`windows`]). These show the lab as it is and
//! push [`Command`]s for what the user asked; the lab applies them once, after drawing
//! ([`LabApp::apply`]), then reports its status and hands its link to the link follower.

mod command;
mod controls;
mod layout;
mod messages;
mod offer;
mod remembered;
mod runs;
mod scene;
mod status;
mod tracks;
mod windows;

use crate::chart::Export;
use crate::keep::Keeper;
use crate::link::Follower;
use crate::post_editor::PostEditor;
use crate::share::Share;
use crate::snapshot::Snapshot;
use crate::startup::{SaveFile, Startup, StatusSink};
use crate::view::View;
use command::Command;
use controls::Controls;
use messages::Messages;
use remembered::State;
use runs::Runs;
use scene::{Arena, Follow, Map};
use status::Status;
use windows::Windows;

/// The lab's font, egui's Ubuntu Light cut to the scripts the lab shows (`scripts/subset-font`
/// makes it; the Ubuntu Font Licence, `app/assets/UFL.txt`, covers it). Glyphs outside it
/// are drawn by the browser on the web, and as egui's replacement glyph on the desktop.
const FONT: &[u8] = include_bytes!("../../assets/Ubuntu-Light-derivative-Lab.ttf");

/// The lab's font and egui's icons, for every family: the lab shows no code, so it leaves out
/// egui's monospace font, and cuts its proportional one to what it uses; the page is smaller
/// by 300 kB and 145 kB gzipped for these.
pub fn fonts() -> egui::FontDefinitions {
    use std::sync::Arc;
    let mut fonts = egui::FontDefinitions::empty();
    fonts.font_data.insert(
        "Ubuntu-Light-derivative-Lab".into(),
        Arc::new(egui::FontData::from_static(FONT)),
    );
    fonts.font_data.insert(
        "egui-icons".into(),
        Arc::new(
            egui::FontData::from_static(epaint_default_fonts::EGUI_ICONS).tweak(egui::FontTweak {
                scale: 0.9,
                ..Default::default()
            }),
        ),
    );
    let family = vec![
        "Ubuntu-Light-derivative-Lab".to_owned(),
        "egui-icons".to_owned(),
    ];
    for name in [egui::FontFamily::Proportional, egui::FontFamily::Monospace] {
        fonts.families.insert(name, family.clone());
    }
    fonts
}

/// A guess made before an ensemble, and once it has finished, what its trials say beside it.
struct Guessed {
    /// The ensemble's serial number.
    serial: u64,
    /// The guess, if one was made.
    guess: Option<crate::predict::Guess>,
    /// The guess beside the verdict, once the ensemble has finished.
    said: Option<String>,
}

/// The active-collision lab.
pub struct LabApp {
    /// What is remembered between sessions: the camera, the speed, the set-up, Learn.
    state: State,
    /// The live run, the ensemble, the sweep and the replay.
    runs: Runs,
    /// The windows: which are open, and their own state.
    windows: Windows,
    /// The message and the notice beside the controls.
    messages: Messages,
    /// The probability map's texture.
    map: Map,
    /// The post editor (the set-up panel's and the arena's).
    editor: PostEditor,
    /// The share panel's state.
    share: Share,
    /// Saves exported files, if the host can.
    save: Option<SaveFile>,
    /// The lab's address without its query, for links.
    page: Option<String>,
    /// A window being saved as PNG.
    snapshot: Snapshot,
    /// The host's status hook.
    status: Status,
    /// Keeps the host's copy of the link up to date.
    link: Follower,
    /// Whether the controls' sheet is open (narrow screens).
    sheet_open: bool,
    /// Whether the camera follows the ensemble's map.
    follow: Follow,
    /// The prediction prompt, if it is open: `Some(true)` on the frame it opens.
    asking: Option<bool>,
    /// The guess made for an ensemble, if one was asked for.
    guess: Option<Guessed>,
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

    fn start(
        ctx: &egui::Context,
        saved: Option<State>,
        status: Option<StatusSink>,
        startup: Startup,
    ) -> Self {
        ctx.set_fonts(fonts());
        let mut state: State = saved.unwrap_or_default();
        state.forces |= startup.forces;
        state.projector |= startup.projector;
        state.read_aloud |= startup.read_aloud;
        // A link to a view or a replay shows that, not the first visit's Learn panel over it.
        if !startup.views.is_empty() || startup.replay.is_some() {
            state.learn_open = false;
        }
        let mut message = startup
            .warning
            .map(|w| format!("Part of the link was ignored: {w}"));
        // A refused or reset set-up is never run unasked.
        let mut refused = false;
        match startup
            .config
            .map(|c| c.and_then(|c| crate::limits::affordable(&c).map(|()| c)))
        {
            Some(Ok(config)) => state.config = config,
            Some(Err(why)) => {
                message = Some(format!("The link's set-up was not used: {why}"));
                refused = true;
            }
            None => {}
        }
        // A remembered set-up from an older version may no longer validate.
        if let Err(why) = state
            .config
            .validate()
            .map_err(|e| e.to_string())
            .and_then(|()| crate::limits::affordable(&state.config))
        {
            message = Some(format!("The saved set-up was reset: {why}"));
            state.config = State::default().config;
            refused = true;
        }
        let mut app = Self {
            state,
            runs: Runs::new(startup.pool, startup.shelf.map(Keeper::new), startup.replay),
            windows: Windows::new(
                startup.views,
                tracks::Tracks::new(
                    startup.files,
                    startup.pick_files,
                    startup.bundled_track,
                    (startup.read_dropped, startup.track),
                ),
            ),
            messages: Messages::default(),
            map: Map::default(),
            editor: PostEditor::default(),
            share: Share::default(),
            save: startup.save,
            page: startup.page,
            snapshot: Snapshot::default(),
            status: Status::new(status),
            link: Follower::new(startup.on_link, startup.workers),
            sheet_open: false,
            follow: Follow::default(),
            asking: None,
            guess: None,
        };
        app.runs
            .restart(&app.state.config.physics, &mut app.messages);
        if message.is_some() {
            app.messages.message.clone_from(&message);
        }
        app.messages.notice = app.runs.kept_notice();
        if let Some(step) = startup.learn {
            match app.windows.learn.go_to(step) {
                Ok(action) => {
                    app.apply(
                        ctx,
                        vec![Command::ShowLearn(true), Command::SetUpStep(action)],
                    );
                }
                Err(why) => {
                    app.messages.message = Some(format!("Part of the link was ignored: {why}"));
                }
            }
        }
        if startup.run && !refused {
            let run = if startup.views.contains(View::Sweep) {
                Command::StartSweep {
                    gaps: startup
                        .sweep_gaps
                        .unwrap_or_else(|| app.windows.sweep.gaps()),
                    trials: app.state.config.trials,
                }
            } else {
                Command::RunEnsemble
            };
            app.apply(ctx, vec![run]);
            // Starting clears messages; a warning about the link must stay visible.
            if app.messages.message.is_none() {
                app.messages.message = message;
            }
        }
        app
    }

    /// Applies what the panels and windows asked this frame, in the order they asked it.
    fn apply(&mut self, ctx: &egui::Context, commands: Vec<Command>) {
        if commands.is_empty() {
            return;
        }
        let (state, runs, said) = (&mut self.state, &mut self.runs, &mut self.messages);
        for command in commands {
            match command {
                Command::Open(view) => self.windows.views.insert(view),
                Command::Close(view) => self.windows.views.remove(view),
                Command::ShowLearn(open) => state.learn_open = open,
                Command::SetUpStep(action) => {
                    state.config.physics = action.physics;
                    runs.drop_ensemble();
                    said.notice = None;
                    runs.restart(&state.config.physics, said);
                    if let Some(trials) = action.trials {
                        state.config.trials = trials;
                        runs.start_ensemble(ctx, state, said);
                    }
                    if action.states {
                        self.windows.views.insert(View::States);
                    }
                }
                Command::SetPhysics(physics) => {
                    state.config.physics = physics;
                    if runs.drop_ensemble() {
                        said.notice = Some(
                            "The set-up changed, so the ensemble's results were cleared.".into(),
                        );
                    }
                    runs.restart(&state.config.physics, said);
                }
                Command::Import(config) => {
                    state.config = config;
                    said.notice = runs.drop_ensemble().then(|| {
                        "A set-up was imported, so the ensemble's results were cleared.".into()
                    });
                    runs.restart(&state.config.physics, said);
                }
                Command::SetPlan {
                    trials,
                    seed,
                    placement,
                } => {
                    state.config.trials = trials;
                    state.config.seed = seed;
                    state.config.placement = placement;
                }
                Command::SetSpeed(speed) => state.speed = speed,
                Command::Projector(on) => state.projector = on,
                Command::ReadAloud(on) => state.read_aloud = on,
                Command::ShowForces(on) => state.forces = on,
                Command::Pause(paused) => runs.paused = paused,
                Command::Step => runs.step_once = true,
                Command::Restart => runs.restart(&state.config.physics, said),
                Command::RunEnsemble => runs.start_ensemble(ctx, state, said),
                Command::AskThenRun if state.ask_first => self.asking = Some(true),
                Command::AskThenRun => {
                    self.guess = None;
                    runs.start_ensemble(ctx, state, said);
                }
                Command::Predicted(answer) => {
                    use crate::predict::Answer;
                    self.asking = None;
                    let guess = match answer {
                        Answer::Run(guess) => guess,
                        Answer::RunAndStopAsking => {
                            state.ask_first = false;
                            None
                        }
                        Answer::Cancel => continue,
                    };
                    runs.start_ensemble(ctx, state, said);
                    self.guess = runs.ensemble.as_ref().map(|_| Guessed {
                        serial: runs.serial,
                        guess,
                        said: None,
                    });
                }
                Command::AskFirst(on) => state.ask_first = on,
                Command::StopEnsemble => {
                    runs.drop_ensemble();
                }
                Command::Resume => runs.resume(ctx, state, said),
                Command::StartOver => runs.start_over(ctx, state, said),
                Command::Replay(index) => runs.start_replay(index),
                Command::StopReplay => runs.replay = None,
                Command::StartSweep { gaps, trials } => {
                    runs.start_sweep(ctx, gaps, trials, state, &mut self.windows.sweep, said);
                }
                Command::Export(Export::Png { name, rect }) => {
                    self.snapshot.request(ctx, &name, rect);
                }
                Command::Export(Export::Csv { name, text }) => {
                    save_file((&mut self.save, said), &name, text.as_bytes(), "text/csv");
                }
            }
        }
        // What they changed shows on the next frame.
        ctx.request_repaint();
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
            guessed.said = crate::predict::verdict_of(run.ensemble())
                .map(|v| crate::predict::compare(guessed.guess, v));
        }
        guessed.said.clone()
    }

    /// The set-up of the next ensemble.
    pub fn config(&self) -> &sim::Config {
        &self.state.config
    }

    /// The link that reproduces the current set-up (query only, without `run`).
    pub fn query(&self) -> String {
        crate::link::to_query(&self.state.config, false)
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
        self.link.address(&self.state.config, self.windows.views)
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
            layout::controls_panel(narrow, height).show(ui, |ui| {
                egui::ScrollArea::vertical().show(ui, |ui| {
                    Controls {
                        prediction: prediction.as_deref(),
                        state: &self.state,
                        runs: &self.runs,
                        messages: &self.messages,
                        views: self.windows.views,
                        page: self.page.as_deref(),
                        editor: &mut self.editor,
                        share: &mut self.share,
                        save: self.save.as_mut(),
                    }
                    .show(ui, &mut commands);
                });
            });
        }
        if self.state.learn_open && !(narrow && self.sheet_open) {
            layout::learn_panel(width, height).show(ui, |ui| {
                layout::learn_header(ui, &mut commands);
                egui::ScrollArea::vertical().show(ui, |ui| {
                    if let Some(action) = self.windows.learn.ui(ui) {
                        commands.push(Command::SetUpStep(action));
                    }
                });
            });
        }
        self.map.refresh(&ctx, &self.runs);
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
            .show(ui, &mut commands)
        });
        crate::noted::note(&ctx, crate::noted::ARENA, arena.response.rect);
        let seen = arena.inner;
        self.runs.keep_reference();
        let offer = self
            .runs
            .offer(&self.state.config)
            .map(|kept| offer::show(ui.ctx(), kept, self.runs.running(), &mut commands));
        let model_setup = self
            .windows
            .views
            .contains(View::States)
            .then(|| self.runs.model_setup(&self.state.config));
        self.windows
            .show(ui.ctx(), &self.runs, model_setup, &mut commands);
        let mut exports = Vec::new();
        let views = self.windows.views;
        self.windows
            .tracks
            .window(&ctx, views, (&mut commands, &mut exports));
        commands.extend(exports.into_iter().map(Command::Export));
        if let Some(opening) = self.asking {
            if let Some(answer) = crate::predict::prompt(&ctx, opening) {
                commands.push(Command::Predicted(answer));
            }
            self.asking = Some(false);
        }
        self.apply(ui.ctx(), commands);
        self.save_snapshot(ui.ctx());
        let layout = status::Layout {
            narrow,
            sheet_open: self.sheet_open,
            controls: layout::controls_button_at(&ctx),
            run: layout::run_button_at(&ctx),
            first_guess: crate::predict::first_choice_at(&ctx),
            prediction,
        };
        self.status.report(
            &ctx,
            cpu,
            &self.runs,
            &self.windows,
            &self.state.config,
            &self.messages,
            offer.as_ref(),
            (seen.as_ref(), layout, self.state.camera),
        );
        self.link
            .follow(ui.ctx(), &self.state.config, self.windows.views);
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
fn save_file(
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
