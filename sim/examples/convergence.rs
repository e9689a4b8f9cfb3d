//! Prints the time-step convergence study of `docs/physics.md`:
//! `cargo run --release -p sim --example convergence`.
//!
//! The first table is the default engine (ideal servos), the second rapier's. For each dt it
//! runs a 40 s free run (advance per cycle, the head path's lateral amplitude,
//! slip, joint tracking) and 40 s runs into the single post from three fixed starts (the final
//! heading, and how long the head touched the post). The finest step is the reference. A
//! third table trades the step against rapier's solver iterations (substeps and PGS sweeps),
//! to look for a cheaper setting of the same accuracy; a fourth varies the zero-speed
//! regularisation of the ground law at the default step.

use sim::experiment::free_run::{self, GaitFigures};
use sim::glam::DVec2;
use sim::physics::{Engine, StartPose, Tracking};
use sim::{PhysicsConfig, Simulation};
use std::time::Instant;

const DURATION: f64 = 40.0;

/// Head start offsets `x` (m) for the collision runs, all from `z = -0.30 m`. The first two
/// give clean head collisions; the third grazes the post for over a second near the split
/// between turning left and right, and shows how sensitive such a trial is.
const STARTS: [f64; 3] = [0.09, 0.11, 0.07];

/// `(1/dt, substeps, PGS sweeps)` for the solver table: the default first, then settings with
/// fewer steps or fewer substeps that might keep its accuracy at less cost.
const SOLVER_SETTINGS: [(f64, usize, usize); 9] = [
    (120.0, 4, 1),
    (120.0, 2, 1),
    (120.0, 2, 4),
    (60.0, 8, 1),
    (60.0, 4, 2),
    (40.0, 8, 1),
    (40.0, 4, 2),
    (30.0, 8, 1),
    (30.0, 4, 2),
];

struct Row {
    figures: GaitFigures,
    tracking: Tracking,
    /// Final heading (rad) and head contact time (s) for each of `STARTS`.
    collisions: Vec<(f64, f64)>,
    millis: f64,
}

/// The default configuration with `engine`.
fn with_engine(engine: Engine) -> PhysicsConfig {
    let mut config = PhysicsConfig::default();
    config.integrator.engine = engine;
    config
}

fn measure(config: &PhysicsConfig) -> Result<Row, String> {
    let free_start = StartPose {
        head: DVec2::ZERO,
        heading: 0.0,
    };
    let began = Instant::now();
    let free = free_run::simulate(config, free_start, DURATION).map_err(|e| e.to_string())?;
    let millis = began.elapsed().as_secs_f64() * 1e3;
    let figures = free_run::measure(&free.tracks, 7).map_err(|e| e.to_string())?;
    // The start heading that sends a free run along +z, at this engine's default step.
    let heading = free_run::calibrate_heading(&with_engine(config.integrator.engine))
        .map_err(|e| e.to_string())?;
    let period = config.gait.period();
    let mut collisions = Vec::new();
    for x in STARTS {
        let start = StartPose {
            head: DVec2::new(x, -0.30),
            heading,
        };
        let hit = free_run::record(config.clone(), start, DURATION).map_err(|e| e.to_string())?;
        let final_heading =
            free_run::heading_between(&hit.tracks, period, DURATION - 3.0 * period, DURATION)
                .ok_or("no final heading")?;
        let mut sim = Simulation::new(config.clone(), start).map_err(|e| e.to_string())?;
        let mut touching = 0.0;
        while sim.time() < DURATION {
            sim.step().map_err(|e| e.to_string())?;
            if sim.contacts().iter().any(|c| c.segment == 0) {
                touching += config.integrator.dt;
            }
        }
        collisions.push((final_heading, touching));
    }
    Ok(Row {
        figures,
        tracking: free.tracking.unwrap_or_default(),
        collisions,
        millis,
    })
}

/// Prints the dt table for `engine`; returns the finest step's advance per cycle.
fn dt_table(engine: Engine, steps: &[f64]) -> f64 {
    let mut rows = Vec::new();
    for &inv in steps {
        let mut config = with_engine(engine);
        config.integrator.dt = 1.0 / inv;
        match measure(&config) {
            Ok(row) => rows.push((inv, row)),
            Err(err) => {
                eprintln!("{engine:?}, dt = 1/{inv}: {err}");
                std::process::exit(1);
            }
        }
    }
    let reference = rows[0].1.figures.advance_per_cycle;
    let starts: Vec<String> = STARTS
        .iter()
        .map(|x| format!("x = {:+.0} cm: heading (deg), head contact (s)", x * 100.0))
        .collect();
    println!("{engine:?}:");
    println!();
    println!(
        "| dt (s) | advance per cycle (cm) | vs 1/{:.0} | head amplitude p-p (cm) | slip mid / tail (cm) | joint tracking rms / max (deg) | {} | ms per 40 s free run |",
        steps[0],
        starts.join(" | ")
    );
    println!(
        "| --- | --- | --- | --- | --- | ---{} | --- |",
        " | ---".repeat(STARTS.len())
    );
    for (inv, row) in &rows {
        let f = &row.figures;
        let collisions: Vec<String> = row
            .collisions
            .iter()
            .map(|(h, t)| format!("{:+.2}, {t:.2}", h.to_degrees()))
            .collect();
        println!(
            "| 1/{inv:.0} | {:.2} | {:+.2} % | {:.2} | {:.2} / {:.2} | {:.2} / {:.2} | {} | {:.0} |",
            f.advance_per_cycle * 100.0,
            (f.advance_per_cycle / reference - 1.0) * 100.0,
            f.lateral_amplitude * 100.0,
            f.slip_mid * 100.0,
            f.slip_tail * 100.0,
            row.tracking.rms.to_degrees(),
            row.tracking.max.to_degrees(),
            collisions.join(" | "),
            row.millis,
        );
    }
    println!();
    reference
}

fn main() {
    dt_table(
        Engine::Ideal,
        &[2000.0, 1000.0, 500.0, 240.0, 120.0, 60.0, 30.0, 20.0, 15.0],
    );
    let reference = dt_table(
        Engine::Rapier,
        &[2000.0, 1000.0, 500.0, 240.0, 120.0, 60.0, 30.0],
    );
    println!();
    println!(
        "Rapier's solver settings:\n\n| dt (s) | substeps | PGS sweeps | substep (s) | advance (cm) | vs 1/2000 | amplitude (cm) | tracking rms / max (deg) | x = +9 cm heading (deg) | x = +11 cm heading (deg) | ms per 40 s free run (median of 3) |"
    );
    println!("| --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- |");
    for (inv, substeps, sweeps) in SOLVER_SETTINGS {
        let mut config = with_engine(Engine::Rapier);
        config.integrator.dt = 1.0 / inv;
        config.integrator.solver_iterations = substeps;
        config.integrator.pgs_iterations = sweeps;
        let mut runs = Vec::new();
        for _ in 0..3 {
            match measure(&config) {
                Ok(row) => runs.push(row),
                Err(err) => {
                    eprintln!("dt = 1/{inv}, {substeps} x {sweeps}: {err}");
                    std::process::exit(1);
                }
            }
        }
        runs.sort_by(|a, b| a.millis.total_cmp(&b.millis));
        let row = &runs[1];
        let f = &row.figures;
        println!(
            "| 1/{inv:.0} | {substeps} | {sweeps} | 1/{:.0} | {:.2} | {:+.2} % | {:.2} | {:.2} / {:.2} | {:+.2} | {:+.2} | {:.0} |",
            inv * substeps as f64,
            f.advance_per_cycle * 100.0,
            (f.advance_per_cycle / reference - 1.0) * 100.0,
            f.lateral_amplitude * 100.0,
            row.tracking.rms.to_degrees(),
            row.tracking.max.to_degrees(),
            row.collisions[0].0.to_degrees(),
            row.collisions[1].0.to_degrees(),
            row.millis,
        );
    }

    println!();
    println!(
        "Regularisation, default engine:\n\n| regularisation speed (m/s) | advance per cycle (cm) | head amplitude p-p (cm) | slip tail (cm) |"
    );
    println!("| --- | --- | --- | --- |");
    for v_reg in [1e-5, 1e-4, 1e-3] {
        let mut config = PhysicsConfig::default();
        config.integrator.regularization = v_reg;
        match measure(&config) {
            Ok(row) => println!(
                "| {v_reg:.0e} | {:.2} | {:.2} | {:.2} |",
                row.figures.advance_per_cycle * 100.0,
                row.figures.lateral_amplitude * 100.0,
                row.figures.slip_tail * 100.0
            ),
            Err(err) => {
                eprintln!("regularisation {v_reg}: {err}");
                std::process::exit(1);
            }
        }
    }
}
