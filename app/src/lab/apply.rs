//! How the lab applies what the panels and windows asked: each [`Command`] in turn, after the
//! frame is drawn.

use super::app::{Guessed, LabApp, save_file};
use super::command::Command;
use crate::learn::Action;
use crate::views::design::DesignAsk;
use crate::views::predict::Answer;
use crate::widgets::chart::Export;

impl LabApp {
    /// Applies what the panels and windows asked this frame, in the order they asked it.
    pub(super) fn apply(&mut self, ctx: &egui::Context, commands: Vec<Command>) {
        if commands.is_empty() {
            return;
        }
        for command in commands {
            self.apply_one(ctx, command);
        }
        // What they changed shows on the next frame.
        ctx.request_repaint();
    }

    /// Applies one command.
    fn apply_one(&mut self, ctx: &egui::Context, command: Command) {
        let (state, runs, said) = (&mut self.state, &mut self.runs, &mut self.messages);
        match command {
            Command::Open(view) => self.windows.views.insert(view),
            Command::Close(view) => self.windows.views.remove(view),
            Command::ShowLearn(open) => state.learn_open = open,
            Command::SetUpStep(action) => self.set_up_step(ctx, action),
            Command::SetPhysics(physics) => {
                state.config.physics = physics;
                // A design search holds its own copy of the physics: it carries on.
                let design = runs.design.take();
                if runs.drop_ensemble() {
                    said.notice =
                        Some("The set-up changed, so the ensemble's results were cleared.".into());
                }
                runs.restart(&state.config.physics, said);
                runs.keep_design(design);
            }
            Command::Import(config) => {
                state.config = config;
                let design = runs.design.take();
                said.notice = runs.drop_ensemble().then(|| {
                    "A set-up was imported, so the ensemble's results were cleared.".into()
                });
                runs.restart(&state.config.physics, said);
                runs.keep_design(design);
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
            Command::Predicted(answer) => self.predicted(ctx, answer),
            Command::AskFirst(on) => state.ask_first = on,
            Command::StopEnsemble => {
                runs.drop_ensemble();
            }
            Command::Clear => runs.clear(),
            Command::Resume => runs.resume(ctx, state, said),
            Command::StartOver => runs.start_over(ctx, state, said),
            Command::Watch => runs.watch(),
            Command::TakeOver => runs.take_over(ctx, said),
            Command::Replay(index) => runs.start_replay(index),
            Command::StopReplay => runs.replay = None,
            Command::StartSweep { gaps, trials } => {
                runs.start_sweep(ctx, gaps, trials, state, &mut self.windows.sweep, said);
            }
            Command::RunPairs(setup) => {
                let (trials, seed) = (state.config.trials, state.config.seed);
                runs.start_pairs(ctx, (*setup, trials, seed), said);
            }
            Command::Design(ask) => self.design(ctx, ask),
            Command::Export(export) => self.export(ctx, export),
        }
    }

    /// Carries out what the *Design* window asked.
    fn design(&mut self, ctx: &egui::Context, ask: DesignAsk) {
        let (state, runs, said) = (&mut self.state, &mut self.runs, &mut self.messages);
        match ask {
            DesignAsk::Search(settings) => {
                let physics = (&state.config.physics, state.config.time_cap);
                runs.start_design(ctx, settings, physics, said);
            }
            DesignAsk::Stop => runs.halt_design(),
            DesignAsk::Verify => runs.verify_design(ctx),
            DesignAsk::UseLayout(posts) => {
                // The search stays (SetPhysics keeps it): only the set-up's posts change.
                let mut physics = state.config.physics.clone();
                physics.posts = sim::PostLayout::Custom { posts };
                self.apply_one(ctx, Command::SetPhysics(physics));
                self.messages.notice = Some(
                    "The design's layout is now the set-up's custom posts: run an ensemble on \
                     it, or share its link."
                        .into(),
                );
            }
        }
    }

    /// Sets up a Learn step: its physics, its ensemble if it has one, and its windows in
    /// place of any others (and of a replay), with the camera fitted to what it shows.
    fn set_up_step(&mut self, ctx: &egui::Context, action: Action) {
        let (state, runs, said) = (&mut self.state, &mut self.runs, &mut self.messages);
        state.config.physics = action.physics;
        runs.drop_ensemble();
        runs.replay = None;
        said.notice = None;
        runs.restart(&state.config.physics, said);
        if let Some(trials) = action.trials {
            state.config.trials = trials;
            runs.start_ensemble(ctx, state, said);
        }
        if action.views.contains(crate::views::View::Design) {
            // The step's search is the window's first one.
            self.windows.design.settings = crate::views::design::Settings::default();
        }
        self.windows.views = action.views;
        self.follow.fit_next();
    }

    /// Closes the prediction prompt and, unless it was cancelled, runs the ensemble with the
    /// guess beside it.
    fn predicted(&mut self, ctx: &egui::Context, answer: Answer) {
        let (state, runs, said) = (&mut self.state, &mut self.runs, &mut self.messages);
        self.asking = None;
        let guess = match answer {
            Answer::Run(guess) => guess,
            Answer::RunAndStopAsking => {
                state.ask_first = false;
                None
            }
            Answer::Cancel => return,
        };
        runs.start_ensemble(ctx, state, said);
        self.guess = runs.ensemble.as_ref().map(|_| Guessed {
            serial: runs.serial,
            guess,
            said: None,
        });
    }

    /// Saves a window or a chart as PNG (once the host has the snapshot), or a chart's
    /// numbers as CSV.
    fn export(&mut self, ctx: &egui::Context, export: Export) {
        match export {
            Export::Png { name, rect } => {
                self.snapshot.request(ctx, &name, rect);
            }
            Export::Csv { name, text } => {
                save_file(
                    (&mut self.save, &mut self.messages),
                    &name,
                    text.as_bytes(),
                    "text/csv",
                );
            }
        }
    }
}
