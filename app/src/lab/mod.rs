//! The application: what the lab remembers, what it runs, and the panels and windows around
//! the arena.
//!
//! Each frame [`LabApp`] steps what runs ([`runs`]), then draws the controls ([`controls`]),
//! the arena ([`scene`]) and the open windows ([`windows`]). These show the lab as it is and
//! push [`Command`]s for what the user asked; the lab applies them once, after drawing
//! ([`LabApp::apply`]), then reports its status and hands its link to the link follower.

mod app;
mod apply;
mod command;
mod controls;
mod design_run;
mod elsewhere;
mod fonts;
mod layout;
mod messages;
mod offer;
mod pair_run;
mod places;
mod pooled;
mod remembered;
mod runs;
mod scene;
mod start;
mod status;
mod status_runs;
mod sweep_run;
mod tracks;
mod watch_run;
mod windows;

pub use app::LabApp;
pub use fonts::fonts;
