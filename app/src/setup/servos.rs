//! The set-up panel's servos section: presets (the paper's stiff servos, soft springs, weak
//! motors) and, on the compliant engine, the servos' stiffness, torque limit and damping, each
//! with its units and what it means.

use sim::physics::Engine;
use sim::{PhysicsConfig, Servos};

/// The stiffness slider's range, N m/rad (logarithmic).
const STIFFNESS: std::ops::RangeInclusive<f64> = 0.05..=1000.0;
/// The torque limit slider's range, N m.
const LIMIT: std::ops::RangeInclusive<f64> = 0.0..=0.5;
/// The damping slider's range, N m s/rad.
const DAMPING: std::ops::RangeInclusive<f64> = 0.0..=0.5;

/// A preset: its button, its tooltip, the engine, servos and time step it sets.
struct Preset {
    name: &'static str,
    tip: &'static str,
    engine: Engine,
    servos: Servos,
    /// The step, s: a torque limit that binds needs half the default one to converge
    /// (`docs/compliance.md`).
    dt: f64,
}

/// The default step, s.
const DT: f64 = 1.0 / 120.0;

const PRESETS: [Preset; 3] = [
    Preset {
        name: "Paper's stiff servos",
        tip: "Ideal servos: the joints follow the gait exactly, as the paper's robot and \
              simulation do (the default).",
        engine: Engine::Ideal,
        servos: Servos::PAPER,
        dt: DT,
    },
    Preset {
        name: "Soft springs",
        tip: "Compliant servos of 0.5 N m/rad: the free gait lags a few degrees, and a post \
              bends the body where it presses.",
        engine: Engine::Compliant,
        servos: Servos::SOFT,
        dt: DT,
    },
    Preset {
        name: "Weak motors",
        tip: "Stiff springs, but no servo gives more than 0.05 N m, a quarter of what the free \
              gait asks of the busiest joint: the wave is cut short and the robot slows. Steps \
              of 1/240 s, which a binding torque limit needs to converge (twice the cost).",
        engine: Engine::Compliant,
        servos: Servos::WEAK,
        dt: DT / 2.0,
    },
];

/// A slider over `value` in `range` with `decimals` decimals, shown at the value clamped to
/// the range and rounded as shown; `value` is written only when the user moves the slider by
/// at least a shown digit. Returns whether it was.
fn kept_slider(
    ui: &mut egui::Ui,
    enabled: bool,
    (value, range, decimals): (&mut f64, std::ops::RangeInclusive<f64>, usize),
    text: &str,
    tip: &str,
) -> bool {
    let shown = egui::emath::round_to_decimals(value.clamp(*range.start(), *range.end()), decimals);
    let mut moved_to = shown;
    let changed = ui
        .add_enabled(
            enabled,
            egui::Slider::new(&mut moved_to, range)
                .text(text)
                .fixed_decimals(decimals),
        )
        .on_hover_text(tip)
        .changed();
    let half_digit = 0.5 * 10f64.powi(-(decimals as i32));
    if changed && (moved_to - shown).abs() > half_digit * (1.0 + 1e-9) {
        *value = moved_to;
        true
    } else {
        false
    }
}

/// Whether `physics` is what `preset` sets.
fn is(physics: &PhysicsConfig, preset: &Preset) -> bool {
    physics.integrator.engine == preset.engine
        && physics.integrator.dt == preset.dt
        && (preset.engine != Engine::Compliant || physics.servos == preset.servos)
}

/// Shows the servos section for `physics`; the caller compares the physics before and after.
pub fn ui(ui: &mut egui::Ui, physics: &mut PhysicsConfig) {
    ui.label(egui::RichText::new("Servos").strong())
        .on_hover_text(
            "Each joint's motor pulls it toward the gait's angle. Stiff servos hold the shape \
             whatever pushes on it; compliant ones give way where the body is pushed.",
        );
    ui.horizontal_wrapped(|ui| {
        for preset in &PRESETS {
            if ui
                .selectable_label(is(physics, preset), preset.name)
                .on_hover_text(preset.tip)
                .clicked()
            {
                physics.integrator.engine = preset.engine;
                physics.servos = preset.servos;
                physics.integrator.dt = preset.dt;
            }
        }
    });
    if physics.integrator.engine != Engine::Compliant {
        ui.weak(
            "The shape is the gait exactly. Pick soft springs, weak motors or the compliant \
             solver to let the joints yield; a dot on each joint of the live snake then \
             reddens as the joint departs from the gait.",
        );
        return;
    }
    let servos = &mut physics.servos;
    let mut stiffness = servos.stiffness.clamp(*STIFFNESS.start(), *STIFFNESS.end());
    if ui
        .add(
            egui::Slider::new(&mut stiffness, STIFFNESS)
                .logarithmic(true)
                .text("stiffness k (N m/rad)"),
        )
        .on_hover_text(
            "The torque a servo gives back per radian its joint is pushed off the gait. At \
             50 N m/rad the free gait tracks to a twentieth of a degree; below about \
             0.5 N m/rad the ground alone bends the wave.",
        )
        .changed()
    {
        servos.stiffness = stiffness;
    }
    // The sliders work on copies, written back only when the user moves them: a value from
    // a link outside a slider's range, or with more digits than it shows (still valid), is
    // kept as it came, not clamped or rounded by being shown.
    let mut limited = servos.torque_limit.is_some();
    let mut limit = servos.torque_limit.unwrap_or(0.2);
    let (mut toggled, mut moved) = (false, false);
    ui.horizontal(|ui| {
        toggled = ui
            .checkbox(&mut limited, "torque limit")
            .on_hover_text("Cap each servo's torque, as a real motor's stall torque does.")
            .changed();
        moved = kept_slider(
            ui,
            limited,
            (&mut limit, LIMIT, 3),
            "N m",
            "The most torque a servo gives. The free gait asks up to about 0.2 N m of the \
             busiest joint; at 0 the body is limp and does not move.",
        );
    });
    if toggled || moved {
        servos.torque_limit = limited.then_some(limit);
    }
    kept_slider(
        ui,
        true,
        (&mut servos.damping, DAMPING, 3),
        "damping (N m s/rad)",
        "The torque per rad/s of rate error: it settles the springs' swings.",
    );
    if servos.torque_limit.is_some() && physics.integrator.dt > DT / 2.0 {
        ui.weak(
            "A torque limit that binds needs steps of 1/240 s to converge; at 1/120 s the \
             weak motors run 5 % fast (docs/compliance.md). The weak motors preset sets it.",
        );
    }
    let servos = &mut physics.servos;
    ui.checkbox(&mut servos.self_contact, "segments touch each other")
        .on_hover_text(
            "Segments that are not neighbours push each other apart, so a body bent out of \
             shape does not pass through itself.",
        );
    ui.weak(format!(
        "The dot on each joint of the live snake reddens as the joint departs from the gait \
         (full red at {:.0}°).",
        crate::arena::FULL_RED_DEG
    ));
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A set-up from a link with servo values outside the sliders' ranges (but valid) is shown
    /// without being changed.
    #[test]
    fn showing_the_section_changes_nothing() {
        // Outside the ranges, and inside them with more digits than the sliders show.
        for (damping, limit, stiffness) in [(2.0, 5.0, 5000.0), (0.012_345_6, 0.012_345_6, 3.333_3)]
        {
            let mut physics = PhysicsConfig::default();
            physics.integrator.engine = Engine::Compliant;
            physics.servos.damping = damping;
            physics.servos.torque_limit = Some(limit);
            physics.servos.stiffness = stiffness;
            physics.validate().expect("valid");
            let before = physics.clone();
            let ctx = egui::Context::default();
            for _ in 0..3 {
                let mut output = ctx.run_ui(egui::RawInput::default(), |frame| {
                    ui(frame, &mut physics);
                });
                // No renderer here to take the textures.
                output.textures_delta.clear();
            }
            assert_eq!(physics, before);
        }
    }

    #[test]
    fn each_preset_is_valid_and_recognised_as_itself_alone() {
        for (k, preset) in PRESETS.iter().enumerate() {
            let mut physics = PhysicsConfig::default();
            physics.integrator.engine = preset.engine;
            physics.servos = preset.servos;
            physics.integrator.dt = preset.dt;
            physics.validate().expect("valid");
            for (j, other) in PRESETS.iter().enumerate() {
                assert_eq!(
                    is(&physics, other),
                    j == k,
                    "{} as {}",
                    preset.name,
                    other.name
                );
            }
        }
        assert!(is(&PhysicsConfig::default(), &PRESETS[0]));
        assert_eq!(PRESETS[0].dt, sim::Integrator::default().dt);
    }
}
