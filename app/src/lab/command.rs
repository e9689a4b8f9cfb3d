//! What the panels and windows ask of the lab. They push [`Command`]s while they draw, and the
//! lab applies them once per frame (`LabApp::apply`), so no window changes the lab from inside
//! its UI code.

use crate::learn::Action;
use crate::views::View;
use sim::{PhysicsConfig, Placement};

/// One thing the user asked of the lab this frame.
pub(super) enum Command {
    /// Open a window.
    Open(View),
    /// Close a window.
    Close(View),
    /// Show or hide the Learn panel.
    ShowLearn(bool),
    /// Set up a Learn step: its physics, its ensemble, its view.
    SetUpStep(Action),
    /// New physics from the set-up panel or the post editor: the live run restarts, and the
    /// ensemble's results (if any) are cleared with a notice.
    SetPhysics(PhysicsConfig),
    /// A whole set-up imported (already validated); the ensemble's results are cleared.
    Import(sim::Config),
    /// The next ensemble's size, seed and placement.
    SetPlan {
        /// Trials.
        trials: u64,
        /// Placement seed.
        seed: u64,
        /// How starts are placed.
        placement: Placement,
    },
    /// The playback speed, simulated seconds per real second.
    SetSpeed(f64),
    /// Large text and thick lines (for a projector), or not.
    Projector(bool),
    /// Read aloud the control that has the focus, or not.
    ReadAloud(bool),
    /// The forces overlay on the robot, or not.
    ShowForces(bool),
    /// Pause (`true`) or play.
    Pause(bool),
    /// Take one physics step on the next frame (while paused).
    Step,
    /// Restart the live run.
    Restart,
    /// Run the set-up's ensemble.
    RunEnsemble,
    /// The run button: ask for a prediction first if the lab asks, then run.
    AskThenRun,
    /// The prediction prompt's answer.
    Predicted(crate::views::predict::Answer),
    /// Ask for a prediction before each ensemble, or not.
    AskFirst(bool),
    /// Stop the ensemble (or the sweep) and clear its results.
    StopEnsemble,
    /// Clear the stopped or finished run's results; its kept trials are not offered again
    /// this visit.
    Clear,
    /// Add the trials kept of the set-up from an earlier visit, and run only the others.
    Resume,
    /// Drop the trials kept of the set-up, and run its ensemble from the start.
    StartOver,
    /// Show another tab's run of the set-up here as it goes, running none of it.
    Watch,
    /// Run the rest of another tab's run of the set-up here; that tab stops.
    TakeOver,
    /// Replay trial `index` of the ensemble over the arena, and inspect it.
    Replay(u64),
    /// Stop the replay (and close the inspector).
    StopReplay,
    /// Run a sweep over `gaps` (m) with `trials` per gap.
    StartSweep {
        /// Gaps between post surfaces, m, in the order run.
        gaps: Vec<f64>,
        /// Trials per gap.
        trials: u64,
    },
    /// Run the pair ensemble of this calibrated pair (the set-up's trials and seed).
    RunPairs(Box<sim::experiment::pair::PairSetup>),
    /// What the *Design* window asked: search, stop, verify, or use its layout.
    Design(crate::views::design::DesignAsk),
    /// Save a window or a chart as PNG, or a chart's numbers as CSV.
    Export(crate::widgets::chart::Export),
}
