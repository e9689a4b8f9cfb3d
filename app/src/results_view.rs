//! The results as they build up (SPEC §6): the theta distribution split by the side hit, with
//! the paper's placement noise on request, theta_70 with its bootstrap interval, the class
//! fractions, |theta| against omega tau_max with its fit, and the tau_max distribution.

use crate::colours::rgb;
use egui::{Color32, Pos2, Rect, Sense, Stroke, Vec2};
use sim::experiment::trial::{Interaction, Setup};
use sim::io::palette::okabe_ito;
use sim::{Ensemble, Histogram, Statistics};
use web_time::{Duration, Instant};

/// The statistics' bootstrap is not free: recompute at most this often while trials arrive.
const REFRESH: Duration = Duration::from_millis(1500);
const LEFT: Color32 = rgb(okabe_ito::BLUE);
const RIGHT: Color32 = rgb(okabe_ito::VERMILLION);
const BODY: Color32 = rgb(okabe_ito::GREEN);
const NOISE: Color32 = rgb(okabe_ito::ORANGE);

const REFERENCE: Color32 = Color32::from_rgb(128, 128, 128);

/// A pinned run: what it was, its theta histogram and theta_70.
struct Reference {
    label: String,
    theta_all: Histogram,
    trials: usize,
    theta_70: Option<sim::stats::Estimate>,
}

/// The view, with statistics cached for the trials they were computed from.
#[derive(Default)]
pub struct ResultsView {
    cached: Option<(usize, Instant, Statistics, Option<Histogram>)>,
    noise: bool,
    reference: Option<Reference>,
    /// The theta bin last clicked and how many of its trials have been picked, so that each
    /// click on a bin replays the next of its trials.
    picked_bin: Option<(usize, usize)>,
}

/// A short description of a set-up, for the pinned reference's label.
fn describe(setup: &Setup) -> String {
    let posts = match &setup.physics.posts {
        sim::PostLayout::None => "no posts".to_string(),
        sim::PostLayout::Single { .. } => "one post".to_string(),
        sim::PostLayout::Row { count, gap, .. } => {
            format!("{count} posts, d = {:.1} cm", gap * 100.0)
        }
        sim::PostLayout::Custom { posts } => format!("{} custom posts", posts.len()),
        sim::PostLayout::Rows(rows) => format!(
            "{} rows of {}, d = {:.1} cm",
            rows.rows,
            rows.count,
            rows.gap * 100.0
        ),
        sim::PostLayout::Lattice(lattice) => format!(
            "{} x {} lattice, d = {:.1} cm",
            lattice.rows,
            lattice.columns,
            lattice.gap * 100.0
        ),
        sim::PostLayout::Random(_) => "a random field".to_string(),
    };
    format!(
        "{posts}, zeta_max = {:.2} rad, f = {} Hz",
        setup.physics.gait.amplitude, setup.physics.gait.frequency
    )
}

/// Axes and a plot area of `size`; returns the painter, the area, a data-to-screen map for
/// the ranges `x` and `y`, and the response (the area can be clicked).
pub(crate) fn axes(
    ui: &mut egui::Ui,
    size: Vec2,
    x: (f64, f64),
    y: (f64, f64),
    labels: (&str, &str),
) -> (
    egui::Painter,
    Rect,
    impl Fn(f64, f64) -> Pos2 + use<>,
    egui::Response,
) {
    let (response, painter) = ui.allocate_painter(size, Sense::click());
    let plot = Rect::from_min_max(
        response.rect.min + Vec2::new(36.0, 4.0),
        response.rect.max - Vec2::new(6.0, 28.0),
    );
    let visuals = ui.visuals();
    painter.rect_filled(plot, 0.0, visuals.extreme_bg_color);
    let text = visuals.text_color();
    let font = egui::FontId::proportional(11.0);
    let to = move |a: f64, b: f64| {
        Pos2::new(
            plot.left() + ((a - x.0) / (x.1 - x.0)) as f32 * plot.width(),
            plot.bottom() - ((b - y.0) / (y.1 - y.0).max(1e-12)) as f32 * plot.height(),
        )
    };
    for (value, align, at) in [
        (x.0, egui::Align2::LEFT_TOP, plot.left_bottom()),
        (x.1, egui::Align2::RIGHT_TOP, plot.right_bottom()),
    ] {
        painter.text(
            at + Vec2::new(0.0, 2.0),
            align,
            trim(value),
            font.clone(),
            text,
        );
    }
    painter.text(
        plot.left_top() - Vec2::new(4.0, 0.0),
        egui::Align2::RIGHT_TOP,
        trim(y.1),
        font.clone(),
        text,
    );
    painter.text(
        plot.left_bottom() - Vec2::new(4.0, 0.0),
        egui::Align2::RIGHT_BOTTOM,
        trim(y.0),
        font.clone(),
        text,
    );
    painter.text(
        Pos2::new(plot.center().x, response.rect.bottom()),
        egui::Align2::CENTER_BOTTOM,
        labels.0,
        font.clone(),
        text,
    );
    painter.text(
        plot.left_top() + Vec2::new(4.0, 2.0),
        egui::Align2::LEFT_TOP,
        labels.1,
        font,
        text,
    );
    (painter, plot, to, response)
}

fn trim(v: f64) -> String {
    let text = format!("{v:.1}");
    text.trim_end_matches(".0").to_string()
}

/// A histogram as a step line, counts scaled by `scale`.
fn steps(h: &Histogram, to: &impl Fn(f64, f64) -> Pos2, deg: bool, scale: f64) -> Vec<Pos2> {
    let x = |e: f64| if deg { e.to_degrees() } else { e };
    let mut points = Vec::new();
    for (edge, count) in h.edges.windows(2).zip(&h.counts) {
        points.push(to(x(edge[0]), count * scale));
        points.push(to(x(edge[1]), count * scale));
    }
    points
}

impl ResultsView {
    /// How many trials the statistics shown count, once shown.
    pub fn used(&self) -> Option<usize> {
        self.cached.as_ref().map(|c| c.2.used)
    }

    /// Shows the results of `ensemble`; returns the trial picked by a click on a theta bin.
    pub fn ui(
        &mut self,
        ui: &mut egui::Ui,
        setup: &Setup,
        ensemble: &Ensemble,
        done: bool,
    ) -> Option<u64> {
        let omega = setup.physics.gait.omega();
        let stale = self
            .cached
            .as_ref()
            .is_none_or(|(n, at, ..)| *n != ensemble.len() && (done || at.elapsed() >= REFRESH));
        if stale {
            let stats = ensemble.statistics(omega, 1);
            let noisy = self.noise.then(|| {
                let used: Vec<f64> = ensemble.used().map(|t| t.theta).collect();
                let mut stream = sim::stats::Stream::new(0x5eed);
                let deg = std::f64::consts::PI / 180.0;
                sim::experiment::statistics::noisy_theta_histogram(
                    &used,
                    200,
                    &mut stream,
                    -60.0 * deg,
                    60.0 * deg,
                    60,
                )
            });
            self.cached = Some((ensemble.len(), Instant::now(), stats, noisy));
        }
        let Some((_, _, stats, noisy)) = &self.cached else {
            return None;
        };
        let mut recompute = false;
        if stats.used == 0 {
            ui.label("No trials counted yet.");
            return None;
        }
        if let Some(t) = &stats.theta_70 {
            ui.label(format!(
                "theta_70 = {:.1}° [{:.1}, {:.1}] (95 % bootstrap interval), over {} trials",
                t.value.to_degrees(),
                t.low.to_degrees(),
                t.high.to_degrees(),
                stats.used
            ));
        }
        let share = |n: usize| 100.0 * n as f64 / stats.used.max(1) as f64;
        ui.label(format!(
            "No contact {:.0} %; head {:.0} % ({} of {} turned toward the side hit: attractive); \
             body only {:.0} % ({} of {} attractive).",
            share(stats.none.trials),
            share(stats.head.trials),
            stats.head.attractive,
            stats.head.trials,
            share(stats.body_only.trials),
            stats.body_only.attractive,
            stats.body_only.trials
        ));
        ui.horizontal(|ui| {
            if ui
                .button("Pin as reference")
                .on_hover_text(
                    "Keep this run's theta distribution and theta_70 to compare later runs with.",
                )
                .clicked()
            {
                self.reference = Some(Reference {
                    label: describe(setup),
                    theta_all: stats.theta_all.clone(),
                    trials: stats.used,
                    theta_70: stats.theta_70,
                });
            }
            if self.reference.is_some() && ui.button("Unpin").clicked() {
                self.reference = None;
            }
        });
        if let Some(r) = &self.reference {
            let t70 = r.theta_70.map_or("n/a".to_string(), |t| {
                format!(
                    "{:.1}° [{:.1}, {:.1}]",
                    t.value.to_degrees(),
                    t.low.to_degrees(),
                    t.high.to_degrees()
                )
            });
            ui.colored_label(
                REFERENCE,
                format!(
                    "Reference ({}, {} trials): theta_70 = {t70}",
                    r.label, r.trials
                ),
            );
        }
        if ui
            .checkbox(&mut self.noise, "with the paper's placement noise")
            .on_hover_text(
                "Each angle jittered by the hand-placed robot's heading error (mean 0.4°, sd \
                 2.4°), averaged over 200 resamples, to compare with experiments.",
            )
            .changed()
        {
            // Recomputed on the next frame.
            recompute = true;
        }
        let width = ui.available_width().clamp(240.0, 520.0);
        let size = Vec2::new(width, 150.0);
        // theta, split by the side hit.
        let top = stats.theta_all.counts.iter().copied().fold(1.0, f64::max);
        let (painter, plot, to, response) = axes(
            ui,
            size,
            (-60.0, 60.0),
            (0.0, top),
            ("theta (degrees)", "trials per 2° bin"),
        );
        for (edge, count) in stats
            .theta_all
            .edges
            .windows(2)
            .zip(&stats.theta_all.counts)
        {
            let r = Rect::from_two_pos(
                to(edge[0].to_degrees(), 0.0),
                to(edge[1].to_degrees(), *count),
            );
            painter.rect_filled(r, 0.0, Color32::from_gray(150).gamma_multiply(0.6));
        }
        for (h, colour) in [
            (&stats.theta_head_left, LEFT),
            (&stats.theta_head_right, RIGHT),
            (&stats.theta_body_only, BODY),
        ] {
            painter.line(steps(h, &to, true, 1.0), Stroke::new(1.5, colour));
        }
        if let Some(h) = noisy {
            painter.line(steps(h, &to, true, 1.0), Stroke::new(1.5, NOISE));
        }
        let response = response
            .on_hover_text("Click a bin to replay one of its trials; click again for the next.");
        let mut picked = None;
        if response.clicked()
            && let Some(pos) = response.interact_pointer_pos()
        {
            let theta =
                (-60.0 + 120.0 * f64::from((pos.x - plot.left()) / plot.width())).to_radians();
            let edges = &stats.theta_all.edges;
            let bin = edges.windows(2).position(|e| (e[0]..e[1]).contains(&theta));
            if let Some(bin) = bin {
                let inside: Vec<u64> = ensemble
                    .used()
                    .filter(|t| (edges[bin]..edges[bin + 1]).contains(&t.theta))
                    .map(|t| t.index)
                    .collect();
                let k = match self.picked_bin {
                    Some((b, k)) if b == bin => k + 1,
                    _ => 0,
                };
                self.picked_bin = Some((bin, k));
                if !inside.is_empty() {
                    picked = Some(inside[k % inside.len()]);
                }
            }
        }
        if let Some(r) = &self.reference {
            // Scaled to this run's number of trials, so the shapes compare.
            let scale = stats.used as f64 / r.trials.max(1) as f64;
            let line = steps(&r.theta_all, &to, true, scale);
            painter.extend(egui::Shape::dashed_line(
                &line,
                Stroke::new(1.5, REFERENCE),
                5.0,
                3.0,
            ));
        }
        ui.horizontal_wrapped(|ui| {
            ui.colored_label(Color32::from_gray(150), "grey bars: all");
            ui.colored_label(LEFT, "— head, left side");
            ui.colored_label(RIGHT, "— head, right side");
            ui.colored_label(BODY, "— body only");
            if self.noise {
                ui.colored_label(NOISE, "— all, with placement noise");
            }
            if self.reference.is_some() {
                ui.colored_label(REFERENCE, "- - reference (scaled to this run)");
            }
        });
        // |theta| against omega tau_max, with the fit.
        let head: Vec<(f64, f64)> = ensemble
            .used()
            .filter(|t| t.interaction == Interaction::Head)
            .map(|t| (omega * t.tau_max, t.theta.abs().to_degrees()))
            .collect();
        let xmax = head.iter().map(|p| p.0).fold(1.0, f64::max);
        let ymax = head.iter().map(|p| p.1).fold(5.0, f64::max);
        let (painter, _, to, _) = axes(
            ui,
            size,
            (0.0, xmax),
            (0.0, ymax),
            ("omega tau_max (rad)", "|theta| (degrees), head trials"),
        );
        for &(x, y) in &head {
            painter.circle_filled(to(x, y), 2.0, RIGHT);
        }
        if let Some(fit) = &stats.theta_vs_omega_tau {
            let line = |x: f64| (fit.intercept + fit.slope * x).to_degrees();
            painter.line_segment(
                [to(0.0, line(0.0)), to(xmax, line(xmax))],
                Stroke::new(1.5, ui.visuals().strong_text_color()),
            );
            ui.label(format!(
                "Fit: |theta| = {:.1}° + {:.1}° per rad of omega tau (r = {:.2}, {} trials): the \
                 longer the head is held, the more the robot turns.",
                fit.intercept.to_degrees(),
                fit.slope.to_degrees(),
                fit.r,
                fit.n
            ));
        }
        // tau_max.
        let top = stats.tau_max.counts.iter().copied().fold(1.0, f64::max);
        let (painter, _, to, _) = axes(
            ui,
            size,
            (0.0, 5.0),
            (0.0, top),
            ("tau_max (s)", "head trials per 0.1 s bin"),
        );
        for (edge, count) in stats.tau_max.edges.windows(2).zip(&stats.tau_max.counts) {
            let r = Rect::from_two_pos(to(edge[0], 0.0), to(edge[1], *count));
            painter.rect_filled(r, 0.0, RIGHT.gamma_multiply(0.7));
        }
        if let Some(t) = &stats.tau_max_70 {
            ui.label(format!(
                "tau_max,70 = {:.2} s [{:.2}, {:.2}]",
                t.value, t.low, t.high
            ));
        }
        if recompute {
            self.cached = None;
            ui.ctx().request_repaint();
        }
        picked
    }
}
