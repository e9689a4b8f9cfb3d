//! `scatter`: batch runs of undulatory active collisions from the command line.
//!
//! Every subcommand writes JSON to stdout (or to `--out DIR`). A bad argument or configuration
//! prints one line to stderr and exits with code 2.

mod model_cmd;
mod output;
mod plot;
mod sweep_cmd;

use clap::{Args, Parser, Subcommand, ValueEnum};
use rayon::prelude::*;
use sim::experiment::ensemble::{Ensemble, MapGrid};
use sim::experiment::trial::{Placement, Setup};
use sim::glam::DVec2;
use sim::physics::{Engine, StartPose};
use sim::{Medium, PhysicsConfig, PostLayout};
use std::io::IsTerminal as _;
use std::path::PathBuf;
use std::process::ExitCode;
use std::sync::atomic::{AtomicUsize, Ordering};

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
    /// An ensemble of trials: summary JSON, a CSV of trials, and the probability map as PNG
    /// and CSV.
    Ensemble {
        #[command(flatten)]
        physics: PhysicsArgs,
        /// Number of trials.
        #[arg(long, default_value_t = 100)]
        trials: u64,
        /// Seed for random placement and for the bootstrap.
        #[arg(long, default_value_t = 1)]
        seed: u64,
        /// Place on an even grid instead of at random.
        #[arg(long)]
        grid: bool,
        /// Run only shard `i` of `n` (trials with index % n == i), e.g. `--shard 0/4`.
        #[arg(long, value_parser = parse_shard)]
        shard: Option<(u64, u64)>,
        /// Worker threads (default: every core).
        #[arg(long)]
        threads: Option<usize>,
        /// Resamples for the placement-noise model (the paper used 10,000).
        #[arg(long, default_value_t = 10_000)]
        noise_resamples: usize,
        #[command(flatten)]
        output: OutputArgs,
    },
    /// The §7 sweeps: theta_70 against the gap for each amplitude and frequency, with the
    /// fit theta_70 = (180/pi) D/d and its 95 % prediction band, D against 2 l sin(zeta_max),
    /// and the collapse of theta_70/zeta_max against omega tau_max,70.
    Sweep {
        #[command(flatten)]
        physics: PhysicsArgs,
        /// Gaps between post surfaces, cm.
        #[arg(long, value_delimiter = ',', default_value = "4,5,5.7,6.9,9,12,16,20")]
        gaps: Vec<f64>,
        /// Amplitudes zeta_max, rad (default: --amplitude).
        #[arg(long, value_delimiter = ',')]
        amplitudes: Vec<f64>,
        /// Frequencies, Hz (default: --frequency).
        #[arg(long, value_delimiter = ',')]
        frequencies: Vec<f64>,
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
        #[arg(long, value_parser = parse_shard)]
        shard: Option<(u64, u64)>,
        #[command(flatten)]
        output: OutputArgs,
    },
    /// The particle model (SPEC §8): its map of omega tau over the collision states (eta,
    /// phi) of one post, with the forbidden region, as JSON, CSV and SVG.
    Model {
        #[command(flatten)]
        physics: PhysicsArgs,
        /// Columns over the wave phase eta.
        #[arg(long, default_value_t = 400)]
        eta_bins: usize,
        /// Rows over the impact location phi.
        #[arg(long, default_value_t = 250)]
        phi_bins: usize,
        #[command(flatten)]
        output: OutputArgs,
    },
    /// The particle model against the simulation, head trial by head trial: t0, t_f, omega
    /// tau, the longest contact per phi, and alpha against gamma as the head leaves.
    Compare {
        #[command(flatten)]
        physics: PhysicsArgs,
        /// Number of trials, when no --ensemble is given.
        #[arg(long, default_value_t = 300)]
        trials: u64,
        /// Seed for random placement.
        #[arg(long, default_value_t = 1)]
        seed: u64,
        /// Compare an ensemble already run (its `ensemble.json`); the physics options are
        /// then ignored.
        #[arg(long)]
        ensemble: Option<PathBuf>,
        /// Worker threads (default: every core).
        #[arg(long)]
        threads: Option<usize>,
        #[command(flatten)]
        output: OutputArgs,
    },
    /// Remapping (SPEC §9): a row's head collisions against a single post's, from the
    /// `ensemble.json` of each (same gait).
    Remap {
        /// The single-post ensemble's `ensemble.json`.
        #[arg(long)]
        single: PathBuf,
        /// The row's ensemble's `ensemble.json`.
        #[arg(long)]
        row: PathBuf,
        #[command(flatten)]
        output: OutputArgs,
    },
    /// Merges shards: the `ensemble.json` files of an ensemble's shards into one ensemble,
    /// written like `ensemble`; or the `sweep.json` files of a sweep's shards into one sweep.
    Merge {
        /// The shards' `ensemble.json` or `sweep.json` files.
        #[arg(required = true)]
        inputs: Vec<PathBuf>,
        /// Seed for the bootstrap.
        #[arg(long, default_value_t = 1)]
        seed: u64,
        /// Resamples for the placement-noise model.
        #[arg(long, default_value_t = 10_000)]
        noise_resamples: usize,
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

#[derive(Clone, Copy, ValueEnum)]
enum Solver {
    /// Ideal servos: the shape follows the gait exactly (3 degrees of freedom; the default).
    Ideal,
    /// rapier2d: thirteen bodies and twelve stiff servo joints.
    Rapier,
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
    /// The solver that steps the robot.
    #[arg(long, value_enum, default_value = "ideal")]
    engine: Solver,
    /// Longest a trial may run, s.
    #[arg(long, default_value_t = 120.0)]
    time_cap: f64,
    /// Read the physics from this JSON configuration (the format the app exports); the
    /// options above are then ignored.
    #[arg(long)]
    config: Option<PathBuf>,
}

#[derive(Args)]
struct OutputArgs {
    /// Write the JSON into this directory instead of stdout.
    #[arg(long)]
    out: Option<PathBuf>,
}

fn parse_shard(text: &str) -> Result<(u64, u64), String> {
    let bad = || format!("expected i/n with 0 <= i < n, e.g. --shard 0/4, got {text:?}");
    let (i, n) = text.split_once('/').ok_or_else(bad)?;
    let (i, n) = (
        i.trim().parse::<u64>().map_err(|_| bad())?,
        n.trim().parse::<u64>().map_err(|_| bad())?,
    );
    if i < n { Ok((i, n)) } else { Err(bad()) }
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
        if let Some(path) = &self.config {
            let text =
                std::fs::read_to_string(path).map_err(|e| format!("{}: {e}", path.display()))?;
            return sim::Config::from_json(&text)
                .map(|c| c.physics)
                .map_err(|e| format!("{}: {e}", path.display()));
        }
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
                    reference_speed: sim::world::ground::VISCOUS_REFERENCE_SPEED,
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
        config.integrator.engine = match self.engine {
            Solver::Ideal => Engine::Ideal,
            Solver::Rapier => Engine::Rapier,
        };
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

/// What an ensemble or merge writes: everything into `--out`, or the summary to stdout.
fn write_ensemble(
    output: &OutputArgs,
    setup: &Setup,
    ensemble: &Ensemble,
    seed: u64,
    noise_resamples: usize,
) -> Result<(), String> {
    let omega = setup.physics.gait.omega();
    let summary = sim::io::export::summary_json(setup, ensemble, seed, noise_resamples);
    let statistics: sim::Statistics =
        serde_json::from_value(summary["statistics"].clone()).map_err(|e| e.to_string())?;
    let noisy: sim::stats::Histogram =
        serde_json::from_value(summary["theta_all_with_placement_noise"].clone())
            .map_err(|e| e.to_string())?;
    let Some(dir) = &output.out else {
        return emit(output, "summary.json", &summary);
    };
    emit(output, "summary.json", &summary)?;
    let write = |name: &str, text: String| {
        let path = dir.join(name);
        std::fs::write(&path, text).map_err(|e| format!("{}: {e}", path.display()))
    };
    write("trials.csv", sim::io::export::trials_csv(ensemble))?;
    write("map.csv", output::map_csv(ensemble))?;
    let shard =
        serde_json::json!({ "schema": "scatter.ensemble/1", "setup": setup, "ensemble": ensemble });
    write(
        "ensemble.json",
        serde_json::to_string(&shard).map_err(|e| e.to_string())?,
    )?;
    write("theta.svg", output::theta_plot(&statistics, &noisy))?;
    write(
        "theta_vs_omega_tau.svg",
        output::omega_tau_plot(ensemble, &statistics, omega),
    )?;
    output::map_png(ensemble, setup, &dir.join("map.png"))
}

/// Runs `indices` on every worker, with a progress line on a terminal's stderr.
fn run_trials(setup: &Setup, starts: &[(u64, DVec2)]) -> Ensemble {
    let done = AtomicUsize::new(0);
    let total = starts.len();
    let began = std::time::Instant::now();
    let show = std::io::stderr().is_terminal();
    let records: Vec<_> = std::thread::scope(|scope| {
        let progress = show.then(|| {
            scope.spawn(|| {
                loop {
                    let n = done.load(Ordering::Relaxed);
                    let elapsed = began.elapsed().as_secs_f64();
                    let eta = if n > 0 {
                        elapsed / n as f64 * (total - n) as f64
                    } else {
                        f64::NAN
                    };
                    eprint!(
                        "\r{n}/{total} trials, {:.1} trials/s, ETA {eta:.0} s   ",
                        n as f64 / elapsed.max(1e-9)
                    );
                    if n >= total {
                        eprintln!();
                        break;
                    }
                    std::thread::sleep(std::time::Duration::from_millis(250));
                }
            })
        });
        let records = starts
            .par_iter()
            .map(|&(index, start)| {
                let record = setup.run(index, start);
                done.fetch_add(1, Ordering::Relaxed);
                record
            })
            .collect();
        if let Some(p) = progress {
            let _ = p.join();
        }
        records
    });
    let mut ensemble = Ensemble::new(MapGrid::default());
    for r in &records {
        ensemble.add(r);
    }
    ensemble
}

fn limit_threads(threads: Option<usize>) -> Result<(), String> {
    match threads {
        Some(0) => Err("--threads must be at least 1".into()),
        Some(n) => rayon::ThreadPoolBuilder::new()
            .num_threads(n)
            .build_global()
            .map_err(|e| e.to_string()),
        None => Ok(()),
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
            let heading =
                sim::experiment::free_run::calibrate_heading(&config).map_err(|e| e.to_string())?;
            let start = StartPose {
                head: DVec2::ZERO,
                heading,
            };
            let run = sim::experiment::free_run::simulate(&config, start, duration)
                .map_err(|e| e.to_string())?;
            let figures =
                sim::experiment::free_run::measure(&run.tracks, 7).map_err(|e| e.to_string())?;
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
        Command::Ensemble {
            physics,
            trials,
            seed,
            grid,
            shard,
            threads,
            noise_resamples,
            output,
        } => {
            if !(1..=10_000_000).contains(&trials) {
                return Err(format!("--trials must be 1 to 10000000, got {trials}"));
            }
            let config = physics.config()?;
            limit_threads(threads)?;
            let setup = Setup::new(config, physics.time_cap).map_err(|e| e.to_string())?;
            let placement = if grid {
                Placement::Grid
            } else {
                Placement::Random
            };
            let (i, n) = shard.unwrap_or((0, 1));
            let starts: Vec<(u64, DVec2)> = (0..trials)
                .filter(|k| k % n == i)
                .map(|k| (k, setup.place(placement, seed, k, trials)))
                .collect();
            let ensemble = run_trials(&setup, &starts);
            write_ensemble(&output, &setup, &ensemble, seed, noise_resamples)
        }
        Command::Sweep {
            physics,
            gaps,
            amplitudes,
            frequencies,
            trials,
            seed,
            threads,
            shard,
            output,
        } => {
            let base = physics.config()?;
            limit_threads(threads)?;
            if !(2..=100_000).contains(&trials) {
                return Err(format!("--trials must be 2 to 100000, got {trials}"));
            }
            let amplitudes = if amplitudes.is_empty() {
                vec![base.gait.amplitude]
            } else {
                amplitudes
            };
            let frequencies = if frequencies.is_empty() {
                vec![base.gait.frequency]
            } else {
                frequencies
            };
            let gaps: Vec<f64> = gaps.iter().map(|g| g / 100.0).collect();
            // Check every combination before running any.
            for &a in &amplitudes {
                for &f in &frequencies {
                    for &g in &gaps {
                        let mut c = base.clone();
                        c.gait.amplitude = a;
                        c.gait.frequency = f;
                        c.posts = PostLayout::Row {
                            count: 5,
                            gap: g,
                            radius: sim::POST_RADIUS,
                        };
                        c.validate().map_err(|e| e.to_string())?;
                    }
                }
            }
            let plan = sweep_cmd::Plan {
                base,
                gaps: &gaps,
                amplitudes: &amplitudes,
                frequencies: &frequencies,
                trials,
                seed,
                time_cap: physics.time_cap,
                shard: shard.unwrap_or((0, 1)),
            };
            sweep_cmd::run(&plan, output.out.as_deref())
        }
        Command::Model {
            physics,
            eta_bins,
            phi_bins,
            output,
        } => {
            for (name, bins) in [("--eta-bins", eta_bins), ("--phi-bins", phi_bins)] {
                if !(4..=4000).contains(&bins) {
                    return Err(format!("{name} must be 4 to 4000, got {bins}"));
                }
            }
            let config = physics.config()?;
            let setup = Setup::new(config, physics.time_cap).map_err(|e| e.to_string())?;
            model_cmd::model(&setup, eta_bins, phi_bins, output.out.as_deref())
        }
        Command::Compare {
            physics,
            trials,
            seed,
            ensemble,
            threads,
            output,
        } => {
            let (setup, ensemble) = match ensemble {
                Some(path) => model_cmd::read_ensemble(&path)?,
                None => {
                    if !(1..=1_000_000).contains(&trials) {
                        return Err(format!("--trials must be 1 to 1000000, got {trials}"));
                    }
                    let config = physics.config()?;
                    limit_threads(threads)?;
                    let setup = Setup::new(config, physics.time_cap).map_err(|e| e.to_string())?;
                    let starts: Vec<(u64, DVec2)> = (0..trials)
                        .map(|k| (k, setup.place(Placement::Random, seed, k, trials)))
                        .collect();
                    let ensemble = run_trials(&setup, &starts);
                    (setup, ensemble)
                }
            };
            model_cmd::compare(&setup, &ensemble, seed, output.out.as_deref())
        }
        Command::Remap {
            single,
            row,
            output,
        } => model_cmd::remap(&single, &row, output.out.as_deref()),
        Command::Merge {
            inputs,
            seed,
            noise_resamples,
            output,
        } => {
            let mut merged: Option<(Setup, Ensemble)> = None;
            let mut sweep: Option<sweep_cmd::Results> = None;
            for path in &inputs {
                let text = std::fs::read_to_string(path)
                    .map_err(|e| format!("{}: {e}", path.display()))?;
                let value: serde_json::Value = serde_json::from_str(&text)
                    .map_err(|e| format!("{}: not JSON: {e}", path.display()))?;
                if value["schema"] == "scatter.sweep/1" {
                    if merged.is_some() {
                        return Err("cannot merge sweeps with ensembles".into());
                    }
                    let part: sweep_cmd::Results = serde_json::from_value(value)
                        .map_err(|e| format!("{}: {e}", path.display()))?;
                    match &mut sweep {
                        None => sweep = Some(part),
                        Some(all) => {
                            if (all.trials_per_point, all.seed, all.segment_length)
                                != (part.trials_per_point, part.seed, part.segment_length)
                            {
                                return Err(format!(
                                    "{}: a shard of another sweep",
                                    path.display()
                                ));
                            }
                            for p in part.points {
                                let key = (p.amplitude, p.frequency, p.gap);
                                if all
                                    .points
                                    .iter()
                                    .any(|q| (q.amplitude, q.frequency, q.gap) == key)
                                {
                                    return Err(format!(
                                        "{}: a point is in two shards",
                                        path.display()
                                    ));
                                }
                                all.points.push(p);
                            }
                        }
                    }
                    continue;
                }
                if sweep.is_some() {
                    return Err("cannot merge sweeps with ensembles".into());
                }
                let (setup, ensemble) = model_cmd::ensemble_from_value(&value, path)?;
                match &mut merged {
                    None => merged = Some((setup, ensemble)),
                    Some((first, all)) => {
                        if *first != setup {
                            return Err(format!(
                                "{}: a shard of a different set-up",
                                path.display()
                            ));
                        }
                        all.merge(&ensemble)
                            .map_err(|e| format!("{}: {e}", path.display()))?;
                    }
                }
            }
            if let Some(all) = sweep {
                return sweep_cmd::finish(
                    all.points,
                    all.trials_per_point,
                    all.seed,
                    all.segment_length,
                    output.out.as_deref(),
                );
            }
            let Some((setup, ensemble)) = merged else {
                return Err("nothing to merge".into());
            };
            write_ensemble(&output, &setup, &ensemble, seed, noise_resamples)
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
