//! The browser keeps what it has done: each finished trial of an ensemble is stored on the
//! host's [`Shelf`] (the page's IndexedDB) as it finishes, in small batches, so a
//! reloaded tab or a reopened set-up can resume instead of starting over.
//!
//! **Keys.** A run is kept under the hash of its whole [`Plan`](sim::Plan) (the calibrated set-up,
//! placement, seed, trials and shard): trials are only ever resumed into the very plan that
//! ran them. It also notes the hash of the [`sim::Config`] it came from, so the lab can offer
//! kept trials for a set-up before calibrating it; a run of the same config but another plan
//! (another version of the lab) is dropped when that config runs.
//!
//! **Records.** One text line per trial ([`record`]), lines written in batches of up to
//! [`BATCH`] trials or every [`FLUSH_EVERY`], one shelf key per batch
//! (`snake-scatter/kept/v1/<plan>/<n>`), and an index of the runs
//! (`snake-scatter/kept/v1/index`). Whatever under the prefix does not read is dropped with
//! a message, never a panic.
//!
//! **Bound.** At most the shelf's own bound ([`Shelf::bound`]: the page's follows the
//! browser's quota), or else [`BOUND`], characters (keys, values and the index; the text is
//! ASCII, so that many bytes) are kept. When a batch would pass it, the runs written least recently go
//! first, and the user is told; a run that alone fills the bound stops being kept, with a
//! message. A shelf that refuses a write (the browser's own quota) is treated the same way
//! (the page's shelf hears of a refusal a moment after the write, and says so at the next).
//!
//! **Tabs.** Tabs of one browser share the shelf. The tab running a plan holds its
//! [`lease`], so that another tab of the same set-up can tell, watch its trials arrive
//! ([`Keeper::read_from`]) or take the run over; the tab whose run was taken over hears so
//! from [`Keeper::tick`]. Before each write a tab takes in the index as other tabs left it,
//! so that no tab writes an old index over another's runs.

mod index;
mod keeper;
mod keys;
pub mod lease;
mod read;
pub mod record;
mod shelf;

pub use keeper::{BATCH, BOUND, FLUSH_EVERY, Keeper, Kept};
pub use keys::{PREFIX, config_key, is_batch_key, plan_key};
pub use lease::Lease;
pub use shelf::{MemoryShelf, Shelf};
