//! The tracked run's window (`view=track`): the robot's markers replayed beside the
//! start-matched simulated snake over the post, the head paths, heading and post force against
//! time for both, the table of measures, the start fit and the sensitivity to the start.

use crate::live::track::{Computed, LiveTrack};
use crate::widgets::chart::{Chart, Export, Key, Table};
use egui::{Color32, Pos2, Stroke};
use egui_plot::{Line, LineStyle};
use sim::experiment::tracked::{ContactSource, TrackedMeasures, TrackedRun};
use sim::glam::DVec2;
use sim::io::palette::okabe_ito;

/// The robot's colour.
const ROBOT: Color32 = {
    let [r, g, b] = okabe_ito::BLUE;
    Color32::from_rgb(r, g, b)
};
/// The simulation's colour.
const SIMULATED: Color32 = {
    let [r, g, b] = okabe_ito::VERMILLION;
    Color32::from_rgb(r, g, b)
};

/// Where the window's *Open files…* button was drawn, noted for the status hook.
pub const OPEN_FILES: &str = "track open files";

/// What the window asks of the host.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Ask {
    /// Open the file picker.
    Pick,
    /// Load the bundled peg trial.
    Bundled,
}

/// The window's own state: the replay's clock.
#[derive(Default)]
pub struct TrackView {
    /// The replay's time, s on the tracked clock.
    time: Option<f64>,
    /// Whether the replay plays.
    playing: bool,
}

/// What the host can do for the window.
#[derive(Clone, Copy)]
pub struct Host {
    /// It can open a file picker.
    pub pick: bool,
    /// It can load the bundled peg trial.
    pub bundled: bool,
}

impl TrackView {
    /// The window's contents. Returns what the user asked of the host.
    pub fn ui(
        &mut self,
        ui: &mut egui::Ui,
        track: &mut LiveTrack,
        host: Host,
        exports: &mut Vec<Export>,
    ) -> Option<Ask> {
        let mut ask = None;
        ui.label(
            "A tracked run of a real robot beside a simulation started the way it started. \
             Drop its files on the page: the markers (t_s, m0_x_m, m0_z_m, … head first), the \
             post's force record (t_s, fx_N, fz_N) and, for other posts, a post list (x_m, \
             z_m, r_m).",
        );
        ui.horizontal_wrapped(|ui| {
            if host.pick {
                let open = ui.button("Open files…");
                crate::widgets::noted::note(ui.ctx(), OPEN_FILES, open.rect);
                if open.clicked() {
                    ask = Some(Ask::Pick);
                }
            }
            if host.bundled
                && ui
                    .button("The peg trial")
                    .on_hover_text("The real robot's one tracked post collision, 2016.")
                    .clicked()
            {
                ask = Some(Ask::Bundled);
            }
        });
        files_ui(ui, track);
        body_ui(ui, track);
        match &track.message {
            Some(Ok(said)) => {
                ui.weak(said);
            }
            Some(Err(why)) => {
                ui.colored_label(ui.visuals().error_fg_color, why);
            }
            None => {}
        }
        match track.study() {
            Some(Ok(c)) => {
                self.study_ui(ui, c, exports);
                sensitivity_ui(ui, track);
            }
            Some(Err(why)) => {
                ui.colored_label(ui.visuals().error_fg_color, why);
            }
            None => {}
        }
        ask
    }

    fn study_ui(&mut self, ui: &mut egui::Ui, c: &Computed, exports: &mut Vec<Export>) {
        let run = &c.run;
        let sim = c.matched.measures.as_ref().ok();
        let s = &c.start;
        ui.label(format!(
            "The simulation starts at t = {:.2} s, when the robot starts to move, from its \
             head and body axis ({:.1}°). The robot's S fits the gait at phase {:.0}° with \
             joints of {:.1}° (rms {:.1}° off){}; the simulation keeps its {:.1}°.",
            s.time,
            s.axis.to_degrees(),
            s.phase.to_degrees(),
            s.amplitude.to_degrees(),
            s.residual.to_degrees(),
            if s.mirrored {
                ": the mirror image of the gait's start shape, so the gait starts half a \
                 period on"
            } else {
                ""
            },
            c.matched.config.gait.amplitude.to_degrees(),
        ));
        if let Err(why) = &c.matched.measures {
            ui.colored_label(
                ui.visuals().error_fg_color,
                format!("The simulated run cannot be measured: {why}"),
            );
        }
        table_ui(ui, &c.robot, sim);
        self.replay_ui(ui, run, &c.matched.run);
        heading_chart(ui, &c.robot, sim, exports);
        if let (Some(measured), Some(simulated)) = (&run.force, &c.matched.run.force) {
            force_chart(ui, measured, simulated, exports);
        }
    }

    /// The replay: its clock, the robot and the simulated snake drawn at its time, and the key.
    fn replay_ui(&mut self, ui: &mut egui::Ui, run: &TrackedRun, sim: &TrackedRun) {
        let times = &sim.tracks.times;
        let (Some(&first), Some(&last)) = (times.first(), times.last()) else {
            return;
        };
        let t = self.clock_ui(ui, (first, last));
        draw_replay(ui, (run, sim), t, first);
        ui.horizontal_wrapped(|ui| {
            ui.colored_label(ROBOT, "● robot's markers");
            ui.colored_label(SIMULATED, "● simulated snake");
            ui.weak("Travel is to the right; faint lines are the head paths. The view follows the heads.");
        });
    }

    /// Play or pause and the time's slider over `first..=last`; moves the time on while it
    /// plays, and returns it.
    fn clock_ui(&mut self, ui: &mut egui::Ui, (first, last): (f64, f64)) -> f64 {
        let mut t = self.time.unwrap_or(first).clamp(first, last);
        ui.horizontal(|ui| {
            let label = if self.playing { "Pause" } else { "Play" };
            if ui.button(label).clicked() {
                self.playing = !self.playing;
            }
            ui.add(
                egui::Slider::new(&mut t, first..=last)
                    .text("t (s)")
                    .fixed_decimals(2),
            );
        });
        if self.playing {
            let dt = ui.input(|i| i.stable_dt).min(0.1) as f64;
            t += 4.0 * dt;
            if t >= last {
                t = last;
                self.playing = false;
            }
            ui.ctx().request_repaint();
        }
        self.time = Some(t);
        t
    }
}

/// Where the replay looks: its rectangle on the screen, the floor's point at its centre (m)
/// and its scale (pixels per m).
#[derive(Clone, Copy)]
struct ReplayView {
    /// The replay's rectangle.
    rect: egui::Rect,
    /// The floor's point at the rectangle's centre, m.
    centre: DVec2,
    /// Pixels per m.
    scale: f64,
}

impl ReplayView {
    /// A floor point on the screen: z across, x up.
    fn to_screen(self, p: DVec2) -> Pos2 {
        Pos2::new(
            self.rect.center().x + ((p.y - self.centre.y) * self.scale) as f32,
            self.rect.center().y - ((p.x - self.centre.x) * self.scale) as f32,
        )
    }
}

/// The index of the last of `times` before `t` (or the last of them).
fn index_at(times: &[f64], t: f64) -> usize {
    times.partition_point(|&s| s < t).min(times.len() - 1)
}

/// Draws the posts, and the robot and the simulated snake at time `t` with their head paths
/// from `first`, over a 10 cm scale bar.
fn draw_replay(ui: &mut egui::Ui, (run, sim): (&TrackedRun, &TrackedRun), t: f64, first: f64) {
    let width = ui.available_width().clamp(160.0, 420.0);
    let (response, painter) =
        ui.allocate_painter(egui::vec2(width, width * 0.55), egui::Sense::hover());
    let rect = response.rect;
    painter.rect_filled(rect, 4.0, ui.visuals().extreme_bg_color);
    // The view: z across, x up, one scale, 1.2 m of floor around both heads at `t`.
    let head_at =
        |tracked: &TrackedRun| tracked.tracks.markers[0][index_at(&tracked.tracks.times, t)];
    let (a, b) = (head_at(run), head_at(sim));
    let view = ReplayView {
        rect,
        centre: if a.is_finite() { (a + b) / 2.0 } else { b },
        scale: (rect.width() as f64 / 1.2).min(rect.height() as f64 / 0.66),
    };
    let painter = painter.with_clip_rect(rect);
    for post in &run.posts {
        painter.circle_filled(
            view.to_screen(post.centre),
            (post.radius * view.scale) as f32,
            ui.visuals().strong_text_color(),
        );
    }
    for (tracked, colour) in [(run, ROBOT), (sim, SIMULATED)] {
        draw_tracked(&painter, tracked, colour, (t, first), view);
    }
    scale_bar(&painter, view, ui.visuals());
}

/// Draws `tracked`'s head path from `first` faintly, and its body at `t`.
fn draw_tracked(
    painter: &egui::Painter,
    tracked: &TrackedRun,
    colour: Color32,
    (t, first): (f64, f64),
    view: ReplayView,
) {
    let path: Vec<Pos2> = tracked.tracks.markers[0]
        .iter()
        .zip(&tracked.tracks.times)
        .filter(|(p, s)| p.is_finite() && **s >= first)
        .step_by(6)
        .map(|(p, _)| view.to_screen(*p))
        .collect();
    painter.add(egui::Shape::line(
        path,
        Stroke::new(1.0, colour.gamma_multiply(0.6)),
    ));
    let i = index_at(&tracked.tracks.times, t);
    let body: Vec<Pos2> = tracked
        .tracks
        .markers
        .iter()
        .map(|m| m[i])
        .filter(|p| p.is_finite())
        .map(|p| view.to_screen(p))
        .collect();
    painter.add(egui::Shape::line(body.clone(), Stroke::new(3.0, colour)));
    for p in body {
        painter.circle_filled(p, 2.5, colour);
    }
}

/// Draws a 10 cm scale bar at the replay's bottom left.
fn scale_bar(painter: &egui::Painter, view: ReplayView, visuals: &egui::Visuals) {
    // A 10 cm scale bar.
    let bar = view.rect.left_bottom() + egui::vec2(10.0, -10.0);
    let ink = Stroke::new(2.0, visuals.text_color());
    painter.line_segment([bar, bar + egui::vec2((0.1 * view.scale) as f32, 0.0)], ink);
    painter.text(
        bar + egui::vec2(0.0, -4.0),
        egui::Align2::LEFT_BOTTOM,
        "10 cm",
        egui::FontId::proportional(11.0),
        visuals.text_color(),
    );
}

fn files_ui(ui: &mut egui::Ui, track: &mut LiveTrack) {
    let (markers, force) = track.files();
    let (markers, force) = (markers.map(str::to_owned), force.map(str::to_owned));
    ui.label(format!(
        "Markers: {}. Force record: {}.",
        markers.as_deref().unwrap_or("none yet"),
        force
            .as_deref()
            .unwrap_or("none (contacts from the markers)")
    ));
    if force.is_some() && ui.small_button("Use the markers only").clicked() {
        track.drop_force();
    }
    let Some(mut post) = track.posts.0.first().copied() else {
        return;
    };
    ui.horizontal_wrapped(|ui| {
        ui.label("First post (cm):");
        let cm = |ui: &mut egui::Ui, v: &mut f64, name: &str, range| {
            let mut c = *v * 100.0;
            ui.add(
                egui::DragValue::new(&mut c)
                    .range(range)
                    .speed(0.05)
                    .fixed_decimals(2)
                    .prefix(name),
            );
            *v = c / 100.0;
        };
        cm(ui, &mut post.centre.x, "x ", -500.0..=500.0);
        cm(ui, &mut post.centre.y, "z ", -500.0..=500.0);
        cm(ui, &mut post.radius, "r ", 0.2..=20.0);
    });
    ui.weak(format!(
        "{} post(s), from {}.",
        track.posts.0.len(),
        track.posts.1
    ));
    track.set_post(post);
}

fn table_ui(ui: &mut egui::Ui, robot: &TrackedMeasures, sim: Option<&TrackedMeasures>) {
    let reading = |v: Option<f64>| v.map_or("–".to_string(), |v| format!("{v:.2}"));
    egui::Grid::new("track_table")
        .striped(true)
        .num_columns(4)
        .show(ui, |ui| {
            ui.strong("measure");
            ui.colored_label(ROBOT, "robot");
            ui.colored_label(SIMULATED, "simulation");
            ui.strong("unit");
            ui.end_row();
            let simulated = sim.map(TrackedMeasures::readings);
            for (k, (name, unit, value)) in robot.readings().into_iter().enumerate() {
                ui.label(name);
                ui.label(reading(value));
                ui.label(reading(simulated.and_then(|s| s[k].2)));
                ui.label(if unit == "deg" { "°" } else { unit });
                ui.end_row();
            }
        });
    let source = |m: &TrackedMeasures| match m.contact_source {
        ContactSource::Force => format!(
            "the post's force above {:.2} N, and the nearest segment",
            m.force_threshold.unwrap_or(0.0)
        ),
        ContactSource::Proximity => "marker proximity alone".to_string(),
    };
    ui.weak(format!(
        "Contacts from {}. theta is the heading after the tail passed the post (line fits \
         through the head's turning points) less the heading before, from the markers' \
         centroid between the start of motion and the first contact.",
        source(robot)
    ));
}

fn heading_chart(
    ui: &mut egui::Ui,
    robot: &TrackedMeasures,
    sim: Option<&TrackedMeasures>,
    exports: &mut Vec<Export>,
) {
    let degrees = |m: &TrackedMeasures| -> Vec<[f64; 2]> {
        m.heading
            .iter()
            .map(|&(t, h)| [t, h.to_degrees()])
            .collect()
    };
    let (robot_line, sim_line) = (degrees(robot), sim.map(degrees));
    let mut keys = vec![Key::solid("robot", ROBOT)];
    keys.extend(
        sim_line
            .as_ref()
            .map(|_| Key::dashed("simulation", SIMULATED)),
    );
    Chart::new("track_heading", "t (s)", "heading (°)")
        .height(150.0)
        .keys(keys)
        .hint("The head's displacement over one period, centred on each time.")
        .show(
            ui,
            exports,
            || {
                let mut table = Table::new(&["t_s", "robot_heading_deg", "sim_heading_deg"]);
                for (k, p) in robot_line.iter().enumerate() {
                    let s = sim_line
                        .as_ref()
                        .and_then(|l| l.get(k))
                        .map_or(f64::NAN, |q| q[1]);
                    table.row(&[p[0], p[1], s]);
                }
                table
            },
            |plot| plot,
            |plot| {
                plot.line(Line::new("robot", robot_line.clone()).color(ROBOT));
                if let Some(line) = sim_line.clone() {
                    plot.line(
                        Line::new("simulation", line)
                            .color(SIMULATED)
                            .style(LineStyle::dashed_dense()),
                    );
                }
            },
        );
}

fn force_chart(
    ui: &mut egui::Ui,
    measured: &sim::experiment::tracked::ForceRecord,
    simulated: &sim::experiment::tracked::ForceRecord,
    exports: &mut Vec<Export>,
) {
    let series = |f: &sim::experiment::tracked::ForceRecord| -> Vec<[f64; 2]> {
        f.times
            .iter()
            .zip(&f.force)
            .step_by(2)
            .map(|(&t, v)| [t, v.length()])
            .collect()
    };
    let (m, s) = (series(measured), series(simulated));
    Chart::new("track_force", "t (s)", "force on the post |F| (N)")
        .height(150.0)
        .keys(vec![
            Key::solid("measured", ROBOT),
            Key::solid("simulated", SIMULATED),
        ])
        .show(
            ui,
            exports,
            || {
                let mut table = Table::new(&["t_s", "measured_N", "simulated_N"]);
                for p in &m {
                    let at = sim::experiment::tracked::force_at(simulated, p[0]);
                    table.row(&[p[0], p[1], at.map_or(f64::NAN, |f| f.length())]);
                }
                table
            },
            |plot| plot.include_y(0.0),
            |plot| {
                plot.line(Line::new("measured", m.clone()).color(ROBOT));
                plot.line(Line::new("simulated", s.clone()).color(SIMULATED));
            },
        );
}

fn sensitivity_ui(ui: &mut egui::Ui, track: &LiveTrack) {
    let Some((s, total)) = track.sensitivity() else {
        return;
    };
    let done = s.runs.len();
    ui.label(format!(
        "Sensitivity: the start turned by −4° to 4° and moved by −1 to 1 cm sideways, {done} \
         of {total} runs."
    ));
    if let (Some(theta), Some(tau)) = (s.theta, s.tau_max) {
        ui.label(format!(
            "theta {:.1}° to {:.1}° (median {:.1}°); tau_max {:.2} to {:.2} s (median {:.2} s).",
            theta.min.to_degrees(),
            theta.max.to_degrees(),
            theta.median.to_degrees(),
            tau.min,
            tau.max,
            tau.median
        ));
    }
    if done < total {
        ui.add(egui::ProgressBar::new(done as f32 / total as f32));
    }
}

/// Which body the simulation is given: a named one, or the lab's set-up's.
fn body_ui(ui: &mut egui::Ui, track: &mut LiveTrack) {
    ui.horizontal_wrapped(|ui| {
        ui.label("The simulation's body:");
        for body in sim::Body::ALL {
            let label = match body {
                sim::Body::Robot => "the real robot's",
                sim::Body::Paper => "the paper's simulation's",
            };
            ui.selectable_value(&mut track.body, Some(body), label)
                .on_hover_text(body.describe());
        }
        ui.selectable_value(&mut track.body, None, "the lab's set-up's")
            .on_hover_text("The robot and joint amplitude set up in the lab.");
    });
    if track.body == Some(sim::Body::Robot) {
        ui.weak(
            "The real robot's own body: 5.8 cm segments (its markers' spacing), 3.7 cm wide, \
             1.13 kg, at the 40° it was commanded and its joints reach, with each segment's \
             wheels 6.25 mm ahead of its middle (calibrated on its free run). The paper's \
             simulation used 5.1 cm segments at 0.605 rad, with the wheels at the middles.",
        );
    }
}
