//! The paper's findings 1 to 6 (low slip; no bounce back; the post's empty images one advance
//! apart; theta peaking at zero; repulsive head and attractive body contacts; the turn linear
//! in the head's contact time), shown on a modest ensemble: the default single post, 120
//! trials on an even grid over the placement box (no seed needed; the grid fixes every
//! start). It runs in about 10 s on two cores. Bigger runs belong in the docs
//! (`docs/measurements.md`, which lists the findings).

use sim::PhysicsConfig;
use sim::glam::DVec2;
use sim::{Ensemble, MapGrid, Statistics};
use sim::{Placement, Plan, Setup, Shard, TrialRecord};
use std::sync::OnceLock;

const TRIALS: u64 = 120;

fn ensemble() -> &'static (Setup, Ensemble, Statistics) {
    static ENSEMBLE: OnceLock<(Setup, Ensemble, Statistics)> = OnceLock::new();
    ENSEMBLE.get_or_init(|| {
        let setup = Setup::new(PhysicsConfig::default(), 120.0).expect("default setup");
        let workers = std::thread::available_parallelism().map_or(2, |n| n.get()) as u64;
        let plan = Plan::new(setup.clone(), Placement::Grid, 0, TRIALS);
        let records: Vec<TrialRecord> = std::thread::scope(|scope| {
            let handles: Vec<_> = (0..workers)
                .map(|w| {
                    let shard = plan
                        .clone()
                        .sharded(Shard::new(w, workers).expect("w < workers"));
                    scope.spawn(move || shard.indices().map(|i| shard.run(i)).collect::<Vec<_>>())
                })
                .collect();
            handles
                .into_iter()
                .flat_map(|h| h.join().expect("worker"))
                .collect()
        });
        let mut ensemble = Ensemble::new(MapGrid::default());
        for r in &records {
            ensemble.add(r);
        }
        let statistics = ensemble.statistics(setup.physics.gait.omega(), 1);
        (setup, ensemble, statistics)
    })
}

#[test]
fn finding_1_low_slip() {
    // Every body marker follows the head's path closely in a free run.
    let (setup, _, _) = ensemble();
    let start = sim::physics::StartPose {
        head: DVec2::ZERO,
        heading: setup.heading,
    };
    let run = sim::experiment::free_run::simulate(&setup.physics, start, 30.0).expect("free run");
    let f = sim::experiment::free_run::measure(&run.tracks, 7).expect("measurable");
    assert!(f.slip_tail_max < 0.1 * f.advance_per_cycle, "{f:?}");
}

#[test]
fn finding_2_every_trial_passes_the_post_and_carries_on() {
    let (_, ensemble, stats) = ensemble();
    assert_eq!(stats.failed, 0, "a trial failed: {:?}", ensemble.trials);
    assert!(stats.head.trials > 20, "enough head collisions: {stats:?}");
}

#[test]
fn finding_3_empty_images_of_the_post_behind_it() {
    // Along the line behind the post, the probability dips periodically, once per v0 T.
    let (setup, ensemble, _) = ensemble();
    let p = ensemble.probability();
    let g = ensemble.grid;
    let profile: Vec<(f64, f64)> = (0..g.nz)
        .map(|j| {
            let z = g.min.y + (j as f64 + 0.5) * g.pixel;
            // Average three columns around x = 0.
            let v = (-1..=1)
                .filter_map(|d| g.pixel_of(DVec2::new(d as f64 * g.pixel, z)))
                .map(|i| p[i])
                .sum::<f64>()
                / 3.0;
            (z, v)
        })
        .filter(|(z, _)| (0.05..1.3).contains(z))
        .collect();
    // Smooth over 2 cm, then find the local minima that are deep relative to their
    // surroundings.
    let smooth: Vec<(f64, f64)> = (0..profile.len())
        .map(|i| {
            let lo = i.saturating_sub(2);
            let hi = (i + 3).min(profile.len());
            let v = profile[lo..hi].iter().map(|(_, v)| v).sum::<f64>() / (hi - lo) as f64;
            (profile[i].0, v)
        })
        .collect();
    let mean = smooth.iter().map(|(_, v)| v).sum::<f64>() / smooth.len() as f64;
    let window = (0.4 * setup.advance / g.pixel) as usize;
    let lowest: Vec<usize> = (window..smooth.len().saturating_sub(window))
        .filter(|&i| {
            let v = smooth[i].1;
            v < 0.5 * mean && smooth[i - window..=i + window].iter().all(|(_, w)| *w >= v)
        })
        .collect();
    // An empty image is a flat run of such points: take each run's centre.
    let mut minima: Vec<f64> = Vec::new();
    let mut run: Vec<usize> = Vec::new();
    for i in lowest {
        if run.last().is_some_and(|&last| i > last + 1) {
            minima.push((smooth[run[0]].0 + smooth[run[run.len() - 1]].0) / 2.0);
            run.clear();
        }
        run.push(i);
    }
    if let (Some(&first), Some(&last)) = (run.first(), run.last()) {
        minima.push((smooth[first].0 + smooth[last].0) / 2.0);
    }
    assert!(minima.len() >= 2, "dips at {minima:?}");
    for w in minima.windows(2) {
        let spacing = w[1] - w[0];
        assert!(
            (spacing / setup.advance - 1.0).abs() < 0.15,
            "dips {minima:?} are not one advance ({}) apart",
            setup.advance
        );
    }
}

#[test]
fn finding_4_theta_peaks_at_zero_even_for_head_collisions() {
    let (_, ensemble, _) = ensemble();
    let deg = std::f64::consts::PI / 180.0;
    let head: Vec<f64> = ensemble
        .used()
        .filter(|t| t.interaction == sim::experiment::trial::Interaction::Head)
        .map(|t| t.theta)
        .collect();
    // Coarse 6-degree bins: the most populated one is the central bin.
    let h = sim::stats::Histogram::of(head.iter().copied(), -33.0 * deg, 33.0 * deg, 11);
    let (mode, _) = h
        .counts
        .iter()
        .enumerate()
        .max_by(|a, b| a.1.total_cmp(b.1))
        .expect("bins");
    assert_eq!(mode, 5, "the mode is bin {mode} of {:?}", h.counts);
}

#[test]
fn finding_5_head_collisions_repel_and_body_contacts_attract() {
    let (_, _, stats) = ensemble();
    let head = stats.head;
    let body = stats.body_only;
    assert!(head.attractive * 2 < head.trials, "head: {head:?}");
    assert!(body.trials >= 5, "body-only trials: {body:?}");
    assert!(body.attractive * 2 > body.trials, "body only: {body:?}");
}

#[test]
fn finding_6_head_contact_time_predicts_the_turn() {
    let (_, _, stats) = ensemble();
    let (Some(tau), Some(body), Some(transit)) = (
        stats.correlation_tau_max,
        stats.correlation_tau_body,
        stats.correlation_transit,
    ) else {
        panic!("correlations need touching trials: {stats:?}");
    };
    assert!(tau > 0.7, "|theta| against tau_max: r = {tau}");
    assert!(
        tau > body && tau > transit,
        "tau_max {tau}, tau_body {body}, transit {transit}"
    );
    let Some(fit) = stats.theta_vs_omega_tau else {
        panic!("no fit");
    };
    assert!(fit.slope > 0.0 && fit.r > 0.7, "{fit:?}");
}

/// The particle model's pairs for the ensemble's head trials (`docs/particle-model.md`).
fn pairs() -> &'static Vec<sim::model::particle::Pair> {
    static PAIRS: OnceLock<Vec<sim::model::particle::Pair>> = OnceLock::new();
    PAIRS.get_or_init(|| {
        let (setup, ensemble, _) = ensemble();
        let drive = sim::model::particle::Drive::new(setup).expect("the default drive");
        let posts = sim::model::surface::Surface::of_layout(&setup.physics.posts);
        sim::model::particle::compare(&drive, &posts, &ensemble.trials)
    })
}

#[test]
fn the_particle_model_predicts_when_the_head_arrives() {
    let pairs = pairs();
    assert!(pairs.len() >= 30, "only {} head trials", pairs.len());
    let predicted: Vec<f64> = pairs
        .iter()
        .filter_map(|p| Some((p.predicted?.t0 - p.simulated.t0).abs()))
        .collect();
    assert!(
        predicted.len() as f64 >= 0.85 * pairs.len() as f64,
        "the model touches in {} of {} head trials",
        predicted.len(),
        pairs.len()
    );
    let mut sorted = predicted.clone();
    sorted.sort_by(f64::total_cmp);
    let median = sorted[sorted.len() / 2];
    assert!(median < 0.15, "median |t0 error| {median} s");
}

#[test]
fn the_particle_model_holds_at_the_side_and_over_predicts_at_the_leading_edge() {
    let (setup, _, _) = ensemble();
    let omega = setup.physics.gait.omega();
    let (mut edge, mut side) = (Vec::new(), Vec::new());
    for p in pairs() {
        let (Some(sim_tau), Some(model_tau)) =
            (p.simulated.tau(), p.predicted.and_then(|c| c.tau()))
        else {
            continue;
        };
        let (_, phi) = sim::experiment::measure::reflect_state(p.simulated.eta, p.simulated.phi);
        let excess = omega * (model_tau - sim_tau);
        if phi < -60f64.to_radians() {
            edge.push(excess);
        } else if phi > -30f64.to_radians() {
            side.push(excess);
        }
    }
    let mean = |v: &[f64]| v.iter().sum::<f64>() / v.len().max(1) as f64;
    assert!(
        edge.len() >= 5 && side.len() >= 5,
        "{} edge, {} side",
        edge.len(),
        side.len()
    );
    assert!(
        mean(&side).abs() < 0.4,
        "at the side the model is off by {} rad",
        mean(&side)
    );
    assert!(
        mean(&edge) > mean(&side) + 0.3,
        "near the leading edge the model over-predicts by {} rad, at the side {}",
        mean(&edge),
        mean(&side)
    );
}

#[test]
fn the_head_leaves_along_the_post_tangent() {
    let mut off: Vec<f64> = pairs()
        .iter()
        .filter_map(|p| {
            Some(sim::experiment::measure::wrap(p.simulated.alpha? - p.simulated.gamma?).abs())
        })
        .collect();
    assert!(off.len() >= 30);
    off.sort_by(f64::total_cmp);
    let median = off[off.len() / 2].to_degrees();
    assert!(median < 10.0, "median |alpha - gamma| {median} degrees");
}

#[test]
fn remapping_a_simulated_single_post_onto_itself_is_the_identity() {
    let (setup, ensemble, _) = ensemble();
    let width = setup.placement_box.size.x;
    let report = sim::model::remap::report(
        &ensemble.trials,
        &ensemble.trials,
        &setup.physics.posts.posts(),
        width,
        width,
        setup.physics.gait.omega(),
    );
    assert!(!report.matches.is_empty());
    assert!(report.matches.iter().all(|m| m.distance == 0.0));
    assert_eq!(report.replaced, 0);
    assert!(
        report
            .remapped
            .iter()
            .all(|r| r.nearest.index == r.single && r.nearest.tau_max == r.tau_orig)
    );
}
