//! The native soak: `cargo run --release -p sim --example soak [-- TRIALS [EVERY]]` runs
//! TRIALS default trials (1,000,000 unless given) of one `Plan` on every core into one
//! `Ensemble`, and prints the process's resident memory every EVERY trials (100,000), with the
//! growth per trial since the first report. The ensemble keeps one `Summary` per trial, so the
//! memory may grow by about that much per trial and by nothing else; `Summary`'s size is
//! printed for comparison.
//!
//! Resident memory is read from `/proc/self/statm` (Linux); elsewhere it prints "n/a".

use sim::{Ensemble, MapGrid, PhysicsConfig, Placement, Plan, Setup, Summary};
use std::sync::atomic::{AtomicU64, Ordering};
use std::sync::mpsc;

/// Resident memory in bytes, if the platform says.
fn resident() -> Option<u64> {
    let statm = std::fs::read_to_string("/proc/self/statm").ok()?;
    let pages: u64 = statm.split_whitespace().nth(1)?.parse().ok()?;
    Some(pages * 4096)
}

fn mib(bytes: Option<u64>) -> String {
    bytes.map_or("n/a".into(), |b| format!("{:.1} MiB", b as f64 / 1048576.0))
}

fn main() {
    let mut args = std::env::args().skip(1);
    let trials: u64 = args
        .next()
        .and_then(|s| s.parse().ok())
        .unwrap_or(1_000_000);
    let every: u64 = args
        .next()
        .and_then(|s| s.parse().ok())
        .unwrap_or(100_000)
        .max(1);
    let Ok(setup) = Setup::new(PhysicsConfig::default(), 120.0) else {
        eprintln!("the default set-up failed");
        return;
    };
    let plan = Plan::new(setup, Placement::Random, 1, trials);
    let workers = std::thread::available_parallelism().map_or(2, |n| n.get());
    println!(
        "{trials} default trials on {workers} threads; size_of::<Summary>() = {} bytes",
        size_of::<Summary>()
    );
    println!("| trials | resident | growth since the first report, bytes per trial | trials/s |");
    println!("| --- | --- | --- | --- |");
    let next = AtomicU64::new(0);
    let began = std::time::Instant::now();
    let mut ensemble = Ensemble::new(MapGrid::default());
    let mut first: Option<(u64, u64)> = None;
    std::thread::scope(|scope| {
        let (send, receive) = mpsc::sync_channel(256);
        for _ in 0..workers {
            let send = send.clone();
            let (plan, next) = (&plan, &next);
            scope.spawn(move || {
                loop {
                    let i = next.fetch_add(1, Ordering::Relaxed);
                    if i >= trials {
                        return;
                    }
                    let record = plan.run(i);
                    let pixels = MapGrid::default().pixels_crossed(&record.path);
                    if send.send((Summary::of(&record), pixels)).is_err() {
                        return;
                    }
                }
            });
        }
        drop(send);
        let mut done = 0u64;
        for (summary, pixels) in receive {
            ensemble.add_parts(summary, &pixels);
            done += 1;
            if done.is_multiple_of(every) || done == trials {
                let now = resident();
                let growth = match (first, now) {
                    (Some((n0, r0)), Some(r)) if done > n0 => {
                        format!("{:.0}", (r as f64 - r0 as f64) / (done - n0) as f64)
                    }
                    _ => "—".into(),
                };
                if first.is_none() {
                    first = now.map(|r| (done, r));
                }
                println!(
                    "| {done} | {} | {growth} | {:.0} |",
                    mib(now),
                    done as f64 / began.elapsed().as_secs_f64()
                );
            }
        }
    });
    println!("fingerprint {:016x}", ensemble.fingerprint());
}
