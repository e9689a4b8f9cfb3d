//! What the lab says to the user beside its controls: an error message and a notice.

/// The lab's message and notice (the status hook reports both).
#[derive(Default)]
pub(super) struct Messages {
    /// What went wrong last (a refused link, a set-up that cannot run, a failed save...).
    pub message: Option<String>,
    /// Says what the last set-up change did to the results, or what a save did.
    pub notice: Option<String>,
}
