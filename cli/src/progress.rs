//! The progress bar of a batch of trials, drawn on stderr only when stderr is a terminal: a
//! pipe, a file or CI sees nothing, so an error stays the only line there.

use indicatif::{ProgressBar, ProgressDrawTarget, ProgressState, ProgressStyle};
use std::io::IsTerminal as _;
use std::time::Duration;

/// The bar's layout: the bar, the count, the rate and the time left (within 80 columns).
const TEMPLATE: &str = "[{bar:30}] {pos}/{len} trials, {rate}, ETA {eta}";

/// A bar over `total` trials, under a line saying `label` unless that is empty. Hidden unless
/// stderr is a terminal.
pub fn trials(total: u64, label: &str) -> ProgressBar {
    if !std::io::stderr().is_terminal() {
        return ProgressBar::hidden();
    }
    let style = ProgressStyle::with_template(TEMPLATE)
        .unwrap_or_else(|_| ProgressStyle::default_bar())
        .with_key(
            "rate",
            |state: &ProgressState, w: &mut dyn std::fmt::Write| {
                let _ = write!(w, "{:.1} trials/s", state.per_sec());
            },
        )
        .progress_chars("=> ");
    let bar =
        ProgressBar::with_draw_target(Some(total), ProgressDrawTarget::stderr()).with_style(style);
    if !label.is_empty() {
        bar.println(label);
    }
    // Redraw the elapsed time and ETA between trials, which take seconds each.
    bar.enable_steady_tick(Duration::from_millis(250));
    bar
}
