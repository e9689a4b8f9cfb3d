//! The lab's charts, drawn with `egui_plot`: hovering reads the point or bin nearest the
//! pointer, dragging pans, Ctrl+scroll or a pinch zooms, a right-drag zooms to a box and a
//! double-click resets. Every chart has axis labels with units, a key above it (never over
//! its data) when it draws more than one thing, and a row under it that saves the chart as
//! drawn (PNG) and its numbers (CSV).

use egui::Color32;
use egui_plot::{HoverPosition, Plot, PlotResponse, PlotUi, log_grid_spacer};

/// A file a chart asked to save: the lab carries it out after the frame.
#[derive(Clone, Debug, PartialEq)]
pub enum Export {
    /// `rect` (points) of the viewport as drawn, as the PNG file `name`.
    Png {
        /// The file's name.
        name: String,
        /// The chart's rectangle.
        rect: egui::Rect,
    },
    /// The chart's numbers as the CSV file `name`.
    Csv {
        /// The file's name.
        name: String,
        /// The file's text.
        text: String,
    },
}

/// What a bar of a bar chart reads when hovered.
pub type BarReading = dyn Fn(&egui_plot::Bar, &egui_plot::BarChart) -> String;

/// A chart's numbers: a header and rows of the same length.
pub struct Table {
    text: String,
}

impl Table {
    /// A table with these columns (names with their units, e.g. `theta_deg`).
    pub fn new(columns: &[&str]) -> Self {
        let mut text = columns.join(",");
        text.push('\n');
        Self { text }
    }

    /// Adds a row.
    pub fn row(&mut self, values: &[f64]) {
        let cells: Vec<String> = values.iter().map(f64::to_string).collect();
        self.text.push_str(&cells.join(","));
        self.text.push('\n');
    }

    /// The CSV text.
    pub fn finish(self) -> String {
        self.text
    }
}

/// One entry of a chart's key: what is drawn in a colour, and whether as a dashed line.
pub struct Key {
    /// What it is.
    pub name: String,
    /// Its colour.
    pub colour: Color32,
    /// Drawn dashed.
    pub dashed: bool,
}

impl Key {
    /// `name`, drawn solid in `colour`.
    pub fn solid(name: impl Into<String>, colour: Color32) -> Self {
        Self {
            name: name.into(),
            colour,
            dashed: false,
        }
    }

    /// `name`, drawn dashed in `colour`.
    pub fn dashed(name: impl Into<String>, colour: Color32) -> Self {
        Self {
            dashed: true,
            ..Self::solid(name, colour)
        }
    }
}

/// Shows `keys` in a row that wraps: a swatch of each colour, then its name.
pub fn key_row(ui: &mut egui::Ui, keys: &[Key]) {
    ui.horizontal_wrapped(|ui| {
        for key in keys {
            let (rect, _) = ui.allocate_exact_size(egui::vec2(16.0, 10.0), egui::Sense::hover());
            let painter = ui.painter();
            if key.dashed {
                let y = rect.center().y;
                let stroke = egui::Stroke::new(2.0, key.colour);
                for k in 0..3 {
                    let x = rect.left() + 6.0 * k as f32;
                    painter.line_segment([egui::pos2(x, y), egui::pos2(x + 4.0, y)], stroke);
                }
            } else {
                painter.rect_filled(rect.shrink2(egui::vec2(0.0, 1.0)), 2.0, key.colour);
            }
            ui.label(egui::RichText::new(&key.name).small());
            ui.add_space(6.0);
        }
    });
}

/// The reading of the point nearest the pointer: its series, then each axis's value (the
/// axes' labels give the units). Away from every point, nothing.
fn point_reading(x: &str, y: &str, at: &HoverPosition<'_>) -> Option<String> {
    let (series, position, _) = nearest(at)?;
    Some(format!(
        "{series}\n{x} = {}\n{y} = {}",
        readable(position.x),
        readable(position.y)
    ))
}

/// The point a hover is near: its series' name, where it is, and its index in the series.
/// Away from every point, none.
pub fn nearest<'a>(at: &HoverPosition<'a>) -> Option<(&'a str, egui_plot::PlotPoint, usize)> {
    match *at {
        HoverPosition::NearDataPoint {
            plot_name,
            position,
            index,
        } => Some((plot_name, position, index)),
        HoverPosition::Elsewhere { .. } => None,
    }
}

/// `value` to at least three significant figures (at most six decimals).
pub fn readable(value: f64) -> String {
    if !value.is_finite() || value == 0.0 {
        return format!("{value}");
    }
    let decimals = (2.0 - value.abs().log10().floor()).clamp(0.0, 6.0) as usize;
    format!("{value:.decimals$}")
}

/// How near the pointer a point must be to be read, screen points.
const READ_RADIUS: f32 = 12.0;

/// One chart: its file name, its axes, its height and its key.
pub struct Chart<'l> {
    name: &'static str,
    x: &'l str,
    y: &'l str,
    height: f32,
    hint: &'l str,
    keys: Vec<Key>,
}

impl<'l> Chart<'l> {
    /// A chart saved as `name`.png and `name`.csv, with the axis labels `x` and `y`.
    pub fn new(name: &'static str, x: &'l str, y: &'l str) -> Self {
        Self {
            name,
            x,
            y,
            height: 180.0,
            hint: "",
            keys: Vec::new(),
        }
    }

    /// The chart's key, shown above it.
    pub fn keys(mut self, keys: Vec<Key>) -> Self {
        self.keys = keys;
        self
    }

    /// What else a pointer can do on this chart, said under it.
    pub fn hint(mut self, hint: &'l str) -> Self {
        self.hint = hint;
        self
    }

    /// The chart's height in points (its width is the space available).
    pub fn height(mut self, height: f32) -> Self {
        self.height = height;
        self
    }

    /// Shows the chart's key, the chart with its items added by `build`, then its export
    /// row. `table` gives the numbers when CSV is asked for. `plot` sets the chart's bounds
    /// and the like (and may read hovered points its own way).
    pub fn show<'p, R>(
        self,
        ui: &mut egui::Ui,
        exports: &mut Vec<Export>,
        table: impl FnOnce() -> Table,
        plot: impl FnOnce(Plot<'p>) -> Plot<'p>,
        build: impl FnOnce(&mut PlotUi<'p>) -> R + 'p,
    ) -> PlotResponse<R> {
        if !self.keys.is_empty() {
            key_row(ui, &self.keys);
        }
        let (x, y) = (self.x.to_owned(), self.y.to_owned());
        let base = Plot::new(self.name)
            .height(self.height)
            .x_axis_label(self.x)
            .y_axis_label(self.y)
            .label_formatter(move |at| point_reading(&x, &y, at))
            // Room above the tallest bar for its reading.
            .set_margin_fraction(egui::vec2(0.05, 0.12))
            // Marks at 1, 5, 25... times a power of ten: more labels than powers of ten alone
            // give on a chart this small.
            .x_grid_spacer(log_grid_spacer(5))
            .y_grid_spacer(log_grid_spacer(5))
            // The wheel scrolls the window; Ctrl+wheel and pinches zoom.
            .allow_scroll(false);
        // The scope's rectangle holds the axes and their labels too, for the PNG.
        let scoped = ui.scope(|ui| {
            // A point is read from this many points away (egui's 5 asks for a steady hand).
            ui.style_mut().interaction.interact_radius = READ_RADIUS;
            plot(base).show(ui, build)
        });
        let (shown, rect) = (scoped.inner, scoped.response.rect.expand(4.0));
        ui.horizontal_wrapped(|ui| {
            let png = format!("{}.png", self.name);
            let title = self.name.replace('_', " ");
            if ui
                .small_button("PNG")
                .on_hover_text(format!("This chart as drawn, as {png}."))
                .accessible_name(format!("Save the {title} chart as PNG"))
                .clicked()
            {
                exports.push(Export::Png { name: png, rect });
            }
            let csv = format!("{}.csv", self.name);
            if ui
                .small_button("CSV")
                .on_hover_text(format!("This chart's numbers, as {csv}."))
                .accessible_name(format!("Save the {title} chart's numbers as CSV"))
                .clicked()
            {
                exports.push(Export::Csv {
                    name: csv,
                    text: table().finish(),
                });
            }
            ui.weak(format!(
                "Drag to pan, Ctrl+scroll or pinch to zoom, double-click to reset.{}",
                if self.hint.is_empty() {
                    String::new()
                } else {
                    format!(" {}", self.hint)
                }
            ));
        });
        shown
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn readings_have_three_significant_figures() {
        assert_eq!(readable(0.081_72), "0.0817");
        assert_eq!(readable(-12.345), "-12.3");
        assert_eq!(readable(1234.4), "1234");
        assert_eq!(readable(0.0), "0");
    }

    #[test]
    fn a_point_is_read_with_its_series_and_axes() {
        let near = HoverPosition::NearDataPoint {
            plot_name: "simulated",
            position: egui_plot::PlotPoint::new(1.25, 0.0817),
            index: 3,
        };
        assert_eq!(
            point_reading("s (m)", "<theta^2> (rad^2)", &near).as_deref(),
            Some("simulated\ns (m) = 1.25\n<theta^2> (rad^2) = 0.0817")
        );
        let away = HoverPosition::Elsewhere {
            position: egui_plot::PlotPoint::new(1.0, 1.0),
        };
        assert_eq!(point_reading("x", "y", &away), None);
    }

    #[test]
    fn a_table_is_a_header_and_its_rows() {
        let mut table = Table::new(&["x_cm", "y_deg"]);
        table.row(&[1.5, -2.0]);
        table.row(&[3.0, 0.25]);
        assert_eq!(table.finish(), "x_cm,y_deg\n1.5,-2\n3,0.25\n");
    }
}
