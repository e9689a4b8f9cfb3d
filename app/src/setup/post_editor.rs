//! The post editor: with custom posts, click the arena to add a post, drag a post to move it,
//! and delete it with the Delete key or its context menu; snap to the row line, a radius for
//! each post, and undo. An edit is committed when it is finished (a drag when it is released),
//! because a new layout means a new calibration.

use egui::{Pos2, Response};
use sim::Post;
use sim::glam::DVec2;

/// The most posts the editor places (each adds colliders to every trial).
pub const MAX_POSTS: usize = 40;
/// Undo steps kept.
const UNDO: usize = 50;

/// The editor's state.
pub struct PostEditor {
    /// The radius of posts added, m.
    pub radius: f64,
    /// Snap added and moved posts onto the row line `z = 0` and a 0.5 cm grid along it.
    pub snap: bool,
    /// The post last clicked, for Delete, the context menu and its radius.
    pub selected: Option<usize>,
    /// A post being dragged: its index and where it is now.
    dragging: Option<(usize, DVec2)>,
    undo: Vec<Vec<Post>>,
}

impl Default for PostEditor {
    fn default() -> Self {
        Self {
            radius: sim::POST_RADIUS,
            snap: true,
            selected: None,
            dragging: None,
            undo: Vec::new(),
        }
    }
}

impl PostEditor {
    fn place(&self, p: DVec2) -> DVec2 {
        if self.snap {
            DVec2::new((p.x * 200.0).round() / 200.0, 0.0)
        } else {
            p
        }
    }

    /// Whether there is an edit to undo.
    pub fn can_undo(&self) -> bool {
        !self.undo.is_empty()
    }

    /// The layout before the last edit.
    pub fn undo(&mut self) -> Option<Vec<Post>> {
        self.selected = None;
        self.undo.pop()
    }

    /// Records `before` and returns `after` as the committed edit.
    fn commit(&mut self, before: &[Post], after: Vec<Post>) -> Option<Vec<Post>> {
        self.undo.push(before.to_vec());
        if self.undo.len() > UNDO {
            self.undo.remove(0);
        }
        Some(after)
    }

    /// Where post `k` is drawn now (moved while dragged).
    pub fn shown(&self, posts: &[Post]) -> Vec<Post> {
        let mut shown = posts.to_vec();
        if let Some((k, at)) = self.dragging
            && let Some(p) = shown.get_mut(k)
        {
            p.centre = at;
        }
        shown
    }

    /// Handles the arena's pointer and keys for `posts`; `to_world` maps a screen point to the
    /// arena. Returns the new layout when an edit is committed, and whether the pointer is
    /// busy editing (so the view does not pan).
    pub fn interact(
        &mut self,
        response: &Response,
        posts: &[Post],
        to_world: impl Fn(Pos2) -> DVec2,
    ) -> (Option<Vec<Post>>, bool) {
        let hit = |at: DVec2| posts.iter().position(|p| p.centre.distance(at) <= p.radius);
        let pointer = response.interact_pointer_pos().map(&to_world);
        let mut edit = None;
        if response.drag_started()
            && let Some(at) = pointer
            && let Some(k) = hit(at)
        {
            self.dragging = Some((k, posts[k].centre));
            self.selected = Some(k);
        }
        if let Some((k, _)) = self.dragging {
            if let Some(at) = pointer {
                self.dragging = Some((k, self.place(at)));
            }
            if response.drag_stopped() {
                let moved = self.shown(posts);
                self.dragging = None;
                if moved != posts {
                    edit = self.commit(posts, moved);
                }
            }
            return (edit, true);
        }
        if response.clicked()
            && let Some(at) = pointer
        {
            match hit(at) {
                Some(k) => self.selected = Some(k),
                None if posts.len() < MAX_POSTS => {
                    let mut added = posts.to_vec();
                    added.push(Post {
                        centre: self.place(at),
                        radius: self.radius,
                    });
                    self.selected = Some(added.len() - 1);
                    edit = self.commit(posts, added);
                }
                None => {}
            }
        }
        if response.secondary_clicked()
            && let Some(at) = pointer
        {
            self.selected = hit(at);
        }
        let mut delete = response.hovered()
            && response
                .ctx
                .input(|i| i.key_pressed(egui::Key::Delete) || i.key_pressed(egui::Key::Backspace));
        if self.selected.is_some() {
            response.context_menu(|ui| {
                if ui.button("Delete post").clicked() {
                    delete = true;
                    ui.close();
                }
            });
        }
        if delete
            && let Some(k) = self.selected.take()
            && k < posts.len()
        {
            let mut kept = posts.to_vec();
            kept.remove(k);
            edit = self.commit(posts, kept);
        }
        (edit, false)
    }

    /// The selected post's radius control; returns the new layout if it changed.
    pub fn radius_ui(&mut self, ui: &mut egui::Ui, posts: &[Post]) -> Option<Vec<Post>> {
        let k = self.selected.filter(|&k| k < posts.len())?;
        let mut cm = posts[k].radius * 100.0;
        let response = ui
            .add(egui::Slider::new(&mut cm, 0.5..=6.0).text("selected post's radius (cm)"))
            .on_hover_text("The radius of the post you last clicked.");
        // Committed when the slider is let go, like a drag.
        if (response.drag_stopped() || (response.changed() && !response.dragged()))
            && (cm / 100.0 - posts[k].radius).abs() > 1e-12
        {
            let mut resized = posts.to_vec();
            resized[k].radius = cm / 100.0;
            return self.commit(posts, resized);
        }
        None
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn snapping_puts_posts_on_the_row_line_and_a_half_centimetre_grid() {
        let editor = PostEditor::default();
        let p = editor.place(DVec2::new(0.1234, 0.07));
        assert!((p.x - 0.125).abs() < 1e-12 && p.y == 0.0);
    }

    #[test]
    fn undo_gives_back_the_layout_before_each_edit() {
        let mut editor = PostEditor::default();
        let one = vec![Post {
            centre: DVec2::ZERO,
            radius: 0.02,
        }];
        let two = vec![
            one[0],
            Post {
                centre: DVec2::X * 0.1,
                radius: 0.02,
            },
        ];
        assert_eq!(editor.commit(&one, two.clone()), Some(two.clone()));
        assert_eq!(editor.commit(&two, Vec::new()), Some(Vec::new()));
        assert_eq!(editor.undo(), Some(two));
        assert_eq!(editor.undo(), Some(one));
        assert_eq!(editor.undo(), None);
        assert!(!editor.can_undo());
    }
}
