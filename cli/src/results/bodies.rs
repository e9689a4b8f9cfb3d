//! What `scatter bodies` holds once run: one point per body, ground and post set-up, each an
//! ensemble reduced to theta_70, the classes and the three correlations with their intervals;
//! and the collapse fitted per ground, over every body and over the amplitudes alone.

use serde::{Deserialize, Serialize};
use sim::stats::{Estimate, IntervalFit, correlation_interval};
use sim::{PhysicsConfig, Statistics};

/// A body of the study: its segments (at the base body's segment length), the waves on it and
/// its joint amplitude.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct BodySpec {
    /// Segments, head and tail included.
    pub segments: usize,
    /// `k`, waves on the body.
    pub waves: f64,
    /// `zeta_max`, rad.
    pub amplitude: f64,
}

impl BodySpec {
    /// The body `physics` has.
    pub fn of(physics: &PhysicsConfig) -> Self {
        Self {
            segments: physics.robot.segment_count(),
            waves: physics.gait.waves,
            amplitude: physics.gait.amplitude,
        }
    }

    /// Joints, one fewer than segments.
    pub fn joints(&self) -> usize {
        self.segments.saturating_sub(1)
    }

    /// The body, for messages and legends.
    pub fn label(&self) -> String {
        format!(
            "{} segments, k {}, zeta_max {} rad",
            self.segments, self.waves, self.amplitude
        )
    }
}

/// A Pearson correlation over `trials` trials, with its 95 % interval (Fisher's).
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct Correlation {
    /// `r`.
    pub r: f64,
    /// The interval's low end.
    pub low: f64,
    /// The interval's high end.
    pub high: f64,
    /// Trials it is over: those that touched a post.
    pub trials: usize,
}

impl Correlation {
    fn of(r: Option<f64>, trials: usize) -> Option<Self> {
        let r = r?;
        let (low, high) = correlation_interval(r, trials)?;
        Some(Self {
            r,
            low,
            high,
            trials,
        })
    }
}

/// The correlations of |theta| with each candidate predictor, over the trials that touched.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct Predictors {
    /// With tau_max, the longest head contact.
    pub tau_max: Option<Correlation>,
    /// With tau_body, the total time the body behind the head touches.
    pub tau_body: Option<Correlation>,
    /// With t_transit, the time from the first touch to the last.
    pub transit: Option<Correlation>,
}

impl Correlation {
    /// Whether it predicts anything: its interval lies above zero.
    pub fn predicts(&self) -> bool {
        self.low > 0.0
    }
}

impl Predictors {
    /// The best of the three by `r`, by name, if the largest predicts anything (its interval
    /// lies above zero).
    pub fn best(&self) -> Option<&'static str> {
        [
            ("tau_max", self.tau_max),
            ("tau_body", self.tau_body),
            ("t_transit", self.transit),
        ]
        .into_iter()
        .filter_map(|(name, c)| Some((name, c?)))
        .max_by(|a, b| a.1.r.total_cmp(&b.1.r))
        .filter(|(_, c)| c.predicts())
        .map(|(name, _)| name)
    }

    /// The best of tau_body and t_transit, by `r`.
    pub fn best_other(&self) -> Option<Correlation> {
        [self.tau_body, self.transit]
            .into_iter()
            .flatten()
            .max_by(|a, b| a.r.total_cmp(&b.r))
    }
}

/// One ensemble of the study.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct BodyPoint {
    /// The body.
    pub body: BodySpec,
    /// The ground: `wheels`, `granular` or `viscous`.
    pub medium: String,
    /// The row's gap, m, or `None` for the single post.
    pub gap: Option<f64>,
    /// The body's straightened length, nose to tail, m.
    pub length: f64,
    /// How far its segments swing either side of its mean direction, rad
    /// ([`sim::Gait::tangent_amplitude`]).
    pub tangent_amplitude: f64,
    /// Trials run.
    pub trials: usize,
    /// Trials counted.
    pub used: usize,
    /// Trials that failed (never reached the post line, blew up, ran out of time).
    pub failed: usize,
    /// Trials flagged unphysical.
    pub unphysical: usize,
    /// theta_70 over every counted trial, rad.
    pub theta_70: Option<Estimate>,
    /// theta_70 over head trials, rad.
    pub theta_70_head: Option<Estimate>,
    /// tau_max,70 over head trials, s.
    pub tau_max_70: Option<Estimate>,
    /// Fractions of counted trials with no contact, a head contact, a body-only contact.
    pub classes: Option<[f64; 3]>,
    /// |theta|'s correlations with the candidate predictors.
    pub predictors: Predictors,
}

impl BodyPoint {
    /// The point of `body` on `medium` with `gap`, from its ensemble's statistics.
    pub fn of(
        body: BodySpec,
        medium: &str,
        gap: Option<f64>,
        robot: &sim::Robot,
        gait: &sim::Gait,
        stats: &Statistics,
    ) -> Self {
        let touching = stats.head.trials + stats.body_only.trials;
        Self {
            body,
            medium: medium.into(),
            gap,
            length: robot.body_length(),
            tangent_amplitude: gait.tangent_amplitude(robot.joints),
            trials: stats.trials,
            used: stats.used,
            failed: stats.failed,
            unphysical: stats.unphysical,
            theta_70: stats.theta_70,
            theta_70_head: stats.theta_70_head,
            tau_max_70: stats.tau_max_70,
            classes: stats.class_fractions(),
            predictors: Predictors {
                tau_max: Correlation::of(stats.correlation_tau_max, touching),
                tau_body: Correlation::of(stats.correlation_tau_body, touching),
                transit: Correlation::of(stats.correlation_transit, touching),
            },
        }
    }

    /// The collapse's point: `(omega tau_max,70, theta_70 over head trials / zeta_max)`.
    pub fn collapse(&self, frequency: f64) -> Option<(f64, f64)> {
        let tau = self.tau_max_70?.value;
        let theta = self.theta_70_head?.value;
        (self.body.amplitude > 0.0).then(|| {
            (
                std::f64::consts::TAU * frequency * tau,
                theta / self.body.amplitude,
            )
        })
    }
}

/// The collapse of theta_70/zeta_max against omega tau_max,70 on one ground, over a set of
/// bodies.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct CollapseFit {
    /// The ground.
    pub medium: String,
    /// Which bodies: `all`, or `amplitudes` (the base body at each amplitude, as in the
    /// paper's collapse over one robot).
    pub bodies: String,
    /// The fit over their points (single post and row), if three or more have head trials.
    pub fit: Option<IntervalFit>,
}

/// How often tau_max predicts |theta| best, over one ground's points.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct PredictorCount {
    /// The ground.
    pub medium: String,
    /// Points with all three correlations measured.
    pub measured: usize,
    /// Points where r(|theta|, tau_max) is the largest of the three, and its interval lies
    /// above zero.
    pub tau_max_best: usize,
    /// Points where, besides, its interval's low end is above both others' `r`.
    pub tau_max_clearly_best: usize,
}

impl PredictorCount {
    fn of(medium: &str, points: &[BodyPoint]) -> Self {
        let measured: Vec<(Correlation, Correlation)> = points
            .iter()
            .filter(|p| p.medium == medium)
            .filter_map(|p| {
                let q = &p.predictors;
                q.tau_body?;
                q.transit?;
                Some((q.tau_max?, q.best_other()?))
            })
            .collect();
        Self {
            medium: medium.into(),
            measured: measured.len(),
            tau_max_best: (measured.iter())
                .filter(|(t, o)| t.r > o.r && t.predicts())
                .count(),
            tau_max_clearly_best: (measured.iter())
                .filter(|(t, o)| t.low > o.r && t.predicts())
                .count(),
        }
    }
}

/// What a study runs: the base physics (the body's sizes, the gait, the engine, the posts'
/// radius), the time cap, the grounds, the bodies and the row's gap. Shards of one study
/// have the same.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Design {
    /// The base physics.
    pub physics: PhysicsConfig,
    /// The longest a trial may run, s.
    pub time_cap: f64,
    /// The grounds, in order.
    pub media: Vec<String>,
    /// The bodies, in order.
    pub bodies: Vec<BodySpec>,
    /// The row's gap, m.
    pub gap: f64,
}

impl Design {
    /// The base body.
    pub fn base(&self) -> BodySpec {
        BodySpec::of(&self.physics)
    }

    /// How many points the whole study has: every body on every ground, at a single post
    /// and behind the row.
    pub fn points(&self) -> usize {
        self.media.len() * self.bodies.len() * 2
    }
}

/// The study's results, as `bodies.json` has them.
#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct Results {
    /// `scatter.bodies/1`.
    pub schema: String,
    /// Trials per point.
    pub trials_per_point: u64,
    /// Seed of every point.
    pub seed: u64,
    /// The gait's frequency, Hz.
    pub frequency: f64,
    /// The body the axes vary one at a time.
    pub base: BodySpec,
    /// The row's gap, m.
    pub gap: f64,
    /// One per ensemble.
    pub points: Vec<BodyPoint>,
    /// The collapse per ground.
    pub collapse: Vec<CollapseFit>,
    /// How often tau_max predicts best, per ground.
    pub predictors: Vec<PredictorCount>,
    /// What the study runs.
    pub design: Design,
}

/// The schema `bodies.json` names.
pub const SCHEMA: &str = "scatter.bodies/1";

impl Results {
    /// The results of `points` of the study `design`, sorted, with the collapse fitted per
    /// ground.
    pub fn new(
        mut points: Vec<BodyPoint>,
        trials_per_point: u64,
        seed: u64,
        design: Design,
    ) -> Self {
        let (frequency, base, gap) = (design.physics.gait.frequency, design.base(), design.gap);
        points.sort_by(|a, b| {
            key(a)
                .partial_cmp(&key(b))
                .unwrap_or(std::cmp::Ordering::Equal)
        });
        let mut media: Vec<String> = points.iter().map(|p| p.medium.clone()).collect();
        media.dedup();
        let mut collapse = Vec::new();
        let predictors = media
            .iter()
            .map(|m| PredictorCount::of(m, &points))
            .collect();
        for medium in &media {
            for (bodies, of_set) in [("all", true), ("amplitudes", false)] {
                let at: Vec<(f64, f64)> = points
                    .iter()
                    .filter(|p| p.medium == *medium)
                    .filter(|p| of_set || is_amplitude_variant(&p.body, &base))
                    .filter_map(|p| p.collapse(frequency))
                    .collect();
                collapse.push(CollapseFit {
                    medium: medium.clone(),
                    bodies: bodies.into(),
                    fit: IntervalFit::of(&at),
                });
            }
        }
        Self {
            schema: SCHEMA.into(),
            trials_per_point,
            seed,
            frequency,
            base,
            gap,
            points,
            collapse,
            predictors,
            design,
        }
    }
}

/// Whether `body` is `base` at some amplitude.
pub fn is_amplitude_variant(body: &BodySpec, base: &BodySpec) -> bool {
    body.segments == base.segments && body.waves == base.waves
}

/// The order of points however they were run or merged: ground (in the order wheels,
/// granular, viscous), segments, waves, amplitude, then the single post before the row.
fn key(p: &BodyPoint) -> (usize, usize, f64, f64, f64) {
    (
        ground_order(&p.medium).unwrap_or(usize::MAX),
        p.body.segments,
        p.body.waves,
        p.body.amplitude,
        p.gap.unwrap_or(-1.0),
    )
}

/// Where a ground comes in the study's order: wheels, granular, viscous.
pub fn ground_order(medium: &str) -> Option<usize> {
    ["wheels", "granular", "viscous"]
        .iter()
        .position(|m| *m == medium)
}
