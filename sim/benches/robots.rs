//! Prints what robots meeting robots cost: `cargo bench -p sim --bench robots`.
//!
//! - A pair trial at 90 degrees against a single-post trial of the paper's set-up (the first
//!   [`TRIALS`] of each, seed 1), wall time per trial and the ratio; and the same pair trials
//!   stepped every step, reading nothing from the robots' kept free runs.
//! - A crowd of 10, 20 and 50 robots on periodic floors of one area fraction (about 1.4 %), 20 s each:
//!   wall seconds per simulated second (under 1 is faster than real time) and the cost per
//!   robot per step, which stays flat if the search between robots costs O(N).
//!
//! One core; the median over repeated runs, interleaved so that a busy spell hits each alike.

use sim::experiment::arena::{ArenaSetup, Edges};
use sim::experiment::pair::PairSetup;
use sim::{PhysicsConfig, Placement, Plan, Setup};
use std::time::Instant;

/// Trials per run.
const TRIALS: u64 = 20;
/// Simulated seconds of each crowd run.
const CROWD_SECONDS: f64 = 20.0;

fn median(mut samples: Vec<f64>) -> f64 {
    samples.sort_by(f64::total_cmp);
    samples[samples.len() / 2]
}

fn timed(run: impl FnOnce()) -> f64 {
    let began = Instant::now();
    run();
    began.elapsed().as_secs_f64()
}

fn main() {
    let repeats: usize = std::env::var("BENCH_REPEATS")
        .ok()
        .and_then(|s| s.parse().ok())
        .unwrap_or(5);
    let single = Setup::new(PhysicsConfig::default(), 120.0).expect("the set-up calibrates");
    let plan = Plan::new(single, Placement::Random, 1, TRIALS);
    let pair = PairSetup::new(PhysicsConfig::default(), std::f64::consts::FRAC_PI_2)
        .expect("the pair calibrates");
    // Arenas of one area fraction: the side grows as the root of the robots.
    let crowds: Vec<ArenaSetup> = [10usize, 20, 50]
        .iter()
        .map(|&n| {
            let side = 4.0 * (n as f64 / 10.0).sqrt();
            ArenaSetup::new(
                PhysicsConfig::default(),
                n,
                (side, Edges::Periodic),
                CROWD_SECONDS,
            )
            .expect("valid")
        })
        .collect();
    let (mut singles, mut pairs, mut stepped) = (Vec::new(), Vec::new(), Vec::new());
    let mut crowd_times = vec![Vec::new(); crowds.len()];
    for _ in 0..repeats {
        singles.push(
            timed(|| {
                for i in 0..TRIALS {
                    std::hint::black_box(plan.run(i));
                }
            }) / TRIALS as f64,
        );
        pairs.push(
            timed(|| {
                for i in 0..TRIALS {
                    std::hint::black_box(pair.run(1, i).expect("a finite trial"));
                }
            }) / TRIALS as f64,
        );
        stepped.push(
            timed(|| {
                for i in 0..TRIALS {
                    std::hint::black_box(pair.run_stepped(1, i).expect("a finite trial"));
                }
            }) / TRIALS as f64,
        );
        for (setup, out) in crowds.iter().zip(&mut crowd_times) {
            out.push(timed(|| {
                std::hint::black_box(setup.run(1).expect("a finite run"));
            }));
        }
    }
    let (single, pair, stepped) = (median(singles), median(pairs), median(stepped));
    println!("one core, {repeats} runs interleaved, medians");
    println!("| trial | ms per trial | / single post |");
    println!("| --- | --- | --- |");
    println!(
        "| single post (paper's set-up) | {:.2} | 1.00 |",
        single * 1e3
    );
    println!(
        "| pair at 90 degrees | {:.2} | {:.2} |",
        pair * 1e3,
        pair / single
    );
    println!(
        "| pair at 90 degrees, stepped every step | {:.2} | {:.2} |",
        stepped * 1e3,
        stepped / single
    );
    println!();
    let steps = CROWD_SECONDS / PhysicsConfig::default().integrator.dt;
    println!("| crowd | area fraction | wall s per simulated s | us per robot per step |");
    println!("| --- | --- | --- | --- |");
    for (setup, times) in crowds.iter().zip(crowd_times) {
        let t = median(times);
        println!(
            "| {} robots, {:.2} m a side | {:.3} | {:.3} | {:.1} |",
            setup.robots,
            setup.side,
            setup.area_fraction(),
            t / CROWD_SECONDS,
            t / (steps * setup.robots as f64) * 1e6
        );
    }
}
