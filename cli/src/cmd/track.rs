//! `scatter track`: a tracked run of the real robot beside its start-matched simulation.
//!
//! Reads the marker file (and a post list and the post's force record), measures the run with
//! the code that measures a simulated trial, fits the start, simulates from it, and writes
//! `track.json` (`scatter.track/1`), `track.md` (the table), and the plots `track_paths.svg`,
//! `track_heading.svg` and `track_force.svg`.

use crate::figures;
use crate::output::{OutputArgs, emit};
use anyhow::{Context as _, Result, bail};
use sim::experiment::matched::Study;
use sim::experiment::tracked::TrackedRun;
use sim::glam::DVec2;
use sim::io::markers;
use sim::world::Post;
use sim::{Config, Engine};
use std::path::{Path, PathBuf};

/// The options of `scatter track`.
#[derive(clap::Args)]
pub struct Args {
    /// The marker file: `t_s`, then `m0_x_m,m0_z_m` to `m13_x_m,m13_z_m` (head first).
    file: PathBuf,
    /// The posts: a file of `x_m,z_m,r_m` lines under that header, or inline `X,Z,R` in m,
    /// several separated by `;` (the peg trial's: `0.008605,0.497101,0.022225`).
    #[arg(long, allow_hyphen_values = true)]
    posts: String,
    /// The post's force record: `t_s,fx_N,fz_N`. Without it, contacts come from marker
    /// proximity.
    #[arg(long)]
    force: Option<PathBuf>,
    /// The physics of the simulation, from this configuration (the format the app exports);
    /// its posts and gait period are replaced by the tracked run's.
    #[arg(long)]
    config: Option<PathBuf>,
    /// The simulation's body: `robot` (the real robot's own: 5.8 cm segments, 3.7 cm wide,
    /// 1.13 kg, at its commanded 40 degrees), `paper` (the paper's simulation's), or `config`
    /// (the configuration's own robot and amplitude).
    #[arg(long, default_value = "robot")]
    body: String,
    /// The solver, overriding the configuration's: ideal or rapier.
    #[arg(long)]
    engine: Option<String>,
    /// Robot-post friction coefficient, overriding the configuration's.
    #[arg(long, allow_negative_numbers = true)]
    post_friction: Option<f64>,
    /// The robot's direction of travel before the collision, degrees from +z toward +x, if
    /// known; otherwise it is estimated from the markers' centroid.
    #[arg(long, allow_negative_numbers = true)]
    initial_heading: Option<f64>,
    /// Skip the sensitivity study (19 start offsets: heading, side, phase, amplitude).
    #[arg(long)]
    no_sensitivity: bool,
    #[command(flatten)]
    output: OutputArgs,
}

fn read(path: &Path) -> Result<String> {
    std::fs::read_to_string(path).with_context(|| format!("reading {}", path.display()))
}

/// The posts of `--posts`: inline numbers, or a file.
fn posts(text: &str) -> Result<Vec<Post>> {
    let inline = text
        .split(';')
        .map(|post| {
            let v: Vec<f64> = post
                .split(',')
                .map(|s| s.trim().parse::<f64>())
                .collect::<Result<_, _>>()?;
            Ok::<_, std::num::ParseFloatError>(v)
        })
        .collect::<Result<Vec<_>, _>>();
    match inline {
        Ok(list) => list
            .iter()
            .map(|v| match v.as_slice() {
                &[x, z, r] if x.is_finite() && z.is_finite() && r > 0.0 && r < 1.0 => Ok(Post {
                    centre: DVec2::new(x, z),
                    radius: r,
                }),
                _ => bail!("--posts: each post is X,Z,R in m with 0 < R < 1, got {v:?}"),
            })
            .collect(),
        Err(_) => {
            let path = Path::new(text);
            markers::parse_posts(&read(path)?).with_context(|| format!("{}", path.display()))
        }
    }
}

/// Runs `scatter track`.
pub fn run(args: &Args) -> Result<()> {
    let mut config = match &args.config {
        Some(path) => {
            Config::from_json(&read(path)?).with_context(|| format!("{}", path.display()))?
        }
        None => Config::default(),
    };
    if args.body != "config" {
        let body = sim::Body::from_name(&args.body)
            .with_context(|| format!("--body {}: robot, paper or config", args.body))?;
        config.physics = config.physics.with_body(body);
    }
    if let Some(name) = &args.engine {
        config.physics.integrator.engine = Engine::from_name(name).context("--engine")?;
    }
    if let Some(mu) = args.post_friction {
        config.physics.post_friction = mu;
    }
    config.validate().context("the physics")?;
    let tracks =
        markers::parse(&read(&args.file)?).with_context(|| format!("{}", args.file.display()))?;
    let force = match &args.force {
        Some(path) => Some(
            markers::parse_force(&read(path)?).with_context(|| format!("{}", path.display()))?,
        ),
        None => None,
    };
    let tracked = TrackedRun {
        tracks,
        posts: posts(&args.posts)?,
        force,
        heading: args.initial_heading.map(f64::to_radians),
    };
    let study = Study::run(&config.physics, &tracked, !args.no_sensitivity)?;
    let mut json = sim::io::export::track_json(&study, &tracked);
    json["file"] = args.file.display().to_string().into();
    let Some(dir) = args.output.dir() else {
        return emit(None, "track.json", &json);
    };
    emit(Some(dir), "track.json", &json)?;
    figures::track::write_all(dir, &study, &tracked)
}
