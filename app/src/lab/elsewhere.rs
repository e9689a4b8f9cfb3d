//! Another tab's run. When the set-up asked to run is already running in another tab of the
//! same browser (it holds the run's lease, see [`crate::keep::lease`]), the lab does not run
//! it a second time: a notice over the arena says so, and offers to **Watch** (the other
//! tab's trials appear here as it keeps them) or to **Take over** (this tab runs the rest;
//! the other hears of it, stops and watches). A tab whose run is taken over watches it.

use super::command::Command;
use web_time::Instant;

/// Where the lab stands with another tab's run of its set-up.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(super) enum Elsewhere {
    /// Another tab runs it; the user has not said what to do.
    Asked,
    /// Another tab runs it, and its trials are shown here as they are kept.
    Watching,
    /// No other tab holds the run now (it finished, was stopped or closed, or is in the
    /// background), and this tab does not have every trial.
    Stopped,
}

impl Elsewhere {
    /// Its name for the status hook.
    pub fn name(self) -> &'static str {
        match self {
            Self::Asked => "asked",
            Self::Watching => "watching",
            Self::Stopped => "stopped",
        }
    }
}

/// Another tab's run, as this tab follows it (`super::watch_run` drives it).
pub(super) struct Watch {
    /// The user chose to watch (or this tab's run was taken over).
    pub watching: bool,
    /// Whether another tab held the run when last looked.
    pub held: bool,
    /// The first of the other tab's batches not read yet.
    pub next_batch: u32,
    /// When the lease was last looked at (and, watching, the batches read).
    pub looked_at: Option<Instant>,
}

impl Watch {
    /// Another tab holds the run; this tab watches it if `watching`, else it asks.
    pub fn new(watching: bool) -> Self {
        Self {
            watching,
            held: true,
            next_batch: 0,
            looked_at: None,
        }
    }

    /// Where the lab stands.
    pub fn state(&self) -> Elsewhere {
        match (self.held, self.watching) {
            (false, _) => Elsewhere::Stopped,
            (true, true) => Elsewhere::Watching,
            (true, false) => Elsewhere::Asked,
        }
    }
}

/// The notice as drawn this frame: where it stands, and where its buttons are.
pub(super) struct Shown {
    /// Where the lab stands.
    pub state: Elsewhere,
    /// The Watch button, if shown.
    pub watch: Option<egui::Rect>,
    /// The Take over button.
    pub take_over: egui::Rect,
}

/// Shows the notice of another tab's run over the arena.
pub(super) fn show(ctx: &egui::Context, state: Elsewhere, commands: &mut Vec<Command>) -> Shown {
    let (title, detail) = match state {
        Elsewhere::Asked => (
            "Another tab of this browser is running this set-up.",
            "Running it here as well would run the same trials twice.",
        ),
        Elsewhere::Watching => (
            "Another tab of this browser is running this set-up.",
            "Its trials appear here as that tab keeps them.",
        ),
        Elsewhere::Stopped => (
            "The other tab no longer runs this set-up.",
            "It finished, or was stopped, closed or sent to the background. Take it over to \
             add what it kept and run here any trials still missing.",
        ),
    };
    crate::widgets::noted::notice_area(ctx, "another-tabs-run")
        .show(ctx, |ui| {
            egui::Frame::popup(ui.style())
                .show(ui, |ui| {
                    ui.label(egui::RichText::new(title).strong());
                    ui.label(detail);
                    ui.horizontal(|ui| {
                        let watch = (state == Elsewhere::Asked).then(|| {
                            let watch = ui.button("Watch").on_hover_text(
                                "Show that tab's trials here as it keeps them; run none here.",
                            );
                            if watch.clicked() {
                                commands.push(Command::Watch);
                            }
                            watch.rect
                        });
                        let take_over = ui.button("Take over").on_hover_text(
                            "Run the missing trials here; the other tab stops and watches.",
                        );
                        if take_over.clicked() {
                            commands.push(Command::TakeOver);
                        }
                        Shown {
                            state,
                            watch,
                            take_over: take_over.rect,
                        }
                    })
                    .inner
                })
                .inner
        })
        .inner
}
