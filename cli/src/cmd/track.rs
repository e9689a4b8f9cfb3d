//! `scatter track`: a tracked run of the real robot beside its start-matched simulation.
//!
//! Reads the marker file (and a post list and the post's force record), measures the run with
//! the code that measures a simulated trial, fits the start, simulates from it, and writes
//! `track.json` (`scatter.track/1`), `track.md` (the table), and the plots `track_paths.svg`,
//! `track_heading.svg` and `track_force.svg`.

use crate::output::{OutputArgs, emit, write};
use crate::plot::{Layer, Plot};
use anyhow::{Context as _, Result, bail};
use sim::experiment::matched::Study;
use sim::experiment::tracked::{TrackedMeasures, TrackedRun};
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
    /// Skip the sensitivity study (15 start offsets).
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
    if let Some(name) = &args.engine {
        config.physics.integrator.engine = Engine::from_name(name)
            .map_err(anyhow::Error::msg)
            .context("--engine")?;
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
    let sim = study.matched.measures.as_ref().ok();
    let json = serde_json::json!({
        "schema": "scatter.track/1",
        "file": args.file.display().to_string(),
        "posts": tracked.posts,
        "config": study.matched.config,
        "start": study.start,
        "robot": study.robot,
        "simulation": study.matched.measures.as_ref().map_err(ToString::to_string),
        "sensitivity": study.sensitivity,
    });
    let Some(dir) = args.output.dir() else {
        return emit(None, "track.json", &json);
    };
    emit(Some(dir), "track.json", &json)?;
    write(dir, "track.md", table(&study.robot, sim))?;
    write(dir, "track_paths.svg", paths_plot(&study, &tracked).svg())?;
    write(
        dir,
        "track_heading.svg",
        heading_plot(&study.robot, sim).svg(),
    )?;
    if let Some(force) = &tracked.force {
        let simulated = study.matched.run.force.as_ref();
        write(dir, "track_force.svg", force_plot(force, simulated).svg())?;
    }
    Ok(())
}

/// The measures of the robot and the simulation, as a Markdown table.
pub fn table(robot: &TrackedMeasures, sim: Option<&TrackedMeasures>) -> String {
    let reading = |v: Option<f64>| v.map_or("–".to_string(), |v| format!("{v:.2}"));
    let simulated = sim.map(TrackedMeasures::readings);
    let mut out =
        String::from("| measure | robot | simulation | unit |\n| --- | --- | --- | --- |\n");
    for (k, (name, unit, value)) in robot.readings().into_iter().enumerate() {
        let sim = simulated.map_or("–".to_string(), |s| reading(s[k].2));
        out.push_str(&format!(
            "| {name} | {} | {sim} | {unit} |\n",
            reading(value)
        ));
    }
    out.push_str(&format!(
        "\nContacts from: robot {:?}, simulation {:?}.\n",
        robot.contact_source,
        sim.map(|s| s.contact_source)
    ));
    out
}

fn paths_plot(study: &Study, tracked: &TrackedRun) -> Plot {
    let head = |run: &TrackedRun| -> Vec<(f64, f64)> {
        run.tracks.markers[0]
            .iter()
            .zip(&run.tracks.times)
            .filter(|(p, t)| p.is_finite() && **t >= study.start.time)
            // 20 samples a second are plenty for the figure.
            .step_by(6)
            .map(|(p, _)| (p.y, p.x))
            .collect()
    };
    let mut layers = vec![
        Layer::Line {
            points: head(tracked),
            colour: "#1f77b4",
            dashed: false,
            label: "robot's head".into(),
        },
        Layer::Line {
            points: head(&study.matched.run),
            colour: "#d62728",
            dashed: true,
            label: "simulated head".into(),
        },
    ];
    for post in &tracked.posts {
        layers.push(Layer::Line {
            points: (0..=48)
                .map(|k| {
                    let a = std::f64::consts::TAU * k as f64 / 48.0;
                    (
                        post.centre.y + post.radius * a.sin(),
                        post.centre.x + post.radius * a.cos(),
                    )
                })
                .collect(),
            colour: "#333333",
            dashed: false,
            label: String::new(),
        });
    }
    Plot {
        title: "Head paths from the start of motion".into(),
        x_label: "z along the floor (m)".into(),
        y_label: "x lateral (m)".into(),
        layers,
    }
}

fn heading_plot(robot: &TrackedMeasures, sim: Option<&TrackedMeasures>) -> Plot {
    let series = |m: &TrackedMeasures| {
        m.heading
            .iter()
            .map(|&(t, h)| (t, h.to_degrees()))
            .collect()
    };
    let mut layers = vec![Layer::Line {
        points: series(robot),
        colour: "#1f77b4",
        dashed: false,
        label: "robot".into(),
    }];
    if let Some(sim) = sim {
        layers.push(Layer::Line {
            points: series(sim),
            colour: "#d62728",
            dashed: true,
            label: "simulation".into(),
        });
    }
    Plot {
        title: "Heading of travel (over one period)".into(),
        x_label: "t (s, 0 at the force record's first contact)".into(),
        y_label: "heading (deg from +z toward +x)".into(),
        layers,
    }
}

fn force_plot(
    measured: &sim::experiment::tracked::ForceRecord,
    simulated: Option<&sim::experiment::tracked::ForceRecord>,
) -> Plot {
    let series = |f: &sim::experiment::tracked::ForceRecord, every: usize| {
        f.times
            .iter()
            .zip(&f.force)
            .step_by(every)
            .map(|(&t, v)| (t, v.length()))
            .collect()
    };
    let mut layers = vec![Layer::Line {
        points: series(measured, 2),
        colour: "#1f77b4",
        dashed: false,
        label: "measured".into(),
    }];
    if let Some(sim) = simulated {
        layers.push(Layer::Line {
            points: series(sim, 2),
            colour: "#d62728",
            dashed: false,
            label: "simulated".into(),
        });
    }
    Plot {
        title: "Force on the post".into(),
        x_label: "t (s)".into(),
        y_label: "|F| (N)".into(),
        layers,
    }
}
