//! The lab keeps finished trials on its host's shelf and offers them back, driven through the
//! UI with egui_kittest: a run stopped half-way (a reloaded page) is offered on the next
//! start; Resume adds the kept trials and runs only the others, to the same fingerprint as an
//! uninterrupted run; Start over drops them; a damaged shelf is a notice, never a panic.
//! Trials run on the UI thread here; the shelf is in memory, shared by the two labs as the
//! browser's storage is shared by a page and its reload.

use app::Startup;
use app::keep::{MemoryShelf, Shelf as _};
use egui_kittest::kittest::Queryable as _;
use std::cell::RefCell;
use std::collections::BTreeMap;
use std::rc::Rc;

/// The most frames a test waits for an ensemble of eight trials (each frame steps 8 ms).
const MAX_FRAMES: usize = 5_000;

mod common;
use common::Lab;

/// The status hook's values, as the page's `data-` attributes.
type Seen = Rc<RefCell<BTreeMap<String, String>>>;

fn config() -> sim::Config {
    sim::Config {
        trials: 8,
        seed: 3,
        ..sim::Config::default()
    }
}

/// A lab of `config()` keeping its trials on `shelf`, reporting its status to the result.
fn lab(shelf: &MemoryShelf) -> (Lab, Seen) {
    let seen = Seen::default();
    let to = Rc::clone(&seen);
    let startup = Startup {
        config: Some(Ok(config())),
        shelf: Some(Box::new(shelf.clone())),
        ..Default::default()
    };
    let sink = Box::new(move |k: &str, v: &str| {
        to.borrow_mut().insert(k.into(), v.into());
    });
    (common::lab(startup, Some(sink)), seen)
}

fn status(seen: &Seen, key: &str) -> String {
    seen.borrow().get(key).cloned().unwrap_or_default()
}

fn step_until(harness: &mut Lab, what: &str, done: impl Fn() -> bool) {
    for _ in 0..MAX_FRAMES {
        if done() {
            return;
        }
        harness.step();
    }
    panic!("{what}: not after {MAX_FRAMES} frames");
}

fn click(harness: &mut Lab, label: &str) {
    harness.get_by_label(label).click();
    harness.run_steps(3);
}

/// The fingerprint of the whole ensemble run here, natively, without the lab.
fn uninterrupted() -> String {
    let config = config();
    let setup = sim::Setup::new(config.physics.clone(), config.time_cap).expect("it calibrates");
    let plan = sim::Plan::new(setup, config.placement, config.seed, config.trials);
    let mut ensemble = sim::Ensemble::new(sim::MapGrid::default());
    for k in plan.indices() {
        ensemble.add(&plan.run(k));
    }
    format!("{:016x}", ensemble.fingerprint())
}

/// Runs `config()` until `stop_at` trials are done, then drops the lab as a reload would.
fn run_partly(shelf: &MemoryShelf, stop_at: u64) {
    let (mut harness, seen) = lab(shelf);
    assert_eq!(status(&seen, "kept"), "", "nothing kept yet");
    click(&mut harness, "Run ensemble");
    click(&mut harness, "Run without guessing");
    step_until(&mut harness, "trials finish", || {
        status(&seen, "trials").parse::<u64>().unwrap_or(0) >= stop_at
    });
    // A second passes, so the batch is written, as it is in a page left running.
    std::thread::sleep(app::keep::FLUSH_EVERY);
    harness.run_steps(2);
}

#[test]
fn a_run_cut_short_is_offered_back_and_resumes_to_the_same_fingerprint() {
    let shelf = MemoryShelf::default();
    run_partly(&shelf, 3);
    // The reloaded page: the same set-up, its kept trials offered.
    let (mut harness, seen) = lab(&shelf);
    let kept = status(&seen, "kept");
    let (n, total) = kept.split_once('/').expect("an offer, kept/total");
    let n: u64 = n.parse().expect("a count");
    assert!((3..8).contains(&n) && total == "8", "offered {kept}");
    harness.get_by_label_contains(&format!("{n} of 8 trials of this set-up were kept"));
    assert!(status(&seen, "resume-at").contains(','), "where Resume is");
    click(&mut harness, "Resume");
    assert_eq!(status(&seen, "kept"), "", "the offer is taken");
    assert_eq!(status(&seen, "trials-resumed"), n.to_string());
    assert!(
        status(&seen, "trials").parse::<u64>().unwrap_or(0) >= n,
        "the kept trials are in at once"
    );
    step_until(&mut harness, "the resumed run ends", || {
        !status(&seen, "fingerprint").is_empty()
    });
    assert_eq!(status(&seen, "trials"), "8");
    assert_eq!(status(&seen, "fingerprint"), uninterrupted());
    assert_eq!(status(&seen, "notice"), "", "nothing to report");
    // A finished run is kept whole: the next visit offers all of it, and resuming it runs
    // nothing.
    drop(harness);
    let (mut harness, seen) = lab(&shelf);
    assert_eq!(status(&seen, "kept"), "8/8");
    click(&mut harness, "Resume");
    assert_eq!(status(&seen, "trials"), "8");
    assert_eq!(status(&seen, "fingerprint"), uninterrupted());
}

#[test]
fn start_over_drops_the_kept_trials_and_runs_them_all() {
    let shelf = MemoryShelf::default();
    run_partly(&shelf, 2);
    let (mut harness, seen) = lab(&shelf);
    assert!(!status(&seen, "kept").is_empty(), "an offer");
    click(&mut harness, "Start over");
    assert_eq!(status(&seen, "kept"), "", "nothing offered any more");
    let done = status(&seen, "trials").parse::<u64>().unwrap_or(9);
    assert!(done < 2, "the run starts from nothing: {done} done");
    step_until(&mut harness, "the run ends", || {
        !status(&seen, "fingerprint").is_empty()
    });
    assert_eq!(status(&seen, "fingerprint"), uninterrupted());
}

#[test]
fn a_damaged_shelf_is_a_notice_and_the_lab_runs() {
    let shelf = MemoryShelf::default();
    let mut writer = shelf.clone();
    writer
        .set(&format!("{}index", app::keep::PREFIX), "{not an index")
        .expect("room");
    writer
        .set(
            &format!("{}0000000000000001/0", app::keep::PREFIX),
            "garbage",
        )
        .expect("room");
    let (mut harness, seen) = lab(&shelf);
    assert!(
        status(&seen, "notice").contains("could not be read"),
        "{}",
        status(&seen, "notice")
    );
    assert_eq!(status(&seen, "kept"), "");
    assert!(shelf.keys().is_empty(), "what did not read is gone");
    click(&mut harness, "Run ensemble");
    click(&mut harness, "Run without guessing");
    step_until(&mut harness, "trials finish", || {
        status(&seen, "trials").parse::<u64>().unwrap_or(0) >= 1
    });
}
