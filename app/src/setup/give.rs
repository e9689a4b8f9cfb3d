//! The set-up's section on posts that yield: fixed (the paper's), tethered (a mass on a spring
//! and damper that springs back) or sliding (a mass pushed along the floor against its
//! friction), with the mass, the tether's stiffness and damping ratio, and the floor's friction.

use crate::setup::inputs::{log_slider, say_choice, slider};
use sim::physics::Engine;
use sim::world::Obstacle;
use sim::{Give, PhysicsConfig};

/// What a post does when pushed.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Kind {
    Fixed,
    Tethered,
    Sliding,
}

impl Kind {
    /// What `give` makes a post: a tether, with floor friction or without, is tethered.
    fn of(give: Option<Give>) -> Self {
        match give {
            None => Self::Fixed,
            Some(g) if g.stiffness > 0.0 => Self::Tethered,
            Some(_) => Self::Sliding,
        }
    }

    fn name(self) -> &'static str {
        match self {
            Self::Fixed => "fixed",
            Self::Tethered => "tethered",
            Self::Sliding => "sliding",
        }
    }

    fn describe(self) -> &'static str {
        match self {
            Self::Fixed => "Rigid and immovable, as in the paper.",
            Self::Tethered => {
                "Held where it stands by a spring and a damper: pushed, it gives way and \
                 springs back."
            }
            Self::Sliding => {
                "Free on the floor: pushed harder than its friction, it slides, and stays \
                 where it stops."
            }
        }
    }

    /// The give a post of this kind starts with when chosen.
    fn start(self) -> Option<Give> {
        match self {
            Self::Fixed => None,
            // On a frictionless floor, until the friction slider says otherwise.
            Self::Tethered => Some(Give::tethered(0.2, 100.0, 0.5)),
            Self::Sliding => Some(Give::sliding(0.2, 0.3)),
        }
    }
}

/// The name of what `give` makes a post: fixed, tethered or sliding.
pub fn name_of(give: Option<Give>) -> &'static str {
    Kind::of(give).name()
}

/// Shows how the posts yield and writes it into `physics`.
pub fn ui(ui: &mut egui::Ui, physics: &mut PhysicsConfig) {
    let tip = "What a post does when the robot pushes it. docs/obstacles.md has the study: the \
               softer or lighter the post, the fewer the large deflections.";
    let fixed = (Kind::Fixed.name(), Kind::Fixed.describe());
    choose(ui, ("posts yield", tip), fixed, &mut physics.give);
    if physics.any_yields() && physics.integrator.engine != Engine::Ideal {
        ui.colored_label(
            ui.visuals().warn_fg_color,
            "Posts that yield run with ideal servos only: choose them under solver, or fixed \
             posts.",
        );
    }
}

/// Shows how one obstacle yields, and writes it into `obstacle`: as every post does, fixed
/// (whatever every post does), or tethered or sliding its own way. Returns whether it changed.
pub fn own_ui(ui: &mut egui::Ui, obstacle: &mut Obstacle) -> bool {
    const EVERY: &str = "as every post";
    let before = (obstacle.fixed, obstacle.give);
    let was = if obstacle.fixed {
        Kind::Fixed.name()
    } else if obstacle.give.is_none() {
        EVERY
    } else {
        Kind::of(obstacle.give).name()
    };
    let mut chosen = was;
    let shown = egui::ComboBox::from_label("it yields")
        .selected_text(chosen)
        .show_ui(ui, |ui| {
            ui.selectable_value(&mut chosen, EVERY, EVERY)
                .on_hover_text("As every post does, under post contact.");
            for k in [Kind::Fixed, Kind::Tethered, Kind::Sliding] {
                ui.selectable_value(&mut chosen, k.name(), k.name())
                    .on_hover_text(k.describe());
            }
        });
    say_choice(&shown.response, "it yields", chosen);
    shown.response.on_hover_text(
        "How this one gives way when pushed, in place of how every post does (under post \
         contact).",
    );
    if chosen != was {
        let kind = [Kind::Fixed, Kind::Tethered, Kind::Sliding]
            .into_iter()
            .find(|k| k.name() == chosen);
        obstacle.fixed = kind == Some(Kind::Fixed);
        obstacle.give = kind.and_then(Kind::start);
    }
    if let Some(give) = &mut obstacle.give {
        give_ui(ui, Kind::of(Some(*give)), give);
    }
    (obstacle.fixed, obstacle.give) != before
}

/// Shows the choice named `label` (with its tooltip) of how a post yields, `give`, with its
/// sliders; no give is called `none` (its name and what it means). Returns whether it
/// changed.
pub fn choose(
    ui: &mut egui::Ui,
    (label, tip): (&str, &str),
    none: (&str, &str),
    give: &mut Option<Give>,
) -> bool {
    let before = *give;
    let was = Kind::of(*give);
    let mut kind = was;
    let name = |k: Kind| if k == Kind::Fixed { none.0 } else { k.name() };
    let describe = |k: Kind| {
        if k == Kind::Fixed {
            none.1
        } else {
            k.describe()
        }
    };
    let shown = egui::ComboBox::from_label(label)
        .selected_text(name(kind))
        .show_ui(ui, |ui| {
            for k in [Kind::Fixed, Kind::Tethered, Kind::Sliding] {
                ui.selectable_value(&mut kind, k, name(k))
                    .on_hover_text(describe(k));
            }
        });
    say_choice(&shown.response, label, name(kind));
    shown.response.on_hover_text(tip);
    if kind != was {
        *give = kind.start();
    }
    if let Some(g) = give {
        give_ui(ui, kind, g);
    }
    *give != before
}

/// The sliders of a post that yields as `kind`.
fn give_ui(ui: &mut egui::Ui, kind: Kind, give: &mut Give) {
    // The tether keeps its damping ratio as the mass or the spring changes.
    let ratio = give.damping_ratio();
    if log_slider(
        ui,
        (&mut give.mass, 0.01..=10.0, 2),
        "post mass (kg)",
        "Each post's mass. The robot weighs about 0.9 kg; a post as heavy as a few robots \
         barely moves when pushed.",
    ) && kind == Kind::Tethered
    {
        *give = give.with_damping_ratio(ratio);
    }
    if kind == Kind::Tethered {
        let mut stiffness = give.stiffness;
        if log_slider(
            ui,
            (&mut stiffness, 1.0..=1e6, 0),
            "tether stiffness (N/m)",
            "The spring that holds the post where it stood. At 1e6 N/m the post is as good \
             as fixed; at 10 N/m the robot's push moves it centimetres.",
        ) {
            give.stiffness = stiffness;
            *give = give.with_damping_ratio(ratio);
        }
        let mut zeta = ratio;
        if slider(
            ui,
            (&mut zeta, 0.0..=2.0, 2),
            "tether damping ratio",
            "The tether's damper, as a share of the one that just stops the post ringing \
             (1): at 0 the post rings after a push, above 1 it creeps back.",
        ) {
            *give = give.with_damping_ratio(zeta);
        }
    }
    slider(
        ui,
        (&mut give.floor_friction, 0.0..=1.0, 2),
        "floor friction μ",
        "Coulomb friction between the post and the floor: the post slides only when pushed \
         (or pulled by its tether) harder than μ times its weight, and creeps below that.",
    );
}
