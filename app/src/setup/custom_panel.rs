//! The set-up panel's section for custom posts and obstacles: what a click on the arena adds,
//! snapping, the selected obstacle's sizes and direction, and undo. Its edits, like the
//! arena's, are committed when a slider is let go.

use crate::setup::inputs::released_slider;
use crate::setup::post_editor::{self, PostEditor};
use crate::setup::shape_edit::{self, Kind};
use sim::PostLayout;
use sim::world::{Obstacle, Shape};

/// The name the *Box* button's place is noted under, for the status hook.
pub const ADD_BOX: &str = "add-box";

/// Shows the custom layout's controls and writes their edits into `posts`; a layout of
/// another kind (`was_custom` false) is first made custom from the posts it shows.
pub fn ui(ui: &mut egui::Ui, posts: &mut PostLayout, editor: &mut PostEditor, was_custom: bool) {
    if !was_custom {
        // Start from the posts shown now.
        *posts = PostLayout::Custom {
            posts: posts.posts(),
        };
    }
    kind_buttons(ui, editor);
    if editor.kind == Kind::Disc {
        let mut new_cm = editor.radius * 100.0;
        if ui
            .add(egui::Slider::new(&mut new_cm, 0.5..=6.0).text("new discs' radius (cm)"))
            .on_hover_text("The radius of the discs you add by clicking the arena.")
            .changed()
        {
            editor.radius = new_cm / 100.0;
        }
    }
    ui.checkbox(&mut editor.snap, "snap to the row")
        .on_hover_text(
            "Added and moved obstacles land with their centre on the row line z = 0, on a 0.5 cm \
         grid.",
        );
    let shown = posts.obstacles();
    editor.sync(&shown);
    let mut edited = selected_ui(ui, editor, &shown);
    ui.horizontal(|ui| {
        if ui
            .add_enabled(editor.can_undo(), egui::Button::new("Undo"))
            .on_hover_text("Back to the layout before the last edit (also Ctrl+Z).")
            .clicked()
            || (editor.can_undo()
                && ui.input_mut(|i| i.consume_key(egui::Modifiers::COMMAND, egui::Key::Z)))
        {
            edited = editor.undo();
        }
        let n = shown.len();
        let what = if shown.iter().all(|o| matches!(o.shape, Shape::Disc { .. })) {
            "post"
        } else {
            "obstacle"
        };
        ui.weak(format!("{n} {what}{}", if n == 1 { "" } else { "s" }));
    });
    if let Some(edited) = edited {
        *posts = post_editor::layout_of(edited);
    }
}

/// The buttons that choose what a click on the arena adds.
fn kind_buttons(ui: &mut egui::Ui, editor: &mut PostEditor) {
    ui.horizontal(|ui| {
        ui.label("click adds:");
        for (kind, name, tip) in Kind::ALL {
            let response = ui
                .selectable_label(editor.kind == kind, name)
                .on_hover_text(tip);
            if kind == Kind::Box {
                crate::widgets::noted::note(ui.ctx(), ADD_BOX, response.rect);
            }
            if response.clicked() {
                editor.kind = kind;
            }
        }
    });
}

/// The selected obstacle's sizes and direction; returns the edited obstacles when one is let
/// go.
fn selected_ui(
    ui: &mut egui::Ui,
    editor: &mut PostEditor,
    obstacles: &[Obstacle],
) -> Option<Vec<Obstacle>> {
    let k = editor.selected.filter(|&k| k < obstacles.len())?;
    let shape = &obstacles[k].shape;
    ui.label(format!(
        "selected {} (drag its square handle to size it, its round one to turn it):",
        shape_edit::name(shape)
    ));
    let resized = sizes_ui(ui, shape);
    let turned = shape_edit::angle(shape).and_then(|a| {
        let mut degrees = a.to_degrees();
        released_slider(
            ui,
            (&mut degrees, -180.0..=180.0, 0),
            false,
            "its angle (°)",
            "Its direction, from the x axis toward the robot's heading (+z).",
        )
        .then(|| shape_edit::turned_to(shape, degrees.to_radians()))
    });
    let mut after = obstacles.to_vec();
    if crate::setup::give::own_ui(ui, &mut after[k]) {
        // Set as a slider moves, like the post contact's; one undo step for the lot.
        return editor.commit_give(k, obstacles, after);
    }
    after[k].shape = turned.or(resized)?;
    (after[k].shape.check().is_ok() && after != obstacles)
        .then(|| editor.commit(obstacles, after))
        .flatten()
}

/// The sliders for `shape`'s sizes, cm; returns the shape a slider let go of gives.
fn sizes_ui(ui: &mut egui::Ui, shape: &Shape) -> Option<Shape> {
    let mut size = |value: f64, range: std::ops::RangeInclusive<f64>, text: &str, tip: &str| {
        let mut cm = value * 100.0;
        released_slider(ui, (&mut cm, range, 2), true, text, tip).then_some(cm / 100.0)
    };
    if let Some(s) = shape_edit::sizes(shape) {
        let range = 0.5..=shape_edit::largest(s.halves) * 100.0;
        let [along_name, across_name] = s.names;
        let along = size(
            s.along,
            range.clone(),
            &format!("its {along_name} (cm)"),
            "Along its direction.",
        );
        let across = size(
            s.across,
            range,
            &format!("its {across_name} (cm)"),
            "Across its direction.",
        );
        return (along.is_some() || across.is_some()).then(|| {
            shape_edit::with_sizes(shape, along.unwrap_or(s.along), across.unwrap_or(s.across))
        });
    }
    match shape {
        Shape::Disc { radius } => {
            size(*radius, 0.5..=50.0, "its radius (cm)", "The disc's radius.")
                .map(|radius| Shape::Disc { radius })
        }
        Shape::Polygon { .. } => {
            let reach = shape.reach();
            size(
                reach,
                0.5..=50.0,
                "its size (cm)",
                "From its centre to its farthest corner; it keeps its shape.",
            )
            .map(|r| shape_edit::sized(shape, shape_edit::size_handle(shape) * (r / reach)))
        }
        // Sized above, by their two sizes.
        Shape::Rectangle { .. } | Shape::Wall { .. } | Shape::Ellipse { .. } => None,
    }
}
