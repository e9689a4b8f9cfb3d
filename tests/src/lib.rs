//! Shared helpers for the cross-crate tests in `tests/tests/`, native and wasm32.

use sim::glam::DVec2;
use sim::physics::{Engine, StartPose};
use sim::{PhysicsConfig, Simulation};

/// A start that sends the head into the single default post within a few seconds.
pub fn collision_start() -> StartPose {
    StartPose {
        head: DVec2::new(-0.10, -0.12),
        heading: 65f64.to_radians(),
    }
}

/// Steps the default single-post scene `steps` times and folds every segment's position and
/// axis, bit for bit, into an FNV-1a hash. Also returns how many steps had a post contact.
pub fn fingerprint(steps: usize) -> (u64, usize) {
    fingerprint_with(Engine::default(), steps)
}

/// [`fingerprint`] with the robot stepped by `engine`.
pub fn fingerprint_with(engine: Engine, steps: usize) -> (u64, usize) {
    let mut config = PhysicsConfig::default();
    config.integrator.engine = engine;
    fingerprint_of(config, steps)
}

/// The default physics with the compliant engine's servos soft and torque-limited (0.5 N m/rad,
/// at most 0.07 N m): every path of that engine (springs, held torques, self-contact).
pub fn compliant_physics() -> PhysicsConfig {
    let mut config = PhysicsConfig::default();
    config.integrator.engine = Engine::Compliant;
    config.servos = sim::Servos {
        torque_limit: Some(0.07),
        ..sim::Servos::SOFT
    };
    config
}

/// The default physics with its post yielding every way at once: 0.2 kg, sliding against
/// floor friction 0.3, on a 20 N/m tether with a damper of 0.5 N s/m.
pub fn yielding_physics() -> PhysicsConfig {
    PhysicsConfig {
        give: Some(sim::Give {
            mass: 0.2,
            floor_friction: 0.3,
            stiffness: 20.0,
            damping: 0.5,
        }),
        ..PhysicsConfig::default()
    }
}

/// The default physics among obstacles of three shapes: a box turned 30° where the default
/// post stands, a wall behind it and to its left, and an ellipse to its right (the
/// wall and the ellipse are where a head that misses the box may meet them).
pub fn shapes_physics() -> PhysicsConfig {
    use sim::world::{Obstacle, Shape};
    let obstacles = vec![
        Obstacle {
            centre: DVec2::ZERO,
            shape: Shape::Rectangle {
                length: 0.06,
                width: 0.04,
                angle: 30f64.to_radians(),
            },
            give: None,
            fixed: false,
        },
        Obstacle {
            centre: DVec2::new(-0.15, 0.25),
            shape: Shape::Wall {
                length: 0.3,
                thickness: 0.02,
                angle: 0.2,
            },
            give: None,
            fixed: false,
        },
        Obstacle {
            centre: DVec2::new(0.14, 0.12),
            shape: Shape::Ellipse {
                a: 0.04,
                b: 0.02,
                angle: 1.0,
            },
            give: None,
            fixed: false,
        },
    ];
    PhysicsConfig {
        posts: sim::PostLayout::Obstacles { obstacles },
        ..PhysicsConfig::default()
    }
}

/// [`fingerprint`] of `config`'s scene; each step also folds in the servos' torques and,
/// when posts yield, where they are.
pub fn fingerprint_of(config: PhysicsConfig, steps: usize) -> (u64, usize) {
    let Ok(mut sim) = Simulation::new(config, collision_start()) else {
        return (0, 0);
    };
    let mut hash: u64 = 0xcbf2_9ce4_8422_2325;
    let mut fold = |x: f64| {
        for byte in x.to_bits().to_le_bytes() {
            hash ^= u64::from(byte);
            hash = hash.wrapping_mul(0x0000_0100_0000_01b3);
        }
    };
    let mut contact_steps = 0;
    for _ in 0..steps {
        if sim.step().is_err() {
            return (0, contact_steps);
        }
        contact_steps += usize::from(!sim.contacts().is_empty());
        for k in 0..sim.shapes().len() {
            let (centre, axis): (DVec2, DVec2) = sim.segment_pose(k);
            for x in [centre.x, centre.y, axis.x, axis.y] {
                fold(x);
            }
        }
        for &tau in sim.servo_torques() {
            fold(tau);
        }
        if sim.post_velocities().is_some() {
            for post in sim.posts() {
                fold(post.centre.x);
                fold(post.centre.y);
            }
        }
    }
    (hash, contact_steps)
}

/// The [`sim::Ensemble::fingerprint`] of the first `trials` trials of the default
/// single-post set-up from seed 3: every measured quantity (angles, windows, states), so that
/// native and wasm32 are checked to give the same *records*, not only the same trajectories.
pub fn ensemble_fingerprint(trials: u64) -> u64 {
    ensemble_fingerprint_of(PhysicsConfig::default(), trials)
}

/// [`ensemble_fingerprint`] with `physics`.
pub fn ensemble_fingerprint_of(physics: PhysicsConfig, trials: u64) -> u64 {
    let Ok(setup) = sim::Setup::new(physics, 120.0) else {
        return 0;
    };
    let plan = sim::Plan::new(setup, sim::Placement::Random, 3, trials);
    let mut ensemble = sim::Ensemble::new(sim::MapGrid::default());
    for i in plan.indices() {
        ensemble.add(&plan.run(i));
    }
    ensemble.fingerprint()
}

/// The goldens of [`yielding_physics`]: its scene's fingerprint (1200 steps, with where the
/// post is) and its first four records', natively and in wasm32 alike.
pub const YIELDING_GOLDENS: (u64, u64) = (0x1c7c_06f7_e8d2_9aa8, 0xa3aa_857e_eebf_573e);

/// The goldens of [`shapes_physics`], as [`YIELDING_GOLDENS`].
pub const SHAPES_GOLDENS: (u64, u64) = (0x914b_f3b9_2cac_056d, 0x58aa_a6af_fb53_e6b7);

/// Checks that `physics()`, a scene with a contact, gives `goldens`: its 1200-step scene's
/// fingerprint and its first four records'; each message names `what`.
pub fn check_goldens(what: &str, physics: fn() -> PhysicsConfig, (scene, records): (u64, u64)) {
    let (hash, contacts) = fingerprint_of(physics(), 1200);
    assert!(contacts > 0, "{what}: the scene should include a contact");
    assert_eq!(hash, scene, "{what} fingerprint is {hash:#x}");
    let got = ensemble_fingerprint_of(physics(), 4);
    assert_eq!(got, records, "{what} records fingerprint is {got:#x}");
}

/// FNV-1a over the bits of `values`, from `hash`.
fn fold_bits(hash: u64, values: impl IntoIterator<Item = f64>) -> u64 {
    let mut hash = hash;
    for x in values {
        for byte in x.to_bits().to_le_bytes() {
            hash ^= u64::from(byte);
            hash = hash.wrapping_mul(0x0000_0100_0000_01b3);
        }
    }
    hash
}

/// The fingerprint of `trials` pair trials at 90 degrees (seed 3): every record's starts,
/// thetas, contact times and first touch, and how many trials the robots touched in (0 if
/// the set-up or a trial fails).
pub fn pair_fingerprint(trials: u64) -> (u64, usize) {
    use sim::experiment::pair::PairSetup;
    let Ok(setup) = PairSetup::new(PhysicsConfig::default(), std::f64::consts::FRAC_PI_2) else {
        return (0, 0);
    };
    let (mut hash, mut met) = (0xcbf2_9ce4_8422_2325, 0);
    for i in 0..trials {
        let Ok(r) = setup.run(3, i) else {
            return (0, met);
        };
        met += usize::from(r.contact > 0.0);
        let first = f64::from(r.first as u8);
        hash = fold_bits(
            hash,
            [r.starts[0].x, r.starts[0].y, r.starts[1].x, r.starts[1].y]
                .into_iter()
                .chain(r.theta)
                .chain(r.tau_max)
                .chain([r.contact, first]),
        );
    }
    (hash, met)
}

/// The fingerprint of a crowd of six robots on a ring 1 m across, each travelling toward
/// its middle (a robot from heading h travels toward h - 90 degrees), stepped `steps` steps:
/// every head, every step, and how many steps robots touched in.
pub fn crowd_fingerprint(steps: usize) -> (u64, usize) {
    use sim::physics::{Crowd, Member};
    let members: Vec<Member> = (0..6)
        .map(|i| {
            let a = std::f64::consts::TAU * f64::from(i) / 6.0;
            // The ring's sines and cosines exactly (the platform's own may differ in a bit).
            let half_root_3 = 3.0_f64.sqrt() / 2.0;
            let sin = [
                0.0,
                half_root_3,
                half_root_3,
                0.0,
                -half_root_3,
                -half_root_3,
            ];
            let cos = [1.0, 0.5, -0.5, -1.0, -0.5, 0.5];
            let k = i as usize;
            Member {
                start: StartPose {
                    head: DVec2::new(0.5 * sin[k], 0.5 * cos[k]),
                    heading: a + 1.5 * std::f64::consts::PI,
                },
                phase: 0.9 * f64::from(i),
                gait: None,
                robot: None,
            }
        })
        .collect();
    let Ok(mut crowd) = Crowd::new(PhysicsConfig::default(), &members) else {
        return (0, 0);
    };
    let (mut hash, mut touching) = (0xcbf2_9ce4_8422_2325, 0);
    for _ in 0..steps {
        if crowd.step().is_err() {
            return (0, touching);
        }
        touching += usize::from(!crowd.meetings().is_empty());
        hash = fold_bits(
            hash,
            (0..crowd.robots()).flat_map(|r| {
                let head = crowd.head(r);
                [head.x, head.y]
            }),
        );
    }
    (hash, touching)
}
