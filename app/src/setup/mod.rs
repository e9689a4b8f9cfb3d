//! Setting up a run: the set-up panel (posts, gait, ground), its body, servos, field and yielding-posts sections, the
//! post editor on the arena, and the limits that keep a set-up runnable on the page's thread.

pub mod body;
pub mod field;
pub mod give;
pub mod inputs;
pub mod limits;
pub mod panel;
pub mod post_editor;
pub mod posts_cache;
pub mod servos;
