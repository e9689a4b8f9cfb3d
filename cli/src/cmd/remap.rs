//! `scatter remap`: remapping (docs/particle-model.md), a row's head collisions against a single post's,
//! from the `ensemble.json` of each (same gait).

use crate::figures;
use crate::figures::particle::median;
use crate::figures::remap::Remapping;
use crate::output::{OutputArgs, emit};
use crate::results::ensemble::read_ensemble;
use anyhow::{Result, bail};
use sim::Histogram;
use sim::model::remap;
use std::path::PathBuf;

/// The summary's file name.
const NAME: &str = "remap.json";

/// The options of `scatter remap`.
#[derive(clap::Args)]
pub struct Args {
    /// The single-post ensemble's `ensemble.json`.
    #[arg(long)]
    single: PathBuf,
    /// The row's ensemble's `ensemble.json`.
    #[arg(long)]
    row: PathBuf,
    #[command(flatten)]
    output: OutputArgs,
}

/// Runs `scatter remap`: a row's ensemble against a single post's at the same gait.
pub fn run(args: &Args) -> Result<()> {
    let out = args.output.dir();
    let (single_setup, single) = read_ensemble(&args.single)?;
    let (row_setup, row) = read_ensemble(&args.row)?;
    let (a, b) = (&single_setup.physics, &row_setup.physics);
    if !matches!(a.posts, sim::PostLayout::Single { .. }) {
        bail!("--single must be an ensemble of a single post");
    }
    let sim::PostLayout::Row { gap, radius, .. } = b.posts else {
        bail!("--row must be an ensemble of a row of posts");
    };
    if (&a.robot, &a.gait, &a.medium, &a.integrator)
        != (&b.robot, &b.gait, &b.medium, &b.integrator)
        || a.post_friction != b.post_friction
    {
        bail!("the two ensembles differ in more than their posts");
    }
    let omega = a.gait.omega();
    let pitch = gap + 2.0 * radius;
    let posts = b.posts.posts();
    let report = remap::report(
        &row.trials,
        &single.trials,
        &posts,
        pitch,
        single_setup.placement_box.size.x,
        omega,
    );
    let distances: Vec<f64> = report.matches.iter().map(|m| m.distance).collect();
    let histogram = Histogram::of(distances.iter().copied(), 0.0, 1.0, 20);
    let replaced: Vec<&remap::Remapped> = report.remapped.iter().filter(|r| r.replaced).collect();
    let row_stats = row.statistics(omega, 1);
    let summary = serde_json::json!({
        "schema": "scatter.remap/1",
        "gap_m": gap,
        "row_head_fraction": row_stats.head_fraction,
        "row_multiple_head_fraction": row_stats.multiple_head_fraction,
        "single_head_fraction": single.statistics(omega, 1).head_fraction,
        "pitch_m": pitch,
        "row_head_collisions": report.matches.len(),
        "identity_fit": report.identity_fit,
        "median_state_distance_rad": median(&distances),
        "distance_histogram": histogram,
        "distance_deviation_correlation": report.distance_deviation_correlation,
        "single_starts": report.remapped.len(),
        "replaced": report.replaced,
        "replaced_longer": report.replaced_longer,
        "median_tau_remap_over_orig": median(
            &replaced.iter().filter(|r| r.tau_orig > 0.0).map(|r| r.nearest.tau_max / r.tau_orig).collect::<Vec<_>>()
        ),
    });
    let Some(dir) = out else {
        return emit(None, NAME, &summary);
    };
    emit(Some(dir), NAME, &summary)?;
    figures::remap::write_all(
        dir,
        &Remapping {
            gap,
            pitch,
            placement_box: single_setup.placement_box,
            report: &report,
            histogram: &histogram,
            replaced: &replaced,
            row: &row,
            row_stats: &row_stats,
        },
    )
}
