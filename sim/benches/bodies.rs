//! Prints what a body's length costs: `cargo bench -p sim --bench bodies`. For bodies of 7,
//! 13, 26 and 40 segments (the paper's 5.1 cm segments, one wave on the body and then the
//! paper's wavelength), 40 s of free running and 40 s toward a single post on the ideal
//! servos, the median of repeated runs interleaved so that a busy spell hits every body alike,
//! and whole trials (the first 20 of the default placement from seed 1, each body's own); then
//! each body's cost per simulated second against the 13-segment one's, from the same run.

use sim::glam::DVec2;
use sim::physics::StartPose;
use sim::{PhysicsConfig, Placement, Plan, PostLayout, Setup, Simulation};
use std::time::Instant;

/// The waves on a body of `n` segments.
type WavesOf = fn(usize) -> f64;

/// Wall seconds per simulated second of `duration` s of `config` from `start`.
fn per_second(config: &PhysicsConfig, start: StartPose, duration: f64) -> f64 {
    let began = Instant::now();
    let Ok(mut sim) = Simulation::new(config.clone(), start) else {
        return f64::NAN;
    };
    while sim.time() < duration {
        if sim.step().is_err() {
            return f64::NAN;
        }
    }
    began.elapsed().as_secs_f64() / sim.time()
}

/// Wall seconds per simulated second over whole trials 0 to 19 of `plan`.
fn whole_trials(plan: &Plan) -> f64 {
    let (mut wall, mut simulated) = (0.0, 0.0);
    for i in 0..20 {
        let began = Instant::now();
        let record = plan.run(i);
        wall += began.elapsed().as_secs_f64();
        simulated += record.duration;
    }
    wall / simulated
}

fn median(mut samples: Vec<f64>) -> f64 {
    samples.sort_by(f64::total_cmp);
    samples[samples.len() / 2]
}

fn main() {
    let repeats: usize = std::env::var("BENCH_REPEATS")
        .ok()
        .and_then(|s| s.parse().ok())
        .unwrap_or(7);
    let start = StartPose {
        head: DVec2::new(-0.10, -0.12),
        heading: 65f64.to_radians(),
    };
    let segments = [7usize, 13, 26, 40];
    let waves: [(&str, WavesOf); 2] = [
        ("k = 1", |_| 1.0),
        ("the paper's wavelength", |n| (n - 1) as f64 / 12.0),
    ];
    println!("wheels, ideal servos, 40 s each, {repeats} runs interleaved, one core");
    println!(
        "| body | segments | free run ms per s | single post ms per s | whole trials ms per s | / 13 segments |"
    );
    println!("| --- | --- | --- | --- | --- | --- |");
    for (label, k) in waves {
        let configs: Vec<[PhysicsConfig; 2]> = segments
            .iter()
            .map(|&n| {
                let mut single = PhysicsConfig::default();
                single.robot.joints = n - 1;
                single.gait.waves = k(n);
                let free = PhysicsConfig {
                    posts: PostLayout::None,
                    ..single.clone()
                };
                [free, single]
            })
            .collect();
        let plans: Vec<Plan> = configs
            .iter()
            .map(|[_, single]| {
                let setup = Setup::new(single.clone(), 120.0).expect("the body's set-up");
                Plan::new(setup, Placement::Random, 1, 1000)
            })
            .collect();
        let mut samples = vec![[Vec::new(), Vec::new(), Vec::new()]; segments.len()];
        for _ in 0..repeats {
            for ((config, plan), into) in configs.iter().zip(&plans).zip(&mut samples) {
                for (c, s) in config.iter().zip(into.iter_mut()) {
                    s.push(per_second(c, start, 40.0) * 1e3);
                }
                into[2].push(whole_trials(plan) * 1e3);
            }
        }
        let medians: Vec<[f64; 3]> = samples.into_iter().map(|s| s.map(median)).collect();
        let reference = medians[1];
        for (n, [free, single, whole]) in segments.iter().zip(&medians) {
            println!(
                "| {label} | {n} | {free:.3} | {single:.3} | {whole:.3} | free {:.2}x, single post {:.2}x, whole trials {:.2}x |",
                free / reference[0],
                single / reference[1],
                whole / reference[2]
            );
        }
    }
    println!();
    println!("target: a 26-segment trial at most 2.2x a 13-segment one per simulated second");
}
