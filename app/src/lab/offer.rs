//! The offer of kept trials: when the browser kept finished trials of the set-up from an
//! earlier visit (a reloaded tab, a reopened link), a notice at the top of the arena says how
//! many, with **Resume** (add them and run only the missing trials) and **Start over** (drop
//! them and run every trial again).

use super::command::Command;
use crate::keep::Kept;

/// The offer as drawn this frame: what it offered and where its buttons are.
pub(super) struct Offered {
    /// The trials offered.
    pub kept: Kept,
    /// The Resume button.
    pub resume: egui::Rect,
    /// The Start over button.
    pub start_over: egui::Rect,
}

/// Shows the offer of `kept` over the arena; `running` says an ensemble of the set-up is
/// running without them.
pub(super) fn show(
    ctx: &egui::Context,
    kept: Kept,
    running: bool,
    commands: &mut Vec<Command>,
) -> Offered {
    let Kept { kept: n, total } = kept;
    let missing = total.saturating_sub(n);
    egui::Area::new(egui::Id::unique("kept-trials-offer"))
        .anchor(egui::Align2::CENTER_TOP, egui::vec2(140.0, 12.0))
        .order(egui::Order::Foreground)
        .show(ctx, |ui| {
            egui::Frame::popup(ui.style())
                .show(ui, |ui| {
                    ui.label(
                        egui::RichText::new(format!(
                            "{n} of {total} trials of this set-up were kept in this browser."
                        ))
                        .strong(),
                    );
                    if running {
                        ui.label(
                            "The ensemble running now can take them instead of running them again.",
                        );
                    }
                    ui.horizontal(|ui| {
                        let resume = ui.button("Resume").on_hover_text(format!(
                            "Add the {n} kept trials and run only the {missing} missing."
                        ));
                        if resume.clicked() {
                            commands.push(Command::Resume);
                        }
                        let start_over = ui.button("Start over").on_hover_text(format!(
                            "Drop the kept trials and run all {total} again."
                        ));
                        if start_over.clicked() {
                            commands.push(Command::StartOver);
                        }
                        Offered {
                            kept,
                            resume: resume.rect,
                            start_over: start_over.rect,
                        }
                    })
                    .inner
                })
                .inner
        })
        .inner
}
