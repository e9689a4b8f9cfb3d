use super::*;
use crate::experiment::design_score::Objective;
use crate::world::POST_RADIUS;

fn space(posts: usize) -> Space {
    Space {
        family: Family::Free,
        region: Region {
            min: DVec2::new(-0.2, 0.0),
            max: DVec2::new(0.2, 0.3),
        },
        posts,
        radius: POST_RADIUS,
        gap: 0.03,
    }
}

#[test]
fn a_layout_and_its_coordinates_round_trip_inside_the_region() {
    let s = space(3);
    let x = [0.0, 0.0, 1.0, 1.0, 0.25, 0.5];
    let posts = s.layout(&x);
    assert_eq!(posts.len(), 3);
    for p in &posts {
        assert!(p.centre.x - p.radius >= s.region.min.x - 1e-12, "{p:?}");
        assert!(p.centre.x + p.radius <= s.region.max.x + 1e-12, "{p:?}");
        assert!(p.centre.y - p.radius >= s.region.min.y - 1e-12, "{p:?}");
        assert!(p.centre.y + p.radius <= s.region.max.y + 1e-12, "{p:?}");
    }
    let back = s.coordinates(&posts);
    for (a, b) in x.iter().zip(&back) {
        assert!((a - b).abs() < 1e-12, "{x:?} {back:?}");
    }
    assert_eq!(s.shortfall(&posts), 0.0);
}

#[test]
fn the_shortfall_charges_for_posts_too_close_and_repair_moves_them_apart() {
    let s = space(3);
    // Two posts on the same spot: 2 r + gap short.
    let same = s.layout(&[0.5, 0.5, 0.5, 0.5, 0.0, 0.0]);
    assert!((s.shortfall(&same) - (2.0 * s.radius + s.gap)).abs() < 1e-12);
    // Far apart and inside: nothing.
    assert_eq!(s.shortfall(&s.layout(&[0.0, 0.0, 1.0, 1.0, 0.5, 0.5])), 0.0);
    // Repaired, no two are too close, all stay whole in the region, and the post far from
    // the others stays where it was.
    let crowded = s.layout(&[0.5, 0.5, 0.52, 0.5, 0.0, 0.0]);
    for posts in [same, crowded.clone()] {
        let repaired = s.repair(&posts);
        assert!(s.shortfall(&repaired) < 1e-9, "{repaired:?}");
        let x = s.coordinates(&repaired);
        assert_eq!(s.layout(&x).len(), 3);
        for p in &repaired {
            let inside = (p.centre - s.region.min).min_element() >= s.radius - 1e-12
                && (s.region.max - p.centre).min_element() >= s.radius - 1e-12;
            assert!(inside, "{p:?}");
        }
        assert_eq!(repaired[2], posts[2]);
    }
    let repaired = s.repair(&crowded);
    let moved = repaired[0].centre.distance(crowded[0].centre);
    assert!(moved > 0.0 && moved < s.radius + s.gap, "{moved}");
    // Too many posts for the room: the repair leaves a shortfall to be charged.
    let tight = Space {
        gap: 0.1,
        ..space(6)
    };
    let heap = tight.layout(&[0.5; 12]);
    assert!(tight.shortfall(&tight.repair(&heap)) > 0.0);
}

#[test]
fn a_chain_strings_its_posts_evenly_along_a_bent_line() {
    let s = Space {
        family: Family::Chain,
        ..space(5)
    };
    assert_eq!(s.dimension(), 5);
    // Straight, at 45 degrees, the least spacing: the gap between neighbours.
    let posts = s.layout(&[0.5, 0.5, 0.75, 0.0, 0.5]);
    assert_eq!(posts.len(), 5);
    assert!((posts[2].centre - s.region.centre()).length() < 1e-12);
    for pair in posts.windows(2) {
        let d = pair[1].centre - pair[0].centre;
        assert!(
            (d.length() - (2.0 * s.radius + s.gap)).abs() < 1e-12,
            "{d:?}"
        );
        assert!((d.y.atan2(d.x).to_degrees() - 45.0).abs() < 1e-9, "{d:?}");
    }
    assert!(s.shortfall(&posts) < 1e-9);
    // Bent: the ends lean to one side of the straight line, the same way.
    let bent = s.layout(&[0.5, 0.5, 0.5, 0.5, 1.0]);
    assert!(bent[0].centre.y > bent[2].centre.y && bent[4].centre.y > bent[2].centre.y);
    assert!((bent[0].centre.y - bent[4].centre.y).abs() < 1e-12);
    // Long enough to leave the region: its posts are kept whole inside it.
    let long = s.layout(&[0.0, 0.0, 0.5, 1.0, 0.5]);
    for p in &long {
        assert!(
            (p.centre - s.region.min).min_element() >= s.radius - 1e-12,
            "{p:?}"
        );
    }
}

#[test]
fn spaces_that_cannot_hold_a_design_are_refused_with_the_reason() {
    assert_eq!(space(6).check(), Ok(()));
    let cases = [
        (
            Space {
                posts: 0,
                ..space(1)
            },
            "1 to 16 posts",
        ),
        (
            Space {
                posts: 17,
                ..space(1)
            },
            "1 to 16 posts",
        ),
        (
            Space {
                radius: 0.0,
                ..space(2)
            },
            "radius",
        ),
        (
            Space {
                gap: -0.1,
                ..space(2)
            },
            "gap",
        ),
        (
            Space {
                posts: 16,
                gap: 0.1,
                ..space(1)
            },
            "do not fit",
        ),
        (
            Space {
                region: Region {
                    min: DVec2::ZERO,
                    max: DVec2::new(0.03, 1.0),
                },
                ..space(1)
            },
            "a post across",
        ),
        (
            Space {
                region: Region {
                    min: DVec2::ZERO,
                    max: DVec2::new(f64::NAN, 1.0),
                },
                ..space(1)
            },
            "finite",
        ),
    ];
    for (bad, words) in cases {
        let err = bad.check().expect_err("refused");
        assert!(err.contains(words), "{err:?} should say {words:?}");
    }
}

#[test]
fn baselines_lay_out_the_spaces_posts_in_the_region() {
    let s = space(6);
    assert!(Baseline::Empty.posts(&s).is_empty());
    assert_eq!(Baseline::Single.posts(&s).len(), 1);
    for b in [Baseline::Row, Baseline::Lattice] {
        let posts = b.posts(&s);
        assert_eq!(posts.len(), 6, "{b:?}");
        // Inside the region and not overlapping (a baseline may be closer than the gap).
        let x = s.coordinates(&posts);
        let touching = Space { gap: 0.0, ..s };
        assert_eq!(touching.shortfall(&posts), 0.0, "{b:?}: {posts:?}");
        assert_eq!(touching.layout(&x), posts, "{b:?}");
    }
    let row = Baseline::Row.posts(&s);
    assert!(
        row.iter()
            .all(|p| (p.centre.y - s.region.centre().y).abs() < 1e-12)
    );
    let lattice = Baseline::Lattice.posts(&s);
    let rows: std::collections::BTreeSet<i64> = lattice
        .iter()
        .map(|p| (p.centre.y * 1e6).round() as i64)
        .collect();
    assert!(rows.len() >= 2, "{lattice:?}");
}

#[test]
fn fresh_trials_use_no_seed_the_search_did() {
    for seed in [0, 1, 7, u64::MAX] {
        let fresh = fresh_seed(seed, 50);
        assert!((0..50).all(|g| generation_seed(seed, g) != fresh));
        let selection = selection_seed(seed, 50);
        assert!((0..50).all(|g| generation_seed(seed, g) != selection));
        assert_ne!(selection, fresh);
        assert_ne!(generation_seed(seed, 0), generation_seed(seed, 1));
    }
}

#[test]
fn a_designed_layout_runs_as_a_set_up_of_the_same_posts_and_starts() {
    let physics = PhysicsConfig::default();
    let s = space(2);
    let design = DesignSetup::new(&physics, None, s, 0.3, 120.0).expect("a design set-up");
    let posts = s.layout(&[0.3, 0.0, 0.7, 0.6]);
    // The front post stands on the region's front edge: the box keeps the clearance a set-up
    // keeps in front of its own posts.
    let mut own = physics.clone();
    own.posts = PostLayout::Custom {
        posts: posts.clone(),
    };
    let mut direct = Setup::new(own, 120.0).expect("a set-up");
    let designed = design.setup(0, &posts);
    let b = designed.placement_box;
    let front = direct.placement_box.min.y + direct.placement_box.size.y;
    assert!((b.min.y + b.size.y - front).abs() < 1e-12, "{b:?} {front}");
    assert!((b.size.x - 0.3).abs() < 1e-12);
    direct.placement_box = b;
    for i in 0..3 {
        let start = designed.place(Placement::Random, 5, i, 3);
        assert_eq!(designed.run(i, start), direct.run(i, start), "trial {i}");
    }
}

#[test]
fn every_layout_starts_its_trials_alike_and_the_posts_turn_robots() {
    let physics = PhysicsConfig::default();
    let s = space(3);
    let design = DesignSetup::new(&physics, None, s, 0.3, 120.0).expect("a design set-up");
    let row = Baseline::Row.posts(&s);
    let plans = [design.plans(&[], 9, 12), design.plans(&row, 9, 12)];
    for i in 0..12 {
        assert_eq!(plans[0][0].start(i), plans[1][0].start(i), "trial {i}");
    }
    let free = design.run(&[], 9, 12);
    let posts = design.run(&row, 9, 12);
    let turned = |trials: &[Vec<TrialRecord>]| {
        trials[0]
            .iter()
            .filter(|r| {
                r.outcome
                    .as_ref()
                    .is_ok_and(|m| m.theta.abs() > 5f64.to_radians())
            })
            .count()
    };
    assert_eq!(turned(&free), 0, "a free run does not turn");
    assert!(turned(&posts) >= 3, "a row across the beam turns robots");
    let steer = Objective::Steer { target: 0.0 };
    let free_score = steer.score(&free).expect("a score");
    assert!(free_score < 1.0, "{free_score}");
}

#[test]
fn sorting_calibrates_the_second_gait_on_its_own() {
    let physics = PhysicsConfig::default();
    let mut other = physics.gait;
    other.amplitude = 0.8;
    let design = DesignSetup::new(&physics, Some(other), space(1), 0.2, 120.0).expect("set-up");
    assert_eq!(design.gaits(), 2);
    let trials = design.run(&[], 3, 4);
    assert_eq!(trials.len(), 2);
    assert!(trials.iter().all(|t| t.len() == 4));
    let setups = [design.setup(0, &[]), design.setup(1, &[])];
    assert_eq!(setups[1].physics.gait.amplitude, 0.8);
    assert_ne!(setups[0].advance, setups[1].advance);
    let mut bad = other;
    bad.frequency = -1.0;
    assert!(DesignSetup::new(&physics, Some(bad), space(1), 0.2, 120.0).is_err());
    assert!(DesignSetup::new(&physics, None, space(1), 0.0, 120.0).is_err());
}

#[test]
fn a_diffuser_stands_in_every_layout_and_spreads_the_beam() {
    let physics = PhysicsConfig::default();
    let s = space(2);
    let design = || DesignSetup::new(&physics, None, s, 0.06, 120.0).expect("a design set-up");
    let too_close = design().with_diffuser(s.radius + s.gap / 2.0, 1, 0.05);
    assert!(too_close.is_err(), "closer than the gap to the region");
    assert!(design().with_diffuser(f64::NAN, 1, 0.05).is_err());
    assert!(design().with_diffuser(0.2, 0, 0.05).is_err());
    assert!(design().with_diffuser(0.2, 3, 0.0).is_err());
    assert!(design().with_diffuser(0.2, 14, 0.4).is_err(), "beyond 2 m");
    assert!(design().with_diffuser(0.2, 14, 0.01).is_ok());
    assert!(
        design().with_diffuser(0.2, 15, 0.01).is_err(),
        "16 posts in all at most"
    );
    let design = design().with_diffuser(0.2, 3, 0.057).expect("a diffuser");
    let diffuser = design.diffuser.clone();
    let spacing = 2.0 * s.radius + 0.057;
    for (k, p) in diffuser.iter().enumerate() {
        let x = (k as f64 - 1.0) * spacing;
        assert!(p.centre.distance(DVec2::new(x, -0.2)) < 1e-12, "{p:?}");
    }
    let row = Baseline::Row.posts(&s);
    for posts in [Vec::new(), row.clone()] {
        let setup = design.setup(0, &posts);
        let laid = setup.physics.posts.posts();
        assert_eq!(laid[..3], diffuser[..]);
        assert_eq!(laid.len(), posts.len() + 3);
        let b = setup.placement_box;
        assert!(b.min.y + b.size.y < -0.2 - s.radius, "{b:?}");
        assert!(
            setup.row_back >= s.region.max.y,
            "the trials cross the region"
        );
    }
    // A narrow beam through the diffuser alone comes out spread over headings; without it
    // the beam goes straight on.
    let spread = Objective::Collimate
        .score(&design.run(&[], 5, 16))
        .expect("a score");
    let bare = DesignSetup::new(&physics, None, s, 0.06, 120.0).expect("a design set-up");
    let straight = Objective::Collimate
        .score(&bare.run(&[], 5, 16))
        .expect("a score");
    assert!(straight < 0.01, "{straight}");
    assert!(spread > 5.0, "theta_70 about the mean {spread} deg");
}
