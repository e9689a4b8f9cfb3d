//! Small SVG plots for the command line's figures: axes with ticks and labels, lines, points
//! with error bars, shaded bands and bars. Hand-written SVG keeps the dependency list short.

use std::fmt::Write as _;

/// A point `(x, y)` with an optional vertical error bar `(low, high)`.
pub type ErrorPoint = (f64, f64, Option<(f64, f64)>);

/// A heat-map cell `(x0, x1, y0, y1, rgb)`.
pub type Cell = (f64, f64, f64, f64, [u8; 3]);

/// One thing drawn on a plot, in data coordinates.
pub enum Layer {
    /// Points with optional vertical error bars `(x, y, low, high)`.
    Points {
        /// The points.
        points: Vec<ErrorPoint>,
        /// CSS colour.
        colour: &'static str,
        /// Legend label.
        label: String,
    },
    /// A polyline.
    Line {
        /// The vertices.
        points: Vec<(f64, f64)>,
        /// CSS colour.
        colour: &'static str,
        /// Dashed or solid.
        dashed: bool,
        /// Legend label.
        label: String,
    },
    /// A shaded band between `low` and `high` at each `x`.
    Band {
        /// `(x, low, high)`.
        points: Vec<(f64, f64, f64)>,
        /// CSS colour.
        colour: &'static str,
        /// Legend label.
        label: String,
    },
    /// Filled rectangles `(x0, x1, y0, y1, rgb)`, for heat maps; drawn under everything.
    Cells {
        /// The cells.
        cells: Vec<Cell>,
    },
    /// Bars from 0, each `(left, right, height)`.
    Bars {
        /// The bars.
        bars: Vec<(f64, f64, f64)>,
        /// CSS colour.
        colour: &'static str,
        /// Legend label.
        label: String,
    },
    /// Nothing drawn: a point the axes reach to, such as room above the data for the legend.
    Room {
        /// The point `(x, y)`.
        point: (f64, f64),
    },
}

/// A plot: title, axis labels, and layers drawn in order.
pub struct Plot {
    /// Title above the plot.
    pub title: String,
    /// x-axis label, with units.
    pub x_label: String,
    /// y-axis label, with units.
    pub y_label: String,
    /// What to draw.
    pub layers: Vec<Layer>,
}

const W: f64 = 640.0;
const H: f64 = 420.0;
const LEFT: f64 = 70.0;
const RIGHT: f64 = 20.0;
const TOP: f64 = 40.0;
const BOTTOM: f64 = 55.0;

/// A "nice" tick step for a span.
fn tick_step(span: f64) -> f64 {
    let raw = span / 6.0;
    let magnitude = 10f64.powf(raw.log10().floor());
    let fraction = raw / magnitude;
    let nice = if fraction < 1.5 {
        1.0
    } else if fraction < 3.5 {
        2.0
    } else if fraction < 7.5 {
        5.0
    } else {
        10.0
    };
    nice * magnitude
}

fn escape(text: &str) -> String {
    text.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
}

impl Plot {
    fn bounds(&self) -> (f64, f64, f64, f64) {
        let (mut x0, mut x1, mut y0, mut y1) = (f64::MAX, f64::MIN, f64::MAX, f64::MIN);
        let mut see = |x: f64, y: f64| {
            if x.is_finite() && y.is_finite() {
                x0 = x0.min(x);
                x1 = x1.max(x);
                y0 = y0.min(y);
                y1 = y1.max(y);
            }
        };
        for layer in &self.layers {
            match layer {
                Layer::Points { points, .. } => {
                    for &(x, y, e) in points {
                        see(x, y);
                        if let Some((lo, hi)) = e {
                            see(x, lo);
                            see(x, hi);
                        }
                    }
                }
                Layer::Line { points, .. } => points.iter().for_each(|&(x, y)| see(x, y)),
                Layer::Band { points, .. } => points.iter().for_each(|&(x, lo, hi)| {
                    see(x, lo);
                    see(x, hi);
                }),
                Layer::Cells { cells } => cells.iter().for_each(|&(a, b, c, d, _)| {
                    see(a, c);
                    see(b, d);
                }),
                Layer::Bars { bars, .. } => bars.iter().for_each(|&(l, r, h)| {
                    see(l, 0.0);
                    see(r, h);
                }),
                Layer::Room { point: (x, y) } => see(*x, *y),
            }
        }
        if x0 > x1 {
            return (0.0, 1.0, 0.0, 1.0);
        }
        let pad = |a: f64, b: f64| {
            let span = (b - a).abs().max(1e-9);
            (a - 0.05 * span, b + 0.05 * span)
        };
        let (x0, x1) = pad(x0, x1);
        let (y0, y1) = pad(y0.min(0.0), y1);
        (x0, x1, y0, y1)
    }

    /// The plot as an SVG document.
    pub fn svg(&self) -> String {
        let (x0, x1, y0, y1) = self.bounds();
        let f = Frame { x0, x1, y0, y1 };
        let mut s = format!(
            "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"{W}\" height=\"{H}\" viewBox=\"0 0 {W} {H}\" font-family=\"sans-serif\" font-size=\"12\">\n<rect width=\"100%\" height=\"100%\" fill=\"white\"/>\n"
        );
        let _ = writeln!(
            s,
            "<text x=\"{}\" y=\"22\" text-anchor=\"middle\" font-size=\"15\">{}</text>",
            W / 2.0,
            escape(&self.title)
        );
        self.axes(&mut s, &f);
        // Cells first, under everything else.
        self.cells(&mut s, &f);
        let legend: Vec<(&str, &str, &str)> = self
            .layers
            .iter()
            .filter_map(|layer| draw(&mut s, &f, layer))
            .collect();
        write_legend(&mut s, &legend);
        s.push_str("</svg>\n");
        s
    }

    /// The ticks, grid, frame and axis labels.
    fn axes(&self, s: &mut String, f: &Frame) {
        let (xs, ys) = (tick_step(f.x1 - f.x0), tick_step(f.y1 - f.y0));
        let mut t = (f.x0 / xs).ceil() * xs;
        while t <= f.x1 {
            let _ = writeln!(
                s,
                "<line x1=\"{0:.1}\" y1=\"{1}\" x2=\"{0:.1}\" y2=\"{2}\" stroke=\"#e4e4e4\"/><text x=\"{0:.1}\" y=\"{3}\" text-anchor=\"middle\">{4}</text>",
                f.sx(t),
                TOP,
                H - BOTTOM,
                H - BOTTOM + 16.0,
                trim(t)
            );
            t += xs;
        }
        let mut t = (f.y0 / ys).ceil() * ys;
        while t <= f.y1 {
            let _ = writeln!(
                s,
                "<line x1=\"{0}\" y1=\"{1:.1}\" x2=\"{2}\" y2=\"{1:.1}\" stroke=\"#e4e4e4\"/><text x=\"{3}\" y=\"{4:.1}\" text-anchor=\"end\">{5}</text>",
                LEFT,
                f.sy(t),
                W - RIGHT,
                LEFT - 6.0,
                f.sy(t) + 4.0,
                trim(t)
            );
            t += ys;
        }
        let _ = writeln!(
            s,
            "<rect x=\"{LEFT}\" y=\"{TOP}\" width=\"{}\" height=\"{}\" fill=\"none\" stroke=\"#333\"/>",
            W - LEFT - RIGHT,
            H - TOP - BOTTOM
        );
        let _ = writeln!(
            s,
            "<text x=\"{}\" y=\"{}\" text-anchor=\"middle\">{}</text>",
            (LEFT + W - RIGHT) / 2.0,
            H - 14.0,
            escape(&self.x_label)
        );
        let _ = writeln!(
            s,
            "<text transform=\"translate(18 {}) rotate(-90)\" text-anchor=\"middle\">{}</text>",
            (TOP + H - BOTTOM) / 2.0,
            escape(&self.y_label)
        );
    }

    /// The colour cells of every [`Layer::Cells`].
    fn cells(&self, s: &mut String, f: &Frame) {
        for layer in &self.layers {
            if let Layer::Cells { cells } = layer {
                for &(a, b, c, d, [r, g, bl]) in cells {
                    let _ = writeln!(
                        s,
                        "<rect x=\"{:.1}\" y=\"{:.1}\" width=\"{:.2}\" height=\"{:.2}\" fill=\"#{r:02x}{g:02x}{bl:02x}\" shape-rendering=\"crispEdges\"/>",
                        f.sx(a),
                        f.sy(d),
                        (f.sx(b) - f.sx(a)).abs() + 0.3,
                        (f.sy(c) - f.sy(d)).abs() + 0.3
                    );
                }
            }
        }
    }
}

/// The plot's data ranges, and where a value lands on the canvas.
struct Frame {
    x0: f64,
    x1: f64,
    y0: f64,
    y1: f64,
}

impl Frame {
    fn sx(&self, x: f64) -> f64 {
        LEFT + (x - self.x0) / (self.x1 - self.x0) * (W - LEFT - RIGHT)
    }

    fn sy(&self, y: f64) -> f64 {
        H - BOTTOM - (y - self.y0) / (self.y1 - self.y0) * (H - TOP - BOTTOM)
    }
}

/// Draws one layer other than cells; returns its legend entry (label, colour, kind).
fn draw<'a>(
    s: &mut String,
    f: &Frame,
    layer: &'a Layer,
) -> Option<(&'a str, &'a str, &'static str)> {
    match layer {
        Layer::Cells { .. } | Layer::Room { .. } => None,
        Layer::Band {
            points,
            colour,
            label,
        } => {
            let upper: Vec<String> = points
                .iter()
                .map(|&(x, _, hi)| format!("{:.1},{:.1}", f.sx(x), f.sy(hi)))
                .collect();
            let lower: Vec<String> = points
                .iter()
                .rev()
                .map(|&(x, lo, _)| format!("{:.1},{:.1}", f.sx(x), f.sy(lo)))
                .collect();
            let _ = writeln!(
                s,
                "<polygon points=\"{} {}\" fill=\"{colour}\" fill-opacity=\"0.2\" stroke=\"none\"/>",
                upper.join(" "),
                lower.join(" ")
            );
            Some((label.as_str(), *colour, "band"))
        }
        Layer::Bars {
            bars,
            colour,
            label,
        } => {
            for &(l, r, h) in bars {
                let _ = writeln!(
                    s,
                    "<rect x=\"{:.1}\" y=\"{:.1}\" width=\"{:.1}\" height=\"{:.1}\" fill=\"{colour}\" fill-opacity=\"0.55\"/>",
                    f.sx(l),
                    f.sy(h.max(0.0)),
                    (f.sx(r) - f.sx(l)).max(0.5),
                    (f.sy(0.0) - f.sy(h.max(0.0))).max(0.0)
                );
            }
            Some((label.as_str(), *colour, "band"))
        }
        Layer::Line {
            points,
            colour,
            dashed,
            label,
        } => {
            let path: Vec<String> = points
                .iter()
                .map(|&(x, y)| format!("{:.1},{:.1}", f.sx(x), f.sy(y)))
                .collect();
            let dash = if *dashed {
                " stroke-dasharray=\"6 4\""
            } else {
                ""
            };
            let _ = writeln!(
                s,
                "<polyline points=\"{}\" fill=\"none\" stroke=\"{colour}\" stroke-width=\"2\"{dash}/>",
                path.join(" ")
            );
            Some((label.as_str(), *colour, "line"))
        }
        Layer::Points {
            points,
            colour,
            label,
        } => {
            for &(x, y, e) in points {
                if let Some((lo, hi)) = e {
                    let _ = writeln!(
                        s,
                        "<line x1=\"{0:.1}\" y1=\"{1:.1}\" x2=\"{0:.1}\" y2=\"{2:.1}\" stroke=\"{colour}\"/>",
                        f.sx(x),
                        f.sy(lo),
                        f.sy(hi)
                    );
                }
                let _ = writeln!(
                    s,
                    "<circle cx=\"{:.1}\" cy=\"{:.1}\" r=\"3.5\" fill=\"{colour}\"/>",
                    f.sx(x),
                    f.sy(y)
                );
            }
            Some((label.as_str(), *colour, "point"))
        }
    }
}

/// The legend, top right, of every entry with a label.
fn write_legend(s: &mut String, legend: &[(&str, &str, &str)]) {
    let shown = legend.iter().filter(|l| !l.0.is_empty()).count();
    if shown > 0 {
        let _ = writeln!(
            s,
            "<rect x=\"{}\" y=\"{}\" width=\"222\" height=\"{}\" fill=\"white\" fill-opacity=\"0.85\"/>",
            W - RIGHT - 236.0,
            TOP + 2.0,
            16.0 * legend.len() as f64 + 6.0
        );
    }
    for (k, (label, colour, kind)) in legend.iter().enumerate() {
        if label.is_empty() {
            continue;
        }
        let y = TOP + 16.0 + 16.0 * k as f64;
        let x = W - RIGHT - 230.0;
        let mark = match *kind {
            "line" => format!(
                "<line x1=\"{x}\" y1=\"{0}\" x2=\"{1}\" y2=\"{0}\" stroke=\"{colour}\" stroke-width=\"2\"/>",
                y - 4.0,
                x + 18.0
            ),
            "point" => format!(
                "<circle cx=\"{}\" cy=\"{}\" r=\"3.5\" fill=\"{colour}\"/>",
                x + 9.0,
                y - 4.0
            ),
            _ => format!(
                "<rect x=\"{x}\" y=\"{}\" width=\"18\" height=\"8\" fill=\"{colour}\" fill-opacity=\"0.4\"/>",
                y - 8.0
            ),
        };
        let _ = writeln!(
            s,
            "{mark}<text x=\"{}\" y=\"{y}\">{}</text>",
            x + 24.0,
            escape(label)
        );
    }
}

/// A tick label without trailing zeros.
fn trim(v: f64) -> String {
    let text = format!("{:.3}", if v.abs() < 1e-9 { 0.0 } else { v });
    text.trim_end_matches('0').trim_end_matches('.').to_string()
}
