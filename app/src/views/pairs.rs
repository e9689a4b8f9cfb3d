//! The *Robots* window's pair ensemble: many trials of the pair at its crossing angle, run by
//! the background workers, with their map of head paths lit as trials finish, what touched
//! first, and per robot theta_70 (with its 95 % interval), whether the meeting turned it away
//! from the other robot or toward it, and how long its head stayed on the other robot.

use crate::live::pairs::LivePairs;
use sim::Estimate;
use sim::experiment::pair_stats::PairStatistics;

/// Where the section's run button was drawn, for the status hook.
pub const RUN_BUTTON: &str = "robots pair ensemble";

/// What the section asks of the lab.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Ask {
    /// Run the pair ensemble of the window's crossing angle.
    Run,
    /// Stop it.
    Stop,
}

/// The map's texture, and the ensemble revision it shows.
#[derive(Default)]
pub struct PairMap {
    shown: Option<(u64, usize, egui::TextureHandle)>,
}

/// The section: the run button (`trials` trials, seed `seed`, as the set-up's controls say),
/// and the ensemble's progress and figures if one has run (its map is drawn under the live
/// pair, [`PairMap::texture`]).
pub fn section(
    ui: &mut egui::Ui,
    (pairs, trials, seed): (Option<&LivePairs>, u64, u64),
) -> Option<Ask> {
    ui.separator();
    ui.strong("Pair ensemble");
    let running = pairs.is_some_and(|p| !p.finished());
    let button = if running {
        ui.button("Stop the pair ensemble")
    } else {
        ui.button(format!("Run {trials} pair trials (seed {seed})"))
            .on_hover_text(
                "The trials and the seed are the set-up's (the controls on the left). Each \
                 trial spreads both robots' starts over one undulation and their gait phases \
                 over a period.",
            )
    };
    crate::widgets::noted::note(ui.ctx(), RUN_BUTTON, button.rect);
    let ask = button
        .clicked()
        .then_some(if running { Ask::Stop } else { Ask::Run });
    let Some(pairs) = pairs else {
        ui.weak("The map of both heads' paths builds up under the pair as trials finish.");
        return ask;
    };
    let setup = pairs.setup();
    let other = setup.other.as_ref().filter(|_| setup.beta == 0.0);
    ui.label(match other {
        Some(o) => format!(
            "Overtaking, robot 1 at {:.2} Hz against robot 0's {:.2} Hz:",
            o.gait.frequency, setup.physics.gait.frequency
        ),
        None => format!("Crossing at {:.0}°:", setup.beta.to_degrees()),
    });
    crate::widgets::progress::trials_bar(
        ui,
        (pairs.done(), pairs.total()),
        pairs.rate(),
        ("pair trials", 1),
    );
    if let Some((index, why)) = pairs.failed().first() {
        ui.colored_label(
            ui.visuals().error_fg_color,
            format!(
                "{} trial(s) stopped on an error; the first, trial {index}: {why}",
                pairs.failed().len()
            ),
        );
    }
    if let Some(statistics) = pairs.statistics() {
        figures(ui, statistics);
    }
    let g = pairs.setup().grid();
    let (side, pixel) = (g.nx as f64 * g.pixel, g.pixel * 100.0);
    let n = pairs.records().len();
    ui.weak(match other {
        Some(_) => format!(
            "Under the pair: both heads' paths in {n} trials, over the whole overtaking, \
             {side:.1} m square ({pixel:.1} cm pixels)."
        ),
        None => format!(
            "Under the pair: both heads' paths in {n} trials, over {side:.1} m about the \
             crossing ({pixel:.0} cm pixels), at {:.0}°.",
            pairs.setup().beta.to_degrees()
        ),
    });
    ask
}

/// An estimate in degrees with its interval, or a dash.
fn degrees(e: Option<&Estimate>) -> String {
    e.map_or("–".into(), |e| {
        format!(
            "{:.1}° [{:.1}, {:.1}]",
            e.value.to_degrees(),
            e.low.to_degrees(),
            e.high.to_degrees()
        )
    })
}

/// The statistics: what touched first, and each robot's figures.
fn figures(ui: &mut egui::Ui, s: &PairStatistics) {
    let f = &s.first;
    ui.label(format!(
        "{} met and parted of {}; {} still touching at the end. First touch: head on head {}, \
         head on body {}, body on body {}, none {}.",
        s.met,
        s.trials,
        s.still_touching,
        f.head_on_head,
        f.head_zero_on_body + f.head_one_on_body,
        f.body_on_body,
        f.none
    ));
    egui::Grid::new("pair figures")
        .striped(true)
        .show(ui, |ui| {
            ui.strong("robot");
            ui.strong("θ70 (95 % interval)");
            ui.strong("mean θ away");
            ui.strong("τmax,70 head");
            ui.end_row();
            for (k, r) in s.robots.iter().enumerate() {
                ui.label(k.to_string());
                ui.label(degrees(r.theta_70.as_ref()));
                ui.label(degrees(r.away.as_ref()))
                    .on_hover_text("Positive: turned away from the other robot (repelled).");
                ui.label(r.tau_max_70.map_or("–".into(), |t| {
                    format!("{:.2} s [{:.2}, {:.2}]", t.value, t.low, t.high)
                }));
                ui.end_row();
            }
        });
}

impl PairMap {
    /// The texture of `pairs`' map of head paths (per pixel, the fraction of trials in which
    /// either head crossed it, over its set-up's grid), made again when trials have come in; none
    /// before the first.
    pub fn texture(&mut self, ctx: &egui::Context, pairs: &LivePairs) -> Option<egui::TextureId> {
        let n = pairs.records().len();
        if n == 0 {
            return None;
        }
        let stale = self
            .shown
            .as_ref()
            .is_none_or(|(revision, trials, _)| *revision != pairs.revision || *trials != n);
        if stale {
            let p: Vec<f64> = pairs
                .counts()
                .iter()
                .map(|&c| f64::from(c) / n as f64)
                .collect();
            let image = crate::arena::map_image_of(pairs.setup().grid(), &p).image;
            let texture = match self.shown.take() {
                Some((_, _, mut texture)) => {
                    texture.set(image, egui::TextureOptions::NEAREST);
                    texture
                }
                None => ctx.load_texture("pair map", image, egui::TextureOptions::NEAREST),
            };
            self.shown = Some((pairs.revision, n, texture));
        }
        self.shown.as_ref().map(|(_, _, t)| t.id())
    }
}
