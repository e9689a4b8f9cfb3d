//! `scatter design`'s options (`Args`), and what they ask for, read and checked: the
//! objective, the space, the search's sizes, the design's set-up with its diffuser, and where
//! the search starts (a layout file's posts, or the family's default).

use crate::output::OutputArgs;
use crate::physics_args::PhysicsArgs;
use anyhow::{Context as _, Result, ensure};
use sim::Shard;
use sim::experiment::design::{
    DesignSetup, Family, GAP_TOLERANCE, MOST_DESIGN_POSTS, MOST_REACH, Region, Space,
};
use sim::experiment::design_score::Objective;
use sim::glam::DVec2;
use sim::world::{Post, PostLayout};

/// What a design is for.
#[derive(Clone, Copy, clap::ValueEnum)]
pub(super) enum Goal {
    /// Send the robots off at `--target` degrees.
    Steer,
    /// Part two gaits' exit headings (the physics options' gait and `--other-*`'s).
    Sort,
    /// Send the robots off as nearly parallel as possible (the smallest theta_70 of their exit
    /// headings about their mean); with `--diffuser`, so that they come in spread.
    Collimate,
    /// Send as many robots as possible off within `--window` of `--target` degrees.
    Gate,
}

/// How the search places the posts.
#[derive(Clone, Copy, clap::ValueEnum)]
pub(super) enum Shape {
    /// Each post anywhere in the region (two coordinates a post).
    Free,
    /// The posts strung evenly along a bent line: its middle, direction, spacing and bend.
    Chain,
}

/// The options of `scatter design`.
#[derive(clap::Args)]
pub struct Args {
    #[command(flatten)]
    pub(super) physics: PhysicsArgs,
    /// What the layout is for.
    #[arg(long, value_enum, default_value = "steer")]
    pub(super) objective: Goal,
    /// The exit heading to steer to, or the middle of the gate's window, degrees (-90 to 90,
    /// positive toward +x: a trial ends three undulations after its tail has passed the posts
    /// toward +z) [default: 30].
    #[arg(long, allow_negative_numbers = true)]
    pub(super) target: Option<f64>,
    /// To gate: the window's width, degrees (a robot counts if it leaves headed within half of
    /// it of `--target`).
    #[arg(long, allow_negative_numbers = true)]
    pub(super) window: Option<f64>,
    /// To sort: the second gait's joint amplitude zeta_max, rad.
    #[arg(long, allow_negative_numbers = true)]
    pub(super) other_amplitude: Option<f64>,
    /// To sort: the second gait's undulation frequency, Hz.
    #[arg(long, allow_negative_numbers = true)]
    pub(super) other_frequency: Option<f64>,
    /// How the search places the posts.
    #[arg(long, value_enum, default_value = "chain")]
    pub(super) family: Shape,
    /// Posts to lay out (each of `--radius`).
    #[arg(long, default_value_t = 6)]
    pub(super) count: usize,
    /// The region the posts stand in, whole: `X0,Z0,X1,Z1` in cm (the robots come from -z).
    #[arg(long, default_value = "-20,0,20,30", allow_hyphen_values = true)]
    pub(super) region: String,
    /// The smallest gap between two posts' surfaces, cm.
    #[arg(long, default_value_t = 3.0, allow_negative_numbers = true)]
    pub(super) min_gap: f64,
    /// The beam's width, cm: the heads start across it, centred on the region [default: the
    /// region's width].
    #[arg(long, allow_negative_numbers = true)]
    pub(super) beam: Option<f64>,
    /// A row of `--diffuser-posts` posts of `--radius` in every layout, across the beam's
    /// middle, their centres this far in front of the region, cm: it spreads the beam over
    /// headings before the region.
    #[arg(long, allow_negative_numbers = true)]
    pub(super) diffuser: Option<f64>,
    /// How many posts the diffuser has.
    #[arg(long, default_value_t = 1, requires = "diffuser")]
    pub(super) diffuser_posts: usize,
    /// The gap between the diffuser's posts' surfaces, cm.
    #[arg(
        long,
        default_value_t = 5.7,
        allow_negative_numbers = true,
        requires = "diffuser"
    )]
    pub(super) diffuser_gap: f64,
    /// Start the search from this layout: a configuration file whose posts are a custom list
    /// of `--count` posts (the `design_config.json` a design writes). With `--generations 0`,
    /// the layout is only verified [default: for free posts, a lattice over the middle of the
    /// region; for a chain, a straight wall through its middle at 45 degrees, slanted toward
    /// the target's side (for sort and collimate, toward +x), with the least gaps].
    #[arg(long)]
    pub(super) start: Option<std::path::PathBuf>,
    /// Generations of the search (0: verify the start only).
    #[arg(long, default_value_t = 12)]
    pub(super) generations: usize,
    /// Candidates a generation [default: CMA-ES's, 4 + 3 ln(dimension): 8 for a chain, 11
    /// for six free posts].
    #[arg(long)]
    pub(super) population: Option<usize>,
    /// Trials each candidate is scored on (each gait).
    #[arg(long, default_value_t = 24)]
    pub(super) trials: u64,
    /// Fresh trials the layout and the baselines are verified on (each gait).
    #[arg(long, default_value_t = 300)]
    pub(super) fresh: u64,
    /// The first step size of the search, as a share of the region.
    #[arg(long, default_value_t = 0.25, allow_negative_numbers = true)]
    pub(super) sigma: f64,
    /// Seed for the search, its trials and the fresh trials.
    #[arg(long, default_value_t = 1)]
    pub(super) seed: u64,
    /// Go on with the search whose journal is in `--out` (killed, or finished and asked for
    /// more generations): the candidates it scored take their scores from there.
    #[arg(long)]
    pub(super) resume: bool,
    /// Score only this shard's share of the candidates (`i/n`), into the journal in `--out`
    /// that every shard shares: each run scores its share of the first generation not scored
    /// whole and stops; once every generation is, a run without `--shard`, with `--resume`,
    /// verifies the layout and writes the files.
    #[arg(long, value_parser = Shard::parse)]
    pub(super) shard: Option<Shard>,
    /// Worker threads (default: every core).
    #[arg(long)]
    pub(super) threads: Option<usize>,
    #[command(flatten)]
    pub(super) output: OutputArgs,
}

/// The design's set-up: the space's beam through the physics options' robot (and the second
/// gait), with its diffuser.
pub(super) fn design_setup(
    args: &Args,
    config: &sim::Config,
    space: Space,
    other: Option<sim::Gait>,
) -> Result<DesignSetup> {
    let beam = args.beam.map_or(space.region.size().x, |b| b / 100.0);
    let design = DesignSetup::new(&config.physics, other, space, beam, config.time_cap)
        .context("--beam or the physics options")?;
    let Some(ahead) = args.diffuser else {
        return Ok(design);
    };
    let least = (space.radius + space.gap) * 100.0;
    ensure!(
        ahead.is_finite() && ahead >= least - 1e-9 && ahead <= 100.0 * MOST_REACH,
        "--diffuser must be {least:.2} to {:.0} cm (a post's radius and --min-gap, at least), \
         not {ahead}",
        100.0 * MOST_REACH
    );
    let room = MOST_DESIGN_POSTS - space.posts;
    ensure!(
        (1..=room).contains(&args.diffuser_posts),
        "--diffuser-posts must be 1 to {room}: the diffuser and --count's posts are at most \
         {MOST_DESIGN_POSTS} together, not {}",
        args.diffuser_posts
    );
    ensure!(
        args.diffuser_gap.is_finite() && args.diffuser_gap > 0.0,
        "--diffuser-gap must be above 0 cm, not {}",
        args.diffuser_gap
    );
    design
        .with_diffuser(
            ahead / 100.0,
            args.diffuser_posts,
            args.diffuser_gap / 100.0,
        )
        .context("--diffuser-posts and --diffuser-gap: the diffuser")
}

/// Where the search starts, in the unit cube: the given layout's point, or the family's
/// default.
pub(super) fn start_point(given: Option<&[Post]>, space: &Space, objective: Objective) -> Vec<f64> {
    match given {
        Some(posts) => space.coordinates(posts),
        None => space.start(objective.side()),
    }
}

/// The space the options ask for, checked.
pub(super) fn space(args: &Args) -> Result<Space> {
    let space = Space {
        family: match args.family {
            Shape::Free => Family::Free,
            Shape::Chain => Family::Chain,
        },
        region: region(&args.region)?,
        posts: args.count,
        radius: args.physics.radius / 100.0,
        gap: args.min_gap / 100.0,
    };
    space
        .check()
        .map_err(anyhow::Error::msg)
        .context("--count, --region, --radius or --min-gap")?;
    ensure!(
        args.start.is_none() || space.family == Family::Free,
        "--start: a layout file gives free posts; use it with --family free"
    );
    Ok(space)
}

/// The search's and the verification's sizes, checked.
pub(super) fn check_search(args: &Args) -> Result<()> {
    ensure!(args.trials >= 2, "--trials must be at least 2");
    ensure!(args.fresh >= 2, "--fresh must be at least 2");
    ensure!(
        args.population.is_none_or(|p| p >= 2),
        "--population must be at least 2"
    );
    ensure!(
        args.sigma.is_finite() && args.sigma > 0.0 && args.sigma <= 1.0,
        "--sigma must be in (0, 1]"
    );
    if args.shard.is_some() {
        ensure!(
            args.output.dir().is_some(),
            "--shard needs --out, the directory where the shards share their journals"
        );
        ensure!(
            args.generations > 0,
            "--shard cuts a search's candidates: it needs --generations above 0"
        );
    }
    Ok(())
}

/// The target of steer and gate when `--target` is not given, degrees.
const DEFAULT_TARGET: f64 = 30.0;

/// The gate's window when `--window` is not given, degrees.
const DEFAULT_WINDOW: f64 = 10.0;

/// The objective the options ask for, and the second gait to sort against.
pub(super) fn objective(
    args: &Args,
    physics: &sim::PhysicsConfig,
) -> Result<(Objective, Option<sim::Gait>)> {
    let other = (args.other_amplitude.is_some() || args.other_frequency.is_some()).then(|| {
        let mut gait = physics.gait;
        gait.amplitude = args.other_amplitude.unwrap_or(gait.amplitude);
        gait.frequency = args.other_frequency.unwrap_or(gait.frequency);
        gait
    });
    ensure!(
        args.window.is_none() || matches!(args.objective, Goal::Gate),
        "--window is for --objective gate"
    );
    ensure!(
        other.is_none() || matches!(args.objective, Goal::Sort),
        "--other-amplitude and --other-frequency are for --objective sort"
    );
    ensure!(
        args.target.is_none() || matches!(args.objective, Goal::Steer | Goal::Gate),
        "--target is for --objective steer or gate"
    );
    let target = args.target.unwrap_or(DEFAULT_TARGET);
    ensure!(
        target.is_finite() && target.abs() <= 90.0,
        "--target must be in [-90, 90] degrees, not {target}"
    );
    match args.objective {
        Goal::Steer => Ok((
            Objective::Steer {
                target: target.to_radians(),
            },
            None,
        )),
        Goal::Collimate => Ok((Objective::Collimate, None)),
        Goal::Gate => {
            let width = args.window.unwrap_or(DEFAULT_WINDOW);
            ensure!(
                width.is_finite() && width > 0.0 && width <= 180.0,
                "--window must be in (0, 180] degrees, not {width}"
            );
            Ok((
                Objective::Gate {
                    target: target.to_radians(),
                    width: width.to_radians(),
                },
                None,
            ))
        }
        Goal::Sort => {
            let other = other.context(
                "--objective sort needs a second gait: --other-amplitude or --other-frequency",
            )?;
            ensure!(
                other != physics.gait,
                "--objective sort needs a second gait unlike the first"
            );
            Ok((Objective::Sort, Some(other)))
        }
    }
}

/// The posts of the layout in `file`, a configuration whose posts are a custom list of the
/// space's number of posts (after the `diffuser`'s posts, if they lead the list, which are left
/// out).
pub(super) fn start(file: &std::path::Path, space: &Space, diffuser: &[Post]) -> Result<Vec<Post>> {
    let text = std::fs::read_to_string(file)
        .with_context(|| format!("--start: reading {}", file.display()))?;
    let config =
        sim::Config::from_json(&text).with_context(|| format!("--start: {}", file.display()))?;
    let PostLayout::Custom { mut posts } = config.physics.posts else {
        anyhow::bail!("--start: {} holds no custom list of posts", file.display());
    };
    // A design's file lists its diffuser first.
    let same = |p: &Post, d: &Post| {
        p.centre.distance(d.centre) <= 1e-9 && (p.radius - d.radius).abs() <= 1e-9
    };
    let leads =
        posts.len() >= diffuser.len() && posts.iter().zip(diffuser).all(|(p, d)| same(p, d));
    if leads {
        posts.drain(..diffuser.len());
    }
    ensure!(
        leads || posts.len() != space.posts + diffuser.len(),
        "--start: the first {} posts of {} are not this --diffuser's",
        diffuser.len(),
        file.display()
    );
    let hint = if posts.len() > space.posts && diffuser.is_empty() {
        " (a design behind a --diffuser lists the diffuser's posts first: pass the same one)"
    } else {
        ""
    };
    ensure!(
        posts.len() == space.posts,
        "--start: {} holds {} posts, not --count's {}{hint}",
        file.display(),
        posts.len(),
        space.posts
    );
    let (low, high) = (
        space.region.min + space.radius - 1e-9,
        space.region.max - space.radius + 1e-9,
    );
    for (k, p) in posts.iter().enumerate() {
        ensure!(
            (p.radius - space.radius).abs() <= 1e-9,
            "--start: post {k} of {} has radius {} m, not --radius's {} m",
            file.display(),
            p.radius,
            space.radius
        );
        ensure!(
            p.centre.cmpge(low).all() && p.centre.cmple(high).all(),
            "--start: post {k} of {} does not stand whole in --region",
            file.display()
        );
    }
    let short = space.shortfall(&posts);
    ensure!(
        short <= GAP_TOLERANCE,
        "--start: the posts of {} are {:.2} cm short of --min-gap in all",
        file.display(),
        short * 100.0
    );
    Ok(posts)
}

/// `X0,Z0,X1,Z1` in cm, as a region in m.
pub(super) fn region(text: &str) -> Result<Region> {
    let values: Vec<f64> = text
        .split(',')
        .map(|v| v.trim().parse::<f64>())
        .collect::<Result<_, _>>()
        .ok()
        .filter(|v: &Vec<f64>| v.len() == 4)
        .with_context(|| format!("--region must be X0,Z0,X1,Z1 in cm, not {text:?}"))?;
    let (a, b) = (
        DVec2::new(values[0], values[1]) / 100.0,
        DVec2::new(values[2], values[3]) / 100.0,
    );
    ensure!(
        a.x < b.x && a.y < b.y,
        "--region's first corner must be below and left of its second, not {text:?}"
    );
    Ok(Region { min: a, max: b })
}
