//! `scatter field`: long runs through fields of posts at several densities, against the
//! dilute-limit prediction from a single-post ensemble of the same gait (see
//! `sim::experiment::field_stats`).
//!
//! Writes `field.json` (schema `scatter.field/1`), `field.csv` (a row per density), the plots
//! `spread_vs_density.svg`, `trapped_vs_density.svg`, `speed_vs_density.svg` and
//! `spread_vs_distance.svg`, and each density's map as `map_<area fraction>.png`. With
//! `--config FILE` whose posts are a field (a lattice, rows or a random field), it runs that
//! field alone, with the file's physics; otherwise the file's physics with the generated fields.

use crate::compliance_figures::Across;
use crate::ensemble_figures::rgb_png;
use crate::output::{OutputArgs, emit, write};
use crate::physics_args::{PhysicsArgs, ServoAxis, check, limit_text, setting_name};
use crate::plot::{ErrorPoint, Layer, Plot};
use crate::{progress, trials};
use anyhow::{Result, ensure};
use rayon::prelude::*;
use sim::experiment::{FieldEnsemble, FieldSetup, FieldStatistics, SinglePostScattering};
use sim::world::{Density, Lattice, LatticeKind, RandomField};
use sim::{Config, Ensemble, Estimate, Placement, Plan, PostLayout, Servos, Setup};
use std::fmt::Write as _;
use std::path::Path;

const COLOURS: [&str; 6] = sim::io::palette::okabe_ito::SERIES_HEX;

/// A kind of field.
#[derive(Clone, Copy, clap::ValueEnum, serde::Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Kind {
    /// A square lattice, its rows across the heading.
    Square,
    /// A triangular (hexagonal) lattice.
    Triangular,
    /// A random field (random sequential adsorption).
    Random,
}

/// The options of `scatter field`.
#[derive(clap::Args)]
pub struct Args {
    #[command(flatten)]
    physics: PhysicsArgs,
    /// The field's kind.
    #[arg(long, value_enum, default_value = "random")]
    layout: Kind,
    /// Area fractions to run, comma-separated.
    #[arg(
        long,
        value_delimiter = ',',
        default_value = "0.005,0.01,0.02,0.04,0.08,0.15"
    )]
    fractions: Vec<f64>,
    /// The field's width across the heading, m (wide, so that few robots leave by a side).
    #[arg(long, default_value_t = 8.0)]
    width: f64,
    /// The field's depth along the heading, m.
    #[arg(long, default_value_t = 3.0)]
    depth: f64,
    /// A lattice's angle to the robot's initial heading, degrees.
    #[arg(long, default_value_t = 0.0, allow_negative_numbers = true)]
    angle: f64,
    /// A random field's smallest gap between post surfaces, cm.
    #[arg(long, default_value_t = 0.0)]
    min_gap: f64,
    /// A random field's largest post radius, cm: radii uniform from --radius to this (default:
    /// all posts of --radius). The single-post ensemble uses the range's middle radius.
    #[arg(long)]
    radius_max: Option<f64>,
    /// Undulations without net progress that count as trapped.
    #[arg(long, default_value_t = 3)]
    trap_cycles: usize,
    /// Trials per density.
    #[arg(long, default_value_t = 100)]
    trials: u64,
    /// Trials of the single-post ensemble behind the prediction.
    #[arg(long, default_value_t = 400)]
    single_trials: u64,
    /// Seed of the placements, the random fields and the bootstrap.
    #[arg(long, default_value_t = 1)]
    seed: u64,
    /// Worker threads (default: every core).
    #[arg(long)]
    threads: Option<usize>,
    #[command(flatten)]
    servo_axis: ServoAxis,
    #[command(flatten)]
    output: OutputArgs,
}

/// One density's results.
#[derive(serde::Serialize)]
struct Point {
    area_fraction: f64,
    density_per_m2: f64,
    posts: usize,
    layout: PostLayout,
    prediction: Estimate,
    statistics: FieldStatistics,
}

/// The whole output of one servo setting.
#[derive(serde::Serialize)]
struct Output {
    schema: &'static str,
    /// The compliant engine's servos, on a sweep over them.
    #[serde(skip_serializing_if = "Option::is_none")]
    servos: Option<Servos>,
    kind: Kind,
    width_m: f64,
    depth_m: f64,
    trials_per_density: u64,
    seed: u64,
    single_post: SinglePostScattering,
    points: Vec<Point>,
}

/// Runs `scatter field`.
pub fn run(args: &Args) -> Result<()> {
    ensure!(
        !args.fractions.is_empty(),
        "--fractions needs at least one value"
    );
    ensure!(
        args.trials >= 2,
        "--trials must be at least 2, got {}",
        args.trials
    );
    ensure!(
        args.single_trials >= 2,
        "--single-trials must be at least 2, got {}",
        args.single_trials
    );
    trials::limit_threads(args.threads)?;
    let base = args.physics.config(Config::default())?;
    let settings = args.servo_axis.settings(&base.physics.servos);
    if settings == [None] {
        run_at(args, base, None, args.output.dir())?;
        return Ok(());
    }
    // A sweep over the servos: each setting's field files in its own folder, and the
    // comparison across settings beside them.
    let mut outputs = Vec::new();
    for servos in settings.into_iter().flatten() {
        let mut config = base.clone();
        config.physics.integrator.engine = sim::Engine::Compliant;
        config.physics.servos = servos;
        check(&config)?;
        let dir = args.output.dir().map(|d| d.join(setting_name(&servos)));
        outputs.push(run_at(args, config, Some(servos), dir.as_deref())?);
    }
    let comparison = serde_json::json!({
        "schema": "scatter.field-compliance/1",
        "settings": outputs,
    });
    emit(args.output.dir(), "field_compliance.json", &comparison)?;
    if let Some(dir) = args.output.dir() {
        write(dir, "field_compliance.csv", compliance_csv(&outputs))?;
        for (name, svg) in compliance_plots(&outputs) {
            write(dir, name, svg)?;
        }
    }
    Ok(())
}

/// One servo setting's runs: the single post and every density, written into `out` (or the
/// JSON to stdout).
fn run_at(args: &Args, base: Config, servos: Option<Servos>, out: Option<&Path>) -> Result<Output> {
    // A configuration file whose posts are a field runs that field alone.
    let given = (args.physics.config.is_some() && base.physics.posts.is_field())
        .then(|| base.physics.posts.clone());
    let (radius, radius_max) = match &given {
        Some(PostLayout::Random(f)) => (f.radius_min, f.radius_max),
        Some(posts) => {
            let r = posts.posts().first().map_or(sim::POST_RADIUS, |p| p.radius);
            (r, r)
        }
        None => {
            let r = args.physics.radius / 100.0;
            (r, args.radius_max.map_or(r, |cm| cm / 100.0))
        }
    };
    ensure!(
        radius_max >= radius,
        "--radius-max ({} cm) must be at least the radius ({} cm)",
        radius_max * 100.0,
        radius * 100.0
    );
    // With a range of radii, the single post has the range's middle radius.
    let single = single_post(args, &base, (radius + radius_max) / 2.0)?;
    let mut points = Vec::new();
    let mut maps = Vec::new();
    let fractions = if given.is_some() {
        vec![f64::NAN]
    } else {
        args.fractions.clone()
    };
    for (k, &fraction) in fractions.iter().enumerate() {
        let layout = given
            .clone()
            .unwrap_or_else(|| layout(args, fraction, (radius, radius_max), k as u64));
        let mut config = base.clone();
        config.physics.posts = layout.clone();
        check(&config).map_err(|e| match given {
            Some(_) => e,
            None => e.context(format!("--fractions {fraction}")),
        })?;
        let setup = FieldSetup::new(config.physics, config.time_cap, args.trap_cycles)?;
        let grid = setup.map_grid();
        let bar = progress::trials(args.trials, &format!("area fraction {fraction}"));
        let records: Vec<_> = (0..args.trials)
            .into_par_iter()
            .map(|i| {
                let record = setup.run(i, setup.place(args.seed, i));
                bar.inc(1);
                record
            })
            .collect();
        bar.finish_and_clear();
        let mut ensemble = FieldEnsemble::new(grid);
        for record in records {
            ensemble.add(record);
        }
        // The spread is fitted from where the heads enter the field.
        let entry = (setup.min.y - setup.start_box.min.y - setup.start_box.size.y / 2.0).max(0.0);
        let statistics = ensemble.statistics(args.seed, entry);
        maps.push((
            setup.area_fraction,
            ensemble,
            setup.start_box,
            layout.posts(),
        ));
        points.push(Point {
            area_fraction: setup.area_fraction,
            density_per_m2: setup.density,
            posts: layout.posts().len(),
            prediction: single.spread_rate(setup.density),
            layout,
            statistics,
        });
    }
    let output = Output {
        schema: "scatter.field/1",
        servos,
        kind: args.layout,
        width_m: args.width,
        depth_m: args.depth,
        trials_per_density: args.trials,
        seed: args.seed,
        single_post: single,
        points,
    };
    if servos.is_some() && out.is_none() {
        // On a servo sweep without --out, stdout holds the comparison alone.
    } else {
        emit(out, "field.json", &output)?;
    }
    if let Some(dir) = out {
        write(dir, "field.csv", csv(&output.points))?;
        for (name, svg) in plots(&output.points) {
            write(dir, name, svg)?;
        }
        for (fraction, ensemble, start_box, posts) in &maps {
            let image = sim::io::export::map_rgb_of(
                ensemble.grid,
                &ensemble.probability(),
                posts,
                *start_box,
            );
            rgb_png(image, &dir.join(format!("map_{fraction:.3}.png")))?;
        }
    }
    Ok(output)
}

/// The single-post ensemble behind the prediction: heads over twice the free lateral
/// amplitude, which holds every start that touches the post.
fn single_post(args: &Args, base: &Config, radius: f64) -> Result<SinglePostScattering> {
    let mut physics = base.physics.clone();
    physics.posts = PostLayout::Single { radius };
    let mut setup = Setup::new(physics, base.time_cap)?;
    let b = &mut setup.placement_box;
    let width = 2.0 * setup.lateral_amplitude;
    b.min.x -= (width - b.size.x) / 2.0;
    b.size.x = width;
    let plan = Plan::new(setup, Placement::Random, args.seed, args.single_trials);
    let ensemble: Ensemble = trials::run(&plan, "single post", None)?;
    SinglePostScattering::of(&ensemble, width, args.seed)
        .ok_or_else(|| anyhow::anyhow!("the single-post ensemble measured no trials"))
}

/// The field at `fraction`, its posts' radii from `radius` to `radius_max` (m; a lattice's
/// are all `radius`).
fn layout(args: &Args, fraction: f64, (radius, radius_max): (f64, f64), k: u64) -> PostLayout {
    let lattice = |symmetry| {
        PostLayout::Lattice(Lattice::with_fraction(
            symmetry,
            fraction,
            radius,
            args.angle.to_radians(),
            args.width,
            args.depth,
        ))
    };
    match args.layout {
        Kind::Square => lattice(LatticeKind::Square),
        Kind::Triangular => lattice(LatticeKind::Triangular),
        Kind::Random => PostLayout::Random(RandomField {
            density: Density::AreaFraction(fraction),
            radius_min: radius,
            radius_max,
            min_gap: args.min_gap / 100.0,
            width: args.width,
            depth: args.depth,
            seed: args.seed.wrapping_add(k),
        }),
    }
}

/// Every servo setting and density: crossed, trapped, speed and heading spread, with intervals.
fn compliance_csv(outputs: &[Output]) -> String {
    let mut out = String::from(
        "stiffness_nm_per_rad,damping_nms_per_rad,torque_limit_nm,area_fraction,trials,crossed,\
         crossed_fraction,crossed_low,crossed_high,trapped_fraction,trapped_low,trapped_high,\
         speed_ratio,speed_ratio_low,speed_ratio_high,spread_rate,spread_rate_low,spread_rate_high\n",
    );
    for o in outputs {
        let Some(servos) = o.servos else { continue };
        let limit = limit_text(&servos);
        for p in &o.points {
            let s = &p.statistics;
            let crossed = crossed_fraction(s);
            let _ = writeln!(
                out,
                "{},{},{limit},{},{},{},{},{},{},{}",
                servos.stiffness,
                servos.damping,
                p.area_fraction,
                s.trials,
                s.outcomes.crossed,
                cells(&Some(crossed)),
                cells(&Some(s.trapped)),
                cells(&s.speed_ratio),
                cells(&s.spread_rate),
            );
        }
    }
    out
}

/// The fraction of trials that crossed the field, with its Wilson interval.
fn crossed_fraction(s: &FieldStatistics) -> Estimate {
    Estimate::wilson(s.outcomes.crossed, s.trials)
}

/// Crossed, trapped, speed and heading spread against the stiffness (log scale) or, with one
/// stiffness, the torque limit: one series per density.
fn compliance_plots(outputs: &[Output]) -> Vec<(&'static str, String)> {
    let across = Across::of(outputs.iter().filter_map(|o| o.servos));
    let fractions: Vec<f64> = outputs
        .first()
        .map(|o| o.points.iter().map(|p| p.area_fraction).collect())
        .unwrap_or_default();
    let plot = |title: &str, y_label: &str, f: &dyn Fn(&FieldStatistics) -> Option<Estimate>| {
        let layers = fractions
            .iter()
            .enumerate()
            .map(|(k, &fraction)| Layer::Points {
                points: outputs
                    .iter()
                    .filter_map(|o| {
                        let x = across.x(&o.servos?)?;
                        let p = o.points.iter().find(|p| p.area_fraction == fraction)?;
                        let e = f(&p.statistics)?;
                        Some((x, e.value, Some((e.low, e.high))))
                    })
                    .collect(),
                colour: COLOURS[k % COLOURS.len()],
                label: format!("area fraction {fraction:.3}"),
            })
            .collect();
        Plot {
            title: title.into(),
            x_label: across.label().into(),
            y_label: y_label.into(),
            layers,
        }
        .svg()
    };
    vec![
        (
            "crossed_vs_compliance.svg",
            plot(
                "Trials that cross the field, by servo compliance",
                "fraction crossed, 95 % CI",
                &|s| Some(crossed_fraction(s)),
            ),
        ),
        (
            "trapped_vs_compliance.svg",
            plot(
                "Trials trapped in the field, by servo compliance",
                "fraction trapped, 95 % CI",
                &|s| Some(s.trapped),
            ),
        ),
        (
            "speed_vs_compliance.svg",
            plot(
                "Speed through the field, by servo compliance",
                "speed through the field / free speed, 95 % CI",
                &|s| s.speed_ratio,
            ),
        ),
        (
            "spread_vs_compliance.svg",
            plot(
                "Heading spread per metre, by servo compliance",
                "d<theta^2>/ds (rad^2/m), 95 % CI",
                &|s| s.spread_rate,
            ),
        ),
    ]
}

fn cells(e: &Option<Estimate>) -> String {
    match e {
        Some(e) => format!("{},{},{}", e.value, e.low, e.high),
        None => ",,".into(),
    }
}

fn csv(points: &[Point]) -> String {
    let mut out = String::from(
        "area_fraction,density_per_m2,posts,trials,crossed,trapped,escaped_sideways,timed_out,blew_up,\
         spread_rate,spread_rate_low,spread_rate_high,prediction,prediction_low,prediction_high,\
         collision_rate_per_m,collision_rate_low,collision_rate_high,trapped_fraction,trapped_low,trapped_high,\
         speed_ratio,speed_ratio_low,speed_ratio_high,mean_free_path_m,mean_free_path_low,mean_free_path_high\n",
    );
    for p in points {
        let s = &p.statistics;
        let o = s.outcomes;
        let _ = writeln!(
            out,
            "{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{}",
            p.area_fraction,
            p.density_per_m2,
            p.posts,
            s.trials,
            o.crossed,
            o.trapped,
            o.escaped_sideways,
            o.timed_out,
            o.blew_up,
            cells(&s.spread_rate),
            cells(&Some(p.prediction)),
            cells(&s.collision_rate),
            s.trapped.value,
            s.trapped.low,
            s.trapped.high,
            cells(&s.speed_ratio),
            cells(&s.mean_free_path),
        );
    }
    out
}

/// Points with error bars from estimates, against `x`.
fn error_points(points: &[Point], f: impl Fn(&Point) -> Option<Estimate>) -> Vec<ErrorPoint> {
    points
        .iter()
        .filter_map(|p| f(p).map(|e| (p.area_fraction, e.value, Some((e.low, e.high)))))
        .collect()
}

fn plots(points: &[Point]) -> Vec<(&'static str, String)> {
    let spread = Plot {
        title: "Heading spread per metre against density".into(),
        x_label: "area fraction of posts".into(),
        y_label: "d<theta^2>/ds (rad^2/m), 95 % CI".into(),
        layers: vec![
            Layer::Band {
                points: points
                    .iter()
                    .map(|p| (p.area_fraction, p.prediction.low, p.prediction.high))
                    .collect(),
                colour: COLOURS[1],
                label: "dilute prediction n w <theta^2>, 95 % CI".into(),
            },
            Layer::Line {
                points: points
                    .iter()
                    .map(|p| (p.area_fraction, p.prediction.value))
                    .collect(),
                colour: COLOURS[1],
                dashed: true,
                label: "dilute prediction".into(),
            },
            Layer::Points {
                points: error_points(points, |p| p.statistics.spread_rate),
                colour: COLOURS[0],
                label: "simulated".into(),
            },
        ],
    };
    let trapped = Plot {
        title: "Trapped against density".into(),
        x_label: "area fraction of posts".into(),
        y_label: "fraction of trials trapped, 95 % CI".into(),
        layers: vec![Layer::Points {
            points: error_points(points, |p| Some(p.statistics.trapped)),
            colour: COLOURS[2],
            label: "trapped".into(),
        }],
    };
    let speed = Plot {
        title: "Speed through the field against density".into(),
        x_label: "area fraction of posts".into(),
        y_label: "speed through the field / free speed, 95 % CI".into(),
        layers: vec![Layer::Points {
            points: error_points(points, |p| p.statistics.speed_ratio),
            colour: COLOURS[3],
            label: "trials that crossed".into(),
        }],
    };
    let curves = Plot {
        title: "Mean squared heading against distance travelled (while half the trials run)".into(),
        x_label: "distance travelled s (m)".into(),
        y_label: "<theta^2> (rad^2)".into(),
        layers: points
            .iter()
            .enumerate()
            .map(|(k, p)| Layer::Line {
                points: p
                    .statistics
                    .spread
                    .iter()
                    // Where at least half the trials still are: past that, a few wanderers.
                    .filter(|(_, v, n)| 2 * n >= p.statistics.trials && v.is_finite())
                    .map(|&(s, v, _)| (s, v))
                    .collect(),
                colour: COLOURS[k % COLOURS.len()],
                dashed: false,
                label: format!("area fraction {:.3}", p.area_fraction),
            })
            .collect(),
    };
    vec![
        ("spread_vs_density.svg", spread.svg()),
        ("trapped_vs_density.svg", trapped.svg()),
        ("speed_vs_density.svg", speed.svg()),
        ("spread_vs_distance.svg", curves.svg()),
    ]
}
