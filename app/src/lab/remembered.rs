//! What the lab remembers between sessions (eframe's storage keeps it).

use crate::arena::Camera;

/// What the lab remembers between sessions.
#[derive(serde::Serialize, serde::Deserialize)]
#[serde(default)]
pub(super) struct State {
    /// Where the arena looks, and how close.
    pub camera: Camera,
    /// Playback speed, simulated seconds per real second.
    pub speed: f64,
    /// The set-up of the next ensemble: physics, placement, trials, seed.
    pub config: sim::Config,
    /// Whether the Learn panel is open (it opens on the first visit).
    pub learn_open: bool,
    /// Large text and thick lines, for a projector.
    pub projector: bool,
    /// The forces overlay: velocities, ground forces and contact forces as arrows.
    pub forces: bool,
    /// Ask for a prediction before each ensemble run from its button.
    pub ask_first: bool,
    /// Read aloud the control that has the focus or changed (egui's screen reader; on the
    /// web, through the browser's speech synthesis).
    pub read_aloud: bool,
}

/// How much larger everything is drawn in the projector setting.
pub(super) const PROJECTOR_ZOOM: f32 = 1.5;

impl Default for State {
    fn default() -> Self {
        Self {
            camera: Camera::default(),
            speed: 2.0,
            config: sim::Config {
                trials: 100,
                ..Default::default()
            },
            learn_open: true,
            projector: false,
            forces: false,
            ask_first: true,
            read_aloud: false,
        }
    }
}
