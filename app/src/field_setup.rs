//! The set-up panel's *Field* choice: a square or triangular lattice or a random field of
//! posts, by the area fraction they cover and the field's depth.

use sim::PostLayout;
use sim::world::{Density, Lattice, LatticeKind, RandomField};

/// The field's width across the heading, m: wide enough that few robots leave by a side.
pub const WIDTH: f64 = 1.5;
/// The largest area fraction the slider offers.
const MOST: f64 = 0.3;

/// What the field controls show: the kind, its area fraction and depth.
#[derive(Clone, Copy, Debug, PartialEq)]
struct Field {
    kind: Option<LatticeKind>,
    fraction: f64,
    depth: f64,
    radius: f64,
    seed: u64,
}

impl Field {
    /// The field `posts` is, if it is one these controls make.
    fn of(posts: &PostLayout) -> Option<Self> {
        match posts {
            PostLayout::Lattice(l) => {
                let a = l.pitch();
                let cell = match l.symmetry {
                    LatticeKind::Square => a * a,
                    LatticeKind::Triangular => a * a * 3f64.sqrt() / 2.0,
                };
                let row = match l.symmetry {
                    LatticeKind::Square => a,
                    LatticeKind::Triangular => a * 3f64.sqrt() / 2.0,
                };
                Some(Self {
                    kind: Some(l.symmetry),
                    fraction: std::f64::consts::PI * l.radius * l.radius / cell,
                    depth: (l.rows.max(1) - 1) as f64 * row,
                    radius: l.radius,
                    seed: 1,
                })
            }
            PostLayout::Random(f) => Some(Self {
                kind: None,
                fraction: f.asked_fraction(),
                depth: f.depth,
                radius: f.radius_min,
                seed: f.seed,
            }),
            _ => None,
        }
    }

    /// The layout.
    fn layout(self) -> PostLayout {
        match self.kind {
            Some(symmetry) => PostLayout::Lattice(Lattice::with_fraction(
                symmetry,
                self.fraction,
                self.radius,
                0.0,
                WIDTH,
                self.depth,
            )),
            None => PostLayout::Random(RandomField {
                density: Density::AreaFraction(self.fraction.min(MOST)),
                radius_min: self.radius,
                radius_max: self.radius,
                min_gap: 0.0,
                width: WIDTH,
                depth: self.depth,
                seed: self.seed,
            }),
        }
    }
}

/// The default field: random, 3 % of the area, 1.5 m deep, posts of `radius` (m).
pub fn default_field(radius: f64) -> PostLayout {
    Field {
        kind: None,
        fraction: 0.03,
        depth: 1.5,
        radius,
        seed: 1,
    }
    .layout()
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
    let mut field = Field::of(posts).unwrap_or(Field {
        kind: None,
        fraction: 0.03,
        depth: 1.5,
        radius,
        seed: 1,
    });
    let before = field;
    field.radius = radius;
    ui.horizontal(|ui| {
        for (kind, label, tip) in [
            (
                Some(LatticeKind::Square),
                "Square",
                "A square lattice, its rows across the robot's path.",
            ),
            (
                Some(LatticeKind::Triangular),
                "Triangular",
                "A triangular (hexagonal) lattice: each post has six nearest neighbours.",
            ),
            (
                None,
                "Random",
                "Posts dropped at random, none overlapping (random sequential adsorption).",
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
    let mut percent = field.fraction * 100.0;
    if ui
        .add(egui::Slider::new(&mut percent, 0.5..=MOST * 100.0).text("area covered (%)"))
        .on_hover_text(
            "The share of the floor the posts cover. Sparse fields turn the robot now and then; \
             dense ones make the heading a random walk, and trap it.",
        )
        .changed()
    {
        field.fraction = (percent / 100.0).clamp(0.005, MOST);
    }
    if ui
        .add(egui::Slider::new(&mut field.depth, 0.5..=3.0).text("field depth (m)"))
        .on_hover_text("How far the field reaches along the robot's path. Its width is 1.5 m.")
        .changed()
    {
        field.depth = field.depth.clamp(0.5, 3.0);
    }
    if field.kind.is_none() {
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
