//! `scatter sweep`: sweeps of a row over gap, amplitude and frequency, with fits and plots; with
//! `--out`, each point's trials kept in a journal as they finish, from which `--resume`
//! continues (see [`crate::journal`]).

use crate::checks;
use crate::journal::{self, Journal};
use crate::output::{OutputArgs, emit};
use crate::physics_args::{self, PhysicsArgs, ServoAxis, servo_label};
use crate::results::sweep::Group;
pub use crate::results::sweep::{Populations, Results};
use crate::trials;
use anyhow::{Context as _, Result, ensure};
use sim::experiment::sweep::{InverseGapFit, Population, SweepPoint};
use sim::stats::IntervalFit;
use sim::{Config, Engine, MapGrid, Plan, PostLayout, Servos, Setup, Shard};
use std::path::Path;

/// Which trials a theta_70 counts, as an option.
#[derive(Clone, Copy, clap::ValueEnum)]
pub enum Trials {
    /// Every counted trial.
    All,
    /// Only trials with a head-post collision.
    Head,
}

impl From<Trials> for Population {
    fn from(t: Trials) -> Self {
        match t {
            Trials::All => Population::All,
            Trials::Head => Population::Head,
        }
    }
}

/// The options of `scatter sweep`.
#[derive(clap::Args)]
pub struct Args {
    #[command(flatten)]
    physics: PhysicsArgs,
    /// Gaps between post surfaces, cm.
    #[arg(
        long,
        value_delimiter = ',',
        default_value = "4,5,5.7,6.9,9,12,16,20",
        allow_hyphen_values = true
    )]
    gaps: Vec<f64>,
    /// Amplitudes zeta_max, rad (default: --amplitude).
    #[arg(long, value_delimiter = ',', allow_hyphen_values = true)]
    amplitudes: Vec<f64>,
    /// Frequencies, Hz (default: --frequency).
    #[arg(long, value_delimiter = ',', allow_hyphen_values = true)]
    frequencies: Vec<f64>,
    #[command(flatten)]
    servo_axis: ServoAxis,
    /// Trials per ensemble.
    #[arg(long, default_value_t = 200)]
    trials: u64,
    /// Seed for placement and bootstrap.
    #[arg(long, default_value_t = 1)]
    seed: u64,
    /// Worker threads (default: every core).
    #[arg(long)]
    threads: Option<usize>,
    /// Run only the sweep's points whose number modulo n is i (points are numbered over
    /// frequencies, then amplitudes, then the single post and each gap), e.g. `--shard 0/4`.
    #[arg(long, value_parser = Shard::parse)]
    shard: Option<Shard>,
    #[command(flatten)]
    output: OutputArgs,
    /// Continue the sweep whose journals are in `--out DIR`: skip the trials they hold, run
    /// the rest, and write the files an uninterrupted sweep writes. Without journals there,
    /// start from the first point.
    #[arg(long)]
    resume: bool,
    /// Which trials theta_70 against the gap, and D, are taken over: all counted trials
    /// (the paper's theta_q) or only those with a head-post collision.
    #[arg(long, value_enum, default_value = "all")]
    theta_population: Trials,
    /// Which trials the collapse's theta_70 is taken over. Head trials by default: the
    /// paper's tau_max,70 counts only trials with a head-post collision, so both axes then
    /// count the same trials.
    #[arg(long, value_enum, default_value = "head")]
    collapse_population: Trials,
}

/// One point of a sweep: an ensemble at one amplitude, frequency, post set-up and servos.
struct Point {
    /// The point's configuration (checked).
    config: Config,
    /// The row's gap, m, or `None` for the single post.
    gap: Option<f64>,
    /// The compliant engine's servos, on a sweep over them.
    servos: Option<Servos>,
}

impl Point {
    /// What the point is, for messages and the progress bar.
    fn label(&self) -> String {
        let gait = &self.config.physics.gait;
        let what = self
            .gap
            .map_or("single post".into(), |g| format!("gap {:.1} cm", g * 100.0));
        let servos = self
            .servos
            .map_or(String::new(), |s| format!(", {}", servo_label(&s)));
        format!(
            "amplitude {} rad, f {} Hz, {what}{servos}",
            gait.amplitude, gait.frequency
        )
    }

    /// The point's ensemble, its set-up calibrated.
    fn plan(&self) -> Result<Plan> {
        let c = &self.config;
        let setup = Setup::new(c.physics.clone(), c.time_cap)?;
        Ok(Plan::new(setup, c.placement, c.seed, c.trials))
    }

    /// Runs the point's ensemble `plan` (keeping its trials in `journal`, if any) and reduces
    /// it to a sweep point.
    fn run(
        &self,
        plan: &Plan,
        journal: Option<&Journal>,
        out: Option<&Path>,
    ) -> Result<SweepPoint> {
        let ensemble = trials::run(plan, &self.label(), journal)?;
        // On a sweep over the servos, each single post's map.
        if let (Some(dir), Some(servos), None) = (out, self.servos, self.gap) {
            let name = format!(
                "map_a{}_f{}_{}.png",
                plan.setup.physics.gait.amplitude,
                plan.setup.physics.gait.frequency,
                physics_args::setting_name(&servos)
            );
            std::fs::create_dir_all(dir.join("maps"))?;
            crate::figures::ensemble::map_png(
                &ensemble,
                &plan.setup,
                &dir.join("maps").join(name),
            )?;
        }
        let stats = ensemble.statistics(plan.setup.physics.gait.omega(), plan.seed);
        Ok(SweepPoint {
            amplitude: plan.setup.physics.gait.amplitude,
            frequency: plan.setup.physics.gait.frequency,
            gap: self.gap,
            used: stats.used,
            theta_70: stats.theta_70,
            theta_70_head: stats.theta_70_head,
            tau_max_70: stats.tau_max_70,
            phi_85: stats.phi_85,
            servos: self.servos,
            classes: stats.class_fractions(),
        })
    }
}

/// The sweep's amplitudes and frequencies: those given, or the base configuration's.
fn axes(args: &Args, base: &Config) -> (Vec<f64>, Vec<f64>) {
    let or_base = |values: &[f64], base: f64| {
        if values.is_empty() {
            vec![base]
        } else {
            values.to_vec()
        }
    };
    (
        or_base(&args.amplitudes, base.physics.gait.amplitude),
        or_base(&args.frequencies, base.physics.gait.frequency),
    )
}

/// Every point of the sweep, in their numbered order (servo settings, then frequencies, then
/// amplitudes, then the single post and each gap), each checked as a configuration file is.
fn points(args: &Args, base: &Config) -> Result<Vec<Point>> {
    let (amplitudes, frequencies) = axes(args, base);
    let radius = match base.physics.posts {
        PostLayout::Single { radius } | PostLayout::Row { radius, .. } => radius,
        _ => sim::POST_RADIUS,
    };
    let mut points = Vec::new();
    for servos in args.servo_axis.settings(&base.physics.servos) {
        for &frequency in &frequencies {
            for &amplitude in &amplitudes {
                let gaps = std::iter::once(None).chain(args.gaps.iter().map(|&g| Some(g / 100.0)));
                for gap in gaps {
                    let mut config = base.clone();
                    config.physics.gait.amplitude = amplitude;
                    config.physics.gait.frequency = frequency;
                    config.physics.posts = match gap {
                        None => PostLayout::Single { radius },
                        Some(gap) => PostLayout::Row {
                            count: 5,
                            gap,
                            radius,
                        },
                    };
                    if let Some(servos) = servos {
                        config.physics.integrator.engine = Engine::Compliant;
                        config.physics.servos = servos;
                    }
                    let point = Point {
                        config,
                        gap,
                        servos,
                    };
                    physics_args::check(&point.config)
                        .with_context(|| format!("the sweep point at {}", point.label()))?;
                    points.push(point);
                }
            }
        }
    }
    Ok(points)
}

/// Runs `scatter sweep`: the sweep's points (those of its shard), then the fits and files.
pub fn run(args: &Args) -> Result<()> {
    args.physics.no_obstacles("sweep")?;
    ensure!(
        !args.resume || args.output.dir().is_some(),
        "--resume needs --out DIR, where the journals are"
    );
    let per_point = checks::sweep_trials(args.trials)?;
    let base = args.physics.run(false, per_point, args.seed)?;
    trials::limit_threads(args.threads)?;
    // Check every point before running any.
    let points = points(args, &base)?;
    let shard = args.shard.unwrap_or_default();
    let mine: Vec<(u64, &Point)> = (0u64..)
        .zip(&points)
        .filter(|(number, _)| shard.holds(*number))
        .collect();
    let plans = mine
        .iter()
        .map(|(_, point)| point.plan())
        .collect::<Result<Vec<Plan>>>()?;
    // Every point's journal, checked before any point runs.
    let journals = match args.output.dir() {
        Some(dir) => {
            let (amplitudes, frequencies) = axes(args, &base);
            let mut sweep = serde_json::json!({
                "frequencies": frequencies,
                "amplitudes": amplitudes,
                "gaps_cm": args.gaps,
                "shard": shard,
            });
            let servos = args.servo_axis.settings(&base.physics.servos);
            if servos != [None] {
                sweep["servos"] = serde_json::to_value(servos)?;
            }
            let journals = mine
                .iter()
                .zip(&plans)
                .map(|((number, _), plan)| {
                    Journal::sweep_point(dir, *number, &sweep, plan, &MapGrid::default())
                })
                .collect::<Result<Vec<Journal>>>()?;
            journal::check(dir, &journals, args.resume)?;
            journals.into_iter().map(Some).collect()
        }
        None => plans.iter().map(|_| None).collect::<Vec<_>>(),
    };
    let mut results = Vec::new();
    for (((_, point), plan), journal) in mine.iter().zip(&plans).zip(&journals) {
        results.push(point.run(plan, journal.as_ref(), args.output.dir())?);
    }
    finish(
        results,
        per_point,
        base.seed,
        base.physics.robot.segment_length,
        Populations {
            theta: args.theta_population.into(),
            collapse: args.collapse_population.into(),
        },
        args.output.dir(),
    )
}

/// Fits and writes the results of `points` (a whole sweep, or merged shards of one).
pub fn finish(
    mut points: Vec<SweepPoint>,
    trials: u64,
    seed: u64,
    segment_length: f64,
    populations: Populations,
    out: Option<&Path>,
) -> Result<()> {
    sort_points(&mut points);
    let groups = groups(&points, populations.theta);
    let mut gaps: Vec<f64> = points.iter().filter_map(|p| p.gap).collect();
    gaps.sort_by(f64::total_cmp);
    gaps.dedup();
    // D against the sweep and the collapse are the base engine's, as the paper's.
    let d_points = d_points(&groups, segment_length);
    let collapse_points = collapse_points(&points, populations.collapse);
    let results = Results {
        schema: "scatter.sweep/1".into(),
        trials_per_point: trials,
        segment_length,
        seed,
        points,
        inverse_gap_fits: groups
            .iter()
            .filter(|g| g.servos.is_none())
            .map(|g| (g.amplitude, g.frequency, g.fit.clone()))
            .collect(),
        servo_fits: groups
            .iter()
            .filter_map(|g| Some((g.servos?, g.amplitude, g.frequency, g.fit.clone())))
            .collect(),
        d_against_sweep: IntervalFit::of(&d_points),
        collapse: IntervalFit::of(&collapse_points),
        theta_population: populations.theta,
        collapse_population: populations.collapse,
    };
    emit(out, "sweep.json", &results)?;
    let Some(dir) = out else {
        return Ok(());
    };
    crate::figures::sweep::write_all(
        dir,
        &results,
        &groups,
        &gaps,
        &d_points,
        &collapse_points,
        populations,
    )
}

/// One order however the points were run or merged: the servos (the base engine first),
/// frequency, amplitude, then the single post before the gaps.
fn sort_points(points: &mut [SweepPoint]) {
    let servo_key = |s: &Option<Servos>| {
        s.map_or((-1.0, -1.0), |s| {
            (s.stiffness, s.torque_limit.unwrap_or(f64::MAX))
        })
    };
    points.sort_by(|a, b| {
        (
            servo_key(&a.servos),
            a.frequency,
            a.amplitude,
            a.gap.unwrap_or(-1.0),
        )
            .partial_cmp(&(
                servo_key(&b.servos),
                b.frequency,
                b.amplitude,
                b.gap.unwrap_or(-1.0),
            ))
            .unwrap_or(std::cmp::Ordering::Equal)
    });
}

/// The points' groups (one gait and servo setting each), each with its fit of theta_70
/// (over `population`) against the gap.
fn groups(points: &[SweepPoint], population: Population) -> Vec<Group> {
    let mut groups: Vec<Group> = Vec::new();
    for p in points {
        if groups.iter().any(|g| g.holds(p)) {
            continue;
        }
        let mut group = Group {
            amplitude: p.amplitude,
            frequency: p.frequency,
            servos: p.servos,
            fit: None,
        };
        let at: Vec<(f64, f64)> = points
            .iter()
            .filter(|q| group.holds(q))
            .filter_map(|q| Some((q.gap?, q.theta_70_of(population)?.value)))
            .collect();
        group.fit = InverseGapFit::of(&at);
        groups.push(group);
    }
    groups
}

/// Each base-engine group's fitted D against its lateral sweep `2 l sin(zeta_max)`, at the
/// first frequency.
fn d_points(groups: &[Group], segment_length: f64) -> Vec<(f64, f64)> {
    let first_frequency = groups.first().map_or(0.0, |g| g.frequency);
    let l = segment_length;
    groups
        .iter()
        .filter(|g| g.frequency == first_frequency && g.servos.is_none())
        .filter_map(|g| Some((2.0 * l * g.amplitude.sin(), g.fit.as_ref()?.d)))
        .collect()
}

/// Each base-engine point's `(omega tau_max,70, theta_70 / zeta_max)`, theta_70 over
/// `population`.
fn collapse_points(points: &[SweepPoint], population: Population) -> Vec<(f64, f64)> {
    points
        .iter()
        .filter(|p| p.servos.is_none())
        .filter_map(|p| {
            let omega = std::f64::consts::TAU * p.frequency;
            let tau = p.tau_max_70?.value;
            let theta = p.theta_70_of(population)?.value;
            (p.amplitude > 0.0).then(|| (omega * tau, theta / p.amplitude))
        })
        .collect()
}
