//! The remapping view (docs/particle-model.md): for a row, which single-post collision states a neighbouring
//! post replaced, and by what. The row's starts are tiled by whole pitches and coloured by the
//! post their head hit longest; each replaced single-post start is joined to the row start
//! that replaced it.

use crate::widgets::chart::{Chart, Export, Key, Table};
use egui::Color32;
use egui_plot::{Line, MarkerShape, PlotUi, Points};
use sim::experiment::ensemble::Ensemble;
use sim::experiment::trial::Setup;
use sim::glam::DVec2;
use sim::model::remap::{Report, TiledStart};
use sim::{PhysicsConfig, PostLayout};

/// The single post's start box, as on the arena.
const BOX: Color32 = Color32::from_rgb(80, 200, 255);
/// Post colours, counted from the post in front: -2, -1, 0, +1, +2.
const POSTS: [Color32; 5] = {
    use crate::widgets::colours::rgb;
    let s = sim::io::palette::okabe_ito::SERIES;
    [rgb(s[0]), rgb(s[1]), rgb(s[2]), rgb(s[3]), rgb(s[4])]
};

/// The view, with the report cached for the ensembles it was made from.
#[derive(Default)]
pub struct RemapView {
    cached: Option<((usize, usize), Report)>,
}

/// Whether two set-ups differ only in their posts.
pub fn same_gait(a: &PhysicsConfig, b: &PhysicsConfig) -> bool {
    (&a.robot, &a.gait, &a.medium, &a.integrator) == (&b.robot, &b.gait, &b.medium, &b.integrator)
        && a.post_friction == b.post_friction
}

/// A point in cm, for the chart.
fn cm(p: DVec2) -> [f64; 2] {
    [p.x * 100.0, p.y * 100.0]
}

impl RemapView {
    /// Shows the remapping of the row ensemble `row` onto the single-post `single`.
    pub fn ui(
        &mut self,
        ui: &mut egui::Ui,
        single: (&Setup, &Ensemble),
        row: (&Setup, &Ensemble),
        exports: &mut Vec<Export>,
    ) {
        let PostLayout::Row { gap, radius, .. } = row.0.physics.posts else {
            ui.label("Run a row of posts to remap it onto the single post.");
            return;
        };
        let pitch = gap + 2.0 * radius;
        self.refresh(single, row, pitch);
        let Some((_, report)) = &self.cached else {
            return;
        };
        summary(ui, report, single.1, pitch);
        remap_chart(ui, report, single.0, pitch, exports);
        ui.weak("Starts advance upward, toward the posts.");
    }

    /// Remakes the report unless it was made from ensembles of the same sizes.
    fn refresh(&mut self, single: (&Setup, &Ensemble), row: (&Setup, &Ensemble), pitch: f64) {
        let key = (single.1.len(), row.1.len());
        if self.cached.as_ref().is_none_or(|(k, _)| *k != key) {
            let report = sim::model::remap::report(
                &row.1.trials,
                &single.1.trials,
                &row.0.physics.posts.posts(),
                pitch,
                single.0.placement_box.size.x,
                row.0.physics.gait.omega(),
            );
            self.cached = Some((key, report));
        }
    }
}

/// Says how the row is tiled, how many single-post head collisions were replaced, and the
/// fit of row collisions against single-post ones.
fn summary(ui: &mut egui::Ui, report: &Report, single: &Ensemble, pitch: f64) {
    ui.label(format!(
        "A row is periodic, every d + 2r = {:.1} cm. Its starts are repeated by whole \
         pitches to cover the single post's box, and each is coloured by the post its head \
         hit longest. A single-post start whose nearest row start hit a neighbouring post \
         was replaced: squares, joined to their replacement.",
        pitch * 100.0
    ));
    let head_trials = single
        .used()
        .filter(|t| t.interaction == sim::experiment::trial::Interaction::Head)
        .count();
    ui.label(format!(
        "{} of {head_trials} single-post head collisions replaced; {} of those last longer.",
        report.replaced, report.replaced_longer
    ));
    if let Some(fit) = &report.identity_fit {
        ui.label(format!(
            "Row collisions against the nearest single-post state: omega tau_multi = \
             {:.2} omega tau_single + {:.2} (r = {:.2}, {} states): each row collision is \
             still a one-post collision.",
            fit.slope, fit.intercept, fit.r, fit.n
        ));
    }
}

/// The chart of the tiled row starts inside the single post's box (widened by half a pitch),
/// with the replaced single-post starts joined to their replacements.
fn remap_chart(
    ui: &mut egui::Ui,
    report: &Report,
    single: &Setup,
    pitch: f64,
    exports: &mut Vec<Export>,
) {
    let centre = single.placement_box.min + single.placement_box.size / 2.0;
    let half = single.placement_box.size / 2.0 + DVec2::new(pitch / 2.0, 0.0);
    let inside = |p: DVec2| (p - centre).abs().cmple(half).all();
    let tiled: Vec<_> = report.tiled.iter().filter(|t| inside(t.start)).collect();
    let outline = ui.visuals().strong_text_color();
    let width = ui.available_width().clamp(240.0, 520.0);
    let aspect = (half.y / half.x) as f32;
    let mut keys = vec![Key::solid("the single post's start box", BOX)];
    keys.extend(POST_NAMES.iter().zip(POSTS).map(|(n, c)| Key::solid(*n, c)));
    keys.extend(OTHERS.iter().map(|(n, c)| Key::solid(*n, *c)));
    keys.push(Key::solid(
        "replaced single-post start (square), joined to its replacement",
        outline,
    ));
    Chart::new("remapping", "x (cm)", "z (cm)")
        .height(width * aspect.clamp(0.5, 1.0))
        .keys(keys)
        .show(
            ui,
            exports,
            || tiled_table(&tiled),
            |plot| plot.data_aspect(1.0),
            |plot| {
                start_box(plot, single);
                tiled_points(plot, &tiled);
                replaced_points(plot, report, outline);
            },
        );
}

/// The tiled row starts, for the CSV.
fn tiled_table(tiled: &[&TiledStart]) -> Table {
    let mut table = Table::new(&[
        "trial",
        "x_cm",
        "z_cm",
        "shift_pitches",
        "post",
        "tau_max_s",
    ]);
    for t in tiled {
        let [x, z] = cm(t.start);
        let post = t.post.map_or(f64::NAN, f64::from);
        table.row(&[t.index as f64, x, z, f64::from(t.shift), post, t.tau_max]);
    }
    table
}

/// Draws the single post's start box.
fn start_box(plot: &mut PlotUi<'_>, single: &Setup) {
    let b = single.placement_box;
    let [x0, z0] = cm(b.min);
    let [x1, z1] = cm(b.min + b.size);
    plot.line(
        Line::new(
            "the single post's start box",
            vec![[x0, z0], [x1, z0], [x1, z1], [x0, z1], [x0, z0]],
        )
        .allow_hover(false)
        .color(BOX)
        .width(1.5),
    );
}

/// The posts of the row a start's head can hit longest, each drawn in its colour of `POSTS`.
const POST_NAMES: [&str; 5] = ["post -2", "post -1", "post in front", "post +1", "post +2"];
/// The other starts: their head hit a post further out, or none.
const OTHERS: [(&str, Color32); 2] = [
    ("posts further out", Color32::from_rgb(140, 86, 75)),
    ("no head collision", Color32::from_gray(150)),
];

/// Draws the tiled row starts, coloured by the post their head hit longest.
fn tiled_points(plot: &mut PlotUi<'_>, tiled: &[&TiledStart]) {
    for (k, name) in POST_NAMES.iter().enumerate() {
        let at: Vec<[f64; 2]> = tiled
            .iter()
            .filter(|t| t.post == Some(k as i32 - 2))
            .map(|t| cm(t.start))
            .collect();
        plot.points(Points::new(*name, at).color(POSTS[k]).radius(2.5));
    }
    let (beyond, none): (Vec<&TiledStart>, Vec<&TiledStart>) = tiled
        .iter()
        .filter(|t| t.post.is_none_or(|k| !(-2..=2).contains(&k)))
        .partition(|t| t.post.is_some());
    for ((name, colour), group) in OTHERS.into_iter().zip([beyond, none]) {
        let at: Vec<[f64; 2]> = group.iter().map(|t| cm(t.start)).collect();
        plot.points(Points::new(name, at).color(colour).radius(2.5));
    }
}

/// Draws the replaced single-post starts as squares, each joined to the row start that
/// replaced it.
fn replaced_points(plot: &mut PlotUi<'_>, report: &Report, outline: Color32) {
    let replaced: Vec<_> = report.remapped.iter().filter(|r| r.replaced).collect();
    for (n, r) in replaced.iter().enumerate() {
        plot.line(
            // Unnamed: the key's entry for the squares says what the line is.
            Line::new("", vec![cm(r.start), cm(r.nearest.start)])
                .allow_hover(false)
                .color(outline)
                .id(("replaced by", n)),
        );
    }
    let at: Vec<[f64; 2]> = replaced.iter().map(|r| cm(r.start)).collect();
    plot.points(
        Points::new("replaced single-post start, joined to its replacement", at)
            .shape(MarkerShape::Square)
            .color(outline)
            .radius(3.5),
    );
}
