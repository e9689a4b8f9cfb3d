//! Posts that yield: a post too heavy to push, or held by a tether too stiff to stretch, is the
//! fixed post, trial by trial; a light or soft one changes the collision; and yielding posts
//! run only where they can (the ideal engine). Obstacles of other shapes: a 64-gon is the disc,
//! no engine lets the robot through a wall, and a bad shape is named.

use integration::{
    SHAPES_GOLDENS, YIELDING_GOLDENS, check_goldens, fingerprint_of, shapes_physics,
    yielding_physics,
};
use sim::experiment::{Ensemble, Interaction, MapGrid, Plan, TrialRecord};
use sim::physics::Engine;
use sim::world::{Obstacle, Shape};
use sim::{Give, POST_RADIUS, PhysicsConfig, Placement, PostLayout, Setup, Simulation};

/// The paper's single post, yielding as `give` says.
fn physics(give: Option<Give>) -> PhysicsConfig {
    PhysicsConfig {
        give,
        ..PhysicsConfig::default()
    }
}

/// 24 grid trials of the paper's set-up with posts that yield as `give` says.
fn trials(give: Option<Give>) -> (Vec<TrialRecord>, Ensemble) {
    trials_of(physics(give))
}

/// 24 grid trials of `physics`.
fn trials_of(physics: PhysicsConfig) -> (Vec<TrialRecord>, Ensemble) {
    let setup = Setup::new(physics, 120.0).expect("set-up");
    let plan = Plan::new(setup, Placement::Grid, 3, 24);
    let mut ensemble = Ensemble::new(MapGrid::default());
    let records: Vec<TrialRecord> = plan
        .inputs()
        .map(|input| plan.setup.run(input.index, input.start))
        .collect();
    for r in &records {
        ensemble.add(r);
    }
    (records, ensemble)
}

/// Compares each trial's scattering angle with the fixed post's: returns the largest
/// difference in degrees, and how many trials touched the post.
fn against_fixed(give: Give, fixed: &[TrialRecord]) -> (f64, usize) {
    against(&trials(Some(give)).0, fixed)
}

/// Compares each trial's class and scattering angle in `records` with `fixed`'s: the largest
/// difference in degrees, and how many trials touched the post.
fn against(records: &[TrialRecord], fixed: &[TrialRecord]) -> (f64, usize) {
    let (mut worst, mut touched) = (0.0f64, 0);
    for (a, b) in records.iter().zip(fixed) {
        let (Ok(m), Ok(f)) = (&a.outcome, &b.outcome) else {
            assert_eq!(a.outcome.is_ok(), b.outcome.is_ok(), "trial {}", a.index);
            continue;
        };
        assert_eq!(m.interaction, f.interaction, "trial {}", a.index);
        touched += usize::from(m.interaction != Interaction::None);
        let (a, b) = (m, f);
        worst = worst.max((a.theta - b.theta).abs().to_degrees());
    }
    (worst, touched)
}

#[test]
fn a_post_too_heavy_to_push_or_too_stiffly_tethered_is_the_fixed_post() {
    let (fixed, fixed_ensemble) = trials(None);
    for (give, what) in [
        (Give::sliding(1e5, 0.5), "a 100 t sliding post"),
        (Give::tethered(1.0, 1e8, 1.0), "a post on a 1e8 N/m tether"),
    ] {
        let (worst, touched) = against_fixed(give, &fixed);
        assert!(touched >= 12, "{what}: {touched} of 24 trials touched it");
        assert!(
            worst < 0.01,
            "{what}: theta {worst} degrees from the fixed post's"
        );
    }
    // And a light, soft one is not.
    let (worst, _) = against_fixed(Give::tethered(0.05, 5.0, 0.5), &fixed);
    assert!(
        worst > 2.0,
        "a 50 g post on a 5 N/m tether: at most {worst} degrees off"
    );
    let stats = fixed_ensemble.statistics(PhysicsConfig::default().gait.omega(), 1);
    assert!(
        stats.used >= 20,
        "{} of 24 fixed trials measured",
        stats.used
    );
}

#[test]
fn posts_that_yield_run_in_the_ideal_engine_only() {
    let mut config = physics(Some(Give::sliding(0.2, 0.3)));
    config.validate().expect("ideal");
    config.integrator.engine = Engine::Compliant;
    let error = config.validate().expect_err("compliant").to_string();
    assert!(error.contains("ideal engine"), "{error}");
    config.integrator.engine = Engine::Ideal;
    config.give = Some(Give::sliding(-1.0, 0.3));
    let error = config.validate().expect_err("a negative mass").to_string();
    assert!(error.contains("give.mass"), "{error}");
}

#[test]
fn a_yielding_post_repeats_and_matches_its_goldens() {
    let a = fingerprint_of(yielding_physics(), 1200).0;
    assert_eq!(a, fingerprint_of(yielding_physics(), 1200).0);
    check_goldens("native yielding", yielding_physics, YIELDING_GOLDENS);
}

/// A disc as wide as the paper's post at `x` on the row line, yielding as `give` says.
fn disc_at(x: f64, give: Option<Give>) -> Obstacle {
    Obstacle {
        centre: sim::glam::DVec2::new(x, 0.0),
        shape: Shape::Disc {
            radius: POST_RADIUS,
        },
        give,
        fixed: false,
    }
}

/// The obstacles `obstacles`, and every post yielding as `every` says.
fn obstacles(obstacles: Vec<Obstacle>, every: Option<Give>) -> PhysicsConfig {
    PhysicsConfig {
        posts: PostLayout::Obstacles { obstacles },
        give: every,
        ..PhysicsConfig::default()
    }
}

/// The paper's post as an obstacle that yields as `own` says, and a second post, 30 cm to its
/// left, that yields as every post does.
fn own_way(own: Option<Give>, every: Option<Give>) -> PhysicsConfig {
    obstacles(vec![disc_at(0.0, own), disc_at(-0.3, None)], every)
}

#[test]
fn an_obstacle_yields_its_own_way_and_its_neighbour_as_every_post_does() {
    let soft = Give::tethered(0.2, 100.0, 0.5);
    // The paper's post yielding its own way, or as every post does: the same trials, bit for
    // bit.
    let alone = |own, every| obstacles(vec![disc_at(0.0, own)], every);
    assert!(
        trials_of(alone(Some(soft), None)).0 == trials(Some(soft)).0,
        "its own way differs from every post's"
    );
    // The head meets the first post; it yields, and the fixed one beside it stays.
    let mut sim =
        Simulation::new(own_way(Some(soft), None), integration::collision_start()).expect("valid");
    let mut moved = 0.0f64;
    for _ in 0..1200 {
        sim.step().expect("a step");
        moved = moved.max(sim.posts()[0].centre.distance(sim.post_anchors()[0].centre));
        assert_eq!(
            sim.posts()[1],
            sim.post_anchors()[1],
            "the fixed post moved"
        );
    }
    assert!(moved > 1e-3, "the soft post moved {moved} m");
    // Fixed among posts that all yield, it stays where it stood; alone, it is the fixed post
    // bit for bit.
    let fixed = Obstacle {
        fixed: true,
        ..disc_at(0.0, None)
    };
    let among = obstacles(vec![fixed.clone(), disc_at(-0.3, None)], Some(soft));
    let mut sim = Simulation::new(among, integration::collision_start()).expect("valid");
    for _ in 0..1200 {
        sim.step().expect("a step");
        assert_eq!(
            sim.posts()[0],
            sim.post_anchors()[0],
            "the fixed post moved"
        );
    }
    assert!(
        trials_of(obstacles(vec![fixed], Some(soft))).0 == trials(None).0,
        "a fixed obstacle among yielding posts is not the fixed post"
    );
    // Its own way wins over every post's: held stiffly among light sliding posts, it is
    // the fixed post.
    let stiff = Give::tethered(1.0, 1e8, 1.0);
    let (held, _) = trials_of(alone(Some(stiff), Some(Give::sliding(0.05, 0.1))));
    let (worst, touched) = against(&held, &trials(None).0);
    assert!(touched >= 12, "{touched} of 24 trials touched it");
    assert!(worst < 0.01, "theta {worst} degrees from the fixed post's");
}

#[test]
fn an_obstacles_own_give_is_checked_and_runs_in_the_ideal_engine_only() {
    let mut both = own_way(Some(Give::sliding(0.2, 0.3)), None);
    if let PostLayout::Obstacles { obstacles } = &mut both.posts {
        obstacles[0].fixed = true;
    }
    let error = both.validate().expect_err("fixed and yielding").to_string();
    assert!(error.contains("posts.obstacles[0] is fixed"), "{error}");
    // Every post's give with every obstacle fixed: nothing yields, and any engine runs it.
    let mut none = own_way(None, Some(Give::sliding(0.2, 0.3)));
    if let PostLayout::Obstacles { obstacles } = &mut none.posts {
        obstacles.iter_mut().for_each(|o| o.fixed = true);
    }
    none.integrator.engine = Engine::Compliant;
    assert!(!none.any_yields() && none.post_gives(2).is_none());
    none.validate().expect("nothing yields");
    let mut config = own_way(Some(Give::sliding(-1.0, 0.3)), None);
    let error = config.validate().expect_err("a negative mass").to_string();
    assert!(error.contains("posts.obstacles[0].give.mass"), "{error}");
    config = own_way(Some(Give::sliding(0.2, 0.3)), None);
    config.validate().expect("ideal");
    config.integrator.engine = Engine::Rapier;
    let error = config.validate().expect_err("rapier2d").to_string();
    assert!(error.contains("ideal engine"), "{error}");
    // Written and read back, it is the same set-up; without one, nothing is written.
    let text = serde_json::to_string(&own_way(Some(Give::sliding(0.2, 0.3)), None)).expect("json");
    assert_eq!(text.matches("\"give\"").count(), 1, "{text}");
    let back: PhysicsConfig = serde_json::from_str(&text).expect("read back");
    assert_eq!(back, own_way(Some(Give::sliding(0.2, 0.3)), None));
}

/// The regular polygon of `n` vertices on a circle of `radius`, counter-clockwise.
fn regular(n: usize, radius: f64) -> Shape {
    Shape::Polygon {
        vertices: (0..n)
            .map(|k| {
                let t = std::f64::consts::TAU * k as f64 / n as f64;
                [radius * t.cos(), radius * t.sin()]
            })
            .collect(),
    }
}

#[test]
fn the_default_post_as_a_64_gon_scatters_as_the_disc_trial_by_trial() {
    let (disc, _) = trials(None);
    let polygon = PhysicsConfig {
        posts: PostLayout::Obstacles {
            obstacles: vec![Obstacle {
                centre: sim::glam::DVec2::ZERO,
                shape: regular(64, POST_RADIUS),
                give: None,
                fixed: false,
            }],
        },
        ..PhysicsConfig::default()
    };
    let (records, _) = trials_of(polygon);
    let (worst, touched) = against(&records, &disc);
    assert!(touched >= 12, "{touched} of 24 trials touched it");
    assert!(worst < 0.5, "theta {worst} degrees from the disc's");
}

/// Whether a point lies inside the wall `length` x `thickness` across `x` at the origin.
fn inside_wall(p: sim::glam::DVec2, length: f64, thickness: f64) -> bool {
    p.x.abs() < length / 2.0 && p.y.abs() < thickness / 2.0
}

#[test]
fn no_engine_lets_the_robot_through_a_wall() {
    let (length, thickness) = (0.6, 0.02);
    for engine in [Engine::Ideal, Engine::Compliant, Engine::Rapier] {
        let mut physics = PhysicsConfig {
            posts: PostLayout::Obstacles {
                obstacles: vec![Obstacle {
                    centre: sim::glam::DVec2::ZERO,
                    shape: Shape::Wall {
                        length,
                        thickness,
                        angle: 0.0,
                    },
                    give: None,
                    fixed: false,
                }],
            },
            ..PhysicsConfig::default()
        };
        physics.integrator.engine = engine;
        // Headed so that it travels along +z, straight at the wall.
        let heading = sim::experiment::free_run::calibrate_heading(&physics).expect("heading");
        let start = sim::physics::StartPose {
            head: sim::glam::DVec2::new(0.0, -0.3),
            heading,
        };
        let mut sim = Simulation::new(physics, start).expect("the wall");
        let (mut touching, mut nearest) = (0, f64::INFINITY);
        for _ in 0..2400 {
            sim.step().expect("a step");
            touching += usize::from(!sim.contacts().is_empty());
            for k in 0..sim.shapes().len() {
                let (centre, _) = sim.segment_pose(k);
                if centre.x.abs() < length / 2.0 {
                    nearest = nearest.min(centre.y.abs() - thickness / 2.0);
                }
                assert!(
                    !inside_wall(centre, length, thickness),
                    "{engine:?}: segment {k} at {centre} inside the wall at {} s",
                    sim.time()
                );
            }
        }
        assert!(touching > 60, "{engine:?}: {touching} steps on the wall");
        // On the wall itself, not on a disc round it: a segment's centre comes within its
        // half-width (1.6 cm) and a few millimetres of the wall's face.
        assert!(
            nearest < 0.022,
            "{engine:?}: {nearest} m from the wall at the nearest"
        );
    }
}

/// Obstacles of three shapes (`shapes_physics`): `wasm.rs` checks the same goldens in wasm32.
#[test]
fn obstacles_of_three_shapes_repeat_and_match_their_goldens() {
    let a = fingerprint_of(shapes_physics(), 1200).0;
    assert_eq!(a, fingerprint_of(shapes_physics(), 1200).0);
    check_goldens("native shapes", shapes_physics, SHAPES_GOLDENS);
}

#[test]
fn obstacles_read_from_a_configuration_and_a_bad_one_is_named() {
    let text = r#"{"physics": {"posts": {"kind": "obstacles", "obstacles": [
        {"centre": [0, 0], "shape": "rectangle", "length": 0.06, "width": 0.04, "angle": 0.5},
        {"centre": [0.3, 0], "shape": "polygon", "vertices": [[0.02, 0], [0, 0.02], [-0.02, 0]]}
    ]}}}"#;
    let config = sim::Config::from_json(text).expect("two obstacles");
    let PostLayout::Obstacles { obstacles } = &config.physics.posts else {
        panic!("{:?}", config.physics.posts);
    };
    assert_eq!(obstacles.len(), 2);
    // Written and read back, the same.
    let again = sim::Config::from_json(&serde_json::to_string(&config).expect("written"));
    assert_eq!(again.expect("read back"), config);
    for (bad, says) in [
        (
            r#"{"centre": [0, 0], "shape": "polygon", "vertices": [[0, 0], [0, 0.02], [0.02, 0]]}"#,
            "obstacle 0: a polygon must be convex and counter-clockwise",
        ),
        (
            r#"{"centre": [0, 0], "shape": "wall", "length": 3, "thickness": 0.02, "angle": 0}"#,
            "obstacle 0: an obstacle's length must be 0.001 to 2 m",
        ),
        (
            r#"{"centre": [0, 0], "shape": "rectangle", "length": 1.9, "width": 1.9, "angle": 0}"#,
            "must fit within 1 m of its centre",
        ),
    ] {
        let text =
            format!(r#"{{"physics": {{"posts": {{"kind": "obstacles", "obstacles": [{bad}]}}}}}}"#);
        let error = sim::Config::from_json(&text).expect_err(bad).to_string();
        assert!(error.contains(says), "{bad}: {error}");
    }
}
