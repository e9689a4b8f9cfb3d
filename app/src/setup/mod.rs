//! Setting up a run: the set-up panel (posts, gait, ground), its body, servos, field,
//! yielding-posts and custom-layout sections, the post editor on the arena and what it does
//! to a shape, and the limits that keep a set-up runnable on the page's thread.

pub mod body;
pub mod custom_panel;
pub mod field;
pub mod give;
pub mod inputs;
pub mod limits;
pub mod panel;
pub mod post_editor;
pub mod posts_cache;
pub mod servos;
pub mod shape_edit;
