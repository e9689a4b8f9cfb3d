//! Trials off the UI thread: what a pool of workers is given ([`Job`], cut into [`Task`]s),
//! what it returns ([`Finished`]), the messages between the page and its Web Workers
//! ([`ToWorker`], [`FromWorker`]), the [`TrialPool`] interface the lab drives, and the
//! [`Roster`] of which worker holds which trials (so a worker that dies or stalls is replaced
//! and its trials run again). The browser's pool of Web Workers lives in the `web` crate;
//! [`ThreadPool`] is the desktop's.
//!
//! A job carries the ensemble's [`Plan`](sim::Plan) or the field's [`FieldWork`], so a trial is the same wherever it runs: in a thread,
//! in a Web Worker, on the UI thread, or in the command line. Every task carries its job's
//! number, and a pool hands back only results of the job it is running now, so stale results
//! from an earlier set-up never reach a new one.

mod job;
mod message;
mod roster;
mod work;

pub use job::{Feed, Finished, Job, Task, TrialPool, run, run_trial};
pub use message::{FromWorker, MAX_BATCH, ToWorker, WorkerState};
pub use roster::{DEPTH, MAX_DEPTH, QUEUED_MS, Roster};
pub use work::{DesignWork, FieldWork, PairWork, Trial, Work, check_index, check_plan};

#[cfg(not(target_arch = "wasm32"))]
mod native;
#[cfg(not(target_arch = "wasm32"))]
pub use native::{Runner, ThreadPool};

#[cfg(all(test, not(target_arch = "wasm32")))]
mod tests;
