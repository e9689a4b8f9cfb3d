//! The messages between the page and its Web Workers, as JSON text: [`ToWorker`] and
//! [`FromWorker`]. Reading one never panics: text that is not a message is an error that says
//! why.

use super::job::{Finished, Task};
use serde::{Deserialize, Serialize};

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

    /// Reads a message the page posted, or says why it cannot: text that is not a message,
    /// or a task that cannot run ([`Task::check`]).
    pub fn from_json(text: &str) -> Result<Self, String> {
        let message: Self = serde_json::from_str(text)
            .map_err(|e| format!("a task the worker cannot read: {e}"))?;
        match &message {
            Self::Run(task) => task
                .check()
                .map_err(|why| format!("a task the worker cannot run: {why}"))?,
        }
        Ok(message)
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
