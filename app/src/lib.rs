//! The eframe/egui lab for undulatory active collisions.
//!
//! The same [`LabApp`] runs natively (`cargo run -p app --release`) and in the browser (the
//! `web` crate). Physics comes from the UI-free `sim` crate; this crate only holds UI state,
//! panels and painting.

mod arena;
pub mod host;
pub mod keep;
mod lab;
mod learn;
pub mod live;
pub mod pool;
mod setup;
mod views;
mod widgets;

pub use host::startup::{LinkSink, SaveFile, Startup, StatusSink};
pub use lab::{LabApp, fonts};
pub use views::{View, Views};
