//! The gap sweep's driver: it runs an ensemble at each gap of a five-post row in turn, and
//! adds each finished gap's theta_70 to the sweep view.

use super::messages::Messages;
use super::remembered::State;
use super::runs::{Runs, SweepRun};
use crate::views::sweep::{GapPoint, SweepView};

/// The radius of a layout's posts (of its first post, if they differ), m.
fn post_radius(posts: &sim::PostLayout) -> f64 {
    match posts {
        sim::PostLayout::Single { radius } | sim::PostLayout::Row { radius, .. } => *radius,
        other => other.posts().first().map_or(sim::POST_RADIUS, |p| p.radius),
    }
}

impl Runs {
    /// The gap being swept (m), its running theta_70 (deg), and its trials done and asked.
    pub fn sweep_progress(&self) -> Option<(f64, f64, u64, u64)> {
        let sweep = self.sweep.as_ref()?;
        let run = self.ensemble.as_ref()?;
        let f = run.figures();
        Some((
            *sweep.gaps.get(sweep.at)?,
            f.theta_70_deg,
            f.done,
            run.total(),
        ))
    }

    /// Starts a sweep over `gaps` (m) with `trials` per gap, from the current gait, ground and
    /// post radius; it replaces the ensemble, and `view` shows its points.
    pub fn start_sweep(
        &mut self,
        ctx: &egui::Context,
        gaps: Vec<f64>,
        trials: u64,
        state: &mut State,
        view: &mut SweepView,
        said: &mut Messages,
    ) {
        self.drop_ensemble();
        let physics = &state.config.physics;
        view.begin(
            &gaps,
            trials,
            format!(
                "zeta_max = {:.3} rad, f = {} Hz, r = {:.2} cm, {trials} trials per gap, seed {}.",
                physics.gait.amplitude,
                physics.gait.frequency,
                post_radius(&physics.posts) * 100.0,
                state.config.seed
            ),
        );
        self.sweep = Some(SweepRun {
            gaps,
            at: 0,
            trials,
        });
        self.run_sweep_gap(ctx, state, said);
    }

    /// Starts the ensemble of the sweep's current gap, or ends the sweep past the last one.
    fn run_sweep_gap(&mut self, ctx: &egui::Context, state: &mut State, said: &mut Messages) {
        let Some(run) = &self.sweep else {
            return;
        };
        let Some(&gap) = run.gaps.get(run.at) else {
            self.sweep = None;
            return;
        };
        let config = &mut state.config;
        config.trials = run.trials;
        config.physics.posts = sim::PostLayout::Row {
            count: 5,
            gap,
            radius: post_radius(&config.physics.posts),
        };
        self.restart(&state.config.physics, said);
        self.start_ensemble(ctx, state, said);
        if self.ensemble.is_none() {
            // start_ensemble said why.
            self.sweep = None;
        }
    }

    /// Once the sweep's current ensemble has finished: adds its point and goes on.
    pub(super) fn follow_sweep(
        &mut self,
        ctx: &egui::Context,
        state: &mut State,
        view: &mut SweepView,
        said: &mut Messages,
    ) {
        let (Some(sweep), Some(run)) = (&mut self.sweep, &self.ensemble) else {
            return;
        };
        if !run.finished() {
            return;
        }
        let Some(&gap) = sweep.gaps.get(sweep.at) else {
            self.sweep = None;
            return;
        };
        sweep.at += 1;
        let stats = run
            .ensemble()
            .statistics(run.setup().physics.gait.omega(), state.config.seed);
        match stats.theta_70 {
            Some(theta_70) => view.add(GapPoint {
                gap,
                theta_70,
                used: stats.used,
                run: run.ensemble().trials.len(),
                not_counted: run.ensemble().not_counted(),
            }),
            None => {
                said.notice = Some(format!(
                    "The sweep skipped d = {:.1} cm: too few trials counted for theta_70.",
                    gap * 100.0
                ));
            }
        }
        self.run_sweep_gap(ctx, state, said);
    }
}
