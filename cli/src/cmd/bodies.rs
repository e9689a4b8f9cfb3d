//! `scatter bodies`: the study of bodies. A base body (`--body`, `--segments`, `--waves`,
//! `--amplitude`) is varied one axis at a time: its length (segments at its segment length,
//! with its waves, and again with its wavelength), the waves on it, and its amplitude; each
//! body runs an ensemble at a single post and one behind a row, on each ground asked for. With
//! `--out`, each point's trials are kept in a journal as they finish (the format of `scatter
//! sweep`'s, see [`crate::journal`]), from which `--resume` continues.

use crate::checks;
use crate::journal::{self, Journal};
use crate::output::{OutputArgs, emit};
use crate::physics_args::{self, Ground, PhysicsArgs};
use crate::results::bodies::{BodyPoint, BodySpec, Design, Results};
use crate::trials;
use anyhow::{Context as _, Result, ensure};
use sim::{Config, MapGrid, Plan, PostLayout, Setup, Shard};
use std::path::Path;

/// The options of `scatter bodies`.
#[derive(clap::Args)]
pub struct Args {
    #[command(flatten)]
    physics: PhysicsArgs,
    /// The length axis: segments, head and tail included, at the base body's waves.
    #[arg(long, value_delimiter = ',', default_value = "7,10,13,19,26")]
    segment_counts: Vec<usize>,
    /// Segments at the base body's wavelength (its waves per joint): the length axis again,
    /// each body carrying the same wave, so more of it.
    #[arg(long, value_delimiter = ',', default_value = "7,19,26")]
    wavelength_counts: Vec<usize>,
    /// The waves axis: k, at the base body's length.
    #[arg(
        long,
        value_delimiter = ',',
        default_value = "0.5,1,1.5,2",
        allow_hyphen_values = true
    )]
    wave_numbers: Vec<f64>,
    /// The amplitude axis: zeta_max, rad (default: 0.4, the base's, 0.8).
    #[arg(long, value_delimiter = ',', allow_hyphen_values = true)]
    amplitudes: Vec<f64>,
    /// The grounds each body runs on.
    #[arg(
        long,
        value_enum,
        value_delimiter = ',',
        default_value = "wheels,granular,viscous"
    )]
    media: Vec<Ground>,
    /// Trials per ensemble.
    #[arg(long, default_value_t = 300)]
    trials: u64,
    /// Seed for placement and bootstrap, the same at every point.
    #[arg(long, default_value_t = 1)]
    seed: u64,
    /// Worker threads (default: every core).
    #[arg(long)]
    threads: Option<usize>,
    /// Run only the points whose number modulo n is i (points are numbered over grounds, then
    /// bodies, then the single post and the row), e.g. `--shard 0/4`; `scatter merge` joins
    /// the shards' `bodies.json`.
    #[arg(long, value_parser = Shard::parse)]
    shard: Option<Shard>,
    #[command(flatten)]
    output: OutputArgs,
    /// Continue the study whose journals are in `--out DIR`: skip the trials they hold, run
    /// the rest, and write the files an uninterrupted study writes.
    #[arg(long)]
    resume: bool,
}

/// One ensemble of the study.
struct Point {
    /// Its configuration (checked).
    config: Config,
    body: BodySpec,
    medium: Ground,
    /// The row's gap, m, or `None` for the single post.
    gap: Option<f64>,
}

impl Point {
    fn label(&self) -> String {
        let posts = self.gap.map_or("single post".into(), |g| {
            format!("row, gap {:.1} cm", g * 100.0)
        });
        format!("{}, {}, {posts}", self.body.label(), self.medium.name())
    }

    fn plan(&self) -> Result<Plan> {
        let c = &self.config;
        let setup = Setup::new(c.physics.clone(), c.time_cap)
            .with_context(|| format!("setting up {}", self.label()))?;
        Ok(Plan::new(setup, c.placement, c.seed, c.trials))
    }

    fn run(&self, plan: &Plan, journal: Option<&Journal>) -> Result<BodyPoint> {
        let ensemble = trials::run(plan, &self.label(), journal)?;
        let physics = &plan.setup.physics;
        let stats = ensemble.statistics(physics.gait.omega(), plan.seed);
        Ok(BodyPoint::of(
            self.body,
            self.medium.name(),
            self.gap,
            &physics.robot,
            &physics.gait,
            &stats,
        ))
    }
}

/// The grounds asked for, each once, in the order given.
fn media(args: &Args) -> Vec<Ground> {
    let mut media: Vec<Ground> = Vec::new();
    for &medium in &args.media {
        if !media.iter().any(|m| m.name() == medium.name()) {
            media.push(medium);
        }
    }
    media
}

/// The study's bodies: the base, then each axis's, each body once, in the order given.
fn bodies(args: &Args, base: BodySpec) -> Vec<BodySpec> {
    let amplitudes = if args.amplitudes.is_empty() {
        vec![0.4, base.amplitude, 0.8]
    } else {
        args.amplitudes.clone()
    };
    let per_joint = base.waves / base.joints() as f64;
    let mut all = vec![base];
    let candidates = (args.segment_counts.iter())
        .map(|&segments| BodySpec { segments, ..base })
        .chain(args.wavelength_counts.iter().map(|&segments| BodySpec {
            segments,
            // Rounded to a thousandth, so that the body has a short name.
            waves: (per_joint * segments.saturating_sub(1) as f64 * 1000.0).round() / 1000.0,
            ..base
        }))
        .chain(
            args.wave_numbers
                .iter()
                .map(|&waves| BodySpec { waves, ..base }),
        )
        .chain(
            amplitudes
                .iter()
                .map(|&amplitude| BodySpec { amplitude, ..base }),
        );
    for body in candidates {
        if !all.contains(&body) {
            all.push(body);
        }
    }
    all
}

/// Every point, in their numbered order (grounds, then bodies, then the single post and the
/// row), each checked as a configuration file is.
fn points(args: &Args, base: &Config) -> Result<Vec<Point>> {
    let radius = base.physics.posts.first_radius();
    let gap = args.physics.gap / 100.0;
    let mut points = Vec::new();
    for medium in media(args) {
        for body in bodies(args, BodySpec::of(&base.physics)) {
            for gap in [None, Some(gap)] {
                let mut config = base.clone();
                let physics = &mut config.physics;
                physics.medium = medium.medium();
                physics.robot.joints = body.joints();
                physics.gait.waves = body.waves;
                physics.gait.amplitude = body.amplitude;
                physics.posts = match gap {
                    None => PostLayout::Single { radius },
                    Some(gap) => PostLayout::Row {
                        count: 5,
                        gap,
                        radius,
                    },
                };
                let point = Point {
                    config,
                    body,
                    medium,
                    gap,
                };
                physics_args::check(&point.config)
                    .with_context(|| format!("the study's point {}", point.label()))?;
                points.push(point);
            }
        }
    }
    Ok(points)
}

/// Runs `scatter bodies`: the study's points (those of its shard), then its files.
pub fn run(args: &Args) -> Result<()> {
    args.physics.no_obstacles("bodies")?;
    ensure!(
        !args.resume || args.output.dir().is_some(),
        "--resume needs --out DIR, where the journals are"
    );
    ensure!(!args.media.is_empty(), "--media needs at least one ground");
    let per_point = checks::sweep_trials(args.trials)?;
    let base = args.physics.run(false, per_point, args.seed)?;
    trials::limit_threads(args.threads)?;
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
    let journals = journals(args, &base, shard, &mine, &plans)?;
    let mut results = Vec::new();
    for (((_, point), plan), journal) in mine.iter().zip(&plans).zip(&journals) {
        results.push(point.run(plan, journal.as_ref())?);
    }
    let design = Design {
        physics: base.physics.clone(),
        time_cap: base.time_cap,
        media: media(args).iter().map(|m| m.name().to_string()).collect(),
        bodies: bodies(args, BodySpec::of(&base.physics)),
        gap: args.physics.gap / 100.0,
    };
    finish(
        Results::new(results, per_point, base.seed, design),
        args.output.dir(),
    )
}

/// Every point's journal in `--out`, checked before any point runs.
fn journals(
    args: &Args,
    base: &Config,
    shard: Shard,
    mine: &[(u64, &Point)],
    plans: &[Plan],
) -> Result<Vec<Option<Journal>>> {
    let Some(dir) = args.output.dir() else {
        return Ok(plans.iter().map(|_| None).collect());
    };
    let study = serde_json::json!({
        "study": "bodies",
        "media": media(args).iter().map(|m| m.name()).collect::<Vec<_>>(),
        "bodies": bodies(args, BodySpec::of(&base.physics)),
        "gap_cm": args.physics.gap,
        "shard": shard,
    });
    let journals = mine
        .iter()
        .zip(plans)
        .map(|((number, _), plan)| {
            Journal::sweep_point(dir, *number, &study, plan, &MapGrid::default())
        })
        .collect::<Result<Vec<Journal>>>()?;
    journal::check(dir, &journals, args.resume)?;
    Ok(journals.into_iter().map(Some).collect())
}

/// Writes `bodies.json`, and with `out` its table and figures (a whole study, or merged
/// shards of one).
pub fn finish(results: Results, out: Option<&Path>) -> Result<()> {
    emit(out, "bodies.json", &results)?;
    match out {
        Some(dir) => crate::figures::bodies::write_all(dir, &results),
        None => Ok(()),
    }
}
