//! The *Robots* window: robots meeting robots, live. A pair meeting at a crossing angle (its
//! trials one after another, and its ensemble run in the background workers,
//! `super::pairs`), or a crowd on a periodic floor (by number and floor size); each robot in
//! its own colour, with its head's trail. It runs the lab's gait and body without posts;
//! robots meet each other only in the ideal engine, and another engine says so in the
//! window. The pair is calibrated (16 free runs) on the page's thread when it first runs and
//! again when the lab's physics changes; overtaking calibrates robot 1's gait too (16 more)
//! when it first runs and when its frequency changes, keeping robot 0's; so does robot 1 of a
//! pair given a number of segments of its own (the lab's body, shorter or longer). Half a crowd
//! may be of the lab's body with another number of segments. A link carries the window's
//! settings (`robots=pair:90`, `robots=pair:90:9`, `robots=overtake:0.3`, `robots=crowd:20:4`,
//! `robots=crowd:20:4:9`; [`Settings`]). Overtaking is a pair on one path: robot 1, on a faster
//! gait of its own, starts behind robot 0's tail.

use super::pairs::{Ask, PairMap};
pub use super::robots_settings::Settings;
use super::robots_settings::{BETA_DEG, Mode, OTHER_HZ, ROBOTS, SEGMENTS, SIDE_M, hundredths};
use crate::live::pairs::LivePairs;
use crate::live::robots::{Kind, LiveRobots};
use sim::PhysicsConfig;
use sim::experiment::other_kind::OtherKind;
use sim::experiment::pair::PairSetup;
use sim::glam::DVec2;

/// Where the window's *Crowd* choice was drawn, for the status hook.
pub const CROWD_CHOICE: &str = "robots crowd";
/// Where the window's *Pair* choice was drawn, for the status hook.
pub const PAIR_CHOICE: &str = "robots pair";
/// Where the window's *Overtaking* choice was drawn, for the status hook.
pub const OVERTAKE_CHOICE: &str = "robots overtake";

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
    /// The pair calibrated for the lab's physics, that physics (posts aside), and robot 1's
    /// own gait frequency when it overtakes and own segments if it has them.
    pair: Option<(PhysicsConfig, RobotOne, PairSetup)>,
    /// The robots running, or why they cannot.
    live: Option<Result<LiveRobots, String>>,
    /// The pair ensemble's map.
    map: PairMap,
    /// Run the pair ensemble on the next frame (a link asked for it).
    run_pending: bool,
}

/// What robot 1 of a pair has of its own: its gait frequency (Hz), its segments.
type RobotOne = (Option<f64>, Option<usize>);

/// The figures the status hook reports of the window.
pub struct RobotsFigures {
    /// Robots running.
    pub robots: usize,
    /// Simulated time of the run, s.
    pub time: f64,
    /// Steps in which two robots touched.
    pub contact_steps: u64,
    /// The robots' bodies: for each number of segments, in the order robots have them, how
    /// many robots (`13:10,9:10`).
    pub bodies: String,
    /// Why nothing runs, if it does not.
    pub error: Option<String>,
}

impl RobotsView {
    /// The window with a link's settings; with `run`, a pair's ensemble runs once the pair
    /// is calibrated.
    pub fn from_link(settings: Settings, run: bool) -> Self {
        Self {
            settings,
            run_pending: run && settings.mode != Mode::Crowd,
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
                bodies: bodies(live.sim()),
                error: None,
            },
            Err(why) => RobotsFigures {
                robots: 0,
                time: 0.0,
                contact_steps: 0,
                bodies: String::new(),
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
        // The pair ensemble's map under the live pair, if it is the same pair.
        let shown = match &self.live {
            Some(Ok(live)) => match live.kind() {
                Kind::Pair { setup, .. } => Some(setup.as_ref()),
                Kind::Crowd { .. } => None,
            },
            _ => None,
        };
        let map = pairs
            .filter(|p| shown.is_some_and(|s| s == p.setup()))
            .and_then(|p| self.map.texture(ui.ctx(), p));
        self.live_ui(ui, physics, map);
        // A link's run is for its first frame only, whether or not the pair can run.
        let run = std::mem::take(&mut self.run_pending);
        // Under a pair that cannot run, only a running ensemble's progress and Stop.
        let failed = matches!(self.live, Some(Err(_)));
        if self.settings.mode != Mode::Crowd && (!failed || pairs.is_some_and(|p| !p.finished())) {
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
            let overtake = ui
                .radio_value(&mut s.mode, Mode::Overtake, "Overtaking")
                .on_hover_text(
                    "Two robots on one path: robot 1, on a faster gait of its own, starts behind \
                     robot 0's tail and overtakes it.",
                );
            let crowd = ui.radio_value(&mut s.mode, Mode::Crowd, "A crowd");
            crate::widgets::noted::note(ui.ctx(), PAIR_CHOICE, pair.rect);
            crate::widgets::noted::note(ui.ctx(), OVERTAKE_CHOICE, overtake.rect);
            crate::widgets::noted::note(ui.ctx(), CROWD_CHOICE, crowd.rect);
            restart |= pair.changed() || overtake.changed() || crowd.changed();
        });
        match s.mode {
            Mode::Pair => {
                let beta = ui.add(
                    egui::Slider::new(&mut s.beta, BETA_DEG.0..=BETA_DEG.1)
                        .step_by(5.0)
                        .suffix("°")
                        .text("crossing angle beta"),
                );
                // Both drawn every frame, whichever changed.
                let segments = segments_ui(ui, &mut s.segments, physics, ROBOT_ONE);
                restart |= beta.changed() || segments;
            }
            Mode::Overtake => {
                let hz = ui
                    .add(
                        egui::Slider::new(&mut s.other_hz, OTHER_HZ.0..=OTHER_HZ.1)
                            .step_by(0.05)
                            .suffix(" Hz")
                            .text("robot 1's frequency"),
                    )
                    .on_hover_text(
                        "Robot 1's gait frequency; robot 0 runs the lab's. Robot 1 must be at \
                         least 1.2 times as fast to overtake.",
                    );
                // To the hundredth, so that the link carries exactly the frequency that runs.
                s.other_hz = hundredths(s.other_hz);
                let settled = hz.drag_stopped() || (hz.changed() && !hz.dragged());
                restart |= settled;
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
                let segments = segments_ui(ui, &mut s.crowd_segments, physics, HALF_CROWD);
                // Placed again once a drag ends, not at every frame of it.
                let settled =
                    |r: &egui::Response| r.drag_stopped() || (r.changed() && !r.dragged());
                restart |= settled(&robots) || settled(&side) || segments;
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
            Mode::Pair | Mode::Overtake => {
                LiveRobots::pair(self.calibrated(physics)?, 0).map_err(|e| e.to_string())
            }
            Mode::Crowd => {
                let mut own = physics.clone();
                own.posts = sim::PostLayout::None;
                let Settings {
                    robots,
                    side,
                    crowd_segments,
                    ..
                } = self.settings;
                let other = OtherKind {
                    segments: crowd_segments,
                    ..OtherKind::default()
                }
                .of(&own);
                LiveRobots::crowd(own, (robots, side), other, 1).map_err(|e| e.to_string())
            }
        }
    }

    /// The pair of `physics` (its posts left out) at the window's crossing angle, or
    /// overtaking, calibrated once for the physics (and robot 1's gait).
    fn calibrated(&mut self, physics: &PhysicsConfig) -> Result<PairSetup, String> {
        let mut own = physics.clone();
        own.posts = sim::PostLayout::None;
        let (beta, hz, segments) = self.settings.pair();
        let one = OtherKind {
            frequency: hz,
            segments,
            ..OtherKind::default()
        }
        .of(&own);
        let pair = match &self.pair {
            // The same robots at another angle, or robot 0 kept with another robot 1.
            Some((calibrated, kept, setup)) if *calibrated == own && *kept == (hz, segments) => {
                setup.turned(beta)
            }
            Some((calibrated, _, setup)) if *calibrated == own => setup.with_robot_one(beta, one),
            _ => PairSetup::with_other(own.clone(), beta, one),
        }
        .map_err(|e| e.to_string())?;
        self.pair = Some((own, (hz, segments), pair.clone()));
        Ok(pair)
    }
}

/// The segments slider of a pair's robot 1: its label and what it says on hover.
const ROBOT_ONE: (&str, &str) = (
    "robot 1's segments",
    "Robot 1 built of the lab's body with this many segments, shorter or longer than robot \
     0's (the lab's); its own free run is calibrated when it first runs.",
);
/// The segments slider of a crowd's second half.
const HALF_CROWD: (&str, &str) = (
    "half the robots' segments",
    "Half the robots (the last placed) built of the lab's body with this many segments, \
     shorter or longer than the other half's (the lab's). A floor too narrow for the longer \
     body says so.",
);

/// Segments of their own for some robots (`segments`: the lab's body's, or as many of their
/// own), on a slider of `(label, hover)`. Returns whether they changed once a drag ended.
fn segments_ui(
    ui: &mut egui::Ui,
    segments: &mut Option<usize>,
    physics: &PhysicsConfig,
    (label, hover): (&str, &str),
) -> bool {
    let lab = physics.robot.joints + 1;
    let mut n = segments.unwrap_or(lab);
    // The slider's range holds the lab's count and a link's, so that neither is clamped.
    let range = SEGMENTS.0.min(lab).min(n)..=SEGMENTS.1.max(lab).max(n);
    let slider = ui
        .add(egui::Slider::new(&mut n, range).text(label))
        .on_hover_text(hover);
    *segments = (n != lab).then_some(n);
    slider.drag_stopped() || (slider.changed() && !slider.dragged())
}

/// The robots' bodies, for the status hook: each number of segments, in the order robots have
/// them, with how many robots have it (`13:10,9:10`).
fn bodies(crowd: &sim::physics::Crowd) -> String {
    let mut counts: Vec<(usize, usize)> = Vec::new();
    for r in 0..crowd.robots() {
        let n = crowd.shapes(r).len();
        match counts.iter_mut().find(|(segments, _)| *segments == n) {
            Some((_, robots)) => *robots += 1,
            None => counts.push((n, 1)),
        }
    }
    counts
        .iter()
        .map(|(segments, robots)| format!("{segments}:{robots}"))
        .collect::<Vec<_>>()
        .join(",")
}

/// One line on the run: its time, and how long the robots have touched.
fn summary(live: &LiveRobots) -> String {
    let dt = live.sim().config().integrator.dt;
    let touched = live.contact_steps() as f64 * dt;
    match live.kind() {
        Kind::Pair { index, setup } if setup.beta == 0.0 => format!(
            "Overtaking {}: {:.1} s of {:.0} s; touching for {touched:.1} s so far.",
            index + 1,
            live.sim().time(),
            setup.duration
        ),
        Kind::Pair { index, setup } => format!(
            "Pair {} at {:.0}°{}: {:.1} s of {:.0} s; touching for {touched:.1} s so far.",
            index + 1,
            setup.beta.to_degrees(),
            match setup.body(1) {
                one if one != setup.body(0) => format!(", robot 1 of {} segments", one.joints + 1),
                _ => String::new(),
            },
            live.sim().time(),
            setup.duration
        ),
        Kind::Crowd { seed, setup } => format!(
            "{} robots{} (seed {seed}): {:.0} s; two or more touching for {touched:.0} s so far.",
            live.sim().robots(),
            match setup.mix.and_then(|m| Some((m.robots, m.robot?))) {
                Some((n, body)) => format!(", {n} of {} segments", body.joints + 1),
                None => String::new(),
            },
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
    // The floor shown: a crowd's square, or the pair's map's (2.4 m about the crossing, or
    // the whole of an overtaking).
    let (middle, half) = live.floor();
    let scale = rect.width() / (2.0 * half as f32);
    let to_screen = |p: DVec2| {
        let p = p - middle;
        rect.center() + egui::vec2(p.x as f32 * scale, -(p.y as f32) * scale)
    };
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
    for r in 0..crowd.robots() {
        let width_px = (2.0 * crowd.shapes(r)[0].half_width as f32 * scale).max(2.0);
        let stroke = egui::Stroke::new(width_px, colour(r));
        for (s, shape) in crowd.shapes(r).iter().enumerate() {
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
    fn a_links_window_says_its_keys_and_whether_it_runs_pairs() {
        let crowd = Settings::from_link("crowd:33:5").expect("a crowd");
        let view = RobotsView::from_link(crowd, true);
        assert!(!view.runs_pairs_on_open(), "a crowd runs no pair ensemble");
        assert_eq!(view.link_keys(), "&robots=crowd:33:5");
        let pair = Settings::from_link("pair:90:9").expect("a pair of two bodies");
        let view = RobotsView::from_link(pair, true);
        assert!(view.runs_pairs_on_open());
        assert_eq!(view.link_keys(), "&robots=pair:90:9");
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
        // Overtaking: robot 1 on its own gait, behind robot 0 on one path; too slow, refused.
        view.settings.mode = Mode::Overtake;
        let overtaking = view.start(&physics).expect("an overtaking pair");
        assert_eq!(overtaking.sim().robots(), 2);
        let (behind, ahead) = (overtaking.sim().head(1), overtaking.sim().head(0));
        assert!(behind.y < ahead.y - 0.5, "robot 1 starts behind robot 0");
        view.settings.other_hz = 0.16;
        let why = view.start(&physics).err().expect("too slow to overtake");
        assert!(why.contains("at least 1.2 times as fast"), "{why}");
        // A pair of two bodies: robot 1 of nine segments, robot 0 of the lab's thirteen.
        view.settings.mode = Mode::Pair;
        view.settings.segments = Some(9);
        let two = view.start(&physics).expect("a pair of two bodies");
        assert_eq!(
            [two.sim().shapes(0).len(), two.sim().shapes(1).len()],
            [13, 9]
        );
        view.settings.segments = None;
        // A crowd of two bodies: its last half of nine segments; on a floor too narrow for
        // the longer body, refused with the reason.
        view.settings.mode = Mode::Crowd;
        view.settings.crowd_segments = Some(9);
        let mixed = view.start(&physics).expect("a crowd of two bodies");
        assert_eq!(super::bodies(mixed.sim()), "13:6,9:6");
        view.settings.crowd_segments = Some(25);
        let why = view
            .start(&physics)
            .err()
            .expect("too narrow for 25 segments");
        assert!(why.contains("both bodies"), "{why}");
        view.settings = Settings::default();
        let mut compliant = physics;
        compliant.integrator.engine = Engine::Compliant;
        let why = view.start(&compliant).err().expect("refused");
        assert!(why.contains("ideal engine"), "{why}");
    }
}
