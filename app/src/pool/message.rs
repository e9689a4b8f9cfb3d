//! The messages between the page and its Web Workers, as JSON text: [`ToWorker`] and
//! [`FromWorker`], and what a worker does with them ([`WorkerState`]). Reading one never
//! panics: text that is not a message is an error that says why.
//!
//! A job's work (an ensemble's plan or a field's set-up, a few kB of JSON) goes to each worker once, in
//! [`ToWorker::Job`]; its trials then go in batches of indices, [`ToWorker::Run`], and each
//! trial is answered on its own as it ends, so the page counts it at once.

use super::job::{Finished, run_trial};
use super::work::Work;
use serde::{Deserialize, Serialize};

/// The most trials one [`ToWorker::Run`] may ask for (a worker holds at most
/// [`super::MAX_DEPTH`] at once; this only bounds what a worker reads).
pub const MAX_BATCH: usize = 1024;

/// What the page tells a Web Worker.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum ToWorker {
    /// Job `job`'s work: the trials of `Run` messages for the job come from it.
    Job {
        /// The job's number.
        job: u64,
        /// What it runs.
        work: Box<Work>,
    },
    /// Run these trials of job `job` (its work sent before), answering each with
    /// [`FromWorker::Finished`] as it ends.
    Run {
        /// The job's number.
        job: u64,
        /// The trials' indices, in the order to run them.
        indices: Vec<u64>,
    },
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

    /// Reads a message the page posted, or says why it cannot: text that is not a message,
    /// work that cannot run ([`Work::check`]), or a batch that is empty or too large.
    pub fn from_json(text: &str) -> Result<Self, String> {
        let message: Self = serde_json::from_str(text)
            .map_err(|e| format!("a task the worker cannot read: {e}"))?;
        match &message {
            Self::Job { work, .. } => {
                work.check()
                    .map_err(|why| format!("a task the worker cannot run: {why}"))?;
            }
            Self::Run { indices, .. } if indices.is_empty() || indices.len() > MAX_BATCH => {
                return Err(format!(
                    "a task the worker cannot run: a batch of {} trials (1 to {MAX_BATCH})",
                    indices.len()
                ));
            }
            Self::Run { .. } => {}
        }
        Ok(message)
    }
}

/// What a worker knows between messages: the work of the job it was last sent.
#[derive(Default)]
pub struct WorkerState {
    job: Option<(u64, Work)>,
}

impl WorkerState {
    /// Handles one message from the page, `text`, telling `answer` each reply as soon as it
    /// is ready: a finished trial at a time, or an error that says why (a message it cannot
    /// read, a trial of a job it was not sent or not of its work). `clock` reads ms.
    pub fn handle(
        &mut self,
        text: &str,
        clock: impl Fn() -> f64,
        mut answer: impl FnMut(FromWorker),
    ) {
        match ToWorker::from_json(text) {
            Ok(ToWorker::Job { job, work }) => self.job = Some((job, *work)),
            Ok(ToWorker::Run { job, indices }) => {
                let Some((set_up, work)) = self.job.as_ref().filter(|(j, _)| *j == job) else {
                    answer(FromWorker::Error(format!(
                        "a task the worker cannot run: job {job} was not set up"
                    )));
                    return;
                };
                for index in indices {
                    if let Err(why) = work.check_index(index) {
                        answer(FromWorker::Error(format!(
                            "a task the worker cannot run: {why}"
                        )));
                        continue;
                    }
                    let began = clock();
                    answer(FromWorker::Finished(Box::new(run_trial(
                        (*set_up, work),
                        index,
                        || clock() - began,
                    ))));
                }
            }
            Err(why) => answer(FromWorker::Error(why)),
        }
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
