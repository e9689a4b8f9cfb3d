//! An ensemble's files: everything `scatter ensemble` and `scatter merge` write, and the
//! `scatter.ensemble/1` file (`ensemble.json`) that `compare`, `remap` and `merge` read back.

use crate::figures;
use crate::output::{emit, write};
use anyhow::{Context as _, Result, ensure};
use sim::{Ensemble, Setup};
use std::path::Path;

/// The schema of an `ensemble.json`.
const SCHEMA: &str = "scatter.ensemble/1";

/// What an ensemble or merge writes: everything into `out`, or the summary to stdout.
pub fn write_ensemble(
    out: Option<&Path>,
    setup: &Setup,
    ensemble: &Ensemble,
    seed: u64,
    noise_resamples: usize,
) -> Result<()> {
    let omega = setup.physics.gait.omega();
    let summary = sim::io::export::summary_json(setup, ensemble, seed, noise_resamples);
    let statistics: sim::Statistics = serde_json::from_value(summary["statistics"].clone())
        .context("reading back the summary's statistics")?;
    let noisy: sim::stats::Histogram =
        serde_json::from_value(summary["theta_all_with_placement_noise"].clone())
            .context("reading back the summary's placement-noise histogram")?;
    emit(out, "summary.json", &summary)?;
    let Some(dir) = out else {
        return Ok(());
    };
    write(dir, "trials.csv", sim::io::export::trials_csv(ensemble))?;
    write(dir, "map.csv", figures::ensemble::map_csv(ensemble))?;
    let file = serde_json::json!({ "schema": SCHEMA, "setup": setup, "ensemble": ensemble });
    write(
        dir,
        "ensemble.json",
        serde_json::to_string(&file).context("writing ensemble.json")?,
    )?;
    write(
        dir,
        "theta.svg",
        figures::ensemble::theta_plot(&statistics, &noisy),
    )?;
    write(
        dir,
        "theta_vs_omega_tau.svg",
        figures::ensemble::omega_tau_plot(ensemble, &statistics, omega),
    )?;
    figures::ensemble::map_png(ensemble, setup, &dir.join("map.png"))
}

/// Reads a `scatter.ensemble/1` file.
pub fn read_ensemble(path: &Path) -> Result<(Setup, Ensemble)> {
    let value = read_json(path)?;
    ensemble_from_value(&value).with_context(|| format!("reading {}", path.display()))
}

/// Reads a JSON file.
pub fn read_json(path: &Path) -> Result<serde_json::Value> {
    let text =
        std::fs::read_to_string(path).with_context(|| format!("reading {}", path.display()))?;
    serde_json::from_str(&text).with_context(|| format!("reading {}: not JSON", path.display()))
}

/// The set-up and ensemble of a parsed `scatter.ensemble/1` file.
pub fn ensemble_from_value(value: &serde_json::Value) -> Result<(Setup, Ensemble)> {
    ensure!(value["schema"] == SCHEMA, "not a {SCHEMA} file");
    let setup: Setup = serde_json::from_value(value["setup"].clone()).context("its \"setup\"")?;
    let ensemble: Ensemble =
        serde_json::from_value(value["ensemble"].clone()).context("its \"ensemble\"")?;
    Ok((setup, ensemble))
}
