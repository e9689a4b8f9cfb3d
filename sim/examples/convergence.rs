//! Prints the time-step convergence study of `docs/physics.md`:
//! `cargo run --release -p sim --example convergence`.
//!
//! For each dt it runs a 40 s free run (advance per cycle, the head path's lateral amplitude,
//! slip, joint tracking) and a 40 s run into the single post from a fixed start (the final
//! heading). The finest step is the reference. A second table varies the zero-speed
//! regularisation of the ground law at the default step.

use sim::PhysicsConfig;
use sim::free_run::{self, GaitFigures};
use sim::glam::DVec2;
use sim::simulation::{StartPose, Tracking};
use std::time::Instant;

const DURATION: f64 = 40.0;

struct Row {
    figures: GaitFigures,
    tracking: Tracking,
    final_heading: f64,
    millis: f64,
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
    let post_start = StartPose {
        head: DVec2::new(-0.10, -0.12),
        heading: 65f64.to_radians(),
    };
    let hit = free_run::record(config.clone(), post_start, DURATION).map_err(|e| e.to_string())?;
    let period = config.gait.period();
    let final_heading = free_run::heading_between(&hit.tracks, DURATION - 3.0 * period, DURATION)
        .ok_or("no final heading")?;
    Ok(Row {
        figures,
        tracking: free.tracking,
        final_heading,
        millis,
    })
}

fn main() {
    let steps = [2000.0, 1000.0, 500.0, 240.0, 120.0, 60.0, 30.0];
    let mut rows = Vec::new();
    for inv in steps {
        let mut config = PhysicsConfig::default();
        config.integrator.dt = 1.0 / inv;
        match measure(&config) {
            Ok(row) => rows.push((inv, row)),
            Err(err) => {
                eprintln!("dt = 1/{inv}: {err}");
                std::process::exit(1);
            }
        }
    }
    let reference = rows[0].1.figures.advance_per_cycle;
    println!(
        "| dt (s) | advance per cycle (cm) | vs 1/2000 | head amplitude p-p (cm) | slip mid / tail (cm) | joint tracking rms / max (deg) | heading after the post (deg) | ms per 40 s free run |"
    );
    println!("| --- | --- | --- | --- | --- | --- | --- | --- |");
    for (inv, row) in &rows {
        let f = &row.figures;
        println!(
            "| 1/{inv:.0} | {:.2} | {:+.2} % | {:.2} | {:.2} / {:.2} | {:.2} / {:.2} | {:.1} | {:.0} |",
            f.advance_per_cycle * 100.0,
            (f.advance_per_cycle / reference - 1.0) * 100.0,
            f.lateral_amplitude * 100.0,
            f.slip_mid * 100.0,
            f.slip_tail * 100.0,
            row.tracking.rms.to_degrees(),
            row.tracking.max.to_degrees(),
            row.final_heading.to_degrees(),
            row.millis,
        );
    }

    println!();
    println!(
        "| regularisation speed (m/s) | advance per cycle (cm) | head amplitude p-p (cm) | slip tail (cm) |"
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
