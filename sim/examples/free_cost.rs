//! The cost and the advance per cycle of a 40 s free run of the default robot, for the peer
//! benchmark (`scripts/bench peers`): the median wall time of 9 runs at the default step on one
//! core (the stepping, not the figures' measurement), the median whole default trial (the
//! first 40 of seed 1), and the advance per cycle at the default step and at 1/2000 s (converged), as JSON.
//!
//! `cargo run --release -p sim --example free_cost`

use sim::PhysicsConfig;
use sim::experiment::free_run;
use sim::glam::DVec2;
use sim::physics::StartPose;
use std::time::Instant;

fn advance(config: &PhysicsConfig) -> f64 {
    let start = StartPose {
        head: DVec2::ZERO,
        heading: 0.0,
    };
    free_run::simulate(config, start, 40.0)
        .ok()
        .and_then(|run| free_run::measure(&run.tracks, 7).ok())
        .map_or(f64::NAN, |f| f.advance_per_cycle)
}

fn main() {
    let config = PhysicsConfig::default();
    let start = StartPose {
        head: DVec2::ZERO,
        heading: 0.0,
    };
    // The stepping alone (and the markers it records), not the figures' measurement.
    let mut wall: Vec<f64> = (0..9)
        .map(|_| {
            let began = Instant::now();
            let _ = free_run::simulate(&config, start, 40.0);
            began.elapsed().as_secs_f64()
        })
        .collect();
    wall.sort_by(f64::total_cmp);
    // Whole default trials (placement, run, measurement), the first 40 of seed 1.
    let setup = sim::experiment::trial::Setup::new(config.clone(), 120.0).expect("default set-up");
    let plan =
        sim::experiment::Plan::new(setup, sim::experiment::trial::Placement::Random, 1, 1000);
    let mut trials: Vec<f64> = (0..40)
        .map(|i| {
            let began = Instant::now();
            let _ = plan.run(i);
            began.elapsed().as_secs_f64()
        })
        .collect();
    trials.sort_by(f64::total_cmp);
    let mut fine = config.clone();
    fine.integrator.dt = 1.0 / 2000.0;
    println!(
        "{{\"steps_per_second\": {:.0}, \"s_per_40s\": {}, \"s_per_trial\": {}, \"advance_per_cycle_cm\": {}, \"converged_advance_per_cycle_cm\": {}}}",
        1.0 / config.integrator.dt,
        wall[4],
        (trials[19] + trials[20]) / 2.0,
        advance(&config) * 100.0,
        advance(&fine) * 100.0
    );
}
