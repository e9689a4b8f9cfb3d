//! The crowd's known answers: robots out of reach run as alone, bit for bit (one of them on a
//! gait of its own, one on a body of its own); what two robots exchange in a collision
//! balances, between bodies alike or not; a pair mirrored runs mirrored; robots meet each
//! other, and a post, across a periodic floor's edge as in its middle.

use super::step::IdealCrowd;
use super::{Crowd, Member};
use crate::body::Robot;
use crate::physics::ideal::IdealBody;
use crate::physics::solver::Solver;
use crate::physics::{PhysicsConfig, Simulation, StartPose};
use crate::world::{GroundModel, Medium};
use glam::DVec2;

fn start(x: f64, z: f64, heading: f64) -> StartPose {
    StartPose {
        head: DVec2::new(x, z),
        heading,
    }
}

#[test]
fn robots_out_of_each_others_reach_run_as_alone_bit_for_bit() {
    let config = PhysicsConfig::default();
    let starts = [
        start(0.0, 0.0, 0.3),
        start(4.0, 1.0, -2.0),
        start(-4.0, 3.0, 1.0),
    ];
    let mut members: Vec<Member> = starts.iter().map(|&s| s.into()).collect();
    // Robot 1 on a gait of its own, at its own phase; robot 2 on the real robot's body of
    // nine segments.
    let mut own = config.gait;
    (own.frequency, own.amplitude) = (0.3, 0.5);
    members[1].gait = Some(own);
    members[1].phase = 0.4;
    members[2].robot = Some(Robot {
        joints: 8,
        ..Robot::real()
    });
    let mut crowd = Crowd::new(config.clone(), &members).expect("a valid crowd");
    let mut alone: Vec<Simulation> = members
        .iter()
        .map(|m| Simulation::new(m.own(&config), m.start).expect("a valid run"))
        .collect();
    for _ in 0..1_500 {
        crowd.step().expect("finite");
        alone.iter_mut().for_each(|s| s.step().expect("finite"));
        assert!(crowd.meetings().is_empty());
    }
    for (r, sim) in alone.iter().enumerate() {
        for s in 0..crowd.shapes(r).len() {
            assert_eq!(
                crowd.segment_pose(r, s),
                sim.segment_pose(s),
                "robot {r} segment {s}"
            );
            assert_eq!(crowd.segment_velocity(r, s), sim.segment_velocity(s));
        }
        assert_eq!(crowd.head(r), sim.head());
    }
}

/// Robot `r`'s linear momentum in `crowd`.
fn momentum(crowd: &IdealCrowd, r: usize) -> DVec2 {
    let body = &crowd.bodies[r];
    (0..body.shapes.len())
        .map(|s| body.velocity(s) * body.shapes[s].mass)
        .sum()
}

/// Robot 0, pushed along +x, runs into robot 1 (of the body `other`), whose body lies across
/// its path, on a floor that barely resists (far below what a configuration may ask), at
/// `dt / fine`: how much the two robots' total momentum changed, over how much robot 0's did.
fn momentum_imbalance(fine: u32, other: Robot) -> f64 {
    let mut config = PhysicsConfig::default();
    config.integrator.dt /= f64::from(fine);
    let theirs = PhysicsConfig {
        robot: other,
        ..config.clone()
    };
    let ground = GroundModel::new(
        Medium::Viscous {
            reference_speed: 1e15,
        },
        config.integrator.regularization,
    );
    let body = |config: &PhysicsConfig, head: DVec2, angle: f64| {
        let shapes = config.robot.segments();
        IdealBody::new(config, shapes, Vec::new(), ground, head, angle)
    };
    let mut crowd = IdealCrowd::new(
        vec![
            body(&config, DVec2::new(0.0, 0.0), 0.0),
            body(&theirs, DVec2::new(0.5, -0.4), -std::f64::consts::FRAC_PI_2),
        ],
        None,
    );
    crowd.bodies[0].push(DVec2::new(0.2, 0.0));
    crowd.bodies[1].push(DVec2::new(-0.02, 0.03));
    let before = [momentum(&crowd, 0), momentum(&crowd, 1)];
    let mut touched = 0;
    for _ in 0..600 * fine {
        crowd.advance(config.integrator.dt);
        touched += usize::from(!crowd.meetings().is_empty());
    }
    let after = [momentum(&crowd, 0), momentum(&crowd, 1)];
    let exchanged = after[0] - before[0];
    assert!(touched > 10, "they met ({touched} steps)");
    assert!(
        exchanged.length() > 0.05,
        "robot 0 lost momentum to robot 1: {exchanged}"
    );
    let total = (after[0] + after[1]) - (before[0] + before[1]);
    total.length() / exchanged.length()
}

#[test]
fn the_momentum_two_robots_exchange_balances() {
    // The contact's impulse acts on both, equal and opposite; what is left over is each
    // robot's own step (its shape turned with the head's change of spin, second order in dt
    // a step), so it shrinks with the step. So it does between robots of two bodies: the
    // real robot's, wider and heavier, of nine segments, across the paper's.
    let shorter_real = Robot {
        joints: 8,
        ..Robot::real()
    };
    for other in [Robot::default(), shorter_real] {
        let (coarse, fine) = (momentum_imbalance(1, other), momentum_imbalance(8, other));
        assert!(
            coarse < 5e-3,
            "at the default step, {coarse} of the exchange is unbalanced ({other:?})"
        );
        assert!(
            fine < coarse / 4.0,
            "an eighth of the step leaves {fine} against {coarse} ({other:?})"
        );
    }
}

#[test]
fn a_pair_mirrored_about_the_line_between_them_runs_mirrored() {
    // From heading 0 a robot travels toward -x; from heading pi / 2, toward +z. Robot 0 along
    // the x axis, robot 1 across its path. Mirrored in x = 0, both undulate the other way
    // (their gaits half a period on).
    let config = PhysicsConfig::default();
    let pair = |mirror: bool| {
        let members = [
            Member {
                start: start(0.0, 0.0, 0.0),
                phase: 0.0,
                gait: None,
                robot: None,
            },
            Member {
                start: start(-0.6, -0.35, std::f64::consts::FRAC_PI_2),
                phase: 0.7,
                gait: None,
                robot: None,
            },
        ];
        let mirrored = members.map(|mut r| {
            if mirror {
                r.start.head.x = -r.start.head.x;
                r.start.heading = -r.start.heading;
                r.phase += std::f64::consts::PI;
            }
            r
        });
        Crowd::new(config.clone(), &mirrored).expect("a valid pair")
    };
    let (mut plain, mut mirror) = (pair(false), pair(true));
    let mut met = 0;
    for _ in 0..4_000 {
        plain.step().expect("finite");
        mirror.step().expect("finite");
        met += usize::from(!plain.meetings().is_empty());
        assert_eq!(plain.meetings().len(), mirror.meetings().len());
    }
    assert!(met > 50, "they met ({met} steps)");
    for r in 0..2 {
        let (p, q) = (plain.head(r), mirror.head(r));
        assert!(
            (p.x + q.x).abs() < 1e-6 && (p.y - q.y).abs() < 1e-6,
            "robot {r}: {p} against {q}"
        );
    }
}

#[test]
fn the_grid_finds_the_pairs_within_reach_that_every_pair_finds() {
    // Fifty robots over 4 m x 4 m, from the tests' own stream of numbers; every third of a
    // body twice as long (25 segments), so that reaches differ.
    let mut x: u64 = 7;
    let mut draw = || {
        x = crate::stats::random::splitmix(x);
        crate::stats::random::unit(x)
    };
    let long = Robot {
        joints: 24,
        ..Robot::default()
    };
    let members: Vec<Member> = (0..50)
        .map(|i| Member {
            robot: (i % 3 == 0).then_some(long),
            ..start(4.0 * draw() - 2.0, 4.0 * draw() - 2.0, 7.0 * draw()).into()
        })
        .collect();
    let crowd = Crowd::new(PhysicsConfig::default(), &members).expect("a valid crowd");
    let found = crowd.inner.pairs_within_reach();
    let mut every = Vec::new();
    for a in 0..50 {
        for b in a + 1..50 {
            // Some segment of each within both bounds, the margin and the slack.
            let (ra, rb) = (&crowd.inner.bodies[a], &crowd.inner.bodies[b]);
            let near = (ra.centres.iter().zip(&ra.search.bounds)).any(|(&c, &r)| {
                (rb.centres.iter().zip(&rb.search.bounds))
                    .any(|(&d, &s)| (c - d).length() <= r + s + 0.002 + 0.05)
            });
            if near {
                every.push((a, b));
            }
        }
    }
    assert!(
        every.len() > 20 && every.len() < 50 * 49 / 2,
        "{} pairs",
        every.len()
    );
    assert_eq!(found, every);
}

#[test]
fn robots_meet_across_a_periodic_floors_edge_as_in_its_middle() {
    // The mirrored pair's meeting, once in the middle of a 3.5 m floor and once moved by half
    // of it, so that they meet across its corner; the same, up to rounding.
    let config = PhysicsConfig {
        posts: crate::world::PostLayout::None,
        ..PhysicsConfig::default()
    };
    let pair = |by: DVec2| {
        let members = [
            Member {
                start: start(by.x, by.y, 0.0),
                phase: 0.0,
                gait: None,
                robot: None,
            },
            Member {
                start: start(by.x - 0.7, by.y + 0.9, -std::f64::consts::FRAC_PI_2),
                phase: 0.0,
                gait: None,
                robot: None,
            },
        ];
        Crowd::periodic(config.clone(), &members, 3.5).expect("a valid pair")
    };
    let (mut middle, mut edge) = (pair(DVec2::ZERO), pair(DVec2::new(1.2, 1.6)));
    let mut met = 0;
    for _ in 0..4_000 {
        middle.step().expect("finite");
        edge.step().expect("finite");
        met += usize::from(!edge.meetings().is_empty());
    }
    assert!(met > 20, "they met across the edge ({met} steps)");
    for r in 0..2 {
        let moved = edge.unwrapped_head(r) - DVec2::new(1.2, 1.6);
        assert!(
            (moved - middle.unwrapped_head(r)).length() < 1e-6,
            "robot {r}"
        );
        let head = edge.head(r);
        assert!(
            head.x.abs() <= 1.85 && head.y.abs() <= 1.85,
            "robot {r} is on the floor: {head}"
        );
    }
    assert!(Crowd::periodic(config.clone(), &[start(0.0, 0.0, 0.0).into()], 0.0).is_err());
    let least = Crowd::least_periodic_side([config.robot]);
    assert!((3.0..3.5).contains(&least), "{least}");
    assert!(Crowd::periodic(config.clone(), &[start(0.0, 0.0, 0.0).into()], least).is_err());
    // Posts must stand in the floor's square.
    let mut posts = config;
    posts.posts = crate::world::PostLayout::Custom {
        posts: vec![crate::world::Post {
            centre: DVec2::new(1.8, 0.0),
            radius: 0.03,
        }],
    };
    assert!(Crowd::periodic(posts, &[start(0.0, 0.0, 0.0).into()], 3.5).is_err());
}

#[test]
fn a_robot_meets_a_post_across_a_periodic_floors_edge_as_in_its_middle() {
    // A robot running into a post, once in the middle of a 3.5 m floor and once moved by
    // 1.18 m toward an edge, so that it crosses the edge while it touches the post: it meets
    // the post and then its image as it met the post, up to rounding, and its contacts name
    // the post.
    let at = |by: DVec2| {
        // On the robot's free path, which heads toward (-1.37, 0.56) in 25 s.
        let post = DVec2::new(-0.55, 0.22) + by;
        let wrapped = post - 3.5 * (post / 3.5).round();
        let config = PhysicsConfig {
            posts: crate::world::PostLayout::Custom {
                posts: vec![crate::world::Post {
                    centre: wrapped,
                    radius: 0.0225,
                }],
            },
            ..PhysicsConfig::default()
        };
        Crowd::periodic(config, &[start(by.x, by.y, 0.0).into()], 3.5).expect("a valid floor")
    };
    let by = DVec2::new(-1.18, 0.0);
    let (mut middle, mut edge) = (at(DVec2::ZERO), at(by));
    let (mut touched, mut imaged) = (0, 0);
    for _ in 0..3_000 {
        middle.step().expect("finite");
        edge.step().expect("finite");
        touched += usize::from(!middle.contacts(0).is_empty());
        for c in edge.contacts(0) {
            imaged += usize::from(c.post > 0);
            assert_eq!(edge.post_of(c.post), 0);
        }
    }
    assert!(touched > 20, "it met the post ({touched} steps)");
    assert!(imaged > 20, "it met the post's image ({imaged} steps)");
    assert!(
        edge.unwrapped_head(0) != edge.head(0),
        "it crossed the edge"
    );
    let moved = edge.unwrapped_head(0) - by;
    assert!((moved - middle.unwrapped_head(0)).length() < 1e-6);
}
