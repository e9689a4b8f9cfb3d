//! How a host starts the lab: what it hands over ([`Startup`], often read from a link by
//! [`crate::host::link::from_query`]) and the hooks through which the lab tells it things.

use crate::keep::Shelf;
use crate::pool::TrialPool;
use crate::views::Views;

/// Receives `(key, value)` status pairs after each frame, for hosts that report them (the web
/// page sets them as `data-` attributes on the canvas; see docs/links-and-hooks.md).
pub type StatusSink = Box<dyn FnMut(&str, &str)>;

/// Receives the query (without `?`) that reproduces the lab as it is.
pub type LinkSink = Box<dyn FnMut(&str)>;

/// Saves a file for the user: `(name, bytes, MIME type)`; says where it went, or why not. The
/// web page downloads it; the desktop app writes it to the working directory.
pub type SaveFile = Box<dyn FnMut(&str, &[u8], &str) -> Result<String, String>>;

/// Given the lab's flush of its kept trials, the host calls it whenever the page is hidden
/// (with `false`) or closed (with `true`): a browser may close a tab without another frame.
pub type OnHide = Box<dyn FnOnce(Box<dyn FnMut(bool)>)>;

/// How the host asks the lab to start.
#[derive(Default)]
pub struct Startup {
    /// A set-up from the page's URL: parsed and validated, or the reason it was refused.
    pub config: Option<Result<sim::Config, String>>,
    /// Start the set-up's ensemble at once.
    pub run: bool,
    /// Show the forces overlay on the robot.
    pub forces: bool,
    /// Use the projector setting: large text and thick lines.
    pub projector: bool,
    /// Read aloud the control that has the focus.
    pub read_aloud: bool,
    /// The views to open (the link's `view=` keys).
    pub views: Views,
    /// With `run` and the sweep view: run the sweep at these gaps (m) instead of one ensemble.
    pub sweep_gaps: Option<Vec<f64>>,
    /// The *Robots* window's settings (the link's `robots=`); with `run`, the window open and
    /// a pair, its ensemble runs instead of the set-up's.
    pub robots: Option<crate::views::robots::Settings>,
    /// The *Design* window's settings (the link's `design=`); with `run` and the window open,
    /// its search runs instead of the set-up's ensemble.
    pub design: Option<crate::views::design::Settings>,
    /// Replay this trial of the ensemble once it has finished.
    pub replay: Option<u64>,
    /// Saves exported files (the page downloads them; the desktop writes them).
    pub save: Option<SaveFile>,
    /// The lab's address without its query, for links.
    pub page: Option<String>,
    /// Open the Learn panel at this step (1-based) and set it up.
    pub learn: Option<usize>,
    /// A part of the link that was not understood, to show (the rest still counts).
    pub warning: Option<String>,
    /// Workers to run ensembles on; without them, trials are stepped on the UI thread.
    pub pool: Option<Box<dyn TrialPool>>,
    /// Where finished trials are kept between visits (the page's IndexedDB and localStorage),
    /// so a reopened set-up can resume; without it, nothing is kept.
    pub shelf: Option<Box<dyn Shelf>>,
    /// How many workers the link asked for (the host builds the pool).
    pub workers: Option<usize>,
    /// Where the host puts files it read for the lab (a file picker's, the bundled peg
    /// trial's).
    pub files: Option<crate::live::track::Inbox>,
    /// Opens the host's file picker; what it reads goes to [`Self::files`].
    pub pick_files: Option<Box<dyn FnMut()>>,
    /// Loads the bundled peg trial into [`Self::files`], if the host has it.
    pub bundled_track: Option<Box<dyn FnMut()>>,
    /// Reads a file dropped on the page into [`Self::files`] (the browser reads files
    /// asynchronously; the desktop reads them itself).
    pub read_dropped: Option<Box<dyn FnMut(egui::DroppedFileHandle)>>,
    /// Load the bundled peg trial at once (the link's `track=peg`).
    pub track: bool,
    /// Told the link of the current set-up and open views whenever it changes, so that the
    /// host can show it (the page puts it in the address bar).
    pub on_link: Option<LinkSink>,
    /// Registers the lab's flush of its kept trials with the host's page-hide events.
    pub on_hide: Option<OnHide>,
}

impl Startup {
    /// Adds `why` to the parts of the link (or of the start) that were not understood.
    pub fn warn(&mut self, why: String) {
        self.warning = Some(match self.warning.take() {
            Some(earlier) => format!("{earlier}; {why}"),
            None => why,
        });
    }
}
