//! Where the lab's parts go on the screen it has. On a wide screen the controls run down the
//! left and Learn docks on the right, or below the arena if beside it would leave the arena
//! narrower than [`LEARN_BESIDE`] (a tablet). On a narrow screen (a phone, under [`NARROW`]
//! points) the arena fills the screen under a bar; the controls open from the bar as a sheet
//! along the bottom, and Learn docks below the arena. Nothing docked ever covers the arena.

use super::command::Command;
use super::runs::Runs;

/// Screens narrower than this, in points, get the phone layout.
pub const NARROW: f32 = 700.0;

/// Learn docks beside the arena only on screens at least this wide, points: the controls, Learn
/// and an arena of about 500 points.
pub const LEARN_BESIDE: f32 = 1100.0;

/// Whether `ctx`'s screen gets the phone layout.
pub fn is_narrow(ctx: &egui::Context) -> bool {
    ctx.content_rect().width() < NARROW
}

/// The panel that holds the controls: down the left, or on a narrow screen the sheet along the
/// bottom, at most `height` tall.
pub fn controls_panel(narrow: bool, height: f32) -> egui::Panel {
    if narrow {
        egui::Panel::bottom("controls_sheet")
            .resizable(true)
            .default_size(0.5 * height)
            .size_range(120.0..=0.75 * height)
    } else {
        egui::Panel::left("controls")
            .resizable(true)
            .default_size(280.0)
    }
}

/// The panel Learn docks in on a screen `width` by `height` points: on the right, or on a
/// narrower screen below the arena.
pub fn learn_panel(width: f32, height: f32) -> egui::Panel {
    if width < LEARN_BESIDE {
        egui::Panel::bottom("learn_dock")
            .resizable(true)
            .default_size(0.4 * height)
            .size_range(100.0..=0.6 * height)
    } else {
        egui::Panel::right("learn_dock")
            .resizable(true)
            .default_size(330.0)
            .size_range(220.0..=520.0)
    }
}

/// The narrow screen's bar: the controls sheet and Learn (one open at a time, so that the
/// arena keeps most of the screen), and the ensemble's run button.
pub fn bar(
    ui: &mut egui::Ui,
    sheet_open: &mut bool,
    learn_open: bool,
    runs: &Runs,
    commands: &mut Vec<Command>,
) {
    egui::Panel::top("bar").show(ui, |ui| {
        ui.horizontal(|ui| {
            let controls = ui
                .selectable_label(*sheet_open, "Controls")
                .on_hover_text("The set-up, the ensemble, the views, share and the theme.");
            crate::widgets::noted::note(ui.ctx(), CONTROLS_BUTTON, controls.rect);
            if controls.clicked() {
                *sheet_open = !*sheet_open;
                if *sheet_open && learn_open {
                    commands.push(Command::ShowLearn(false));
                }
            }
            if ui
                .selectable_label(learn_open, "Learn")
                .on_hover_text(
                    "Short guided steps: each sets up the scene and says what to look for.",
                )
                .clicked()
            {
                commands.push(Command::ShowLearn(!learn_open));
                *sheet_open &= learn_open;
            }
            run_button(ui, runs.running(), commands);
        });
    });
}

/// Where the ensemble's run button was last drawn, and whether all of it could be seen (not
/// scrolled out of its panel), for the status hook.
#[derive(Clone, Copy, Debug)]
pub struct RunButton {
    /// Its rectangle, points.
    pub rect: egui::Rect,
    /// Whether its panel shows all of it.
    pub shown: bool,
    /// Whether it has the keyboard's focus.
    pub focused: bool,
}

/// *Run ensemble*, or *Stop* while one runs. It notes where it is ([`RunButton`]).
pub fn run_button(ui: &mut egui::Ui, running: bool, commands: &mut Vec<Command>) {
    let (label, command) = if running {
        ("Stop", Command::StopEnsemble)
    } else {
        ("Run ensemble", Command::AskThenRun)
    };
    let response = ui.button(label);
    let at = RunButton {
        rect: response.rect,
        shown: ui.clip_rect().contains_rect(response.rect),
        focused: response.has_focus(),
    };
    crate::widgets::noted::note(ui.ctx(), RUN_BUTTON, at);
    if response.clicked() {
        commands.push(command);
    }
}

/// The memory key of [`RunButton`].
const RUN_BUTTON: &str = "run button";
/// The memory key of the bar's *Controls* button's rectangle.
const CONTROLS_BUTTON: &str = "controls button";

/// Where the bar's *Controls* button was drawn this frame, if it was.
pub fn controls_button_at(ctx: &egui::Context) -> Option<egui::Rect> {
    crate::widgets::noted::take(ctx, CONTROLS_BUTTON)
}

/// Where the run button was drawn this frame, if it was.
pub fn run_button_at(ctx: &egui::Context) -> Option<RunButton> {
    crate::widgets::noted::take(ctx, RUN_BUTTON)
}

/// Learn's dock: its title and a close button over the panel's steps.
pub fn learn_header(ui: &mut egui::Ui, commands: &mut Vec<Command>) {
    ui.horizontal(|ui| {
        ui.strong("Learn");
        ui.with_layout(egui::Layout::right_to_left(egui::Align::Center), |ui| {
            if ui
                .button("Close")
                .on_hover_text("Close Learn (the Learn button opens it again).")
                .clicked()
            {
                commands.push(Command::ShowLearn(false));
            }
        });
    });
    ui.separator();
}

/// A window titled `title` that first opens with its `pivot` corner at the same corner of the
/// arena, moved by `offset`, `size` large (the size its content usually needs), or as large
/// as the arena allows: what does not fit scrolls.
pub(super) fn placed<'o>(
    title: &str,
    ctx: &egui::Context,
    (pivot, offset): (egui::Align2, egui::Vec2),
    size: egui::Vec2,
    open: &'o mut bool,
) -> egui::Window<'o> {
    let area = crate::widgets::noted::window_area(ctx);
    egui::Window::new(title)
        .open(open)
        .pivot(pivot)
        .default_pos(pivot.pos_in_rect(&area) + offset)
        // No wider or taller than the arena less its margins, so that a phone shows all of
        // it; what does not fit scrolls.
        .default_width(size.x.min(area.width() - 2.0 * offset.x.abs()).max(200.0))
        .default_height(size.y.min(tallest(ctx)))
        .max_height(tallest(ctx))
        .vscroll(true)
}

/// The height to give [`placed`] for a window whose content is taller than most screens: it
/// opens as tall as it may be.
pub(super) const TALL: f32 = f32::MAX;

/// The tallest a window may be: the arena less its margins, but never so short that its scroll
/// bar has no room (egui's scroll bar panics when its handle does not fit).
fn tallest(ctx: &egui::Context) -> f32 {
    (crate::widgets::noted::window_area(ctx).height() - 24.0).max(320.0)
}
