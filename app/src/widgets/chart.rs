//! The lab's charts, drawn with `egui_plot`: hovering reads the point or bin under the
//! pointer, dragging pans, Ctrl+scroll or a pinch zooms, a right-drag zooms to a box and a
//! double-click resets. Every chart has axis labels with units and a legend, and a row under
//! it that saves the chart as drawn (PNG) and its numbers (CSV).

use egui_plot::{Corner, Legend, Plot, PlotResponse, PlotUi, log_grid_spacer};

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

/// One chart: its file name, its axes and its height.
pub struct Chart<'l> {
    name: &'static str,
    x: &'l str,
    y: &'l str,
    height: f32,
    hint: &'l str,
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
        }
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

    /// Shows the chart, its items added by `build`, then its export row. `table` gives the
    /// numbers when CSV is asked for. `plot` sets the chart's bounds and the like.
    pub fn show<'p, R>(
        self,
        ui: &mut egui::Ui,
        exports: &mut Vec<Export>,
        table: impl FnOnce() -> Table,
        plot: impl FnOnce(Plot<'p>) -> Plot<'p>,
        build: impl FnOnce(&mut PlotUi<'p>) -> R + 'p,
    ) -> PlotResponse<R> {
        let base = Plot::new(self.name)
            .height(self.height)
            .x_axis_label(self.x)
            .y_axis_label(self.y)
            .legend(
                Legend::default()
                    .position(Corner::RightTop)
                    .follow_insertion_order(true)
                    .background_alpha(0.6),
            )
            // Room above the tallest bar for its reading.
            .set_margin_fraction(egui::vec2(0.05, 0.12))
            // Marks at 1, 5, 25... times a power of ten: more labels than powers of ten alone
            // give on a chart this small.
            .x_grid_spacer(log_grid_spacer(5))
            .y_grid_spacer(log_grid_spacer(5))
            // The wheel scrolls the window; Ctrl+wheel and pinches zoom.
            .allow_scroll(false);
        // The scope's rectangle holds the axes and their labels too, for the PNG.
        let scoped = ui.scope(|ui| plot(base).show(ui, build));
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
    fn a_table_is_a_header_and_its_rows() {
        let mut table = Table::new(&["x_cm", "y_deg"]);
        table.row(&[1.5, -2.0]);
        table.row(&[3.0, 0.25]);
        assert_eq!(table.finish(), "x_cm,y_deg\n1.5,-2\n3,0.25\n");
    }
}
