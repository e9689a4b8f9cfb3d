//! The gap sweep (docs/measurements.md), built live: an ensemble at each chosen gap of a five-post row, one
//! after another, with theta_70 and its bootstrap interval plotted against the gap `d` as each
//! finishes, and the fit `theta_70 = (180/pi) D/d` with its 95 % prediction band. The gap being
//! run shows as a hollow point at its running theta_70.

use crate::widgets::chart::{Chart, Export, Key, Table};
use egui::Color32;
use egui_plot::{HoverPosition, Line, LineStyle, PlotUi, Points};
use sim::experiment::sweep::InverseGapFit;
use sim::stats::Estimate;

/// Gaps offered, cm: the paper's three and a spread around them.
pub const GAPS_CM: [f64; 7] = [4.0, 5.7, 6.9, 9.0, 12.0, 16.0, 20.0];
const POINT: Color32 = crate::widgets::colours::rgb(sim::io::palette::okabe_ito::BLUE);
const FIT: Color32 = crate::widgets::colours::rgb(sim::io::palette::okabe_ito::VERMILLION);

/// One finished gap.
#[derive(Clone, Debug)]
pub struct GapPoint {
    /// The gap between post surfaces, m.
    pub gap: f64,
    /// theta_70, rad, with its bootstrap interval.
    pub theta_70: Estimate,
    /// Trials counted.
    pub used: usize,
    /// Trials run.
    pub run: usize,
    /// Why the others do not count, in words ("4 timed out"); empty if all count.
    pub not_counted: String,
}

/// What the user asked of the sweep.
pub enum SweepAction {
    /// Run these gaps (m), this many trials each, from the current gait and post radius.
    Start { gaps: Vec<f64>, trials: u64 },
    /// Stop the sweep (the gaps done so far stay).
    Stop,
}

/// The sweep's choices and the points so far.
pub struct SweepView {
    chosen: [bool; GAPS_CM.len()],
    trials: u64,
    points: Vec<GapPoint>,
    /// What the points were run with, for their caption.
    label: String,
}

impl Default for SweepView {
    fn default() -> Self {
        Self {
            // The paper's three gaps and the two ends, for a first look at the 1/d law.
            chosen: [true, true, true, true, false, false, true],
            trials: 100,
            points: Vec::new(),
            label: String::new(),
        }
    }
}

impl SweepView {
    /// Forgets the points: a new sweep of `gaps` (m) with `trials` per gap begins, run with
    /// `label`. The view's choices show what runs (a link may have chosen them).
    pub fn begin(&mut self, gaps: &[f64], trials: u64, label: String) {
        self.points.clear();
        self.label = label;
        for (on, g) in self.chosen.iter_mut().zip(GAPS_CM) {
            *on = gaps.iter().any(|d| (d * 100.0 - g).abs() < 1e-9);
        }
        self.trials = trials;
    }

    /// Adds a finished gap.
    pub fn add(&mut self, point: GapPoint) {
        self.points.push(point);
        self.points.sort_by(|a, b| a.gap.total_cmp(&b.gap));
    }

    /// The gaps chosen, m.
    pub fn gaps(&self) -> Vec<f64> {
        self.chosen
            .iter()
            .zip(GAPS_CM)
            .filter(|(on, _)| **on)
            .map(|(_, g)| g / 100.0)
            .collect()
    }

    /// The points so far, by gap.
    pub fn points(&self) -> &[GapPoint] {
        &self.points
    }

    /// The fit through the points so far (two or more).
    pub fn fit(&self) -> Option<InverseGapFit> {
        let points: Vec<(f64, f64)> = self
            .points
            .iter()
            .map(|p| (p.gap, p.theta_70.value))
            .collect();
        InverseGapFit::of(&points)
    }

    /// The window's contents. `running` is the gap being run (m), its running theta_70 (deg)
    /// and its trials done and asked, while a sweep runs.
    pub fn ui(
        &mut self,
        ui: &mut egui::Ui,
        running: Option<(f64, f64, u64, u64)>,
        exports: &mut Vec<Export>,
    ) -> Option<SweepAction> {
        let mut action = None;
        ui.label(
            "theta_70 (the 70th percentile of |theta|) against the gap d between neighbouring \
             posts of a row of five. The paper finds theta_70 = (180/pi) D/d: narrow gaps \
             spread the robot over wider angles.",
        );
        ui.add_enabled_ui(running.is_none(), |ui| {
            ui.horizontal_wrapped(|ui| {
                ui.label("gaps (cm):");
                for (on, g) in self.chosen.iter_mut().zip(GAPS_CM) {
                    ui.checkbox(on, format!("{g}"))
                        .on_hover_text(format!("Run an ensemble at d = {g} cm."));
                }
            });
            ui.add(egui::Slider::new(&mut self.trials, 20..=500).text("trials per gap"))
                .on_hover_text(
                    "Trials in each gap's ensemble. theta_70's interval narrows as 1/sqrt(N).",
                );
        });
        let gaps = self.gaps();
        ui.horizontal(|ui| match running {
            Some(_) => {
                if ui.button("Stop sweep").clicked() {
                    action = Some(SweepAction::Stop);
                }
            }
            None => {
                let button = ui
                    .add_enabled(gaps.len() >= 2, egui::Button::new("Run sweep"))
                    .on_hover_text(
                        "Runs each gap's ensemble in turn with the current gait, ground and post \
                         radius. It replaces the ensemble on the arena.",
                    )
                    .on_disabled_hover_text("Choose two gaps or more: the fit needs them.");
                if button.clicked() {
                    action = Some(SweepAction::Start {
                        gaps: gaps.clone(),
                        trials: self.trials,
                    });
                }
            }
        });
        if let Some((gap, _, done, total)) = running {
            let n = self.points.len() + 1;
            ui.label(format!(
                "Running d = {:.1} cm ({n} of the sweep's gaps): {done}/{total} trials.",
                gap * 100.0
            ));
        }
        self.plot(ui, running, exports);
        action
    }

    /// The chart of theta_70 against the gap, with the fit, and the captions under it.
    fn plot(
        &self,
        ui: &mut egui::Ui,
        running: Option<(f64, f64, u64, u64)>,
        exports: &mut Vec<Export>,
    ) {
        let fit = self.fit();
        // Up to the highest interval (the band runs far higher at narrow gaps).
        let top = self
            .points
            .iter()
            .map(|p| p.theta_70.high.to_degrees())
            .chain(running.map(|r| r.1))
            .fold(10.0, f64::max)
            * 1.15;
        let ink = ui.visuals().strong_text_color();
        let mut keys = vec![Key::solid(
            "theta_70 of a gap, with its 95 % interval",
            POINT,
        )];
        if fit.is_some() {
            keys.push(Key::solid("fit (180/pi) D/d", FIT));
            keys.push(Key::dashed("95 % prediction band", FIT.gamma_multiply(0.7)));
        }
        if running.is_some() {
            keys.push(Key::solid("the gap being run, so far (hollow)", ink));
        }
        let points = &self.points;
        Chart::new("theta_70_vs_gap", "gap d (cm)", "theta_70 (degrees)")
            .height(200.0)
            .keys(keys)
            .show(
                ui,
                exports,
                || self.table(),
                |plot| {
                    plot.include_x(0.0)
                        .include_x(22.0)
                        .include_y(0.0)
                        .include_y(top)
                        .label_formatter(move |at| gap_reading(points, at))
                },
                |plot| {
                    if let Some(fit) = &fit {
                        draw_fit(plot, fit, top);
                    }
                    self.draw_points(plot);
                    draw_running(plot, running, ink);
                },
            );
        self.captions(ui, fit.as_ref());
    }

    /// The points, for the CSV.
    fn table(&self) -> Table {
        let mut table = Table::new(&[
            "gap_cm",
            "theta_70_deg",
            "low_deg",
            "high_deg",
            "trials",
            "trials_run",
        ]);
        for p in &self.points {
            let t = &p.theta_70;
            table.row(&[
                p.gap * 100.0,
                t.value.to_degrees(),
                t.low.to_degrees(),
                t.high.to_degrees(),
                p.used as f64,
                p.run as f64,
            ]);
        }
        table
    }

    /// Draws the finished gaps' theta_70, each with its bootstrap interval.
    fn draw_points(&self, plot: &mut PlotUi<'_>) {
        for p in &self.points {
            let (x, t) = (p.gap * 100.0, &p.theta_70);
            plot.line(
                Line::new(
                    "95 % bootstrap interval",
                    vec![[x, t.low.to_degrees()], [x, t.high.to_degrees()]],
                )
                // The point reads its interval.
                .allow_hover(false)
                .color(POINT)
                .width(1.5),
            );
        }
        let done: Vec<[f64; 2]> = self
            .points
            .iter()
            .map(|p| [p.gap * 100.0, p.theta_70.value.to_degrees()])
            .collect();
        plot.points(Points::new("theta_70", done).color(POINT).radius(4.0));
    }

    /// Says what the fit gives (or why there is none yet), then each gap's theta_70.
    fn captions(&self, ui: &mut egui::Ui, fit: Option<&InverseGapFit>) {
        match (fit, self.points.len()) {
            (Some(fit), n) => {
                ui.label(format!(
                    "D = {:.2} cm [{:.2}, {:.2}] (95 %), from {n} gaps; residual {:.1}°. {}",
                    fit.d * 100.0,
                    fit.d_interval.0 * 100.0,
                    fit.d_interval.1 * 100.0,
                    fit.residual_sd.to_degrees(),
                    self.label
                ));
            }
            (None, 1) => {
                ui.weak("One gap done: the fit appears with the second.");
            }
            (None, _) => {
                ui.weak("No gaps done yet.");
            }
        }
        for p in &self.points {
            ui.weak(format!(
                "d = {:.1} cm: theta_70 = {:.1}° [{:.1}, {:.1}], {}",
                p.gap * 100.0,
                p.theta_70.value.to_degrees(),
                p.theta_70.low.to_degrees(),
                p.theta_70.high.to_degrees(),
                counted(p)
            ));
        }
    }
}

/// How many of a gap's trials count, and why the others do not: "16 of 20 trials (4 timed
/// out)".
fn counted(p: &GapPoint) -> String {
    if p.used == p.run {
        format!("{} trials", p.used)
    } else {
        format!("{} of {} trials ({})", p.used, p.run, p.not_counted)
    }
}

/// One of the fit's curves over the chart's gaps, degrees, `pick` choosing the prediction or
/// an edge of its band; kept below `top`.
fn fit_curve(fit: &InverseGapFit, top: f64, pick: fn((f64, f64, f64)) -> f64) -> Vec<[f64; 2]> {
    (0..=80)
        .map(|k| 2.0 + 20.0 * f64::from(k) / 80.0)
        .map(|cm| [cm, pick(fit.predict(cm / 100.0)).to_degrees()])
        // Kept to the chart, so that the chart's bounds follow the points.
        .filter(|p| (0.0..=top).contains(&p[1]))
        .collect()
}

/// What the hovered point says: a finished gap's theta_70 with its interval and trials, or
/// any other point's series and value.
fn gap_reading(points: &[GapPoint], at: &HoverPosition<'_>) -> Option<String> {
    let (plot_name, position, index) = crate::widgets::chart::nearest(at)?;
    match points.get(index).filter(|_| plot_name == "theta_70") {
        Some(p) => {
            let t = &p.theta_70;
            Some(format!(
                "gap d = {:.2} cm\ntheta_70 = {:.1}° [{:.1}, {:.1}] (95 %)\n{}",
                p.gap * 100.0,
                t.value.to_degrees(),
                t.low.to_degrees(),
                t.high.to_degrees(),
                counted(p)
            ))
        }
        None => Some(format!(
            "{plot_name}\ngap d = {:.2} cm, {:.1}°",
            position.x, position.y
        )),
    }
}

/// Draws the fit and its 95 % prediction band.
fn draw_fit(plot: &mut PlotUi<'_>, fit: &InverseGapFit, top: f64) {
    plot.line(
        Line::new("(180/pi) D/d", fit_curve(fit, top, |p| p.0))
            .allow_hover(false)
            .color(FIT)
            .width(1.5),
    );
    for band in [fit_curve(fit, top, |p| p.1), fit_curve(fit, top, |p| p.2)] {
        plot.line(
            Line::new("95 % prediction band", band)
                .allow_hover(false)
                .color(FIT.gamma_multiply(0.7))
                .style(LineStyle::dashed_dense()),
        );
    }
}

/// Draws the gap being run as a hollow point at its running theta_70, once it has trials.
fn draw_running(plot: &mut PlotUi<'_>, running: Option<(f64, f64, u64, u64)>, ink: Color32) {
    if let Some((gap, theta, done, _)) = running
        && done > 0
    {
        plot.points(
            Points::new("the gap being run, so far", vec![[gap * 100.0, theta]])
                .filled(false)
                .color(ink)
                .radius(5.0),
        );
    }
}
