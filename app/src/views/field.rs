//! The field run's window: the heading's spread against distance travelled as it builds,
//! beside the dilute-limit prediction from single-post scattering, and the trials' outcomes.

use crate::live::field::{FieldFigures, LiveField, REFERENCE_TRIALS};
use crate::widgets::chart::{Chart, Export, Key, Table};
use egui_plot::{Line, LineStyle, Points};
use sim::io::palette::okabe_ito;

/// The simulated spread's colour.
const SIMULATED: egui::Color32 = {
    let [r, g, b] = okabe_ito::BLUE;
    egui::Color32::from_rgb(r, g, b)
};
/// The prediction's colour.
const PREDICTED: egui::Color32 = {
    let [r, g, b] = okabe_ito::VERMILLION;
    egui::Color32::from_rgb(r, g, b)
};

/// How wide the field window opens (with its margin), points.
pub const WINDOW_WIDTH: f32 = 392.0;

/// Shows the field window over the lab, `next` being the trials the set-up now asks for;
/// charts' exports go to `exports`.
pub fn window(ctx: &egui::Context, (field, next): (&LiveField, u64), exports: &mut Vec<Export>) {
    let area = crate::widgets::noted::window_area(ctx);
    egui::Window::new("Field")
        .pivot(egui::Align2::RIGHT_TOP)
        .default_pos(egui::Align2::RIGHT_TOP.pos_in_rect(&area) + egui::vec2(-12.0, 12.0))
        .default_width((WINDOW_WIDTH - 12.0).min(area.width() - 24.0).max(200.0))
        // No taller than the arena less its margins (what does not fit scrolls), but never so
        // short that the scroll bar has no room.
        .default_height(520.0f32.min(area.height() - 24.0).max(320.0))
        .max_height((area.height() - 24.0).max(320.0))
        .vscroll(true)
        .show(ctx, |ui| ui_of(ui, (field, next), exports));
}

/// The field run's progress bar and where its trials run (in `workers` background workers,
/// or on the page's thread), under the run button.
pub fn progress(ui: &mut egui::Ui, field: &LiveField, workers: Option<usize>) {
    let f = field.figures();
    let total = field.total();
    if f.reference_done < REFERENCE_TRIALS {
        ui.add(
            egui::ProgressBar::new(f.reference_done as f32 / REFERENCE_TRIALS as f32).text(
                format!(
                    "single post first: {}/{REFERENCE_TRIALS} trials",
                    f.reference_done
                ),
            ),
        );
    } else {
        crate::widgets::progress::trials_bar(ui, (f.done, total), f.rate, ("field trials", 2));
    }
    ui.weak(match workers {
        Some(1) => "Running in 1 background worker.".to_owned(),
        Some(n) => format!("Running in {n} background workers."),
        None => "Running on the page's own thread, a few milliseconds each frame.".to_owned(),
    });
    ui.weak(
        "Map: the fraction of trials whose head crossed each pixel of the field, dark purple \
         (few) to pale yellow (most).",
    );
}

fn ui_of(ui: &mut egui::Ui, (field, next): (&LiveField, u64), exports: &mut Vec<Export>) {
    header(ui, field, next);
    spread_chart(ui, field, exports);
    figures(ui, field.figures());
}

/// The field's density and how many of its trials are done (and whether the set-up's count
/// is for the next run), and the reference's progress while it runs.
fn header(ui: &mut egui::Ui, field: &LiveField, next: u64) {
    let (f, setup) = (field.figures(), field.setup());
    ui.label(format!(
        "{:.1} posts per m², area fraction {:.3}: {} trials of {}.{}",
        setup.density,
        setup.area_fraction,
        f.done,
        field.total(),
        if next == field.total() {
            String::new()
        } else {
            format!(" The set-up's {next} trials are for the next run.")
        }
    ));
    if f.reference_done < REFERENCE_TRIALS {
        ui.label(format!(
            "First, {REFERENCE_TRIALS} trials at one post of the same gait, for the prediction: \
             {} done.",
            f.reference_done
        ));
    }
}

/// The chart of the mean squared heading against distance, beside the prediction's line.
fn spread_chart(ui: &mut egui::Ui, field: &LiveField, exports: &mut Vec<Export>) {
    let f = field.figures();
    let prediction = field.prediction_line();
    Chart::new(
        "heading_spread",
        "distance travelled s (m)",
        "<theta^2> (rad^2)",
    )
    .height(180.0)
    .keys(vec![
        Key::solid("simulated", SIMULATED),
        Key::dashed("dilute prediction n w <theta^2>", PREDICTED),
    ])
    .hint(
        "Mean squared heading against distance; its slope is the spread per metre. Points \
         stop where fewer than half the trials are still in the field.",
    )
    .show(
        ui,
        exports,
        || {
            let mut table = Table::new(&["s_m", "mean_theta_squared_rad2", "predicted_rad2"]);
            for (k, p) in f.spread.iter().enumerate() {
                let predicted = prediction.get(k).map_or(f64::NAN, |q| q[1]);
                table.row(&[p[0], p[1], predicted]);
            }
            table
        },
        |plot| {
            // Axes that make sense before the first point is in; as many decimals as the
            // marks' spacing needs, so that no two read alike.
            plot.include_x(0.0)
                .include_x(1.0)
                .include_y(0.0)
                .include_y(0.05)
                .y_axis_formatter(|mark, _| {
                    let decimals = (-mark.step_size.log10()).ceil().max(0.0) as usize;
                    format!("{:.*}", decimals, mark.value)
                })
        },
        |plot| {
            if !prediction.is_empty() {
                plot.line(
                    Line::new("dilute prediction n w <theta^2>", prediction.clone())
                        .color(PREDICTED)
                        .style(LineStyle::dashed_dense())
                        .width(1.5),
                );
            }
            plot.points(
                Points::new("simulated", f.spread.clone())
                    .color(SIMULATED)
                    .radius(2.5),
            );
        },
    );
}

/// The spread per metre beside the prediction, the outcomes, the collisions per metre and
/// what the prediction assumes.
fn figures(ui: &mut egui::Ui, f: &FieldFigures) {
    match (f.spread_rate, f.prediction) {
        (Some(rate), Some(p)) => {
            ui.label(format!(
                "Spread per metre: {rate:.4} rad²/m simulated, {:.4} [{:.4}, {:.4}] predicted.",
                p.value, p.low, p.high
            ));
        }
        (Some(rate), None) => {
            ui.label(format!("Spread per metre: {rate:.4} rad²/m simulated."));
        }
        _ => {}
    }
    let [crossed, trapped, sideways, other] = f.outcomes;
    ui.label(format!(
        "crossed {crossed}, trapped {trapped}, out the side {sideways}, timed out or failed \
         {other}: {} in all",
        crossed + trapped + sideways + other
    ));
    if let Some(rate) = f.collision_rate {
        ui.label(format!("{rate:.2} head collisions per metre in the field"));
    }
    ui.weak(
        "Far apart, each post turns the robot independently, so the heading random-walks: its \
         variance grows by n w <theta^2> per metre, with n posts per m², w a post's reach and \
         <theta^2> its mean squared turn, both from the single post. Dense fields correlate \
         the collisions and trap the robot.",
    );
}
