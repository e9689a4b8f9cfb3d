//! The Learn panel: short guided steps. Turning to a step sets up its scene (unless the user
//! keeps their own), and its text says what to look for there.

use crate::views::{View, Views};
use sim::physics::Engine;
use sim::world::{Density, RandomField};
use sim::{Give, PhysicsConfig, PostLayout, Servos};

/// What a step asks the lab to do when the user sets it up.
pub struct Action {
    /// The physics to load.
    pub physics: PhysicsConfig,
    /// Run an ensemble of this many trials (none: just the live snake).
    pub trials: Option<u64>,
    /// The windows to show; every other window is closed, so that none covers the step.
    pub views: Views,
}

struct Step {
    title: &'static str,
    text: &'static str,
    look_for: &'static str,
    posts: PostLayout,
    trials: Option<u64>,
    /// The windows the step shows.
    views: &'static [View],
    /// Compliant servos for the step; `None`: the paper's ideal servos.
    servos: Option<Servos>,
    /// Another body for the step, `(segments, waves on it)`; `None`: the paper's.
    body: Option<(usize, f64)>,
    /// Posts that yield for the step; `None`: the paper's fixed posts.
    give: Option<Give>,
}

/// How many steps Learn has.
pub const STEP_COUNT: usize = 11;

const STEPS: [Step; STEP_COUNT] = [
    Step {
        title: "What is an active collision?",
        text: "The snake robot drives itself: a wave of joint bends runs from head to tail and \
               pushes it forward on passive wheels. When its head meets a post, the drive keeps \
               pushing into the post. Nothing bounces, and momentum is not conserved: the \
               contact lasts until the robot's own wave turns the head away.",
        look_for: "Watch the head (the orange segment) reach the post: it stays on the post \
                   and slides round it while the post is ringed and a timer counts the contact, \
                   then leaves when the wave swings it away. The robot carries on turned, about \
                   26 degrees to its left.",
        posts: PostLayout::Single { radius: 0.0225 },
        trials: None,
        views: &[],
        servos: None,
        body: None,
        give: None,
    },
    Step {
        title: "Why the peak sits behind the post",
        text: "The lab runs 400 collisions from starts spread over the blue box, one \
               undulation deep and one swing wide. The map shows the fraction of trials whose \
               head crossed each 5 mm pixel.",
        look_for: "Most heads end up straight behind the post, not deflected to the sides: the \
                   scattering angle peaks at zero even for head collisions. Behind the post, \
                   dark 'images' of it, where few heads pass, repeat up the map once per \
                   undulation, the nearest the clearest.",
        posts: PostLayout::Single { radius: 0.0225 },
        trials: Some(400),
        views: &[],
        servos: None,
        body: None,
        give: None,
    },
    Step {
        title: "Contact duration sets the turn",
        text: "Each head collision is a state: where on the post the head arrived (phi) and \
               when in its wave (eta). The collision-state view colours each simulated trial by \
               omega tau, how long the head stayed in contact, in radians of the wave's cycle.",
        look_for: "Bright squares are long contacts (the colour bar under the map gives omega \
                   tau in radians). The longer the head is pinned, the further the wave turns \
                   the whole body before it lets go: the turn |theta| grows in a straight line \
                   with omega tau, and the line fitted to the trials is written under the \
                   map.",
        posts: PostLayout::Single { radius: 0.0225 },
        trials: Some(200),
        views: &[View::States],
        servos: None,
        body: None,
        give: None,
    },
    Step {
        title: "A particle explains the durations",
        text: "Replace the head by a disc as wide as the body, pushed along the path the head \
               would take without the post. On the post it slides without friction and leaves \
               as soon as its drive points outward. The map behind the points is this model's \
               omega tau for every state; grey states cannot happen.",
        look_for: "The head is pinned until the drive turns, so contacts last longest near the \
                   leading edge (phi near -90°), where the drive points straight into the post. \
                   There the model over-predicts: the real head slips back a little and grazes \
                   off. The dashed path in the arena is the model's head.",
        posts: PostLayout::Single { radius: 0.0225 },
        trials: Some(60),
        views: &[View::States],
        servos: None,
        body: None,
        give: None,
    },
    Step {
        title: "A row gives diffraction-like peaks",
        text: "Now a row of five posts with the paper's 6.9 cm gap. Each collision is still a \
               one-post collision, but neighbouring posts take over the starts that would have \
               grazed or missed the middle one, and those contacts last longer.",
        look_for: "Behind the row the heads leave in separate channels, like the orders of a \
                   diffraction pattern, and spread wider than behind one post. Try the 5.7 and \
                   9.0 cm gaps in the set-up: the narrower the gap, the wider the spread, close \
                   to 1/d.",
        posts: PostLayout::Row {
            count: 5,
            gap: 0.069,
            radius: 0.0225,
        },
        trials: Some(400),
        views: &[],
        servos: None,
        body: None,
        give: None,
    },
    Step {
        title: "Many posts: a random walk, and traps",
        text: "Rough terrain is many posts, met one after another. Far apart, each collision \
               turns the robot by an independent angle from the one-post distribution, so its \
               heading random-walks: the mean squared heading grows in a straight line with \
               the distance travelled. The lab first runs a few trials at one post, to predict \
               that line from single collisions alone, then sends robots through the field.",
        look_for: "In the Field window the simulated points climb about the dashed \
                   prediction. With 20 robots one wide turn moves them a lot, but the spread \
                   per metre fitted to them lies inside the prediction's interval (both are \
                   written under the chart). Deeper in, robots turned far aside have left the \
                   field by its sides, so those still in it are the straighter ones and the \
                   points fall back. Make the field denser in the set-up: collisions come so \
                   close together that they are no longer independent, the points leave the \
                   line, and more and more robots are trapped or slowed. In an aligned square \
                   lattice, the rows steer the robot instead.",
        posts: PostLayout::Random(RandomField {
            density: Density::AreaFraction(0.03),
            radius_min: 0.0225,
            radius_max: 0.0225,
            min_gap: 0.0,
            width: crate::setup::field::WIDTH,
            depth: 1.5,
            seed: 1,
        }),
        trials: Some(20),
        views: &[],
        servos: None,
        body: None,
        give: None,
    },
    Step {
        title: "Bodies that yield",
        text: "Until now the servos were ideal: the body's shape is the gait, whatever pushes on \
               it. Real motors are springs with a torque limit. Here every joint is a soft \
               spring of 0.5 N m per radian: the gait is only what each servo aims for, and a \
               push bends the joint away from it, more the harder the push.",
        look_for: "A dot on each joint reddens as the joint departs from the gait (full red at \
                   15 degrees). Running free, the soft joints lag the wave by a few degrees. \
                   When the head meets the post, the body gives way: its joints depart about \
                   twice as far while the post holds the head. In the set-up's servos section try weak \
                   motors, or drag the stiffness down, and replay a trial from the \
                   collision-state view to see each servo's torque and error.",
        posts: PostLayout::Single { radius: 0.0225 },
        trials: None,
        views: &[],
        servos: Some(Servos::SOFT),
        body: None,
        give: None,
    },
    Step {
        title: "Other bodies",
        text: "The body's Set-up section changes its segments, the waves it carries and its \
               sizes. What matters most is how far its segments swing either side of its path, \
               written under the sliders: 67 degrees on the paper's body. This body is half as \
               long again and carries one and a half waves: the paper's wave on a longer body, \
               so the same swing.",
        look_for: "It swims as fast as the paper's robot and meets the post the same way: about \
                   half its trials touch the head, for about as long, and theta_70 is close to \
                   the paper's 4 to 5 degrees. Now set one wave on it (k = 1): the segments swing \
                   100 degrees, contacts grow shorter and theta_70 more than doubles. Two waves \
                   on the paper's body swing only 35 degrees: the head stays on the post four \
                   times as long, yet theta_70 is only 6.5 degrees. Longer contacts turn the \
                   robot further only within one body.",
        posts: PostLayout::Single { radius: 0.0225 },
        trials: Some(300),
        views: &[],
        servos: None,
        body: Some((19, 1.5)),
        give: None,
    },
    Step {
        title: "Posts that give way",
        text: "This post is not fixed: it weighs 200 g and a spring of 100 N/m, with a damper, \
               holds it where it stood. Pushed, it gives way and springs back: a ring with a \
               cross marks where it stood, a dashed line its tether, a green line its path. \
               Under the Set-up's post contact, posts yield makes it stiffer or softer, or \
               lets it slide instead.",
        look_for: "The head still meets the post as often, but the post moves aside instead of \
                   turning the robot: theta_70 falls to about 2 degrees, half the fixed post's \
                   4, and the large deflections shrink with it (the 95th percentile of |theta| \
                   drops from 19 to 13 degrees). Make the spring 30 N/m and the robot barely turns; \
                   make it 10,000 N/m and it is the fixed post again. The softer the obstacle, \
                   the fewer the large scattering events.",
        posts: PostLayout::Single { radius: 0.0225 },
        trials: Some(300),
        views: &[],
        servos: None,
        body: None,
        // Damping ratio 0.5: 2 x 0.5 x sqrt(100 N/m x 0.2 kg) = 4.47 N s/m.
        give: Some(Give {
            mass: 0.2,
            floor_friction: 0.0,
            stiffness: 100.0,
            damping: 4.472_135_954_999_58,
        }),
    },
    Step {
        title: "Robots meeting robots",
        text: "The window beside the arena runs two robots whose paths cross at an angle, \
               trial after trial, each in its own colour: an active collision between like \
               individuals. The other robot is an obstacle that moves, and pushes back. \
               Choose a crowd to put up to 40 of them on a floor whose edges wrap round.",
        look_for: "Head-on (180 degrees) a meeting is like a post: both robots turn by about the \
                   same angle, theta_70 near 13 degrees, and the longer the heads touch, the \
                   more they turn. Crossing at 90 degrees they attract: each turns toward the \
                   side the other came from, by 11 degrees on average. At 45 degrees they fall \
                   in beside each other and travel on together. In a crowd, each robot turns \
                   about twice as fast as independent pair meetings would turn it.",
        posts: PostLayout::Single { radius: 0.0225 },
        trials: None,
        views: &[View::Robots],
        servos: None,
        body: None,
        give: None,
    },
    Step {
        title: "Build a lens for robots",
        text: "Posts can be laid out on purpose. The Design window searches for a chain of \
               four posts that sends as many robots as it can out through a window of headings \
               20 degrees wide around 30 degrees to the right. Press Search: each generation, \
               CMA-ES proposes eight layouts (and its mean), every one of them meets the same \
               16 robots, and the next generation moves toward the layouts that did best.",
        look_for: "The curve falls as the search learns: its best layouts soon send a quarter or \
                   more of the robots through, where one post sends almost none. When it has \
                   picked a layout, press Verify on fresh trials: the layout and four plain ones \
                   (no posts, one post, a row, a lattice) meet 200 new robots. The design lets \
                   37 % through [30.5, 43.5], every plain layout 4 % or fewer. It is a wall \
                   with the smallest gaps across the left half of the beam, slanted up to the \
                   right: the robots that meet it slide along it and leave its end turned \
                   toward the window.",
        posts: PostLayout::None,
        trials: None,
        views: &[View::Design],
        servos: None,
        body: None,
        give: None,
    },
];

/// The Learn panel's state: which step is shown, and whether turning the page keeps the
/// user's own set-up.
#[derive(Default)]
pub struct Learn {
    step: usize,
    keep: bool,
}

/// The status hook's key for each of the panel's buttons, and the name where it was drawn
/// this frame is noted under.
pub const BUTTONS: [(&str, &str); 3] = [
    ("learn-back-at", "learn back"),
    ("learn-next-at", "learn next"),
    ("learn-keep-at", "learn keep"),
];

impl Learn {
    /// The step shown, 1-based.
    pub fn step(&self) -> usize {
        self.step + 1
    }

    /// Shows the current step; returns what to set up when the user turns to a step (unless
    /// they keep their own set-up) or asks for this one.
    pub fn ui(&mut self, ui: &mut egui::Ui) -> Option<Action> {
        let turned = self.page_buttons(ui);
        let step = &STEPS[self.step.min(STEPS.len() - 1)];
        ui.heading(step.title);
        ui.label(step.text);
        ui.add_space(4.0);
        ui.label(egui::RichText::new("What to look for").strong());
        ui.label(step.look_for);
        ui.add_space(4.0);
        let what = match step.trials {
            Some(n) => format!("Set up this step again (runs {n} trials)"),
            None => "Set up this step again".to_string(),
        };
        let asked = ui
            .button(what)
            .on_hover_text(
                "Loads the step's posts (and servos and body) with the paper's gait and ground, shows its \
                 windows and fits the view. Results so far are cleared.",
            )
            .clicked();
        (asked || (turned && !self.keep)).then(|| action(step))
    }

    /// The step's number, *Back*, *Next* and the choice to keep one's own set-up; returns
    /// whether the page was turned.
    fn page_buttons(&mut self, ui: &mut egui::Ui) -> bool {
        let mut turned = false;
        ui.horizontal_wrapped(|ui| {
            ui.label(format!("Step {} of {}", self.step + 1, STEPS.len()));
            let back = ui.add_enabled(self.step > 0, egui::Button::new("‹ Back"));
            let next = ui.add_enabled(self.step + 1 < STEPS.len(), egui::Button::new("Next ›"));
            if back.clicked() {
                self.step -= 1;
                turned = true;
            }
            if next.clicked() {
                self.step += 1;
                turned = true;
            }
            let keep = ui.checkbox(&mut self.keep, "keep my set-up").on_hover_text(
                "Turn the pages without changing the arena. Unticked, each step sets \
                     itself up as you turn to it.",
            );
            for ((_, name), response) in BUTTONS.iter().zip([&back, &next, &keep]) {
                crate::widgets::noted::note(ui.ctx(), name, response.rect);
            }
        });
        turned
    }

    /// Goes to step `number` (1-based) and returns its set-up, or says why there is no such
    /// step.
    pub fn go_to(&mut self, number: usize) -> Result<Action, String> {
        let step = number
            .checked_sub(1)
            .and_then(|i| STEPS.get(i).map(|s| (i, s)))
            .ok_or_else(|| format!("there is no Learn step {number} (1 to {})", STEPS.len()))?;
        self.step = step.0;
        Ok(action(step.1))
    }
}

fn action(step: &Step) -> Action {
    let mut physics = PhysicsConfig {
        posts: step.posts.clone(),
        ..PhysicsConfig::default()
    };
    if let Some((segments, waves)) = step.body {
        physics.robot.joints = segments - 1;
        physics.gait.waves = waves;
    }
    physics.give = step.give;
    if let Some(servos) = step.servos {
        physics.integrator.engine = Engine::Compliant;
        physics.servos = servos;
    }
    Action {
        physics,
        trials: step.trials,
        views: step.views.iter().copied().collect(),
    }
}
