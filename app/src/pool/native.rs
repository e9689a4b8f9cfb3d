//! The desktop's pool: native threads taking tasks from one queue.

use super::job::{Feed, Finished, Job, Task, TrialPool};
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
                    let finished = super::job::run(&task, || began.elapsed().as_secs_f64() * 1e3);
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
