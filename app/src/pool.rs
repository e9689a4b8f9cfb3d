//! Trials off the UI thread: what a pool of workers is given ([`Job`], cut into [`Task`]s),
//! what it returns ([`Finished`]), the messages between the page and its Web Workers
//! ([`ToWorker`], [`FromWorker`]), and the [`TrialPool`] interface the lab drives. The
//! browser's pool of Web Workers lives in the `web` crate; [`ThreadPool`] is the desktop's.
//!
//! A job carries the ensemble's [`Plan`], so a trial is the same wherever it runs: in a thread,
//! in a Web Worker, on the UI thread, or in the command line. Every task carries its job's
//! number, and a pool hands back only results of the job it is running now, so stale results
//! from an earlier set-up never reach a new one.

use serde::{Deserialize, Serialize};
use sim::Plan;
use sim::experiment::ensemble::{MapGrid, Summary};
use std::collections::VecDeque;

/// One trial for a worker: the job it belongs to, the job's plan, and which trial of it.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Task {
    /// The job (ensemble run) this task belongs to.
    pub job: u64,
    /// The plan of the job's ensemble.
    pub plan: Plan,
    /// The trial's index.
    pub index: u64,
}

/// What a worker returns for one trial: everything the live ensemble needs, compactly.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Finished {
    /// The job it belongs to.
    pub job: u64,
    /// The trial's summary.
    pub summary: Summary,
    /// The pixels of the default [`MapGrid`] its head crossed.
    pub pixels: Vec<u32>,
    /// The head path, thinned to every 8th stored point, for drawing, `(x, z)` in m.
    pub path: Vec<[f32; 2]>,
    /// Wall time the worker spent on the trial, ms (0 where no clock is available).
    pub millis: f64,
}

/// Runs `task` to its end. Workers call this, and so can tests, natively.
pub fn run(task: &Task, millis: impl FnOnce() -> f64) -> Finished {
    let record = task.plan.run(task.index);
    let pixels = MapGrid::default().pixels_crossed(&record.path);
    Finished {
        job: task.job,
        summary: Summary::of(&record),
        pixels,
        path: record.path.iter().step_by(8).copied().collect(),
        millis: millis(),
    }
}

/// A job for a pool: the trials of one plan.
#[derive(Clone, Debug, PartialEq)]
pub struct Job {
    /// Its number; tasks and results carry it.
    pub id: u64,
    /// The ensemble to run (the trials of its shard).
    pub plan: Plan,
}

impl Job {
    /// The task of trial `index`.
    pub fn task(&self, index: u64) -> Task {
        Task {
            job: self.id,
            plan: self.plan.clone(),
            index,
        }
    }
}

/// A job being handed out, task by task in index order.
#[derive(Clone, Debug)]
pub struct Feed {
    job: Job,
    /// The indices of the trials not yet handed out.
    left: VecDeque<u64>,
}

impl Feed {
    /// Starts handing out `job`.
    pub fn new(job: Job) -> Self {
        let left = job.plan.indices().collect();
        Self { job, left }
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
}

/// What the page tells a Web Worker.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum ToWorker {
    /// Run this trial and answer with [`FromWorker::Finished`].
    Run(Task),
}

/// What a Web Worker tells the page.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum FromWorker {
    /// Its message handler is in place: it takes tasks.
    Ready,
    /// A trial it ran.
    Finished(Box<Finished>),
    /// Why it could not do what it was told.
    Error(String),
}

impl ToWorker {
    /// The message as JSON text, to post.
    pub fn to_json(&self) -> Result<String, String> {
        serde_json::to_string(self).map_err(|e| format!("a task could not be written: {e}"))
    }

    /// Reads a message the page posted, or says why it cannot.
    pub fn from_json(text: &str) -> Result<Self, String> {
        serde_json::from_str(text).map_err(|e| format!("a task the worker cannot read: {e}"))
    }
}

impl FromWorker {
    /// The message as JSON text, to post; one that cannot be written becomes an error that
    /// says why.
    pub fn to_json(&self) -> String {
        serde_json::to_string(self).unwrap_or_else(|e| {
            let why = Self::Error(format!("a worker's answer could not be written: {e}"));
            serde_json::to_string(&why).unwrap_or_default()
        })
    }

    /// Reads a message a worker posted, or says why it cannot.
    pub fn from_json(text: &str) -> Result<Self, String> {
        serde_json::from_str(text).map_err(|e| format!("a worker sent something unreadable: {e}"))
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
}

#[cfg(not(target_arch = "wasm32"))]
pub use native::ThreadPool;

#[cfg(not(target_arch = "wasm32"))]
mod native {
    use super::{Feed, Finished, Job, Task, TrialPool};
    use std::sync::mpsc::{Receiver, Sender, channel};
    use std::sync::{Arc, Mutex};
    use std::time::Instant;

    /// Native threads that take tasks from one queue.
    pub struct ThreadPool {
        size: usize,
        tasks: Sender<Task>,
        results: Receiver<Finished>,
        /// The job being handed out.
        feed: Option<Feed>,
        /// Tasks handed out and not yet returned, of the current job.
        in_flight: usize,
    }

    impl ThreadPool {
        /// Starts `size` threads (at least one).
        pub fn new(size: usize) -> Self {
            let size = size.max(1);
            let (tasks, queue) = channel::<Task>();
            let (done, results) = channel();
            let queue = Arc::new(Mutex::new(queue));
            for _ in 0..size {
                let queue = Arc::clone(&queue);
                let done = done.clone();
                std::thread::spawn(move || {
                    loop {
                        let task = match queue.lock() {
                            Ok(q) => q.recv(),
                            Err(_) => return,
                        };
                        let Ok(task) = task else { return };
                        let began = Instant::now();
                        let finished = super::run(&task, || began.elapsed().as_secs_f64() * 1e3);
                        if done.send(finished).is_err() {
                            return;
                        }
                    }
                });
            }
            Self {
                size,
                tasks,
                results,
                feed: None,
                in_flight: 0,
            }
        }

        fn feed(&mut self) {
            let Some(feed) = &mut self.feed else {
                return;
            };
            while self.in_flight < 2 * self.size
                && let Some(task) = feed.peek()
            {
                if self.tasks.send(task).is_err() {
                    return;
                }
                feed.pop();
                self.in_flight += 1;
            }
        }
    }

    impl TrialPool for ThreadPool {
        fn size(&self) -> usize {
            self.size
        }

        fn start(&mut self, job: Job) {
            self.feed = Some(Feed::new(job));
            self.in_flight = 0;
            self.feed();
        }

        fn cancel(&mut self) {
            self.feed = None;
        }

        fn drain(&mut self) -> Vec<Finished> {
            let current = self.feed.as_ref().map(Feed::id);
            let mut out = Vec::new();
            while let Ok(f) = self.results.try_recv() {
                if Some(f.job) == current {
                    self.in_flight = self.in_flight.saturating_sub(1);
                    out.push(f);
                }
            }
            self.feed();
            out
        }

        fn failure(&self) -> Option<String> {
            None
        }
    }
}

#[cfg(all(test, not(target_arch = "wasm32")))]
mod tests {
    use super::*;
    use sim::experiment::ensemble::Ensemble;
    use sim::{PhysicsConfig, Placement, PostLayout, Setup, Shard};

    fn plan(posts: PostLayout, seed: u64, trials: u64) -> Plan {
        let physics = PhysicsConfig {
            posts,
            ..Default::default()
        };
        let setup = Setup::new(physics, 120.0).expect("the set-up runs");
        Plan::new(setup, Placement::Random, seed, trials)
    }

    #[test]
    fn a_restarted_pool_hands_back_only_the_new_jobs_trials() {
        let old = Job {
            id: 1,
            plan: plan(PostLayout::Single { radius: 0.0225 }, 5, 6),
        };
        let new = Job {
            id: 2,
            plan: plan(PostLayout::row_of_five(0.069), 9, 4),
        };
        let mut pool = ThreadPool::new(2);
        pool.start(old);
        // Let the old job get going, then replace it mid-run.
        std::thread::sleep(std::time::Duration::from_millis(150));
        let early = pool.drain();
        pool.start(new.clone());
        let mut got = Vec::new();
        let began = std::time::Instant::now();
        while got.len() < 4 && began.elapsed().as_secs() < 120 {
            got.extend(pool.drain());
            std::thread::sleep(std::time::Duration::from_millis(20));
        }
        assert!(early.iter().all(|f| f.job == 1));
        assert_eq!(got.len(), 4, "the new job's trials arrive");
        assert!(
            got.iter().all(|f| f.job == 2),
            "no stale result reaches the new job"
        );
        // And they are exactly what running the new job's plan here gives.
        let mut pooled = Ensemble::new(MapGrid::default());
        for f in got {
            pooled.add_parts(f.summary, &f.pixels);
        }
        let mut here = Ensemble::new(MapGrid::default());
        for input in new.plan.inputs() {
            here.add(&new.plan.run(input.index));
        }
        assert_eq!(pooled.fingerprint(), here.fingerprint());
        assert!(pool.drain().is_empty(), "nothing more once the job is done");
    }

    #[test]
    fn a_feed_hands_out_its_plans_trials_in_order_once() {
        let whole = plan(PostLayout::Single { radius: 0.0225 }, 3, 7);
        let shard = Shard::new(1, 3).expect("a shard");
        for plan in [whole.clone(), whole.sharded(shard)] {
            let mut feed = Feed::new(Job {
                id: 4,
                plan: plan.clone(),
            });
            let mut indices = Vec::new();
            while let Some(task) = feed.peek() {
                assert_eq!(
                    feed.peek().map(|t| t.index),
                    Some(task.index),
                    "peek takes none"
                );
                assert_eq!((task.job, &task.plan), (4, &plan));
                indices.push(task.index);
                feed.pop();
            }
            assert_eq!(indices, plan.indices().collect::<Vec<_>>());
        }
    }

    #[test]
    fn worker_messages_round_trip_and_garbage_is_an_error() {
        let job = Job {
            id: 7,
            plan: plan(PostLayout::Single { radius: 0.0225 }, 3, 20),
        };
        let task = job.task(2);
        let message = ToWorker::Run(task.clone());
        let text = message.to_json().expect("a task is written");
        assert_eq!(ToWorker::from_json(&text), Ok(message));
        let finished = run(&task, || 12.5);
        assert_eq!(finished.job, 7);
        for message in [
            FromWorker::Ready,
            FromWorker::Finished(Box::new(finished)),
            FromWorker::Error("a task the worker cannot read".into()),
        ] {
            assert_eq!(FromWorker::from_json(&message.to_json()), Ok(message));
        }
        for garbage in [
            "",
            "{",
            "null",
            "42",
            r#"{"finished": 3}"#,
            r#"{"run": {}}"#,
            "\"done\"",
        ] {
            let from = FromWorker::from_json(garbage);
            assert!(
                from.as_ref()
                    .is_err_and(|why| why.starts_with("a worker sent something unreadable")),
                "{garbage:?} gave {from:?}"
            );
            let to = ToWorker::from_json(garbage);
            assert!(
                to.as_ref()
                    .is_err_and(|why| why.starts_with("a task the worker cannot read")),
                "{garbage:?} gave {to:?}"
            );
        }
    }
}
