//! A simulation started the way a tracked run started: the head where the robot's head stood,
//! the head segment's heading, and the gait's phase fitted to the robot's joint angles. The
//! simulated run is then recorded as the robot was (the same fourteen markers and the force on
//! the post) and measured by the same [`tracked::measure`].
//!
//! Handedness: the tracked "S" can be the mirror image of the gait's start shape. A mirrored
//! serpenoid is the same wave half a period on (`-sin x = sin(x + pi)`), so the fit of the
//! phase absorbs it; [`StartMatch::mirrored`] says when it did.

use super::free_run::Tracks;
use super::recording::Measures;
use super::tracked::{self, ForceRecord, TrackError, TrackedMeasures, TrackedRun};
use crate::physics::{PhysicsConfig, SimError, Simulation, StartPose};
use crate::world::PostLayout;
use glam::DVec2;
use serde::{Deserialize, Serialize};
use std::f64::consts::{PI, TAU};

/// The pose and gait phase that match a tracked run's start.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct StartMatch {
    /// The tracked time the simulation starts at (the start of motion), s.
    pub time: f64,
    /// The head point `(x, z)`, m.
    pub head: DVec2,
    /// The head segment's heading, rad from `+z` toward `+x`.
    pub heading: f64,
    /// The heading of the body's axis (the markers' principal axis, toward the head), rad.
    /// The simulation is turned so that its start shape's axis has this heading.
    pub axis: f64,
    /// The gait's phase that best fits the joint angles, rad in `(-pi, pi]`.
    pub phase: f64,
    /// The fitted joint amplitude, rad (the simulation keeps its configured amplitude).
    pub amplitude: f64,
    /// Whether the tracked S is the mirror image of the gait's start shape (`|phase| > pi/2`).
    pub mirrored: bool,
    /// Root mean square of the joint angles about the fit, rad.
    pub residual: f64,
}

/// The longest a start-matched simulation runs, s from its start (a trial's default time cap).
pub const MAX_SIMULATED: f64 = 120.0;

/// A change to the start, for the sensitivity study.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct Offset {
    /// Added to the heading, rad.
    pub heading: f64,
    /// The head moved sideways (toward `+x` of the heading), m.
    pub lateral: f64,
    /// Added to the fitted gait phase, rad.
    #[serde(default, skip_serializing_if = "is_zero")]
    pub phase: f64,
    /// Added to the joint amplitude, rad.
    #[serde(default, skip_serializing_if = "is_zero")]
    pub amplitude: f64,
}

fn is_zero(v: &f64) -> bool {
    *v == 0.0
}

/// How far the sensitivity study moves the gait's phase either way, rad: the joints' own phases
/// scatter by up to 3 degrees about the commanded wave in the free run.
pub const PHASE_UNCERTAINTY: f64 = 5.0 * PI / 180.0;

/// How far it moves the joint amplitude either way, rad: the free run's joints reach 38.4 to
/// 41.9 degrees where 40 were commanded.
pub const AMPLITUDE_UNCERTAINTY: f64 = 1.5 * PI / 180.0;

/// A start-matched simulation and its measures.
#[derive(Clone, Debug)]
pub struct MatchedRun {
    /// The start offset it ran with.
    pub offset: Offset,
    /// The physics it ran (posts and gait from the tracked run).
    pub config: PhysicsConfig,
    /// Its markers and post force, on the tracked run's clock.
    pub run: TrackedRun,
    /// Its measures, read as the tracked run's are.
    pub measures: Result<TrackedMeasures, TrackError>,
}

/// The angle of joint `k`'s two segments in `tracks` at frame `i`: the turn from segment
/// `k - 1`'s axis to segment `k`'s, each pointing toward the head.
fn joint_angle(markers: &[Vec<DVec2>], k: usize, i: usize) -> f64 {
    let axis = |s: usize| markers[s][i] - markers[s + 1][i];
    let (front, back) = (axis(k - 1), axis(k));
    libm::atan2(front.perp_dot(back), front.dot(back))
}

/// Fits the start of `tracks` (gaps filled) at `onset` s to the serpenoid of `joints` joints.
pub fn match_start(tracks: &Tracks, onset: f64, joints: usize) -> StartMatch {
    let i = tracks
        .times
        .partition_point(|&t| t < onset)
        .min(tracks.times.len() - 1);
    // The robot stands still before it moves: average the last half second of the stand.
    let first = tracks.times.partition_point(|&t| t < onset - 0.5).min(i);
    let frames = first..=i;
    let n = frames.clone().count() as f64;
    let mean_of = |m: usize| frames.clone().map(|j| tracks.markers[m][j]).sum::<DVec2>() / n;
    let markers: Vec<Vec<DVec2>> = (0..joints + 2).map(|m| vec![mean_of(m)]).collect();
    let angles: Vec<f64> = (1..=joints).map(|k| joint_angle(&markers, k, 0)).collect();
    // zeta_k = A sin(2 pi k / N + phase) = a sin(2 pi k / N) + b cos(2 pi k / N).
    let (mut ss, mut sc, mut cc, mut ys, mut yc) = (0.0, 0.0, 0.0, 0.0, 0.0);
    for (k, &y) in angles.iter().enumerate() {
        let (s, c) = libm::sincos(TAU * (k + 1) as f64 / joints as f64);
        (ss, sc, cc, ys, yc) = (ss + s * s, sc + s * c, cc + c * c, ys + y * s, yc + y * c);
    }
    let det = ss * cc - sc * sc;
    let a = (ys * cc - yc * sc) / det;
    let b = (yc * ss - ys * sc) / det;
    let phase = libm::atan2(b, a);
    let residual = (angles
        .iter()
        .enumerate()
        .map(|(k, &y)| {
            let (s, c) = libm::sincos(TAU * (k + 1) as f64 / joints as f64);
            (y - a * s - b * c).powi(2)
        })
        .sum::<f64>()
        / joints as f64)
        .sqrt();
    let (head, neck) = (markers[0][0], markers[1][0]);
    let d = head - neck;
    let points: Vec<DVec2> = markers.iter().map(|m| m[0]).collect();
    StartMatch {
        time: tracks.times[i],
        head,
        heading: libm::atan2(d.x, d.y),
        axis: body_axis(&points),
        phase,
        amplitude: a.hypot(b),
        mirrored: phase.abs() > PI / 2.0,
        residual,
    }
}

/// The heading of the principal axis of `points` (head first), oriented toward the head, rad
/// from `+z` toward `+x`.
pub fn body_axis(points: &[DVec2]) -> f64 {
    let n = points.len().max(1) as f64;
    let mean = points.iter().copied().sum::<DVec2>() / n;
    let (mut xx, mut xz, mut zz) = (0.0, 0.0, 0.0);
    for p in points {
        let d = *p - mean;
        (xx, xz, zz) = (xx + d.x * d.x, xz + d.x * d.y, zz + d.y * d.y);
    }
    // The major axis of the 2 x 2 covariance, as an angle from +x.
    let angle = 0.5 * libm::atan2(2.0 * xz, xx - zz);
    let mut dir = DVec2::new(libm::cos(angle), libm::sin(angle));
    if let (Some(&head), Some(&tail)) = (points.first(), points.last())
        && dir.dot(head - tail) < 0.0
    {
        dir = -dir;
    }
    libm::atan2(dir.x, dir.y)
}

/// The physics of a start-matched run: `config` with the tracked posts, the tracked period and
/// the fitted phase.
pub fn matched_config(
    config: &PhysicsConfig,
    run: &TrackedRun,
    period: f64,
    phase: f64,
) -> PhysicsConfig {
    let mut config = config.clone();
    config.posts = PostLayout::Custom {
        posts: run.posts.clone(),
    };
    config.gait.frequency = 1.0 / period;
    config.gait.phase = phase;
    config
}

/// Simulates `config` from `start` moved by `offset`, until `end` s of the tracked clock, and
/// records it as the robot was recorded: the head, joint and tail markers and the force the
/// robot puts on the first post.
pub fn simulate(
    config: &PhysicsConfig,
    posts: &[crate::world::Post],
    start: &StartMatch,
    offset: Offset,
    end: f64,
) -> Result<TrackedRun, SimError> {
    // The start shape's axis at heading 0: turning the pose turns the shape about the head.
    let at_zero = Simulation::new(
        config.clone(),
        StartPose {
            head: DVec2::ZERO,
            heading: 0.0,
        },
    )?;
    let joints = config.robot.joints;
    let mut shape = vec![at_zero.head()];
    shape.extend((1..=joints).map(|k| at_zero.joint_position(k)));
    shape.push(at_zero.tail_tip());
    let heading = start.axis - body_axis(&shape) + offset.heading;
    let side = DVec2::new(libm::cos(heading), -libm::sin(heading));
    let pose = StartPose {
        head: start.head + side * offset.lateral,
        heading,
    };
    record(config, posts, pose, start.time, end)
}

/// Simulates `config` from `pose` and records it as a robot is tracked: the head, joint and
/// tail markers and the force the robot puts on the first post, on a clock that starts at
/// `t0` s, until `end` s.
pub fn record(
    config: &PhysicsConfig,
    posts: &[crate::world::Post],
    pose: StartPose,
    t0: f64,
    end: f64,
) -> Result<TrackedRun, SimError> {
    let mut sim = Simulation::new(config.clone(), pose)?;
    let joints = config.robot.joints;
    let mut tracks = Tracks {
        times: Vec::new(),
        markers: vec![Vec::new(); joints + 2],
    };
    let mut force = ForceRecord::default();
    let record = |sim: &Simulation, tracks: &mut Tracks, force: &mut ForceRecord| {
        let t = t0 + sim.time();
        tracks.times.push(t);
        tracks.markers[0].push(sim.head());
        for k in 1..=joints {
            tracks.markers[k].push(sim.joint_position(k));
        }
        tracks.markers[joints + 1].push(sim.tail_tip());
        // The force on the post is the opposite of the post's force on the robot.
        let on_post: DVec2 = sim
            .contacts()
            .iter()
            .filter(|c| c.post == 0)
            .map(|c| -c.force)
            .sum();
        force.times.push(t);
        force.force.push(on_post);
    };
    record(&sim, &mut tracks, &mut force);
    while t0 + sim.time() < end - 1e-9 {
        sim.step()?;
        record(&sim, &mut tracks, &mut force);
    }
    Ok(TrackedRun {
        tracks,
        posts: posts.to_vec(),
        force: Some(force),
        heading: None,
    })
}

/// The start-matched simulation of `tracked` with `offset`, measured: from the start of motion
/// to the end of the tracked run, at most [`MAX_SIMULATED`] s.
pub fn run_matched(
    config: &PhysicsConfig,
    tracked: &TrackedRun,
    start: &StartMatch,
    period: f64,
    offset: Offset,
) -> Result<MatchedRun, SimError> {
    let mut config = matched_config(config, tracked, period, start.phase + offset.phase);
    config.gait.amplitude = (config.gait.amplitude + offset.amplitude).max(0.0);
    // As long as the tracked run, but no longer than a trial may run: a file of hours must
    // not hold the lab's thread for minutes.
    let last = tracked.tracks.times.last().copied().unwrap_or(start.time);
    let end = last.min(start.time + MAX_SIMULATED);
    let run = simulate(&config, &tracked.posts, start, offset, end)?;
    let measures = tracked::measure(&run, &config.robot);
    Ok(MatchedRun {
        offset,
        config,
        run,
        measures,
    })
}

/// The range of one measure over the sensitivity study's runs.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct Range {
    /// Smallest value.
    pub min: f64,
    /// Median.
    pub median: f64,
    /// Largest value.
    pub max: f64,
}

impl Range {
    /// The range of `values`; `None` if empty.
    pub fn of(mut values: Vec<f64>) -> Option<Self> {
        values.retain(|v| v.is_finite());
        values.sort_by(f64::total_cmp);
        let (&min, &max) = (values.first()?, values.last()?);
        Some(Self {
            min,
            median: values[values.len() / 2],
            max,
        })
    }
}

/// The sensitivity study's start offsets: headings `-4, -2, 0, 2, 4` degrees by lateral
/// offsets `-1, 0, 1` cm, then the gait's phase moved by [`PHASE_UNCERTAINTY`] and the joint
/// amplitude by [`AMPLITUDE_UNCERTAINTY`], each either way.
pub fn offsets() -> Vec<Offset> {
    let mut out = Vec::new();
    for degrees in [-4.0f64, -2.0, 0.0, 2.0, 4.0] {
        for cm in [-1.0, 0.0, 1.0] {
            out.push(Offset {
                heading: degrees.to_radians(),
                lateral: cm / 100.0,
                ..Offset::default()
            });
        }
    }
    for sign in [-1.0, 1.0] {
        out.push(Offset {
            phase: sign * PHASE_UNCERTAINTY,
            ..Offset::default()
        });
        out.push(Offset {
            amplitude: sign * AMPLITUDE_UNCERTAINTY,
            ..Offset::default()
        });
    }
    out
}

/// One sensitivity run's `(theta rad, tau_max s)`, or why it has none.
pub type Outcome = Result<(f64, f64), String>;

/// What the start offsets did: each offset's theta and tau_max, and their ranges.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Sensitivity {
    /// Each offset, with its `theta` (rad) and `tau_max` (s), or why it has none.
    pub runs: Vec<(Offset, Outcome)>,
    /// The range of `theta`, rad.
    pub theta: Option<Range>,
    /// The range of `tau_max`, s.
    pub tau_max: Option<Range>,
}

impl Sensitivity {
    /// Gathers the measured runs.
    pub fn of(runs: &[MatchedRun]) -> Self {
        let runs: Vec<(Offset, Outcome)> = runs
            .iter()
            .map(|r| {
                let m = r.measures.as_ref().map(|m| theta_and_tau(&m.measures));
                (r.offset, m.map_err(ToString::to_string))
            })
            .collect();
        let ok = || runs.iter().filter_map(|(_, r)| r.as_ref().ok());
        Self {
            theta: Range::of(ok().map(|m| m.0).collect()),
            tau_max: Range::of(ok().map(|m| m.1).collect()),
            runs,
        }
    }
}

fn theta_and_tau(m: &Measures) -> (f64, f64) {
    (m.theta, m.tau_max)
}

/// Everything a tracked run is compared with: the robot's measures, the start match, the
/// start-matched simulation, and (if asked) the sensitivity to the start.
#[derive(Clone, Debug)]
pub struct Study {
    /// The robot's measures.
    pub robot: TrackedMeasures,
    /// How the simulation was started.
    pub start: StartMatch,
    /// The start-matched simulation.
    pub matched: MatchedRun,
    /// The spread of outcomes over [`offsets`], if it was run.
    pub sensitivity: Option<Sensitivity>,
}

/// Why a tracked run could not be studied.
#[derive(Debug, thiserror::Error, Clone, PartialEq)]
pub enum StudyError {
    /// The tracked run could not be measured.
    #[error("the tracked run: {0}")]
    Track(#[from] TrackError),
    /// The simulation could not be built or blew up.
    #[error("the simulation: {0}")]
    Sim(#[from] SimError),
}

impl Study {
    /// Measures `tracked`, fits its start, and runs the start-matched simulation of `config`
    /// (its posts and gait period replaced by the tracked run's); with `sensitivity`, also over
    /// every [`offsets`].
    pub fn run(
        config: &PhysicsConfig,
        tracked: &TrackedRun,
        sensitivity: bool,
    ) -> Result<Self, StudyError> {
        let (robot, start) = Self::measure(config, tracked)?;
        let matched = run_matched(
            config,
            tracked,
            &start,
            robot.gait.period,
            Offset::default(),
        )?;
        let sensitivity = if sensitivity {
            let runs = offsets()
                .into_iter()
                .map(|o| run_matched(config, tracked, &start, robot.gait.period, o))
                .collect::<Result<Vec<_>, _>>()?;
            Some(Sensitivity::of(&runs))
        } else {
            None
        };
        Ok(Self {
            robot,
            start,
            matched,
            sensitivity,
        })
    }

    /// The robot's measures and the start match, without simulating.
    pub fn measure(
        config: &PhysicsConfig,
        tracked: &TrackedRun,
    ) -> Result<(TrackedMeasures, StartMatch), StudyError> {
        let robot = tracked::measure(tracked, &config.robot)?;
        let filled = tracked::filled(&tracked.tracks)?;
        let start = match_start(&filled, robot.onset, config.robot.joints);
        Ok((robot, start))
    }
}
