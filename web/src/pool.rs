//! The browser's trial pool: Web Workers, each its own wasm instance of `sim`
//! (`src/bin/worker.rs`). The pool hands each worker at most two tasks at a time, one trial
//! each, so the workers stay busy while the page draws, and a new job starts within a trial.
//! Results carry their job's number; those of any job but the current one are dropped. The
//! page and its workers talk in [`ToWorker`] and [`FromWorker`] messages, as JSON text.

use app::pool::{Feed, Finished, FromWorker, Job, ToWorker, TrialPool};
use std::cell::RefCell;
use std::rc::Rc;
use wasm_bindgen::JsCast as _;
use wasm_bindgen::prelude::{Closure, JsValue};

/// The worker script trunk writes next to the page.
const WORKER_SCRIPT: &str = "./worker_loader.js";
/// Tasks each worker holds at once.
const DEPTH: usize = 2;

struct Slot {
    worker: web_sys::Worker,
    ready: bool,
    in_flight: usize,
}

/// A pool of Web Workers running trials.
pub struct WorkerPool {
    slots: Vec<Slot>,
    inbox: Rc<RefCell<Vec<(usize, FromWorker)>>>,
    /// The job being handed out.
    feed: Option<Feed>,
    failure: Option<String>,
    _handlers: Vec<Closure<dyn FnMut(web_sys::Event)>>,
}

/// Reads a worker's message; one that cannot be read is an error saying why.
fn parse(data: &JsValue) -> FromWorker {
    let text = data.as_string().unwrap_or_default();
    FromWorker::from_json(&text).unwrap_or_else(FromWorker::Error)
}

impl WorkerPool {
    /// Starts `size` workers (at least one), or says why it cannot.
    pub fn new(size: usize) -> Result<Self, String> {
        let inbox: Rc<RefCell<Vec<(usize, FromWorker)>>> = Rc::default();
        let mut slots = Vec::new();
        let mut handlers = Vec::new();
        for k in 0..size.max(1) {
            let worker = web_sys::Worker::new(WORKER_SCRIPT)
                .map_err(|e| format!("a Web Worker could not start: {e:?}"))?;
            let to = Rc::clone(&inbox);
            let on_message = Closure::<dyn FnMut(web_sys::Event)>::new(move |e: web_sys::Event| {
                let message = match e.dyn_ref::<web_sys::MessageEvent>() {
                    Some(m) => parse(&m.data()),
                    None => FromWorker::Error("a worker sent an unexpected event".into()),
                };
                to.borrow_mut().push((k, message));
            });
            let to = Rc::clone(&inbox);
            let on_error = Closure::<dyn FnMut(web_sys::Event)>::new(move |e: web_sys::Event| {
                let what = e
                    .dyn_ref::<web_sys::ErrorEvent>()
                    .map_or("it could not load or crashed".to_string(), |e| e.message());
                to.borrow_mut()
                    .push((k, FromWorker::Error(format!("a worker failed: {what}"))));
            });
            worker.set_onmessage(Some(on_message.as_ref().unchecked_ref()));
            worker.set_onerror(Some(on_error.as_ref().unchecked_ref()));
            handlers.push(on_message);
            handlers.push(on_error);
            slots.push(Slot {
                worker,
                ready: false,
                in_flight: 0,
            });
        }
        Ok(Self {
            slots,
            inbox,
            feed: None,
            failure: None,
            _handlers: handlers,
        })
    }

    /// Gives every ready worker tasks up to the depth.
    fn feed(&mut self) {
        let Some(feed) = &mut self.feed else {
            return;
        };
        for slot in self.slots.iter_mut().filter(|s| s.ready) {
            while slot.in_flight < DEPTH
                && let Some(task) = feed.peek()
            {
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
                slot.in_flight += 1;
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
        self.feed();
    }

    fn cancel(&mut self) {
        self.feed = None;
    }

    fn drain(&mut self) -> Vec<Finished> {
        let messages = std::mem::take(&mut *self.inbox.borrow_mut());
        let current = self.feed.as_ref().map(Feed::id);
        let mut out = Vec::new();
        for (k, message) in messages {
            match message {
                FromWorker::Ready => self.slots[k].ready = true,
                FromWorker::Finished(f) => {
                    let slot = &mut self.slots[k];
                    slot.in_flight = slot.in_flight.saturating_sub(1);
                    if Some(f.job) == current {
                        out.push(*f);
                    }
                }
                FromWorker::Error(why) => {
                    log::error!("trial pool: {why}");
                    self.failure.get_or_insert(why);
                }
            }
        }
        self.feed();
        out
    }

    fn failure(&self) -> Option<String> {
        self.failure.clone()
    }
}

impl Drop for WorkerPool {
    fn drop(&mut self) {
        for slot in &self.slots {
            slot.worker.terminate();
        }
    }
}
