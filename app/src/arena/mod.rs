//! The arena: posts drawn to scale, the probability map as a heat map, the placement box, the
//! robot ([`robot`]), and the head trail, over a grid in cm with a scale bar ([`marks`]).
//! Drag to pan, scroll or pinch to zoom, two fingers to pan on a touch screen; *Fit view*
//! looks at everything there is.

mod camera;
mod editing;
mod marks;
mod robot;

use camera::SCALES;
pub use camera::{Bounds, Camera};
pub use editing::{SIZE_HANDLE, TURN_HANDLE};
pub use robot::{FORCE, FULL_RED_DEG, HEAD, tracking_errors};

use crate::setup::post_editor::PostEditor;
use crate::setup::posts_cache::Outline;
use egui::{Color32, Pos2, Rect, Sense, Shape, Stroke, Vec2};
use sim::experiment::ensemble::MapGrid;
use sim::experiment::trial::PlacementBox;
use sim::glam::DVec2;
use sim::world::Obstacle;
use sim::{Post, Simulation};

/// A post that moved (a post that yields): its index and the path its centre took.
pub type PostTrail = (usize, Vec<DVec2>);

/// What the arena shows.
pub struct Scene<'a> {
    /// The posts (for an obstacle of another shape, the disc that holds it).
    pub posts: &'a [Post],
    /// Each post's outline about its centre where it is not a disc (empty when all are).
    pub outlines: &'a [Outline],
    /// The robot, if one is moving.
    pub sim: Option<&'a Simulation>,
    /// The head's trail.
    pub trail: &'a [DVec2],
    /// The paths of the posts that moved (posts that yield), each with its index.
    pub post_trails: &'a [PostTrail],
    /// The particle model's path for the same start, drawn dashed (empty for none).
    pub model_path: &'a [DVec2],
    /// The probability map's texture, its grid, and the fraction of trials at the top of its
    /// colour scale.
    pub map: Option<(&'a egui::TextureHandle, MapGrid, f64)>,
    /// Where the map is lit (some head crossed).
    pub lit: Bounds,
    /// The placement box.
    pub placement_box: Option<PlacementBox>,
    /// How long the head has been on a post, s, while it is (the live run's timer).
    pub head_contact: Option<f64>,
    /// Whether the camera follows what there is to see, until the user moves it.
    pub follow: bool,
    /// Whether to draw the forces overlay ([`robot::forces`]).
    pub forces: bool,
}

impl Scene<'_> {
    /// The width of the strip at the arena's right that the map's colour bar takes, points
    /// (none without a map): a fitted view keeps what it shows out of it.
    fn key_strip(&self) -> f32 {
        if self.map.is_some() {
            marks::COLOUR_BAR_WIDTH
        } else {
            0.0
        }
    }

    /// Everything the view shows: the posts, the placement box, the lit map, the trail and
    /// the robot.
    fn bounds(&self) -> Bounds {
        let mut b = self.lit;
        for post in self.posts {
            b.add(post.centre, post.radius);
        }
        if let Some(p) = self.placement_box {
            b.add(p.min, 0.0);
            b.add(p.min + p.size, 0.0);
        }
        for p in self.trail {
            b.add(*p, 0.0);
        }
        if let Some(sim) = self.sim {
            b.add(sim.nose_tip(), 0.02);
            b.add(sim.tail_tip(), 0.02);
            b.add(sim.head(), 0.02);
        }
        b
    }
}

/// Pans and zooms `camera` by the pointer over `response`: a drag (unless the editor is
/// `busy` with it), two fingers, the scroll wheel, a pinch. Returns whether it moved.
fn steer(ui: &egui::Ui, response: &egui::Response, camera: &mut Camera, busy: bool) -> bool {
    let mut moved = false;
    let mut pan = |d: Vec2, camera: &mut Camera| {
        camera.centre[0] -= f64::from(d.x / camera.scale);
        camera.centre[1] += f64::from(d.y / camera.scale);
        moved |= d != Vec2::ZERO;
    };
    let touch = ui.input(|i| i.multi_touch());
    if let Some(touch) = touch {
        pan(touch.translation_delta, camera);
    } else if response.dragged() && !busy {
        pan(response.drag_delta(), camera);
    }
    if response.hovered() || touch.is_some() {
        let (zoom, scroll) = ui.input(|i| (i.zoom_delta(), i.smooth_scroll_delta.y));
        let zoom = zoom * (scroll / 200.0).exp();
        if zoom != 1.0 {
            camera.scale = (camera.scale * zoom).clamp(SCALES.0, SCALES.1);
            moved = true;
        }
    }
    moved
}

/// Draws `scene` filling `ui`, and handles pan and zoom of `camera`. With an `editor` and
/// the obstacles it edits, they can be edited; returns the new obstacles when an edit is
/// committed.
pub fn show(
    ui: &mut egui::Ui,
    camera: &mut Camera,
    scene: &Scene,
    editor: Option<(&mut PostEditor, &[Obstacle])>,
) -> Shown {
    let (response, painter) = ui.allocate_painter(ui.available_size(), Sense::click_and_drag());
    let response = response.accessible_name(
        "The arena: the robot, the posts and the ensemble's map, in cm. Drag to pan, pinch or \
         scroll to zoom.",
    );
    let rect = response.rect;
    let view = *camera;
    let to_world = move |p: Pos2| view.to_world(rect, p);
    let editing = editor.is_some();
    // Posts that yield are drawn where the robot's run has them now (when the scene shows
    // that run's posts).
    let pushed = scene
        .sim
        .filter(|s| s.post_velocities().is_some() && s.posts().len() == scene.posts.len());
    let moving = pushed.filter(|_| !editing);
    let now = moving.map_or(scene.posts, Simulation::posts);
    let metres = 1.0 / f64::from(camera.scale);
    let edited = editing::edit(editor, &response, (now, scene.outlines), to_world, metres);
    let posts = &edited.posts;
    let moved = steer(ui, &response, camera, edited.busy);
    if scene.follow && !moved {
        camera.fit_beside(rect, scene.bounds(), scene.key_strip());
    }
    let visuals = ui.visuals();
    painter.rect_filled(rect, 0.0, visuals.extreme_bg_color);
    let cam = *camera;
    let to = |p: DVec2| cam.to_screen(rect, p);

    draw_map(&painter, scene, to);
    marks::grid(&painter, rect, cam, to, visuals);
    draw_placement_box(&painter, scene, to);
    draw_posts(
        &painter,
        (posts, &edited.outlines, edited.selected),
        (cam, to),
        visuals,
    );
    if let (Some(handles), Some(k)) = (edited.handles, edited.selected) {
        editing::draw_handles(&painter, (handles, posts[k].centre), to, visuals);
    }
    if let Some(sim) = pushed {
        // The editor draws the posts where they stand; each that moved is also drawn, in
        // outline, where it is.
        let ghosts = editing.then_some(scene.outlines);
        draw_yielding(
            &painter,
            (sim, scene.post_trails, ghosts),
            (cam, to),
            visuals,
        );
    }
    if editing {
        editing::note(&painter, rect, visuals);
    }
    draw_model_path(&painter, scene.model_path, to, rect);
    draw_trail(&painter, scene.trail, to);
    let clicked = (!editing && response.clicked())
        .then(|| response.interact_pointer_pos())
        .flatten()
        .map(to_world);
    marks::scale_bar(&painter, rect, cam, visuals);
    if let Some((_, _, top)) = scene.map {
        marks::colour_bar(&painter, rect, top, visuals);
    }
    let head = scene
        .sim
        .map(|sim| draw_robot(&painter, sim, scene, posts, (cam, to, rect), visuals));
    fit_button(ui, camera, scene, rect);
    Shown {
        edited: edited.edit,
        clicked,
        moved,
        head,
        rect,
    }
}

/// Draws the probability map, if there is one.
fn draw_map(painter: &egui::Painter, scene: &Scene, to: impl Fn(DVec2) -> Pos2) {
    if let Some((texture, grid, _)) = scene.map {
        let size = DVec2::new(grid.nx as f64, grid.nz as f64) * grid.pixel;
        // Image row 0 is the largest z: the top of the screen.
        let corners = Rect::from_two_pos(to(grid.min), to(grid.min + size));
        painter.image(
            texture.id(),
            corners,
            Rect::from_min_max(Pos2::ZERO, Pos2::new(1.0, 1.0)),
            Color32::WHITE,
        );
    }
}

/// Draws the placement box's outline, if there is one.
fn draw_placement_box(painter: &egui::Painter, scene: &Scene, to: impl Fn(DVec2) -> Pos2) {
    if let Some(b) = scene.placement_box {
        let r = Rect::from_two_pos(to(b.min), to(b.min + b.size));
        painter.rect_stroke(
            r,
            0.0,
            Stroke::new(1.5, Color32::from_rgb(80, 200, 255)),
            egui::StrokeKind::Middle,
        );
    }
}

/// Draws `posts` to scale, each as its outline where it has one, ringing the `selected` one.
fn draw_posts(
    painter: &egui::Painter,
    (posts, outlines, selected): (&[Post], &[Outline], Option<usize>),
    (cam, to): (Camera, impl Fn(DVec2) -> Pos2),
    visuals: &egui::Visuals,
) {
    let post_colour = visuals.widgets.inactive.fg_stroke.color;
    for (k, post) in posts.iter().enumerate() {
        if let Some(Some(outline)) = outlines.get(k) {
            let points: Vec<Pos2> = outline.iter().map(|&v| to(post.centre + v)).collect();
            let ring = if selected == Some(k) {
                editing::ring(visuals)
            } else {
                Stroke::NONE
            };
            painter.add(Shape::convex_polygon(points, post_colour, ring));
            continue;
        }
        painter.circle_filled(to(post.centre), post.radius as f32 * cam.scale, post_colour);
        if selected == Some(k) {
            painter.circle_stroke(
                to(post.centre),
                post.radius as f32 * cam.scale + 3.0,
                editing::ring(visuals),
            );
        }
    }
}

/// Over posts that yield, drawn where they are: where each stood (a ring and a cross), the
/// path its centre took since, and its tether to where it stood. With `ghosts` (the posts'
/// outlines), each that moved is outlined where it is, for the editor draws posts where they
/// stood.
fn draw_yielding(
    painter: &egui::Painter,
    (sim, trails, ghosts): (&Simulation, &[PostTrail], Option<&[Outline]>),
    (cam, to): (Camera, impl Fn(DVec2) -> Pos2),
    visuals: &egui::Visuals,
) {
    let mark = Stroke::new(1.5, visuals.strong_text_color());
    // Bluish green (Okabe-Ito), apart from the head trail's orange.
    let path = Stroke::new(2.0, Color32::from_rgb(0, 158, 115));
    let gives = sim
        .config()
        .post_gives(sim.posts().len())
        .unwrap_or_default();
    for (p, trail) in trails {
        let (Some(stood), Some(now)) = (sim.post_anchors().get(*p), sim.posts().get(*p)) else {
            continue;
        };
        let at = to(stood.centre);
        painter.circle_stroke(at, stood.radius as f32 * cam.scale, mark);
        for d in [Vec2::new(4.0, 0.0), Vec2::new(0.0, 4.0)] {
            painter.line_segment([at - d, at + d], mark);
        }
        let line: Vec<Pos2> = trail.iter().map(|&q| to(q)).collect();
        painter.add(Shape::line(line, path));
        if gives
            .get(*p)
            .copied()
            .flatten()
            .is_some_and(|g| g.stiffness > 0.0)
        {
            painter.add(Shape::dashed_line(&[at, to(now.centre)], mark, 4.0, 3.0));
        }
        match ghosts.map(|g| g.get(*p)) {
            Some(Some(Some(outline))) => {
                let points = outline.iter().map(|&v| to(now.centre + v)).collect();
                painter.add(Shape::closed_line(points, path));
            }
            Some(_) => {
                painter.circle_stroke(to(now.centre), now.radius as f32 * cam.scale, path);
            }
            None => {}
        }
    }
}

/// Draws the particle model's path dashed, with a note of what it is, when there is one.
fn draw_model_path(
    painter: &egui::Painter,
    path: &[DVec2],
    to: impl Fn(DVec2) -> Pos2,
    rect: Rect,
) {
    if path.len() > 1 {
        let points: Vec<Pos2> = path.iter().map(|p| to(*p)).collect();
        let colour = Color32::from_rgb(60, 190, 120);
        painter.extend(Shape::dashed_line(
            &points,
            Stroke::new(2.0, colour),
            8.0,
            5.0,
        ));
        painter.text(
            rect.left_top() + Vec2::new(8.0, 8.0),
            egui::Align2::LEFT_TOP,
            "dashed: the particle model's head path",
            egui::FontId::proportional(13.0),
            colour,
        );
    }
}

/// Draws the head's trail.
fn draw_trail(painter: &egui::Painter, trail: &[DVec2], to: impl Fn(DVec2) -> Pos2) {
    // The head's trail, under the robot.
    if trail.len() > 1 {
        let points: Vec<Pos2> = trail.iter().map(|p| to(*p)).collect();
        painter.add(Shape::line(points, Stroke::new(1.5, HEAD)));
    }
}

/// Shows the *Fit view* button at the arena's top right; a click fits `camera` to `scene`.
fn fit_button(ui: &mut egui::Ui, camera: &mut Camera, scene: &Scene, rect: Rect) {
    // Over everything drawn; a click moves the camera on the next frame.
    let fit = Rect::from_min_size(
        rect.right_top() + Vec2::new(-84.0, 8.0),
        Vec2::new(76.0, 24.0),
    );
    if ui
        .put(fit, egui::Button::new("Fit view"))
        .on_hover_text("Look at everything there is: the posts, the robot, the map.")
        .clicked()
    {
        camera.fit_beside(rect, scene.bounds(), scene.key_strip());
        ui.ctx().request_repaint();
    }
}

/// Draws the robot of `sim`, the posts it touches and the head's contact timer; returns where
/// the head is on the screen.
fn draw_robot(
    painter: &egui::Painter,
    sim: &Simulation,
    scene: &Scene,
    posts: &[Post],
    (cam, to, area): (Camera, impl Fn(DVec2) -> Pos2 + Copy, Rect),
    visuals: &egui::Visuals,
) -> Pos2 {
    let place = |k: usize| {
        posts
            .get(k)
            .map(|p| (to(p.centre), p.radius as f32 * cam.scale))
    };
    robot::lit_posts(painter, sim, place, visuals);
    robot::draw(painter, sim, to, cam.scale, visuals);
    if scene.forces {
        robot::forces(painter, sim, to, visuals);
        let legend = painter.layout(
            format!(
                "Arrows: each segment's velocity (sky blue: where it goes in {:.0} s), the \
                 ground's force on it (vermillion: 1 N is {:.0} cm) and the force on the post \
                 (black).",
                robot::VELOCITY_ARROW_S,
                robot::FORCE_ARROW_M_PER_N * 100.0
            ),
            egui::FontId::proportional(13.0),
            visuals.strong_text_color(),
            (area.width() - 110.0).max(120.0),
        );
        painter.galley(
            area.left_top() + Vec2::new(8.0, 48.0),
            legend,
            visuals.strong_text_color(),
        );
    }
    let head = to(sim.head());
    if let Some(tau) = scene.head_contact {
        robot::contact_timer(
            painter,
            (head, area),
            tau,
            sim.config().gait.omega(),
            visuals,
        );
    }
    head
}

/// What the user did in the arena this frame.
pub struct Shown {
    /// The custom layout's obstacles after an edit.
    pub edited: Option<Vec<Obstacle>>,
    /// Where the arena was clicked (not editing), `(x, z)` in m.
    pub clicked: Option<DVec2>,
    /// Whether the user panned or zoomed.
    pub moved: bool,
    /// Where the robot's head was drawn, if there is a robot.
    pub head: Option<Pos2>,
    /// The arena's rectangle on the screen.
    pub rect: Rect,
}

/// The distance (m) from `p` to the polyline `path`.
pub fn distance_to_path(p: DVec2, path: &[DVec2]) -> f64 {
    path.windows(2)
        .map(|w| {
            let (a, b) = (w[0], w[1]);
            let ab = b - a;
            let t = ((p - a).dot(ab) / ab.length_squared().max(1e-18)).clamp(0.0, 1.0);
            p.distance(a + ab * t)
        })
        .fold(f64::INFINITY, f64::min)
}

/// The probability map as a texture's image.
pub struct MapImage {
    /// The map through the shared colour ramp, transparent where no trial passed.
    pub image: egui::ColorImage,
    /// The fraction of trials at the top of the colour scale.
    pub top: f64,
    /// Where the map is lit: the box round every pixel some head crossed.
    pub lit: Bounds,
}

/// `ensemble`'s probability map as an image, in one pass over its pixels.
pub fn map_image(ensemble: &sim::experiment::ensemble::Ensemble) -> MapImage {
    map_image_of(ensemble.grid, &ensemble.probability())
}

/// The probability map `p` over `g` as an image, in one pass over its pixels.
pub fn map_image_of(g: MapGrid, p: &[f64]) -> MapImage {
    let top = sim::experiment::ensemble::colour_scale_of(p);
    let mut pixels = Vec::with_capacity(g.nx * g.nz);
    // The lit pixels' lowest and highest columns and rows.
    let mut lit: Option<([usize; 2], [usize; 2])> = None;
    for j in (0..g.nz).rev() {
        for i in 0..g.nx {
            let v = p[j * g.nx + i];
            pixels.push(if v > 0.0 {
                lit = Some(match lit {
                    Some((lo, hi)) => ([lo[0].min(i), lo[1].min(j)], [hi[0].max(i), hi[1].max(j)]),
                    None => ([i, j], [i, j]),
                });
                let [r, gr, b] = sim::io::palette::ramp(v / top);
                Color32::from_rgb(r, gr, b)
            } else {
                Color32::TRANSPARENT
            });
        }
    }
    let mut bounds = Bounds::default();
    if let Some((lo, hi)) = lit {
        let corner = |[i, j]: [usize; 2]| g.min + DVec2::new(i as f64, j as f64) * g.pixel;
        bounds.add(corner(lo), 0.0);
        bounds.add(corner(hi) + DVec2::splat(g.pixel), 0.0);
    }
    MapImage {
        image: egui::ColorImage::new([g.nx, g.nz], pixels),
        top,
        lit: bounds,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn distance_to_a_path_is_to_its_nearest_piece() {
        let path = [DVec2::ZERO, DVec2::new(1.0, 0.0), DVec2::new(1.0, 1.0)];
        let close = |a: f64, b: f64| (a - b).abs() < 1e-12;
        assert!(close(distance_to_path(DVec2::new(0.5, 0.2), &path), 0.2));
        assert!(close(distance_to_path(DVec2::new(1.3, 0.5), &path), 0.3));
        // Past the ends, the distance is to the end point.
        assert!(close(distance_to_path(DVec2::new(-0.3, -0.4), &path), 0.5));
        assert!(distance_to_path(DVec2::ZERO, &path[..1]).is_infinite());
    }
}
