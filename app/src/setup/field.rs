//! The set-up panel's *Field* choice: a square or triangular lattice or a random field of
//! posts, by the area fraction they cover and the field's depth; or several rows of posts, by
//! the gap within a row, the spacing between rows and their stagger.

use sim::PostLayout;
use sim::world::{Density, Lattice, LatticeKind, RandomField, Rows};

/// The field's width across the heading, m: wide enough that few robots leave by a side.
pub const WIDTH: f64 = 1.5;
/// The largest area fraction the slider offers.
const MOST: f64 = 0.3;

/// Which field.
#[derive(Clone, Copy, Debug, PartialEq)]
enum Kind {
    Lattice(LatticeKind),
    Random,
    Rows,
}

/// Several rows' own settings, m.
#[derive(Clone, Copy, Debug, PartialEq)]
struct RowSettings {
    gap: f64,
    spacing: f64,
    staggered: bool,
}

impl Default for RowSettings {
    fn default() -> Self {
        Self {
            gap: 0.069,
            spacing: 0.3,
            staggered: true,
        }
    }
}

/// What the field controls show: the kind, its area fraction and depth.
#[derive(Clone, Copy, Debug, PartialEq)]
struct Field {
    kind: Kind,
    fraction: f64,
    depth: f64,
    radius: f64,
    seed: u64,
    rows: RowSettings,
    /// A lattice's angle to the robot's initial heading, rad.
    angle: f64,
    /// A random field's smallest gap between post surfaces, m.
    min_gap: f64,
}

impl Field {
    /// The field `posts` is, if it is one these controls make.
    fn of(posts: &PostLayout) -> Option<Self> {
        match posts {
            PostLayout::Lattice(l) => Some(Self {
                kind: Kind::Lattice(l.symmetry),
                fraction: l.area_fraction(),
                depth: (l.rows.max(1) - 1) as f64 * l.row_spacing(),
                radius: l.radius,
                seed: 1,
                rows: RowSettings::default(),
                angle: l.angle,
                min_gap: 0.0,
            }),
            PostLayout::Random(f) => Some(Self {
                kind: Kind::Random,
                fraction: f.asked_fraction(),
                depth: f.depth,
                radius: f.radius_min,
                seed: f.seed,
                rows: RowSettings::default(),
                angle: 0.0,
                min_gap: f.min_gap,
            }),
            PostLayout::Rows(r) => Some(Self {
                kind: Kind::Rows,
                fraction: 0.03,
                depth: (r.rows.max(1) - 1) as f64 * r.spacing,
                radius: r.radius,
                seed: 1,
                rows: RowSettings {
                    gap: r.gap,
                    spacing: r.spacing,
                    staggered: r.stagger != 0.0,
                },
                angle: 0.0,
                min_gap: 0.0,
            }),
            _ => None,
        }
    }

    /// The layout.
    fn layout(self) -> PostLayout {
        match self.kind {
            Kind::Rows => {
                let pitch = self.rows.gap + 2.0 * self.radius;
                let spacing = self.rows.spacing.max(2.0 * self.radius);
                PostLayout::Rows(Rows {
                    rows: ((self.depth / spacing).floor() as usize + 1).clamp(1, 1000),
                    count: ((WIDTH / pitch).floor() as usize + 1).clamp(1, 1000),
                    gap: self.rows.gap,
                    radius: self.radius,
                    spacing,
                    stagger: if self.rows.staggered {
                        pitch / 2.0
                    } else {
                        0.0
                    },
                })
            }
            Kind::Lattice(symmetry) => PostLayout::Lattice(Lattice::with_fraction(
                symmetry,
                self.fraction,
                self.radius,
                self.angle,
                WIDTH,
                self.depth,
            )),
            Kind::Random => PostLayout::Random(RandomField {
                density: Density::AreaFraction(self.fraction.min(MOST)),
                radius_min: self.radius,
                radius_max: self.radius,
                min_gap: self.min_gap,
                width: WIDTH,
                depth: self.depth,
                seed: self.seed,
            }),
        }
    }
}

/// The default field: random, 3 % of the area, 1.5 m deep, posts of `radius` (m).
pub fn default_field(radius: f64) -> PostLayout {
    Field::new(radius).layout()
}

impl Field {
    /// The default field with posts of `radius` (m).
    fn new(radius: f64) -> Self {
        Self {
            kind: Kind::Random,
            fraction: 0.03,
            depth: 1.5,
            radius,
            seed: 1,
            rows: RowSettings::default(),
            angle: 0.0,
            min_gap: 0.0,
        }
    }
}

/// The field `posts` with posts of `radius` (m) instead, if it is a field.
pub fn with_radius(posts: &PostLayout, radius: f64) -> Option<PostLayout> {
    Field::of(posts).map(|mut f| {
        f.radius = radius;
        f.layout()
    })
}

/// Shows the field's controls for `posts` (a field) with posts of `radius` (m); returns the
/// new layout if a control changed it.
pub fn ui(ui: &mut egui::Ui, posts: &PostLayout, radius: f64) -> Option<PostLayout> {
    let mut field = Field::of(posts).unwrap_or_else(|| Field::new(radius));
    let before = field;
    field.radius = radius;
    ui.horizontal(|ui| {
        for (kind, label, tip) in [
            (
                Kind::Lattice(LatticeKind::Square),
                "Square",
                "A square lattice, its rows across the robot's path.",
            ),
            (
                Kind::Lattice(LatticeKind::Triangular),
                "Triangular",
                "A triangular (hexagonal) lattice: each post has six nearest neighbours.",
            ),
            (
                Kind::Random,
                "Random",
                "Posts dropped at random, none overlapping (random sequential adsorption).",
            ),
            (
                Kind::Rows,
                "Rows",
                "Rows of posts across the path, one behind another, like several of the \
                 paper's rows.",
            ),
        ] {
            if ui
                .selectable_label(field.kind == kind, label)
                .on_hover_text(tip)
                .clicked()
            {
                field.kind = kind;
            }
        }
    });
    if field.kind == Kind::Rows {
        rows_ui(ui, &mut field.rows);
    } else {
        fraction_ui(ui, &mut field.fraction);
    }
    if ui
        .add(egui::Slider::new(&mut field.depth, 0.5..=3.0).text("field depth (m)"))
        .on_hover_text("How far the field reaches along the robot's path. Its width is 1.5 m.")
        .changed()
    {
        field.depth = field.depth.clamp(0.5, 3.0);
    }
    if let Kind::Lattice(symmetry) = field.kind {
        // Beyond a quarter turn (square) or a sixth (triangular) the lattice repeats itself.
        let most = match symmetry {
            LatticeKind::Square => 45.0,
            LatticeKind::Triangular => 30.0,
        };
        let mut degrees = field.angle.to_degrees();
        if ui
            .add(egui::Slider::new(&mut degrees, 0.0..=most).text("lattice angle (deg)"))
            .on_hover_text(
                "The lattice turned against the robot's starting heading. At 0 its rows run \
                 straight across the path, and the robot can lock onto a column.",
            )
            .changed()
        {
            field.angle = degrees.clamp(0.0, most).to_radians();
        }
    }
    if field.kind == Kind::Random {
        let mut gap_cm = field.min_gap * 100.0;
        if ui
            .add(egui::Slider::new(&mut gap_cm, 0.0..=10.0).text("smallest gap (cm)"))
            .on_hover_text(
                "No two post surfaces closer than this. A large gap makes the field more \
                 regular, and caps how dense it can be.",
            )
            .changed()
        {
            field.min_gap = gap_cm.clamp(0.0, 10.0) / 100.0;
        }
        let mut seed = field.seed;
        ui.horizontal(|ui| {
            let seed_box = ui
                .add(egui::DragValue::new(&mut seed).range(0..=u64::from(u32::MAX)))
                .on_hover_text("The same seed drops the posts in the same places.");
            seed_box.labelled_by(ui.label("field seed").id);
        });
        field.seed = seed;
    }
    (field != before).then(|| field.layout())
}

/// The area fraction's slider.
fn fraction_ui(ui: &mut egui::Ui, fraction: &mut f64) {
    let mut percent = *fraction * 100.0;
    if ui
        .add(egui::Slider::new(&mut percent, 0.5..=MOST * 100.0).text("area covered (%)"))
        .on_hover_text(
            "The share of the floor the posts cover. Sparse fields turn the robot now and then; \
             dense ones make the heading a random walk, and trap it.",
        )
        .changed()
    {
        *fraction = (percent / 100.0).clamp(0.005, MOST);
    }
}

/// Several rows' sliders: the gap within a row, the spacing between rows, the stagger.
fn rows_ui(ui: &mut egui::Ui, rows: &mut RowSettings) {
    let mut gap_cm = rows.gap * 100.0;
    if ui
        .add(egui::Slider::new(&mut gap_cm, 2.0..=25.0).text("gap d within a row (cm)"))
        .on_hover_text("The gap between neighbouring post surfaces in each row.")
        .changed()
    {
        rows.gap = gap_cm.clamp(2.0, 25.0) / 100.0;
    }
    let mut spacing_cm = rows.spacing * 100.0;
    if ui
        .add(egui::Slider::new(&mut spacing_cm, 10.0..=100.0).text("row spacing (cm)"))
        .on_hover_text(
            "From one row to the next, along the path. Near one advance per undulation \
             (about 40 cm), each row meets the robot at the same point of its wave.",
        )
        .changed()
    {
        rows.spacing = spacing_cm.clamp(10.0, 100.0) / 100.0;
    }
    ui.checkbox(&mut rows.staggered, "staggered")
        .on_hover_text("Every second row shifted by half the pitch.");
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The controls read back from a layout what made it, for every kind.
    #[test]
    fn a_fields_settings_survive_its_layout() {
        let radius = 0.0225;
        let kinds = [
            Kind::Lattice(LatticeKind::Square),
            Kind::Lattice(LatticeKind::Triangular),
            Kind::Random,
            Kind::Rows,
        ];
        for kind in kinds {
            let mut field = Field::new(radius);
            field.kind = kind;
            field.fraction = 0.05;
            match kind {
                Kind::Lattice(_) => field.angle = 0.3,
                Kind::Random => field.min_gap = 0.04,
                Kind::Rows => {
                    field.rows = RowSettings {
                        gap: 0.09,
                        spacing: 0.4,
                        staggered: false,
                    }
                }
            }
            let back = Field::of(&field.layout()).expect("a field");
            assert_eq!(back.kind, kind);
            assert_eq!(back.angle, field.angle, "{kind:?}");
            assert_eq!(back.min_gap, field.min_gap, "{kind:?}");
            assert_eq!(back.radius, radius);
            if kind == Kind::Rows {
                assert_eq!(back.rows, field.rows);
            } else {
                assert!(
                    (back.fraction - 0.05).abs() < 0.005,
                    "{kind:?}: fraction {}",
                    back.fraction
                );
            }
        }
    }
}
