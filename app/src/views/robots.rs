//! The *Robots* window: robots meeting robots, live. A pair meeting at a crossing angle (its
//! trials one after another), or a crowd on a periodic floor (by number and floor size); each
//! robot in its own colour, with its head's trail. It runs the lab's gait and body without
//! posts; robots meet each other only in the ideal engine, and another engine says so in the
//! window. The pair is calibrated (16 free runs) on the page's thread when it first runs and
//! again when the lab's physics changes.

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

/// The window's own state: what it runs, its settings, and the live robots.
pub struct RobotsView {
    mode: Mode,
    /// The pair's crossing angle, degrees.
    beta: f64,
    /// The crowd's robots, and its floor's side (m).
    robots: usize,
    side: f64,
    /// The pair calibrated for the lab's physics, and that physics (posts aside).
    pair: Option<(PhysicsConfig, PairSetup)>,
    /// The robots running, or why they cannot.
    live: Option<Result<LiveRobots, String>>,
}

impl Default for RobotsView {
    fn default() -> Self {
        Self {
            mode: Mode::Pair,
            beta: 90.0,
            robots: 20,
            side: 4.0,
            pair: None,
            live: None,
        }
    }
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

    /// The window's content: its settings, the robots advanced by the frame's time and drawn.
    pub fn ui(&mut self, ui: &mut egui::Ui, physics: &PhysicsConfig) {
        let mut restart = self.live.is_none();
        ui.horizontal(|ui| {
            let pair = ui.radio_value(&mut self.mode, Mode::Pair, "A pair");
            let crowd = ui.radio_value(&mut self.mode, Mode::Crowd, "A crowd");
            crate::widgets::noted::note(ui.ctx(), PAIR_CHOICE, pair.rect);
            crate::widgets::noted::note(ui.ctx(), CROWD_CHOICE, crowd.rect);
            restart |= pair.changed() || crowd.changed();
        });
        match self.mode {
            Mode::Pair => {
                let beta = ui.add(
                    egui::Slider::new(&mut self.beta, 10.0..=180.0)
                        .step_by(5.0)
                        .suffix("°")
                        .text("crossing angle beta"),
                );
                restart |= beta.changed();
            }
            Mode::Crowd => {
                let robots = ui.add(egui::Slider::new(&mut self.robots, 2..=40).text("robots"));
                let side = ui.add(
                    egui::Slider::new(&mut self.side, 3.5..=8.0)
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
                draw(ui, live);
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
        let mut own = physics.clone();
        own.posts = sim::PostLayout::None;
        match self.mode {
            Mode::Pair => {
                let beta = self.beta.to_radians();
                let pair = match &self.pair {
                    Some((calibrated, setup)) if *calibrated == own => setup.turned(beta),
                    _ => PairSetup::new(own.clone(), beta),
                }
                .map_err(|e| e.to_string())?;
                self.pair = Some((own, pair.clone()));
                LiveRobots::pair(pair, 0).map_err(|e| e.to_string())
            }
            Mode::Crowd => {
                LiveRobots::crowd(own, self.robots, self.side, 1).map_err(|e| e.to_string())
            }
        }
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

/// Draws the robots, their trails, and a crowd's floor, in a square as wide as the window.
fn draw(ui: &mut egui::Ui, live: &LiveRobots) {
    let width = ui.available_width().clamp(160.0, 520.0);
    let (rect, _) = ui.allocate_exact_size(egui::vec2(width, width), egui::Sense::hover());
    let painter = ui.painter_at(rect);
    painter.rect_filled(rect, 4.0, ui.visuals().extreme_bg_color);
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
    use super::{Mode, RobotsView};
    use sim::PhysicsConfig;
    use sim::physics::Engine;

    #[test]
    fn a_pair_and_a_crowd_start_and_another_engine_says_why() {
        let mut view = RobotsView::default();
        let physics = PhysicsConfig::default();
        let pair = view.start(&physics).expect("a pair");
        assert_eq!(pair.sim().robots(), 2);
        view.mode = Mode::Crowd;
        view.robots = 12;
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
