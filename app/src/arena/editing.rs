//! The post editor on the arena: it takes the pointer over the custom layout's obstacles,
//! says what the pointer does, and draws the selected obstacle's handles (noting where, for
//! the status hook).

use crate::setup::post_editor::{Handles, PostEditor};
use crate::setup::posts_cache::Outline;
use egui::{Pos2, Rect, Stroke, Vec2};
use sim::Post;
use sim::glam::DVec2;
use sim::world::Obstacle;

/// The name the turning handle's place on the screen is noted under.
pub const TURN_HANDLE: &str = "turn-handle";
/// The name the size handle's place on the screen is noted under.
pub const SIZE_HANDLE: &str = "size-handle";

/// What the editor made of this frame's pointer, and what to draw.
pub struct Edited {
    /// The obstacles an edit committed.
    pub edit: Option<Vec<Obstacle>>,
    /// Whether the editor holds the pointer (so the view does not pan).
    pub busy: bool,
    /// The posts to draw (for an obstacle of another shape, the disc that holds it).
    pub posts: Vec<Post>,
    /// Their outlines about their centres, where they are not discs.
    pub outlines: Vec<Outline>,
    /// The post selected.
    pub selected: Option<usize>,
    /// The selected obstacle's handles.
    pub handles: Option<Handles>,
}

/// Lets `editor`, if there is one, edit its `obstacles` with the pointer over `response`;
/// else `posts` and `outlines` are drawn as they are. `to_world` maps a screen point to the
/// arena, at `metres` metres a point.
pub fn edit(
    editor: Option<(&mut PostEditor, &[Obstacle])>,
    response: &egui::Response,
    (posts, outlines): (&[Post], &[Outline]),
    to_world: impl Fn(Pos2) -> DVec2,
    metres: f64,
) -> Edited {
    let Some((editor, obstacles)) = editor else {
        return Edited {
            edit: None,
            busy: false,
            posts: posts.to_vec(),
            outlines: outlines.to_vec(),
            selected: None,
            handles: None,
        };
    };
    let (edit, busy) = editor.interact(response, obstacles, to_world, metres);
    let shown = editor.shown(obstacles);
    let mut outlines: Vec<Outline> = shown.iter().map(|o| o.shape.outline()).collect();
    // None when every post is a disc, as a layout's own outlines are.
    if outlines.iter().all(Option::is_none) {
        outlines.clear();
    }
    Edited {
        edit,
        busy,
        posts: shown.iter().map(Obstacle::bounds).collect(),
        outlines,
        selected: editor.selected,
        handles: editor.handles(&shown, metres),
    }
}

/// Draws `handles` of the obstacle centred at `centre`: a line out to the round turning
/// handle, and the square size handle; notes where each is on the screen.
pub fn draw_handles(
    painter: &egui::Painter,
    (handles, centre): (Handles, DVec2),
    to: impl Fn(DVec2) -> Pos2,
    visuals: &egui::Visuals,
) {
    let ink = visuals.selection.stroke.color;
    let fill = visuals.extreme_bg_color;
    let ctx = painter.ctx();
    if let Some(turn) = handles.turn {
        let at = to(turn);
        painter.line_segment([to(centre), at], Stroke::new(1.0, ink));
        painter.circle(at, 6.0, fill, Stroke::new(2.0, ink));
        crate::widgets::noted::note(ctx, TURN_HANDLE, at);
    }
    let at = to(handles.size);
    painter.rect(
        Rect::from_center_size(at, Vec2::splat(10.0)),
        0.0,
        fill,
        Stroke::new(2.0, ink),
        egui::StrokeKind::Middle,
    );
    crate::widgets::noted::note(ctx, SIZE_HANDLE, at);
}

/// Says, at the arena's top left, how to edit the layout.
pub fn note(painter: &egui::Painter, rect: Rect, visuals: &egui::Visuals) {
    painter.text(
        rect.left_top() + Vec2::new(8.0, 28.0),
        egui::Align2::LEFT_TOP,
        "Editing: click to add, drag to move, the handles to turn and size, right-click or \
         Delete to remove.",
        egui::FontId::proportional(13.0),
        visuals.strong_text_color(),
    );
}

/// The colour of a selected obstacle's ring.
pub fn ring(visuals: &egui::Visuals) -> Stroke {
    Stroke::new(2.0, visuals.selection.stroke.color)
}
