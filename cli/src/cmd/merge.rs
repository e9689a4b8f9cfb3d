//! `scatter merge`: the shards of an ensemble (their `ensemble.json`) into one ensemble,
//! written like `scatter ensemble`; the shards of a sweep (their `sweep.json`) into one
//! sweep, written like `scatter sweep`; or the shards of a study of bodies (their
//! `bodies.json`) into one, written like `scatter bodies`.

use crate::cmd::bodies;
use crate::cmd::sweep::{self, Results};
use crate::output::OutputArgs;
use crate::results::bodies as study;
use crate::results::ensemble::{ensemble_from_value, read_json, write_ensemble};
use anyhow::{Context as _, Result, bail, ensure};
use sim::{Ensemble, Setup};
use std::path::{Path, PathBuf};

/// The options of `scatter merge`.
#[derive(clap::Args)]
pub struct Args {
    /// The shards' `ensemble.json`, `sweep.json` or `bodies.json` files.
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
}

/// What has been merged so far.
enum Merged {
    /// Nothing yet.
    Nothing,
    /// Shards of an ensemble.
    Ensemble(Box<Setup>, Ensemble),
    /// Shards of a sweep.
    Sweep(Results),
    /// Shards of a study of bodies.
    Bodies(Box<study::Results>),
}

/// What kind of shard a file holds.
#[derive(PartialEq)]
enum Kind {
    Ensemble,
    Sweep,
    Bodies,
}

impl Merged {
    /// Adds the shard read from a file, as `value`.
    fn add(self, value: serde_json::Value) -> Result<Self> {
        let kind = if value["schema"] == "scatter.sweep/1" {
            Kind::Sweep
        } else if value["schema"] == study::SCHEMA {
            Kind::Bodies
        } else {
            Kind::Ensemble
        };
        Ok(match (self, kind) {
            (Self::Nothing, Kind::Sweep) => Self::Sweep(serde_json::from_value(value)?),
            (Self::Sweep(all), Kind::Sweep) => {
                Self::Sweep(add_sweep(all, serde_json::from_value(value)?)?)
            }
            (Self::Nothing, Kind::Bodies) => Self::Bodies(serde_json::from_value(value)?),
            (Self::Bodies(all), Kind::Bodies) => {
                Self::Bodies(Box::new(add_study(*all, serde_json::from_value(value)?)?))
            }
            (Self::Nothing, Kind::Ensemble) => {
                let (setup, ensemble) = ensemble_from_value(&value)?;
                Self::Ensemble(Box::new(setup), ensemble)
            }
            (Self::Ensemble(first, mut all), Kind::Ensemble) => {
                let (setup, ensemble) = ensemble_from_value(&value)?;
                ensure!(*first == setup, "a shard of a different set-up");
                all.merge(&ensemble)?;
                Self::Ensemble(first, all)
            }
            _ => bail!("cannot merge shards of different kinds (ensembles, sweeps, studies)"),
        })
    }
}

/// `all` with the points of `part`, another shard of the same sweep.
fn add_sweep(mut all: Results, part: Results) -> Result<Results> {
    ensure!(
        (
            all.trials_per_point,
            all.seed,
            all.segment_length,
            all.theta_population,
            all.collapse_population
        ) == (
            part.trials_per_point,
            part.seed,
            part.segment_length,
            part.theta_population,
            part.collapse_population
        ),
        "a shard of another sweep"
    );
    for p in part.points {
        let key = (p.amplitude, p.frequency, p.gap, p.servos);
        ensure!(
            !all.points
                .iter()
                .any(|q| (q.amplitude, q.frequency, q.gap, q.servos) == key),
            "a point is in two shards"
        );
        all.points.push(p);
    }
    Ok(all)
}

/// `all` with the points of `part`, another shard of the same study of bodies.
fn add_study(all: study::Results, part: study::Results) -> Result<study::Results> {
    ensure!(
        (all.trials_per_point, all.seed, &all.design)
            == (part.trials_per_point, part.seed, &part.design),
        "a shard of another study"
    );
    let mut points = all.points;
    for p in part.points {
        let key = (&p.body, &p.medium, p.gap);
        ensure!(
            !points.iter().any(|q| (&q.body, &q.medium, q.gap) == key),
            "a point is in two shards"
        );
        points.push(p);
    }
    Ok(study::Results::new(
        points,
        all.trials_per_point,
        all.seed,
        all.design,
    ))
}

/// Reads one shard and adds it to `merged`.
fn add_file(merged: Merged, path: &Path) -> Result<Merged> {
    let value = read_json(path)?;
    merged
        .add(value)
        .with_context(|| format!("merging {}", path.display()))
}

/// Runs `scatter merge`.
pub fn run(args: &Args) -> Result<()> {
    let mut merged = Merged::Nothing;
    for path in &args.inputs {
        merged = add_file(merged, path)?;
    }
    let out = args.output.dir();
    match merged {
        Merged::Nothing => bail!("nothing to merge"),
        Merged::Sweep(all) => sweep::finish(
            all.points,
            all.trials_per_point,
            all.seed,
            all.segment_length,
            sweep::Populations {
                theta: all.theta_population,
                collapse: all.collapse_population,
            },
            out,
        ),
        Merged::Bodies(all) => {
            let (have, whole) = (all.points.len(), all.design.points());
            ensure!(
                have == whole,
                "the shards hold {have} of the study's {whole} points: a shard is missing"
            );
            bodies::finish(*all, out)
        }
        Merged::Ensemble(setup, ensemble) => {
            write_ensemble(out, &setup, &ensemble, args.seed, args.noise_resamples)
        }
    }
}
