//! The lab keeps finished trials on its host's shelf and offers them back, driven through the
//! UI with egui_kittest: a run stopped half-way (a reloaded page) is offered on the next
//! start; Resume adds the kept trials and runs only the others, to the same fingerprint as an
//! uninterrupted run; Start over drops them; a damaged shelf is a notice, never a panic; a
//! second tab of a running set-up runs none of it, watches it, and takes it over. Trials run
//! on the UI thread here; the shelf is in memory, shared by the labs as the browser's storage
//! is shared by a page and its reload, or by two tabs.

use app::Startup;
use app::keep::{MemoryShelf, Shelf as _};
use egui_kittest::kittest::Queryable as _;
use std::cell::RefCell;
use std::collections::BTreeMap;
use std::rc::Rc;

/// The most frames a test waits for an ensemble of [`TRIALS`] trials (each frame steps 8 ms).
const MAX_FRAMES: usize = 5_000;

mod common;
use common::Lab;

/// The status hook's values, as the page's `data-` attributes.
type Seen = Rc<RefCell<BTreeMap<String, String>>>;

fn config() -> sim::Config {
    config_of(TRIALS)
}

/// Enough that a run stopped after a few, with the second it waits for its batch to be
/// written (while the pool's threads run on), is still short of the end.
const TRIALS: u64 = 60;

fn config_of(trials: u64) -> sim::Config {
    sim::Config {
        trials,
        seed: 3,
        ..sim::Config::default()
    }
}

/// A lab of `config()` keeping its trials on `shelf`, reporting its status to the result.
fn lab(shelf: &MemoryShelf) -> (Lab, Seen) {
    lab_of(shelf, config())
}

/// A lab of `config` keeping its trials on `shelf` (a tab of the browser whose storage it
/// is), reporting its status to the result.
fn lab_of(shelf: &MemoryShelf, config: sim::Config) -> (Lab, Seen) {
    let seen = Seen::default();
    let to = Rc::clone(&seen);
    let startup = Startup {
        config: Some(Ok(config)),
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

/// Presses *Run ensemble*, and runs without a guess.
fn run_ensemble(harness: &mut Lab) {
    click(harness, "Run ensemble");
    click(harness, "Run without guessing");
}

fn click(harness: &mut Lab, label: &str) {
    harness.get_by_label(label).click();
    harness.run_steps(3);
}

/// The fingerprint of the whole ensemble run here, natively, without the lab.
fn uninterrupted() -> String {
    uninterrupted_of(config())
}

fn uninterrupted_of(config: sim::Config) -> String {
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
    run_ensemble(&mut harness);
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
    assert!(
        (3..TRIALS).contains(&n) && total == TRIALS.to_string(),
        "offered {kept}"
    );
    harness.get_by_label_contains(&format!("{n} of {TRIALS} trials of this set-up were kept"));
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
    assert_eq!(status(&seen, "trials"), TRIALS.to_string());
    assert_eq!(status(&seen, "fingerprint"), uninterrupted());
    assert_eq!(status(&seen, "notice"), "", "nothing to report");
    // A finished run is kept whole: the next visit offers all of it, and resuming it runs
    // nothing.
    drop(harness);
    let (mut harness, seen) = lab(&shelf);
    assert_eq!(status(&seen, "kept"), format!("{TRIALS}/{TRIALS}"));
    click(&mut harness, "Resume");
    assert_eq!(status(&seen, "trials"), TRIALS.to_string());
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
    // (Trials that miss the post are read, not stepped: a few may finish within the click's
    // frames, but none of them is a kept one.)
    assert_eq!(
        status(&seen, "trials-resumed"),
        "0",
        "the run starts from nothing"
    );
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
    run_ensemble(&mut harness);
    step_until(&mut harness, "trials finish", || {
        status(&seen, "trials").parse::<u64>().unwrap_or(0) >= 1
    });
}

/// Steps two labs (two tabs of one browser) frame by frame until `done`, for at most a minute.
fn step_both(a: &mut Lab, b: &mut Lab, what: &str, done: impl Fn() -> bool) {
    let began = web_time::Instant::now();
    while !done() {
        assert!(
            began.elapsed().as_secs() < 60,
            "{what}: not within a minute"
        );
        a.step();
        b.step();
    }
}

fn count(seen: &Seen, key: &str) -> u64 {
    status(seen, key).parse().unwrap_or(0)
}

#[test]
fn a_second_tab_of_a_running_set_up_watches_it_then_takes_it_over() {
    // Enough trials that the first tab is still running once the second has watched two:
    // the second's first read may come after the first tab has kept a hundred or more.
    let config = config_of(1000);
    let shelf = MemoryShelf::default();
    let (mut first, one) = lab_of(&shelf, config.clone());
    run_ensemble(&mut first);
    step_until(&mut first, "a trial finishes", || {
        count(&one, "trials") >= 1
    });
    // The second tab is asked to run it too: it runs nothing, and asks.
    let (mut second, two) = lab_of(&shelf, config.clone());
    run_ensemble(&mut second);
    assert_eq!(status(&two, "elsewhere"), "asked");
    second.get_by_label_contains("Another tab of this browser is running this set-up");
    assert_eq!(
        status(&two, "kept"),
        "",
        "no offer of the other tab's trials"
    );
    click(&mut second, "Watch");
    assert_eq!(status(&two, "elsewhere"), "watching");
    step_both(
        &mut first,
        &mut second,
        "the watching tab shows trials",
        || count(&two, "trials") >= 2,
    );
    assert_eq!(
        count(&two, "trials-resumed"),
        count(&two, "trials"),
        "every trial it shows came from the first tab"
    );
    assert!(
        count(&one, "trials") < 900,
        "the first tab is well short of the end"
    );
    // Taken over: the first tab hears so when it next renews its lease, and watches. (It
    // draws no frame meanwhile, so it cannot finish first.)
    click(&mut second, "Take over");
    assert_eq!(status(&two, "elsewhere"), "");
    std::thread::sleep(std::time::Duration::from_millis(
        app::keep::lease::RENEW_EVERY_MS + 50,
    ));
    step_until(&mut first, "the first tab watches", || {
        status(&one, "elsewhere") == "watching"
    });
    assert!(status(&one, "notice").contains("took this run over"));
    let ran_first = count(&one, "trials") - count(&one, "trials-resumed");
    step_both(&mut first, &mut second, "both tabs finish", || {
        !status(&one, "fingerprint").is_empty() && !status(&two, "fingerprint").is_empty()
    });
    let want = uninterrupted_of(config);
    assert_eq!(status(&two, "fingerprint"), want);
    assert_eq!(
        status(&one, "fingerprint"),
        want,
        "the watching tab ends on it too"
    );
    assert_eq!(
        count(&one, "trials") - count(&one, "trials-resumed"),
        ran_first,
        "the first tab ran nothing more once taken over"
    );
    for seen in [&one, &two] {
        assert_eq!(status(seen, "elsewhere"), "");
        assert_eq!(status(seen, "kept"), "", "no offer over a whole ensemble");
    }
}

#[test]
fn a_tab_closed_mid_run_lets_a_waiting_tab_take_the_rest_over() {
    let config = config_of(12);
    let shelf = MemoryShelf::default();
    let (mut first, one) = lab_of(&shelf, config.clone());
    run_ensemble(&mut first);
    step_until(&mut first, "trials finish", || count(&one, "trials") >= 3);
    let (mut second, two) = lab_of(&shelf, config.clone());
    run_ensemble(&mut second);
    assert_eq!(status(&two, "elsewhere"), "asked");
    // The first tab closes: what it finished is written, and its lease let go at once.
    let ran = count(&one, "trials");
    drop(first);
    let leases: Vec<String> = shelf
        .keys()
        .into_iter()
        .filter(|k| k.starts_with("snake-scatter/running/v1/") && !k.ends_with("/tabs"))
        .collect();
    assert!(
        leases.is_empty(),
        "its lease is let go, not left to lapse: {leases:?}"
    );
    step_until(&mut second, "the waiting tab sees it stopped", || {
        status(&two, "elsewhere") == "stopped"
    });
    second.get_by_label_contains("The other tab no longer runs this set-up");
    click(&mut second, "Take over");
    assert_eq!(status(&two, "elsewhere"), "");
    assert!(
        count(&two, "trials-resumed") >= ran,
        "every trial the first tab finished was kept: {} of {ran}",
        status(&two, "trials-resumed")
    );
    step_until(&mut second, "the rest runs", || {
        !status(&two, "fingerprint").is_empty()
    });
    assert_eq!(status(&two, "fingerprint"), uninterrupted_of(config));
    assert_eq!(status(&two, "notice"), "", "nothing to report");
}
