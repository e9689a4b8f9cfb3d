//! `scatter field`: long runs through fields of posts at several densities, against the
//! dilute-limit prediction from a single-post ensemble of the same gait (see
//! `sim::experiment::field_stats`).
//!
//! Writes `field.json` (schema `scatter.field/1`), `field.csv` (a row per density; with
//! `--fields M`, `field_realisations.csv`, a row per field and the spread over fields), the plots
//! `spread_vs_density.svg`, `trapped_vs_density.svg`, `speed_vs_density.svg` and
//! `spread_vs_distance.svg`, and each density's map as `map_<area fraction>.png`. With
//! `--config FILE` whose posts are a field (a lattice, rows or a random field), it runs that
//! field alone, with the file's physics; otherwise the file's physics with the generated fields.

use crate::figures::ensemble::rgb_png;
use crate::figures::field::{compliance_csv, compliance_plots, csv, plots, realisations_csv};
use crate::output::{OutputArgs, emit, write};
use crate::physics_args::{PhysicsArgs, ServoAxis, check, setting_name};
use crate::results::field::{Kind, Output, OverFields, Point, Realisation};
use crate::{progress, trials};
use anyhow::{Result, ensure};
use rayon::prelude::*;
use sim::experiment::{FieldEnsemble, FieldRecord, FieldSetup, PlacementBox, SinglePostScattering};
use sim::world::{Density, Lattice, LatticeKind, Post, RandomField};
use sim::{Config, PostLayout, Servos};
use std::path::Path;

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
    /// Trials per density (per field, with --fields).
    #[arg(long, default_value_t = 100)]
    trials: u64,
    /// Random fields per density, each laid out from its own seed and run with its own
    /// trials: the spread per metre then has an interval over fields beside the one over
    /// trials, in `field_realisations.csv` (random fields only).
    #[arg(long, default_value_t = 1)]
    fields: u64,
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

/// Runs `scatter field`.
pub fn run(args: &Args) -> Result<()> {
    args.physics.no_obstacles("field")?;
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
    ensure!(
        (1..=100).contains(&args.fields),
        "--fields must be 1 to 100, got {}",
        args.fields
    );
    ensure!(
        args.fields == 1 || matches!(args.layout, Kind::Random) && args.physics.config.is_none(),
        "--fields {} needs generated random fields (--layout random, no --config field): a \
         lattice has one layout",
        args.fields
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
    let radii = radii(args, given.as_ref())?;
    // With a range of radii, the single post has the range's middle radius.
    let radius = (radii.0 + radii.1) / 2.0;
    let single = trials::single_post(
        &base.physics,
        base.time_cap,
        (radius, args.seed, args.single_trials),
    )?;
    let fractions = if given.is_some() {
        vec![f64::NAN]
    } else {
        args.fractions.clone()
    };
    let mut points = Vec::new();
    let mut maps = Vec::new();
    for (k, &fraction) in fractions.iter().enumerate() {
        let layouts: Vec<PostLayout> = match &given {
            Some(layout) => vec![layout.clone()],
            None => (0..args.fields)
                .map(|j| layout(args, fraction, radii, k as u64, j))
                .collect(),
        };
        let (point, map) = run_density(args, &base, layouts, given.is_none(), fraction, &single)?;
        points.push(point);
        maps.push(map);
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
        write_files(dir, &output, &maps)?;
    }
    Ok(output)
}

/// The posts' smallest and largest radius (m): the configuration file's field's, or the
/// options'.
fn radii(args: &Args, given: Option<&PostLayout>) -> Result<(f64, f64)> {
    let (radius, radius_max) = match given {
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
    Ok((radius, radius_max))
}

/// A density's map, with what drawing it needs: the area fraction, the ensemble, the start
/// box and the posts.
type DensityMap = (f64, FieldEnsemble, PlacementBox, Vec<Post>);

/// One field's set-up and its trials, numbered from `first`.
fn run_field(
    args: &Args,
    base: &Config,
    layout: &PostLayout,
    generated: bool,
    fraction: f64,
    first: u64,
) -> Result<(FieldSetup, Vec<FieldRecord>)> {
    let mut config = base.clone();
    config.physics.posts = layout.clone();
    check(&config).map_err(|e| {
        if generated {
            e.context(format!("--fractions {fraction}"))
        } else {
            e
        }
    })?;
    let setup = FieldSetup::new(config.physics, config.time_cap, args.trap_cycles)?;
    let bar = progress::trials(args.trials, &format!("area fraction {fraction}"));
    let records: Vec<_> = (first..first + args.trials)
        .into_par_iter()
        .map(|i| {
            let record = setup.run(i, setup.place(args.seed, i));
            bar.inc(1);
            record
        })
        .collect();
    bar.finish_and_clear();
    Ok((setup, records))
}

/// Where the spread is fitted from: where the heads enter the field, m from their start.
fn entry_of(setup: &FieldSetup) -> f64 {
    (setup.min.y - setup.start_box.min.y - setup.start_box.size.y / 2.0).max(0.0)
}

/// The field trials at one density, over one field or several (`layouts`; `generated` when
/// the options made them, so that an error names `--fractions`): the point's results (over
/// every field's trials together, and with several fields each field's and their spread
/// over fields) and the first field's map.
fn run_density(
    args: &Args,
    base: &Config,
    layouts: Vec<PostLayout>,
    generated: bool,
    fraction: f64,
    single: &SinglePostScattering,
) -> Result<(Point, DensityMap)> {
    let mut runs = Vec::new();
    for (j, layout) in (0u64..).zip(&layouts) {
        runs.push(run_field(
            args,
            base,
            layout,
            generated,
            fraction,
            j * args.trials,
        )?);
    }
    let several = layouts.len() > 1;
    let (grid, entry) = (runs[0].0.map_grid(), entry_of(&runs[0].0));
    let mut all = FieldEnsemble::new(grid);
    // With several fields, each field's own ensemble beside the pooled one (the first's is
    // the map); with one, the pooled ensemble is the field's.
    let mut own = Vec::new();
    for ((setup, records), layout) in runs.iter_mut().zip(&layouts) {
        let mut ensemble = FieldEnsemble::new(setup.map_grid());
        for record in records.drain(..) {
            if several {
                all.add(record.clone());
                ensemble.add(record);
            } else {
                all.add(record);
            }
        }
        if several {
            let statistics = ensemble.statistics(args.seed, entry_of(setup));
            own.push((Realisation::of(layout, setup, statistics, single), ensemble));
        }
    }
    let statistics = all.statistics(args.seed, entry);
    let first = &runs[0].0;
    let layout = layouts[0].clone();
    let posts = layout.posts();
    let (fields, mut ensembles): (Vec<Realisation>, Vec<FieldEnsemble>) = own.into_iter().unzip();
    let map = if several {
        ensembles.swap_remove(0)
    } else {
        all
    };
    let point = Point {
        area_fraction: first.area_fraction,
        density_per_m2: first.density,
        posts: posts.len(),
        prediction: single.spread_rate(first.density),
        layout,
        statistics,
        over_fields: OverFields::of(&fields),
        fields,
    };
    Ok((point, (first.area_fraction, map, first.start_box, posts)))
}

/// `field.csv`, the plots against density and each density's map into `dir`.
fn write_files(dir: &Path, output: &Output, maps: &[DensityMap]) -> Result<()> {
    write(dir, "field.csv", csv(&output.points))?;
    if output.points.iter().any(|p| !p.fields.is_empty()) {
        write(
            dir,
            "field_realisations.csv",
            realisations_csv(&output.points),
        )?;
    }
    for (name, svg) in plots(&output.points) {
        write(dir, name, svg)?;
    }
    for (fraction, ensemble, start_box, posts) in maps {
        let image =
            sim::io::export::map_rgb_of(ensemble.grid, &ensemble.probability(), posts, *start_box);
        rgb_png(image, &dir.join(format!("map_{fraction:.3}.png")))?;
    }
    Ok(())
}

/// The field at `fraction`, its posts' radii from `radius` to `radius_max` (m; a lattice's
/// are all `radius`): density `k`'s field `j` (a random field's seed is the run's plus `k`,
/// plus `j` times 2^32).
fn layout(
    args: &Args,
    fraction: f64,
    (radius, radius_max): (f64, f64),
    k: u64,
    j: u64,
) -> PostLayout {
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
            seed: args.seed.wrapping_add(k).wrapping_add(j << 32),
        }),
    }
}
