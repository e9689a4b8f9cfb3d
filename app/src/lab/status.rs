//! The status hook: after each frame the host is told `(key, value)` pairs (the page sets
//! them as `data-` attributes on the canvas; see the README's test hook).

use super::messages::Messages;
use super::offer::Offered;
use super::runs::Runs;
use super::windows::Windows;
use crate::startup::StatusSink;
use crate::view::View;

/// The host's status hook, if it has one, and the frames drawn.
pub(super) struct Status {
    sink: Option<StatusSink>,
    frames: u64,
}

impl Status {
    /// Reports to `sink`.
    pub fn new(sink: Option<StatusSink>) -> Self {
        Self { sink, frames: 0 }
    }

    /// Reports the hook's values; `cpu` is the app's own time in the last frame, s.
    pub fn report(
        &mut self,
        cpu: Option<f32>,
        runs: &Runs,
        windows: &Windows,
        config: &sim::Config,
        messages: &Messages,
        offer: Option<&Offered>,
    ) {
        let Some(sink) = &mut self.sink else {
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
        let time = runs.live.as_ref().map_or(0.0, |r| r.sim().time());
        sink("sim-time", &format!("{time:.2}"));
        if let Some(run) = &runs.ensemble {
            sink("trials", &run.figures().done.to_string());
            sink("trials-resumed", &run.resumed().to_string());
            let lit = run.ensemble().counts.iter().filter(|&&c| c > 0).count();
            sink("map-lit", &lit.to_string());
            if run.finished() {
                sink(
                    "fingerprint",
                    &format!("{:016x}", run.ensemble().fingerprint()),
                );
            }
            sink("workers", &runs.workers().unwrap_or(0).to_string());
            if let Some(ms) = run.figures().worker_ms {
                sink("worker-ms", &format!("{ms:.1}"));
            }
        }
        if let Some(allowed) = windows.states.allowed_fraction() {
            sink("model-allowed", &format!("{allowed:.4}"));
        }
        let views = windows.views;
        if let Some(used) = windows
            .results
            .used()
            .filter(|_| views.contains(View::Results))
        {
            sink("results-used", &used.to_string());
        }
        if views.contains(View::Sweep) {
            sink("sweep-points", &windows.sweep.points().len().to_string());
            let d = windows
                .sweep
                .fit()
                .map_or(String::new(), |f| format!("{:.3}", f.d * 100.0));
            sink("sweep-d-cm", &d);
            sink("sweep-running", &runs.sweep.is_some().to_string());
        }
        if let Some(replay) = &runs.replay {
            sink("replay", &replay.index.to_string());
            let time = replay.run.sim().map_or(0.0, sim::Simulation::time);
            sink("replay-time", &format!("{time:.2}"));
        }
        if let Some(replaced) = runs.workers_replaced() {
            sink("workers-replaced", &replaced.to_string());
        }
        // The offer of kept trials: "kept/total", and where its buttons are (points, the
        // page's CSS pixels), so a test can press them.
        let at = |r: egui::Rect| format!("{:.0},{:.0}", r.center().x, r.center().y);
        sink(
            "kept",
            &offer.map_or(String::new(), |o| {
                format!("{}/{}", o.kept.kept, o.kept.total)
            }),
        );
        sink("resume-at", &offer.map_or(String::new(), |o| at(o.resume)));
        sink(
            "start-over-at",
            &offer.map_or(String::new(), |o| at(o.start_over)),
        );
        sink("posts", &config.physics.posts.posts().len().to_string());
        sink("message", messages.message.as_deref().unwrap_or(""));
        sink("notice", messages.notice.as_deref().unwrap_or(""));
    }
}
