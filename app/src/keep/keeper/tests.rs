use super::super::keys::{config_key, is_batch_key};
use super::super::shelf::MemoryShelf;
use super::*;
use sim::experiment::ensemble::MapGrid;
use sim::stats::Stream;
use sim::{Ensemble, Placement, Setup, Shard};
use std::sync::OnceLock;

/// A summary of trial `index` with awkward floats in it (they must read back bit for bit).
pub(in crate::keep) fn summary(index: u64) -> Summary {
    let mut s = Summary::of(&sim::TrialRecord {
        index,
        start: sim::glam::DVec2::new(0.1 / 3.0, -0.3 + index as f64 * 1e-3),
        outcome: Err(sim::experiment::trial::Failure::TimedOut),
        path: Vec::new(),
        duration: 1.0,
    });
    s.failure = None;
    s.theta = std::f64::consts::PI / (index as f64 + 3.0);
    s.phi = Some(2.0f64.sqrt() * index as f64);
    s.tau_max = 1.0 / 7.0;
    s
}

/// Some 1,000 pixels of a head path through the default map, different for each trial.
pub(super) fn pixels(index: u64) -> Vec<u32> {
    let start = 40 + (index % 100) as u32;
    (0..400u32)
        .flat_map(|row| {
            let x = start + (row / 7) % 50;
            [row * 200 + x, row * 200 + x + 1, row * 200 + x + 2]
        })
        .collect()
}

/// One calibrated set-up for every test (calibrating takes a while).
fn setup() -> Setup {
    static SETUP: OnceLock<Setup> = OnceLock::new();
    SETUP
        .get_or_init(|| Setup::new(sim::PhysicsConfig::default(), 120.0).expect("it calibrates"))
        .clone()
}

pub(super) fn plan(seed: u64, trials: u64) -> Plan {
    Plan::new(setup(), Placement::Random, seed, trials)
}

pub(super) fn config(seed: u64, trials: u64) -> u64 {
    config_key(&sim::Config {
        seed,
        trials,
        ..Default::default()
    })
}

/// Keeps trials `indices` of `plan` and writes them.
pub(super) fn keep_all(
    keeper: &mut Keeper,
    plan: &Plan,
    config: u64,
    indices: impl Iterator<Item = u64>,
) {
    let _ = keeper.begin(plan, config);
    for k in indices {
        keeper.keep(&summary(k), &pixels(k));
    }
    keeper.flush();
}

/// The shelf's keys of kept trials (leases aside).
fn kept_keys(shelf: &MemoryShelf) -> Vec<String> {
    shelf
        .keys()
        .into_iter()
        .filter(|k| k.starts_with(PREFIX))
        .collect()
}

fn ensemble(trials: impl IntoIterator<Item = (Summary, Vec<u32>)>) -> Ensemble {
    let mut e = Ensemble::new(MapGrid::default());
    for (s, p) in trials {
        e.add_parts(s, &p);
    }
    e
}

#[test]
fn keys_tell_every_part_of_the_plan_apart() {
    let base = plan(3, 20);
    assert_eq!(
        plan_key(&base),
        plan_key(&plan(3, 20)),
        "the same plan, the same key"
    );
    let others = [
        plan(4, 20),
        plan(3, 21),
        Plan::new(setup(), Placement::Grid, 3, 20),
        base.clone().sharded(Shard::new(1, 2).expect("a shard")),
    ];
    for other in &others {
        assert_ne!(plan_key(&base), plan_key(other), "{other:?}");
    }
    let mut physics = sim::PhysicsConfig::default();
    physics.gait.amplitude *= 1.01;
    let mut moved = base.clone();
    moved.setup.physics = physics;
    assert_ne!(plan_key(&base), plan_key(&moved), "the physics counts");
    assert_ne!(config(3, 20), config(4, 20));
    assert_ne!(config(3, 20), config(3, 21));
    assert_eq!(config(3, 20), config(3, 20));
}

#[test]
fn kept_trials_read_back_exactly_after_a_reload() {
    let shelf = MemoryShelf::default();
    let plan = plan(3, 40);
    let mut keeper = Keeper::new(Box::new(shelf.clone()));
    assert_eq!(keeper.offer(config(3, 40)), None);
    // Trials arrive out of order, as from several workers.
    let order = [5u64, 0, 3, 1, 2, 4, 9, 7, 8, 6];
    keep_all(&mut keeper, &plan, config(3, 40), order.into_iter());
    assert!(keeper.said().is_none(), "nothing to say");
    drop(keeper);
    // The tab is reloaded: a new keeper on the same shelf.
    let mut keeper = Keeper::new(Box::new(shelf));
    assert_eq!(
        keeper.offer(config(3, 40)),
        Some(Kept {
            kept: 10,
            total: 40
        })
    );
    assert_eq!(keeper.offer(config(3, 41)), None, "another set-up has none");
    let read = keeper.read(&plan);
    assert_eq!(read.iter().map(|(s, _)| s.index).collect::<Vec<_>>(), order);
    for (s, p) in &read {
        assert_eq!((s, p), (&summary(s.index), &pixels(s.index)));
    }
    let direct = ensemble(order.iter().map(|&k| (summary(k), pixels(k))));
    assert_eq!(ensemble(read).fingerprint(), direct.fingerprint());
    assert!(keeper.said().is_none());
}

#[test]
fn trials_are_written_in_batches_and_once_each() {
    let shelf = MemoryShelf::default();
    let plan = plan(3, 100);
    let mut keeper = Keeper::new(Box::new(shelf.clone()));
    keeper.begin(&plan, config(3, 100));
    for k in 0..BATCH as u64 - 1 {
        keeper.keep(&summary(k), &pixels(k));
        keeper.tick();
    }
    assert!(
        kept_keys(&shelf).is_empty(),
        "no write before a batch is full"
    );
    // The same trial again (a worker replaced after it finished) is kept once.
    keeper.keep(&summary(3), &pixels(3));
    keeper.tick();
    assert!(kept_keys(&shelf).is_empty());
    keeper.keep(&summary(20), &pixels(20));
    keeper.tick();
    assert_eq!(
        kept_keys(&shelf).len(),
        2,
        "one batch and the index: {:?}",
        shelf.keys()
    );
    let per_trial = shelf.chars() / BATCH;
    assert!(
        per_trial < 3_000,
        "a compact record: {per_trial} characters a trial"
    );
    // A later visit to the same plan adds to it without repeating what it has.
    keeper.begin(&plan, config(3, 100));
    assert_eq!(
        keeper.stored(plan_key(&plan)).map(BTreeSet::len),
        Some(BATCH)
    );
    keeper.keep(&summary(0), &pixels(0));
    keeper.keep(&summary(50), &pixels(50));
    keeper.flush();
    assert_eq!(keeper.read(&plan).len(), BATCH + 1);
}

#[test]
fn a_batch_waits_at_most_flush_every() {
    let shelf = MemoryShelf::default();
    let plan = plan(3, 100);
    let mut keeper = Keeper::new(Box::new(shelf.clone()));
    keeper.begin(&plan, config(3, 100));
    keeper.keep(&summary(1), &pixels(1));
    keeper.tick();
    assert!(kept_keys(&shelf).is_empty());
    std::thread::sleep(FLUSH_EVERY + Duration::from_millis(20));
    keeper.tick();
    assert_eq!(keeper.read(&plan).len(), 1, "written after a second");
}

#[test]
fn the_oldest_runs_are_evicted_first_and_the_user_is_told() {
    let shelf = MemoryShelf::default();
    // Room for some three runs of ten trials.
    let one_run = {
        let probe = MemoryShelf::default();
        let mut keeper = Keeper::new(Box::new(probe.clone()));
        keep_all(&mut keeper, &plan(1, 10), config(1, 10), 0..10);
        probe.chars()
    };
    let bound = 3 * one_run + one_run / 2;
    let mut keeper = Keeper::with_bound(Box::new(shelf.clone()), bound);
    for seed in 1..=3 {
        keep_all(&mut keeper, &plan(seed, 20), config(seed, 20), 0..10);
    }
    assert!(keeper.said().is_none(), "three runs fit");
    // Run 1 is written to again, so run 2 is now the oldest.
    keep_all(&mut keeper, &plan(1, 20), config(1, 20), 10..11);
    // The page is reloaded, and a fourth run is kept.
    let mut keeper = Keeper::with_bound(Box::new(shelf.clone()), bound);
    keep_all(&mut keeper, &plan(4, 20), config(4, 20), 0..10);
    let said = keeper.said().expect("the user is told");
    assert!(
        said.contains("oldest") && said.contains("dropped"),
        "{said}"
    );
    let kept = |keeper: &Keeper, seed| keeper.offer(config(seed, 20)).map(|k| k.kept);
    assert_eq!(kept(&keeper, 2), None, "the oldest went first");
    assert_eq!(kept(&keeper, 1), Some(11));
    assert_eq!(kept(&keeper, 3), Some(10));
    assert_eq!(kept(&keeper, 4), Some(10));
    assert!(shelf.chars() <= bound, "within the bound");
    assert!(keeper.used() <= bound);
    // Nothing of the dropped run is left on the shelf.
    let reread = Keeper::new(Box::new(shelf.clone()));
    assert_eq!(kept(&reread, 2), None);
    assert_eq!(
        kept_keys(&shelf).len(),
        5,
        "4 batches and the index: {:?}",
        shelf.keys()
    );
}

#[test]
fn a_run_that_alone_fills_the_bound_stops_being_kept_with_a_message() {
    let shelf = MemoryShelf::default();
    let mut keeper = Keeper::with_bound(Box::new(shelf.clone()), 60_000);
    let plan = plan(5, 1_000);
    keeper.begin(&plan, config(5, 1_000));
    for k in 0..200 {
        keeper.keep(&summary(k), &pixels(k));
        keeper.tick();
    }
    keeper.flush();
    let said = keeper.said().expect("the user is told");
    assert!(said.contains("later trials"), "{said}");
    assert!(shelf.chars() <= 60_000);
    let kept = keeper.read(&plan);
    assert!(!kept.is_empty() && kept.len() < 200, "{} kept", kept.len());
    assert_eq!(
        keeper.stored(plan_key(&plan)).map(BTreeSet::len),
        Some(kept.len()),
        "what is offered is what was written"
    );
}

#[test]
fn a_browser_that_refuses_a_write_makes_room_or_stops_keeping() {
    // The browser's quota is smaller than the bound.
    let shelf = MemoryShelf::with_quota(50_000);
    let mut keeper = Keeper::new(Box::new(shelf.clone()));
    keep_all(&mut keeper, &plan(1, 10), config(1, 10), 0..10);
    keep_all(&mut keeper, &plan(2, 10), config(2, 10), 0..10);
    assert!(keeper.said().is_none());
    keep_all(&mut keeper, &plan(3, 10), config(3, 10), 0..10);
    let said = keeper.said().expect("the user is told");
    assert!(said.contains("dropped"), "{said}");
    assert!(
        keeper.offer(config(1, 10)).is_none(),
        "the oldest made room"
    );
    assert!(keeper.offer(config(2, 10)).is_some());
    assert!(keeper.offer(config(3, 10)).is_some());
    keep_all(&mut keeper, &plan(3, 100), config(3, 100), 0..100);
    let said = keeper.said().expect("the user is told");
    assert!(said.contains("would not keep"), "{said}");
    assert!(shelf.chars() <= 50_000);
}

#[test]
fn damaged_records_are_dropped_with_a_message_never_a_panic() {
    let shelf = MemoryShelf::default();
    let plan = plan(3, 20);
    let mut keeper = Keeper::new(Box::new(shelf.clone()));
    keep_all(&mut keeper, &plan, config(3, 20), 0..5);
    keep_all(&mut keeper, &plan, config(3, 20), 5..8);
    let batch = batch_key(plan_key(&plan), 0);
    let text = shelf.get(&batch).expect("batch 0");
    let mut lines: Vec<&str> = text.split('\n').collect();
    lines[1] = "{\"index\": 1, garbage";
    // A trial kept twice (two tabs ran it) is kept once, and is not called unreadable.
    let repeat = lines[0].to_string();
    lines.push(&repeat);
    let out_of_plan = record::encode(&summary(25), &[1, 2]);
    lines.push(&out_of_plan);
    let mut shelf_w = shelf.clone();
    shelf_w.set(&batch, &lines.join("\n")).expect("room");
    // An orphan batch, as if the page closed between a batch and the index.
    shelf_w.set(&batch_key(7, 0), "x").expect("room");
    let mut keeper = Keeper::new(Box::new(shelf.clone()));
    assert!(shelf.get(&batch_key(7, 0)).is_none(), "the orphan is gone");
    let read = keeper.read(&plan);
    let indices: BTreeSet<u64> = read.iter().map(|(s, _)| s.index).collect();
    assert_eq!(indices, [0, 2, 3, 4, 5, 6, 7].into_iter().collect());
    let said = keeper.said().expect("the user is told");
    assert!(
        said.contains("2 kept records") && said.contains("run again"),
        "{said}"
    );
    // They were dropped from the shelf: reading again says nothing more.
    assert_eq!(keeper.read(&plan).len(), 7);
    assert!(keeper.said().is_none());
    assert_eq!(keeper.offer(config(3, 20)).map(|k| k.kept), Some(7));
    // A missing batch is said too.
    shelf_w.remove(&batch_key(plan_key(&plan), 1));
    assert_eq!(keeper.read(&plan).len(), 4);
    assert!(keeper.said().is_some_and(|s| s.contains("missing")));
    // A damaged index drops everything, with a message.
    shelf_w.set(INDEX, "{\"clock\": \"soon\"").expect("room");
    let mut keeper = Keeper::new(Box::new(shelf.clone()));
    assert!(
        keeper
            .said()
            .is_some_and(|s| s.contains("could not be read"))
    );
    assert!(keeper.read(&plan).is_empty());
    assert!(kept_keys(&shelf).is_empty(), "{:?}", shelf.keys());
}

#[test]
fn starting_over_discards_a_set_ups_runs_and_other_versions_are_dropped() {
    let shelf = MemoryShelf::default();
    let mut keeper = Keeper::new(Box::new(shelf.clone()));
    keep_all(&mut keeper, &plan(3, 20), config(3, 20), 0..6);
    keep_all(&mut keeper, &plan(4, 20), config(4, 20), 0..6);
    keeper.begin(&plan(3, 20), config(3, 20));
    keeper.discard(config(3, 20));
    assert_eq!(keeper.offer(config(3, 20)), None);
    assert_eq!(
        keeper.stored(plan_key(&plan(3, 20))).map(BTreeSet::len),
        Some(0)
    );
    assert!(keeper.offer(config(4, 20)).is_some(), "other set-ups stay");
    // The same config calibrated otherwise (another version of the lab): dropped on begin.
    let mut other = plan(4, 20);
    other.setup.heading += 1e-9;
    keeper.begin(&other, config(4, 20));
    assert!(keeper.said().is_some_and(|s| s.contains("another version")));
    assert_eq!(keeper.offer(config(4, 20)), None);
    assert_eq!(kept_keys(&shelf).len(), 0, "{:?}", shelf.keys());
}

#[test]
fn any_shelf_contents_are_read_or_dropped_never_a_panic() {
    let mut stream = Stream::new(99);
    let plan = plan(3, 20);
    let good = {
        let shelf = MemoryShelf::default();
        let mut keeper = Keeper::new(Box::new(shelf.clone()));
        keep_all(&mut keeper, &plan, config(3, 20), 0..4);
        shelf
    };
    for case in 0..300 {
        let mut shelf = MemoryShelf::default();
        for key in good.keys() {
            let mut value = good.get(&key).unwrap_or_default().into_bytes();
            // Damage a few bytes, or cut the value short.
            for _ in 0..(stream.next_u64() % 4) {
                if value.is_empty() {
                    break;
                }
                let at = (stream.next_u64() as usize) % value.len();
                match stream.next_u64() % 3 {
                    0 => {
                        let bytes = b"{}[]\",:\t\n0aZ_-";
                        value[at] = bytes[(stream.next_u64() as usize) % bytes.len()];
                    }
                    1 => value.truncate(at),
                    _ => {
                        value.remove(at);
                    }
                }
            }
            let value = String::from_utf8_lossy(&value).into_owned();
            shelf.set(&key, &value).expect("room");
        }
        let mut keeper = Keeper::new(Box::new(shelf.clone()));
        let read = keeper.read(&plan);
        assert!(read.len() <= 4, "case {case}");
        keeper.begin(&plan, config(3, 20));
        keeper.keep(&summary(9), &pixels(9));
        keeper.flush();
        let _ = keeper.said();
    }
}

#[test]
fn batch_keys_are_told_from_the_index_and_leases() {
    let plan = plan_key(&plan(3, 100));
    assert!(is_batch_key(&batch_key(plan, 0)));
    assert!(is_batch_key(&batch_key(plan, 417)));
    for other in [
        INDEX.to_string(),
        format!("{PREFIX}{plan:016x}/"),
        format!("{PREFIX}{plan:016x}/1x"),
        format!("{PREFIX}0123456789abcde/1"),
        format!("{PREFIX}{plan:016x}"),
        format!("snake-scatter/running/v1/{plan:016x}"),
        "snake-scatter/kept/v1/zzzzzzzzzzzzzzzz/1".into(),
    ] {
        assert!(!is_batch_key(&other), "{other}");
    }
}

/// A shelf that gives its own bound, as the page's does from the browser's quota.
struct Bounded(MemoryShelf, usize);

impl Shelf for Bounded {
    fn get(&self, key: &str) -> Option<String> {
        self.0.get(key)
    }
    fn set(&mut self, key: &str, value: &str) -> Result<(), String> {
        self.0.set(key, value)
    }
    fn remove(&mut self, key: &str) {
        self.0.remove(key);
    }
    fn keys(&self) -> Vec<String> {
        self.0.keys()
    }
    fn bound(&self) -> Option<usize> {
        Some(self.1)
    }
}

#[test]
fn a_shelf_that_gives_a_bound_is_kept_within_it() {
    let (plan, config) = (plan(3, 10_000), config(3, 10_000));
    // Some 2 kB a trial: 4 MB would hold 2,000 of them; this shelf says 200 kB.
    let shelf = MemoryShelf::default();
    let mut keeper = Keeper::new(Box::new(Bounded(shelf.clone(), 200_000)));
    keep_all(&mut keeper, &plan, config, 0..400);
    assert!(
        shelf.chars() <= 200_000,
        "{} characters kept",
        shelf.chars()
    );
    assert!(
        keeper.said().is_some_and(|s| s.contains("0.2 MB")),
        "the user hears of the bound"
    );
    // And one that says more than 4 MB holds more than 4 MB.
    let shelf = MemoryShelf::default();
    let mut keeper = Keeper::new(Box::new(Bounded(shelf.clone(), 20_000_000)));
    keep_all(&mut keeper, &plan, config, 0..3_000);
    assert!(shelf.chars() > BOUND, "{} characters kept", shelf.chars());
    assert_eq!(keeper.offer(config).map(|k| k.kept), Some(3_000));
    assert!(keeper.said().is_none());
}
