//! A tracked run in the lab: the files the user brought (a marker file, the post's force
//! record, a post list), read with `sim::io::markers`, and the study beside it
//! (`sim::experiment::matched::Study`): the robot's measures and the start-matched
//! simulation at once, then the sensitivity runs, one a frame.
//!
//! A bad file changes nothing but the message, which names the file, the line and the column.

use sim::experiment::free_run::Tracks;
use sim::experiment::matched::{self, MatchedRun, Offset, Sensitivity, StartMatch};
use sim::experiment::tracked::{ForceRecord, TrackedMeasures, TrackedRun};
use sim::glam::DVec2;
use sim::io::markers;
use sim::world::Post;
use sim::{Body, PhysicsConfig};
use std::cell::RefCell;
use std::rc::Rc;

/// A file the host read for the lab: its name and its text, or why it could not be read.
#[derive(Clone, Debug, PartialEq)]
pub struct Incoming {
    /// The file's name.
    pub name: String,
    /// Its text, or why there is none.
    pub text: Result<String, String>,
}

/// Where the host puts files it read (a file picker's, a fetched bundled run); the lab takes
/// them each frame.
pub type Inbox = Rc<RefCell<Vec<Incoming>>>;

/// The peg trial's post, from `data/robot/README.md`: centre `(0.008605, 0.497101)` m, diameter
/// 4.445 cm.
pub const PEG_POST: Post = Post {
    centre: DVec2::new(0.008605, 0.497101),
    radius: 0.022225,
};

/// The study, as far as it has got.
#[derive(Debug)]
pub struct Computed {
    /// The tracked run as it was studied (its files and posts then).
    pub run: TrackedRun,
    /// The robot's measures.
    pub robot: TrackedMeasures,
    /// How the simulation was started.
    pub start: StartMatch,
    /// The start-matched simulation.
    pub matched: MatchedRun,
    /// The sensitivity runs done so far.
    pub offsets: Vec<MatchedRun>,
}

/// The tracked run's files and study.
pub struct LiveTrack {
    markers: Option<(String, Tracks)>,
    force: Option<(String, ForceRecord)>,
    /// The posts, and where they came from.
    pub posts: (Vec<Post>, String),
    /// The last file's outcome: what was read, or why not.
    pub message: Option<Result<String, String>>,
    study: Option<Result<Computed, String>>,
    /// The body the study gives the simulation: a named one (the real robot's own, unless
    /// the user picks another), or the lab's set-up's if `None`.
    pub body: Option<Body>,
    /// The lab's physics and the body the study ran with, to see when what it uses changes.
    basis: Option<(PhysicsConfig, Option<Body>)>,
    /// The physics the study ran with: the lab's, with the body in place.
    used: Option<PhysicsConfig>,
    dirty: bool,
}

impl Default for LiveTrack {
    fn default() -> Self {
        Self {
            markers: None,
            force: None,
            posts: (
                vec![PEG_POST],
                "the peg trial's post (data/robot/README.md)".into(),
            ),
            message: None,
            study: None,
            body: Some(Body::Robot),
            basis: None,
            used: None,
            dirty: false,
        }
    }
}

/// What kind of file a header says it is.
enum Kind {
    Markers,
    Force,
    Posts,
}

fn kind_of(text: &str) -> Option<Kind> {
    let header = text
        .lines()
        .find(|l| !l.trim().is_empty())?
        .replace(' ', "");
    if header.starts_with("t_s,m0_x_m") {
        Some(Kind::Markers)
    } else if header.starts_with("t_s,fx_N") {
        Some(Kind::Force)
    } else if header.starts_with("x_m,z_m") {
        Some(Kind::Posts)
    } else {
        None
    }
}

/// Whether a start-matched run of `a` and of `b` is the same: all but what it replaces (the
/// posts, the gait's frequency and phase). Compared in place, not cloned, as it runs each frame
/// and a field's posts can be many.
fn same_basis(a: &PhysicsConfig, b: &PhysicsConfig) -> bool {
    a.robot == b.robot
        && a.gait.amplitude == b.gait.amplitude
        && a.medium == b.medium
        && a.post_friction == b.post_friction
        && a.integrator == b.integrator
}

/// Whether a study of the lab's `physics` with `body` is the one that ran on `basis`.
fn same_study(
    basis: &(PhysicsConfig, Option<Body>),
    physics: &PhysicsConfig,
    body: Option<Body>,
) -> bool {
    basis.1 == body && same_basis(&basis.0, physics)
}

impl LiveTrack {
    /// Reads a file the user brought. The file's header says what it is.
    pub fn receive(&mut self, file: Incoming) {
        let name = file.name;
        let text = match file.text {
            Ok(text) => text,
            Err(why) => {
                self.message = Some(Err(format!("{name}: {why}")));
                return;
            }
        };
        let outcome = match kind_of(&text) {
            Some(Kind::Markers) => markers::parse(&text).map(|tracks| {
                let said = format!(
                    "{name}: {} frames of {} markers, {:.1} s.",
                    tracks.times.len(),
                    tracks.markers.len(),
                    tracks.times.last().unwrap_or(&0.0) - tracks.times.first().unwrap_or(&0.0)
                );
                self.markers = Some((name.clone(), tracks));
                said
            }),
            Some(Kind::Force) => markers::parse_force(&text).map(|force| {
                let said = format!("{name}: a force record of {} samples.", force.times.len());
                self.force = Some((name.clone(), force));
                said
            }),
            Some(Kind::Posts) => markers::parse_posts(&text).map(|posts| {
                let said = format!("{name}: {} posts.", posts.len());
                self.posts = (posts, name.clone());
                said
            }),
            None => {
                self.message = Some(Err(format!(
                    "{name}: line 1 is not the header of a marker file (t_s,m0_x_m,...), a \
                     force record (t_s,fx_N,fz_N) or a post list (x_m,z_m,r_m)."
                )));
                return;
            }
        };
        match outcome {
            Ok(said) => {
                self.message = Some(Ok(said));
                self.dirty = true;
            }
            Err(e) => self.message = Some(Err(format!("{name}: {e}"))),
        }
    }

    /// Sets the first post (the others stay).
    pub fn set_post(&mut self, post: Post) {
        if self.posts.0.first() != Some(&post) {
            match self.posts.0.first_mut() {
                Some(first) => *first = post,
                None => self.posts.0.push(post),
            }
            self.posts.1 = "set here".into();
            self.dirty = true;
        }
    }

    /// The files read, by name: markers and force.
    pub fn files(&self) -> (Option<&str>, Option<&str>) {
        (
            self.markers.as_ref().map(|(n, _)| n.as_str()),
            self.force.as_ref().map(|(n, _)| n.as_str()),
        )
    }

    /// Drops the force record, so that contacts come from the markers.
    pub fn drop_force(&mut self) {
        if self.force.take().is_some() {
            self.dirty = true;
        }
    }

    /// The tracked run as read now (a copy; the study keeps its own in [`Computed::run`]).
    pub fn run(&self) -> Option<TrackedRun> {
        let (_, tracks) = self.markers.as_ref()?;
        Some(TrackedRun {
            tracks: tracks.clone(),
            posts: self.posts.0.clone(),
            force: self.force.as_ref().map(|(_, f)| f.clone()),
            heading: None,
        })
    }

    /// The study so far, or why there is none.
    pub fn study(&self) -> Option<Result<&Computed, &str>> {
        self.study
            .as_ref()
            .map(|s| s.as_ref().map_err(String::as_str))
    }

    /// The sensitivity over the runs done, and how many there are to do.
    pub fn sensitivity(&self) -> Option<(Sensitivity, usize)> {
        let Some(Ok(c)) = &self.study else {
            return None;
        };
        Some((Sensitivity::of(&c.offsets), matched::offsets().len()))
    }

    /// Does this frame's share of the study with the lab's `physics` (its body replaced by
    /// [`Self::body`], if one is named): everything but the sensitivity at once when the
    /// files, the body or the physics changed, then one sensitivity run.
    pub fn step(&mut self, physics: &PhysicsConfig) {
        let same = |b: &(PhysicsConfig, Option<Body>)| same_study(b, physics, self.body);
        if !self.basis.as_ref().is_some_and(same) && self.markers.is_some() {
            self.dirty = true;
        }
        if self.dirty {
            self.dirty = false;
            let used = match self.body {
                Some(body) => physics.clone().with_body(body),
                None => physics.clone(),
            };
            self.study = self.run().map(|run| start_study(&used, run));
            self.basis = Some((physics.clone(), self.body));
            self.used = Some(used);
            return;
        }
        let (Some(Ok(c)), Some(physics)) = (&mut self.study, &self.used) else {
            return;
        };
        let all = matched::offsets();
        let Some(&offset) = all.get(c.offsets.len()) else {
            return;
        };
        match matched::run_matched(physics, &c.run, &c.start, c.robot.gait.period, offset) {
            Ok(r) => c.offsets.push(r),
            Err(e) => self.study = Some(Err(format!("a sensitivity run: {e}"))),
        }
    }

    /// Tells the status hook what the study holds: `track-theta` and `track-tau-max` (the
    /// robot's, degrees and s), `track-sim-theta`, `track-sensitivity` (runs done) and
    /// `track-sim-band` (the sensitivity runs' theta, `min,max` degrees), `track-body` (the
    /// body's name, or `lab` for the lab's set-up's), `track-message` (the
    /// last file's outcome, `error: ...` if it was refused), or
    /// `track-error` if the run could not be studied.
    pub fn report(&self, sink: &mut impl FnMut(&str, &str)) {
        match &self.message {
            Some(Ok(said)) => sink("track-message", said),
            Some(Err(why)) => sink("track-message", &format!("error: {why}")),
            None => {}
        }
        let c = match &self.study {
            Some(Ok(c)) => c,
            Some(Err(why)) => return sink("track-error", why),
            None => return,
        };
        sink("track-body", self.body.map_or("lab", Body::name));
        let m = &c.robot.measures;
        sink("track-theta", &format!("{:.2}", m.theta.to_degrees()));
        sink("track-tau-max", &format!("{:.3}", m.tau_max));
        if let Ok(s) = &c.matched.measures {
            sink(
                "track-sim-theta",
                &format!("{:.2}", s.measures.theta.to_degrees()),
            );
        }
        sink("track-sensitivity", &c.offsets.len().to_string());
        if let Some(band) = self.sensitivity().and_then(|(s, _)| s.theta) {
            sink(
                "track-sim-band",
                &format!("{:.2},{:.2}", band.min.to_degrees(), band.max.to_degrees()),
            );
        }
    }

    /// Whether work is left for later frames.
    pub fn busy(&self) -> bool {
        self.dirty
            || matches!(&self.study, Some(Ok(c)) if c.offsets.len() < matched::offsets().len())
    }
}

fn start_study(physics: &PhysicsConfig, run: TrackedRun) -> Result<Computed, String> {
    let (robot, start) = matched::Study::measure(physics, &run).map_err(|e| e.to_string())?;
    let matched = matched::run_matched(physics, &run, &start, robot.gait.period, Offset::default())
        .map_err(|e| format!("the simulation: {e}"))?;
    Ok(Computed {
        run,
        robot,
        start,
        matched,
        offsets: Vec::new(),
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    fn file(name: &str, text: &str) -> Incoming {
        Incoming {
            name: name.into(),
            text: Ok(text.into()),
        }
    }

    #[test]
    fn a_bad_file_changes_nothing_but_the_message() {
        let mut track = LiveTrack::default();
        track.receive(file("a.csv", "t_s,m0_x_m,m0_z_m\n0,0,0\n0.1,0,0.01\n"));
        assert!(matches!(track.message, Some(Ok(_))));
        let before = track.run();
        for (name, text) in [
            ("b.csv", "t_s,m0_x_m,m0_z_m\n0,0,0\n0.1,x,0\n"),
            ("c.csv", "hello\n"),
            ("d.csv", ""),
            ("e.csv", "t_s,fx_N,fz_N\n0,1\n"),
        ] {
            track.receive(file(name, text));
            let said = track.message.clone().expect("a message");
            assert!(
                said.as_ref().is_err_and(|e| e.starts_with(name)),
                "{said:?}"
            );
            assert_eq!(track.run(), before, "{name} changed the run");
        }
        let said = track.message.clone().expect("said");
        assert_eq!(said, Err("e.csv: line 2: 2 cells, expected 3".to_string()));
    }

    #[test]
    fn a_named_body_is_the_same_basis_frame_after_frame() {
        let lab = PhysicsConfig::default();
        for body in [Some(Body::Robot), Some(Body::Paper), None] {
            let basis = (lab.clone(), body);
            assert!(same_study(&basis, &lab, body), "{body:?}");
        }
        // And a change the study uses is not.
        let basis = (lab.clone(), Some(Body::Robot));
        let mut moved = lab.clone();
        moved.post_friction = 0.3;
        assert!(!same_study(&basis, &moved, Some(Body::Robot)));
        assert!(
            !same_study(&basis, &lab, None),
            "the lab's own body differs"
        );
    }

    #[test]
    fn a_run_too_short_to_measure_says_why() {
        let mut track = LiveTrack::default();
        track.receive(file("a.csv", "t_s,m0_x_m,m0_z_m\n0,0,0\n0.1,0,0.01\n"));
        track.step(&PhysicsConfig::default());
        let why = track.study().expect("studied").expect_err("too short");
        assert!(why.contains("markers"), "{why}");
    }
}
