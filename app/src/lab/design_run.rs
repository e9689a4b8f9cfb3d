//! The design search's driver: it starts a search in place of any other run, hands each round
//! of trials (a generation, the selection, the fresh trials) to the host's pool of workers when
//! there is a working one, and takes in its trials; without one, the UI thread runs a trial a
//! frame.

use super::messages::Messages;
use super::pooled::carry_on;
use super::runs::Runs;
use crate::live::design::LiveDesign;
use crate::views::design::Settings;

impl Runs {
    /// Starts a search with `settings` over the lab's `physics` (its posts aside) and
    /// `time_cap`, in place of any ensemble, field run or pair ensemble. Calibrating the
    /// design's gaits runs their free runs here.
    pub fn start_design(
        &mut self,
        ctx: &egui::Context,
        settings: Settings,
        (physics, time_cap): (&sim::PhysicsConfig, f64),
        said: &mut Messages,
    ) {
        let design = match settings.design(physics, time_cap) {
            Ok(design) => design,
            Err(why) => {
                said.message = Some(format!("This design search cannot run: {why}"));
                return;
            }
        };
        let stopped = self.running().then(|| {
            "The run under way was stopped for the design search (trials it kept stay kept)."
                .to_owned()
        });
        self.drop_ensemble();
        said.notice = stopped;
        self.design = Some(LiveDesign::new(
            design,
            settings.objective(),
            settings.sigma(),
            settings.size(),
        ));
        ctx.request_repaint();
    }

    /// Runs the picked layout and the baselines on fresh trials.
    pub fn verify_design(&mut self, ctx: &egui::Context) {
        if let Some(design) = &mut self.design {
            if let Some(pool) = &mut self.pool {
                pool.cancel();
            }
            design.verify();
            ctx.request_repaint();
        }
    }

    /// Puts back `design`, taken out while the other runs were dropped: its round, whose pool
    /// job was cancelled with them, goes to the pool again.
    pub fn keep_design(&mut self, design: Option<LiveDesign>) {
        self.design = design;
        if let Some(design) = &mut self.design {
            design.requeue();
        }
    }

    /// Stops the design search's round under way, keeping what it found.
    pub fn halt_design(&mut self) {
        if let Some(pool) = &mut self.pool {
            pool.cancel();
        }
        if let Some(design) = &mut self.design {
            design.halt();
        }
    }

    /// Hands a new round to the pool, takes the workers' finished trials, or runs one here,
    /// while the search runs.
    pub(super) fn advance_design(&mut self, ctx: &egui::Context, said: &mut Messages) {
        let Some(mut run) = self.design.take() else {
            return;
        };
        if run.wants_job()
            && let Some(notice) = self.hand_over(
                |pool, id| run.run_on(pool, id),
                "Design trials run on the page's own thread, one a frame.",
            )
        {
            said.notice = Some(notice);
            run.fall_back();
        }
        if run.running() {
            carry_on(&mut self.pool, &mut run, said);
            ctx.request_repaint();
        }
        self.design = Some(run);
    }
}
