//! Experiments on the physics, as the paper runs them:
//!
//! - [`measure`]: pure functions on recorded paths (scattering angle, contact windows, the
//!   collision state);
//! - [`free_run`]: the unobstructed gait's figures, simulated or tracked;
//! - [`recording`]: a collision's samples and their measurement, the same for a simulated
//!   trial and a tracked run;
//! - `setup`: what a configuration's free run says for its trials, and where their heads
//!   start ([`Setup`]);
//! - [`trial`]: one collision, placed in front of the posts, run and measured (reading the
//!   stretches out of reach of the posts from the free run its set-up keeps, `free_cache`);
//! - [`plan`]: which trials an ensemble (or one shard of it) runs, and from where;
//! - [`accuracy`]: the same trials run two ways, compared trial by trial against a fine step;
//! - [`ensemble`]: trials gathered into the probability map and kept summaries, mergeable;
//! - [`statistics`]: an ensemble's quantiles, classes, histograms and fits
//!   (`docs/measurements.md`);
//! - [`sweep`]: fits across gaps, amplitudes and frequencies (`docs/measurements.md`);
//! - [`field`]: long runs through a field of posts, their end classes and records;
//! - [`field_stats`]: field ensembles, the heading's spread, and the dilute-limit prediction;
//! - [`tracked`]: a tracked run of the real robot, measured as a trial is;
//! - [`matched`]: a simulation started as a tracked run started, and its sensitivity;
//! - [`other_kind`]: a second kind of robot as asked for, its gait and body;
//! - [`pair`]: two robots meeting at a crossing angle, trial by trial; [`pair_stats`]: their
//!   ensemble's statistics;
//! - [`arena`]: a crowd in a periodic or walled arena, run by run, its robots of one gait or
//!   two ([`arena_mix`]); [`crowd_stats`]: its figures over its runs;
//! - [`design`]: posts laid out in a region to steer robots or sort two gaits, the beam that
//!   crosses a layout and the baselines it is measured against; [`design_score`]: what a
//!   layout's trials score.
//!
//! Built on [`crate::physics`], [`crate::body`], [`crate::world`] and [`crate::stats`].

pub mod accuracy;
pub mod arena;
pub mod arena_mix;
pub mod arena_posts;
pub mod crowd_stats;
pub mod design;
pub mod design_score;
pub mod ensemble;
pub mod field;
pub mod field_stats;
mod free_cache;
pub mod free_run;
pub mod matched;
pub mod measure;
pub mod other_kind;
pub mod pair;
pub mod pair_stats;
pub mod plan;
pub mod recording;
mod setup;
pub mod statistics;
pub mod sweep;
pub mod tracked;
pub mod trial;

pub use ensemble::{Ensemble, MapGrid, MergeError, Summary};
pub use field::{FieldOutcome, FieldRecord, FieldSetup};
pub use field_stats::{FieldEnsemble, FieldStatistics, SinglePostScattering};
pub use plan::{Plan, Shard, ShardError};
pub use statistics::{ClassCount, Statistics};
pub use trial::{Failure, Interaction, Measures, Placement, PlacementBox, Setup, TrialRecord};
