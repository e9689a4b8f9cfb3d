//! Prints the cost of one trial at the default settings: `cargo bench -p sim --bench trial`:
//! 40 s of free and of single-post stepping, and whole trials (placement, run, measurement)
//! of the default ensemble from seed 1, the same trials the browser benchmark runs; for each
//! engine in the same run (the compliant one with the soft springs preset), and their ratios
//! to the ideal servos. Then the cost of a step among 10,000 posts against
//! one, and of a field trial against a single-post trial per simulated second.
//!
//! No criterion: it would double the build. Each figure is the median of repeated runs, with
//! the minimum and maximum beside it, because this machine is shared and noisy.

use sim::glam::DVec2;
use sim::physics::{Engine, Integrator, StartPose};
use sim::{PhysicsConfig, PostLayout, Simulation};
use sim::{Placement, Plan, Setup};
use std::time::Instant;

/// Runs `duration` s of `config` from `start`; returns seconds of wall time and steps taken.
fn run(config: &PhysicsConfig, start: StartPose, duration: f64) -> (f64, u64) {
    let began = Instant::now();
    let Ok(mut sim) = Simulation::new(config.clone(), start) else {
        return (f64::NAN, 0);
    };
    while sim.time() < duration {
        if sim.step().is_err() {
            break;
        }
    }
    (began.elapsed().as_secs_f64(), sim.steps())
}

fn summary(mut samples: Vec<f64>) -> (f64, f64, f64) {
    samples.sort_by(f64::total_cmp);
    (
        samples[samples.len() / 2],
        samples[0],
        samples[samples.len() - 1],
    )
}

fn main() {
    let repeats: usize = std::env::var("BENCH_REPEATS")
        .ok()
        .and_then(|s| s.parse().ok())
        .unwrap_or(9);
    let trials: u64 = std::env::var("BENCH_TRIALS")
        .ok()
        .and_then(|s| s.parse().ok())
        .unwrap_or(40);
    let start = StartPose {
        head: DVec2::new(-0.10, -0.12),
        heading: 65f64.to_radians(),
    };
    let dt = Integrator::default().dt;
    println!(
        "dt = 1/{:.0} s (rapier: {} substeps); {repeats} runs each, one core",
        1.0 / dt,
        Integrator::default().solver_iterations
    );
    println!("| engine | trial | median ms | min ms | max ms | us per step |");
    println!("| --- | --- | --- | --- | --- | --- |");
    let mut medians = Vec::new();
    let mut saving = f64::NAN;
    // The compliant engine at moderate compliance: the soft springs preset (0.5 N m/rad).
    for engine in [Engine::Ideal, Engine::Compliant, Engine::Rapier] {
        let mut single = PhysicsConfig::default();
        single.integrator.engine = engine;
        if engine == Engine::Compliant {
            single.servos = sim::Servos::SOFT;
        }
        let free = PhysicsConfig {
            posts: PostLayout::None,
            ..single.clone()
        };
        let mut row = Vec::new();
        for (name, config) in [("40 s free run", &free), ("40 s single post", &single)] {
            let mut wall = Vec::new();
            let mut steps = 0;
            for _ in 0..repeats {
                let (seconds, n) = run(config, start, 40.0);
                wall.push(seconds * 1e3);
                steps = n;
            }
            let (median, min, max) = summary(wall);
            println!(
                "| {engine:?} | {name} | {median:.1} | {min:.1} | {max:.1} | {:.2} |",
                median * 1e3 / steps as f64
            );
            row.push(median);
        }
        let Ok(setup) = Setup::new(single, 120.0) else {
            println!("the default set-up failed");
            return;
        };
        let plan = Plan::new(setup, Placement::Random, 1, 1000);
        let (mut wall, mut stepped) = (Vec::new(), Vec::new());
        for i in 0..trials {
            let began = Instant::now();
            let _ = plan.run(i);
            wall.push(began.elapsed().as_secs_f64() * 1e3);
            // The same trial stepping every step, interleaved: what reading the free run saves.
            if engine == Engine::Ideal {
                let began = Instant::now();
                let _ = plan.setup.run_stepped(i, plan.start(i));
                stepped.push(began.elapsed().as_secs_f64() * 1e3);
            }
        }
        let (median, min, max) = summary(wall);
        println!(
            "| {engine:?} | whole trials (seed 1, first {trials} of 1000) | {median:.1} | {min:.1} | {max:.1} | |"
        );
        if !stepped.is_empty() {
            let (every, low, high) = summary(stepped);
            println!(
                "| {engine:?} | the same, stepping every step | {every:.1} | {low:.1} | {high:.1} | |"
            );
            saving = every / median;
        }
        row.push(median);
        medians.push(row);
    }
    println!();
    println!(
        "whole trials, reading the free run out of reach of the post / stepping every step, same run: {saving:.2}x faster"
    );
    println!();
    for (name, k) in [("compliant (soft springs)", 1), ("rapier", 2)] {
        println!(
            "{name} / ideal servos, same run: free run {:.1}x, single post {:.1}x, whole trials {:.1}x",
            medians[k][0] / medians[0][0],
            medians[k][1] / medians[0][1],
            medians[k][2] / medians[0][2]
        );
    }
    field_against_one_post(repeats, start);
}

/// The cost of a step among 10,000 posts: 40 s inside a 100 x 100 square lattice (gaps of
/// 15 cm, narrower than the robot's swing, so it keeps meeting posts), against 40 s at the same
/// place in a 30 x 30 lattice of the same pitch (the same posts near the robot: what the cost
/// may depend on), and against 40 s toward the single post. Ideal servos, median of `repeats`
/// runs each, interleaved.
fn field_against_one_post(repeats: usize, single_start: StartPose) {
    let single = PhysicsConfig::default();
    let lattice = |rows, columns, gap| PhysicsConfig {
        posts: PostLayout::Lattice(sim::world::Lattice {
            symmetry: sim::world::LatticeKind::Square,
            gap,
            radius: sim::POST_RADIUS,
            angle: 0.0,
            rows,
            columns,
        }),
        ..single.clone()
    };
    // Between the two middle columns, five rows into the lattice.
    let inside = StartPose {
        head: DVec2::new(0.0, 5.0 * 0.195 + 0.1),
        heading: 0.0,
    };
    // Between the two middle columns of a lattice with 60 cm gaps: no post within reach.
    let sparse = StartPose {
        head: DVec2::new(0.0, 5.0 * 0.645 + 0.1),
        heading: 0.0,
    };
    let cases = [
        ("1 (single post)", single.clone(), single_start),
        (
            "900 (a 30 x 30 lattice, 15 cm gaps)",
            lattice(30, 30, 0.15),
            inside,
        ),
        (
            "10,000 (a 100 x 100 lattice, 15 cm gaps)",
            lattice(100, 100, 0.15),
            inside,
        ),
        (
            "10,000 (a 100 x 100 lattice, 60 cm gaps: none within reach)",
            lattice(100, 100, 0.6),
            sparse,
        ),
    ];
    let mut costs = vec![Vec::new(); cases.len()];
    for _ in 0..repeats {
        for (k, (_, config, start)) in cases.iter().enumerate() {
            let (s, n) = run(config, *start, 40.0);
            costs[k].push(s * 1e6 / n.max(1) as f64);
        }
    }
    println!();
    println!("| posts | us per step (median) | steps in contact of 4800 |");
    println!("| --- | --- | --- |");
    let mut medians = Vec::new();
    for ((name, config, start), cost) in cases.iter().zip(costs) {
        let mut contacts = 0;
        if let Ok(mut sim) = Simulation::new(config.clone(), *start) {
            while sim.time() < 40.0 && sim.step().is_ok() {
                contacts += usize::from(!sim.contacts().is_empty());
            }
        }
        let (median, _, _) = summary(cost);
        println!("| {name} | {median:.2} | {contacts} |");
        medians.push(median);
    }
    println!(
        "per step, same run: 10,000 posts / 900 posts (the same posts near the robot) {:.2}x; \
         10,000 posts / the single post {:.2}x; 10,000 posts out of reach / the single post \
         {:.2}x",
        medians[2] / medians[1],
        medians[2] / medians[0],
        medians[3] / medians[0]
    );
    field_trial_against_single_post_trial(repeats);
}

/// Whole field trials in a 40 cm x 3 m random field covering 3 % (start, run, records)
/// against whole single-post trials, per simulated second: the median of `repeats` runs of
/// eight trials each, interleaved.
fn field_trial_against_single_post_trial(repeats: usize) {
    let field = sim::experiment::FieldSetup::new(
        PhysicsConfig {
            posts: PostLayout::Random(sim::world::RandomField {
                density: sim::world::Density::AreaFraction(0.03),
                radius_min: sim::POST_RADIUS,
                radius_max: sim::POST_RADIUS,
                min_gap: 0.0,
                width: 0.4,
                depth: 3.0,
                seed: 1,
            }),
            ..PhysicsConfig::default()
        },
        200.0,
        3,
    )
    .expect("the field's set-up");
    let single = Setup::new(PhysicsConfig::default(), 120.0).expect("the default set-up");
    let plan = Plan::new(single, Placement::Random, 1, 1000);
    let (mut field_cost, mut single_cost) = (Vec::new(), Vec::new());
    let (mut field_sim, mut single_sim) = (0.0, 0.0);
    for _ in 0..repeats {
        let began = Instant::now();
        let simulated: f64 = (0..8)
            .map(|i| field.run(i, field.place(1, i)).duration)
            .sum();
        field_cost.push(began.elapsed().as_secs_f64() * 1e3 / simulated);
        field_sim = simulated / 8.0;
        let began = Instant::now();
        let simulated: f64 = (0..8).map(|i| plan.run(i).duration).sum();
        single_cost.push(began.elapsed().as_secs_f64() * 1e3 / simulated);
        single_sim = simulated / 8.0;
    }
    let (f, _, _) = summary(field_cost);
    let (one, _, _) = summary(single_cost);
    println!();
    println!("| trial | simulated s (mean of 8) | ms of wall time per simulated s (median) |");
    println!("| --- | --- | --- |");
    println!("| 40 cm x 3 m random field, 3 % covered | {field_sim:.1} | {f:.3} |");
    println!("| single post (default ensemble, seed 1) | {single_sim:.1} | {one:.3} |");
    println!(
        "field trial / single-post trial, per simulated second, same run: {:.2}x",
        f / one
    );
}
