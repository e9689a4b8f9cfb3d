//! The browser's trial pool: Web Workers, each its own wasm instance of `sim`
//! (`src/bin/worker.rs`). Each worker holds several trials at once: two until trials are timed,
//! then enough for about 1 s of work (`Roster::depth`, up to 512), so that it does not idle while the
//! page draws. A worker is sent a job's work once ([`ToWorker::Job`]) and then its trials in
//! batches of indices ([`ToWorker::Run`]), each batch all the room it has; each trial comes
//! back on its own. Results carry their job's number; those of any job but the current one are
//! dropped, and a new job starts behind at most the old one's queued trials. The page and its
//! workers talk in [`ToWorker`] and [`FromWorker`] messages, as JSON text.
//!
//! Work reaches the workers independently of the frame loop: a worker's result is taken, and
//! its next task posted, from the message handler itself, the moment the result arrives. The
//! lab's frame only collects what has arrived ([`TrialPool::drain`]), so a slow frame (software
//! rendering, a cheap laptop, a busy tab) no longer leaves the workers idle between frames.
//!
//! A [`Roster`] tracks which trials each worker holds. A worker that fails after it started
//! (an `error` event: a crash, a panic) or that stalls (holds tasks and says nothing for the
//! roster's stall limit: max(10 s, 20 × the median trial), e.g. closed or hung) is terminated
//! and replaced, and its trials go back to the front of the feed. A worker that fails before
//! it ever said it was ready means workers cannot run here: the pool then reports a failure
//! and the lab runs trials on the page's own thread.

use app::pool::{Feed, Finished, FromWorker, Job, Roster, ToWorker, TrialPool, Work};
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

/// What the message handlers share with the pool: what they heard that the frame must handle
/// (failures, errors), the results of the current job, and what they need to hand out the
/// next task at once.
#[derive(Default)]
struct Shared {
    /// Heard from the worker in slot `.0`, of generation `.1`, for the frame to handle.
    heard: Vec<(usize, u64, Heard)>,
    /// Results of the current job, not yet drained.
    finished: Vec<Finished>,
    /// Who holds which trials.
    roster: Option<Roster>,
    /// The job being handed out.
    feed: Option<Feed>,
    /// The workers, to post tasks to.
    workers: Vec<web_sys::Worker>,
    /// The job whose plan each worker was sent, if any.
    set_up: Vec<Option<u64>>,
    /// Why the pool cannot go on, if it cannot.
    failure: Option<String>,
}

type Inbox = Rc<RefCell<Shared>>;

impl Shared {
    /// Gives worker `k` trials up to the depth, in one batch (after the job's work, the first
    /// time it is given the job's trials).
    fn feed_one(&mut self, k: usize, now: f64) {
        let (Some(feed), Some(roster), Some(worker)) =
            (&mut self.feed, &mut self.roster, self.workers.get(k))
        else {
            return;
        };
        let room = roster.room_of(k, feed.left());
        if room == 0 || feed.left() == 0 {
            return;
        }
        let job = feed.id();
        let post = |message: ToWorker| -> Result<(), String> {
            let text = message.to_json()?;
            worker
                .post_message(&JsValue::from_str(&text))
                .map_err(|_| "a worker stopped taking tasks".to_string())
        };
        if self.set_up.get(k).copied().flatten() != Some(job) {
            let work = Box::new(feed.work().clone());
            if let Err(why) = post(ToWorker::Job { job, work }) {
                self.failure = Some(why);
                return;
            }
            if let Some(set_up) = self.set_up.get_mut(k) {
                *set_up = Some(job);
            }
        }
        let indices = feed.take(room);
        for &index in &indices {
            roster.sent(k, job, index, now);
        }
        if let Err(why) = post(ToWorker::Run { job, indices }) {
            self.failure = Some(why);
        }
    }

    /// Gives every worker tasks up to the depth.
    fn feed_all(&mut self, now: f64) {
        for k in 0..self.workers.len() {
            self.feed_one(k, now);
        }
    }

    /// What worker `k` (of `generation`) said or did. A result, or a worker's first word, is
    /// handled here and then, the worker fed at once; failures wait for the frame, which
    /// replaces workers (a worker's handler cannot replace its own worker).
    fn hear(&mut self, k: usize, generation: u64, heard: Heard) {
        let now = now();
        let Some(roster) = &mut self.roster else {
            return;
        };
        if generation != roster.generation(k) {
            // From a worker since replaced.
            return;
        }
        match heard {
            Heard::Said(FromWorker::Ready) => {
                roster.ready(k, now);
                self.feed_one(k, now);
            }
            Heard::Said(FromWorker::Finished(f)) => {
                roster.finished(k, f.job, f.index, f.millis, now);
                if Some(f.job) == self.feed.as_ref().map(Feed::id) {
                    self.finished.push(*f);
                }
                self.feed_one(k, now);
            }
            other => self.heard.push((k, generation, other)),
        }
    }
}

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
            // Nothing else holds the state while an event runs (the page has one thread).
            match to.try_borrow_mut() {
                Ok(mut shared) => shared.hear(k, generation, Heard::Said(message)),
                Err(_) => {
                    log::error!("trial pool: a worker's message came while the pool was busy")
                }
            }
        });
        let to = Rc::clone(inbox);
        let on_error = Closure::<dyn FnMut(web_sys::Event)>::new(move |e: web_sys::Event| {
            let what = e
                .dyn_ref::<web_sys::ErrorEvent>()
                .map_or("it could not load or crashed".to_string(), |e| e.message());
            if let Ok(mut shared) = to.try_borrow_mut() {
                shared.heard.push((
                    k,
                    generation,
                    Heard::Failed(format!("a worker failed: {what}")),
                ));
            }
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
    inbox: Inbox,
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
        {
            let mut shared = inbox.borrow_mut();
            shared.roster = Some(Roster::new(slots.len()));
            shared.workers = slots.iter().map(|s| s.worker.clone()).collect();
            shared.set_up = vec![None; slots.len()];
        }
        Ok(Self { slots, inbox })
    }

    /// Terminates worker `k`, starts another in its place, and hands its trials out again.
    fn replace(&mut self, k: usize, why: &str) {
        let mut shared = self.inbox.borrow_mut();
        let current = shared.feed.as_ref().map(Feed::id);
        let Some(roster) = &mut shared.roster else {
            return;
        };
        let lost = roster.replace(k, current);
        let generation = roster.generation(k);
        log::warn!(
            "trial pool: worker {k} {why}; it is replaced, and its trials {lost:?} run again"
        );
        if let Some(slot) = self.slots.get(k) {
            slot.stop();
        }
        // The new worker's handlers share the pool's state; none runs while it is borrowed.
        drop(shared);
        let started = Slot::start(k, generation, &self.inbox);
        let mut shared = self.inbox.borrow_mut();
        match started {
            Ok(slot) => {
                if let Some(w) = shared.workers.get_mut(k) {
                    *w = slot.worker.clone();
                }
                // The new worker has no plan yet.
                if let Some(set_up) = shared.set_up.get_mut(k) {
                    *set_up = None;
                }
                self.slots[k] = slot;
            }
            Err(why) => {
                shared.failure.get_or_insert(why);
            }
        }
        if let Some(feed) = &mut shared.feed {
            feed.give_back(&lost);
        }
    }
}

impl TrialPool for WorkerPool {
    fn size(&self) -> usize {
        self.slots.len()
    }

    fn start(&mut self, job: Job) {
        let mut shared = self.inbox.borrow_mut();
        // Trials of another kind take another time: a field's are far longer than a post's.
        let kind = |w: &Work| std::mem::discriminant(w);
        let was = shared.feed.as_ref().map(|f| kind(f.work()));
        if was.is_some_and(|was| was != kind(&job.work))
            && let Some(roster) = &mut shared.roster
        {
            roster.forget_times();
        }
        shared.feed = Some(Feed::new(job));
        shared.finished.clear();
        shared.feed_all(now());
    }

    fn cancel(&mut self) {
        let mut shared = self.inbox.borrow_mut();
        shared.feed = None;
        shared.finished.clear();
    }

    fn drain(&mut self) -> Vec<Finished> {
        let now = now();
        let (heard, out) = {
            let mut shared = self.inbox.borrow_mut();
            let heard = std::mem::take(&mut shared.heard);
            let out = std::mem::take(&mut shared.finished);
            (heard, out)
        };
        for (k, generation, heard) in heard {
            let (current_generation, ready) = {
                let shared = self.inbox.borrow();
                match &shared.roster {
                    Some(r) => (r.generation(k), r.is_ready(k)),
                    None => continue,
                }
            };
            if generation != current_generation {
                // From a worker since replaced.
                continue;
            }
            match heard {
                Heard::Said(FromWorker::Error(why)) => {
                    let mut shared = self.inbox.borrow_mut();
                    if let Some(r) = &mut shared.roster {
                        r.heard(k, now);
                    }
                    log::error!("trial pool: {why}");
                    shared.failure.get_or_insert(why);
                }
                Heard::Said(_) => {}
                Heard::Failed(why) if !ready => {
                    // It never started: workers cannot run here.
                    log::error!("trial pool: {why}");
                    self.inbox.borrow_mut().failure.get_or_insert(why);
                }
                Heard::Failed(why) => self.replace(k, &why),
            }
        }
        let (stalled, limit) = {
            let shared = self.inbox.borrow();
            match &shared.roster {
                Some(r) => (r.stalled(now), r.stall_limit()),
                None => (Vec::new(), 0.0),
            }
        };
        for k in stalled {
            let why = format!(
                "stalled (silent for over {:.0} s holding trials)",
                limit / 1e3
            );
            self.replace(k, &why);
        }
        let mut shared = self.inbox.borrow_mut();
        if shared.roster.as_ref().is_some_and(Roster::failing) {
            shared
                .failure
                .get_or_insert_with(|| "the background workers keep failing".into());
        }
        // Workers fed themselves as their results came; this catches any a replacement or a
        // refused post left short.
        shared.feed_all(now);
        out
    }

    fn failure(&self) -> Option<String> {
        self.inbox.borrow().failure.clone()
    }

    fn replaced(&self) -> u64 {
        self.inbox
            .borrow()
            .roster
            .as_ref()
            .map_or(0, Roster::replaced)
    }
}

impl Drop for WorkerPool {
    fn drop(&mut self) {
        for slot in &self.slots {
            slot.stop();
        }
    }
}
