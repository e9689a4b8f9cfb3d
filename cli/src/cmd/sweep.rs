//! `scatter sweep`: the §7 sweeps over gap, amplitude and frequency, with fits and plots; with
//! `--out`, each point's trials kept in a journal as they finish, from which `--resume`
//! continues (see [`crate::journal`]).

use crate::checks;
use crate::journal::{self, Journal};
use crate::output::{OutputArgs, emit, write};
use crate::physics_args::{self, PhysicsArgs};
use crate::plot::{Layer, Plot};
use crate::trials;
use anyhow::{Context as _, Result, ensure};
use sim::experiment::sweep::{InverseGapFit, Population, SweepPoint};
use sim::stats::{Estimate, IntervalFit};
use sim::{Config, MapGrid, Plan, PostLayout, Setup, Shard};
use std::path::Path;

/// Colours for successive amplitudes or frequencies.
const COLOURS: [&str; 6] = sim::io::palette::okabe_ito::SERIES_HEX;

fn degrees(e: &Estimate) -> (f64, f64, f64) {
    (
        e.value.to_degrees(),
        e.low.to_degrees(),
        e.high.to_degrees(),
    )
}

/// One (amplitude, frequency)'s estimate against the gap, in degrees with its interval, and
/// the single post's value as a dashed reference line across the gaps.
fn against_gap(
    points: &[SweepPoint],
    gaps: &[f64],
    (amplitude, frequency): (f64, f64),
    colour: &'static str,
    label: String,
    estimate: impl Fn(&SweepPoint) -> Option<Estimate>,
) -> Vec<Layer> {
    let mine = |p: &&SweepPoint| p.amplitude == amplitude && p.frequency == frequency;
    let mut layers = Vec::new();
    if let Some(e) = points
        .iter()
        .filter(mine)
        .find(|p| p.gap.is_none())
        .and_then(&estimate)
    {
        layers.push(Layer::Line {
            points: gaps
                .iter()
                .map(|g| (g * 100.0, e.value.to_degrees()))
                .collect(),
            colour,
            dashed: true,
            label: "single post".into(),
        });
    }
    layers.push(Layer::Points {
        points: points
            .iter()
            .filter(mine)
            .filter_map(|p| {
                let (t, lo, hi) = degrees(&estimate(p)?);
                Some((p.gap? * 100.0, t, Some((lo, hi))))
            })
            .collect(),
        colour,
        label,
    });
    layers
}

/// The sweep's results, as written to `sweep.json`.
#[derive(serde::Serialize, serde::Deserialize)]
pub struct Results {
    /// `scatter.sweep/1`.
    pub schema: String,
    /// Trials per point.
    pub trials_per_point: u64,
    /// The robot's segment length `l`, m.
    pub segment_length: f64,
    /// Seed.
    pub seed: u64,
    /// One per ensemble.
    pub points: Vec<SweepPoint>,
    /// One fit of theta_70 = (180/pi) D/d per (amplitude, frequency).
    pub inverse_gap_fits: Vec<(f64, f64, Option<InverseGapFit>)>,
    /// D against 2 l sin(zeta_max), over amplitudes (at the first frequency).
    pub d_against_sweep: Option<IntervalFit>,
    /// theta_70 / zeta_max against omega tau_max,70 over every point with head contacts.
    pub collapse: Option<IntervalFit>,
    /// The trials theta_70 against the gap, and its fits, are taken over.
    #[serde(default)]
    pub theta_population: Population,
    /// The trials the collapse's theta_70 is taken over (its tau_max,70 is always over head
    /// trials). A `sweep.json` written before this was a choice used all trials.
    #[serde(default)]
    pub collapse_population: Population,
}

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

/// The populations a sweep's figures use.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Populations {
    /// For theta_70 against the gap and its fits.
    pub theta: Population,
    /// For the collapse's theta_70.
    pub collapse: Population,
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
    /// (SPEC §6's theta_q) or only those with a head-post collision.
    #[arg(long, value_enum, default_value = "all")]
    theta_population: Trials,
    /// Which trials the collapse's theta_70 is taken over. Head trials by default: the
    /// paper's tau_max,70 counts only trials with a head-post collision, so both axes then
    /// count the same trials.
    #[arg(long, value_enum, default_value = "head")]
    collapse_population: Trials,
}

/// One point of a sweep: an ensemble at one amplitude, frequency and post set-up.
struct Point {
    /// The point's configuration (checked).
    config: Config,
    /// The row's gap, m, or `None` for the single post.
    gap: Option<f64>,
}

impl Point {
    /// What the point is, for messages and the progress bar.
    fn label(&self) -> String {
        let gait = &self.config.physics.gait;
        let what = self
            .gap
            .map_or("single post".into(), |g| format!("gap {:.1} cm", g * 100.0));
        format!(
            "amplitude {} rad, f {} Hz, {what}",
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
    fn run(&self, plan: &Plan, journal: Option<&Journal>) -> Result<SweepPoint> {
        let ensemble = trials::run(plan, &self.label(), journal)?;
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

/// Every point of the sweep, in their numbered order (frequencies, then amplitudes, then the
/// single post and each gap), each checked as a configuration file is.
fn points(args: &Args, base: &Config) -> Result<Vec<Point>> {
    let (amplitudes, frequencies) = axes(args, base);
    let radius = match base.physics.posts {
        PostLayout::Single { radius } | PostLayout::Row { radius, .. } => radius,
        _ => sim::POST_RADIUS,
    };
    let mut points = Vec::new();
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
                let point = Point { config, gap };
                physics_args::check(&point.config)
                    .with_context(|| format!("the sweep point at {}", point.label()))?;
                points.push(point);
            }
        }
    }
    Ok(points)
}

/// Runs `scatter sweep`: the sweep's points (those of its shard), then the fits and files.
pub fn run(args: &Args) -> Result<()> {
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
            let sweep = serde_json::json!({
                "frequencies": frequencies,
                "amplitudes": amplitudes,
                "gaps_cm": args.gaps,
                "shard": shard,
            });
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
        results.push(point.run(plan, journal.as_ref())?);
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
    // One order however the points were run or merged: frequency, amplitude, then the single
    // post before the gaps.
    points.sort_by(|a, b| {
        (a.frequency, a.amplitude, a.gap.unwrap_or(-1.0))
            .partial_cmp(&(b.frequency, b.amplitude, b.gap.unwrap_or(-1.0)))
            .unwrap_or(std::cmp::Ordering::Equal)
    });
    let mut combos: Vec<(f64, f64)> = Vec::new();
    for p in &points {
        if !combos.contains(&(p.amplitude, p.frequency)) {
            combos.push((p.amplitude, p.frequency));
        }
    }
    let fits: Vec<(f64, f64, Option<InverseGapFit>)> = combos
        .iter()
        .map(|&(a, f)| {
            let at: Vec<(f64, f64)> = points
                .iter()
                .filter(|p| p.amplitude == a && p.frequency == f)
                .filter_map(|p| Some((p.gap?, p.theta_70_of(populations.theta)?.value)))
                .collect();
            (a, f, InverseGapFit::of(&at))
        })
        .collect();
    let mut gaps: Vec<f64> = points.iter().filter_map(|p| p.gap).collect();
    gaps.sort_by(f64::total_cmp);
    gaps.dedup();
    let gaps = gaps.as_slice();
    let first_frequency = combos.first().map_or(0.0, |c| c.1);
    let l = segment_length;
    let d_points: Vec<(f64, f64)> = fits
        .iter()
        .filter(|(_, f, _)| *f == first_frequency)
        .filter_map(|(a, _, fit)| Some((2.0 * l * a.sin(), fit.as_ref()?.d)))
        .collect();
    let collapse_points: Vec<(f64, f64)> = points
        .iter()
        .filter_map(|p| {
            let omega = std::f64::consts::TAU * p.frequency;
            let tau = p.tau_max_70?.value;
            let theta = p.theta_70_of(populations.collapse)?.value;
            (p.amplitude > 0.0).then(|| (omega * tau, theta / p.amplitude))
        })
        .collect();
    let results = Results {
        schema: "scatter.sweep/1".into(),
        trials_per_point: trials,
        segment_length,
        seed,
        points,
        inverse_gap_fits: fits,
        d_against_sweep: IntervalFit::of(&d_points),
        collapse: IntervalFit::of(&collapse_points),
        theta_population: populations.theta,
        collapse_population: populations.collapse,
    };
    emit(out, "sweep.json", &results)?;
    let Some(dir) = out else {
        return Ok(());
    };
    let write = |name: &str, text: String| write(dir, name, text);
    let mut csv = String::from(
        "amplitude_rad,frequency_hz,gap_cm,used,theta70_deg,theta70_low_deg,theta70_high_deg,theta70_head_deg,theta70_head_low_deg,theta70_head_high_deg,tau_max70_s,phi85_deg\n",
    );
    for p in &results.points {
        let gap = p
            .gap
            .map_or("single".to_string(), |g| format!("{:.2}", g * 100.0));
        let (t, lo, hi) = p
            .theta_70
            .as_ref()
            .map_or((f64::NAN, f64::NAN, f64::NAN), degrees);
        let (th, th_lo, th_hi) = p
            .theta_70_head
            .as_ref()
            .map_or((f64::NAN, f64::NAN, f64::NAN), degrees);
        let tau = p.tau_max_70.map_or(f64::NAN, |e| e.value);
        let phi = p.phi_85.map_or(f64::NAN, |e| e.value.to_degrees());
        csv += &format!(
            "{},{},{gap},{},{t:.3},{lo:.3},{hi:.3},{th:.3},{th_lo:.3},{th_hi:.3},{tau:.4},{phi:.2}\n",
            p.amplitude, p.frequency, p.used
        );
    }
    write("sweep.csv", csv)?;

    // theta_70 against d, with each fit, its band, and the single-post reference.
    let mut layers = Vec::new();
    for (k, (amplitude, frequency, fit)) in results.inverse_gap_fits.iter().enumerate() {
        let colour = COLOURS[k % COLOURS.len()];
        let label = format!("zeta_max {amplitude} rad, f {frequency} Hz");
        if let Some(fit) = fit {
            let (g0, g1) = gaps
                .iter()
                .fold((f64::MAX, f64::MIN), |(a, b), &g| (a.min(g), b.max(g)));
            let curve: Vec<(f64, f64, f64, f64)> = (0..=60)
                .map(|i| {
                    let g = g0 + (g1 - g0) * i as f64 / 60.0;
                    let (y, lo, hi) = fit.predict(g);
                    (g * 100.0, y.to_degrees(), lo.to_degrees(), hi.to_degrees())
                })
                .collect();
            layers.push(Layer::Band {
                points: curve.iter().map(|&(g, _, lo, hi)| (g, lo, hi)).collect(),
                colour,
                label: String::new(),
            });
            layers.push(Layer::Line {
                points: curve.iter().map(|&(g, y, _, _)| (g, y)).collect(),
                colour,
                dashed: false,
                label: format!("fit D = {:.2} cm", fit.d * 100.0),
            });
        }
        layers.extend(against_gap(
            &results.points,
            gaps,
            (*amplitude, *frequency),
            colour,
            label,
            |p| p.theta_70_of(populations.theta),
        ));
    }
    write(
        "theta70_vs_gap.svg",
        Plot {
            title: "Spread behind a row of five posts".into(),
            x_label: "gap d between post surfaces (cm)".into(),
            y_label: match populations.theta {
                Population::All => "theta_70 (degrees), 95 % CI; fit with 95 % prediction band",
                Population::Head => {
                    "theta_70 over head trials (degrees), 95 % CI; fit with 95 % prediction band"
                }
            }
            .into(),
            layers,
        }
        .svg(),
    )?;
    // phi_85 against d (SPEC §9): how far round the posts the longest contacts start.
    let mut layers = Vec::new();
    for (k, (amplitude, frequency, _)) in results.inverse_gap_fits.iter().enumerate() {
        layers.extend(against_gap(
            &results.points,
            gaps,
            (*amplitude, *frequency),
            COLOURS[k % COLOURS.len()],
            format!("zeta_max {amplitude} rad, f {frequency} Hz"),
            |p| p.phi_85,
        ));
    }
    write(
        "phi85_vs_gap.svg",
        Plot {
            title: "Impact location of the longest head contacts behind a row".into(),
            x_label: "gap d between post surfaces (cm)".into(),
            y_label: "phi_85 (degrees, reflected; -90 = leading point), 95 % CI".into(),
            layers,
        }
        .svg(),
    )?;
    if let Some(fit) = &results.d_against_sweep {
        let xs: Vec<f64> = d_points.iter().map(|p| p.0).collect();
        let (x0, x1) = xs
            .iter()
            .fold((f64::MAX, f64::MIN), |(a, b), &x| (a.min(x), b.max(x)));
        write(
            "d_vs_sweep.svg",
            Plot {
                title: "Fitted D against the lateral sweep of a segment".into(),
                x_label: "2 l sin(zeta_max) (cm)".into(),
                y_label: "D (cm)".into(),
                layers: vec![
                    Layer::Line {
                        points: [x0, x1]
                            .iter()
                            .map(|&x| (x * 100.0, (fit.fit.intercept + fit.fit.slope * x) * 100.0))
                            .collect(),
                        colour: COLOURS[1],
                        dashed: false,
                        label: format!("slope {:.2} (r = {:.2})", fit.fit.slope, fit.fit.r),
                    },
                    Layer::Points {
                        points: d_points
                            .iter()
                            .map(|&(x, d)| (x * 100.0, d * 100.0, None))
                            .collect(),
                        colour: COLOURS[0],
                        label: "one fit per amplitude".into(),
                    },
                ],
            }
            .svg(),
        )?;
    }
    if let Some(fit) = &results.collapse {
        let (x0, x1) = collapse_points
            .iter()
            .fold((f64::MAX, f64::MIN), |(a, b), &(x, _)| (a.min(x), b.max(x)));
        write(
            "collapse.svg",
            Plot {
                title: "Collapse over amplitude, frequency and gap".into(),
                x_label: "omega tau_max,70 (rad)".into(),
                y_label: match populations.collapse {
                    Population::All => "theta_70 (all trials) / zeta_max",
                    Population::Head => "theta_70 (head trials) / zeta_max",
                }
                .into(),
                layers: vec![
                    Layer::Line {
                        points: [x0, x1]
                            .iter()
                            .map(|&x| (x, fit.fit.intercept + fit.fit.slope * x))
                            .collect(),
                        colour: COLOURS[1],
                        dashed: false,
                        label: format!(
                            "slope {:.3} [{:.3}, {:.3}]",
                            fit.fit.slope, fit.slope_interval.0, fit.slope_interval.1
                        ),
                    },
                    Layer::Points {
                        points: collapse_points.iter().map(|&(x, y)| (x, y, None)).collect(),
                        colour: COLOURS[0],
                        label: "one ensemble".into(),
                    },
                ],
            }
            .svg(),
        )?;
    }
    Ok(())
}
