//! The *Design* window's two plots: the search's curve (each generation's best and median
//! candidate and the mean it drew them around, on that generation's trials), and the layout
//! (the region, the diffuser, the posts, and once verified the map of the design's head paths
//! on fresh trials).

use crate::live::design::{Generation, LiveDesign};
use crate::widgets::chart::{Chart, Export, Key, Table};
use egui::Color32;
use egui_plot::{Line, PlotImage, PlotPoint, Points, Polygon};
use sim::experiment::ensemble::MapGrid;
use sim::world::Post;

const BEST: Color32 = Color32::from_rgb(0x1f, 0x77, 0xb4);
const MEDIAN: Color32 = Color32::from_rgb(0x99, 0x99, 0x99);
const MEAN: Color32 = Color32::from_rgb(0xd6, 0x27, 0x28);
const REGION: Color32 = Color32::from_rgb(0x2c, 0xa0, 0x2c);

/// Which of a generation's figures a series draws.
type Pick = fn(&Generation) -> f64;

/// The curve of the search's scores, one point a generation.
pub fn curve(ui: &mut egui::Ui, live: &LiveDesign, exports: &mut Vec<Export>) {
    let history = live.history();
    if history.is_empty() {
        return;
    }
    let y = format!("score ({}, lower better)", live.objective().unit());
    let series = |pick: Pick| -> Vec<[f64; 2]> {
        history
            .iter()
            .enumerate()
            .map(|(g, h)| [g as f64 + 1.0, pick(h)])
            .collect()
    };
    let keys = vec![
        Key::solid("best candidate", BEST),
        Key::solid("median candidate", MEDIAN),
        Key::solid("the generation's mean", MEAN),
    ];
    Chart::new("design_curve", "generation", &y)
        .height(150.0)
        .keys(keys)
        .show(
            ui,
            exports,
            || {
                let mut table = Table::new(&["generation", "best", "median", "mean"]);
                for (g, h) in history.iter().enumerate() {
                    table.row(&[g as f64 + 1.0, h.best, h.median, h.mean]);
                }
                table
            },
            |plot| {
                plot.include_x(0.5)
                    .include_x(live.generations() as f64 + 0.5)
            },
            |plot| {
                let picks: [(&str, Color32, Pick); 3] = [
                    ("best candidate", BEST, |h| h.best),
                    ("median candidate", MEDIAN, |h| h.median),
                    ("the generation's mean", MEAN, |h| h.mean),
                ];
                for (name, colour, pick) in picks {
                    let points = series(pick);
                    plot.line(Line::new(name, points.clone()).color(colour).width(1.5));
                    plot.points(Points::new(name, points).color(colour).radius(3.0));
                }
            },
        );
}

/// A post's outline, in cm.
fn outline(post: &Post) -> Vec<[f64; 2]> {
    (0..24)
        .map(|k| {
            let a = std::f64::consts::TAU * f64::from(k) / 24.0;
            let p = post.centre + post.radius * sim::glam::DVec2::new(a.cos(), a.sin());
            [p.x * 100.0, p.y * 100.0]
        })
        .collect()
}

/// The layout shown ([`LiveDesign::shown_posts`]: the kept one, or the last generation's
/// best) in its region, the diffuser in front, and `map` (the design's fresh-trial map over the
/// default [`MapGrid`]) under them.
pub fn layout_plot(ui: &mut egui::Ui, live: &LiveDesign, map: Option<egui::TextureId>) {
    let design = live.design();
    let region = design.space.region;
    let posts = live.shown_posts();
    ui.weak(if map.is_some() {
        "The layout kept, and where its robots' heads went on the fresh trials (they come \
         from below)."
    } else {
        "The last generation's best layout in its region (green); the robots come from below."
    });
    let (lo, hi) = (region.min * 100.0, region.max * 100.0);
    let ink = ui.visuals().strong_text_color();
    // The region, the beam's starts before it and the exits after it; a region of another
    // size is another plot, with its own bounds.
    let id = ("design layout", lo.x.to_bits(), hi.y.to_bits());
    egui_plot::Plot::new(id)
        .height(240.0)
        .data_aspect(1.0)
        .x_axis_label("x (cm)")
        .y_axis_label("z (cm)")
        .allow_scroll(false)
        .default_x_bounds(lo.x - 25.0, hi.x + 25.0)
        .default_y_bounds(lo.y - 45.0, hi.y + 60.0)
        .show(ui, |plot| {
            if let Some(texture) = map {
                let g = MapGrid::default();
                let size = [g.nx as f64 * g.pixel * 100.0, g.nz as f64 * g.pixel * 100.0];
                let centre = PlotPoint::new(
                    g.min.x * 100.0 + size[0] / 2.0,
                    g.min.y * 100.0 + size[1] / 2.0,
                );
                plot.image(PlotImage::new(
                    "map",
                    texture,
                    centre,
                    egui::vec2(size[0] as f32, size[1] as f32),
                ));
            }
            plot.line(
                Line::new(
                    "region",
                    vec![
                        [lo.x, lo.y],
                        [hi.x, lo.y],
                        [hi.x, hi.y],
                        [lo.x, hi.y],
                        [lo.x, lo.y],
                    ],
                )
                .color(REGION),
            );
            for (post, name) in design
                .diffuser
                .iter()
                .map(|p| (p, "diffuser"))
                .chain(posts.iter().map(|p| (p, "post")))
            {
                plot.polygon(
                    Polygon::new(name, outline(post))
                        .fill_color(ink.gamma_multiply(0.6))
                        .stroke(egui::Stroke::new(1.0, ink)),
                );
            }
        });
}
