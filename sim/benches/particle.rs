//! Prints the cost of the particle model's collision-state map at the default gait:
//! `cargo bench -p sim --bench particle`. The median of repeated runs, with the minimum and
//! maximum, and one trial's cost beside it for scale.

use sim::experiment::trial::Setup;
use sim::model::particle::Drive;
use sim::{POST_RADIUS, PhysicsConfig};
use std::time::Instant;

fn main() {
    let repeats: usize = std::env::var("BENCH_REPEATS")
        .ok()
        .and_then(|s| s.parse().ok())
        .unwrap_or(9);
    let began = Instant::now();
    let setup = Setup::new(PhysicsConfig::default(), 120.0).expect("the default set-up runs");
    let setup_s = began.elapsed().as_secs_f64();
    let began = Instant::now();
    let drive = Drive::new(&setup).expect("the default drive runs");
    let drive_s = began.elapsed().as_secs_f64();
    println!("set-up (calibration) {setup_s:.2} s, drive (6 free periods) {drive_s:.2} s");
    println!("| states (eta x phi) | median ms | min ms | max ms | ns per state | allowed |");
    println!("| --- | --- | --- | --- | --- | --- |");
    for (eta, phi) in [(100, 100), (400, 250)] {
        let mut wall = Vec::new();
        let mut allowed = 0.0;
        for _ in 0..repeats {
            let began = Instant::now();
            let map = drive.state_map(POST_RADIUS, eta, phi);
            wall.push(began.elapsed().as_secs_f64() * 1e3);
            allowed = map.allowed_fraction();
        }
        wall.sort_by(f64::total_cmp);
        let median = wall[wall.len() / 2];
        println!(
            "| {} ({eta} x {phi}) | {median:.1} | {:.1} | {:.1} | {:.0} | {:.0} % |",
            eta * phi,
            wall[0],
            wall[wall.len() - 1],
            median * 1e6 / (eta * phi) as f64,
            allowed * 100.0
        );
    }
}
