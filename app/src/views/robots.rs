//! The *Robots* window: robots meeting robots, live. A pair meeting at a crossing angle (its
//! trials one after another, and its ensemble run in the background workers,
//! `super::pairs`), or a crowd on a periodic floor (by number and floor size); each robot in
//! its own colour, with its head's trail. It runs the lab's gait and body without posts;
//! robots meet each other only in the ideal engine, and another engine says so in the
//! window. The pair is calibrated (16 free runs) on the page's thread when it first runs and
//! again when the lab's physics changes. A link carries the window's settings
//! (`robots=pair:90`, `robots=crowd:20:4`; [`Settings`]).

use super::pairs::{Ask, PairMap};
use crate::live::pairs::LivePairs;
use crate::live::robots::{Kind, LiveRobots};
use sim::PhysicsConfig;
use sim::experiment::pair::PairSetup;
use sim::glam::DVec2;

/// Where the window's *Crowd* choice was drawn, for the status hook.
pub const CROWD_CHOICE: &str = "robots crowd";
/// Where the window's *Pair* choice was drawn, for the status hook.
pub const PAIR_CHOICE: &str = "robots pair";

/// What the window runs.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Mode {
    Pair,
    Crowd,
}

/// The crossing angles the window offers, degrees.
const BETA_DEG: (f64, f64) = (10.0, 180.0);
/// The crowds it offers, robots.
const ROBOTS: (usize, usize) = (2, 40);
/// The periodic floors it offers, m a side.
const SIDE_M: (f64, f64) = (3.5, 8.0);

/// What the window runs and with what: the settings a link carries.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Settings {
    mode: Mode,
    /// The pair's crossing angle, degrees.
    beta: f64,
    /// The crowd's robots, and its floor's side (m).
    robots: usize,
    side: f64,
}

impl Default for Settings {
    fn default() -> Self {
        Self {
            mode: Mode::Pair,
            beta: 90.0,
            robots: 20,
            side: 4.0,
        }
    }
}

impl Settings {
    /// The link's value: `pair:<beta in degrees>` or `crowd:<robots>:<side in m>`.
    pub fn to_link(self) -> String {
        match self.mode {
            Mode::Pair => format!("pair:{}", self.beta),
            // The slider's tenths, without its binary fractions' last digits.
            Mode::Crowd => format!(
                "crowd:{}:{}",
                self.robots,
                (self.side * 10.0).round() / 10.0
            ),
        }
    }

    /// Reads a link's value (see [`Settings::to_link`]), or says what is wrong with it.
    pub fn from_link(value: &str) -> Result<Self, String> {
        let parts: Vec<&str> = value.split(':').collect();
        let number = |text: &str, (low, high): (f64, f64), what: &str| {
            text.parse::<f64>()
                .ok()
                .filter(|v| (low..=high).contains(v))
                .ok_or_else(|| {
                    format!(
                        "the robots' {what} must be from {low} to {high}; the link has {text:?}"
                    )
                })
        };
        let defaults = Self::default();
        match parts.as_slice() {
            ["pair", beta] => Ok(Self {
                mode: Mode::Pair,
                beta: number(beta, BETA_DEG, "crossing angle (degrees)")?,
                ..defaults
            }),
            ["crowd", robots, side] => Ok(Self {
                mode: Mode::Crowd,
                robots: robots
                    .parse::<usize>()
                    .ok()
                    .filter(|n| (ROBOTS.0..=ROBOTS.1).contains(n))
                    .ok_or_else(|| {
                        format!(
                            "the robots in a crowd must be a whole number from {} to {}; the \
                             link has {robots:?}",
                            ROBOTS.0, ROBOTS.1
                        )
                    })?,
                side: number(side, SIDE_M, "floor's side (m)")?,
                ..defaults
            }),
            _ => Err(format!(
                "the robots {value:?} are not \"pair:<beta in degrees>\" or \
                 \"crowd:<robots>:<floor's side in m>\""
            )),
        }
    }
}

/// What the window asks of the lab.
pub enum RobotsAsk {
    /// Run the pair ensemble of this calibrated pair.
    RunPairs(Box<PairSetup>),
    /// Stop the pair ensemble.
    StopPairs,
}

/// The window's own state: what it runs, its settings, and the live robots.
#[derive(Default)]
pub struct RobotsView {
    settings: Settings,
    /// The pair calibrated for the lab's physics, and that physics (posts aside).
    pair: Option<(PhysicsConfig, PairSetup)>,
    /// The robots running, or why they cannot.
    live: Option<Result<LiveRobots, String>>,
    /// The pair ensemble's map.
    map: PairMap,
    /// Run the pair ensemble on the next frame (a link asked for it).
    run_pending: bool,
}

/// The figures the status hook reports of the window.
pub struct RobotsFigures {
    /// Robots running.
    pub robots: usize,
    /// Simulated time of the run, s.
    pub time: f64,
    /// Steps in which two robots touched.
    pub contact_steps: u64,
    /// Why nothing runs, if it does not.
    pub error: Option<String>,
}

impl RobotsView {
    /// The window with a link's settings; with `run`, a pair's ensemble runs once the pair
    /// is calibrated.
    pub fn from_link(settings: Settings, run: bool) -> Self {
        Self {
            settings,
            run_pending: run && settings.mode == Mode::Pair,
            ..Self::default()
        }
    }

    /// Whether it runs its pair's ensemble once it opens (a link asked for it).
    pub fn runs_pairs_on_open(&self) -> bool {
        self.run_pending
    }

    /// The link's keys for the window (with the leading `&`).
    pub fn link_keys(&self) -> String {
        format!("&robots={}", self.settings.to_link())
    }

    /// What the status hook reports, while the window runs.
    pub fn figures(&self) -> Option<RobotsFigures> {
        Some(match self.live.as_ref()? {
            Ok(live) => RobotsFigures {
                robots: live.sim().robots(),
                time: live.sim().time(),
                contact_steps: live.contact_steps(),
                error: None,
            },
            Err(why) => RobotsFigures {
                robots: 0,
                time: 0.0,
                contact_steps: 0,
                error: Some(why.clone()),
            },
        })
    }

    /// Stops the robots (the window closed).
    pub fn stop(&mut self) {
        self.live = None;
    }

    /// The window's content: its settings, the robots advanced by the frame's time and drawn,
    /// and for a pair its ensemble (`pairs`, of `trials` trials placed by `seed`, the
    /// set-up's). Returns what it asks of the lab.
    pub fn ui(
        &mut self,
        ui: &mut egui::Ui,
        physics: &PhysicsConfig,
        (pairs, trials, seed): (Option<&LivePairs>, u64, u64),
    ) -> Option<RobotsAsk> {
        let mut ask = None;
        // The pair ensemble's map under the live pair, at the same crossing angle.
        let beta = self.settings.beta.to_radians();
        let map = pairs
            .filter(|p| self.settings.mode == Mode::Pair && p.setup().beta == beta)
            .and_then(|p| self.map.texture(ui.ctx(), p));
        self.live_ui(ui, physics, map);
        // A link's run is for its first frame only, whether or not the pair can run.
        let run = std::mem::take(&mut self.run_pending);
        if self.settings.mode == Mode::Pair && !matches!(self.live, Some(Err(_))) {
            let pressed = super::pairs::section(ui, (pairs, trials, seed));
            ask = match pressed {
                Some(Ask::Stop) => Some(RobotsAsk::StopPairs),
                Some(Ask::Run) => self.pair_ask(physics),
                None if run => self.pair_ask(physics),
                None => None,
            };
        }
        ask
    }

    /// The pair calibrated for `physics` at the window's angle, to run its ensemble.
    fn pair_ask(&mut self, physics: &PhysicsConfig) -> Option<RobotsAsk> {
        // A new run's map, not the last one's.
        self.map = PairMap::default();
        match self.calibrated(physics) {
            Ok(pair) => Some(RobotsAsk::RunPairs(Box::new(pair))),
            Err(why) => {
                self.live = Some(Err(why));
                None
            }
        }
    }

    /// The settings and the live robots, advanced by the frame's time and drawn (over `map`,
    /// a pair ensemble's map of head paths, if given).
    fn live_ui(
        &mut self,
        ui: &mut egui::Ui,
        physics: &PhysicsConfig,
        map: Option<egui::TextureId>,
    ) {
        let mut restart = self.live.is_none();
        let s = &mut self.settings;
        ui.horizontal(|ui| {
            let pair = ui.radio_value(&mut s.mode, Mode::Pair, "A pair");
            let crowd = ui.radio_value(&mut s.mode, Mode::Crowd, "A crowd");
            crate::widgets::noted::note(ui.ctx(), PAIR_CHOICE, pair.rect);
            crate::widgets::noted::note(ui.ctx(), CROWD_CHOICE, crowd.rect);
            restart |= pair.changed() || crowd.changed();
        });
        match s.mode {
            Mode::Pair => {
                let beta = ui.add(
                    egui::Slider::new(&mut s.beta, BETA_DEG.0..=BETA_DEG.1)
                        .step_by(5.0)
                        .suffix("°")
                        .text("crossing angle beta"),
                );
                restart |= beta.changed();
            }
            Mode::Crowd => {
                let robots =
                    ui.add(egui::Slider::new(&mut s.robots, ROBOTS.0..=ROBOTS.1).text("robots"));
                let side = ui.add(
                    egui::Slider::new(&mut s.side, SIDE_M.0..=SIDE_M.1)
                        .step_by(0.1)
                        .suffix(" m")
                        .text("floor's side (periodic)"),
                );
                // Placed again once a drag ends, not at every frame of it.
                let settled =
                    |r: &egui::Response| r.drag_stopped() || (r.changed() && !r.dragged());
                restart |= settled(&robots) || settled(&side);
            }
        }
        restart |= ui
            .button("Start again")
            .on_hover_text("From the first trial (a pair) or the first seed (a crowd).")
            .clicked();
        if restart {
            self.live = Some(self.start(physics));
        }
        match &mut self.live {
            Some(Ok(live)) => {
                let dt = f64::from(ui.input(|i| i.stable_dt));
                if let Err(why) = live.advance(dt) {
                    self.live = Some(Err(why.to_string()));
                    return;
                }
                ui.label(summary(live));
                draw(ui, live, map);
                ui.ctx().request_repaint();
            }
            Some(Err(why)) => {
                ui.colored_label(ui.visuals().error_fg_color, why.as_str());
            }
            None => {}
        }
    }

    /// The robots for the settings and `physics`: a pair calibrated once for the physics.
    fn start(&mut self, physics: &PhysicsConfig) -> Result<LiveRobots, String> {
        match self.settings.mode {
            Mode::Pair => LiveRobots::pair(self.calibrated(physics)?, 0).map_err(|e| e.to_string()),
            Mode::Crowd => {
                let mut own = physics.clone();
                own.posts = sim::PostLayout::None;
                let Settings { robots, side, .. } = self.settings;
                LiveRobots::crowd(own, robots, side, 1).map_err(|e| e.to_string())
            }
        }
    }

    /// The pair of `physics` (its posts left out) at the window's crossing angle, calibrated
    /// once for the physics.
    fn calibrated(&mut self, physics: &PhysicsConfig) -> Result<PairSetup, String> {
        let mut own = physics.clone();
        own.posts = sim::PostLayout::None;
        let beta = self.settings.beta.to_radians();
        let pair = match &self.pair {
            Some((calibrated, setup)) if *calibrated == own => setup.turned(beta),
            _ => PairSetup::new(own.clone(), beta),
        }
        .map_err(|e| e.to_string())?;
        self.pair = Some((own, pair.clone()));
        Ok(pair)
    }
}

/// One line on the run: its time, and how long the robots have touched.
fn summary(live: &LiveRobots) -> String {
    let dt = live.sim().config().integrator.dt;
    let touched = live.contact_steps() as f64 * dt;
    match live.kind() {
        Kind::Pair { index, setup } => format!(
            "Pair {} at {:.0}°: {:.1} s of {:.0} s; touching for {touched:.1} s so far.",
            index + 1,
            setup.beta.to_degrees(),
            live.sim().time(),
            setup.duration
        ),
        Kind::Crowd { seed, .. } => format!(
            "{} robots (seed {seed}): {:.0} s; two or more touching for {touched:.0} s so far.",
            live.sim().robots(),
            live.sim().time()
        ),
    }
}

/// Robot `r`'s colour: the lab's series colours, then hues round the wheel.
fn colour(r: usize) -> egui::Color32 {
    use sim::io::palette::okabe_ito::SERIES;
    if let Some([red, green, blue]) = SERIES.get(r) {
        return egui::Color32::from_rgb(*red, *green, *blue);
    }
    let hue = (r as f32 * 0.618_034).fract();
    egui::ecolor::Hsva::new(hue, 0.75, 0.8, 1.0).into()
}

/// Draws the robots, their trails, and a crowd's floor, in a square as wide as the window,
/// over `map` (a pair ensemble's map over the pair's 2.4 m) if given.
fn draw(ui: &mut egui::Ui, live: &LiveRobots, map: Option<egui::TextureId>) {
    let width = ui.available_width().clamp(160.0, 380.0);
    let (rect, _) = ui.allocate_exact_size(egui::vec2(width, width), egui::Sense::hover());
    let painter = ui.painter_at(rect);
    painter.rect_filled(rect, 4.0, ui.visuals().extreme_bg_color);
    if let Some(map) = map {
        let whole = egui::Rect::from_min_max(egui::pos2(0.0, 0.0), egui::pos2(1.0, 1.0));
        painter.image(map, rect, whole, egui::Color32::WHITE);
    }
    // The floor shown: a crowd's square, or 2.4 m about the pair's crossing.
    let half = live.side().map_or(1.2, |s| s / 2.0);
    let scale = rect.width() / (2.0 * half as f32);
    let to_screen =
        |p: DVec2| rect.center() + egui::vec2(p.x as f32 * scale, -(p.y as f32) * scale);
    if live.side().is_some() {
        painter.rect_stroke(
            rect.shrink(1.0),
            0.0,
            egui::Stroke::new(1.0, ui.visuals().weak_text_color()),
            egui::StrokeKind::Inside,
        );
    }
    let crowd = live.sim();
    for (r, trail) in live.trails().iter().enumerate() {
        let faint = colour(r).gamma_multiply(0.45);
        for pair in trail.windows(2) {
            // A trail that wrapped across the floor is not drawn across it.
            if (pair[1] - pair[0]).length() < half {
                painter.line_segment([to_screen(pair[0]), to_screen(pair[1])], (1.0, faint));
            }
        }
    }
    let width_px = (crowd.config().robot.width as f32 * scale).max(2.0);
    for r in 0..crowd.robots() {
        let stroke = egui::Stroke::new(width_px, colour(r));
        for (s, shape) in crowd.shapes().iter().enumerate() {
            let (centre, axis) = crowd.segment_pose(r, s);
            let half_span = axis * (shape.span / 2.0);
            painter.line_segment(
                [to_screen(centre - half_span), to_screen(centre + half_span)],
                stroke,
            );
        }
        painter.circle_filled(to_screen(crowd.head(r)), width_px * 0.7, colour(r));
    }
}

#[cfg(test)]
mod tests {
    use super::{Mode, RobotsView, Settings};

    #[test]
    fn settings_round_trip_through_a_link_and_bad_ones_are_named() {
        for link in ["pair:90", "pair:12.5", "crowd:20:4", "crowd:2:7.5"] {
            let settings = Settings::from_link(link).expect("a valid link");
            assert_eq!(settings.to_link(), link);
        }
        let crowd = Settings::from_link("crowd:33:5").expect("a crowd");
        assert_eq!(
            (crowd.mode, crowd.robots, crowd.side),
            (Mode::Crowd, 33, 5.0)
        );
        for (bad, says) in [
            ("pair:5", "crossing angle"),
            ("pair:NaN", "crossing angle"),
            ("crowd:41:4", "whole number from 2 to 40"),
            ("crowd:20:100", "floor's side"),
            ("crowd:20", "are not"),
            ("trio:3", "are not"),
        ] {
            let why = Settings::from_link(bad).expect_err(bad);
            assert!(why.contains(says), "{bad}: {why}");
        }
        let view = RobotsView::from_link(crowd, true);
        assert!(!view.runs_pairs_on_open(), "a crowd runs no pair ensemble");
        assert_eq!(view.link_keys(), "&robots=crowd:33:5");
    }
    use sim::PhysicsConfig;
    use sim::physics::Engine;

    #[test]
    fn a_pair_and_a_crowd_start_and_another_engine_says_why() {
        let mut view = RobotsView::default();
        let physics = PhysicsConfig::default();
        let pair = view.start(&physics).expect("a pair");
        assert_eq!(pair.sim().robots(), 2);
        view.settings.mode = Mode::Crowd;
        view.settings.robots = 12;
        let mut crowd = view.start(&physics).expect("a crowd");
        crowd.advance(0.25).expect("finite");
        assert_eq!(crowd.sim().robots(), 12);
        assert!(
            crowd.sim().time() > 0.2,
            "it advanced {} s",
            crowd.sim().time()
        );
        let mut compliant = physics;
        compliant.integrator.engine = Engine::Compliant;
        let why = view.start(&compliant).err().expect("refused");
        assert!(why.contains("ideal engine"), "{why}");
    }
}
