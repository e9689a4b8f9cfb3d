//! The lab's tracked run: the files dropped on the page or read by the host, the study that
//! runs a share each frame, and its window (`crate::views::track`).

use super::command::Command;
use crate::live::track::{Inbox, Incoming, LiveTrack};
use crate::views::track::{Ask, Host, TrackView};
use crate::views::{View, Views};
use crate::widgets::chart::Export;

/// The tracked run, its window, and the host's ways to bring files.
pub(super) struct Tracks {
    /// The files and the study.
    pub live: LiveTrack,
    view: TrackView,
    inbox: Option<Inbox>,
    pick: Option<Box<dyn FnMut()>>,
    bundled: Option<Box<dyn FnMut()>>,
    /// Reads a dropped file into the inbox (the page's files are read asynchronously).
    #[cfg_attr(not(target_arch = "wasm32"), allow(dead_code))]
    read: Option<ReadDropped>,
}

/// Reads a dropped file into the host's inbox.
pub type ReadDropped = Box<dyn FnMut(egui::DroppedFileHandle)>;

impl Tracks {
    /// The host's inbox, picker and bundled run; with `load`, the bundled run is asked for.
    pub fn new(
        inbox: Option<Inbox>,
        pick: Option<Box<dyn FnMut()>>,
        mut bundled: Option<Box<dyn FnMut()>>,
        (read, load): (Option<ReadDropped>, bool),
    ) -> Self {
        let mut live = LiveTrack::default();
        if load {
            match bundled.as_mut() {
                Some(fetch) => fetch(),
                None => {
                    live.message = Some(Err(
                        "This host has no bundled peg trial: drop its files instead.".into(),
                    ));
                }
            }
        }
        Self {
            live,
            view: TrackView::default(),
            inbox,
            pick,
            bundled,
            read,
        }
    }

    /// Takes the files dropped on the window or read by the host (opening the window for
    /// them), and does this frame's share of the study while the window is open.
    pub fn advance(
        &mut self,
        ctx: &egui::Context,
        physics: &sim::PhysicsConfig,
        views: &mut Views,
    ) {
        let dropped: Vec<egui::DroppedFileHandle> = ctx.input(|i| i.raw.dropped_files.clone());
        let mut files = Vec::new();
        for file in dropped {
            // The desktop reads a dropped file at once; the page reads it in the background,
            // into the inbox.
            #[cfg(not(target_arch = "wasm32"))]
            files.push(Incoming {
                name: name_of(&file),
                text: file
                    .bytes()
                    .and_then(|b| String::from_utf8(b).map_err(|_| "it is not UTF-8 text".into())),
            });
            #[cfg(target_arch = "wasm32")]
            match self.read.as_mut() {
                Some(read) => read(file),
                None => files.push(Incoming {
                    name: name_of(&file),
                    text: Err("this page cannot read dropped files".into()),
                }),
            }
        }
        if let Some(inbox) = &self.inbox {
            files.append(&mut inbox.borrow_mut());
        }
        if !files.is_empty() {
            views.insert(View::Track);
        }
        for file in files {
            self.live.receive(file);
        }
        if views.contains(View::Track) {
            self.live.step(physics);
            if self.live.busy() {
                ctx.request_repaint();
            }
        }
    }

    /// Shows the window if it is open.
    pub fn window(
        &mut self,
        ctx: &egui::Context,
        views: Views,
        (commands, exports): (&mut Vec<Command>, &mut Vec<Export>),
    ) {
        if !views.contains(View::Track) {
            return;
        }
        let host = Host {
            pick: self.pick.is_some(),
            bundled: self.bundled.is_some(),
        };
        let mut open = true;
        let asked = super::layout::placed(
            "Tracked run",
            ctx,
            (egui::Align2::RIGHT_TOP, egui::vec2(-12.0, 12.0)),
            egui::vec2(440.0, super::layout::TALL),
            &mut open,
        )
        .show(ctx, |ui| self.view.ui(ui, &mut self.live, host, exports))
        .and_then(|r| r.inner)
        .flatten();
        match asked {
            Some(Ask::Pick) => {
                if let Some(pick) = self.pick.as_mut() {
                    pick();
                }
            }
            Some(Ask::Bundled) => {
                if let Some(fetch) = self.bundled.as_mut() {
                    fetch();
                }
            }
            None => {}
        }
        if !open {
            commands.push(Command::Close(View::Track));
        }
    }
}

/// A dropped file's name: the last part of its path (on the web, the path is the name).
fn name_of(file: &egui::DroppedFileHandle) -> String {
    file.path().file_name().map_or_else(
        || "a dropped file".into(),
        |n| n.to_string_lossy().into_owned(),
    )
}
