//! The post editor: with custom posts, click the arena to add a disc, a box, a wall or a
//! polygon, drag an obstacle to move it, drag the selected one's round handle to turn it and
//! its square handle to size it, and delete it with the Delete key or its context menu; snap
//! to the row line, and undo. An edit is committed when it is finished (a drag when it is
//! released), because a new layout means a new calibration.
//!
//! The editor works on obstacles. A layout of discs alone is kept as custom posts, as links
//! and files have always written it; any other shape makes it a layout of obstacles.

use crate::setup::shape_edit::{self, Kind};
use egui::{Pos2, Response};
use sim::PostLayout;
use sim::glam::DVec2;
use sim::world::{Obstacle, Shape};

/// The most obstacles the editor places (each adds colliders to every trial).
pub const MAX_POSTS: usize = 40;
/// Undo steps kept.
const UNDO: usize = 50;
/// How far (points) the turning handle stands out beyond the selected obstacle's reach.
const TURN_OUT: f64 = 16.0;
/// How near (points) the pointer must be to a handle, or to a thin obstacle, to take it.
const GRIP: f64 = 8.0;

/// The layout of `obstacles`: custom posts if every one is a disc that yields as every post
/// does, else obstacles.
pub fn layout_of(obstacles: Vec<Obstacle>) -> PostLayout {
    let discs: Option<Vec<sim::Post>> = obstacles
        .iter()
        .map(|o| {
            (matches!(o.shape, Shape::Disc { .. }) && o.own_way().is_none()).then(|| o.bounds())
        })
        .collect();
    match discs {
        Some(posts) => PostLayout::Custom { posts },
        None => PostLayout::Obstacles { obstacles },
    }
}

/// What a drag holds of the obstacle it moves.
#[derive(Clone, Debug, PartialEq)]
enum Grip {
    /// Its body, grabbed this far from its centre, m.
    Body(DVec2),
    /// Its turning handle, grabbed at this direction from its centre with the shape as it was.
    Turn(f64, Shape),
    /// Its size handle.
    Size,
}

/// The selected obstacle's handles, in the arena's coordinates, m.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Handles {
    /// The round handle that turns it (none for a disc).
    pub turn: Option<DVec2>,
    /// The square handle that sizes it.
    pub size: DVec2,
}

/// The editor's state.
pub struct PostEditor {
    /// The radius of discs added, m.
    pub radius: f64,
    /// What a click on the arena adds.
    pub kind: Kind,
    /// Snap added and moved obstacles onto the row line `z = 0` and a 0.5 cm grid along it.
    pub snap: bool,
    /// The obstacle last clicked, for Delete, the context menu, its handles and its sizes.
    pub selected: Option<usize>,
    /// An obstacle being dragged: its index, what was grabbed, and how it is now.
    dragging: Option<(usize, Grip, Obstacle)>,
    undo: Vec<Vec<Obstacle>>,
    /// The obstacle whose give the last edit changed: further changes to it (a slider being
    /// moved) join that edit's undo step.
    give_edit: Option<usize>,
    /// The layout last seen, and the one the last edit gives: a layout that is neither came
    /// from elsewhere (a link, a file, a Learn step), and the editor starts afresh on it.
    seen: Option<Vec<Obstacle>>,
    expected: Option<Vec<Obstacle>>,
}

impl Default for PostEditor {
    fn default() -> Self {
        Self {
            radius: sim::POST_RADIUS,
            kind: Kind::Disc,
            snap: true,
            selected: None,
            dragging: None,
            undo: Vec::new(),
            give_edit: None,
            seen: None,
            expected: None,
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

    /// The obstacles before the last edit.
    pub fn undo(&mut self) -> Option<Vec<Obstacle>> {
        self.selected = None;
        self.dragging = None;
        self.give_edit = None;
        let before = self.undo.pop()?;
        self.expected = Some(before.clone());
        Some(before)
    }

    /// Records `before` and returns `after` as the committed edit.
    pub fn commit(&mut self, before: &[Obstacle], after: Vec<Obstacle>) -> Option<Vec<Obstacle>> {
        self.give_edit = None;
        self.push(before, after)
    }

    /// Records `before` and returns `after`, a change to how obstacle `k` yields: changes to
    /// the same obstacle's give one after another are one undo step.
    pub fn commit_give(
        &mut self,
        k: usize,
        before: &[Obstacle],
        after: Vec<Obstacle>,
    ) -> Option<Vec<Obstacle>> {
        let kind = |o: &[Obstacle]| {
            o.get(k)
                .map(|o| (o.fixed, o.give.map(|g| g.stiffness > 0.0)))
        };
        if self.give_edit == Some(k) && kind(before) == kind(&after) {
            self.expected = Some(after.clone());
            return Some(after);
        }
        self.give_edit = Some(k);
        self.push(before, after)
    }

    fn push(&mut self, before: &[Obstacle], after: Vec<Obstacle>) -> Option<Vec<Obstacle>> {
        self.undo.push(before.to_vec());
        if self.undo.len() > UNDO {
            self.undo.remove(0);
        }
        self.expected = Some(after.clone());
        Some(after)
    }

    /// Selects obstacle `k` (or none); a later change to how it yields starts an undo step of
    /// its own.
    fn select(&mut self, k: Option<usize>) {
        self.selected = k;
        self.give_edit = None;
    }

    /// Takes note of the layout `obstacles` shows now: one that neither the editor saw last
    /// nor its last edit gives came from elsewhere, so the selection, a drag and the undo
    /// steps (which were about another layout) are dropped.
    pub fn sync(&mut self, obstacles: &[Obstacle]) {
        if self.seen.as_deref() == Some(obstacles) {
            return;
        }
        let own = self.expected.as_deref() == Some(obstacles);
        if self.seen.is_some() && !own {
            self.selected = None;
            self.dragging = None;
            self.undo.clear();
            self.give_edit = None;
        }
        self.seen = Some(obstacles.to_vec());
        self.expected = None;
    }

    /// The obstacles as drawn now (the one dragged as it is moved, turned or sized).
    pub fn shown(&self, obstacles: &[Obstacle]) -> Vec<Obstacle> {
        let mut shown = obstacles.to_vec();
        if let Some((k, _, now)) = &self.dragging
            && let Some(o) = shown.get_mut(*k)
        {
            *o = now.clone();
        }
        shown
    }

    /// The handles of the selected obstacle among `shown`, with `metres` metres to a point
    /// on the screen.
    pub fn handles(&self, shown: &[Obstacle], metres: f64) -> Option<Handles> {
        let o = shown.get(self.selected?)?;
        let out = o.shape.reach() + TURN_OUT * metres;
        Some(Handles {
            turn: shape_edit::angle(&o.shape)
                .map(|a| o.centre + DVec2::new(a.cos(), a.sin()) * out),
            size: o.centre + shape_edit::size_handle(&o.shape),
        })
    }

    /// What a drag that starts at `at` takes hold of: the selected obstacle's handles first,
    /// then the topmost obstacle under it.
    fn grab(&self, obstacles: &[Obstacle], at: DVec2, metres: f64) -> Option<(usize, Grip)> {
        let grip = GRIP * metres;
        if let (Some(k), Some(h)) = (self.selected, self.handles(obstacles, metres)) {
            let o = &obstacles[k];
            // Inside a shape too small for its handles to stand clear, the drag moves it.
            let small = o.shape.reach() < 3.0 * grip;
            if small && shape_edit::holds(&o.shape, at - o.centre, 0.0) {
                return Some((k, Grip::Body(at - o.centre)));
            }
            if h.size.distance(at) <= grip {
                return Some((k, Grip::Size));
            }
            if h.turn.is_some_and(|t| t.distance(at) <= grip) {
                let d = at - o.centre;
                return Some((k, Grip::Turn(d.y.atan2(d.x), o.shape.clone())));
            }
        }
        self.under(obstacles, at, metres)
            .map(|k| (k, Grip::Body(at - obstacles[k].centre)))
    }

    /// The topmost obstacle under `at`, within a few points of a thin one.
    fn under(&self, obstacles: &[Obstacle], at: DVec2, metres: f64) -> Option<usize> {
        obstacles
            .iter()
            .rposition(|o| shape_edit::holds(&o.shape, at - o.centre, GRIP * metres / 2.0))
    }

    /// `o` as the drag `grip` leaves it with the pointer at `at`.
    fn dragged(&self, o: &Obstacle, grip: &Grip, at: DVec2) -> Obstacle {
        let mut o = o.clone();
        match grip {
            Grip::Body(offset) => o.centre = self.place(at - *offset),
            Grip::Turn(from, shape) => {
                let d = at - o.centre;
                o.shape = shape_edit::turned(shape, d.y.atan2(d.x) - from);
            }
            Grip::Size => o.shape = shape_edit::sized(&o.shape, at - o.centre),
        }
        o
    }

    /// Handles the arena's pointer and keys for `obstacles`; `to_world` maps a screen point
    /// to the arena, at `metres` metres a point. Returns the new obstacles when an edit is
    /// committed, and whether the pointer is busy editing (so the view does not pan).
    pub fn interact(
        &mut self,
        response: &Response,
        obstacles: &[Obstacle],
        to_world: impl Fn(Pos2) -> DVec2,
        metres: f64,
    ) -> (Option<Vec<Obstacle>>, bool) {
        self.sync(obstacles);
        let pointer = response.interact_pointer_pos().map(&to_world);
        if self.selected.is_some_and(|k| k >= obstacles.len()) {
            self.selected = None;
        }
        // A drag that ended while the editor was not shown is over.
        if !(response.dragged() || response.drag_stopped()) {
            self.dragging = None;
        }
        // A drag takes hold of what was under the pointer where it was pressed (the pointer
        // may have moved on by the frame the drag is told).
        let pressed = response
            .ctx
            .input(|i| i.pointer.press_origin())
            .map(&to_world);
        if response.drag_started()
            && let Some(at) = pressed.or(pointer)
            && let Some((k, grip)) = self.grab(obstacles, at, metres)
        {
            self.dragging = Some((k, grip, obstacles[k].clone()));
            self.select(Some(k));
        }
        if let Some((k, grip, now)) = self.dragging.take() {
            if k >= obstacles.len() {
                return (None, false);
            }
            let now = pointer.map_or(now, |at| self.dragged(&obstacles[k], &grip, at));
            self.dragging = Some((k, grip, now));
            let mut edit = None;
            if response.drag_stopped() {
                let moved = self.shown(obstacles);
                self.dragging = None;
                if moved != obstacles {
                    edit = self.commit(obstacles, moved);
                }
            }
            return (edit, true);
        }
        let mut edit = None;
        if response.clicked()
            && let Some(at) = pointer
        {
            match self.under(obstacles, at, metres) {
                Some(k) => self.select(Some(k)),
                None if obstacles.len() < MAX_POSTS => {
                    let mut added = obstacles.to_vec();
                    added.push(Obstacle {
                        centre: self.place(at),
                        shape: self.kind.shape(self.radius),
                        give: None,
                        fixed: false,
                    });
                    self.select(Some(added.len() - 1));
                    edit = self.commit(obstacles, added);
                }
                None => {}
            }
        }
        if response.secondary_clicked()
            && let Some(at) = pointer
        {
            self.select(self.under(obstacles, at, metres));
        }
        edit.or_else(|| self.delete(response, obstacles))
            .map_or((None, false), |e| (Some(e), false))
    }

    /// Deletes the selected obstacle on the Delete key (over the arena) or its context menu.
    fn delete(&mut self, response: &Response, obstacles: &[Obstacle]) -> Option<Vec<Obstacle>> {
        let mut delete = response.hovered()
            && response
                .ctx
                .input(|i| i.key_pressed(egui::Key::Delete) || i.key_pressed(egui::Key::Backspace));
        if let Some(k) = self.selected {
            let what = obstacles
                .get(k)
                .map_or("post", |o| shape_edit::name(&o.shape));
            response.context_menu(|ui| {
                if ui.button(format!("Delete {what}")).clicked() {
                    delete = true;
                    ui.close();
                }
            });
        }
        if !delete {
            return None;
        }
        let k = self.selected.take().filter(|&k| k < obstacles.len())?;
        let mut kept = obstacles.to_vec();
        kept.remove(k);
        self.commit(obstacles, kept)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn disc(x: f64) -> Obstacle {
        Obstacle {
            centre: DVec2::new(x, 0.0),
            shape: Shape::Disc { radius: 0.02 },
            give: None,
            fixed: false,
        }
    }

    #[test]
    fn snapping_puts_posts_on_the_row_line_and_a_half_centimetre_grid() {
        let editor = PostEditor::default();
        let p = editor.place(DVec2::new(0.1234, 0.07));
        assert!((p.x - 0.125).abs() < 1e-12 && p.y == 0.0);
    }

    #[test]
    fn undo_gives_back_the_layout_before_each_edit() {
        let mut editor = PostEditor::default();
        let one = vec![disc(0.0)];
        let two = vec![disc(0.0), disc(0.1)];
        assert_eq!(editor.commit(&one, two.clone()), Some(two.clone()));
        assert_eq!(editor.commit(&two, Vec::new()), Some(Vec::new()));
        assert_eq!(editor.undo(), Some(two));
        assert_eq!(editor.undo(), Some(one));
        assert_eq!(editor.undo(), None);
        assert!(!editor.can_undo());
    }

    #[test]
    fn discs_stay_custom_posts_and_any_other_shape_makes_obstacles() {
        let posts = PostLayout::Custom {
            posts: vec![disc(0.0).bounds(), disc(0.1).bounds()],
        };
        assert_eq!(layout_of(posts.obstacles()), posts, "bit for bit as before");
        let mut with_box = posts.obstacles();
        with_box.push(Obstacle {
            centre: DVec2::ZERO,
            shape: Kind::Box.shape(0.02),
            give: None,
            fixed: false,
        });
        let layout = layout_of(with_box.clone());
        assert_eq!(
            layout,
            PostLayout::Obstacles {
                obstacles: with_box
            }
        );
        assert_eq!(layout.obstacles().len(), 3);
    }

    #[test]
    fn a_layout_from_elsewhere_drops_the_selection_and_the_undo_steps() {
        let mut editor = PostEditor::default();
        let one = vec![disc(0.0)];
        editor.sync(&one);
        let two = editor
            .commit(&one, vec![disc(0.0), disc(0.1)])
            .expect("an edit");
        editor.selected = Some(1);
        // Its own edit, seen before and after it lands: kept.
        editor.sync(&one);
        editor.sync(&two);
        assert!(editor.can_undo() && editor.selected == Some(1));
        // A link's layout: dropped.
        editor.sync(&[disc(0.3)]);
        assert!(!editor.can_undo() && editor.selected.is_none());
    }

    #[test]
    fn changes_to_one_obstacles_give_are_one_undo_step() {
        let mut editor = PostEditor::default();
        let mut a = vec![disc(0.0)];
        let start = a.clone();
        for mass in [0.1, 0.2, 0.3] {
            let mut b = a.clone();
            b[0].give = Some(sim::Give::sliding(mass, 0.3));
            a = editor.commit_give(0, &a, b).expect("an edit");
        }
        // Another kind is a step of its own.
        let slid = a.clone();
        let mut b = a.clone();
        b[0].give = Some(sim::Give::tethered(0.3, 100.0, 0.5));
        editor.commit_give(0, &a, b).expect("an edit");
        assert_eq!(editor.undo(), Some(slid));
        assert_eq!(editor.undo(), Some(start));
        assert!(!editor.can_undo());
    }

    #[test]
    fn a_handle_is_taken_before_the_body_and_a_drag_turns_about_the_centre() {
        let mut editor = PostEditor {
            selected: Some(0),
            ..PostEditor::default()
        };
        let boxed = vec![Obstacle {
            centre: DVec2::new(0.0, 0.2),
            shape: Kind::Box.shape(0.02),
            give: None,
            fixed: false,
        }];
        let metres = 0.001;
        let h = editor.handles(&boxed, metres).expect("selected");
        let turn = h.turn.expect("a box turns");
        let (k, grip) = editor.grab(&boxed, turn, metres).expect("the handle");
        assert!(k == 0 && matches!(grip, Grip::Turn(..)));
        // Taken a quarter turn round: the box points along +z.
        let to = boxed[0].centre + (turn - boxed[0].centre).perp();
        let turned = editor.dragged(&boxed[0], &grip, to);
        let a = shape_edit::angle(&turned.shape).expect("a box points");
        assert!((a - std::f64::consts::FRAC_PI_2).abs() < 1e-9, "{a}");
        assert_eq!(turned.centre, boxed[0].centre);
        // The size handle sizes it; the middle moves it.
        let (_, grip) = editor.grab(&boxed, h.size, metres).expect("the handle");
        assert_eq!(grip, Grip::Size);
        let (_, grip) = editor
            .grab(&boxed, boxed[0].centre, metres)
            .expect("the body");
        assert!(matches!(grip, Grip::Body(_)));
        editor.snap = false;
        let moved = editor.dragged(&boxed[0], &grip, DVec2::new(0.1, 0.3));
        assert!(moved.centre.distance(DVec2::new(0.1, 0.3)) < 1e-12);
    }
}
