//! The progress bar of a run of trials, for ensembles and field runs alike.

/// A progress bar for `done` of `total` trials (called `what`) at `rate` a second, shown with
/// `decimals`, and the time left at that rate.
pub fn trials_bar(
    ui: &mut egui::Ui,
    (done, total): (u64, u64),
    rate: f64,
    (what, decimals): (&str, usize),
) {
    let eta = if rate > 0.0 {
        (total.saturating_sub(done)) as f64 / rate
    } else {
        f64::NAN
    };
    ui.add(
        egui::ProgressBar::new(done as f32 / total.max(1) as f32).text(format!(
            "{done}/{total} {what}, {rate:.decimals$}/s, ETA {eta:.0} s"
        )),
    );
}
