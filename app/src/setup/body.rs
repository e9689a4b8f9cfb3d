//! The set-up's body section: a named body or a custom one, its segments and the waves on it,
//! and its sizes (segment length, width, head and tail), each change shown at once on the
//! live snake, drawn to scale in the arena.

use crate::setup::inputs::{say_choice, slider};
use sim::{Body, PhysicsConfig, Robot};

/// Shows the choice of body, a named one or a custom one (set by a link, a file or the
/// sliders), and writes a named one into `physics`.
pub fn ui(ui: &mut egui::Ui, physics: &mut PhysicsConfig) {
    let name = |body: Option<Body>| match body {
        Some(Body::Paper) => "paper's sim",
        Some(Body::Robot) => "real robot",
        None => "custom",
    };
    let was = physics.body();
    let mut body = was;
    let shown = egui::ComboBox::from_label("body")
        .selected_text(name(body))
        .show_ui(ui, |ui| {
            for named in Body::ALL {
                ui.selectable_value(&mut body, Some(named), name(Some(named)))
                    .on_hover_text(named.describe());
            }
        });
    say_choice(&shown.response, "body", name(body));
    if body != was
        && let Some(body) = body
    {
        *physics = physics.clone().with_body(body);
    }
    shape_ui(ui, physics);
    egui::CollapsingHeader::new("body sizes")
        .id_salt("body sizes")
        .show(ui, |ui| sizes_ui(ui, &mut physics.robot));
}

/// Segments, head and tail included, that the body's slider offers.
const SEGMENTS: std::ops::RangeInclusive<f64> = 5.0..=40.0;

/// The body's length in segments and the number of waves on it: changing either makes the
/// body a custom one.
fn shape_ui(ui: &mut egui::Ui, physics: &mut PhysicsConfig) {
    let mut segments = (physics.robot.joints + 1) as f64;
    let long = 100.0 * physics.robot.body_length();
    if slider(
        ui,
        (&mut segments, SEGMENTS, 0),
        format!("segments ({long:.0} cm long)"),
        "How many segments the body has, head and tail included, each as long as the \
         body's segments. The paper's robot has 13. Very short bodies barely move: five \
         segments carrying one wave advance under 1 cm a cycle.",
    ) {
        physics.robot.joints = (segments.round() as usize).saturating_sub(1);
    }
    let mut waves = physics.gait.waves;
    if slider(
        ui,
        (&mut waves, 0.5..=3.0, 2),
        "waves on the body (k)",
        "How many wavelengths of the bend fit on the body at once: joint i bends as \
         zeta_max sin(2 pi k i / N - 2 pi f t). The paper's robot carries one. Its segments \
         then swing 67° either side of its path; fewer waves or more segments swing them \
         further, and past about 90° the body curls back on itself.",
    ) {
        physics.gait.waves = waves;
    }
    let swing = physics
        .gait
        .tangent_amplitude(physics.robot.joints)
        .to_degrees();
    let text = if swing > 360.0 {
        "Its segments swing more than a full turn about its path: it curls up.".to_string()
    } else if swing > 90.0 {
        format!("Its segments swing ±{swing:.0}° about its path: it curls back on itself.")
    } else {
        format!("Its segments swing ±{swing:.0}° about its path.")
    };
    ui.label(text).on_hover_text(
        "The joint bends add up along the body: each segment's direction swings by \
             zeta_max / (2 sin(pi k / N)) either side of the body's mean direction.",
    );
}

/// The sizes, each in cm: changing one makes the body a custom one. The density is kept, so
/// the mass follows the size.
fn sizes_ui(ui: &mut egui::Ui, robot: &mut Robot) {
    let cm = |m: f64| m * 100.0;
    let mut value = cm(robot.segment_length);
    if slider(
        ui,
        (&mut value, 2.0..=10.0, 1),
        "segment length (cm)",
        "Each interior segment's length, joint to joint: 5.1 cm in the paper's simulation, \
         5.8 cm on the real robot.",
    ) {
        robot.segment_length = value / 100.0;
    }
    let mut value = cm(robot.width);
    if slider(
        ui,
        (&mut value, 1.5..=6.0, 1),
        "width (cm)",
        "The body's width: 3.2 cm in the paper's simulation, 3.7 cm on the real robot. The \
         discs at the joints keep their size against it.",
    ) {
        robot.set_width(value / 100.0);
    }
    let mut value = cm(robot.head_length);
    if slider(
        ui,
        (&mut value, 3.0..=12.0, 1),
        "head length (cm)",
        "The head, from its nose tip to the first joint: 6.0 cm on both bodies.",
    ) {
        robot.head_length = value / 100.0;
        robot.nose_radius = robot.nose_radius.min(robot.head_length / 2.0);
    }
    let mut value = cm(robot.nose_radius);
    let most = cm(robot.head_length / 2.0).max(0.5);
    if slider(
        ui,
        (&mut value, 0.5..=most, 2),
        "nose radius (cm)",
        "The round nose's radius, at most half the head's length: 1.92 cm in the paper's \
         simulation. A blunter nose meets the post further from the body's axis.",
    ) {
        robot.nose_radius = value / 100.0;
    }
    let mut value = cm(robot.tail_length);
    if slider(
        ui,
        (&mut value, 3.0..=15.0, 1),
        "tail length (cm)",
        "The tail, from the last joint to its tip: 7.5 cm on both bodies.",
    ) {
        robot.tail_length = value / 100.0;
        robot.tail_radius = robot.tail_radius.min(robot.tail_length / 2.0);
    }
    let mut value = cm(robot.tail_radius);
    let most = cm(robot.tail_length / 2.0).max(0.5);
    if slider(
        ui,
        (&mut value, 0.5..=most, 2),
        "tail cap radius (cm)",
        "The round tail cap's radius, at most half the tail's length: 1.8 cm.",
    ) {
        robot.tail_radius = value / 100.0;
    }
}
