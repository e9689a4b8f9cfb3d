//! `scatter`: batch runs of undulatory active collisions from the command line.
//!
//! Every subcommand writes JSON to stdout (or to `--out DIR`). A bad argument or configuration
//! prints one line to stderr and exits with code 2.

use clap::{Args, Parser, Subcommand, ValueEnum};
use sim::glam::DVec2;
use sim::simulation::StartPose;
use sim::trial::{Placement, Setup};
use sim::{Medium, PhysicsConfig, PostLayout};
use std::path::PathBuf;
use std::process::ExitCode;

/// Batch runs of undulatory active collisions (Rieser et al., PRE 2019).
#[derive(Parser)]
#[command(name = "scatter", version, about)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand)]
enum Command {
    /// The gait figures of an unobstructed run: speed, period, advance, amplitude, slip.
    Free {
        #[command(flatten)]
        physics: PhysicsArgs,
        /// Simulated duration, s.
        #[arg(long, default_value_t = 40.0)]
        duration: f64,
        #[command(flatten)]
        output: OutputArgs,
    },
    /// One trial: its measurements and the head's path.
    Trial {
        #[command(flatten)]
        physics: PhysicsArgs,
        /// Seed for random placement.
        #[arg(long, default_value_t = 1)]
        seed: u64,
        /// Index of the trial within its ensemble.
        #[arg(long, default_value_t = 0)]
        index: u64,
        /// Place on an even grid of `--trials` starts instead of at random.
        #[arg(long)]
        grid: bool,
        /// Ensemble size, for grid placement.
        #[arg(long, default_value_t = 100)]
        trials: u64,
        /// Explicit head start `X,Z` in cm, relative to the first post's centre.
        #[arg(long, value_parser = parse_place)]
        place: Option<DVec2>,
        #[command(flatten)]
        output: OutputArgs,
    },
}

#[derive(Clone, Copy, ValueEnum)]
enum Posts {
    /// No posts.
    None,
    /// One post.
    Single,
    /// A row of five.
    Row,
}

#[derive(Clone, Copy, ValueEnum)]
enum Ground {
    /// Passive wheels on a hard floor (the measured law).
    Wheels,
    /// Resistive-force drag in glass beads.
    Granular,
    /// Viscous slender-body drag.
    Viscous,
}

/// The physics every subcommand shares.
#[derive(Args)]
struct PhysicsArgs {
    /// Post set-up.
    #[arg(long, value_enum, default_value = "single")]
    posts: Posts,
    /// Gap between neighbouring post surfaces in a row, cm.
    #[arg(long, default_value_t = 6.9)]
    gap: f64,
    /// Post radius, cm.
    #[arg(long, default_value_t = 2.25)]
    radius: f64,
    /// Joint amplitude zeta_max, rad.
    #[arg(long, default_value_t = 0.605)]
    amplitude: f64,
    /// Undulation frequency, Hz.
    #[arg(long, default_value_t = 0.15)]
    frequency: f64,
    /// The ground.
    #[arg(long, value_enum, default_value = "wheels")]
    medium: Ground,
    /// Robot-post friction coefficient.
    #[arg(long, default_value_t = 0.0)]
    post_friction: f64,
    /// Time step, s.
    #[arg(long)]
    dt: Option<f64>,
    /// Longest a trial may run, s.
    #[arg(long, default_value_t = 120.0)]
    time_cap: f64,
}

#[derive(Args)]
struct OutputArgs {
    /// Write the JSON into this directory instead of stdout.
    #[arg(long)]
    out: Option<PathBuf>,
}

fn parse_place(text: &str) -> Result<DVec2, String> {
    let parts: Vec<&str> = text.split(',').collect();
    let [x, z] = parts.as_slice() else {
        return Err("expected X,Z in cm, e.g. --place 3.5,-40".into());
    };
    let number = |s: &str| {
        s.trim()
            .parse::<f64>()
            .ok()
            .filter(|v| v.is_finite())
            .ok_or_else(|| format!("{s:?} is not a number"))
    };
    Ok(DVec2::new(number(x)?, number(z)?) / 100.0)
}

impl PhysicsArgs {
    fn config(&self) -> Result<PhysicsConfig, String> {
        let cm = |v: f64, name: &str| {
            if v.is_finite() && v > 0.0 {
                Ok(v / 100.0)
            } else {
                Err(format!("--{name} must be a positive number of cm, got {v}"))
            }
        };
        let radius = cm(self.radius, "radius")?;
        let mut config = PhysicsConfig {
            posts: match self.posts {
                Posts::None => PostLayout::None,
                Posts::Single => PostLayout::Single { radius },
                Posts::Row => PostLayout::Row {
                    count: 5,
                    gap: cm(self.gap, "gap")?,
                    radius,
                },
            },
            medium: match self.medium {
                Ground::Wheels => Medium::default(),
                Ground::Granular => Medium::Granular,
                Ground::Viscous => Medium::Viscous {
                    reference_speed: 0.06,
                },
            },
            post_friction: self.post_friction,
            ..Default::default()
        };
        config.gait.amplitude = self.amplitude;
        config.gait.frequency = self.frequency;
        if let Some(dt) = self.dt {
            config.integrator.dt = dt;
        }
        if !(self.time_cap.is_finite() && self.time_cap > 0.0) {
            return Err(format!(
                "--time-cap must be positive, got {}",
                self.time_cap
            ));
        }
        // Building a simulation validates every value in one place.
        sim::Simulation::new(
            config.clone(),
            StartPose {
                head: DVec2::ZERO,
                heading: 0.0,
            },
        )
        .map_err(|e| e.to_string())?;
        Ok(config)
    }
}

fn emit(output: &OutputArgs, name: &str, value: &impl serde::Serialize) -> Result<(), String> {
    let json = serde_json::to_string_pretty(value).map_err(|e| e.to_string())?;
    match &output.out {
        None => {
            println!("{json}");
            Ok(())
        }
        Some(dir) => {
            std::fs::create_dir_all(dir).map_err(|e| format!("{}: {e}", dir.display()))?;
            let path = dir.join(name);
            std::fs::write(&path, json).map_err(|e| format!("{}: {e}", path.display()))
        }
    }
}

fn run(cli: Cli) -> Result<(), String> {
    match cli.command {
        Command::Free {
            physics,
            duration,
            output,
        } => {
            if !(duration.is_finite() && (14.0..=600.0).contains(&duration)) {
                return Err(format!("--duration must be 14 to 600 s, got {duration}"));
            }
            let config = physics.config()?;
            let heading = sim::free_run::calibrate_heading(&config).map_err(|e| e.to_string())?;
            let start = StartPose {
                head: DVec2::ZERO,
                heading,
            };
            let run =
                sim::free_run::simulate(&config, start, duration).map_err(|e| e.to_string())?;
            let figures = sim::free_run::measure(&run.tracks, 7).map_err(|e| e.to_string())?;
            emit(
                &output,
                "free.json",
                &serde_json::json!({
                    "schema": "scatter.free/1",
                    "config": config,
                    "start_heading_rad": heading,
                    "figures": figures,
                    "tracking": run.tracking,
                }),
            )
        }
        Command::Trial {
            physics,
            seed,
            index,
            grid,
            trials,
            place,
            output,
        } => {
            let config = physics.config()?;
            let posts = config.posts.posts();
            let setup = Setup::new(config, physics.time_cap).map_err(|e| e.to_string())?;
            let start = match place {
                Some(offset) => posts.first().map_or(DVec2::ZERO, |p| p.centre) + offset,
                None => {
                    let placement = if grid {
                        Placement::Grid
                    } else {
                        Placement::Random
                    };
                    if grid && index >= trials {
                        return Err(format!("--index {index} is outside a grid of {trials}"));
                    }
                    setup.place(placement, seed, index, trials)
                }
            };
            let record = setup.run(index, start);
            emit(
                &output,
                "trial.json",
                &serde_json::json!({
                    "schema": "scatter.trial/1",
                    "setup": setup,
                    "seed": seed,
                    "record": record,
                }),
            )
        }
    }
}

fn main() -> ExitCode {
    let cli = match Cli::try_parse() {
        Ok(cli) => cli,
        Err(err) if !err.use_stderr() => {
            // --help and --version.
            let _ = err.print();
            return ExitCode::SUCCESS;
        }
        Err(err) => {
            let text = err.to_string();
            let line = text.lines().next().unwrap_or("bad arguments");
            eprintln!("{line}");
            return ExitCode::from(2);
        }
    };
    match run(cli) {
        Ok(()) => ExitCode::SUCCESS,
        Err(message) => {
            eprintln!("error: {message}");
            ExitCode::from(2)
        }
    }
}
