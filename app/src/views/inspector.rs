//! The trial inspector: a trial picked from the collision-state view, replayed over the arena
//! step by step, with the contact force on every segment over time and the head's contact
//! windows marked.

use crate::arena::{FORCE, HEAD};
use crate::views::servo_charts::ServoRecord;
use crate::widgets::chart::{BarReading, Chart, Export, Key, Table};
use egui_plot::{AxisHints, Bar, BarChart, GridMark, Line, Plot};
use sim::experiment::trial::TrialRun;

/// Width of a time bin in the force chart, s.
const BIN: f64 = 0.2;
/// Height of a segment's row in the force chart, points: room for its number.
const ROW_POINTS: f32 = 20.0;

/// What a hovered cell of the force chart reads: its segment, its time bin and its force,
/// looked up in `cells` (bin by bin, `segments` to a bin) from where the bar stands.
fn reading(cells: Vec<f32>, segments: usize) -> Box<BarReading> {
    Box::new(move |bar, _| {
        let b = (bar.argument / BIN).floor() as usize;
        let k = segments
            .saturating_sub(1)
            .saturating_sub(bar.base_offset.unwrap_or(0.0).round() as usize);
        let f = cells.get(b * segments + k).copied().unwrap_or(0.0);
        format!(
            "segment {}, {:.1} to {:.1} s: {f:.2} N",
            k + 1,
            b as f64 * BIN,
            (b + 1) as f64 * BIN
        )
    })
}

/// A trial being replayed, and the forces it has shown so far.
pub struct Inspector {
    /// The trial's index in the ensemble.
    pub index: u64,
    /// The replay.
    pub run: TrialRun,
    /// Per step: its time and the force on each segment (summed over posts), N.
    forces: Vec<(f64, Vec<f32>)>,
    /// Per step: the servos' torques and the joints' tracking errors.
    servos: ServoRecord,
}

impl Inspector {
    /// Starts inspecting trial `index`, replayed by `run`.
    pub fn new(index: u64, run: TrialRun) -> Self {
        Self {
            index,
            run,
            forces: Vec::new(),
            servos: ServoRecord::default(),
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
                self.servos.push(sim);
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

    /// The largest force on each segment in each [`BIN`] so far: `(segments, cells)`, the
    /// cells bin by bin, N.
    fn binned(&self) -> Option<(usize, Vec<f32>)> {
        let segments = self.forces.first()?.1.len();
        let end = self.forces.last().map_or(0.0, |f| f.0).max(BIN);
        let bins = (end / BIN).ceil() as usize;
        let mut cells = vec![0.0f32; bins * segments];
        for (t, on) in &self.forces {
            let b = ((t / BIN) as usize).min(bins - 1);
            for (k, f) in on.iter().enumerate() {
                let cell = &mut cells[b * segments + k];
                *cell = cell.max(*f);
            }
        }
        Some((segments, cells))
    }

    /// The force chart: segments down (head at the top), time across, the force as the
    /// strength of the colour the forces overlay gives the force on a post.
    pub fn ui(&self, ui: &mut egui::Ui, exports: &mut Vec<Export>) {
        let state = if self.run.done() {
            "replayed"
        } else {
            "replaying"
        };
        ui.label(format!(
            "Trial #{} {state} over the arena (dashed: the particle model's head path).",
            self.index
        ));
        let Some((segments, cells)) = self.binned() else {
            ui.label("Starting…");
            return;
        };
        let top = cells.iter().copied().fold(0.0f32, f32::max);
        let windows = self.head_windows();
        let head_at = segments as f64 + 0.4;
        Chart::new("contact_forces", "time (s)", "segment (1 = head)")
            .height(ROW_POINTS * segments as f32 + 70.0)
            .keys(vec![
                Key::solid(
                    "contact force on the segment (the stronger the colour, the more force)",
                    FORCE,
                ),
                Key::solid("head in contact", HEAD),
            ])
            .show(
                ui,
                exports,
                || force_table(&cells, segments),
                |plot| segment_rows(plot, segments, head_at),
                |plot| {
                    plot.bar_chart(force_bars(&cells, segments, top));
                    for (n, &(a, b)) in windows.iter().enumerate() {
                        // Each window its own item, one entry of the key for them all.
                        plot.line(
                            Line::new("head in contact", vec![[a, head_at], [b, head_at]])
                                .color(HEAD)
                                .width(3.0)
                                .id(("head window", n)),
                        );
                    }
                },
            );
        let longest = windows.iter().map(|(a, b)| b - a).fold(0.0f64, f64::max);
        ui.weak(format!(
            "Contact force on each segment from the posts over time (largest in each {BIN} s, \
             up to {top:.2} N, stronger colour for more). Orange above: the head's {} contact \
             window{}, the longest {longest:.2} s.",
            windows.len(),
            if windows.len() == 1 { "" } else { "s" }
        ));
        self.servos.ui(ui, exports);
    }
}

/// The force chart's export: each time bin's bounds and the force on every segment.
fn force_table(cells: &[f32], segments: usize) -> Table {
    let mut columns = vec!["time_low_s".to_string(), "time_high_s".to_string()];
    columns.extend((1..=segments).map(|k| format!("segment_{k}_N")));
    let names: Vec<&str> = columns.iter().map(String::as_str).collect();
    let mut table = Table::new(&names);
    for (b, forces) in cells.chunks(segments).enumerate() {
        let mut values = vec![b as f64 * BIN, (b + 1) as f64 * BIN];
        values.extend(forces.iter().map(|f| f64::from(*f)));
        table.row(&values);
    }
    table
}

/// The force chart's vertical axis: a row per segment, each marked at its middle with its
/// number (1 the head, at the top), and room above for the head's contact windows.
fn segment_rows(plot: Plot<'_>, segments: usize, head_at: f64) -> Plot<'_> {
    let segment_axis = AxisHints::new_y()
        .label("segment (1 = head)")
        .label_spacing(10.0..=12.0)
        .formatter(move |mark, _| format!("{}", segments as f64 - mark.value.floor()));
    plot.include_x(0.0)
        .include_y(0.0)
        .include_y(head_at + 0.6)
        .custom_y_axes(vec![segment_axis])
        .y_grid_spacer(move |_| {
            (0..segments)
                .map(|j| GridMark {
                    value: j as f64 + 0.5,
                    step_size: 1.0,
                })
                .collect()
        })
}

/// A cell for every time bin and segment with a force, its colour as strong as the force is
/// against the largest, `top`. Segment k (0 the head) is the row from `segments - 1 - k` up.
fn force_bars(cells: &[f32], segments: usize, top: f32) -> BarChart {
    let mut bars = Vec::new();
    for (b, forces) in cells.chunks(segments).enumerate() {
        for (k, f) in forces.iter().enumerate().filter(|(_, f)| **f > 0.0) {
            let strength = 0.2 + 0.8 * f / top.max(1e-9);
            bars.push(
                Bar::new((b as f64 + 0.5) * BIN, 1.0)
                    .base_offset((segments - 1 - k) as f64)
                    .width(BIN)
                    .fill(FORCE.gamma_multiply(strength))
                    .stroke(egui::Stroke::NONE),
            );
        }
    }
    BarChart::new("contact force on the segment", bars)
        .color(FORCE)
        .element_formatter(reading(cells.to_vec(), segments))
}
