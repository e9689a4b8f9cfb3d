//! Prints the calibration table of `docs/physics.md`: the real robot's tracked free run beside
//! the simulation at the default parameters.
//!
//! `cargo run --release -p sim --example calibration [path/to/free_run_markers.csv]`
//! (default: `data/robot/free_run_markers.csv`). The environment variable `BODY` (`paper` or
//! `robot`) picks the body, and `AMPLITUDE` (rad), `PERP_SCALE`, `CREEP` (m/s), `SEGMENT`
//! (the joint pitch, m) and `WHEEL_OFFSET` (m) override those parameters. A second table gives
//! each marker's lateral swing, head to tail.

use sim::PhysicsConfig;
use sim::experiment::free_run::{self, GaitFigures};
use sim::glam::DVec2;
use sim::physics::StartPose;

/// A table row: the quantity, how to read it from the figures, and its unit.
type Row = (&'static str, fn(&GaitFigures) -> f64, &'static str);

fn main() {
    // Optional overrides, to see which knob closes a gap.
    let knob = |name: &str| std::env::var(name).ok().and_then(|v| v.parse::<f64>().ok());
    let path = std::env::args().nth(1).unwrap_or_else(|| {
        concat!(
            env!("CARGO_MANIFEST_DIR"),
            "/../data/robot/free_run_markers.csv"
        )
        .into()
    });
    let text = match std::fs::read_to_string(&path) {
        Ok(text) => text,
        Err(err) => {
            eprintln!("cannot read {path}: {err}");
            std::process::exit(2);
        }
    };
    let robot = match sim::io::markers::parse(&text)
        .map_err(|e| e.to_string())
        .and_then(|tracks| {
            // The real robot's markers: m0 at the head, m7 mid-body, m13 at the tail end.
            let figures = free_run::measure(&tracks, 7).map_err(|e| e.to_string())?;
            Ok((
                figures,
                free_run::marker_swings(&tracks).map_err(|e| e.to_string())?,
            ))
        }) {
        Ok(measured) => measured,
        Err(err) => {
            eprintln!("{path}: {err}");
            std::process::exit(2);
        }
    };
    let mut config = PhysicsConfig::default();
    // BODY=robot: the real robot's own body and its commanded 40 degrees (`sim::Body`).
    if let Some(body) = std::env::var("BODY")
        .ok()
        .and_then(|b| sim::Body::from_name(&b))
    {
        config = config.with_body(body);
    }
    if let Some(amplitude) = knob("AMPLITUDE") {
        config.gait.amplitude = amplitude;
    }
    if let Some(perp_scale) = knob("PERP_SCALE")
        && let sim::Medium::Wheels { perp_scale: p, .. } = &mut config.medium
    {
        *p = perp_scale;
    }
    if let Some(speed) = knob("CREEP")
        && let sim::Medium::Wheels { creep, .. } = &mut config.medium
    {
        *creep = speed;
    }
    if let Some(pitch) = knob("SEGMENT") {
        config.robot.segment_length = pitch;
    }
    if let Some(offset) = knob("WHEEL_OFFSET") {
        config.robot.wheel_offset = offset;
    }
    let start = StartPose {
        head: DVec2::ZERO,
        heading: 0.0,
    };
    let simulated = match free_run::simulate(&config, start, 37.0)
        .map_err(|e| e.to_string())
        .and_then(|run| {
            let figures = free_run::measure(&run.tracks, 7).map_err(|e| e.to_string())?;
            Ok((
                figures,
                free_run::marker_swings(&run.tracks).map_err(|e| e.to_string())?,
            ))
        }) {
        Ok(measured) => measured,
        Err(err) => {
            eprintln!("simulation: {err}");
            std::process::exit(1);
        }
    };
    let rows: [Row; 7] = [
        ("mean speed", |f| f.speed * 100.0, "cm/s"),
        ("period", |f| f.period, "s"),
        ("advance per cycle", |f| f.advance_per_cycle * 100.0, "cm"),
        (
            "head path lateral amplitude, peak to peak",
            |f| f.lateral_amplitude * 100.0,
            "cm",
        ),
        (
            "slip: mid-body marker from the head path, mean",
            |f| f.slip_mid * 100.0,
            "cm",
        ),
        (
            "slip: tail marker from the head path, mean",
            |f| f.slip_tail * 100.0,
            "cm",
        ),
        (
            "slip: tail marker from the head path, max",
            |f| f.slip_tail_max * 100.0,
            "cm",
        ),
    ];
    println!("| quantity | robot | simulation | simulation / robot |");
    println!("| --- | --- | --- | --- |");
    for (name, get, unit) in rows {
        let (r, s) = (get(&robot.0), get(&simulated.0));
        println!("| {name} ({unit}) | {r:.2} | {s:.2} | {:.2} |", s / r);
    }
    println!();
    println!("| marker | robot's swing (cm) | simulation's (cm) | simulation / robot |");
    println!("| --- | --- | --- | --- |");
    for (k, (r, s)) in robot.1.iter().zip(&simulated.1).enumerate() {
        println!(
            "| m{k} | {:.2} | {:.2} | {:.2} |",
            r * 100.0,
            s * 100.0,
            s / r
        );
    }
}
