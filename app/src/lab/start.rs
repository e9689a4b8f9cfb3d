//! How the lab starts: the remembered state with the link's settings over it, the link's
//! set-up if it can be run, then the live run, the Learn step and the run the link asked for.

use super::app::LabApp;
use super::command::Command;
use super::fonts::fonts;
use super::messages::Messages;
use super::remembered::State;
use super::runs::Runs;
use super::scene::{Follow, Map};
use super::status::Status;
use super::tracks;
use super::windows::Windows;
use crate::host::link::Follower;
use crate::host::share::Share;
use crate::host::snapshot::Snapshot;
use crate::host::startup::{Startup, StatusSink};
use crate::keep::Keeper;
use crate::setup::post_editor::PostEditor;
use crate::views::design::DesignView;
use crate::views::robots::RobotsView;
use crate::views::{View, Views};

impl LabApp {
    /// Creates the app on `ctx` from the `saved` state and what the host gave at `startup`.
    pub(super) fn start(
        ctx: &egui::Context,
        saved: Option<State>,
        status: Option<StatusSink>,
        startup: Startup,
    ) -> Self {
        ctx.set_fonts(fonts());
        let mut state = state_at_start(saved, &startup);
        let (message, refused) = adopt_config(&mut state, startup.config, startup.warning);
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
        // A link's robots settings; with `run`, its pair's ensemble runs once calibrated.
        let pairs = startup.run && !refused && startup.views.contains(View::Robots);
        app.windows.robots = RobotsView::from_link(startup.robots.unwrap_or_default(), pairs);
        // A link's design settings; with `run`, its search runs as the window opens.
        let search = startup.run && !refused && startup.views.contains(View::Design);
        app.windows.design = DesignView::from_link(startup.design.unwrap_or_default(), search);
        if let (Some(register), Some(flush)) = (startup.on_hide, app.runs.flush_on_hide()) {
            register(flush);
        }
        app.open(message.as_deref());
        if let Some(step) = startup.learn {
            app.open_learn(ctx, step);
            // The windows the link names as well as the step's own.
            for view in startup.views.iter() {
                app.windows.views.insert(view);
            }
        }
        if startup.run && !refused {
            app.run_at_start(ctx, (startup.views, startup.sweep_gaps), message);
        }
        app
    }

    /// Starts the live run, and shows `message` and the notice of kept trials.
    fn open(&mut self, message: Option<&str>) {
        self.runs
            .restart(&self.state.config.physics, &mut self.messages);
        if let Some(message) = message {
            self.messages.message = Some(message.to_owned());
        }
        self.messages.notice = self.runs.kept_notice();
    }

    /// Opens the Learn panel at `step` (1-based) and sets that step up.
    fn open_learn(&mut self, ctx: &egui::Context, step: usize) {
        match self.windows.learn.go_to(step) {
            Ok(action) => {
                self.apply(
                    ctx,
                    vec![Command::ShowLearn(true), Command::SetUpStep(action)],
                );
            }
            Err(why) => {
                self.messages.message = Some(format!("Part of the link was ignored: {why}"));
            }
        }
    }

    /// Runs what the link asked for: the sweep at its gaps when the link opens the sweep
    /// view, nothing here when the *Robots* window runs its pair's ensemble or the *Design*
    /// window its search, else the
    /// ensemble. `message` is shown again if starting cleared it.
    fn run_at_start(
        &mut self,
        ctx: &egui::Context,
        (views, sweep_gaps): (Views, Option<Vec<f64>>),
        message: Option<String>,
    ) {
        if self.windows.robots.runs_pairs_on_open() || self.windows.design.searches_on_open() {
            return;
        }
        let run = if views.contains(View::Sweep) {
            Command::StartSweep {
                gaps: sweep_gaps.unwrap_or_else(|| self.windows.sweep.gaps()),
                trials: self.state.config.trials,
            }
        } else {
            Command::RunEnsemble
        };
        self.apply(ctx, vec![run]);
        // Starting clears messages; a warning about the link must stay visible.
        if self.messages.message.is_none() {
            self.messages.message = message;
        }
    }
}

/// The `saved` state (or a first visit's), with the link's settings over it.
fn state_at_start(saved: Option<State>, startup: &Startup) -> State {
    let mut state: State = saved.unwrap_or_default();
    state.forces |= startup.forces;
    state.projector |= startup.projector;
    state.read_aloud |= startup.read_aloud;
    // A link to a view or a replay shows that, not the first visit's Learn panel over it.
    if !startup.views.is_empty() || startup.replay.is_some() {
        state.learn_open = false;
    }
    state
}

/// Puts the link's set-up `config` into `state` if it can be run, and resets a remembered
/// set-up that no longer validates. Returns the message to show (starting with the link's
/// `warning`), and whether a set-up was refused or reset.
fn adopt_config(
    state: &mut State,
    config: Option<Result<sim::Config, String>>,
    warning: Option<String>,
) -> (Option<String>, bool) {
    let mut message = warning.map(|w| format!("Part of the link was ignored: {w}"));
    // A refused or reset set-up is never run unasked.
    let mut refused = false;
    match config.map(|c| c.and_then(|c| crate::setup::limits::affordable(&c).map(|()| c))) {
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
        .and_then(|()| crate::setup::limits::affordable(&state.config))
    {
        message = Some(format!("The saved set-up was reset: {why}"));
        state.config = State::default().config;
        refused = true;
    }
    (message, refused)
}
