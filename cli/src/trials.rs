//! Running an ensemble's trials on every worker thread.

use crate::checks;
use crate::journal::{self, Journal, Record};
use crate::progress;
use anyhow::{Context as _, Result, anyhow};
use rayon::prelude::*;
use sim::experiment::SinglePostScattering;
use sim::experiment::plan::TrialInput;
use sim::{Ensemble, MapGrid, Plan};
use std::sync::mpsc;

/// Runs the trials of `plan` in parallel, with a progress bar (under `label`, if not empty) on
/// a terminal's stderr, and gathers them in index order.
///
/// With a `journal` (checked with [`journal::check`]), the trials it holds already are not run
/// again, and every trial that finishes is appended to it; when all are in, it is rewritten in
/// index order. The ensemble is the same either way.
pub fn run(plan: &Plan, label: &str, journal: Option<&Journal>) -> Result<Ensemble> {
    let grid = match journal {
        Some(journal) => journal.grid()?,
        None => MapGrid::default(),
    };
    let (mut records, writer) = match journal {
        Some(journal) => {
            let (records, writer) = journal.open(plan)?;
            (records, Some(writer))
        }
        None => (Vec::new(), None),
    };
    let done: std::collections::BTreeSet<u64> = records.iter().map(|r| r.index).collect();
    let inputs: Vec<TrialInput> = plan.inputs().filter(|i| !done.contains(&i.index)).collect();
    let bar = progress::trials(plan.len(), label);
    if !done.is_empty() {
        bar.set_position(done.len() as u64);
        bar.reset_eta();
    }
    // One thread writes the journal; the workers send it each record's line.
    let (sender, lines) = mpsc::channel::<String>();
    let sender = writer.is_some().then_some(sender);
    let (new, writer) = std::thread::scope(|scope| {
        let writer = writer.map(|writer| scope.spawn(move || writer.keep(&lines)));
        let new: Result<Vec<Record>> = inputs
            .par_iter()
            .map_with(sender, |sender, input| {
                let record = Record::of(&plan.setup.run(input.index, input.start), &grid);
                if let Some(sender) = sender
                    && let Some(line) = record.line()
                {
                    // The writer has stopped: its error is the one to report.
                    sender
                        .send(line)
                        .map_err(|_| anyhow!("the journal's writer stopped"))?;
                }
                bar.inc(1);
                Ok(record)
            })
            .collect();
        let writer = writer
            .map(|w| {
                w.join()
                    .map_err(|_| anyhow!("the journal's writer panicked"))
                    .flatten()
            })
            .transpose();
        (new, writer)
    });
    bar.finish();
    // A writer's error first: it is why the workers stopped, if they did.
    let writer = writer.context("keeping the journal")?;
    records.extend(new?);
    if let Some(writer) = writer {
        writer.finish(&records)?;
    }
    Ok(journal::ensemble_of(grid, &records))
}

/// What one post of `radius` (m) does to a robot of `physics` passing it alone: a single-post
/// ensemble of `trials` trials from `seed` ([`SinglePostScattering::plan`]), with a progress
/// bar.
pub fn single_post(
    physics: &sim::PhysicsConfig,
    time_cap: f64,
    (radius, seed, trials): (f64, u64, u64),
) -> Result<SinglePostScattering> {
    let (plan, width) = SinglePostScattering::plan(physics, time_cap, radius, seed, trials)?;
    let ensemble = run(&plan, "single post", None)?;
    SinglePostScattering::of(&ensemble, width, seed)
        .ok_or_else(|| anyhow!("the single-post ensemble measured no trials"))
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
