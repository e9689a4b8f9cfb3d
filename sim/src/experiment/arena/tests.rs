//! A crowd in an arena: one robot alone goes straight and meets nobody, a crowd's starts
//! touch nothing, it repeats, an arena too full is refused, a walled arena's posts stand
//! clear of the walls and the starts and are hit, a periodic floor's posts fill it and keep
//! apart across its edges, a second gait like the first runs as one while each gait's figures
//! add up to the crowd's, and robots of a body of their own are built of it.

use super::{ArenaPosts, ArenaSetup, Edges};
use crate::body::Robot;
use crate::experiment::crowd_stats::{Dilute, dilute_turn_per_metre};
use crate::experiment::field_stats::SinglePostScattering;
use crate::physics::PhysicsConfig;
use crate::stats::Estimate;
use glam::DVec2;

/// A run of `setup`'s one robot from seed 2, or from 3 if the start was near a wall.
fn run_alone(setup: &ArenaSetup) -> super::ArenaRecord {
    let record = setup.run(2).expect("finite");
    if record.wall_hits == 0 {
        return record;
    }
    setup.run(3).expect("finite")
}

/// Checks that a robot alone kept its heading.
fn assert_keeps_its_heading(record: &super::ArenaRecord) {
    assert!(
        record.autocorrelation[0] > 0.999,
        "{:?}",
        record.autocorrelation
    );
    assert!(
        record.turn_per_metre < 1e-3,
        "{} rad^2/m",
        record.turn_per_metre
    );
}

#[test]
fn a_robot_alone_in_a_wide_arena_meets_nobody_and_keeps_its_heading() {
    let setup =
        ArenaSetup::new(PhysicsConfig::default(), 1, (12.0, Edges::Walled), 60.0).expect("valid");
    let record = run_alone(&setup);
    assert_eq!(record.collisions, 0);
    assert_eq!(record.mean_free_path, None);
    assert!(record.distance > 1.0, "it advanced {} m", record.distance);
    assert!(
        (record.polar_order - 1.0).abs() < 1e-9,
        "one robot is ordered"
    );
    assert_keeps_its_heading(&record);
}

#[test]
fn a_robot_of_another_frequency_alone_keeps_its_heading_read_over_its_own_period() {
    // The crowd's gait is 0.15 Hz; its one robot runs 0.2 Hz, 1.33 of its periods to one of
    // the crowd's. Read over the crowd's period, its course would swing with the phase at
    // which each reading falls; read over its own, it is steady.
    let mut fast = PhysicsConfig::default().gait;
    fast.frequency = 0.2;
    let setup = ArenaSetup::new(PhysicsConfig::default(), 1, (12.0, Edges::Walled), 60.0)
        .expect("valid")
        .with_mix((fast, None), 1.0)
        .expect("another frequency");
    let record = run_alone(&setup);
    assert_eq!(record.wall_hits, 0);
    assert!(record.distance > 1.0, "it advanced {} m", record.distance);
    assert_eq!(
        record.by_gait.map(|g| [g[0].robots, g[1].robots]),
        Some([0, 1])
    );
    assert_keeps_its_heading(&record);
}

#[test]
fn a_crowds_starts_touch_nothing_and_its_run_repeats() {
    let setup =
        ArenaSetup::new(PhysicsConfig::default(), 12, (3.0, Edges::Walled), 20.0).expect("valid");
    let mut crowd = setup.crowd(5).expect("they fit");
    crowd.step().expect("finite");
    assert!(crowd.meetings().is_empty(), "no robot starts on another");
    assert!(
        (0..12).all(|r| crowd.contacts(r).is_empty()),
        "nor on a wall"
    );
    let record = setup.run(5).expect("finite");
    assert_eq!(setup.run(5).expect("finite"), record);
    assert!(
        record.collisions > 0,
        "twelve robots in 3 m x 3 m meet in 20 s"
    );
    assert!(record.area_fraction > 0.02 && record.area_fraction < 0.04);
}

#[test]
fn an_arena_too_full_or_out_of_range_is_refused() {
    let full = ArenaSetup::new(PhysicsConfig::default(), 60, (1.0, Edges::Walled), 10.0)
        .expect("valid numbers");
    assert!(
        full.starts(1).is_err(),
        "sixty robots do not fit in 1 m x 1 m"
    );
    assert!(ArenaSetup::new(PhysicsConfig::default(), 0, (3.0, Edges::Periodic), 10.0).is_err());
    assert!(ArenaSetup::new(PhysicsConfig::default(), 61, (3.0, Edges::Periodic), 10.0).is_err());
    assert!(ArenaSetup::new(PhysicsConfig::default(), 5, (0.1, Edges::Periodic), 10.0).is_err());
    assert!(
        ArenaSetup::new(
            PhysicsConfig::default(),
            5,
            (3.5, Edges::Periodic),
            f64::NAN
        )
        .is_err()
    );
    let small = ArenaSetup::new(PhysicsConfig::default(), 5, (3.0, Edges::Periodic), 10.0);
    assert!(
        small.is_err(),
        "a periodic floor too small for two robots' reach"
    );
}

#[test]
fn the_dilute_limit_weights_each_angle_by_how_often_robots_meet_at_it_and_adds_the_posts() {
    let half_turn = std::f64::consts::PI;
    assert_eq!(dilute_turn_per_metre(2.0, &[]), None);
    let one = dilute_turn_per_metre(2.0, &[(half_turn, 0.1)]).expect("one angle");
    assert!((one - 0.2).abs() < 1e-12, "{one}");
    // Head-on meetings come sin(90 deg) / sin(30 deg) = twice as often as those at 60 deg.
    let two = dilute_turn_per_metre(1.0, &[(half_turn / 3.0, 0.3), (half_turn, 0.0)]).expect("two");
    assert!((two - 0.1).abs() < 1e-12, "{two}");
    // Among posts, each post's share adds to the pairs': n w <theta^2>.
    let post = SinglePostScattering {
        width: 0.4,
        interacting: Estimate::wilson(1, 2),
        width_times_mean_square: Estimate {
            value: 0.01,
            low: 0.005,
            high: 0.02,
        },
    };
    let pairs = Dilute {
        pairs: vec![(half_turn, 0.1)],
        post: None,
    };
    assert_eq!(pairs.turn_per_metre(2.0, None), Some(one));
    assert_eq!(
        pairs.turn_per_metre(2.0, Some(30.0)),
        None,
        "no post's share"
    );
    let both = Dilute {
        post: Some(post),
        ..pairs
    };
    let among = both.turn_per_metre(2.0, Some(30.0)).expect("both shares");
    assert!((among - (0.2 + 30.0 * 0.01)).abs() < 1e-12, "{among}");
    assert_eq!(Dilute::default().turn_per_metre(2.0, Some(30.0)), None);
}

#[test]
fn a_periodic_crowd_starts_clear_across_its_edges_and_keeps_its_robots_on_the_floor() {
    let setup =
        ArenaSetup::new(PhysicsConfig::default(), 20, (3.5, Edges::Periodic), 30.0).expect("valid");
    let mut crowd = setup.crowd(8).expect("they fit");
    crowd.step().expect("finite");
    assert!(
        crowd.meetings().is_empty(),
        "no robot starts on another, across an edge either"
    );
    for _ in 0..3_000 {
        crowd.step().expect("finite");
    }
    for r in 0..20 {
        let (centre, _) = crowd.segment_pose(r, 0);
        assert!(
            centre.x.abs() <= 1.75 && centre.y.abs() <= 1.75,
            "robot {r} at {centre}"
        );
    }
    let record = setup.run(8).expect("finite");
    assert!(record.collisions > 0 && record.wall_hits == 0, "{record:?}");
    assert!(
        record.mean_free_path.is_some_and(|m| m > 0.05),
        "{record:?}"
    );
}

#[test]
fn posts_in_a_walled_arena_stand_clear_of_walls_and_starts_and_robots_hit_them() {
    let posts = ArenaPosts {
        area_fraction: 0.03,
        radius: 0.0225,
    };
    let plain =
        ArenaSetup::new(PhysicsConfig::default(), 4, (2.5, Edges::Walled), 40.0).expect("valid");
    let setup = plain.clone().with_posts(Some(posts)).expect("valid posts");
    let field = setup.field(4).expect("they fit");
    assert!(field.len() > 50, "{} posts", field.len());
    assert_ne!(
        setup.field(5).expect("they fit"),
        field,
        "each run lays its own field"
    );
    let inner = setup.side / 2.0;
    assert!(
        field
            .iter()
            .all(|p| p.centre.abs().max_element() < inner - 0.1)
    );
    for m in setup.starts(4).expect("they fit") {
        for c in crate::physics::Crowd::start_centres(&setup.physics, &m) {
            assert!(
                field
                    .iter()
                    .all(|p| (c - p.centre).length() > p.radius + 0.05)
            );
        }
    }
    let record = setup.run(4).expect("finite");
    assert!(
        record.post_hits.is_some_and(|h| h > 0),
        "no robot hit a post"
    );
    assert_eq!(record.posts, Some(field.len()));
    let covered = record.post_fraction.expect("among posts");
    assert!((0.025..=0.03).contains(&covered), "they covered {covered}");
    assert_eq!(setup.run(4).expect("finite"), record, "it repeats");
    assert_eq!(plain.run(4).expect("finite").post_hits, None);
    // Posts in range only.
    let crowded = ArenaSetup::new(PhysicsConfig::default(), 4, (10.0, Edges::Walled), 40.0)
        .expect("valid")
        .with_posts(Some(posts))
        .expect_err("too many posts");
    assert!(crowded.to_string().contains("at most"), "{crowded}");
    for bad in [
        ArenaPosts {
            area_fraction: 0.5,
            ..posts
        },
        ArenaPosts {
            radius: 0.5,
            ..posts
        },
        // More than random placement 10 cm apart can cover.
        ArenaPosts {
            area_fraction: 0.1,
            ..posts
        },
    ] {
        assert!(plain.clone().with_posts(Some(bad)).is_err(), "{bad:?}");
    }
}

#[test]
fn posts_on_a_periodic_floor_fill_it_keep_apart_across_its_edges_and_are_hit() {
    let posts = ArenaPosts {
        area_fraction: 0.03,
        radius: 0.0225,
    };
    let side = 3.5;
    let setup = ArenaSetup::new(PhysicsConfig::default(), 4, (side, Edges::Periodic), 40.0)
        .expect("valid")
        .with_posts(Some(posts))
        .expect("valid posts");
    let field = setup.field(4).expect("they fit");
    // The posts stand up to the floor's edges, and keep their gap across them.
    let edge = field
        .iter()
        .map(|p| p.centre.abs().max_element())
        .fold(0.0, f64::max);
    assert!((side / 2.0 - 0.05..side / 2.0).contains(&edge), "{edge}");
    let across = |a: DVec2, b: DVec2| {
        let d = b - a;
        (d - side * (d / side).round()).length()
    };
    for (i, a) in field.iter().enumerate() {
        for b in &field[i + 1..] {
            assert!(across(a.centre, b.centre) - a.radius - b.radius >= super::POST_GAP - 1e-12);
        }
    }
    for m in setup.starts(4).expect("they fit") {
        for c in crate::physics::Crowd::start_centres(&setup.physics, &m) {
            assert!(field.iter().all(|p| across(c, p.centre) > p.radius + 0.05));
        }
    }
    let record = setup.run(4).expect("finite");
    assert!(
        record.post_hits.is_some_and(|h| h > 0),
        "no robot hit a post"
    );
    assert_eq!(record.posts, Some(field.len()));
    let covered = record.post_fraction.expect("among posts");
    assert!((0.025..=0.03).contains(&covered), "they covered {covered}");
    assert_eq!(setup.run(4).expect("finite"), record, "it repeats");
}

#[test]
fn a_second_gait_like_the_first_runs_as_one_and_each_gaits_figures_add_up() {
    let physics = PhysicsConfig::default();
    let one = ArenaSetup::new(physics.clone(), 12, (3.0, Edges::Walled), 20.0).expect("valid");
    // The crowd's own gait as the second: the same runs, bit for bit, with each gait's figures.
    let same = one
        .clone()
        .with_mix((physics.gait, None), 0.5)
        .expect("valid");
    let (plain, mixed) = (one.run(5).expect("finite"), same.run(5).expect("finite"));
    assert_eq!(plain.by_gait, None);
    let by_gait = mixed.by_gait.expect("two gaits' figures");
    assert_eq!(
        super::ArenaRecord {
            by_gait: None,
            ..mixed.clone()
        },
        plain
    );
    assert_eq!([by_gait[0].robots, by_gait[1].robots], [6, 6]);
    let distance = by_gait[0].distance + by_gait[1].distance;
    assert!((distance - plain.distance).abs() < 1e-9 * plain.distance);
    let collisions: f64 = by_gait
        .iter()
        .map(|g| g.collisions_per_metre * g.distance)
        .sum();
    assert!(
        (collisions - plain.collisions as f64).abs() < 1e-6,
        "{collisions}"
    );
    // A gait of its own amplitude: the last four robots run it.
    let mut wide = physics.gait;
    wide.amplitude = 0.9;
    let two = one
        .clone()
        .with_mix((wide, None), 1.0 / 3.0)
        .expect("valid");
    let members = two.starts(5).expect("they fit");
    let ours: Vec<bool> = members.iter().map(|m| m.gait == Some(wide)).collect();
    assert_eq!(ours, [vec![false; 8], vec![true; 4]].concat());
    let mix = two.mix.expect("a mix");
    assert!(
        mix.free_advance > 0.0 && (mix.free_advance - one.free_advance).abs() > 1e-3,
        "its own free advance: {} m against {} m",
        mix.free_advance,
        one.free_advance
    );
    let record = two.run(5).expect("finite");
    assert_eq!(record.by_gait.map(|g| g[1].robots), Some(4));
    // A gait slower than the crowd's, or a share out of range, is refused with the reason.
    let mut slow = physics.gait;
    slow.frequency = 0.1;
    let why = one
        .clone()
        .with_mix((slow, None), 0.5)
        .expect_err("a slower gait");
    assert!(why.to_string().contains("at least as fast"), "{why}");
    let why = one.with_mix((wide, None), 1.5).expect_err("a share past 1");
    assert!(why.to_string().contains("share"), "{why}");
}

#[test]
fn robots_of_a_body_of_their_own_run_on_it_and_the_crowds_body_as_theirs_runs_as_one() {
    let physics = PhysicsConfig::default();
    let one = ArenaSetup::new(physics.clone(), 10, (3.0, Edges::Walled), 15.0).expect("valid");
    // The crowd's own body as the second kind's: the same run, bit for bit.
    let same = one
        .clone()
        .with_mix((physics.gait, Some(physics.robot)), 0.5)
        .expect("valid");
    let mixed = same.run(3).expect("finite");
    assert_eq!(
        super::ArenaRecord {
            by_gait: None,
            ..mixed
        },
        one.run(3).expect("finite")
    );
    // Nine segments of the real robot's body: the last half of the robots are built of them,
    // cover their own share of the floor and advance by their own free run.
    let short = Robot {
        joints: 8,
        ..Robot::real()
    };
    let two = one
        .clone()
        .with_mix((physics.gait, Some(short)), 0.5)
        .expect("valid");
    let crowd = two.crowd(3).expect("they fit");
    let segments: Vec<usize> = (0..10).map(|r| crowd.shapes(r).len()).collect();
    assert_eq!(segments, [vec![13; 5], vec![9; 5]].concat());
    let covered = |r: &Robot| r.body_length() * r.width / 9.0;
    let expected = 5.0 * (covered(&physics.robot) + covered(&short));
    assert!((two.area_fraction() - expected).abs() < 1e-12);
    let mix = two.mix.expect("a mix");
    assert!(
        (mix.free_advance - one.free_advance).abs() > 1e-3,
        "its own free advance: {} m against {} m",
        mix.free_advance,
        one.free_advance
    );
    let record = two.run(3).expect("finite");
    assert_eq!(record.by_gait.map(|g| g[1].robots), Some(5));
    // A periodic floor too narrow for a longer body, or a body out of range, is refused.
    let long = Robot {
        joints: 30,
        ..physics.robot
    };
    let periodic =
        ArenaSetup::new(physics.clone(), 4, (3.5, Edges::Periodic), 15.0).expect("valid");
    let why = periodic
        .with_mix((physics.gait, Some(long)), 0.5)
        .expect_err("too narrow");
    assert!(why.to_string().contains("both bodies"), "{why}");
    let none = Robot {
        joints: 0,
        ..physics.robot
    };
    let why = one
        .with_mix((physics.gait, Some(none)), 0.5)
        .expect_err("no joints");
    assert!(why.to_string().contains("robot.joints"), "{why}");
}
