//! A tracked collision of the real robot, measured with the code that measures a simulated
//! trial: its markers and post (and, if there is one, the force record of the post) become a
//! [`Recording`], and [`Recording::measure`] gives its scattering angle, contact windows,
//! `tau_max`, `tau_body` and `t_transit`.
//!
//! The run is first turned into the frame of its own initial heading, about the first post's
//! centre, so that "the row" lies across `+z` as in a simulated trial. Which segment touches
//! the post comes from marker proximity; when the post's force record is there, it decides
//! *when* anything touches, and proximity only which segment.

use super::free_run::{self, GaitFigures, MeasureError, Tracks};
use super::recording::{Frame, Measures, Recording, row_extent};
use crate::body::Robot;
use crate::world::Post;
use glam::DVec2;
use serde::{Deserialize, Serialize};

/// A force record of the post: the force the robot exerts on it, `(x, z)` in N, at `times` s.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct ForceRecord {
    /// Sample times in s, increasing.
    pub times: Vec<f64>,
    /// The force at each time, N.
    pub force: Vec<DVec2>,
}

/// A tracked run: markers (head first, one per joint between, the tail last), its posts and
/// the post's force record if one was taken.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct TrackedRun {
    /// The markers, `markers[0]` the head point and `markers[joints + 1]` the tail.
    pub tracks: Tracks,
    /// The posts, in the lab frame.
    pub posts: Vec<Post>,
    /// The first post's force record, if any.
    pub force: Option<ForceRecord>,
    /// The direction of travel before the collision, rad from `+z` toward `+x`, if known
    /// (from a calibrated free run, say); otherwise it is estimated from the markers.
    pub heading: Option<f64>,
}

/// How the contact windows were found.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum ContactSource {
    /// The post's force above its noise says when; marker proximity says which segment.
    Force,
    /// Marker proximity alone: a segment within [`PROXIMITY`] of a post's surface.
    Proximity,
}

impl ContactSource {
    /// What the contacts were found from, in words.
    pub fn describe(self) -> &'static str {
        match self {
            ContactSource::Force => "the post's force record",
            ContactSource::Proximity => "marker proximity",
        }
    }
}

/// A segment whose markers' line is within this of a post's surface (m), beyond the body's
/// half width, touches it when there is no force record.
pub const PROXIMITY: f64 = 0.004;

/// With a force record, the segments touching are the nearest one, if within this of the
/// post's surface (m), and any other that overlaps it.
pub const FORCE_REACH: f64 = 0.015;

/// The post's force counts as contact above its baseline (the median before the run comes
/// near) by this many noise widths (the median absolute deviation there, scaled to a normal
/// sigma), and by at least [`MIN_FORCE`].
pub const FORCE_SIGMAS: f64 = 6.0;

/// The smallest force that counts as contact, N.
pub const MIN_FORCE: f64 = 0.2;

/// What a tracked (or a simulated, tracked-like) run measured.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct TrackedMeasures {
    /// When the robot began to move, s (the head 5 mm from where it stood).
    pub onset: f64,
    /// The gait figures from the start of motion to the end of the run.
    pub gait: GaitFigures,
    /// The direction of travel before the collision, rad from `+z` toward `+x`: the markers'
    /// centroid from the start of motion to the first contact.
    pub initial_heading: f64,
    /// `initial_heading + theta`, rad.
    pub final_heading: f64,
    /// How the contact windows were found.
    pub contact_source: ContactSource,
    /// The contact threshold on the post's force, N (with a force record).
    pub force_threshold: Option<f64>,
    /// The measures, as of a simulated trial (times in the run's own clock).
    pub measures: Measures,
    /// The heading of travel against time, `(t s, rad)`: the head's displacement over one
    /// period, centred on `t`.
    pub heading: Vec<(f64, f64)>,
}

impl TrackedMeasures {
    /// The figures a tracked run and its simulation are compared by: each one's name, unit
    /// and reading (`None` where it has none), in the units named.
    pub fn readings(&self) -> [(&'static str, &'static str, Option<f64>); 10] {
        let m = &self.measures;
        [
            ("speed", "cm/s", Some(self.gait.speed * 100.0)),
            ("period", "s", Some(self.gait.period)),
            (
                "advance per cycle",
                "cm",
                Some(self.gait.advance_per_cycle * 100.0),
            ),
            (
                "heading before",
                "deg",
                Some(self.initial_heading.to_degrees()),
            ),
            ("theta", "deg", Some(m.theta.to_degrees())),
            ("tau_max", "s", Some(m.tau_max)),
            ("head contacts", "", Some(m.head_windows.len() as f64)),
            ("tau_body", "s", Some(m.tau_body)),
            ("t_transit", "s", Some(m.t_transit)),
            ("impact location phi", "deg", m.phi.map(f64::to_degrees)),
        ]
    }
}

/// Why a tracked run could not be measured.
#[derive(Debug, thiserror::Error, Clone, PartialEq)]
pub enum TrackError {
    /// The run does not fit the robot or has no post.
    #[error("{0}")]
    Unfit(String),
    /// The gait could not be measured.
    #[error("the gait cannot be measured: {0}")]
    Gait(#[from] MeasureError),
    /// The collision could not be measured.
    #[error("the collision cannot be measured: {0:?}")]
    Collision(super::recording::Failure),
}

/// Measures `run` for a robot of `robot`'s shape.
pub fn measure(run: &TrackedRun, robot: &Robot) -> Result<TrackedMeasures, TrackError> {
    let first_post = fits(run, robot)?;
    let tracks = filled(&run.tracks)?;
    let times = &tracks.times;
    let onset = onset(&tracks);
    let from_onset = since(&tracks, onset);
    let gait = free_run::measure(&from_onset, free_run::mid_marker(robot.joints))?;
    let dt = median_step(times);
    let touches = touches(run, robot, &tracks);

    // The initial heading, and the run turned into its frame about the first post.
    let first_touch = (0..times.len())
        .find(|&i| touches.segment_touch.iter().any(|s| s[i]))
        .unwrap_or(times.len() - 1);
    let i_on = times.partition_point(|&t| t < onset);
    let initial_heading = run
        .heading
        .or_else(|| centroid_heading(&tracks, i_on, first_touch))
        .unwrap_or(gait.heading);
    let pivot = first_post.centre;
    // Turning by +initial_heading (counter-clockwise in (x, z)) takes that heading to +z.
    let turn = |p: DVec2| rotate(p - pivot, initial_heading) + pivot;
    let posts: Vec<Post> = run
        .posts
        .iter()
        .map(|p| Post {
            centre: turn(p.centre),
            radius: p.radius,
        })
        .collect();
    let (row_front, row_back) = row_extent(&posts);
    let (source, threshold) = (touches.source, touches.threshold);
    let recording = record(
        run,
        robot,
        &tracks,
        touches,
        &turn,
        &posts,
        (row_front, row_back),
    );
    let settled: Vec<f64> = (i_on..first_touch)
        .map(|i| recording.head_path[i].x)
        .collect();
    let frame = Frame {
        free_heading: 0.0,
        dt,
        period: gait.period,
        omega: std::f64::consts::TAU / gait.period,
        outlines: &[],
        mean_x: settled.iter().sum::<f64>() / settled.len().max(1) as f64,
        row_back,
        max_head_speed: f64::INFINITY,
    };
    let measures = recording
        .measure(&frame, None)
        .map_err(TrackError::Collision)?;
    Ok(TrackedMeasures {
        onset,
        gait,
        initial_heading,
        final_heading: initial_heading + measures.theta,
        contact_source: source,
        force_threshold: threshold,
        heading: heading_series(&tracks, gait.period, onset),
        measures,
    })
}

/// The run's first post, once the run fits the robot: a marker for the head, each joint and
/// the tail, a post, and enough frames.
fn fits<'a>(run: &'a TrackedRun, robot: &Robot) -> Result<&'a Post, TrackError> {
    let markers = robot.joints + 2;
    if run.tracks.markers.len() != markers {
        return Err(TrackError::Unfit(format!(
            "the robot has {markers} markers (head, {} joints, tail); the file has {}",
            robot.joints,
            run.tracks.markers.len()
        )));
    }
    let Some(first_post) = run.posts.first() else {
        return Err(TrackError::Unfit(
            "a tracked collision needs its post (x, z, radius)".into(),
        ));
    };
    if run.tracks.times.len() < 20 {
        return Err(TrackError::Unfit("fewer than 20 frames".into()));
    }
    Ok(first_post)
}

/// Which segment touches a post at each frame, and how that was told.
struct Touches {
    source: ContactSource,
    /// The force above which the post is pressed (N), with a force record.
    threshold: Option<f64>,
    /// Whether the post is pressed at each frame, with a force record.
    pressed: Option<Vec<bool>>,
    /// Per segment (0 the head), whether it touches at each frame.
    segment_touch: Vec<Vec<bool>>,
}

/// When anything touches, by the force or by proximity, and which segment.
fn touches(run: &TrackedRun, robot: &Robot, tracks: &Tracks) -> Touches {
    let times = &tracks.times;
    let markers = robot.joints + 2;
    let gaps: Vec<Vec<f64>> = (0..markers - 1)
        .map(|k| {
            (0..times.len())
                .map(|i| segment_gap(robot, k, &tracks.markers, i, &run.posts))
                .collect()
        })
        .collect();
    let (source, threshold, pressed) = match &run.force {
        Some(force) => {
            let near = (0..times.len()).find(|&i| gaps.iter().any(|g| g[i] < FORCE_REACH));
            let quiet_until = near.map_or(f64::INFINITY, |i| times[i] - 0.5);
            let threshold = force_threshold(force, quiet_until);
            let on: Vec<bool> = times
                .iter()
                .map(|&t| force_at(force, t).is_some_and(|f| f.length() > threshold))
                .collect();
            (ContactSource::Force, Some(threshold), Some(on))
        }
        None => (ContactSource::Proximity, None, None),
    };
    // The nearest segment at each sample; at a tie (a joint) the one behind it, whose front
    // joint the joint disc is.
    let nearest: Vec<usize> = (0..times.len())
        .map(|i| {
            (0..gaps.len())
                .rev()
                .min_by(|&a, &b| gaps[a][i].total_cmp(&gaps[b][i]))
                .unwrap_or(0)
        })
        .collect();
    let segment_touch: Vec<Vec<bool>> = gaps
        .iter()
        .enumerate()
        .map(|(k, g)| {
            (0..times.len())
                .map(|i| match &pressed {
                    Some(on) => on[i] && g[i] < FORCE_REACH && (nearest[i] == k || g[i] <= 0.0),
                    None => g[i] < PROXIMITY,
                })
                .collect()
        })
        .collect();
    Touches {
        source,
        threshold,
        pressed,
        segment_touch,
    }
}

/// The run as the trials' measurement reads it, in the frame `turn` takes it to: the head's
/// path, each segment's touches, the head's contact points and force, nose in and tail out.
fn record(
    run: &TrackedRun,
    robot: &Robot,
    tracks: &Tracks,
    touches: Touches,
    turn: &dyn Fn(DVec2) -> DVec2,
    posts: &[Post],
    (row_front, row_back): (f64, f64),
) -> Recording {
    let times = &tracks.times;
    let markers = robot.joints + 2;
    let head_path: Vec<DVec2> = tracks.markers[0].iter().map(|&p| turn(p)).collect();
    let Touches {
        pressed,
        segment_touch,
        ..
    } = touches;
    let mut recording = Recording {
        times: times.clone(),
        head_touch: segment_touch[0].clone(),
        segment_touch,
        ..Recording::default()
    };
    for (i, &t) in times.iter().enumerate() {
        let head = head_path[i];
        let neck = turn(tracks.markers[1][i]);
        let nose = head + (head - neck).normalize_or_zero() * robot.nose_radius;
        let tail = turn(tracks.markers[markers - 1][i]);
        if recording.nose_in.is_none() && nose.y >= row_front {
            recording.nose_in = Some(t);
        }
        if recording.tail_out.is_none() && tail.y >= row_back {
            recording.tail_out = Some(t);
        }
        let (_, point, post) = surface_gap(head, neck, posts);
        let force = pressed.as_ref().map_or(0.0, |_| {
            run.force
                .as_ref()
                .and_then(|f| force_at(f, t))
                .map_or(0.0, DVec2::length)
        });
        let touching = recording.head_touch[i];
        recording
            .head_contact
            .push(touching.then_some((point, post, posts[post].centre)));
        recording
            .head_force
            .push(if touching { force } else { 0.0 });
        for (k, touch) in recording.segment_touch.iter().enumerate() {
            if touch[i] {
                let (a, b) = (turn(tracks.markers[k][i]), turn(tracks.markers[k + 1][i]));
                let (_, point, post) = surface_gap(a, b, posts);
                recording.side_weight += (point.x - posts[post].centre.x).signum();
            }
        }
    }
    recording.head_path = head_path;
    recording
}

/// The gap (m) between segment `k` (0 the head) at frame `i` and the nearest post, for the
/// robot's shape as the engines build it: a box of the body's width along the markers' line,
/// and the discs the segment carries (the nose on the head, its front joint's disc, the tail
/// cap on the tail).
fn segment_gap(robot: &Robot, k: usize, markers: &[Vec<DVec2>], i: usize, posts: &[Post]) -> f64 {
    let (a, b) = (markers[k][i], markers[k + 1][i]);
    let disc = |centre: DVec2, radius: f64| surface_gap(centre, centre, posts).0 - radius;
    let mut gap = surface_gap(a, b, posts).0 - robot.width / 2.0;
    gap = gap.min(if k == 0 {
        disc(a, robot.nose_radius)
    } else {
        disc(a, robot.joint_radius)
    });
    if k + 2 == markers.len() {
        let cap = b + (a - b).normalize_or_zero() * robot.tail_radius;
        gap = gap.min(disc(cap, robot.tail_radius));
    }
    gap
}

/// `p` turned by `angle` rad counter-clockwise in the `(x, z)` plane.
fn rotate(p: DVec2, angle: f64) -> DVec2 {
    let (s, c) = libm::sincos(angle);
    DVec2::new(c * p.x - s * p.y, s * p.x + c * p.y)
}

/// The nearest post's surface to the segment `a`–`b`: the gap (m, negative inside), the point
/// on the surface facing the segment, and the post's index.
fn surface_gap(a: DVec2, b: DVec2, posts: &[Post]) -> (f64, DVec2, usize) {
    let mut best = (f64::INFINITY, DVec2::ZERO, 0);
    for (j, post) in posts.iter().enumerate() {
        let ab = b - a;
        let u = ((post.centre - a).dot(ab) / ab.length_squared().max(1e-12)).clamp(0.0, 1.0);
        let near = a + ab * u;
        let d = near - post.centre;
        let gap = d.length() - post.radius;
        if gap < best.0 {
            best = (
                gap,
                post.centre + d.normalize_or(DVec2::NEG_Y) * post.radius,
                j,
            );
        }
    }
    best
}

/// The markers with each gap filled by linear interpolation in time, and the ends by the
/// nearest seen sample. A marker never seen is an error.
pub fn filled(tracks: &Tracks) -> Result<Tracks, TrackError> {
    let mut out = tracks.clone();
    for (k, marker) in out.markers.iter_mut().enumerate() {
        let seen: Vec<usize> = (0..marker.len())
            .filter(|&i| marker[i].is_finite())
            .collect();
        let (Some(&first), Some(&last)) = (seen.first(), seen.last()) else {
            return Err(TrackError::Unfit(format!("marker m{k} is never seen")));
        };
        for i in 0..first {
            marker[i] = marker[first];
        }
        for i in last + 1..marker.len() {
            marker[i] = marker[last];
        }
        for w in seen.windows(2) {
            let (a, b) = (w[0], w[1]);
            for i in a + 1..b {
                let u = (tracks.times[i] - tracks.times[a]) / (tracks.times[b] - tracks.times[a]);
                marker[i] = marker[a].lerp(marker[b], u);
            }
        }
    }
    Ok(out)
}

/// The first time the head is 5 mm from where it was in the first frame, s.
fn onset(tracks: &Tracks) -> f64 {
    let head = &tracks.markers[0];
    let i = head
        .iter()
        .position(|p| p.distance(head[0]) > 0.005)
        .unwrap_or(0);
    tracks.times[i]
}

/// The part of `tracks` from `t0` on.
fn since(tracks: &Tracks, t0: f64) -> Tracks {
    let i = tracks.times.partition_point(|&t| t < t0);
    Tracks {
        times: tracks.times[i..].to_vec(),
        markers: tracks.markers.iter().map(|m| m[i..].to_vec()).collect(),
    }
}

/// The median sampling interval, s.
fn median_step(times: &[f64]) -> f64 {
    let mut steps: Vec<f64> = times.windows(2).map(|w| w[1] - w[0]).collect();
    steps.sort_by(f64::total_cmp);
    steps.get(steps.len() / 2).copied().unwrap_or(1.0 / 120.0)
}

/// The direction the markers' centroid moved from frame `a` to frame `b`, rad from `+z`.
fn centroid_heading(tracks: &Tracks, a: usize, b: usize) -> Option<f64> {
    if b <= a + 1 {
        return None;
    }
    let centroid =
        |i: usize| tracks.markers.iter().map(|m| m[i]).sum::<DVec2>() / tracks.markers.len() as f64;
    let d = centroid(b) - centroid(a);
    (d.length() > 0.02).then(|| libm::atan2(d.x, d.y))
}

/// The heading of travel every quarter second from `onset`: the head's displacement over one
/// period centred on each time.
fn heading_series(tracks: &Tracks, period: f64, onset: f64) -> Vec<(f64, f64)> {
    let (times, head) = (&tracks.times, &tracks.markers[0]);
    let at = |t: f64| {
        let i = times.partition_point(|&s| s < t).min(times.len() - 1);
        head[i]
    };
    let (first, last) = (onset + period / 2.0, times[times.len() - 1] - period / 2.0);
    let mut out = Vec::new();
    let mut t = first;
    while t <= last {
        let d = at(t + period / 2.0) - at(t - period / 2.0);
        out.push((t, libm::atan2(d.x, d.y)));
        t += 0.25;
    }
    out
}

/// The force at `t`, linearly interpolated; `None` outside the record.
pub fn force_at(force: &ForceRecord, t: f64) -> Option<DVec2> {
    let times = &force.times;
    let j = times.partition_point(|&s| s < t);
    if j == 0 || j >= times.len() {
        return (times.first() == Some(&t)).then(|| force.force[0]);
    }
    let u = (t - times[j - 1]) / (times[j] - times[j - 1]);
    Some(force.force[j - 1].lerp(force.force[j], u))
}

/// The contact threshold of a force record, N: the baseline before `quiet_until` s plus
/// [`FORCE_SIGMAS`] noise widths, and at least [`MIN_FORCE`].
pub fn force_threshold(force: &ForceRecord, quiet_until: f64) -> f64 {
    let mut quiet: Vec<f64> = force
        .times
        .iter()
        .zip(&force.force)
        .filter(|(t, _)| **t < quiet_until)
        .map(|(_, f)| f.length())
        .collect();
    if quiet.len() < 10 {
        return MIN_FORCE;
    }
    quiet.sort_by(f64::total_cmp);
    let median = quiet[quiet.len() / 2];
    let mut deviations: Vec<f64> = quiet.iter().map(|f| (f - median).abs()).collect();
    deviations.sort_by(f64::total_cmp);
    let sigma = 1.4826 * deviations[deviations.len() / 2];
    (median + FORCE_SIGMAS * sigma).max(MIN_FORCE)
}
