//! The set-up panel: posts, gait and ground, each control with its range, units and a tooltip
//! that says what it does physically.

use crate::setup::inputs::{say_choice, slider};
use crate::setup::post_editor::PostEditor;
use sim::physics::Engine;

/// The joint amplitude (degrees) above which non-neighbouring joint discs of the default robot
/// overlap during the gait: 0.75 cm apart at 58°, overlapping by 0.28 cm at 59°
/// (`docs/physics.md`).
const SELF_CONTACT_AMPLITUDE_DEG: f64 = 58.0;
use sim::{Medium, POST_RADIUS, PhysicsConfig, PostLayout};

/// The paper's gaps between post surfaces, cm.
const PAPER_GAPS_CM: [f64; 3] = [5.7, 6.9, 9.0];

/// Shows the controls for `physics` (and the post editor's, for custom posts); returns
/// whether anything changed.
pub fn ui(ui: &mut egui::Ui, physics: &mut PhysicsConfig, editor: &mut PostEditor) -> bool {
    let before = physics.clone();
    ui.heading("Set-up");
    // Values are written back only when a control changes them, so that a slider's display
    // rounding never alters the set-up.
    posts_ui(ui, physics, editor);
    gait_ui(ui, physics);
    contact_ui(ui, physics);
    ground_ui(ui, physics);
    crate::setup::body::ui(ui, physics);
    solver_ui(ui, physics);
    crate::setup::servos::ui(ui, physics);
    defaults_button(ui, physics);
    *physics != before
}

/// The posts controls' state, as read from a layout: which kind is chosen, and the row's gap
/// and the posts' radius, cm.
struct PostChoice {
    /// A row of five is chosen.
    row: bool,
    /// A field is chosen.
    field: bool,
    /// Custom posts or obstacles of any shape are chosen.
    custom: bool,
    /// The gap between the row's post surfaces, cm.
    gap_cm: f64,
    /// The posts' radius, cm.
    radius_cm: f64,
}

impl PostChoice {
    /// The choice that `posts` shows.
    fn of(posts: &PostLayout) -> Self {
        let (row, gap_cm, radius_cm) = match *posts {
            PostLayout::Row { gap, radius, .. } => (true, gap * 100.0, radius * 100.0),
            PostLayout::Single { radius } => (false, 6.9, radius * 100.0),
            ref other => (
                false,
                6.9,
                other.posts().first().map_or(POST_RADIUS, |p| p.radius) * 100.0,
            ),
        };
        Self {
            row,
            field: posts.is_field(),
            custom: matches!(
                posts,
                PostLayout::Custom { .. } | PostLayout::Obstacles { .. }
            ),
            gap_cm,
            radius_cm,
        }
    }

    /// Writes the chosen gap and radius back into `posts`, as a field, a row or a single post.
    fn apply(&self, posts: &mut PostLayout) {
        if self.field {
            if let Some(layout) = crate::setup::field::with_radius(posts, self.radius_cm / 100.0) {
                *posts = layout;
            }
        } else if self.row {
            *posts = PostLayout::Row {
                count: 5,
                gap: self.gap_cm / 100.0,
                radius: self.radius_cm / 100.0,
            };
        } else {
            *posts = PostLayout::Single {
                radius: self.radius_cm / 100.0,
            };
        }
    }
}

/// Shows the posts' controls: the kind of layout, then its own controls and the radius.
fn posts_ui(ui: &mut egui::Ui, physics: &mut PhysicsConfig, editor: &mut PostEditor) {
    let mut choice = PostChoice::of(&physics.posts);
    let was_custom = choice.custom;
    let mut posts_changed = layout_buttons(ui, &mut physics.posts, &mut choice);
    if choice.custom {
        crate::setup::custom_panel::ui(ui, &mut physics.posts, editor, was_custom);
    }
    if choice.field
        && let Some(layout) = crate::setup::field::ui(ui, &physics.posts, choice.radius_cm / 100.0)
    {
        physics.posts = layout;
    }
    if !choice.custom && choice.row {
        posts_changed |= row_gap_ui(ui, &mut choice.gap_cm);
    }
    posts_changed |= !choice.custom
        && slider(
            ui,
            (&mut choice.radius_cm, 0.5..=6.0, 2),
            "post radius (cm)",
            "Radius of every post. The paper's posts are 2.25 cm.",
        );
    if posts_changed {
        choice.apply(&mut physics.posts);
    }
}

/// Shows the buttons that choose the kind of layout; returns whether a single post or a row
/// was chosen (a field is set in `posts` at once).
fn layout_buttons(ui: &mut egui::Ui, posts: &mut PostLayout, choice: &mut PostChoice) -> bool {
    let mut posts_changed = false;
    let PostChoice {
        row,
        field,
        custom,
        radius_cm,
        ..
    } = choice;
    ui.horizontal(|ui| {
        if ui
            .selectable_label(!*custom && !*row && !*field, "Single post")
            .on_hover_text("One rigid post: the basic active collision.")
            .clicked()
        {
            (*row, *custom, *field, posts_changed) = (false, false, false, true);
        }
        if ui
            .selectable_label(!*custom && *row, "Row of five")
            .on_hover_text("Five evenly spaced posts across the path, like a diffraction grating.")
            .clicked()
        {
            (*row, *custom, *field, posts_changed) = (true, false, false, true);
        }
        if ui
            .selectable_label(*field, "Field")
            .on_hover_text(
                "Many posts, a lattice or at random: crossing rough terrain, one collision \
                 after another.",
            )
            .clicked()
            && !*field
        {
            *posts = crate::setup::field::default_field(*radius_cm / 100.0);
            (*row, *custom, *field) = (false, false, true);
        }
        if ui
            .selectable_label(*custom, "Custom")
            .on_hover_text(
                "Place posts and obstacles yourself: a disc, a box, a wall or a polygon. Click \
                 the arena to add, drag to move, the handles to turn and to size.",
            )
            .clicked()
            && !*custom
        {
            (*custom, *field) = (true, false);
        }
    });
    posts_changed
}

/// Shows the row's gap slider and the paper's gaps; returns whether the gap changed.
fn row_gap_ui(ui: &mut egui::Ui, gap_cm: &mut f64) -> bool {
    let mut changed = slider(
        ui,
        (gap_cm, 2.0..=25.0, 2),
        "gap d (cm)",
        "Gap between neighbouring post surfaces. Smaller gaps spread the robot over wider \
         angles, as theta_70 = (180/pi) D/d.",
    );
    ui.horizontal(|ui| {
        ui.label("paper's gaps:");
        for g in PAPER_GAPS_CM {
            if ui.button(format!("{g} cm")).clicked() {
                *gap_cm = g;
                changed = true;
            }
        }
    });
    changed
}

/// Shows the gait's sliders (amplitude and frequency), with the self-contact warning.
fn gait_ui(ui: &mut egui::Ui, physics: &mut PhysicsConfig) {
    let mut degrees = physics.gait.amplitude.to_degrees();
    if slider(
        ui,
        (&mut degrees, 5.0..=70.0, 3),
        format!("zeta_max (deg) = {:.3} rad", physics.gait.amplitude),
        "Largest bend of each joint. Bigger bends swing the head wider and sweep more of the \
         arena per cycle. The paper's simulation uses 0.605 rad (34.7 degrees).",
    ) {
        physics.gait.amplitude = degrees.to_radians();
    }
    self_contact_warning(ui, physics);
    let mut frequency = physics.gait.frequency;
    if slider(
        ui,
        (&mut frequency, 0.05..=0.5, 3),
        "f (Hz)",
        "Undulation frequency. The motion is dissipative, so the patterns do not change with f \
         once time is measured in cycles: only how fast they appear.",
    ) {
        physics.gait.frequency = frequency;
    }
}

/// Warns, when the ideal-servo solver is chosen, that a large amplitude lets the body pass
/// through itself.
fn self_contact_warning(ui: &mut egui::Ui, physics: &PhysicsConfig) {
    if physics.integrator.engine == Engine::Ideal
        && physics.gait.amplitude > SELF_CONTACT_AMPLITUDE_DEG.to_radians()
    {
        ui.colored_label(
            ui.visuals().warn_fg_color,
            format!(
                "Above about {SELF_CONTACT_AMPLITUDE_DEG:.0}° the body curls into itself, and the \
                 ideal-servo solver lets it pass through (it has no self-contact). Choose \
                 rapier2d servos to see it collide with itself."
            ),
        );
    }
}

/// The posts' contact, folded under one line that says it: their friction with the robot and
/// whether they yield.
fn contact_ui(ui: &mut egui::Ui, physics: &mut PhysicsConfig) {
    let give = crate::setup::give::name_of(physics.give);
    let own = physics.posts.own_ways().iter().flatten().count();
    let own = match own {
        0 => String::new(),
        1 => ", 1 its own way".to_string(),
        n => format!(", {n} their own way"),
    };
    egui::CollapsingHeader::new(format!(
        "post contact: μ {:.2}, {give}{own}",
        physics.post_friction
    ))
    .id_salt("post contact")
    .show(ui, |ui| {
        friction_ui(ui, physics);
        crate::setup::give::ui(ui, physics);
    });
}

/// Shows the post friction's slider and the button back to frictionless posts.
fn friction_ui(ui: &mut egui::Ui, physics: &mut PhysicsConfig) {
    let mut mu = physics.post_friction;
    if slider(
        ui,
        (&mut mu, 0.0..=0.6, 2),
        "post friction μ",
        "Coulomb friction between the robot and the posts. 0, frictionless, is the paper's \
         model and the default; plastic on polycarbonate is perhaps 0.2 to 0.4. Friction \
         lengthens head contacts and widens the scattering: docs/physics.md has the study.",
    ) {
        physics.post_friction = mu;
    }
    if physics.post_friction > 0.0
        && ui
            .small_button("Frictionless posts (the default)")
            .clicked()
    {
        physics.post_friction = 0.0;
    }
}

/// Shows the choice of ground and writes it into `physics`.
fn ground_ui(ui: &mut egui::Ui, physics: &mut PhysicsConfig) {
    let mut kind = physics.medium.to_string();
    let ground = egui::ComboBox::from_label("ground")
        .selected_text(kind.clone())
        .show_ui(ui, |ui| {
            ui.selectable_value(&mut kind, "wheels".into(), "wheels")
                .on_hover_text(
                    "Passive wheels on a hard floor: rolls easily, resists sliding sideways.",
                );
            ui.selectable_value(&mut kind, "granular".into(), "granular")
                .on_hover_text("A rod in glass beads (resistive force theory).");
            ui.selectable_value(&mut kind, "viscous".into(), "viscous")
                .on_hover_text(
                    "A slender body in a viscous fluid: sideways drag only twice the lengthwise.",
                );
        });
    say_choice(&ground.response, "ground", &kind);
    physics.medium = match kind.as_str() {
        "granular" => Medium::Granular,
        "viscous" => Medium::Viscous {
            reference_speed: sim::world::ground::VISCOUS_REFERENCE_SPEED,
        },
        _ => match physics.medium {
            m @ Medium::Wheels { .. } => m,
            _ => Medium::default(),
        },
    };
}

/// Shows the choice of solver (how the servos are modelled).
fn solver_ui(ui: &mut egui::Ui, physics: &mut PhysicsConfig) {
    let engine = &mut physics.integrator.engine;
    let engine_name = |engine: &Engine| match engine {
        Engine::Ideal => "ideal servos",
        Engine::Compliant => "compliant servos",
        Engine::Rapier => "rapier2d servos",
    };
    let solver = egui::ComboBox::from_label("solver")
        .selected_text(engine_name(engine))
        .show_ui(ui, |ui| {
            ui.selectable_value(engine, Engine::Ideal, "ideal servos")
                .on_hover_text(
                    "The joints follow the gait exactly: the robot moves as one shape-changing \
                     body, solved with the ground and the posts in one step. Fast (the default).",
                );
            ui.selectable_value(engine, Engine::Compliant, "compliant servos")
                .on_hover_text(
                    "The joints are sprung toward the gait, with the stiffness and torque limit \
                     of the servos section: the body gives way where it is pushed. About twice \
                     the ideal servos' cost.",
                );
            ui.selectable_value(engine, Engine::Rapier, "rapier2d servos")
                .on_hover_text(
                    "Thirteen bodies in rapier2d, each joint a stiff servo that tracks the gait \
                     to a fraction of a degree. More than ten times slower.",
                );
        });
    say_choice(&solver.response, "solver", engine_name(engine));
}

/// Shows the button back to the paper's set-up.
fn defaults_button(ui: &mut egui::Ui, physics: &mut PhysicsConfig) {
    if ui
        .button("Paper's defaults")
        .on_hover_text("Back to the paper's simulation set-up.")
        .clicked()
    {
        *physics = PhysicsConfig::default();
    }
}
