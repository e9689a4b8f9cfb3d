//! The *Design* window: search for the layout of posts that steers, sorts, collimates or gates
//! the robots that cross it. Pick what it is for and how big a search; each generation's
//! candidates run in the background workers, and the curve of their scores and the best
//! layout so far build up here. Once the search has picked a layout, *Verify on fresh trials*
//! runs it and the baselines (no posts, one post, a row, a lattice) on trials the search never
//! used, with the map of the design's head paths (`docs/design.md`).

use super::design_plots::{curve, layout_plot};
use super::design_settings::{
    DEPTHS, MOST_FRESH, MOST_GENERATIONS, MOST_POPULATION, MOST_POSTS, MOST_TRIALS, WIDTHS,
};
pub use super::design_settings::{Goal, Settings};
use crate::live::design::{LiveDesign, Phase};
use crate::widgets::chart::Export;
use sim::world::Post;

/// Where the window's search button was drawn, for the status hook.
pub const SEARCH_BUTTON: &str = "design search";
/// Where its verify button was drawn.
pub const VERIFY_BUTTON: &str = "design verify";
/// Where its choice of goal was drawn.
pub const GOAL_CHOICE: &str = "design goal";

/// What the window asks of the lab.
#[derive(Clone, Debug, PartialEq)]
pub enum DesignAsk {
    /// Search with these settings (in place of any run).
    Search(Settings),
    /// Stop the search.
    Stop,
    /// Verify the picked layout on fresh trials.
    Verify,
    /// Put these posts (the diffuser's and the design's) in the lab's set-up.
    UseLayout(Vec<Post>),
}

/// The window's own state: its settings, and its map's texture.
#[derive(Default)]
pub struct DesignView {
    /// The settings the next search runs with.
    pub settings: Settings,
    map: Option<(u64, egui::TextureHandle)>,
    /// Search on the next frame (a link asked for it).
    search_pending: bool,
}

impl DesignView {
    /// The window with a link's settings; with `run`, it searches as it opens.
    pub fn from_link(settings: Settings, run: bool) -> Self {
        Self {
            settings,
            search_pending: run,
            ..Self::default()
        }
    }

    /// The link's keys for the window (with the leading `&`).
    pub fn link_keys(&self) -> String {
        format!("&design={}", self.settings.to_link())
    }

    /// Whether it searches once it opens (a link asked for it).
    pub fn searches_on_open(&self) -> bool {
        self.search_pending
    }

    /// The window's content over `live`, the search run or last run. Returns what it asks.
    pub fn ui(
        &mut self,
        ui: &mut egui::Ui,
        live: Option<&LiveDesign>,
        exports: &mut Vec<Export>,
    ) -> Option<DesignAsk> {
        let mut ask =
            std::mem::take(&mut self.search_pending).then_some(DesignAsk::Search(self.settings));
        let running = live.is_some_and(LiveDesign::running);
        ui.add_enabled_ui(!running, |ui| self.settings_ui(ui));
        ui.horizontal(|ui| {
            let button = if running {
                ui.button("Stop the search")
            } else {
                ui.button("Search").on_hover_text(
                    "Each generation's candidates all run the same starts (and each generation \
                     new ones), so they are compared on the same robots.",
                )
            };
            crate::widgets::noted::note(ui.ctx(), SEARCH_BUTTON, button.rect);
            if button.clicked() {
                ask = Some(if running {
                    DesignAsk::Stop
                } else {
                    DesignAsk::Search(self.settings)
                });
            }
            let can_verify =
                live.is_some_and(|l| matches!(l.phase(), Phase::Picked | Phase::Verified(_)));
            let verify = ui
                .add_enabled(can_verify, egui::Button::new("Verify on fresh trials"))
                .on_disabled_hover_text("Once the search has picked a layout.");
            crate::widgets::noted::note(ui.ctx(), VERIFY_BUTTON, verify.rect);
            if verify.clicked() {
                ask = Some(DesignAsk::Verify);
            }
        });
        let Some(live) = live else {
            ui.weak(
                "The search's curve and each generation's best layout appear here as \
                 generations finish.",
            );
            return ask;
        };
        status(ui, live);
        verified(ui, live);
        let texture = self.map_texture(ui.ctx(), live);
        layout_plot(ui, live, texture);
        curve(ui, live, exports);
        if let Some((_, _, posts)) = live.picked().filter(|_| !running)
            && ui
                .button("Use this layout in the lab")
                .on_hover_text(
                    "The layout (with the diffuser, if it has one) becomes the set-up's custom \
                     posts: run an ensemble on it, edit it, or share its link.",
                )
                .clicked()
        {
            ask = Some(DesignAsk::UseLayout(live.design().laid(&posts)));
        }
        ask
    }

    /// The settings: what for, the posts and the search's size.
    fn settings_ui(&mut self, ui: &mut egui::Ui) {
        let s = &mut self.settings;
        let goal = s.goal;
        let choice = egui::ComboBox::from_label("What the layout is for")
            .selected_text(s.goal.key())
            .show_ui(ui, |ui| {
                for goal in Goal::ALL {
                    ui.selectable_value(&mut s.goal, goal, goal.key());
                }
            });
        crate::widgets::noted::note(ui.ctx(), GOAL_CHOICE, choice.response.rect);
        if s.goal != goal {
            // Each goal has its own region by default.
            s.region = s.goal.region();
        }
        ui.weak(match s.goal {
            Goal::Steer => {
                "Turn the robots to a heading: the mean exit heading's distance from it."
            }
            Goal::Sort => {
                "A prism: send the lab's gait and a smaller-amplitude one apart (minus the \
                 angle between their mean exit headings)."
            }
            Goal::Collimate => {
                "Narrow a beam that a diffuser of three posts spread: the exit headings' \
                 theta_70."
            }
            Goal::Gate => "Send robots through a window of headings: minus the share inside it.",
        });
        if matches!(s.goal, Goal::Steer | Goal::Gate) {
            ui.add(egui::Slider::new(&mut s.target, -60.0..=60.0).text("target heading (°)"));
        }
        if s.goal == Goal::Gate {
            ui.add(egui::Slider::new(&mut s.window, 5.0..=60.0).text("window width (°)"));
        }
        if s.goal == Goal::Sort {
            ui.add(
                egui::Slider::new(&mut s.other_amplitude, 0.2..=1.2)
                    .text("second gait's amplitude (rad)"),
            );
        }
        ui.add(
            egui::Slider::new(&mut s.region.0, WIDTHS.0..=WIDTHS.1)
                .text("region's width (cm)")
                .step_by(1.0),
        );
        ui.add(
            egui::Slider::new(&mut s.region.1, DEPTHS.0..=DEPTHS.1)
                .text("region's depth (cm)")
                .step_by(1.0),
        );
        ui.add(egui::Slider::new(&mut s.posts, 1..=MOST_POSTS).text("posts, in a chain"));
        ui.add(egui::Slider::new(&mut s.generations, 1..=MOST_GENERATIONS).text("generations"));
        ui.add(
            egui::Slider::new(&mut s.population, 4..=MOST_POPULATION)
                .text("candidates a generation"),
        );
        ui.add(egui::Slider::new(&mut s.trials, 2..=MOST_TRIALS).text("trials a candidate"));
        ui.add(egui::Slider::new(&mut s.fresh, 10..=MOST_FRESH).text("fresh trials a layout"));
        ui.horizontal(|ui| {
            ui.label("Seed");
            ui.add(egui::DragValue::new(&mut s.seed).range(0..=u32::MAX));
        });
    }

    /// The texture of the design's fresh-trial map, made again when trials came in.
    fn map_texture(&mut self, ctx: &egui::Context, live: &LiveDesign) -> Option<egui::TextureId> {
        let (counts, trials) = live.map();
        if trials == 0 {
            self.map = None;
            return None;
        }
        if self.map.as_ref().is_none_or(|(r, _)| *r != live.revision) {
            let p: Vec<f64> = counts
                .iter()
                .map(|&c| f64::from(c) / trials as f64)
                .collect();
            let grid = sim::experiment::ensemble::MapGrid::default();
            let image = crate::arena::map_image_of(grid, &p).image;
            let texture = match self.map.take() {
                Some((_, mut texture)) => {
                    texture.set(image, egui::TextureOptions::NEAREST);
                    texture
                }
                None => ctx.load_texture("design map", image, egui::TextureOptions::NEAREST),
            };
            self.map = Some((live.revision, texture));
        }
        self.map.as_ref().map(|(_, t)| t.id())
    }
}

/// Where the search stands, and its round's progress.
fn status(ui: &mut egui::Ui, live: &LiveDesign) {
    let said = match live.phase() {
        Phase::Searching(g) => format!("Generation {} of {}.", g + 1, live.generations()),
        Phase::Picking => "Picking among the means on trials of their own.".into(),
        Phase::Picked => "Picked: verify it on fresh trials.".into(),
        Phase::Verifying => "Running the layout and the baselines on fresh trials.".into(),
        Phase::Verified(true) => "Verified: it beats every baseline.".into(),
        Phase::Verified(false) => "Verified: it does not beat every baseline.".into(),
        Phase::Stopped(why) => format!("The search stopped: {why}"),
    };
    ui.label(said);
    let (done, all) = live.progress();
    if all > 0 {
        ui.add(
            egui::ProgressBar::new(done as f32 / all as f32)
                .text(format!("{done} of {all} trials this round")),
        );
    }
    if let Some((k, score, _)) = live.picked() {
        let which = k.checked_sub(1).map_or("the start".into(), |g| {
            format!("the mean after generation {}", g + 1)
        });
        ui.weak(format!(
            "Kept: {which}, {score:.1} {} on the selection trials.",
            live.objective().unit()
        ));
    }
}

/// The fresh trials' table: the design and each baseline, and the verdict.
fn verified(ui: &mut egui::Ui, live: &LiveDesign) {
    let rows = live.verified_rows();
    if rows.is_empty() {
        return;
    }
    let unit = live.objective().unit();
    egui::Grid::new("design verified")
        .striped(true)
        .show(ui, |ui| {
            ui.strong("layout");
            ui.strong(format!("score, {unit} (95 % interval)"));
            ui.end_row();
            for row in rows {
                ui.label(&row.name);
                ui.label(
                    row.estimate
                        .map_or("fewer than two robots through".into(), |e| {
                            format!("{:.1} [{:.1}, {:.1}]", e.value, e.low, e.high)
                        }),
                );
                ui.end_row();
            }
        });
    ui.weak("Lower is better. A design counts only if its interval lies below every baseline's.");
}
