//! The work of a pool: a [`Job`] (an ensemble's plan or a field's trials, but the trials
//! already done), handed out by a [`Feed`] as [`Task`]s of one trial each, each run by
//! [`run`] to a [`Finished`] trial; and the [`TrialPool`] interface the lab drives.

use super::work::{Trial, Work};
use serde::{Deserialize, Serialize};
use sim::Plan;
use std::collections::{BTreeSet, VecDeque};

/// One trial for a worker: the job it belongs to, the job's work, and which trial of it.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Task {
    /// The job (ensemble or field run) this task belongs to.
    pub job: u64,
    /// What the job runs.
    pub work: Work,
    /// The trial's index.
    pub index: u64,
}

impl Task {
    /// Whether the task can run, or why not: its work can ([`Work::check`]), and its trial
    /// is one of the work's.
    pub fn check(&self) -> Result<(), String> {
        self.work.check()?;
        self.work.check_index(self.index)
    }
}

/// What a worker returns for one trial: everything the live run needs, compactly.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Finished {
    /// The job it belongs to.
    pub job: u64,
    /// The trial's index.
    pub index: u64,
    /// What the trial gave.
    pub trial: Trial,
    /// Wall time the worker spent on the trial, ms (0 where no clock is available).
    pub millis: f64,
}

/// Runs `task` to its end. Threads call this, and so can tests.
pub fn run(task: &Task, millis: impl FnOnce() -> f64) -> Finished {
    run_trial((task.job, &task.work), task.index, millis)
}

/// Runs trial `index` of job `job`'s `work` to its end. Workers call this for each trial of
/// a batch, with the work they were sent once for the job.
pub fn run_trial((job, work): (u64, &Work), index: u64, millis: impl FnOnce() -> f64) -> Finished {
    Finished {
        job,
        index,
        trial: work.run(index),
        millis: millis(),
    }
}

/// A job for a pool: the trials of one ensemble or field, but those already done.
#[derive(Clone, Debug, PartialEq)]
pub struct Job {
    /// Its number; tasks and results carry it.
    pub id: u64,
    /// What to run (an ensemble's trials of its shard, or a field's).
    pub work: Work,
    /// Trials already finished (kept from an earlier visit): they are not handed out.
    pub done: BTreeSet<u64>,
}

impl Job {
    /// Job `id`: every trial of `plan`.
    pub fn new(id: u64, plan: Plan) -> Self {
        Self::of(id, Work::Ensemble(plan))
    }

    /// Job `id`: every trial of `work`.
    pub fn of(id: u64, work: Work) -> Self {
        Self {
            id,
            work,
            done: BTreeSet::new(),
        }
    }

    /// The task of trial `index`.
    pub fn task(&self, index: u64) -> Task {
        Task {
            job: self.id,
            work: self.work.clone(),
            index,
        }
    }
}

/// A job being handed out, task by task in index order (trials given back first).
#[derive(Clone, Debug)]
pub struct Feed {
    job: Job,
    /// The indices of the trials not yet handed out.
    left: VecDeque<u64>,
}

impl Feed {
    /// Starts handing out `job`: its plan's trials, but those it says are done.
    pub fn new(job: Job) -> Self {
        let left = job
            .work
            .indices()
            .filter(|k| !job.done.contains(k))
            .collect();
        Self { job, left }
    }

    /// Puts trials handed out but never finished (their worker died) back at the front, in
    /// the order given; indices of other jobs' trials are for the caller to leave out.
    pub fn give_back(&mut self, indices: &[u64]) {
        for &index in indices.iter().rev() {
            if !self.left.contains(&index) {
                self.left.push_front(index);
            }
        }
    }

    /// How many trials are left to hand out.
    pub fn left(&self) -> usize {
        self.left.len()
    }

    /// The job's number.
    pub fn id(&self) -> u64 {
        self.job.id
    }

    /// The next task to hand out, if any is left; it stays next until [`Feed::pop`].
    pub fn peek(&self) -> Option<Task> {
        self.left.front().map(|&index| self.job.task(index))
    }

    /// Marks the next task handed out.
    pub fn pop(&mut self) {
        self.left.pop_front();
    }

    /// Hands out up to `n` trials at once: their indices, in order.
    pub fn take(&mut self, n: usize) -> Vec<u64> {
        let n = n.min(self.left.len());
        self.left.drain(..n).collect()
    }

    /// The job's work, which every trial it hands out belongs to.
    pub fn work(&self) -> &Work {
        &self.job.work
    }
}

/// Runs trials of one job at a time somewhere other than the UI thread.
pub trait TrialPool {
    /// How many workers run trials at once.
    fn size(&self) -> usize;
    /// Starts `job`, dropping whatever an earlier job still had queued or running.
    fn start(&mut self, job: Job);
    /// Stops the current job; its results are dropped.
    fn cancel(&mut self);
    /// The current job's trials finished since the last call, and keeps the workers fed.
    fn drain(&mut self) -> Vec<Finished>;
    /// Why the pool cannot run trials, if it cannot (the lab then falls back to the UI
    /// thread, with a notice).
    fn failure(&self) -> Option<String>;
    /// How many workers it has replaced because they failed or stalled.
    fn replaced(&self) -> u64 {
        0
    }
    /// What the lab should tell the user about a trial (it panicked and was run again), once.
    fn notice(&mut self) -> Option<String> {
        None
    }
}
