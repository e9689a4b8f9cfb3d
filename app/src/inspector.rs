//! The trial inspector: a trial picked from the collision-state view, replayed over the arena
//! step by step, with the contact force on every segment over time and the head's contact
//! windows marked.

use egui::{Color32, Pos2, Rect, Sense, Stroke, Vec2};
use sim::experiment::trial::TrialRun;

/// Width of a time bin in the force chart, s.
const BIN: f64 = 0.2;

/// A trial being replayed, and the forces it has shown so far.
pub struct Inspector {
    /// The trial's index in the ensemble.
    pub index: u64,
    /// The replay.
    pub run: TrialRun,
    /// Per step: its time and the force on each segment (summed over posts), N.
    forces: Vec<(f64, Vec<f32>)>,
}

impl Inspector {
    /// Starts inspecting trial `index`, replayed by `run`.
    pub fn new(index: u64, run: TrialRun) -> Self {
        Self {
            index,
            run,
            forces: Vec::new(),
        }
    }

    /// Takes up to `steps` steps, recording the forces; returns whether the trial has ended.
    pub fn advance(&mut self, steps: usize) -> bool {
        for _ in 0..steps {
            if self.run.advance(1) {
                return true;
            }
            if let Some(sim) = self.run.sim() {
                let mut on = vec![0.0f32; sim.shapes().len()];
                for c in sim.contacts() {
                    if let Some(f) = on.get_mut(c.segment) {
                        *f += c.force.length() as f32;
                    }
                }
                self.forces.push((sim.time(), on));
            }
        }
        self.run.done()
    }

    /// The head's contact windows so far, `(start, end)` in s.
    fn head_windows(&self) -> Vec<(f64, f64)> {
        let mut out = Vec::new();
        let mut open: Option<f64> = None;
        let mut last = 0.0;
        for (t, on) in &self.forces {
            match (on.first().is_some_and(|f| *f > 0.0), open) {
                (true, None) => open = Some(*t),
                (false, Some(start)) => {
                    out.push((start, last));
                    open = None;
                }
                _ => {}
            }
            last = *t;
        }
        if let Some(start) = open {
            out.push((start, last));
        }
        out
    }

    /// The force chart: segments down (head at the top), time across, colour the force.
    pub fn ui(&self, ui: &mut egui::Ui) {
        let state = if self.run.done() {
            "replayed"
        } else {
            "replaying"
        };
        ui.label(format!(
            "Trial #{} {state} over the arena (dashed: the particle model's head path).",
            self.index
        ));
        let Some(segments) = self.forces.first().map(|f| f.1.len()) else {
            ui.label("Starting…");
            return;
        };
        let end = self.forces.last().map_or(0.0, |f| f.0).max(BIN);
        let bins = (end / BIN).ceil() as usize;
        let mut chart = vec![0.0f32; bins * segments];
        for (t, on) in &self.forces {
            let b = ((t / BIN) as usize).min(bins - 1);
            for (k, f) in on.iter().enumerate() {
                let cell = &mut chart[b * segments + k];
                *cell = cell.max(*f);
            }
        }
        let top = chart.iter().copied().fold(0.0f32, f32::max);
        let width = ui.available_width().clamp(240.0, 560.0);
        let (response, painter) = ui.allocate_painter(
            Vec2::new(width, 14.0 * segments as f32 + 44.0),
            Sense::hover(),
        );
        let plot = Rect::from_min_max(
            response.rect.min + Vec2::new(54.0, 14.0),
            response.rect.max - Vec2::new(6.0, 22.0),
        );
        let visuals = ui.visuals();
        painter.rect_filled(plot, 0.0, visuals.extreme_bg_color);
        let x = |t: f64| plot.left() + (t / end) as f32 * plot.width();
        let row = plot.height() / segments as f32;
        for b in 0..bins {
            for k in 0..segments {
                let f = chart[b * segments + k];
                if f <= 0.0 {
                    continue;
                }
                let [r, g, bl] = sim::io::palette::ramp(0.15 + 0.85 * f64::from(f / top.max(1e-9)));
                let cell = Rect::from_min_max(
                    Pos2::new(x(b as f64 * BIN), plot.top() + k as f32 * row),
                    Pos2::new(
                        x((b + 1) as f64 * BIN) + 0.5,
                        plot.top() + (k + 1) as f32 * row,
                    ),
                );
                painter.rect_filled(cell, 0.0, Color32::from_rgb(r, g, bl));
            }
        }
        // The head's contact windows, marked above the chart.
        let mark = Stroke::new(2.5, Color32::from_rgb(230, 120, 40));
        let windows = self.head_windows();
        for &(a, b) in &windows {
            let y = plot.top() - 6.0;
            painter.line_segment(
                [Pos2::new(x(a), y), Pos2::new(x(b).max(x(a) + 2.0), y)],
                mark,
            );
        }
        let text = visuals.text_color();
        let font = egui::FontId::proportional(11.0);
        painter.text(
            Pos2::new(plot.left() - 4.0, plot.top() + row / 2.0),
            egui::Align2::RIGHT_CENTER,
            "head",
            font.clone(),
            text,
        );
        painter.text(
            Pos2::new(plot.left() - 4.0, plot.bottom() - row / 2.0),
            egui::Align2::RIGHT_CENTER,
            "tail",
            font.clone(),
            text,
        );
        painter.text(
            plot.left_bottom() + Vec2::new(0.0, 2.0),
            egui::Align2::LEFT_TOP,
            "0 s",
            font.clone(),
            text,
        );
        painter.text(
            plot.right_bottom() + Vec2::new(0.0, 2.0),
            egui::Align2::RIGHT_TOP,
            format!("{end:.1} s"),
            font,
            text,
        );
        let longest = windows.iter().map(|(a, b)| b - a).fold(0.0f64, f64::max);
        ui.weak(format!(
            "Contact force on each segment from the posts over time (largest in each {BIN} s, \
             black to pale yellow up to {top:.2} N). Orange above: the head's {} contact \
             window{}, the longest {longest:.2} s.",
            windows.len(),
            if windows.len() == 1 { "" } else { "s" }
        ));
    }
}
