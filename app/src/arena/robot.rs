//! The robot as the real one looks: each segment a rounded box over its joint disc, the head
//! segment in its own colour; the posts it touches lit, and the head's contact timer.

use egui::{Color32, Pos2, Shape, Stroke, Vec2};
use sim::Simulation;
use sim::glam::DVec2;

/// The head segment's colour, and the trail's and the lit post's.
pub const HEAD: Color32 = Color32::from_rgb(230, 120, 40);
/// The colour of a contact force on a post, here and in the trial inspector's force chart.
pub const FORCE: Color32 = crate::widgets::colours::rgb(sim::io::palette::okabe_ito::PURPLE);

/// Points round a rounded rectangle centred on `mid`, its long axis along `axis`, with half
/// sizes `along` and `across` and corners of `radius`, in world coordinates.
fn rounded_box(mid: DVec2, axis: DVec2, along: f64, across: f64, radius: f64) -> Vec<DVec2> {
    const ARC: usize = 4;
    let radius = radius.min(along).min(across);
    let side = axis.perp();
    let mut points = Vec::with_capacity(4 * (ARC + 1));
    // The corners in turn, counter-clockwise from (+along, +across).
    for (k, (a, c)) in [(1.0, 1.0), (-1.0, 1.0), (-1.0, -1.0), (1.0, -1.0)]
        .into_iter()
        .enumerate()
    {
        let centre = mid + axis * (a * (along - radius)) + side * (c * (across - radius));
        for j in 0..=ARC {
            let angle = (k as f64 + j as f64 / ARC as f64) * std::f64::consts::FRAC_PI_2;
            points.push(centre + (axis * angle.cos() + side * angle.sin()) * radius);
        }
    }
    points
}

/// Draws the robot of `sim`; `to` maps world points to the screen at `scale` points per m.
pub fn draw(
    painter: &egui::Painter,
    sim: &Simulation,
    to: impl Fn(DVec2) -> Pos2,
    scale: f32,
    visuals: &egui::Visuals,
) {
    let (body, joint) = if visuals.dark_mode {
        (
            Color32::from_rgb(90, 160, 220),
            Color32::from_rgb(50, 95, 140),
        )
    } else {
        (
            Color32::from_rgb(40, 110, 185),
            Color32::from_rgb(20, 60, 110),
        )
    };
    let outline = Stroke::new(1.0, visuals.strong_text_color());
    let shapes = sim.shapes();
    let errors = tracking_errors(sim);
    // The joint discs first, so that the boxes lie over them as the brackets do on the robot.
    for (k, shape) in shapes.iter().enumerate() {
        let (centre, axis) = sim.segment_pose(k);
        for (d, disc) in shape.discs.iter().enumerate() {
            // A segment's first disc (but the head's nose) is its front joint's: reddened as
            // that joint departs from the gait.
            let colour = match (k, &errors) {
                (0, _) => HEAD,
                (k, Some(errors)) if d == 0 => error_colour(joint, errors[k - 1]),
                _ => joint,
            };
            painter.circle(
                to(centre + axis * disc.offset),
                disc.radius as f32 * scale,
                colour,
                outline,
            );
        }
    }
    for (k, shape) in shapes.iter().enumerate() {
        let (centre, axis) = sim.segment_pose(k);
        let points = rounded_box(
            centre + axis * shape.box_offset,
            axis,
            shape.box_half_length,
            shape.half_width,
            shape.half_width * 0.6,
        );
        painter.add(Shape::convex_polygon(
            points.into_iter().map(&to).collect(),
            if k == 0 { HEAD } else { body },
            outline,
        ));
    }
    // Over the boxes, a dot at each joint in the colour of its departure from the gait.
    if let Some(errors) = &errors {
        for (k, error) in errors.iter().enumerate() {
            let radius = shapes[k + 1].discs[0].radius as f32 * scale * 0.5;
            painter.circle(
                to(sim.joint_position(k + 1)),
                radius.max(2.5),
                error_colour(joint, *error),
                outline,
            );
        }
    }
    // The head point, where trails and measurements are taken.
    let head = to(sim.head());
    painter.circle(head, 3.5, visuals.extreme_bg_color, outline);
}

/// The tracking error at which a joint is drawn full red, degrees.
pub const FULL_RED_DEG: f64 = 15.0;

/// Each joint's departure from the gait now, |measured - commanded| in degrees, joint 1 first;
/// `None` on an engine whose shape is the gait by construction.
pub fn tracking_errors(sim: &Simulation) -> Option<Vec<f64>> {
    Some(
        sim.joint_errors()?
            .into_iter()
            .map(|e| e.abs().to_degrees())
            .collect(),
    )
}

/// `base` reddened toward vermillion as `error` (degrees) goes to [`FULL_RED_DEG`].
fn error_colour(base: Color32, error: f64) -> Color32 {
    let red = crate::widgets::colours::rgb(sim::io::palette::okabe_ito::VERMILLION);
    let t = (error / FULL_RED_DEG).clamp(0.0, 1.0) as f32;
    let mix = |a: u8, b: u8| (f32::from(a) + (f32::from(b) - f32::from(a)) * t).round() as u8;
    Color32::from_rgb(
        mix(base.r(), red.r()),
        mix(base.g(), red.g()),
        mix(base.b(), red.b()),
    )
}

/// Lights the posts `sim`'s robot touches: a ring round each, the head's in [`HEAD`] and
/// thicker. `place` gives a post's centre and radius on the screen.
pub fn lit_posts(
    painter: &egui::Painter,
    sim: &Simulation,
    place: impl Fn(usize) -> Option<(Pos2, f32)>,
    visuals: &egui::Visuals,
) {
    for contact in sim.contacts() {
        let Some((centre, radius)) = place(contact.post) else {
            continue;
        };
        let stroke = if contact.segment == 0 {
            Stroke::new(4.0, HEAD)
        } else {
            Stroke::new(2.0, visuals.strong_text_color())
        };
        painter.circle_stroke(centre, radius + 2.0, stroke);
    }
}

/// How long a velocity arrow is: the distance the segment covers in this time, s.
pub const VELOCITY_ARROW_S: f64 = 1.0;
/// How long a force arrow is, m of the arena per N.
pub const FORCE_ARROW_M_PER_N: f64 = 0.2;

/// An arrow from `from` by `by` (world), with a head `tip` points long.
fn arrow(painter: &egui::Painter, (from, to_): (Pos2, Pos2), stroke: Stroke, tip: f32) {
    let d = to_ - from;
    if d.length() < 1.0 {
        return;
    }
    painter.line_segment([from, to_], stroke);
    let back = -d.normalized() * tip;
    let side = egui::vec2(-back.y, back.x) * 0.5;
    painter.line_segment([to_, to_ + back + side], stroke);
    painter.line_segment([to_, to_ + back - side], stroke);
}

/// The forces overlay, as in the paper's figure of one undulation cycle: each segment's
/// velocity (the distance it covers in [`VELOCITY_ARROW_S`]) and the ground's force on it,
/// and each post contact's force on the post with its size in N ([`FORCE_ARROW_M_PER_N`]).
pub fn forces(
    painter: &egui::Painter,
    sim: &Simulation,
    to: impl Fn(DVec2) -> Pos2,
    visuals: &egui::Visuals,
) {
    let velocity = Stroke::new(
        2.0,
        crate::widgets::colours::rgb(sim::io::palette::okabe_ito::SKY_BLUE),
    );
    let ground = Stroke::new(
        2.0,
        crate::widgets::colours::rgb(sim::io::palette::okabe_ito::VERMILLION),
    );
    for k in 0..sim.shapes().len() {
        let (centre, _) = sim.segment_pose(k);
        let v = sim.segment_velocity(k) * VELOCITY_ARROW_S;
        arrow(painter, (to(centre), to(centre + v)), velocity, 7.0);
        let f = sim.ground_force(k) * FORCE_ARROW_M_PER_N;
        arrow(painter, (to(centre), to(centre + f)), ground, 7.0);
    }
    let ink = Stroke::new(3.0, FORCE);
    for contact in sim.contacts() {
        // The post's share: the opposite of the force on the segment.
        let on_post = -contact.force;
        let end = contact.point + on_post * FORCE_ARROW_M_PER_N;
        arrow(painter, (to(contact.point), to(end)), ink, 9.0);
        painter.text(
            to(end) + Vec2::new(4.0, -4.0),
            egui::Align2::LEFT_BOTTOM,
            format!("{:.2} N", on_post.length()),
            egui::FontId::proportional(13.0),
            visuals.strong_text_color(),
        );
    }
}

/// The head's contact timer beside the head, inside `area`: tau in s and omega tau in rad.
pub fn contact_timer(
    painter: &egui::Painter,
    (head, area): (Pos2, egui::Rect),
    tau: f64,
    omega: f64,
    visuals: &egui::Visuals,
) {
    let text = format!(
        "head on the post: τ = {tau:.2} s, ωτ = {:.2} rad",
        omega * tau
    );
    let galley = painter.layout_no_wrap(
        text,
        egui::FontId::proportional(14.0),
        visuals.strong_text_color(),
    );
    // To the head's upper right, or its left where the right has no room.
    let mut at = head + Vec2::new(18.0, -28.0);
    if at.x + galley.size().x + 4.0 > area.right() {
        at.x = head.x - 18.0 - galley.size().x;
    }
    // Inside the arena; where the arena is narrower than the label (a phone held upright), at
    // its left edge. `clamp` would panic with its bounds crossed.
    let lo = area.min + Vec2::splat(4.0);
    let hi = (area.max - galley.size() - Vec2::splat(4.0)).max(lo);
    let at = at.clamp(lo, hi);
    let back = egui::Rect::from_min_size(at, galley.size()).expand(4.0);
    painter.rect_filled(back, 3.0, visuals.extreme_bg_color.gamma_multiply(0.9));
    painter.rect_stroke(back, 3.0, Stroke::new(1.5, HEAD), egui::StrokeKind::Outside);
    painter.galley(at, galley, visuals.strong_text_color());
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_joint_reddens_with_its_error_and_stops_at_full_red() {
        let base = Color32::from_rgb(20, 60, 110);
        let red = crate::widgets::colours::rgb(sim::io::palette::okabe_ito::VERMILLION);
        assert_eq!(error_colour(base, 0.0), base);
        assert_eq!(error_colour(base, FULL_RED_DEG), red);
        assert_eq!(error_colour(base, 3.0 * FULL_RED_DEG), red);
        let half = error_colour(base, FULL_RED_DEG / 2.0);
        assert!(half.r() > base.r() && half.r() < red.r(), "{half:?}");
    }

    #[test]
    fn only_a_compliant_robot_has_tracking_errors() {
        let mut physics = sim::PhysicsConfig::default();
        let start = sim::StartPose {
            head: DVec2::ZERO,
            heading: 0.0,
        };
        let ideal = Simulation::new(physics.clone(), start).expect("valid");
        assert_eq!(tracking_errors(&ideal), None);
        physics.integrator.engine = sim::Engine::Compliant;
        physics.servos = sim::Servos::WEAK;
        let mut weak = Simulation::new(physics, start).expect("valid");
        while weak.time() < 3.0 {
            weak.step().expect("finite");
        }
        let errors = tracking_errors(&weak).expect("tracked");
        assert_eq!(errors.len(), 12);
        assert!(errors.iter().any(|e| *e > 1.0), "{errors:?}");
    }

    #[test]
    fn a_rounded_box_stays_inside_its_rectangle_and_reaches_its_sides() {
        let axis = DVec2::new(0.6, 0.8);
        let points = rounded_box(DVec2::new(1.0, 2.0), axis, 0.04, 0.02, 0.012);
        let (mut most_along, mut most_across) = (0.0f64, 0.0f64);
        for p in &points {
            let d = *p - DVec2::new(1.0, 2.0);
            let (a, c) = (d.dot(axis), d.dot(axis.perp()));
            assert!(
                a.abs() <= 0.04 + 1e-12 && c.abs() <= 0.02 + 1e-12,
                "{a} {c}"
            );
            most_along = most_along.max(a.abs());
            most_across = most_across.max(c.abs());
        }
        assert!((most_along - 0.04).abs() < 1e-12);
        assert!((most_across - 0.02).abs() < 1e-12);
        // The corners are cut: no point sits at a rectangle's corner.
        assert!(points.iter().all(|p| {
            let d = *p - DVec2::new(1.0, 2.0);
            d.dot(axis).abs() < 0.04 - 1e-6 || d.dot(axis.perp()).abs() < 0.02 - 1e-6
        }));
    }
}
