//! The eframe/egui lab for undulatory active collisions.
//!
//! The same [`LabApp`] runs natively (`cargo run -p app --release`) and in the browser (the
//! `web` crate). Physics comes from the UI-free `sim` crate; this crate only holds UI state,
//! panels and painting.

mod arena_view;
mod chart;
mod colours;
mod field_setup;
mod field_view;
mod inspector;
pub mod keep;
mod lab;
mod learn;
mod limits;
pub mod link;
mod live;
mod live_ensemble;
mod live_field;
pub mod live_track;
mod noted;
pub mod pool;
mod post_editor;
mod posts_cache;
mod predict;
mod progress;
mod remap_view;
mod results_view;
mod servo_charts;
mod servos_panel;
mod setup_panel;
pub mod share;
mod snapshot;
mod startup;
mod states_view;
mod sweep_view;
mod track_view;
mod view;

pub use lab::{LabApp, fonts};
pub use startup::{LinkSink, SaveFile, Startup, StatusSink};
pub use view::{View, Views};
