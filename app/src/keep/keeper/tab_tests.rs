//! The keeper's tests of tabs sharing a shelf: leases, take-overs, watching.

use super::super::keys::{batch_key, plan_key};
use super::super::lease;
use super::super::shelf::{MemoryShelf, Shelf as _};
use super::tests::{config, keep_all, pixels, plan, summary};
use super::{BATCH, Keeper};
use std::collections::BTreeSet;

// The wall clock of the tests of tabs, ms: each test thread has its own.
thread_local! {
    static WALL: std::cell::Cell<u64> = const { std::cell::Cell::new(1_000_000) };
}

fn test_wall() -> u64 {
    WALL.with(std::cell::Cell::get)
}

fn wait_ms(ms: u64) {
    WALL.with(|w| w.set(w.get() + ms));
}

/// A tab's keeper on `shelf`, on the tests' wall clock.
fn tab(shelf: &MemoryShelf) -> Keeper {
    let mut keeper = Keeper::new(Box::new(shelf.clone()));
    keeper.wall = test_wall;
    keeper
}

#[test]
fn a_second_tab_sees_the_run_held_until_its_lease_lapses_or_is_let_go() {
    let shelf = MemoryShelf::default();
    let plan = plan(3, 100);
    let key = plan_key(&plan);
    let mut a = tab(&shelf);
    let mut b = tab(&shelf);
    assert_eq!(b.holder(key), None, "nobody runs it yet");
    a.begin(&plan, config(3, 100));
    let held = b.holder(key).expect("tab a holds it");
    assert_eq!(a.holder(key), None, "a tab's own lease is not another's");
    // Renewed once a second while it runs, not more often.
    wait_ms(lease::RENEW_EVERY_MS - 1);
    assert!(!a.tick());
    assert_eq!(b.holder(key), Some(held));
    wait_ms(1);
    assert!(!a.tick());
    assert_eq!(
        b.holder(key).map(|l| l.at_ms),
        Some(held.at_ms + lease::RENEW_EVERY_MS)
    );
    // A tab that stops renewing (closed, or in the background) lets it lapse.
    wait_ms(lease::STALE_AFTER_MS);
    assert_eq!(b.holder(key), None);
    assert!(!a.tick(), "a lapsed lease is renewed, not lost");
    assert!(b.holder(key).is_some());
    // A run that ends lets go of it at once.
    a.release();
    assert_eq!(b.holder(key), None);
    assert!(a.said().is_none() && b.said().is_none());
}

#[test]
fn a_run_taken_over_stops_being_kept_in_the_first_tab_and_no_trial_is_lost() {
    let shelf = MemoryShelf::default();
    let plan = plan(3, 100);
    let key = plan_key(&plan);
    // Both tabs open before either runs (a keeper new on the page tidies away leases stale
    // by the real clock, as the tests' one is).
    let (mut a, mut b) = (tab(&shelf), tab(&shelf));
    keep_all(&mut a, &plan, config(3, 100), 0..20);
    // Tab b takes it over, with what tab a kept.
    let kept = b.begin(&plan, config(3, 100));
    assert_eq!(kept.len(), 20);
    assert!(a.holder(key).is_some(), "b holds it now");
    // Tab a finishes two more trials (one that b runs again) before it next looks.
    a.keep(&summary(20), &pixels(20));
    a.keep(&summary(21), &pixels(21));
    for k in 21..40 {
        b.keep(&summary(k), &pixels(k));
    }
    b.flush();
    wait_ms(lease::RENEW_EVERY_MS);
    assert!(a.tick(), "tab a hears that its run was taken over");
    assert!(
        a.said().is_some_and(|s| s.contains("took this run over")),
        "and the user is told"
    );
    a.keep(&summary(60), &pixels(60));
    a.flush();
    assert!(!b.tick(), "tab b keeps it");
    b.release();
    // Every trial either tab finished is kept, once, and nothing is called unreadable.
    let mut fresh = tab(&shelf);
    let read: BTreeSet<u64> = fresh.read(&plan).iter().map(|(s, _)| s.index).collect();
    assert_eq!(read, (0..40).collect());
    assert!(fresh.said().is_none(), "{:?}", fresh.said());
    assert_eq!(fresh.offer(config(3, 100)).map(|k| k.kept), Some(40));
}

#[test]
fn a_take_over_holds_when_the_first_tab_renews_its_lease_before_it_hears() {
    let shelf = MemoryShelf::default();
    let plan = plan(4, 100);
    let key = plan_key(&plan);
    // Both tabs open before either runs (a keeper new on the page tidies away leases stale
    // by the real clock, as the tests' one is).
    let (mut a, mut b) = (tab(&shelf), tab(&shelf));
    keep_all(&mut a, &plan, config(4, 100), 0..10);
    b.begin(&plan, config(4, 100));
    // What a browser may do: tab a has not yet seen b's lease when it renews its own.
    a.claim();
    assert!(b.holder(key).is_some(), "a's renewal stands for now");
    assert!(
        !b.tick(),
        "b keeps the run: a's lease is of the round before"
    );
    assert!(a.holder(key).is_some(), "b has written its lease back");
    assert!(a.tick(), "tab a hears that its run was taken over");
    assert!(!b.tick());
    assert!(
        a.holder(key).is_some() && b.holder(key).is_none(),
        "b alone holds it"
    );
}

#[test]
fn tabs_running_different_set_ups_keep_each_others_runs() {
    let shelf = MemoryShelf::default();
    let (p, q) = (plan(3, 200), plan(4, 200));
    let mut a = tab(&shelf);
    let mut b = tab(&shelf);
    a.begin(&p, config(3, 200));
    b.begin(&q, config(4, 200));
    // Each writes its batches between the other's, from an index it read before.
    for round in 0..4u64 {
        for k in round * 10..round * 10 + 10 {
            a.keep(&summary(k), &pixels(k));
            b.keep(&summary(k + 100), &pixels(k + 100));
        }
        a.flush();
        b.flush();
    }
    let mut fresh = tab(&shelf);
    assert_eq!(fresh.read(&p).len(), 40);
    assert_eq!(fresh.read(&q).len(), 40);
    assert!(fresh.said().is_none());
    // A tab that drops a run (Start over) drops it for the other tab too.
    a.discard(config(3, 200));
    b.keep(&summary(150), &pixels(150));
    b.flush();
    let fresh = tab(&shelf);
    assert_eq!(fresh.offer(config(3, 200)), None);
    assert_eq!(fresh.offer(config(4, 200)).map(|k| k.kept), Some(41));
}

#[test]
fn a_watching_tab_reads_each_new_batch_once_and_writes_nothing() {
    let shelf = MemoryShelf::default();
    let plan = plan(3, 100);
    let mut a = tab(&shelf);
    keep_all(&mut a, &plan, config(3, 100), 0..BATCH as u64);
    let mut watcher = tab(&shelf);
    let contents = |shelf: &MemoryShelf| -> Vec<(String, Option<String>)> {
        shelf
            .keys()
            .into_iter()
            .map(|k| (k.clone(), shelf.get(&k)))
            .collect()
    };
    let before = contents(&shelf);
    let (first, next) = watcher.read_from(&plan, 0);
    assert_eq!(first.len(), BATCH);
    assert_eq!(next, 1);
    assert_eq!(contents(&shelf), before, "watching writes nothing");
    for k in 16..40 {
        a.keep(&summary(k), &pixels(k));
        a.tick();
    }
    a.flush();
    let (more, next) = watcher.read_from(&plan, next);
    let indices: Vec<u64> = more.iter().map(|(s, _)| s.index).collect();
    assert_eq!(indices, (16..40).collect::<Vec<_>>(), "only what is new");
    assert_eq!(watcher.read_from(&plan, next), (Vec::new(), next));
    // A batch the index names but the shelf does not hold yet is waited for...
    let mut shelf_w = shelf.clone();
    shelf_w.remove(&batch_key(plan_key(&plan), next - 1));
    assert_eq!(
        watcher.read_from(&plan, next - 1),
        (Vec::new(), next - 1),
        "not passed over while it may still come"
    );
    // ... and passed over once a later batch is there: it was lost.
    for k in 40..45 {
        a.keep(&summary(k), &pixels(k));
    }
    a.flush();
    let (after, last) = watcher.read_from(&plan, next - 1);
    let indices: Vec<u64> = after.iter().map(|(s, _)| s.index).collect();
    assert_eq!((indices, last), ((40..45).collect::<Vec<_>>(), next + 1));
    assert!(watcher.said().is_none());
}

#[test]
fn a_run_dropped_by_another_tab_is_said_and_kept_afresh() {
    let shelf = MemoryShelf::default();
    let plan = plan(3, 100);
    let mut a = tab(&shelf);
    keep_all(&mut a, &plan, config(3, 100), 0..10);
    // Another tab drops it (it made room, or started over).
    let mut b = tab(&shelf);
    b.discard(config(3, 100));
    for k in 10..15 {
        a.keep(&summary(k), &pixels(k));
    }
    a.flush();
    assert!(
        a.said()
            .is_some_and(|s| s.contains("dropped the trials kept")),
        "the user is told"
    );
    assert_eq!(
        a.stored(plan_key(&plan)),
        Some(&(10..15).collect()),
        "only what is on the shelf counts as stored"
    );
    let mut fresh = tab(&shelf);
    let read: Vec<u64> = fresh.read(&plan).iter().map(|(s, _)| s.index).collect();
    assert_eq!(read, (10..15).collect::<Vec<_>>());
    assert!(
        fresh.said().is_none(),
        "nothing missing: {:?}",
        fresh.said()
    );
}
