//! Prints what a post that yields costs: `cargo bench -p sim --bench obstacles`. The first 40
//! trials of the paper's single-post set-up (default placement, seed 1) with the post fixed,
//! tethered (0.2 kg on 200 N/m at damping ratio 0.5, and on a stiff 1e6 N/m) and sliding
//! (0.2 kg against floor friction 0.3), on the ideal servos: the median over repeated runs,
//! interleaved so that a busy spell hits each alike, of the wall time per trial, and each
//! against the fixed post's from the same run.

use sim::{Give, PhysicsConfig, Placement, Plan, Setup};
use std::time::Instant;

/// Trials per run.
const TRIALS: u64 = 40;

/// Wall seconds per trial over the first [`TRIALS`] trials of `plan`.
fn per_trial(plan: &Plan) -> f64 {
    let began = Instant::now();
    for i in 0..TRIALS {
        std::hint::black_box(plan.run(i));
    }
    began.elapsed().as_secs_f64() / TRIALS as f64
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
    let posts: [(&str, Option<Give>); 4] = [
        ("fixed", None),
        ("tethered, 200 N/m", Some(Give::tethered(0.2, 200.0, 0.5))),
        ("tethered, 1e6 N/m", Some(Give::tethered(0.2, 1e6, 0.5))),
        ("sliding, 0.2 kg", Some(Give::sliding(0.2, 0.3))),
    ];
    let plans: Vec<Plan> = posts
        .iter()
        .map(|&(_, give)| {
            let physics = PhysicsConfig {
                give,
                ..PhysicsConfig::default()
            };
            let setup = Setup::new(physics, 120.0).expect("the set-up calibrates");
            Plan::new(setup, Placement::Random, 1, TRIALS)
        })
        .collect();
    let mut samples = vec![Vec::new(); plans.len()];
    for _ in 0..repeats {
        for (plan, out) in plans.iter().zip(&mut samples) {
            out.push(per_trial(plan));
        }
    }
    let medians: Vec<f64> = samples.into_iter().map(median).collect();
    println!("single post, ideal servos, {TRIALS} trials, {repeats} runs interleaved, one core");
    println!("| post | ms per trial (median) | / fixed |");
    println!("| --- | --- | --- |");
    for ((label, _), m) in posts.iter().zip(&medians) {
        println!("| {label} | {:.2} | {:.2} |", m * 1e3, m / medians[0]);
    }
}
