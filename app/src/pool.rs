//! Trials off the UI thread: what a pool of workers is given ([`Task`]), what it returns
//! ([`Finished`]), and the [`TrialPool`] interface the lab drives. The browser's pool of Web
//! Workers lives in the `web` crate; [`ThreadPool`] is the desktop's.
//!
//! Every task carries its job's number, and a pool hands back only results of the job it is
//! running now, so stale results from an earlier set-up never reach a new one.

use serde::{Deserialize, Serialize};
use sim::experiment::ensemble::{MapGrid, Summary};
use sim::experiment::trial::{Placement, Setup};

/// One trial for a worker: the job it belongs to, the set-up, and which trial of the ensemble.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Task {
    /// The job (ensemble run) this task belongs to.
    pub job: u64,
    /// The calibrated set-up every trial of the job shares.
    pub setup: Setup,
    /// How starts are placed.
    pub placement: Placement,
    /// The placement seed.
    pub seed: u64,
    /// The ensemble's size (grid placement needs it).
    pub total: u64,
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
    let start = task
        .setup
        .place(task.placement, task.seed, task.index, task.total);
    let record = task.setup.run(task.index, start);
    let pixels = MapGrid::default().pixels_crossed(&record.path);
    Finished {
        job: task.job,
        summary: Summary::of(&record),
        pixels,
        path: record.path.iter().step_by(8).copied().collect(),
        millis: millis(),
    }
}

/// A job for a pool: `total` trials of one set-up.
#[derive(Clone, Debug, PartialEq)]
pub struct Job {
    /// Its number; tasks and results carry it.
    pub id: u64,
    /// The set-up.
    pub setup: Setup,
    /// How starts are placed.
    pub placement: Placement,
    /// The placement seed.
    pub seed: u64,
    /// Trials `0..total`.
    pub total: u64,
}

impl Job {
    /// The task of trial `index`.
    pub fn task(&self, index: u64) -> Task {
        Task {
            job: self.id,
            setup: self.setup.clone(),
            placement: self.placement,
            seed: self.seed,
            total: self.total,
            index,
        }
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
    use super::{Finished, Job, Task, TrialPool};
    use std::sync::mpsc::{Receiver, Sender, channel};
    use std::sync::{Arc, Mutex};
    use std::time::Instant;

    /// Native threads that take tasks from one queue.
    pub struct ThreadPool {
        size: usize,
        tasks: Sender<Task>,
        results: Receiver<Finished>,
        /// The job being run, and the next index to hand out.
        job: Option<(Job, u64)>,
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
                job: None,
                in_flight: 0,
            }
        }

        fn feed(&mut self) {
            let Some((job, next)) = &mut self.job else {
                return;
            };
            while self.in_flight < 2 * self.size && *next < job.total {
                if self.tasks.send(job.task(*next)).is_err() {
                    return;
                }
                *next += 1;
                self.in_flight += 1;
            }
        }
    }

    impl TrialPool for ThreadPool {
        fn size(&self) -> usize {
            self.size
        }

        fn start(&mut self, job: Job) {
            self.job = Some((job, 0));
            self.in_flight = 0;
            self.feed();
        }

        fn cancel(&mut self) {
            self.job = None;
        }

        fn drain(&mut self) -> Vec<Finished> {
            let current = self.job.as_ref().map(|(j, _)| j.id);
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
    use sim::{PhysicsConfig, PostLayout};

    fn setup(posts: PostLayout) -> Setup {
        let physics = PhysicsConfig {
            posts,
            ..Default::default()
        };
        Setup::new(physics, 120.0).expect("the set-up runs")
    }

    #[test]
    fn a_restarted_pool_hands_back_only_the_new_jobs_trials() {
        let old = Job {
            id: 1,
            setup: setup(PostLayout::Single { radius: 0.0225 }),
            placement: Placement::Random,
            seed: 5,
            total: 6,
        };
        let new = Job {
            id: 2,
            setup: setup(PostLayout::row_of_five(0.069)),
            placement: Placement::Random,
            seed: 9,
            total: 4,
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
        // And they are exactly what running the new job here gives.
        let mut pooled = Ensemble::new(MapGrid::default());
        for f in got {
            pooled.add_parts(f.summary, &f.pixels);
        }
        let mut here = Ensemble::new(MapGrid::default());
        for i in 0..new.total {
            let f = run(&new.task(i), || 0.0);
            here.add_parts(f.summary, &f.pixels);
        }
        assert_eq!(pooled.fingerprint(), here.fingerprint());
        assert!(pool.drain().is_empty(), "nothing more once the job is done");
    }
}
