//! The desktop's pool: native threads taking tasks from one queue. A trial whose thread
//! panics is caught, reported with its index and seed, and run once more; if it panics
//! again it is handed back as a failed trial, so the ensemble never waits for it.

use super::job::{Feed, Finished, Job, Task, TrialPool};
use sim::experiment::trial::Failure;
use std::collections::BTreeSet;
use std::panic::{AssertUnwindSafe, catch_unwind};
use std::sync::mpsc::{Receiver, Sender, channel};
use std::sync::{Arc, Mutex};
use std::time::Instant;

/// What runs one task on a thread.
pub type Runner = Arc<dyn Fn(&Task) -> Finished + Send + Sync>;

/// A task whose trial's code panicked, with the panic's message.
struct Panicked {
    task: Task,
    why: String,
}

/// What a thread hands back for one task: the finished trial, or its panic.
type Done = Result<Finished, Panicked>;

/// Native threads that take tasks from one queue.
pub struct ThreadPool {
    size: usize,
    tasks: Sender<Task>,
    results: Receiver<Done>,
    /// The job being handed out.
    feed: Option<Feed>,
    /// Tasks handed out and not yet returned, of the current job.
    in_flight: usize,
    /// The current job's trials that have panicked once, and were run again.
    retried: BTreeSet<u64>,
    /// What the lab should be told (a trial panicked), once.
    notice: Option<String>,
}

/// The message a panic carried, if it was text.
fn panic_text(payload: &(dyn std::any::Any + Send)) -> String {
    payload
        .downcast_ref::<&str>()
        .map(|s| (*s).to_owned())
        .or_else(|| payload.downcast_ref::<String>().cloned())
        .unwrap_or_else(|| "no message".into())
}

impl ThreadPool {
    /// Starts `size` threads (at least one) that run trials.
    pub fn new(size: usize) -> Self {
        Self::with_runner(
            size,
            Arc::new(|task: &Task| {
                let began = Instant::now();
                super::job::run(task, || began.elapsed().as_secs_f64() * 1e3)
            }),
        )
    }

    /// Starts `size` threads (at least one) that run each task with `runner` (tests give
    /// one that panics).
    pub fn with_runner(size: usize, runner: Runner) -> Self {
        let size = size.max(1);
        let (tasks, queue) = channel::<Task>();
        let (done, results) = channel();
        let queue = Arc::new(Mutex::new(queue));
        for _ in 0..size {
            let (queue, done, runner) = (Arc::clone(&queue), done.clone(), Arc::clone(&runner));
            std::thread::spawn(move || work(&queue, &done, &*runner));
        }
        Self {
            size,
            tasks,
            results,
            feed: None,
            in_flight: 0,
            retried: BTreeSet::new(),
            notice: None,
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

    /// Adds `what` to what the lab will be told.
    fn tell(&mut self, what: String) {
        self.notice = Some(match self.notice.take() {
            Some(earlier) => format!("{earlier} {what}"),
            None => what,
        });
    }

    /// A panicked trial of the current job: run again the first time, and after that handed
    /// back as failed. Says which trial it was either way.
    fn panicked(&mut self, task: Task, why: &str) -> Option<Finished> {
        let (index, seed) = (task.index, task.work.seed());
        if self.retried.insert(index) {
            log::warn!("trial {index} (seed {seed}) panicked: {why}; running it again");
            self.tell(format!(
                "Trial {index} (seed {seed}) stopped on an internal error ({why}), and was run \
                 again."
            ));
            if let Some(feed) = &mut self.feed {
                feed.give_back(&[index]);
            }
            return None;
        }
        log::warn!("trial {index} (seed {seed}) panicked again: {why}");
        self.tell(format!(
            "Trial {index} (seed {seed}) stopped on an internal error twice ({why}); it is \
             counted as failed."
        ));
        let failure = Failure::Panicked(why.to_owned());
        Some(Finished {
            job: task.job,
            index,
            trial: task.work.failed(index, failure),
            millis: 0.0,
        })
    }
}

/// A thread's loop: takes tasks from `queue` until it closes, and sends back what became of
/// each.
fn work(
    queue: &Mutex<Receiver<Task>>,
    done: &Sender<Done>,
    runner: &(dyn Fn(&Task) -> Finished + Send + Sync),
) {
    loop {
        let task = match queue.lock() {
            Ok(q) => q.recv(),
            Err(_) => return,
        };
        let Ok(task) = task else { return };
        let outcome = catch_unwind(AssertUnwindSafe(|| runner(&task))).map_err(|payload| {
            let why = panic_text(&*payload);
            Panicked { task, why }
        });
        if done.send(outcome).is_err() {
            return;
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
        self.retried.clear();
        self.feed();
    }

    fn cancel(&mut self) {
        self.feed = None;
    }

    fn drain(&mut self) -> Vec<Finished> {
        let current = self.feed.as_ref().map(Feed::id);
        let mut out = Vec::new();
        while let Ok(done) = self.results.try_recv() {
            let job = match &done {
                Ok(f) => f.job,
                Err(p) => p.task.job,
            };
            if Some(job) != current {
                continue;
            }
            self.in_flight = self.in_flight.saturating_sub(1);
            match done {
                Ok(f) => out.push(f),
                Err(Panicked { task, why }) => out.extend(self.panicked(task, &why)),
            }
        }
        self.feed();
        out
    }

    fn failure(&self) -> Option<String> {
        None
    }

    fn notice(&mut self) -> Option<String> {
        self.notice.take()
    }
}
