//! Running an ensemble's trials on every worker thread.

use crate::checks;
use crate::progress;
use anyhow::{Context as _, Result};
use rayon::prelude::*;
use sim::experiment::plan::TrialInput;
use sim::{Ensemble, MapGrid, Plan, TrialRecord};

/// Runs the trials of `plan` in parallel, with a progress bar (under `label`, if not empty) on
/// a terminal's stderr, and gathers them in index order.
pub fn run(plan: &Plan, label: &str) -> Ensemble {
    let inputs: Vec<TrialInput> = plan.inputs().collect();
    let bar = progress::trials(inputs.len() as u64, label);
    let records: Vec<TrialRecord> = inputs
        .par_iter()
        .map(|input| {
            let record = plan.setup.run(input.index, input.start);
            bar.inc(1);
            record
        })
        .collect();
    bar.finish();
    let mut ensemble = Ensemble::new(MapGrid::default());
    for record in &records {
        ensemble.add(record);
    }
    ensemble
}

/// Runs the trials on `threads` worker threads (`--threads`), or on every core if `None`.
pub fn limit_threads(threads: Option<usize>) -> Result<()> {
    if let Some(n) = checks::threads(threads)? {
        rayon::ThreadPoolBuilder::new()
            .num_threads(n)
            .build_global()
            .context("starting the worker threads")?;
    }
    Ok(())
}
