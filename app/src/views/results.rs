//! The results as they build up (docs/measurements.md): the theta distribution split by the side hit, with
//! the paper's placement noise on request, theta_70 with its bootstrap interval, the class
//! fractions, |theta| against omega tau_max with its fit, and the tau_max distribution.

use crate::widgets::chart::{BarReading, Chart, Export, Key, Table};
use crate::widgets::colours::rgb;
use egui::Color32;
use egui_plot::{Bar, BarChart, HoverPosition, Line, LineStyle, PlotItem as _, PlotPoints, Points};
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
const ALL: Color32 = Color32::from_gray(150);
const FIT: Color32 = rgb(okabe_ito::PURPLE);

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
        sim::PostLayout::Obstacles { obstacles } => format!("{} obstacles", obstacles.len()),
    };
    format!(
        "{posts}, zeta_max = {:.2} rad, f = {} Hz",
        setup.physics.gait.amplitude, setup.physics.gait.frequency
    )
}

/// A histogram's bins as bars, `x` mapping the bin edges to the chart's axis.
fn bars(h: &Histogram, x: impl Fn(f64) -> f64, colour: Color32) -> Vec<Bar> {
    h.edges
        .windows(2)
        .zip(&h.counts)
        .map(|(edge, count)| {
            let (a, b) = (x(edge[0]), x(edge[1]));
            Bar::new((a + b) / 2.0, *count).width(b - a).fill(colour)
        })
        .collect()
}

/// A histogram as a step line in degrees, counts scaled by `scale`.
fn steps(h: &Histogram, scale: f64) -> PlotPoints<'static> {
    let mut points = Vec::new();
    for (edge, count) in h.edges.windows(2).zip(&h.counts) {
        points.push([edge[0].to_degrees(), count * scale]);
        points.push([edge[1].to_degrees(), count * scale]);
    }
    PlotPoints::from(points)
}

/// Reads a bar as its bin and its count, `unit` after the bin's edges.
fn bin_reading(unit: &'static str, decimals: usize) -> Box<BarReading> {
    Box::new(move |bar, chart| {
        let half = bar.bar_width / 2.0;
        format!(
            "{}\n{:.decimals$} to {:.decimals$} {unit}: {} trials",
            chart.name(),
            bar.argument - half,
            bar.argument + half,
            bar.value
        )
    })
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
        (setup, ensemble): (&Setup, &Ensemble),
        done: bool,
        exports: &mut Vec<Export>,
    ) -> Option<u64> {
        let omega = setup.physics.gait.omega();
        self.refresh(ensemble, omega, done);
        let Some((_, _, stats, noisy)) = &self.cached else {
            return None;
        };
        if stats.used == 0 {
            ui.label("No trials counted yet.");
            return None;
        }
        summary_labels(ui, stats);
        pin_buttons(ui, &mut self.reference, setup, stats);
        reference_label(ui, self.reference.as_ref());
        let recompute = noise_checkbox(ui, &mut self.noise);
        let picked = theta_chart(
            ui,
            ensemble,
            (stats, noisy.as_ref()),
            (self.reference.as_ref(), &mut self.picked_bin),
            exports,
        );
        turn_chart(ui, ensemble, omega, stats, exports);
        tau_chart(ui, stats, exports);
        if recompute {
            self.cached = None;
            ui.ctx().request_repaint();
        }
        picked
    }

    /// Recomputes the cached statistics (and the noisy histogram, when asked for) if trials
    /// have arrived since, at most every `REFRESH` until the run is `done`.
    fn refresh(&mut self, ensemble: &Ensemble, omega: f64, done: bool) {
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
    }
}

/// Shows theta_70 with its interval, and the class fractions.
fn summary_labels(ui: &mut egui::Ui, stats: &Statistics) {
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
}

/// Shows the buttons that pin this run as the reference and unpin it.
fn pin_buttons(
    ui: &mut egui::Ui,
    reference: &mut Option<Reference>,
    setup: &Setup,
    stats: &Statistics,
) {
    ui.horizontal(|ui| {
        if ui
            .button("Pin as reference")
            .on_hover_text(
                "Keep this run's theta distribution and theta_70 to compare later runs with.",
            )
            .clicked()
        {
            *reference = Some(Reference {
                label: describe(setup),
                theta_all: stats.theta_all.clone(),
                trials: stats.used,
                theta_70: stats.theta_70,
            });
        }
        if reference.is_some() && ui.button("Unpin").clicked() {
            *reference = None;
        }
    });
}

/// Shows what the pinned reference was and its theta_70, when one is pinned.
fn reference_label(ui: &mut egui::Ui, reference: Option<&Reference>) {
    if let Some(r) = reference {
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
}

/// Shows the placement noise's checkbox; returns whether it changed, so that the statistics
/// are recomputed.
fn noise_checkbox(ui: &mut egui::Ui, noise: &mut bool) -> bool {
    let mut recompute = false;
    if ui
        .checkbox(noise, "with the paper's placement noise")
        .on_hover_text(
            "Each angle jittered by the hand-placed robot's heading error (mean 0.4°, sd \
             2.4°), averaged over 200 resamples, to compare with experiments.",
        )
        .changed()
    {
        // Recomputed on the next frame.
        recompute = true;
    }
    recompute
}

/// The chart of |theta| against omega tau_max over the head trials, with the fit and its
/// description.
fn turn_chart(
    ui: &mut egui::Ui,
    ensemble: &Ensemble,
    omega: f64,
    stats: &Statistics,
    exports: &mut Vec<Export>,
) {
    // |theta| against omega tau_max, with the fit.
    let head: Vec<(u64, f64, f64)> = ensemble
        .used()
        .filter(|t| t.interaction == Interaction::Head)
        .map(|t| (t.index, omega * t.tau_max, t.theta.abs().to_degrees()))
        .collect();
    let fit = stats.theta_vs_omega_tau;
    let xmax = head.iter().map(|p| p.1).fold(1.0, f64::max);
    let mut keys = vec![Key::solid("head trials", RIGHT)];
    keys.extend(fit.map(|_| Key::solid("fit", FIT)));
    Chart::new(
        "turn_vs_contact",
        "omega tau_max (rad)",
        "|theta| (degrees)",
    )
    .keys(keys)
    .show(
        ui,
        exports,
        || {
            let mut table = Table::new(&["trial", "omega_tau_max_rad", "abs_theta_deg"]);
            for &(index, x, y) in &head {
                table.row(&[index as f64, x, y]);
            }
            table
        },
        |plot| {
            plot.include_x(0.0)
                .include_y(0.0)
                .label_formatter(|at| turn_reading(&head, at))
        },
        |plot| {
            let points: Vec<[f64; 2]> = head.iter().map(|p| [p.1, p.2]).collect();
            plot.points(Points::new("head trials", points).color(RIGHT).radius(2.0));
            if let Some(fit) = &fit {
                let line = |x: f64| (fit.intercept + fit.slope * x).to_degrees();
                plot.line(
                    Line::new("fit", vec![[0.0, line(0.0)], [xmax, line(xmax)]])
                        // Its two ends are no reading: the fit is written under the chart.
                        .allow_hover(false)
                        .color(FIT)
                        .width(1.5),
                );
            }
        },
    );
    if let Some(fit) = &fit {
        ui.label(format!(
            "Fit: |theta| = {:.1}° + {:.1}° per rad of omega tau (r = {:.2}, {} trials): the \
             longer the head is held, the more the robot turns.",
            fit.intercept.to_degrees(),
            fit.slope.to_degrees(),
            fit.r,
            fit.n
        ));
    }
}

/// What the hovered point of the turn chart says: a head trial's number, contact and turn,
/// or a point of the fit.
fn turn_reading(head: &[(u64, f64, f64)], at: &HoverPosition<'_>) -> Option<String> {
    let (plot_name, position, index) = crate::widgets::chart::nearest(at)?;
    let trial = head
        .get(index)
        .filter(|_| plot_name == "head trials")
        .map(|p| p.0);
    Some(format!(
        "{}\nomega tau_max = {:.2} rad\n|theta| = {:.1}°",
        trial.map_or_else(|| plot_name.to_owned(), |t| format!("trial {t}")),
        position.x,
        position.y
    ))
}

/// The tau_max histogram over the head trials, with tau_max,70.
fn tau_chart(ui: &mut egui::Ui, stats: &Statistics, exports: &mut Vec<Export>) {
    // tau_max.
    let tau = &stats.tau_max;
    Chart::new("tau_max", "tau_max (s)", "head trials per 0.1 s bin").show(
        ui,
        exports,
        || {
            let mut table = Table::new(&["tau_low_s", "tau_high_s", "head_trials"]);
            for (edge, count) in tau.edges.windows(2).zip(&tau.counts) {
                table.row(&[edge[0], edge[1], *count]);
            }
            table
        },
        |plot| plot.include_x(0.0).include_y(0.0),
        |plot| {
            plot.bar_chart(
                BarChart::new("head trials", bars(tau, |t| t, RIGHT.gamma_multiply(0.7)))
                    .color(RIGHT)
                    .element_formatter(bin_reading("s", 1)),
            );
        },
    );
    if let Some(t) = &stats.tau_max_70 {
        ui.label(format!(
            "tau_max,70 = {:.2} s [{:.2}, {:.2}]",
            t.value, t.low, t.high
        ));
    }
}

/// The theta histogram, split by the side hit, with the placement noise and the pinned
/// reference when shown. Returns the trial picked by a click on a bin.
fn theta_chart(
    ui: &mut egui::Ui,
    ensemble: &Ensemble,
    (stats, noisy): (&Statistics, Option<&Histogram>),
    (reference, picked_bin): (Option<&Reference>, &mut Option<(usize, usize)>),
    exports: &mut Vec<Export>,
) -> Option<u64> {
    let reference = reference.map(|r| {
        // Scaled to this run's number of trials, so the shapes compare.
        (&r.theta_all, stats.used as f64 / r.trials.max(1) as f64)
    });
    // Each split: its CSV column, its legend entry, its histogram and its colour.
    let series = [
        ("head_left", "head, left side", &stats.theta_head_left, LEFT),
        (
            "head_right",
            "head, right side",
            &stats.theta_head_right,
            RIGHT,
        ),
        ("body_only", "body only", &stats.theta_body_only, BODY),
    ];
    let shown = Chart::new("theta", "theta (degrees)", "trials per 2° bin")
        .keys(theta_keys(&series, noisy.is_some(), reference.is_some()))
        .hint("Click a bin to replay one of its trials; click again for the next.")
        .show(
            ui,
            exports,
            || {
                let mut columns = vec!["theta_low_deg", "theta_high_deg", "all"];
                columns.extend(series.iter().map(|s| s.0));
                columns.extend(noisy.map(|_| "all_with_placement_noise"));
                columns.extend(reference.map(|_| "reference_scaled"));
                let mut table = Table::new(&columns);
                let all = &stats.theta_all;
                for (k, edge) in all.edges.windows(2).enumerate() {
                    let mut row = vec![edge[0].to_degrees(), edge[1].to_degrees(), all.counts[k]];
                    row.extend(series.iter().map(|s| s.2.counts[k]));
                    row.extend(noisy.map(|h| h.counts[k]));
                    row.extend(reference.map(|(h, scale)| h.counts[k] * scale));
                    table.row(&row);
                }
                table
            },
            |plot| plot.include_x(-60.0).include_x(60.0).include_y(0.0),
            |plot| {
                plot.bar_chart(
                    BarChart::new(
                        "all",
                        bars(&stats.theta_all, f64::to_degrees, ALL.gamma_multiply(0.6)),
                    )
                    .color(ALL)
                    .element_formatter(bin_reading("°", 0)),
                );
                for (_, name, h, colour) in series {
                    plot.line(Line::new(name, steps(h, 1.0)).color(colour).width(1.5));
                }
                if let Some(h) = noisy {
                    plot.line(
                        Line::new("all, with placement noise", steps(h, 1.0))
                            .color(NOISE)
                            .width(1.5),
                    );
                }
                if let Some((h, scale)) = reference {
                    plot.line(
                        Line::new("reference (scaled to this run)", steps(h, scale))
                            .color(REFERENCE)
                            .width(1.5)
                            .style(LineStyle::dashed_loose()),
                    );
                }
                plot.response()
                    .clicked()
                    .then(|| plot.pointer_coordinate())
                    .flatten()
            },
        );
    pick_in_bin(ensemble, stats, shown.inner?.x.to_radians(), picked_bin)
}

/// The theta chart's key: the bars, each split, and the noise and reference if drawn.
fn theta_keys(
    series: &[(&str, &str, &Histogram, Color32)],
    noisy: bool,
    reference: bool,
) -> Vec<Key> {
    let mut keys = vec![Key::solid("all (bars)", ALL)];
    keys.extend(series.iter().map(|s| Key::solid(s.1, s.3)));
    keys.extend(noisy.then(|| Key::solid("all, with placement noise", NOISE)));
    keys.extend(reference.then(|| Key::dashed("reference (scaled to this run)", REFERENCE)));
    keys
}

/// The trial to replay for a click at `theta` (radians): the next of the trials in the theta
/// bin clicked, counting on from the last pick when the same bin is clicked again.
fn pick_in_bin(
    ensemble: &Ensemble,
    stats: &Statistics,
    theta: f64,
    picked_bin: &mut Option<(usize, usize)>,
) -> Option<u64> {
    let edges = &stats.theta_all.edges;
    let bin = edges
        .windows(2)
        .position(|e| (e[0]..e[1]).contains(&theta))?;
    let inside: Vec<u64> = ensemble
        .used()
        .filter(|t| (edges[bin]..edges[bin + 1]).contains(&t.theta))
        .map(|t| t.index)
        .collect();
    let k = match *picked_bin {
        Some((b, k)) if b == bin => k + 1,
        _ => 0,
    };
    *picked_bin = Some((bin, k));
    (!inside.is_empty()).then(|| inside[k % inside.len()])
}
