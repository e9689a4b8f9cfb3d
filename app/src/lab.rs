//! The application: saved state, the live run, and the panels around the arena.

use crate::arena_view::{self, Camera, Scene};
use crate::live::LiveRun;
use crate::live_ensemble::LiveEnsemble;
use crate::pool::TrialPool;
use crate::states_view::StatesView;
use sim::experiment::trial::Placement;
use sim::glam::DVec2;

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
    /// The set-up of the next ensemble: physics, placement, trials, seed.
    config: sim::Config,
    /// Whether the Learn panel is open (it opens on the first visit).
    learn_open: bool,
}

impl Default for State {
    fn default() -> Self {
        Self {
            camera: Camera::default(),
            speed: 2.0,
            config: sim::Config {
                trials: 100,
                ..Default::default()
            },
            learn_open: true,
        }
    }
}

/// The most physics steps a set-up's calibrating free run may take here: more would freeze
/// the page (the calibration runs seven undulation periods on the UI thread).
const MAX_SETUP_STEPS: f64 = 2.0e5;

/// Whether `config` can run in the lab without freezing it, or why not.
pub(crate) fn affordable(config: &sim::Config) -> Result<(), String> {
    let physics = &config.physics;
    let steps = 7.0 * physics.gait.period() / physics.integrator.dt;
    if steps > MAX_SETUP_STEPS {
        return Err(format!(
            "f = {} Hz with dt = {} s needs {steps:.0} steps to calibrate; the lab allows {MAX_SETUP_STEPS:.0} (use the scatter CLI for such runs)",
            physics.gait.frequency, physics.integrator.dt
        ));
    }
    Ok(())
}

/// egui's proportional font and its icons, for every family: the lab shows no code, so it
/// leaves out egui's monospace font and the page is smaller by its 300 kB.
pub fn fonts() -> egui::FontDefinitions {
    use std::sync::Arc;
    let mut fonts = egui::FontDefinitions::empty();
    fonts.font_data.insert(
        "Ubuntu-Light".into(),
        Arc::new(egui::FontData::from_static(
            epaint_default_fonts::UBUNTU_LIGHT,
        )),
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
    let family = vec!["Ubuntu-Light".to_owned(), "egui-icons".to_owned()];
    for name in [egui::FontFamily::Proportional, egui::FontFamily::Monospace] {
        fonts.families.insert(name, family.clone());
    }
    fonts
}

/// A window titled `title` that first opens with its `pivot` corner at the same corner of the
/// content area, moved by `offset`, `width` wide.
fn placed<'o>(
    title: &str,
    ctx: &egui::Context,
    pivot: egui::Align2,
    offset: egui::Vec2,
    width: f32,
    open: &'o mut bool,
) -> egui::Window<'o> {
    egui::Window::new(title)
        .open(open)
        .pivot(pivot)
        .default_pos(pivot.pos_in_rect(&ctx.content_rect()) + offset)
        .default_width(width)
}

/// The radius of a layout's posts (of its first post, if they differ), m.
fn post_radius(posts: &sim::PostLayout) -> f64 {
    match posts {
        sim::PostLayout::Single { radius } | sim::PostLayout::Row { radius, .. } => *radius,
        other => other.posts().first().map_or(sim::POST_RADIUS, |p| p.radius),
    }
}

/// How long a changed link must hold before the address bar shows it.
const LINK_SETTLE: web_time::Duration = web_time::Duration::from_millis(400);

/// A button that saves its window as the PNG `name`; returns whether it was pressed.
fn save_png_button(ui: &mut egui::Ui, enabled: bool, name: &str) -> bool {
    ui.add_enabled(enabled, egui::Button::new("Save as PNG"))
        .on_hover_text(format!("This window's plots as drawn, as {name}."))
        .on_disabled_hover_text("Nothing to save yet.")
        .clicked()
}

/// Says that trials moved back onto the page's own thread, and why.
fn fallback_notice(why: &str) -> String {
    format!(
        "Trials run on the page's own thread, more slowly: the background workers are \
         unavailable ({why})."
    )
}

/// How the host asks the lab to start.
#[derive(Default)]
pub struct Startup {
    /// A set-up from the page's URL: parsed and validated, or the reason it was refused.
    pub config: Option<Result<sim::Config, String>>,
    /// Start the set-up's ensemble at once.
    pub run: bool,
    /// Open the collision-state view.
    pub open_states: bool,
    /// Open the remapping view.
    pub open_remap: bool,
    /// Open the results view.
    pub open_results: bool,
    /// Open the sweep view.
    pub open_sweep: bool,
    /// With `run` and `open_sweep`: run the sweep at these gaps (m) instead of one ensemble.
    pub sweep_gaps: Option<Vec<f64>>,
    /// Replay this trial of the ensemble once it has finished.
    pub replay: Option<u64>,
    /// Saves exported files (the page downloads them; the desktop writes them).
    pub save: Option<crate::share::SaveFile>,
    /// The lab's address without its query, for links.
    pub page: Option<String>,
    /// Open the Learn panel at this step (1-based) and set it up.
    pub learn: Option<usize>,
    /// A part of the link that was not understood, to show (the rest still counts).
    pub warning: Option<String>,
    /// Workers to run ensembles on; without them, trials are stepped on the UI thread.
    pub pool: Option<Box<dyn TrialPool>>,
    /// How many workers the link asked for (the host builds the pool).
    pub workers: Option<usize>,
    /// Told the link of the current set-up and open views whenever it changes, so that the
    /// host can show it (the page puts it in the address bar).
    pub on_link: Option<LinkSink>,
}

/// Receives the query (without `?`) that reproduces the lab as it is.
pub type LinkSink = Box<dyn FnMut(&str)>;

/// A sweep in progress: the gaps to run and how far it has got.
struct SweepRun {
    /// Gaps between post surfaces, m, in the order run.
    gaps: Vec<f64>,
    /// The index of the gap being run.
    at: usize,
    /// Trials per gap.
    trials: u64,
}

/// The active-collision lab.
pub struct LabApp {
    state: State,
    live: Option<LiveRun>,
    ensemble: Option<LiveEnsemble>,
    map: Option<egui::TextureHandle>,
    /// The fraction of trials at the top of the map's colour scale.
    map_top: f64,
    map_revision: u64,
    message: Option<String>,
    /// Says what the last set-up change did to the results.
    notice: Option<String>,
    paused: bool,
    /// Take one physics step on the next frame (while paused).
    step_once: bool,
    frames: u64,
    status: Option<StatusSink>,
    states: StatesView,
    show_states: bool,
    learn: crate::learn::Learn,
    /// Workers for ensembles, if the host has them.
    pool: Option<Box<dyn TrialPool>>,
    /// The number of the next pool job.
    next_job: u64,
    /// Counts ensembles started, so that a finished one is taken as the reference once.
    ensemble_serial: u64,
    /// The last finished single-post ensemble, and which ensemble it was: the reference the
    /// remapping view compares a row with.
    reference: Option<(
        sim::experiment::trial::Setup,
        sim::experiment::ensemble::Ensemble,
        u64,
    )>,
    remap: crate::remap_view::RemapView,
    show_remap: bool,
    results: crate::results_view::ResultsView,
    show_results: bool,
    sweep: crate::sweep_view::SweepView,
    show_sweep: bool,
    /// The sweep being run, if one is.
    sweep_run: Option<SweepRun>,
    editor: crate::post_editor::PostEditor,
    /// A trial picked in the collision-state view, replayed over the arena and inspected.
    replay: Option<crate::inspector::Inspector>,
    /// A trial a link asked to replay, once the ensemble has it.
    pending_replay: Option<u64>,
    share: crate::share::Share,
    save: Option<crate::share::SaveFile>,
    page: Option<String>,
    /// The set-up of the current physics when no ensemble holds one (for the particle model).
    free_setup: Option<Result<sim::experiment::trial::Setup, String>>,
    on_link: Option<LinkSink>,
    snapshot: crate::snapshot::Snapshot,
    /// The query last given to `on_link`.
    linked: Option<String>,
    /// The set-up and open views the link was last made for, and that link.
    link_source: Option<(sim::Config, [bool; 4], String)>,
    /// A changed query waiting to settle, and since when.
    link_pending: Option<(String, web_time::Instant)>,
    /// Link keys the lab keeps as they came (the number of workers).
    kept_keys: String,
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
        // A link to a view or a replay shows that, not the first visit's Learn panel over it.
        if startup.open_states
            || startup.open_remap
            || startup.open_results
            || startup.open_sweep
            || startup.replay.is_some()
        {
            state.learn_open = false;
        }
        let mut message = startup
            .warning
            .map(|w| format!("Part of the link was ignored: {w}"));
        // A refused or reset set-up is never run unasked.
        let mut refused = false;
        match startup
            .config
            .map(|c| c.and_then(|c| affordable(&c).map(|()| c)))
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
            .and_then(|()| affordable(&state.config))
        {
            message = Some(format!("The saved set-up was reset: {why}"));
            state.config = State::default().config;
            refused = true;
        }
        let mut app = Self {
            state,
            live: None,
            ensemble: None,
            map: None,
            map_top: 1.0,
            map_revision: 0,
            message: None,
            notice: None,
            paused: false,
            step_once: false,
            frames: 0,
            status,
            states: StatesView::default(),
            show_states: startup.open_states,
            learn: crate::learn::Learn::default(),
            pool: startup.pool,
            next_job: 1,
            ensemble_serial: 0,
            reference: None,
            remap: crate::remap_view::RemapView::default(),
            show_remap: startup.open_remap,
            results: crate::results_view::ResultsView::default(),
            show_results: startup.open_results,
            sweep: crate::sweep_view::SweepView::default(),
            show_sweep: startup.open_sweep,
            sweep_run: None,
            editor: crate::post_editor::PostEditor::default(),
            replay: None,
            pending_replay: startup.replay,
            share: crate::share::Share::default(),
            save: startup.save,
            page: startup.page,
            free_setup: None,
            on_link: startup.on_link,
            snapshot: crate::snapshot::Snapshot::default(),
            linked: None,
            link_pending: None,
            link_source: None,
            kept_keys: startup
                .workers
                .map_or(String::new(), |n| format!("&workers={n}")),
        };
        app.restart();
        if message.is_some() {
            app.message.clone_from(&message);
        }
        if let Some(step) = startup.learn {
            match app.learn.go_to(step) {
                Ok(action) => {
                    app.state.learn_open = true;
                    app.apply(ctx, action);
                }
                Err(why) => app.message = Some(format!("Part of the link was ignored: {why}")),
            }
        }
        if startup.run && !refused && startup.open_sweep {
            let gaps = startup.sweep_gaps.unwrap_or_else(|| app.sweep.gaps());
            let trials = app.state.config.trials;
            app.start_sweep(ctx, gaps, trials);
            if app.message.is_none() {
                app.message = message;
            }
        } else if startup.run && !refused {
            app.start_ensemble(ctx);
            // Starting clears messages; a warning about the link must stay visible.
            if app.message.is_none() {
                app.message = message;
            }
        }
        app
    }

    fn restart(&mut self) {
        self.free_setup = None;
        match LiveRun::new(self.state.config.physics.clone()) {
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
        ui.horizontal(|ui| {
            ui.heading("Active collisions");
            ui.toggle_value(&mut self.state.learn_open, "Learn")
                .on_hover_text(
                    "Short guided steps: each sets up the scene and says what to look for.",
                );
        });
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
            let dt = self.state.config.physics.integrator.dt;
            if ui
                .add_enabled(self.paused, egui::Button::new("Step"))
                .on_hover_text(format!(
                    "One physics step ({:.1} ms of simulated time): the replayed trial, or \
                     else the live run.",
                    dt * 1e3
                ))
                .on_disabled_hover_text("Pause first, then step one physics step at a time.")
                .clicked()
            {
                self.step_once = true;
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
            // Paused, single steps show in the third decimal.
            let digits = if self.paused { 3 } else { 1 };
            ui.label(format!("t = {:.digits$} s", run.sim().time()));
            if let Some(tracking) = run.sim().tracking() {
                ui.label(format!(
                    "joint tracking error: {:.2}° rms",
                    tracking.rms.to_degrees()
                ));
            } else {
                ui.label("joints: exactly the gait (ideal servos)");
            }
        }
        if let Some(message) = &self.message {
            ui.colored_label(ui.visuals().error_fg_color, message);
        }
        ui.separator();
        let running = self.ensemble.as_ref().is_some_and(|e| !e.finished());
        let changed = ui
            .add_enabled_ui(!running, |ui| {
                crate::setup_panel::ui(ui, &mut self.state.config.physics, &mut self.editor)
            })
            .inner;
        if changed {
            if self.drop_ensemble() {
                self.notice =
                    Some("The set-up changed, so the ensemble's results were cleared.".into());
            }
            self.restart();
        }
        if let Some(notice) = &self.notice {
            ui.colored_label(ui.visuals().warn_fg_color, notice);
        }
        ui.separator();
        self.ensemble_controls(ui);
        ui.separator();
        egui::CollapsingHeader::new("Share and export").show(ui, |ui| {
            let results = self.ensemble.as_ref().map(|r| (r.setup(), r.ensemble()));
            let loaded = self.share.ui(
                ui,
                &self.state.config,
                self.page.as_deref(),
                results,
                self.save.as_mut(),
            );
            if let Some(config) = loaded {
                self.state.config = config;
                self.notice = self.drop_ensemble().then(|| {
                    "A set-up was imported, so the ensemble's results were cleared.".into()
                });
                self.restart();
            }
        });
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

    fn ensemble_controls(&mut self, ui: &mut egui::Ui) {
        ui.heading("Scattering ensemble");
        ui.label(
            "Run many trials from starts spread over the blue box, one undulation deep and one \
             swing wide, and watch where the heads go.",
        );
        let running = self.ensemble.as_ref().is_some_and(|e| !e.finished());
        ui.add_enabled_ui(!running, |ui| {
            ui.add(egui::Slider::new(&mut self.state.config.trials, 10..=1000).text("trials"))
                .on_hover_text("How many collisions to run. More trials, smoother maps.");
            ui.horizontal(|ui| {
                ui.add(egui::DragValue::new(&mut self.state.config.seed).range(0..=u64::MAX))
                    .on_hover_text("The same seed places the robot at the same starts.");
                ui.label("seed");
                let mut grid = self.state.config.placement == Placement::Grid;
                if ui
                    .checkbox(&mut grid, "even grid")
                    .on_hover_text("Starts on an even grid over the box instead of at random.")
                    .changed()
                {
                    self.state.config.placement = if grid {
                        Placement::Grid
                    } else {
                        Placement::Random
                    };
                }
            });
        });
        ui.horizontal(|ui| {
            if running {
                if ui.button("Stop").clicked() {
                    self.drop_ensemble();
                }
            } else if ui.button("Run ensemble").clicked() {
                self.start_ensemble(ui.ctx());
            }
            if !running && self.ensemble.is_some() && ui.button("Clear").clicked() {
                self.drop_ensemble();
            }
        });
        ui.toggle_value(
            &mut self.show_states,
            "Collision states and the particle model",
        )
        .on_hover_text(
            "Where and when heads meet the post, and how long a simple particle model \
                 says they stay pinned, beside the simulated trials.",
        );
        ui.toggle_value(&mut self.show_results, "Results: distributions and fits")
            .on_hover_text(
                "The theta distribution by side hit, theta_70 with its interval, the classes, \
                 the turn against the contact time, and the contact times, as trials arrive.",
            );
        ui.toggle_value(&mut self.show_sweep, "Sweep: theta_70 against the gap")
            .on_hover_text(
                "Run a row of five at several gaps in turn and watch theta_70 follow D/d.",
            );
        ui.toggle_value(&mut self.show_remap, "Remapping: a row against one post")
            .on_hover_text(
                "Which single-post collisions a row's neighbouring posts replace, and by what. \
                 Run a single post first, then a row at the same gait.",
            );
        let Some(run) = &self.ensemble else {
            return;
        };
        let f = run.figures();
        let total = run.total();
        let eta = if f.rate > 0.0 {
            (total - f.done) as f64 / f.rate
        } else {
            f64::NAN
        };
        ui.add(
            egui::ProgressBar::new(f.done as f32 / total.max(1) as f32).text(format!(
                "{}/{total} trials, {:.1}/s, ETA {eta:.0} s",
                f.done, f.rate
            )),
        );
        let mut stop_replay = false;
        if self.replay.is_some() {
            stop_replay = ui.button("Stop replay").clicked();
        }
        match (&self.pool, run.job()) {
            (Some(pool), Some(_)) => {
                let per = f
                    .worker_ms
                    .map_or(String::new(), |ms| format!(", {ms:.0} ms per trial"));
                ui.weak(format!(
                    "Running in {} background worker{}{per}.",
                    pool.size(),
                    if pool.size() == 1 { "" } else { "s" }
                ));
            }
            _ => {
                ui.weak("Running on the page's own thread, a few milliseconds each frame.");
            }
        }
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
        if stop_replay {
            self.replay = None;
        }
    }

    /// Drops the ensemble and its results, and stops its workers; returns whether there was
    /// one.
    fn drop_ensemble(&mut self) -> bool {
        if let Some(pool) = &mut self.pool {
            pool.cancel();
        }
        self.map = None;
        self.replay = None;
        self.sweep_run = None;
        self.ensemble.take().is_some()
    }

    fn start_ensemble(&mut self, ctx: &egui::Context) {
        let config = &self.state.config;
        if let Err(why) = config
            .validate()
            .map_err(|e| e.to_string())
            .and_then(|()| affordable(config))
        {
            self.message = Some(format!("This set-up cannot run: {why}"));
            return;
        }
        match LiveEnsemble::new(config) {
            Ok(mut run) => {
                self.ensemble_serial += 1;
                self.notice = None;
                if let Some(pool) = &mut self.pool {
                    match pool.failure() {
                        None => {
                            if let Some(old) = self.ensemble.as_ref().and_then(LiveEnsemble::job) {
                                log::debug!("job {old} replaced");
                            }
                            pool.cancel();
                            run.run_on(pool.as_mut(), self.next_job);
                            self.next_job += 1;
                        }
                        Some(why) => self.notice = Some(fallback_notice(&why)),
                    }
                }
                self.ensemble = Some(run);
                self.map = None;
                self.map_revision = 0;
                self.message = None;
                // Show the box and what follows it.
                self.state.camera.centre = [0.0, 0.2];
                self.state.camera.scale = self.state.camera.scale.min(450.0);
            }
            Err(err) => self.message = Some(format!("Could not start the ensemble: {err}")),
        }
        ctx.request_repaint();
    }

    fn refresh_map(&mut self, ctx: &egui::Context) {
        let Some(run) = &self.ensemble else {
            return;
        };
        if run.revision == self.map_revision && self.map.is_some() {
            return;
        }
        self.map_revision = run.revision;
        let (image, top) = arena_view::map_image(run.ensemble());
        self.map_top = top;
        match &mut self.map {
            Some(texture) => texture.set(image, egui::TextureOptions::NEAREST),
            None => {
                self.map =
                    Some(ctx.load_texture("probability map", image, egui::TextureOptions::NEAREST));
            }
        }
    }

    /// The set-up the particle model uses: the ensemble's, or one built for the live run.
    fn model_setup(&mut self) -> Result<sim::experiment::trial::Setup, String> {
        if let Some(run) = &self.ensemble {
            return Ok(run.setup().clone());
        }
        let physics = &self.state.config.physics;
        let time_cap = self.state.config.time_cap;
        self.free_setup
            .get_or_insert_with(|| {
                sim::experiment::trial::Setup::new(physics.clone(), time_cap)
                    .map_err(|e| e.to_string())
            })
            .clone()
    }

    fn learn_window(&mut self, ctx: &egui::Context) {
        if !self.state.learn_open {
            return;
        }
        let mut open = true;
        // Over the arena's lower left, clear of the controls and the state view.
        let action = placed(
            "Learn",
            ctx,
            egui::Align2::LEFT_BOTTOM,
            egui::vec2(356.0, -12.0),
            340.0,
            &mut open,
        )
        .show(ctx, |ui| self.learn.ui(ui))
        .and_then(|r| r.inner)
        .flatten();
        self.state.learn_open = open;
        if let Some(action) = action {
            self.apply(ctx, action);
        }
    }

    /// Sets up a Learn step: its physics, its ensemble, its view.
    fn apply(&mut self, ctx: &egui::Context, action: crate::learn::Action) {
        self.state.config.physics = action.physics;
        self.drop_ensemble();
        self.notice = None;
        self.restart();
        if let Some(trials) = action.trials {
            self.state.config.trials = trials;
            self.start_ensemble(ctx);
        }
        if action.states {
            self.show_states = true;
        }
    }

    /// Replays trial `index` of the ensemble over the arena, with the model's path.
    fn start_replay(&mut self, index: u64) {
        let Some(run) = &self.ensemble else {
            return;
        };
        let Some(trial) = run.ensemble().trials.iter().find(|t| t.index == index) else {
            return;
        };
        self.replay = Some(crate::inspector::Inspector::new(
            index,
            run.setup().start(index, trial.start),
        ));
        self.paused = false;
    }

    /// Starts a sweep over `gaps` (m) with `trials` per gap, from the current gait, ground and
    /// post radius; it replaces the ensemble.
    fn start_sweep(&mut self, ctx: &egui::Context, gaps: Vec<f64>, trials: u64) {
        self.drop_ensemble();
        let physics = &self.state.config.physics;
        self.sweep.begin(
            &gaps,
            trials,
            format!(
                "zeta_max = {:.3} rad, f = {} Hz, r = {:.2} cm, {trials} trials per gap, seed {}.",
                physics.gait.amplitude,
                physics.gait.frequency,
                post_radius(&physics.posts) * 100.0,
                self.state.config.seed
            ),
        );
        self.sweep_run = Some(SweepRun {
            gaps,
            at: 0,
            trials,
        });
        self.run_sweep_gap(ctx);
    }

    /// Starts the ensemble of the sweep's current gap, or ends the sweep past the last one.
    fn run_sweep_gap(&mut self, ctx: &egui::Context) {
        let Some(run) = &self.sweep_run else {
            return;
        };
        let Some(&gap) = run.gaps.get(run.at) else {
            self.sweep_run = None;
            return;
        };
        let config = &mut self.state.config;
        config.trials = run.trials;
        config.physics.posts = sim::PostLayout::Row {
            count: 5,
            gap,
            radius: post_radius(&config.physics.posts),
        };
        self.restart();
        self.start_ensemble(ctx);
        if self.ensemble.is_none() {
            // start_ensemble said why.
            self.sweep_run = None;
        }
    }

    /// Once the sweep's current ensemble has finished: adds its point and goes on.
    fn follow_sweep(&mut self, ctx: &egui::Context) {
        let (Some(sweep), Some(run)) = (&mut self.sweep_run, &self.ensemble) else {
            return;
        };
        if !run.finished() {
            return;
        }
        let Some(&gap) = sweep.gaps.get(sweep.at) else {
            self.sweep_run = None;
            return;
        };
        sweep.at += 1;
        let stats = run
            .ensemble()
            .statistics(run.setup().physics.gait.omega(), self.state.config.seed);
        match stats.theta_70 {
            Some(theta_70) => self.sweep.add(crate::sweep_view::GapPoint {
                gap,
                theta_70,
                used: stats.used,
            }),
            None => {
                self.notice = Some(format!(
                    "The sweep skipped d = {:.1} cm: too few trials counted for theta_70.",
                    gap * 100.0
                ));
            }
        }
        self.run_sweep_gap(ctx);
    }

    fn sweep_window(&mut self, ctx: &egui::Context) {
        if !self.show_sweep {
            return;
        }
        let running = self.sweep_run.as_ref().and_then(|s| {
            let run = self.ensemble.as_ref()?;
            let f = run.figures();
            Some((*s.gaps.get(s.at)?, f.theta_70_deg, f.done, run.total()))
        });
        let mut open = true;
        let mut save_png = false;
        let shown = placed(
            "Sweep",
            ctx,
            egui::Align2::CENTER_BOTTOM,
            egui::vec2(60.0, -12.0),
            420.0,
            &mut open,
        )
        .show(ctx, |ui| {
            save_png = save_png_button(ui, !self.sweep.points().is_empty(), "sweep.png");
            self.sweep.ui(ui, running)
        });
        if save_png && let Some(window) = &shown {
            self.snapshot
                .request(ctx, "sweep.png", window.response.rect);
        }
        let action = shown.and_then(|r| r.inner).flatten();
        self.show_sweep = open;
        match action {
            Some(crate::sweep_view::SweepAction::Start { gaps, trials }) => {
                self.start_sweep(ctx, gaps, trials);
            }
            Some(crate::sweep_view::SweepAction::Stop) => {
                self.drop_ensemble();
            }
            None => {}
        }
    }

    /// Keeps a finished single-post ensemble as the reference for remapping.
    fn keep_reference(&mut self) {
        let Some(run) = &self.ensemble else {
            return;
        };
        let taken = self
            .reference
            .as_ref()
            .is_some_and(|r| r.2 == self.ensemble_serial);
        if run.finished()
            && !taken
            && matches!(run.setup().physics.posts, sim::PostLayout::Single { .. })
        {
            self.reference = Some((
                run.setup().clone(),
                run.ensemble().clone(),
                self.ensemble_serial,
            ));
        }
    }

    fn inspector_window(&mut self, ctx: &egui::Context) {
        let Some(replay) = &self.replay else {
            return;
        };
        let mut open = true;
        placed(
            "Trial inspector",
            ctx,
            egui::Align2::RIGHT_BOTTOM,
            egui::vec2(-12.0, -12.0),
            460.0,
            &mut open,
        )
        .show(ctx, |ui| replay.ui(ui));
        if !open {
            self.replay = None;
        }
    }

    fn results_window(&mut self, ctx: &egui::Context) {
        if !self.show_results {
            return;
        }
        let mut open = true;
        let mut save_png = false;
        let shown = placed(
            "Results",
            ctx,
            egui::Align2::CENTER_TOP,
            egui::vec2(60.0, 12.0),
            420.0,
            &mut open,
        )
        .show(ctx, |ui| {
            save_png = save_png_button(ui, self.ensemble.is_some(), "results.png");
            match &self.ensemble {
                Some(run) => self
                    .results
                    .ui(ui, run.setup(), run.ensemble(), run.finished()),
                None => {
                    ui.label("Run an ensemble: its distributions build up here as trials finish.");
                    None
                }
            }
        });
        if save_png && let Some(window) = &shown {
            self.snapshot
                .request(ctx, "results.png", window.response.rect);
        }
        let picked = shown.and_then(|r| r.inner).flatten();
        self.show_results = open;
        if let Some(index) = picked {
            self.start_replay(index);
        }
    }

    fn remap_window(&mut self, ctx: &egui::Context) {
        if !self.show_remap {
            return;
        }
        let mut open = true;
        placed(
            "Remapping",
            ctx,
            egui::Align2::RIGHT_BOTTOM,
            egui::vec2(-12.0, -12.0),
            420.0,
            &mut open,
        )
        .show(ctx, |ui| {
            let row = self
                .ensemble
                .as_ref()
                .filter(|r| matches!(r.setup().physics.posts, sim::PostLayout::Row { .. }));
            match (&self.reference, row) {
                (Some((setup, ensemble, _)), Some(run))
                    if crate::remap_view::same_gait(&setup.physics, &run.setup().physics) =>
                {
                    self.remap
                        .ui(ui, (setup, ensemble), (run.setup(), run.ensemble()));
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
        self.show_remap = open;
    }

    fn states_window(&mut self, ctx: &egui::Context) {
        if !self.show_states {
            return;
        }
        let setup = self.model_setup();
        let mut open = true;
        // Over the arena's right-hand side, clear of the controls.
        let picked = placed(
            "Collision states",
            ctx,
            egui::Align2::RIGHT_TOP,
            egui::vec2(-12.0, 12.0),
            400.0,
            &mut open,
        )
        .show(ctx, |ui| match &setup {
            Ok(setup) => {
                let ensemble = self.ensemble.as_ref().map(LiveEnsemble::ensemble);
                self.states.ui(ui, setup, ensemble)
            }
            Err(why) => {
                ui.colored_label(ui.visuals().error_fg_color, why);
                None
            }
        })
        .and_then(|r| r.inner)
        .flatten();
        self.show_states = open;
        if let Some(index) = picked {
            self.start_replay(index);
        }
    }

    /// Reports the hook's values; `cpu` is the app's own time in the last frame, s.
    fn report_status(&mut self, cpu: Option<f32>) {
        let Some(sink) = &mut self.status else {
            return;
        };
        if let Some(cpu) = cpu {
            sink("cpu-ms", &format!("{:.2}", cpu * 1e3));
        }
        self.frames += 1;
        sink("frames", &self.frames.to_string());
        if self.frames == 1 {
            sink("ready", "true");
        }
        let time = self.live.as_ref().map_or(0.0, |r| r.sim().time());
        sink("sim-time", &format!("{time:.2}"));
        if let Some(run) = &self.ensemble {
            sink("trials", &run.figures().done.to_string());
            let lit = run.ensemble().counts.iter().filter(|&&c| c > 0).count();
            sink("map-lit", &lit.to_string());
            if run.finished() {
                sink(
                    "fingerprint",
                    &format!("{:016x}", run.ensemble().fingerprint()),
                );
            }
            let workers = match (&self.pool, run.job()) {
                (Some(pool), Some(_)) => pool.size(),
                _ => 0,
            };
            sink("workers", &workers.to_string());
            if let Some(ms) = run.figures().worker_ms {
                sink("worker-ms", &format!("{ms:.1}"));
            }
        }
        if let Some(allowed) = self.states.allowed_fraction() {
            sink("model-allowed", &format!("{allowed:.4}"));
        }
        if let Some(used) = self.results.used().filter(|_| self.show_results) {
            sink("results-used", &used.to_string());
        }
        if self.show_sweep {
            sink("sweep-points", &self.sweep.points().len().to_string());
            let d = self
                .sweep
                .fit()
                .map_or(String::new(), |f| format!("{:.3}", f.d * 100.0));
            sink("sweep-d-cm", &d);
            sink("sweep-running", &self.sweep_run.is_some().to_string());
        }
        if let Some(replay) = &self.replay {
            sink("replay", &replay.index.to_string());
            let time = replay.run.sim().map_or(0.0, sim::Simulation::time);
            sink("replay-time", &format!("{time:.2}"));
        }
        sink(
            "posts",
            &self.state.config.physics.posts.posts().len().to_string(),
        );
        sink("message", self.message.as_deref().unwrap_or(""));
        sink("notice", self.notice.as_deref().unwrap_or(""));
    }
}

impl LabApp {
    /// The set-up of the next ensemble.
    pub fn config(&self) -> &sim::Config {
        &self.state.config
    }

    /// The link that reproduces the current set-up (query only, without `run`).
    pub fn query(&self) -> String {
        crate::link::to_query(&self.state.config, false)
    }

    /// The sweep's finished gaps so far: the gap between post surfaces (m) and theta_70 (rad)
    /// with its bootstrap interval.
    pub fn sweep_points(&self) -> Vec<(f64, sim::stats::Estimate)> {
        self.sweep
            .points()
            .iter()
            .map(|p| (p.gap, p.theta_70))
            .collect()
    }

    /// The query that reproduces the set-up and the open views (it does not run on open).
    pub fn address(&self) -> String {
        let mut query = self.query();
        for (open, view) in self
            .open_views()
            .into_iter()
            .zip(["states", "remap", "results", "sweep"])
        {
            if open {
                query.push_str("&view=");
                query.push_str(view);
            }
        }
        query.push_str(&self.kept_keys);
        query
    }

    /// Saves a window's snapshot once the host has delivered it.
    fn save_snapshot(&mut self, ctx: &egui::Context) {
        if self.snapshot.waiting() {
            ctx.request_repaint();
        }
        let Some((name, png)) = self.snapshot.take(ctx.pixels_per_point()) else {
            return;
        };
        let saved = png.and_then(|bytes| match &mut self.save {
            Some(save) => save(&name, &bytes, "image/png"),
            None => Err("this host cannot save files".into()),
        });
        match saved {
            Ok(said) => self.notice = Some(said),
            Err(why) => self.message = Some(format!("{name} was not saved: {why}")),
        }
    }

    /// Which of the state, remapping, results and sweep views are open.
    fn open_views(&self) -> [bool; 4] {
        [
            self.show_states,
            self.show_remap,
            self.show_results,
            self.show_sweep,
        ]
    }

    /// Tells the host the lab's link when it has changed.
    /// A link is passed on once it has held for [`LINK_SETTLE`], so that dragging a slider
    /// does not rewrite the address every frame (browsers throttle that).
    fn publish_link(&mut self, ctx: &egui::Context) {
        if self.on_link.is_none() {
            return;
        }
        // The link is made again only when the set-up or the views change, not every frame.
        let views = self.open_views();
        let same = |(config, open, _): &(sim::Config, [bool; 4], String)| {
            *config == self.state.config && *open == views
        };
        if !self.link_source.as_ref().is_some_and(same) {
            self.link_source = Some((self.state.config.clone(), views, self.address()));
        }
        let Some((_, _, query)) = &self.link_source else {
            return;
        };
        if self.linked.as_deref() == Some(query.as_str()) {
            self.link_pending = None;
            return;
        }
        let query = query.clone();
        match &self.link_pending {
            Some((pending, since)) if *pending == query && since.elapsed() >= LINK_SETTLE => {
                if let Some(sink) = &mut self.on_link {
                    sink(&query);
                }
                self.linked = Some(query);
                self.link_pending = None;
            }
            Some((pending, _)) if *pending == query => ctx.request_repaint_after(LINK_SETTLE),
            _ => {
                self.link_pending = Some((query, web_time::Instant::now()));
                ctx.request_repaint_after(LINK_SETTLE);
            }
        }
    }

    /// One whole frame without eframe: steps what is running, then draws into `ui`.
    pub fn frame(&mut self, ui: &mut egui::Ui) {
        self.advance(ui.ctx());
        self.draw(ui, None);
    }

    /// Steps the replay, the ensemble or the live run, as far as one frame allows.
    fn advance(&mut self, ctx: &egui::Context) {
        if self.paused {
            if std::mem::take(&mut self.step_once) {
                match (&mut self.replay, &mut self.live) {
                    (Some(replay), _) => {
                        replay.advance(1);
                    }
                    (None, Some(run)) if self.ensemble.is_none() => run.step(),
                    _ => {}
                }
            }
            return;
        }
        if let Some(index) = self.pending_replay
            && self
                .ensemble
                .as_ref()
                .is_some_and(|r| r.ensemble().trials.iter().any(|t| t.index == index))
        {
            self.pending_replay = None;
            self.start_replay(index);
        }
        if let Some(replay) = &mut self.replay {
            let dt = f64::from(ctx.input(|i| i.stable_dt)).min(0.25);
            let step = replay
                .run
                .sim()
                .map_or(1.0 / 120.0, |s| s.config().integrator.dt);
            let steps = (dt * self.state.speed / step).ceil() as usize;
            if !replay.advance(steps.max(1)) {
                ctx.request_repaint();
            }
        }
        self.follow_sweep(ctx);
        if let Some(run) = &mut self.ensemble {
            if !run.finished() {
                match (&mut self.pool, run.job()) {
                    (Some(pool), Some(_)) => {
                        run.take(pool.drain());
                        if let Some(why) = pool.failure() {
                            run.fall_back();
                            self.notice = Some(fallback_notice(&why));
                        }
                    }
                    _ => run.advance(),
                }
                ctx.request_repaint();
            }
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

    /// Draws the lab into `ui`; `cpu` is the app's own time in the last frame, s, if known.
    fn draw(&mut self, ui: &mut egui::Ui, cpu: Option<f32>) {
        egui::Panel::left("controls")
            .resizable(true)
            .default_size(280.0)
            .show(ui, |ui| {
                egui::ScrollArea::vertical().show(ui, |ui| self.controls(ui));
            });
        self.refresh_map(ui.ctx());
        let mut edited = None;
        let mut picked_trail = None;
        egui::CentralPanel::default().show(ui, |ui| {
            if let Some(run) = &self.ensemble {
                // A replayed trial, or the trial being stepped here, or else the last one a
                // worker finished.
                let shown = self.replay.as_ref().map(|r| &r.run).or(run.current());
                let path = shown.map_or(run.last_path(), |t| t.path());
                let trail_index = shown.map_or(run.last_index(), |t| Some(t.index()));
                let trail: Vec<DVec2> = path
                    .iter()
                    .map(|p| DVec2::new(p[0].into(), p[1].into()))
                    .collect();
                let posts = run.setup().physics.posts.posts();
                let model_path = shown
                    .and_then(|t| {
                        self.states
                            .predicted_path(&run.setup().physics, t.start(), &posts)
                    })
                    .unwrap_or_default();
                let scene = Scene {
                    posts: &posts,
                    sim: shown.and_then(|t| t.sim()),
                    trail: &trail,
                    model_path,
                    map: self
                        .map
                        .as_ref()
                        .map(|m| (m, run.ensemble().grid, self.map_top)),
                    placement_box: Some(run.setup().placement_box),
                };
                let arena = arena_view::show(ui, &mut self.state.camera, &scene, None);
                // A click on the trail (within 6 pixels) picks its trial.
                let reach = 6.0 / f64::from(self.state.camera.scale);
                if let (Some(p), Some(index)) = (arena.clicked, trail_index)
                    && arena_view::distance_to_path(p, &trail) < reach
                    && self.replay.as_ref().is_none_or(|r| r.index != index)
                {
                    picked_trail = Some(index);
                }
            } else if let Some(run) = &self.live {
                let model_path = self
                    .states
                    .predicted_path(run.sim().config(), run.start(), run.sim().posts())
                    .unwrap_or_default();
                let scene = Scene {
                    posts: run.sim().posts(),
                    sim: Some(run.sim()),
                    trail: run.trail(),
                    model_path,
                    map: None,
                    placement_box: None,
                };
                // Custom posts are edited in the arena while no ensemble holds them.
                let custom = matches!(
                    self.state.config.physics.posts,
                    sim::PostLayout::Custom { .. }
                );
                let editor = custom.then_some(&mut self.editor);
                edited = arena_view::show(ui, &mut self.state.camera, &scene, editor).edited;
            }
        });
        if let Some(posts) = edited {
            self.state.config.physics.posts = sim::PostLayout::Custom { posts };
            self.restart();
        }
        if let Some(index) = picked_trail {
            self.start_replay(index);
        }
        self.keep_reference();
        self.states_window(ui.ctx());
        self.remap_window(ui.ctx());
        self.results_window(ui.ctx());
        self.sweep_window(ui.ctx());
        self.inspector_window(ui.ctx());
        self.learn_window(ui.ctx());
        self.save_snapshot(ui.ctx());
        self.report_status(cpu);
        self.publish_link(ui.ctx());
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
    }
}
