//! The arena in the middle: the ensemble's map, trail and replay, and the live robot whenever
//! no other trial is drawn, with the particle model's path. A click on a replayed or
//! page-stepped trial's trail asks to replay it, and custom posts are edited here while no
//! ensemble holds them.

use super::command::Command;
use super::runs::Runs;
use crate::arena::{self, Bounds, Camera, Scene};
use crate::live::LiveRun;
use crate::live::ensemble::LiveEnsemble;
use crate::live::field::LiveField;
use crate::setup::post_editor::PostEditor;
use crate::views::states::StatesView;
use sim::glam::DVec2;

/// The probability map's texture, made again only when the ensemble has changed.
#[derive(Default)]
pub(super) struct Map {
    texture: Option<egui::TextureHandle>,
    /// The fraction of trials at the top of the map's colour scale.
    top: f64,
    /// Where the map is lit.
    lit: Bounds,
    /// The ensemble (its serial number) and its revision the texture shows.
    shows: Option<(u64, u64)>,
}

impl Map {
    /// Brings the texture up to date with the ensemble in `runs`, and drops it when there is
    /// none.
    pub fn refresh(&mut self, ctx: &egui::Context, runs: &Runs) {
        let revision = match (&runs.ensemble, &runs.field) {
            (_, Some(field)) => field.revision,
            (Some(run), None) => run.revision,
            (None, None) => {
                *self = Self::default();
                return;
            }
        };
        let now = (runs.serial, revision);
        if self.shows == Some(now) && self.texture.is_some() {
            return;
        }
        self.shows = Some(now);
        let arena::MapImage { image, top, lit } = match (&runs.field, &runs.ensemble) {
            (Some(field), _) => {
                let e = field.ensemble();
                arena::map_image_of(e.grid, &e.probability())
            }
            (None, Some(run)) => arena::map_image(run.ensemble()),
            (None, None) => return,
        };
        self.top = top;
        self.lit = lit;
        match &mut self.texture {
            Some(texture) => texture.set(image, egui::TextureOptions::NEAREST),
            None => {
                self.texture =
                    Some(ctx.load_texture("probability map", image, egui::TextureOptions::NEAREST));
            }
        }
    }
}

/// The arena, over the lab as it is this frame.
pub(super) struct Arena<'a> {
    /// What runs.
    pub runs: &'a Runs,
    /// The map of the ensemble.
    pub map: &'a Map,
    /// The next ensemble's set-up (the live run's physics).
    pub config: &'a sim::Config,
    /// Where the arena looks; dragging and scrolling move it.
    pub camera: &'a mut Camera,
    /// The particle model, for its path.
    pub states: &'a mut StatesView,
    /// The post editor (custom posts).
    pub editor: &'a mut PostEditor,
    /// Whether the camera follows the ensemble's map.
    pub follow: &'a mut Follow,
    /// Whether the forces overlay is on.
    pub forces: &'a bool,
}

/// The camera follows each new ensemble's map as it grows, until the user pans or zooms.
#[derive(Default)]
pub(super) struct Follow {
    /// The ensemble (its serial number) last followed.
    serial: Option<u64>,
    /// Whether the camera still follows it.
    on: bool,
    /// Whether to fit the camera to the live run once, on its next frame.
    fit: bool,
}

impl Follow {
    /// Follows the run `serial` from its start, unless it is the one already followed.
    fn start(&mut self, serial: u64) {
        if self.serial != Some(serial) {
            *self = Self {
                serial: Some(serial),
                on: true,
                fit: false,
            };
        }
    }

    /// Fits the camera to the next frame's live run, or follows the next ensemble from its
    /// start (a Learn step's set-up asks for this).
    pub fn fit_next(&mut self) {
        *self = Self {
            serial: None,
            on: false,
            fit: true,
        };
    }
}

/// A head path, as stored (`f32`, m), in the arena's points.
fn trail_of(path: &[[f32; 2]]) -> Vec<DVec2> {
    path.iter()
        .map(|p| DVec2::new(p[0].into(), p[1].into()))
        .collect()
}

/// What the arena reports back to the lab.
pub(super) struct Seen {
    /// Where the robot's head is on the screen, if one is drawn.
    pub head: Option<egui::Pos2>,
    /// The arena's rectangle.
    pub rect: egui::Rect,
    /// How many points of the particle model's path were drawn.
    pub model_path: usize,
}

impl Seen {
    /// What the arena drew, as the lab is told it, with `model_path` points of the model's
    /// path.
    fn of(arena: &arena::Shown, model_path: usize) -> Self {
        Self {
            head: arena.head,
            rect: arena.rect,
            model_path,
        }
    }
}

impl Arena<'_> {
    /// Draws the arena filling `ui`.
    pub fn show(self, ui: &mut egui::Ui, commands: &mut Vec<Command>) -> Option<Seen> {
        let runs = self.runs;
        // A fit asked for is for this frame's live run, or for nothing.
        let fit = std::mem::take(&mut self.follow.fit);
        if let Some(field) = &runs.field {
            return Some(self.field(ui, field));
        }
        if let Some(run) = &runs.ensemble {
            return Some(self.ensemble(ui, run, commands));
        }
        runs.live
            .as_ref()
            .map(|run| self.live(ui, (run, fit), commands))
    }

    /// Draws the field run: its robot, which the camera follows, over the field and its map
    /// (or over the single post of its reference trials).
    fn field(self, ui: &mut egui::Ui, field: &LiveField) -> Seen {
        let Self {
            runs,
            map,
            camera,
            follow,
            forces,
            ..
        } = self;
        let posts = crate::setup::posts_cache::posts(&field.setup().setup.physics.posts);
        // The field's trial being run here, or else (while workers run them, or once they are
        // done) the live robot.
        let current = field.current();
        let live = runs
            .live
            .as_ref()
            .filter(|_| field.finished() || field.job().is_some());
        let field_trail = current.map(|(_, p)| trail_of(p)).unwrap_or_default();
        let (sim, trail) = match (current, live) {
            (_, Some(l)) => (Some(l.sim()), l.trail()),
            (Some((s, _)), None) => (Some(s), &field_trail[..]),
            (None, None) => (None, &[][..]),
        };
        // The camera follows the robot, keeping its zoom, until the user pans or zooms.
        follow.start(runs.serial);
        // The head is kept in the middle of what the Field window, over the arena's right,
        // leaves.
        if let (true, Some(sim)) = (follow.on, sim) {
            let beside = crate::views::field::WINDOW_WIDTH.min(ui.available_width() / 2.0);
            let shift = f64::from(beside / 2.0 / camera.scale);
            camera.centre = [sim.head().x + shift, sim.head().y];
        }
        let reference = field.in_reference();
        let single = [sim::Post {
            centre: DVec2::ZERO,
            radius: posts.first().map_or(sim::POST_RADIUS, |p| p.radius),
        }];
        let scene = Scene {
            posts: if reference { &single } else { &posts },
            // A field's posts are discs.
            outlines: &[],
            sim,
            trail,
            post_trails: &[],
            model_path: &[],
            map: map
                .texture
                .as_ref()
                .filter(|_| !reference)
                .map(|m| (m, field.ensemble().grid, map.top)),
            lit: map.lit,
            placement_box: (!reference).then_some(field.setup().start_box),
            head_contact: live.and_then(LiveRun::head_contact),
            follow: false,
            forces: *forces,
        };
        let arena = arena::show(ui, camera, &scene, None);
        follow.on &= !arena.moved;
        Seen::of(&arena, 0)
    }

    /// Draws the ensemble: its map, and the trial replayed or being run with its trail and
    /// the model's path, or else the live robot; a click on a trial's trail asks to replay
    /// it.
    fn ensemble(self, ui: &mut egui::Ui, run: &LiveEnsemble, commands: &mut Vec<Command>) -> Seen {
        let Self {
            runs,
            map,
            camera,
            states,
            follow,
            forces,
            ..
        } = self;
        follow.start(runs.serial);
        // A replayed trial, or the trial being stepped here, or else the live robot: while
        // the workers run the trials, or once they are done (never between two trials
        // stepped here).
        let shown = runs.replay.as_ref().map(|r| &r.run).or(run.current());
        let live_shown = shown.is_none() && (run.job().is_some() || run.finished());
        let live = runs.live.as_ref().filter(|_| live_shown);
        let trial_path = shown.map(|t| trail_of(t.path()));
        let posts = crate::setup::posts_cache::posts(&run.setup().physics.posts);
        let outlines = crate::setup::posts_cache::outlines(&run.setup().physics.posts);
        let model_path = match (shown, live) {
            (Some(t), _) => states.predicted_path(&run.setup().physics, t.start(), &posts),
            (None, Some(l)) => {
                states.predicted_path(l.sim().config(), l.start(), l.sim().post_anchors())
            }
            (None, None) => None,
        }
        .unwrap_or_default();
        let scene = Scene {
            posts: &posts,
            outlines: &outlines,
            sim: shown.and_then(|t| t.sim()).or(live.map(LiveRun::sim)),
            trail: trial_path
                .as_deref()
                .or(live.map(LiveRun::trail))
                .unwrap_or_default(),
            post_trails: live.map(LiveRun::post_trails).unwrap_or_default(),
            model_path,
            map: map
                .texture
                .as_ref()
                .map(|m| (m, run.ensemble().grid, map.top)),
            lit: map.lit,
            placement_box: Some(run.setup().placement_box),
            head_contact: live.and_then(LiveRun::head_contact),
            follow: follow.on,
            forces: *forces,
        };
        let arena = arena::show(ui, camera, &scene, None);
        follow.on &= !arena.moved;
        // A click on a trial's trail (within 6 pixels) picks it.
        let reach = 6.0 / f64::from(camera.scale);
        if let (Some(p), Some(trial), Some(path)) = (arena.clicked, shown, &trial_path)
            && arena::distance_to_path(p, path) < reach
            && runs
                .replay
                .as_ref()
                .is_none_or(|r| r.index != trial.index())
        {
            commands.push(Command::Replay(trial.index()));
        }
        Seen::of(&arena, scene.model_path.len())
    }

    /// Draws the live run with the model's path; custom posts are edited here.
    fn live(
        self,
        ui: &mut egui::Ui,
        (run, fit): (&LiveRun, bool),
        commands: &mut Vec<Command>,
    ) -> Seen {
        let Self {
            config,
            camera,
            states,
            editor,
            forces,
            ..
        } = self;
        let outlines = crate::setup::posts_cache::outlines(&run.sim().config().posts);
        let model_path = states
            .predicted_path(run.sim().config(), run.start(), run.sim().post_anchors())
            .unwrap_or_default();
        // Asked to fit: the whole of the run's way, not only where the robot is now.
        if fit {
            let mut reach = Bounds::default();
            for corner in run.reach() {
                reach.add(corner, 0.0);
            }
            camera.fit_beside(ui.available_rect_before_wrap(), reach, 0.0);
        }
        // Where the posts stood: the editor's, and where the arena draws posts that do not
        // yield (it draws those that do where the run has them).
        let scene = Scene {
            posts: run.sim().post_anchors(),
            outlines: &outlines,
            sim: Some(run.sim()),
            trail: run.trail(),
            post_trails: run.post_trails(),
            model_path,
            map: None,
            lit: Bounds::default(),
            placement_box: None,
            head_contact: run.head_contact(),
            follow: false,
            forces: *forces,
        };
        // A custom layout is edited in the arena while no ensemble holds it.
        let custom = matches!(
            config.physics.posts,
            sim::PostLayout::Custom { .. } | sim::PostLayout::Obstacles { .. }
        );
        let obstacles = if custom {
            config.physics.posts.obstacles()
        } else {
            Vec::new()
        };
        let editor = custom.then_some((editor, &obstacles[..]));
        let arena = arena::show(ui, camera, &scene, editor);
        let seen = Seen::of(&arena, scene.model_path.len());
        if let Some(obstacles) = arena.edited {
            let mut physics = config.physics.clone();
            physics.posts = crate::setup::post_editor::layout_of(obstacles);
            commands.push(Command::SetPhysics(physics));
        }
        seen
    }
}
