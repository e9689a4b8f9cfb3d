//! Running many trials from Python: on a pool of worker threads, with the interpreter's lock
//! released while they run, a progress callback about ten times a second, and a clean stop at
//! Ctrl-C that keeps every trial that finished.
//!
//! The calling thread holds the lock only between waits of at most [`POLL`]: it collects what
//! the workers sent, asks Python whether a signal arrived (`KeyboardInterrupt` after Ctrl-C),
//! and calls the callback. On an interrupt it raises a flag that every running trial looks at
//! between slices of steps, so that it stops within milliseconds though a trial takes seconds.

use pyo3::exceptions::PyKeyboardInterrupt;
use pyo3::prelude::*;
use rayon::prelude::*;
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::mpsc::{self, Receiver, RecvTimeoutError};
use std::time::{Duration, Instant};

/// Longest the calling thread waits without looking for a signal.
const POLL: Duration = Duration::from_millis(100);

/// Steps a trial runs between two looks at the stop flag.
pub const SLICE: usize = 4096;

/// What a run gathered.
pub struct Gathered<T> {
    /// Each finished item with its number, in number order.
    pub done: Vec<(u64, T)>,
    /// Whether Ctrl-C stopped the run before every item finished.
    pub interrupted: bool,
}

/// A callback told how many items have finished, `offset` plus this run's.
#[derive(Clone, Copy)]
pub struct Progress<'a, 'py> {
    /// The Python callable.
    pub callback: &'a Bound<'py, PyAny>,
    /// Items finished before this run.
    pub offset: usize,
}

impl<'a, 'py> Progress<'a, 'py> {
    /// A callback from the first item.
    pub fn of(callback: Option<&'a Bound<'py, PyAny>>) -> Option<Self> {
        callback.map(|callback| Self {
            callback,
            offset: 0,
        })
    }

    /// The same callback after `more` items more.
    pub fn after(self, more: usize) -> Self {
        Self {
            offset: self.offset + more,
            ..self
        }
    }
}

/// Runs `job(i, stop)` for every `i` in `0..count` on `threads` workers (every core if
/// `None`), calling `progress` as items finish. A job returns `None` when it saw
/// `stop` raised and gave up. A callback that raises stops the run, and its error is returned.
pub fn run<T: Send>(
    py: Python<'_>,
    count: u64,
    threads: Option<usize>,
    progress: Option<Progress<'_, '_>>,
    job: &(dyn Fn(u64, &AtomicBool) -> Option<T> + Sync),
) -> PyResult<Gathered<T>> {
    // No more workers than items: a pool of its own per call, sized to the run.
    let cores = std::thread::available_parallelism().map_or(1, usize::from);
    let workers = threads.unwrap_or(cores).min(count.max(1) as usize);
    let builder = rayon::ThreadPoolBuilder::new().num_threads(workers);
    let pool = builder.build().map_err(|e| {
        pyo3::exceptions::PyRuntimeError::new_err(format!("starting the worker threads: {e}"))
    })?;
    let stop = AtomicBool::new(false);
    let (sender, receiver) = mpsc::channel::<(u64, T)>();
    std::thread::scope(|scope| {
        let stop = &stop;
        scope.spawn(move || {
            pool.install(|| {
                (0..count)
                    .into_par_iter()
                    .for_each_with(sender, |sender, i| {
                        if stop.load(Ordering::Relaxed) {
                            return;
                        }
                        if let Some(out) = job(i, stop) {
                            // The receiver only goes once every worker has stopped.
                            let _ = sender.send((i, out));
                        }
                    });
            });
        });
        gather(py, receiver, stop, progress)
    })
}

/// Why a run is stopping, if it is.
#[derive(Default)]
struct Halt {
    /// Ctrl-C: the run ends early and keeps what finished.
    interrupted: bool,
    /// Another error (a callback's): the run ends and raises it.
    failure: Option<PyErr>,
}

impl Halt {
    /// Whether the run goes on.
    fn running(&self) -> bool {
        !self.interrupted && self.failure.is_none()
    }

    /// Stops the run for `err`, raised by a signal's handler or by the callback: a
    /// `KeyboardInterrupt` from either is Ctrl-C (it reaches the callback if Ctrl-C comes
    /// while Python code runs, a tqdm bar's say).
    fn stop(&mut self, py: Python<'_>, err: PyErr, stop: &AtomicBool) {
        stop.store(true, Ordering::Relaxed);
        if err.is_instance_of::<PyKeyboardInterrupt>(py) {
            self.interrupted = true;
        } else {
            self.failure = Some(err);
        }
    }
}

/// The calling thread's part of [`run`]: waits for results until every worker has stopped.
fn gather<T: Send>(
    py: Python<'_>,
    mut receiver: Numbered<T>,
    stop: &AtomicBool,
    progress: Option<Progress<'_, '_>>,
) -> PyResult<Gathered<T>> {
    let mut done = Vec::new();
    let mut halt = Halt::default();
    let mut reported = usize::MAX;
    loop {
        let (back, batch, finished) = py.detach(move || wait(receiver));
        receiver = back;
        done.extend(batch);
        if halt.running()
            && let Err(err) = py.check_signals()
        {
            halt.stop(py, err, stop);
        }
        if let Some(progress) = &progress
            && halt.running()
            && done.len() != reported
        {
            reported = done.len();
            if let Err(err) = progress.callback.call1((progress.offset + reported,)) {
                halt.stop(py, err, stop);
            }
        }
        if finished {
            break;
        }
    }
    if let Some(err) = halt.failure {
        return Err(err);
    }
    done.sort_by_key(|(i, _)| *i);
    Ok(Gathered {
        done,
        interrupted: halt.interrupted,
    })
}

/// Where the workers' numbered results arrive.
type Numbered<T> = Receiver<(u64, T)>;

/// Waits up to [`POLL`] for results: gives back the receiver, what arrived, and whether
/// every worker has stopped.
fn wait<T: Send>(receiver: Numbered<T>) -> (Numbered<T>, Vec<(u64, T)>, bool) {
    let until = Instant::now() + POLL;
    let mut batch = Vec::new();
    loop {
        let left = until.saturating_duration_since(Instant::now());
        match receiver.recv_timeout(left) {
            Ok(item) => batch.push(item),
            Err(RecvTimeoutError::Timeout) => return (receiver, batch, false),
            Err(RecvTimeoutError::Disconnected) => return (receiver, batch, true),
        }
    }
}

/// Steps `advance(SLICE)` until it says the run is done (`true`), or `stop` is raised
/// (`false`). The same bits as stepping it through at once: a trial's `advance` stops at
/// its end whatever the slice.
pub fn until_done(stop: &AtomicBool, mut advance: impl FnMut(usize) -> bool) -> bool {
    loop {
        if advance(SLICE) {
            return true;
        }
        if stop.load(Ordering::Relaxed) {
            return false;
        }
    }
}

/// [`run`] for jobs that run whole (they look at the stop flag only before they start) and may
/// fail: every finished item in number order, the first failure as the error, and whether
/// Ctrl-C stopped the run.
pub fn run_whole<T: Send>(
    py: Python<'_>,
    count: u64,
    threads: Option<usize>,
    progress: Option<Progress<'_, '_>>,
    job: &(dyn Fn(u64) -> Result<T, sim::physics::SimError> + Sync),
) -> PyResult<(Vec<T>, bool)> {
    let gathered = run(py, count, threads, progress, &|i, stop| {
        (!stop.load(Ordering::Relaxed)).then(|| job(i))
    })?;
    let done = gathered
        .done
        .into_iter()
        .map(|(_, r)| r)
        .collect::<Result<Vec<_>, _>>()
        .map_err(crate::config::sim_error)?;
    Ok((done, gathered.interrupted))
}
