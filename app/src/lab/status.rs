//! The status hook: after each frame the host is told `(key, value)` pairs (the page sets
//! them as `data-` attributes on the canvas; see docs/links-and-hooks.md).

use super::elsewhere;
use super::layout::RunButton;
use super::messages::Messages;
use super::offer::Offered;
use super::places::Places;
use super::runs::Runs;
use super::scene::Seen;
use super::windows::Windows;
use crate::arena::Camera;
use crate::host::startup::StatusSink;
use crate::views::View;
use std::collections::HashMap;

/// The host's status hook, if it has one, the frames drawn, and what the hook was last told.
pub(super) struct Status {
    sink: Option<StatusSink>,
    frames: u64,
    /// Each key's value as last told: a key is told again only when its value changes (the
    /// page sets each as an attribute of the canvas).
    told: HashMap<String, String>,
    /// The finished ensemble's figures (its serial number with them), worked out once.
    finished: Option<(u64, Vec<(&'static str, String)>)>,
}

/// The notices over the arena this frame that offer a choice: kept trials
/// (`super::offer`), and another tab's run (`super::elsewhere`).
pub(super) struct Offers {
    /// The offer of kept trials.
    pub kept: Option<Offered>,
    /// The notice of another tab's run.
    pub elsewhere: Option<elsewhere::Shown>,
}

/// How the lab is laid out this frame (see `super::layout`), for the hook.
pub(super) struct Layout {
    /// The phone layout.
    pub narrow: bool,
    /// Whether the controls' sheet is open (phone layout).
    pub sheet_open: bool,
    /// Where the bar's *Controls* button is (phone layout).
    pub controls: Option<egui::Rect>,
    /// Where the run button is.
    pub run: Option<RunButton>,
    /// Where the prediction prompt's first choice is, while the prompt is open.
    pub first_guess: Option<egui::Rect>,
    /// The guess beside what the finished trials say.
    pub prediction: Option<String>,
}

impl Status {
    /// Reports to `sink`.
    pub fn new(sink: Option<StatusSink>) -> Self {
        Self {
            sink,
            frames: 0,
            told: HashMap::new(),
            finished: None,
        }
    }

    /// Reports the hook's values; `cpu` is the app's own time in the last frame, s. `seen` and
    /// `run` say where the arena, the robot's head and the run button were drawn.
    #[expect(
        clippy::too_many_arguments,
        reason = "each is one part of the lab it reports"
    )]
    pub fn report(
        &mut self,
        ctx: &egui::Context,
        cpu: Option<f32>,
        runs: &Runs,
        windows: &Windows,
        config: &sim::Config,
        messages: &Messages,
        offers: &Offers,
        (seen, layout, camera): (Option<&Seen>, Layout, Camera),
    ) {
        let (Some(host), told, finished) = (&mut self.sink, &mut self.told, &mut self.finished)
        else {
            return;
        };
        let mut sink = |key: &str, value: &str| {
            if told.get(key).map(String::as_str) != Some(value) {
                told.insert(key.to_owned(), value.to_owned());
                host(key, value);
            }
        };
        self.frames += 1;
        report_frame(&mut sink, cpu, self.frames);
        report_live(&mut sink, runs, config);
        report_ensemble(&mut sink, runs);
        report_finished(&mut sink, runs, finished);
        report_field(&mut sink, runs);
        report_windows(&mut sink, windows, runs);
        report_replay(&mut sink, runs);
        let places = Places::new(ctx);
        report_layout(&mut sink, &places, seen, &layout);
        report_contacts(&mut sink, runs, camera);
        super::status_runs::report_robots(&mut sink, &places, windows);
        super::status_runs::report_pairs(&mut sink, runs);
        super::status_runs::report_design(&mut sink, &places, runs);
        sink(
            "run-visible",
            &layout
                .run
                .is_some_and(|r| r.shown && places.clear(r.rect.center()))
                .to_string(),
        );
        report_offer(&mut sink, &places, offers.kept.as_ref());
        report_elsewhere(&mut sink, &places, offers.elsewhere.as_ref());
        report_posts_and_messages(&mut sink, config, messages);
    }
}

/// Tells the app's own time in the last frame, the frames drawn, and, on the first, that the
/// lab is ready.
fn report_frame(sink: &mut impl FnMut(&str, &str), cpu: Option<f32>, frames: u64) {
    if let Some(cpu) = cpu {
        sink("cpu-ms", &format!("{:.2}", cpu * 1e3));
    }
    sink("frames", &frames.to_string());
    if frames == 1 {
        sink("ready", "true");
    }
}

/// Tells the live run's time and joint error, the engine, the body's segments and waves, and
/// how the posts yield and how far the live run has moved them.
fn report_live(sink: &mut impl FnMut(&str, &str), runs: &Runs, config: &sim::Config) {
    let time = runs.live.as_ref().map_or(0.0, |r| r.sim().time());
    sink("sim-time", &format!("{time:.2}"));
    // The live robot's largest joint departure from the gait, degrees; empty on an engine
    // whose shape is the gait.
    let error = runs
        .live
        .as_ref()
        .and_then(|r| crate::arena::tracking_errors(r.sim()))
        .map(|e| e.into_iter().fold(0.0f64, f64::max));
    sink(
        "joint-error-deg",
        &error.map_or(String::new(), |e| format!("{e:.2}")),
    );
    sink("engine", config.physics.integrator.engine.name());
    let physics = &config.physics;
    sink("segments", &physics.robot.segment_count().to_string());
    sink("waves", &physics.gait.waves.to_string());
    sink("post-give", crate::setup::give::name_of(physics.give));
    // Each post's trail starts where it stood.
    let moved = runs.live.as_ref().map_or(0.0, |r| {
        r.post_trails()
            .iter()
            .flat_map(|(_, trail)| trail.iter().map(|p| p.distance(trail[0])))
            .fold(0.0, f64::max)
    });
    sink("post-moved-cm", &format!("{:.2}", moved * 100.0));
}

/// Tells the ensemble's progress and its workers' figures, while there is one.
fn report_ensemble(sink: &mut impl FnMut(&str, &str), runs: &Runs) {
    sink(
        "store",
        &runs
            .store_room()
            .map_or(String::new(), |(used, most)| format!("{used}/{most}")),
    );
    if let Some(run) = &runs.ensemble {
        sink("trials", &run.figures().done.to_string());
        sink("trials-resumed", &run.resumed().to_string());
        let lit = run.ensemble().counts.iter().filter(|&&c| c > 0).count();
        sink("map-lit", &lit.to_string());
        if run.finished() {
            sink(
                "fingerprint",
                &format!("{:016x}", run.ensemble().fingerprint()),
            );
        }
        sink("workers", &runs.workers().unwrap_or(0).to_string());
        if let Some(ms) = run.figures().worker_ms {
            sink("worker-ms", &format!("{ms:.1}"));
            sink(
                "worker-busy-s",
                &format!("{:.3}", run.figures().worker_busy_s),
            );
        }
    }
}

/// Tells what a finished ensemble's trials say, worked out once per ensemble: the spread
/// `theta_70` and the most common scattering angle (2-degree bins), and the fit of the head
/// trials' turn to their contact duration.
fn report_finished(
    sink: &mut impl FnMut(&str, &str),
    runs: &Runs,
    finished: &mut Option<(u64, Vec<(&'static str, String)>)>,
) {
    let Some(run) = runs.ensemble.as_ref().filter(|r| r.finished()) else {
        for key in FINISHED_KEYS {
            sink(key, "");
        }
        return;
    };
    if finished
        .as_ref()
        .is_none_or(|(serial, _)| *serial != runs.serial)
    {
        let omega = run.setup().physics.gait.omega();
        *finished = Some((runs.serial, finished_figures(run.ensemble(), omega)));
    }
    for (key, value) in finished.iter().flat_map(|(_, figures)| figures) {
        sink(key, value);
    }
}

/// The keys [`report_finished`] tells (empty while no ensemble has finished).
const FINISHED_KEYS: [&str; 4] = ["theta-70-deg", "theta-peak-deg", "turn-slope-deg", "turn-r"];

/// The figures [`report_finished`] tells, as `(key, value)`, in the order of
/// [`FINISHED_KEYS`].
fn finished_figures(ensemble: &sim::Ensemble, omega: f64) -> Vec<(&'static str, String)> {
    let stats = ensemble.statistics(omega, 1);
    let degrees = |v: f64| format!("{:.2}", v.to_degrees());
    let h = &stats.theta_all;
    let peak = h
        .counts
        .iter()
        .enumerate()
        .max_by(|a, b| a.1.total_cmp(b.1))
        .map(|(i, _)| (h.edges[i] + h.edges[i + 1]) / 2.0);
    let fit = stats.theta_vs_omega_tau;
    vec![
        (
            "theta-70-deg",
            stats.theta_70.map_or(String::new(), |e| degrees(e.value)),
        ),
        ("theta-peak-deg", peak.map_or(String::new(), degrees)),
        (
            "turn-slope-deg",
            fit.map_or(String::new(), |f| degrees(f.slope)),
        ),
        (
            "turn-r",
            fit.map_or(String::new(), |f| format!("{:.3}", f.r)),
        ),
    ]
}

/// Tells the field run's progress, outcomes, spread rate and prediction, while there is one.
fn report_field(sink: &mut impl FnMut(&str, &str), runs: &Runs) {
    if let Some(field) = &runs.field {
        let f = field.figures();
        sink("workers", &runs.workers().unwrap_or(0).to_string());
        sink("field-reference", &f.reference_done.to_string());
        sink("trials", &f.done.to_string());
        let [crossed, trapped, sideways, other] = f.outcomes;
        sink(
            "field-outcomes",
            &format!("{crossed},{trapped},{sideways},{other}"),
        );
        sink("map-lit", &f.lit.to_string());
        sink(
            "field-spread-rate",
            &f.spread_rate.map_or(String::new(), |r| format!("{r:.5}")),
        );
        sink(
            "field-prediction",
            &f.prediction
                .map_or(String::new(), |p| format!("{:.5}", p.value)),
        );
        sink(
            "field-prediction-interval",
            &f.prediction
                .map_or(String::new(), |p| format!("{:.5},{:.5}", p.low, p.high)),
        );
    }
}

/// Tells what the open windows show: the live track, the model's allowed fraction, the
/// results' trials and the sweep.
fn report_windows(sink: &mut impl FnMut(&str, &str), windows: &Windows, runs: &Runs) {
    windows.tracks.live.report(sink);
    sink("learn-step", &windows.learn.step().to_string());
    let open: Vec<&str> = windows.views.iter().map(View::key).collect();
    sink("views-open", &open.join(","));
    if let Some(allowed) = windows.states.allowed_fraction() {
        sink("model-allowed", &format!("{allowed:.4}"));
    }
    let views = windows.views;
    if let Some(used) = windows
        .results
        .used()
        .filter(|_| views.contains(View::Results))
    {
        sink("results-used", &used.to_string());
    }
    if views.contains(View::Sweep) {
        sink("sweep-points", &windows.sweep.points().len().to_string());
        let d = windows
            .sweep
            .fit()
            .map_or(String::new(), |f| format!("{:.3}", f.d * 100.0));
        sink("sweep-d-cm", &d);
        sink("sweep-running", &runs.sweep.is_some().to_string());
    }
}

/// Tells the trial being replayed and its time, and how many workers have been replaced.
fn report_replay(sink: &mut impl FnMut(&str, &str), runs: &Runs) {
    if let Some(replay) = &runs.replay {
        sink("replay", &replay.index.to_string());
        let time = replay.run.sim().map_or(0.0, sim::Simulation::time);
        sink("replay-time", &format!("{time:.2}"));
    }
    if let Some(replaced) = runs.workers_replaced() {
        sink("workers-replaced", &replaced.to_string());
    }
}

/// Tells where the head, the prompt, the sheet's and run buttons, the track's files, the
/// results' save button and the focus are, and the layout's state.
fn report_layout(
    sink: &mut impl FnMut(&str, &str),
    places: &Places<'_>,
    seen: Option<&Seen>,
    layout: &Layout,
) {
    let ctx = places.ctx;
    let at = |r: egui::Rect| places.at(r);
    let head = seen.and_then(|s| s.head.filter(|h| s.rect.contains(*h)));
    sink("head-at", &head.map_or(String::new(), |p| places.point(p)));
    sink(
        "head-visible",
        &head.is_some_and(|p| places.clear(p)).to_string(),
    );
    let run = layout.run;
    sink("layout", if layout.narrow { "phone" } else { "wide" });
    sink(
        "theme",
        if ctx.theme() == egui::Theme::Dark {
            "dark"
        } else {
            "light"
        },
    );
    sink("asking", &layout.first_guess.is_some().to_string());
    sink(
        "first-guess-at",
        &layout.first_guess.map_or(String::new(), at),
    );
    sink("prediction", layout.prediction.as_deref().unwrap_or(""));
    // Whether the whole of the guess's answer is on the screen.
    let said = crate::widgets::noted::take::<egui::Rect>(ctx, super::controls::PREDICTION);
    sink(
        "prediction-visible",
        &said
            .is_some_and(|r| ctx.content_rect().contains_rect(r) && places.clear(r.center()))
            .to_string(),
    );
    sink("sheet-open", &layout.sheet_open.to_string());
    sink("controls-at", &layout.controls.map_or(String::new(), at));
    sink("run-at", &run.map_or(String::new(), |r| at(r.rect)));
    sink("run-focused", &run.is_some_and(|r| r.focused).to_string());
    // The lowest edge of any window, so a test can tell that every window fits the screen.
    let bottom = ctx.memory(|m| {
        m.areas()
            .visible_layer_ids()
            .into_iter()
            .filter(|l| l.order == egui::Order::Middle)
            .filter_map(|l| m.area_rect(l.id))
            .map(|r| r.bottom())
            .fold(None, |lowest: Option<f32>, b| {
                Some(lowest.map_or(b, |l| l.max(b)))
            })
    });
    sink(
        "windows-bottom",
        &bottom.map_or(String::new(), |b| format!("{:.0}", b * places.zoom)),
    );
    report_buttons(sink, places);
    sink(
        "model-path-points",
        &seen.map_or(String::new(), |s| s.model_path.to_string()),
    );
    let focus = ctx
        .memory(|m| m.focused())
        .and_then(|id| ctx.read_response(id));
    sink("focus-at", &focus.map_or(String::new(), |r| at(r.rect)));
}

/// Tells where the playback buttons, Learn's buttons, the track's *Open files…* and the
/// results' *Save as PNG* were drawn this frame (empty where they were not).
fn report_buttons(sink: &mut impl FnMut(&str, &str), places: &Places<'_>) {
    let ctx = places.ctx;
    let noted = super::controls::PLAYBACK_BUTTONS
        .into_iter()
        .chain(crate::learn::BUTTONS)
        .chain([("track-open-files", crate::views::track::OPEN_FILES)]);
    for (key, name) in noted {
        let rect = crate::widgets::noted::take::<egui::Rect>(ctx, name);
        sink(key, &rect.map_or(String::new(), |r| places.at(r)));
    }
    sink(
        "save-results-at",
        &super::windows::save_button_at(ctx, "results.png").map_or(String::new(), |r| places.at(r)),
    );
    let add_box =
        crate::widgets::noted::take::<egui::Rect>(ctx, crate::setup::custom_panel::ADD_BOX);
    sink(
        "add-box-at",
        &add_box.map_or(String::new(), |r| places.at(r)),
    );
    for (key, name) in [
        ("turn-handle-at", crate::arena::TURN_HANDLE),
        ("size-handle-at", crate::arena::SIZE_HANDLE),
    ] {
        let at = crate::widgets::noted::take::<egui::Pos2>(ctx, name);
        sink(key, &at.map_or(String::new(), |p| places.point(p)));
    }
}

/// Tells when the live run's head and last contacts were, and the camera's scale.
fn report_contacts(sink: &mut impl FnMut(&str, &str), runs: &Runs, camera: Camera) {
    let live = runs.live.as_ref();
    let seconds = |t: Option<f64>| t.map_or(String::new(), |t| format!("{t:.2}"));
    sink(
        "head-contact",
        &seconds(live.and_then(crate::live::LiveRun::head_contact)),
    );
    sink(
        "last-contact",
        &seconds(live.and_then(crate::live::LiveRun::last_contact)),
    );
    sink("camera-scale", &format!("{:.1}", camera.scale));
}

/// Tells where the lab stands with another tab's run of its set-up (`asked`, `watching`,
/// `stopped`, or nothing), and where the notice's buttons are.
fn report_elsewhere(
    sink: &mut impl FnMut(&str, &str),
    places: &Places<'_>,
    shown: Option<&elsewhere::Shown>,
) {
    sink("elsewhere", shown.map_or("", |s| s.state.name()));
    sink(
        "watch-at",
        &shown
            .and_then(|s| s.watch)
            .map_or(String::new(), |r| places.at(r)),
    );
    sink(
        "take-over-at",
        &shown.map_or(String::new(), |s| places.at(s.take_over)),
    );
}

/// Tells the offer of kept trials: "kept/total", and where its buttons are.
fn report_offer(sink: &mut impl FnMut(&str, &str), places: &Places<'_>, offer: Option<&Offered>) {
    sink(
        "kept",
        &offer.map_or(String::new(), |o| {
            format!("{}/{}", o.kept.kept, o.kept.total)
        }),
    );
    sink(
        "resume-at",
        &offer.map_or(String::new(), |o| places.at(o.resume)),
    );
    sink(
        "start-over-at",
        &offer.map_or(String::new(), |o| places.at(o.start_over)),
    );
}

/// Tells how many posts the set-up has, and the message and notice shown.
fn report_posts_and_messages(
    sink: &mut impl FnMut(&str, &str),
    config: &sim::Config,
    messages: &Messages,
) {
    sink(
        "posts",
        &crate::setup::posts_cache::posts(&config.physics.posts)
            .len()
            .to_string(),
    );
    sink("message", messages.message.as_deref().unwrap_or(""));
    sink("notice", messages.notice.as_deref().unwrap_or(""));
}
