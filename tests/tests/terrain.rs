//! Fields of posts (issue 14's known answers): an empty field, a lattice too sparse to touch,
//! the symmetry of an aligned square lattice, and the dilute limit against single-post
//! scattering.

use sim::experiment::{FieldEnsemble, FieldOutcome, FieldSetup, SinglePostScattering};
use sim::world::{Density, Lattice, LatticeKind, RandomField};
use sim::{Ensemble, MapGrid, PhysicsConfig, Placement, Plan, PostLayout, Setup};

fn field(posts: PostLayout) -> FieldSetup {
    let physics = PhysicsConfig {
        posts,
        ..Default::default()
    };
    FieldSetup::new(physics, 200.0, 3).expect("a field set-up")
}

/// Runs `trials` trials of `setup` from seed 1 on every core, in index order.
fn run(setup: &FieldSetup, trials: u64) -> FieldEnsemble {
    let workers = std::thread::available_parallelism().map_or(2, |n| n.get()) as u64;
    let records: Vec<_> = std::thread::scope(|scope| {
        let handles: Vec<_> = (0..workers)
            .map(|w| {
                scope.spawn(move || {
                    (w..trials)
                        .step_by(workers as usize)
                        .map(|i| setup.run(i, setup.place(1, i)))
                        .collect::<Vec<_>>()
                })
            })
            .collect();
        handles
            .into_iter()
            .flat_map(|h| h.join().expect("worker"))
            .collect()
    });
    let mut ensemble = FieldEnsemble::new(MapGrid::default());
    for r in records {
        ensemble.add(r);
    }
    ensemble
}

#[test]
fn an_empty_field_gives_no_spread_and_traps_nothing() {
    let setup = field(PostLayout::None);
    let ensemble = run(&setup, 6);
    let s = ensemble.statistics(1, 0.0);
    assert_eq!(s.outcomes.crossed, 6, "{:?}", s.outcomes);
    assert_eq!(s.trapped.value, 0.0);
    let rate = s.spread_rate.expect("a spread rate");
    // The calibrated free heading wanders by well under a degree over the metre.
    assert!(rate.value.abs() < 1e-3, "{rate:?}");
    assert!(ensemble.trials.iter().all(|t| t.collisions.is_empty()));
}

#[test]
fn a_lattice_too_sparse_to_touch_is_the_free_run() {
    // Two columns 1.05 m apart: a head starting between them never comes near either.
    let lattice = Lattice {
        symmetry: LatticeKind::Square,
        gap: 1.0,
        radius: 0.0225,
        angle: 0.0,
        rows: 3,
        columns: 2,
    };
    let setup = field(PostLayout::Lattice(lattice));
    let mut free = setup.clone();
    free.setup.physics.posts = PostLayout::None;
    let start = setup.start_box.min + setup.start_box.size * 0.5;
    let (with_posts, without) = (setup.run(0, start), free.run(0, start));
    assert_eq!(with_posts.outcome, FieldOutcome::Crossed);
    assert!(with_posts.collisions.is_empty());
    assert_eq!(
        with_posts.cycles, without.cycles,
        "the same bits as no posts at all"
    );
    let speed = with_posts.speed_ratio.expect("it crossed");
    assert!((speed - 1.0).abs() < 0.05, "the free speed: {speed}");
}

#[test]
fn an_aligned_square_lattice_scatters_symmetrically() {
    let lattice = Lattice::with_fraction(LatticeKind::Square, 0.03, 0.0225, 0.0, 0.8, 1.0);
    let setup = field(PostLayout::Lattice(lattice));
    let ensemble = run(&setup, 48);
    let exits: Vec<f64> = ensemble
        .trials
        .iter()
        .filter_map(|t| t.exit_heading)
        .collect();
    assert!(exits.len() >= 36, "most cross: {}", exits.len());
    let n = exits.len() as f64;
    let mean = exits.iter().sum::<f64>() / n;
    let sd = (exits.iter().map(|h| (h - mean).powi(2)).sum::<f64>() / (n - 1.0)).sqrt();
    assert!(sd > 1f64.to_radians(), "the lattice scatters: sd {sd}");
    // Symmetric about zero: the mean within three standard errors, and the two signs in
    // proportions a fair coin gives (within three of its standard deviations).
    assert!(
        mean.abs() < 3.0 * sd / n.sqrt(),
        "mean {mean}, sd {sd}, n {n}"
    );
    let right = exits.iter().filter(|&&h| h > 0.0).count() as f64;
    assert!(
        (right - n / 2.0).abs() < 3.0 * (n / 4.0).sqrt(),
        "{right} of {n} turned right"
    );
}

#[test]
fn a_dilute_random_field_spreads_the_heading_as_single_posts_predict() {
    // The single post, heads over twice the free lateral amplitude.
    let mut single = Setup::new(PhysicsConfig::default(), 120.0).expect("single post");
    let width = 2.0 * single.lateral_amplitude;
    single.placement_box.min.x -= (width - single.placement_box.size.x) / 2.0;
    single.placement_box.size.x = width;
    let plan = Plan::new(single, Placement::Grid, 0, 160);
    let mut ensemble = Ensemble::new(MapGrid::default());
    for i in plan.indices() {
        ensemble.add(&plan.run(i));
    }
    let scattering = SinglePostScattering::of(&ensemble, width, 1).expect("scattering");

    // A 1 % area fraction (6.3 posts per m^2), 4 m wide and 2.5 m deep.
    let setup = field(PostLayout::Random(RandomField {
        density: Density::AreaFraction(0.01),
        radius_min: 0.0225,
        radius_max: 0.0225,
        min_gap: 0.0,
        width: 4.0,
        depth: 2.5,
        seed: 4,
    }));
    let stats = run(&setup, 160).statistics(1, 0.4);
    let simulated = stats.spread_rate.expect("a spread rate");
    let predicted = scattering.spread_rate(setup.density);
    println!("simulated {simulated:?}, predicted {predicted:?}");
    assert!(simulated.low > 0.0, "the heading spreads: {simulated:?}");
    assert!(
        simulated.low <= predicted.value && predicted.value <= simulated.high,
        "the prediction is within the simulation's interval: simulated {simulated:?}, \
         predicted {predicted:?}"
    );
}
