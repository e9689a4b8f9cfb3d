//! The browser's trial pool: Web Workers, each its own wasm instance of `sim`
//! (`src/bin/worker.rs`). The pool hands each worker at most [`DEPTH`](app::pool::DEPTH) tasks at a time, one
//! trial each, so the workers stay busy while the page draws, and a new job starts within a
//! trial. Results carry their job's number; those of any job but the current one are dropped.
//! The page and its workers talk in [`ToWorker`] and [`FromWorker`] messages, as JSON text.
//!
//! A [`Roster`] tracks which trials each worker holds. A worker that fails after it started
//! (an `error` event: a crash, a panic) or that stalls (holds tasks and says nothing for the
//! roster's stall limit: max(10 s, 20 × the median trial), e.g. closed or hung) is terminated
//! and replaced, and its trials go back to the front of the feed. A worker that fails before
//! it ever said it was ready means workers cannot run here: the pool then reports a failure
//! and the lab runs trials on the page's own thread.

use app::pool::{Feed, Finished, FromWorker, Job, Roster, ToWorker, TrialPool};
use std::cell::RefCell;
use std::rc::Rc;
use wasm_bindgen::JsCast as _;
use wasm_bindgen::prelude::{Closure, JsValue};

/// The worker script trunk writes next to the page.
const WORKER_SCRIPT: &str = "./worker_loader.js";

/// What the page heard from a worker.
enum Heard {
    /// A message it posted.
    Said(FromWorker),
    /// Its `error` event: it failed to load, or crashed.
    Failed(String),
}

/// Heard from the worker in slot `.0`, of generation `.1`.
type Inbox = Rc<RefCell<Vec<(usize, u64, Heard)>>>;

/// One worker and its event handlers.
struct Slot {
    worker: web_sys::Worker,
    _handlers: [Closure<dyn FnMut(web_sys::Event)>; 2],
}

impl Slot {
    /// Starts the worker of slot `k`, generation `generation`, telling `inbox` what it says.
    fn start(k: usize, generation: u64, inbox: &Inbox) -> Result<Self, String> {
        let worker = web_sys::Worker::new(WORKER_SCRIPT)
            .map_err(|e| format!("a Web Worker could not start: {e:?}"))?;
        let to = Rc::clone(inbox);
        let on_message = Closure::<dyn FnMut(web_sys::Event)>::new(move |e: web_sys::Event| {
            let message = match e.dyn_ref::<web_sys::MessageEvent>() {
                Some(m) => parse(&m.data()),
                None => FromWorker::Error("a worker sent an unexpected event".into()),
            };
            to.borrow_mut().push((k, generation, Heard::Said(message)));
        });
        let to = Rc::clone(inbox);
        let on_error = Closure::<dyn FnMut(web_sys::Event)>::new(move |e: web_sys::Event| {
            let what = e
                .dyn_ref::<web_sys::ErrorEvent>()
                .map_or("it could not load or crashed".to_string(), |e| e.message());
            to.borrow_mut().push((
                k,
                generation,
                Heard::Failed(format!("a worker failed: {what}")),
            ));
        });
        worker.set_onmessage(Some(on_message.as_ref().unchecked_ref()));
        worker.set_onerror(Some(on_error.as_ref().unchecked_ref()));
        Ok(Self {
            worker,
            _handlers: [on_message, on_error],
        })
    }

    /// Stops the worker; nothing it said after this is heard.
    fn stop(&self) {
        self.worker.set_onmessage(None);
        self.worker.set_onerror(None);
        self.worker.terminate();
    }
}

/// A pool of Web Workers running trials.
pub struct WorkerPool {
    slots: Vec<Slot>,
    roster: Roster,
    inbox: Inbox,
    /// The job being handed out.
    feed: Option<Feed>,
    failure: Option<String>,
}

/// Reads a worker's message; one that cannot be read is an error saying why.
fn parse(data: &JsValue) -> FromWorker {
    let text = data.as_string().unwrap_or_default();
    FromWorker::from_json(&text).unwrap_or_else(FromWorker::Error)
}

/// The page's clock, ms.
fn now() -> f64 {
    js_sys::Date::now()
}

impl WorkerPool {
    /// Starts `size` workers (at least one), or says why it cannot.
    pub fn new(size: usize) -> Result<Self, String> {
        let inbox = Inbox::default();
        let slots = (0..size.max(1))
            .map(|k| Slot::start(k, 0, &inbox))
            .collect::<Result<Vec<_>, _>>()?;
        Ok(Self {
            roster: Roster::new(slots.len()),
            slots,
            inbox,
            feed: None,
            failure: None,
        })
    }

    /// Terminates worker `k`, starts another in its place, and hands its trials out again.
    fn replace(&mut self, k: usize, why: &str) {
        let current = self.feed.as_ref().map(Feed::id);
        let lost = self.roster.replace(k, current);
        log::warn!(
            "trial pool: worker {k} {why}; it is replaced, and its trials {lost:?} run again"
        );
        if let Some(slot) = self.slots.get(k) {
            slot.stop();
        }
        match Slot::start(k, self.roster.generation(k), &self.inbox) {
            Ok(slot) => self.slots[k] = slot,
            Err(why) => {
                self.failure.get_or_insert(why);
            }
        }
        if let Some(feed) = &mut self.feed {
            feed.give_back(&lost);
        }
    }

    /// Gives every ready worker tasks up to the depth.
    fn feed(&mut self, now: f64) {
        let Some(feed) = &mut self.feed else {
            return;
        };
        for (k, slot) in self.slots.iter().enumerate() {
            while self.roster.room(k) > 0
                && let Some(task) = feed.peek()
            {
                let (job, index) = (task.job, task.index);
                let text = match ToWorker::Run(task).to_json() {
                    Ok(text) => text,
                    Err(why) => {
                        self.failure = Some(why);
                        return;
                    }
                };
                if slot.worker.post_message(&JsValue::from_str(&text)).is_err() {
                    self.failure = Some("a worker stopped taking tasks".into());
                    return;
                }
                feed.pop();
                self.roster.sent(k, job, index, now);
            }
        }
    }
}

impl TrialPool for WorkerPool {
    fn size(&self) -> usize {
        self.slots.len()
    }

    fn start(&mut self, job: Job) {
        self.feed = Some(Feed::new(job));
        self.feed(now());
    }

    fn cancel(&mut self) {
        self.feed = None;
    }

    fn drain(&mut self) -> Vec<Finished> {
        let now = now();
        let messages = std::mem::take(&mut *self.inbox.borrow_mut());
        let current = self.feed.as_ref().map(Feed::id);
        let mut out = Vec::new();
        for (k, generation, heard) in messages {
            if generation != self.roster.generation(k) {
                // From a worker since replaced.
                continue;
            }
            match heard {
                Heard::Said(FromWorker::Ready) => self.roster.ready(k, now),
                Heard::Said(FromWorker::Finished(f)) => {
                    self.roster
                        .finished(k, f.job, f.summary.index, f.millis, now);
                    if Some(f.job) == current {
                        out.push(*f);
                    }
                }
                Heard::Said(FromWorker::Error(why)) => {
                    self.roster.heard(k, now);
                    log::error!("trial pool: {why}");
                    self.failure.get_or_insert(why);
                }
                Heard::Failed(why) if !self.roster.is_ready(k) => {
                    // It never started: workers cannot run here.
                    log::error!("trial pool: {why}");
                    self.failure.get_or_insert(why);
                }
                Heard::Failed(why) => self.replace(k, &why),
            }
        }
        for k in self.roster.stalled(now) {
            let why = format!(
                "stalled (silent for over {:.0} s holding trials)",
                self.roster.stall_limit() / 1e3
            );
            self.replace(k, &why);
        }
        if self.roster.failing() {
            self.failure
                .get_or_insert_with(|| "the background workers keep failing".into());
        }
        self.feed(now);
        out
    }

    fn failure(&self) -> Option<String> {
        self.failure.clone()
    }

    fn replaced(&self) -> u64 {
        self.roster.replaced()
    }
}

impl Drop for WorkerPool {
    fn drop(&mut self) {
        for slot in &self.slots {
            slot.stop();
        }
    }
}
