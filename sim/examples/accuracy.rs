//! Prints the accuracy table of `docs/physics.md` ("Accuracy against a fine step"): the same
//! trials at the default step and at a fine reference step, compared trial by trial.
//!
//! `cargo run --release -p sim --example accuracy -- [TRIALS] [single|row] [REFERENCE_HZ]`
//! (defaults: 200 single-post trials from seed 1, the reference at 1000 steps a second).
//! `CANDIDATE_HZ` sets the candidate's step (default: the default step, 1/120 s).
//! `WRITE=FILE` also writes the reference's starts and figures as JSON, the fixed set that
//! `tests/tests/accuracy.rs` holds the default step to.

use sim::PhysicsConfig;
use sim::experiment::accuracy::{Accuracy, Figures};
use sim::experiment::trial::{Placement, Setup};
use sim::glam::DVec2;
use sim::world::PostLayout;
use std::time::Instant;

fn main() {
    let arg = |k: usize| std::env::args().nth(k);
    let trials: u64 = arg(1).and_then(|v| v.parse().ok()).unwrap_or(200);
    let row = arg(2).as_deref() == Some("row");
    let reference_hz: f64 = arg(3).and_then(|v| v.parse().ok()).unwrap_or(1000.0);
    let mut physics = PhysicsConfig::default();
    if row {
        physics.posts = PostLayout::Row {
            count: 5,
            gap: 0.069,
            radius: 0.0225,
        };
    }
    if let Some(hz) = std::env::var("CANDIDATE_HZ")
        .ok()
        .and_then(|v| v.parse::<f64>().ok())
    {
        physics.integrator.dt = 1.0 / hz;
    }
    let mut fine = physics.clone();
    fine.integrator.dt = 1.0 / reference_hz;
    let (candidate, reference) = match (Setup::new(physics, 120.0), Setup::new(fine, 120.0)) {
        (Ok(c), Ok(r)) => (c, r),
        (Err(e), _) | (_, Err(e)) => {
            eprintln!("set-up: {e}");
            std::process::exit(2);
        }
    };
    // Both run the candidate's starts: the reference's own placement box differs a little.
    let starts: Vec<DVec2> = (0..trials)
        .map(|k| candidate.place(Placement::Random, 1, k, trials))
        .collect();
    let (ours, ms_ours) = run(&candidate, &starts, Setup::run);
    let (stepped, ms_stepped) = run(&candidate, &starts, Setup::run_stepped);
    let (theirs, ms_theirs) = run(&reference, &starts, Setup::run);
    let a = Accuracy::compare(&ours, &theirs, candidate.physics.integrator.dt);
    let s = Accuracy::compare(&stepped, &theirs, candidate.physics.integrator.dt);
    let own = Accuracy::compare(&ours, &stepped, candidate.physics.integrator.dt);
    println!(
        "{trials} {} trials, seed 1: dt = 1/{:.0} s against 1/{reference_hz:.0} s",
        if row { "row" } else { "single-post" },
        1.0 / candidate.physics.integrator.dt
    );
    println!();
    println!(
        "| measure | default against reference | every step against reference | default against every step | bound |"
    );
    println!("| --- | --- | --- | --- | --- |");
    let row = |name: &str, get: &dyn Fn(&Accuracy) -> String, bound: &str| {
        println!(
            "| {name} | {} | {} | {} | {bound} |",
            get(&a),
            get(&s),
            get(&own)
        );
    };
    row(
        "trials compared (unmatched)",
        &|x| format!("{} ({})", x.trials, x.unmatched),
        "all",
    );
    row(
        "median \\|delta theta\\| (deg)",
        &|x| format!("{:.3}", x.theta_median_deg),
        "0.3",
    );
    row(
        "95th percentile (deg)",
        &|x| format!("{:.3}", x.theta_p95_deg),
        "1",
    );
    row("largest (deg)", &|x| format!("{:.2}", x.theta_max_deg), "");
    let ms = |s: f64| s * 1e3;
    row(
        "t0: within a step; median \\|delta\\| (ms)",
        &|x| format!("{:.3}; {:.1}", x.t0_within_step, ms(x.t0_median)),
        "a step",
    );
    row(
        "tau_max: within a step; median \\|delta\\| (ms)",
        &|x| format!("{:.3}; {:.1}", x.tau_max_within_step, ms(x.tau_max_median)),
        "a step",
    );
    row(
        "t_transit: within a step; median \\|delta\\| (ms)",
        &|x| {
            format!(
                "{:.3}; {:.1}",
                x.t_transit_within_step,
                ms(x.t_transit_median)
            )
        },
        "a step",
    );
    row("same class", &|x| format!("{:.3}", x.same_class), "0.99");
    row("within the bound", &|x| x.within_bound().to_string(), "");
    println!();
    println!(
        "cost per trial and core, same run: default {ms_ours:.2} ms, every step {ms_stepped:.2} ms \
         ({:.2}x), reference {ms_theirs:.1} ms",
        ms_stepped / ms_ours
    );
    if let Ok(path) = std::env::var("WRITE") {
        let set: Vec<(DVec2, Option<Figures>)> = starts.iter().copied().zip(theirs).collect();
        let text = serde_json::to_string_pretty(&set).expect("JSON");
        if let Err(e) = std::fs::write(&path, text) {
            eprintln!("{path}: {e}");
            std::process::exit(2);
        }
    }
}

/// Runs `setup` from each start, on every core; the figures in order, and the mean wall time
/// per trial and core, ms.
fn run(
    setup: &Setup,
    starts: &[DVec2],
    how: fn(&Setup, u64, DVec2) -> sim::experiment::trial::TrialRecord,
) -> (Vec<Option<Figures>>, f64) {
    let threads = std::thread::available_parallelism().map_or(1, |n| n.get());
    let began = Instant::now();
    let mut out = vec![None; starts.len()];
    std::thread::scope(|scope| {
        for (t, chunk) in out
            .chunks_mut(starts.len().div_ceil(threads).max(1))
            .enumerate()
        {
            let first = t * starts.len().div_ceil(threads).max(1);
            scope.spawn(move || {
                for (i, slot) in chunk.iter_mut().enumerate() {
                    let k = first + i;
                    *slot = Figures::of_record(&how(setup, k as u64, starts[k]));
                }
            });
        }
    });
    let ms = began.elapsed().as_secs_f64() * 1e3 * threads as f64 / starts.len().max(1) as f64;
    (out, ms)
}
