//! Which tab runs a plan: a lease on the shelf, so that two tabs of one set-up do not both run
//! it and write its kept trials over each other.
//!
//! The tab running a plan writes its lease (`snake-scatter/running/v1/<plan>`: the tab's id
//! and the wall-clock time, ms) when it starts and renews it every [`RENEW_EVERY_MS`] while it
//! runs; it removes it when the run ends or is stopped. A lease not renewed for
//! [`STALE_AFTER_MS`] is taken as gone: its tab was closed, or sent to the background, where
//! its frames, and so its trials, stop. Tabs tell themselves apart by an id made once per
//! tab from a counter on the shelf and the clock.
//!
//! A lease also counts how often the run changed hands (its [`Lease::round`]): a tab that
//! takes a run over writes one more than it read. A browser hands one tab's writes to the
//! others a moment late, so the tab that was running may renew its lease over the new one
//! before it hears of it; its lease's lower round then tells both tabs which write to keep
//! ([`Lease::outranks`]), and the run ends in one tab, not in neither or both.

use super::shelf::Shelf;

/// Every lease's key starts with this (not with the kept trials' prefix, whose keys the
/// keeper tidies).
const PREFIX: &str = "snake-scatter/running/v1/";
/// The counter each new tab's id is made from.
const TABS: &str = "snake-scatter/running/v1/tabs";
/// How often the running tab renews its lease, ms.
pub const RENEW_EVERY_MS: u64 = 1_000;
/// How long a lease lasts without being renewed, ms.
pub const STALE_AFTER_MS: u64 = 5_000;

/// The shelf key of plan key `plan`'s lease.
fn key(plan: u64) -> String {
    format!("{PREFIX}{plan:016x}")
}

/// A lease as written: which tab holds it, and when it was last renewed (ms since 1970).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Lease {
    /// The holding tab's id.
    pub tab: u64,
    /// When the lease was written, ms since 1970.
    pub at_ms: u64,
    /// How many times the run changed hands before this tab took it.
    pub round: u64,
}

impl Lease {
    fn text(self) -> String {
        format!("{:016x} {} {}", self.tab, self.at_ms, self.round)
    }

    /// Reads a lease's text; one an earlier version wrote, without a round, is of round 0.
    fn parse(text: &str) -> Option<Self> {
        let mut words = text.split(' ');
        let tab = u64::from_str_radix(words.next()?, 16).ok()?;
        let at_ms = words.next()?.parse().ok()?;
        let round = words.next().map_or(Some(0), |r| r.parse().ok())?;
        Some(Self { tab, at_ms, round })
    }

    /// Whether this lease, written by another tab, wins over `own`, this tab's: it is of a
    /// later round (that tab took the run over), or of the same round and the larger tab id
    /// (two tabs took it at once; both settle on the same one).
    pub fn outranks(self, own: Self) -> bool {
        (self.round, self.tab) > (own.round, own.tab)
    }

    /// Whether it still holds at `now_ms`.
    pub fn fresh(self, now_ms: u64) -> bool {
        now_ms.saturating_sub(self.at_ms) < STALE_AFTER_MS
    }
}

/// The lease on plan key `plan`, if one is written (and reads).
pub fn read(shelf: &dyn Shelf, plan: u64) -> Option<Lease> {
    shelf.get(&key(plan)).as_deref().and_then(Lease::parse)
}

/// The lease on plan key `plan` if a tab other than `tab` holds it at `now_ms`.
pub fn held_by_another(shelf: &dyn Shelf, plan: u64, tab: u64, now_ms: u64) -> Option<Lease> {
    read(shelf, plan).filter(|l| l.tab != tab && l.fresh(now_ms))
}

/// Writes `lease` on plan key `plan`, or says why the shelf would not.
pub fn write(shelf: &mut dyn Shelf, plan: u64, lease: Lease) -> Result<(), String> {
    shelf.set(&key(plan), &lease.text())
}

/// Removes the lease on plan key `plan` if `tab` holds it.
pub fn release(shelf: &mut dyn Shelf, plan: u64, tab: u64) {
    if read(shelf, plan).is_some_and(|l| l.tab == tab) {
        shelf.remove(&key(plan));
    }
}

/// Removes every lease gone stale by `now_ms`, and any that does not read.
pub fn tidy(shelf: &mut dyn Shelf, now_ms: u64) {
    for k in shelf.keys() {
        if k.starts_with(PREFIX) && k != TABS {
            let live = shelf
                .get(&k)
                .as_deref()
                .and_then(Lease::parse)
                .is_some_and(|l| l.fresh(now_ms));
            if !live {
                shelf.remove(&k);
            }
        }
    }
}

/// A new tab's id: the shelf's count of tabs, bumped, hashed with the clock (two tabs opened
/// in the same millisecond get different counts; a tab that finds no shelf to count on, its
/// clock alone).
pub fn new_tab(shelf: &mut dyn Shelf, now_ns: u128) -> u64 {
    let count = shelf
        .get(TABS)
        .and_then(|t| t.parse::<u64>().ok())
        .unwrap_or(0)
        .wrapping_add(1);
    if let Err(why) = shelf.set(TABS, &count.to_string()) {
        log::warn!("could not count this tab: {why}");
    }
    super::keys::fnv(&format!("{count}/{now_ns}"))
}

#[cfg(test)]
mod tests {
    use super::super::shelf::MemoryShelf;
    use super::*;

    #[test]
    fn a_lease_reads_back_and_goes_stale() {
        let mut shelf = MemoryShelf::default();
        let lease = Lease {
            tab: u64::MAX - 3,
            at_ms: 1_000_000,
            round: 2,
        };
        write(&mut shelf, 7, lease).expect("room");
        assert_eq!(read(&shelf, 7), Some(lease));
        assert_eq!(read(&shelf, 8), None, "another plan has none");
        assert!(lease.fresh(1_000_000 + STALE_AFTER_MS - 1));
        assert!(!lease.fresh(1_000_000 + STALE_AFTER_MS));
        release(&mut shelf, 7, 1);
        assert_eq!(read(&shelf, 7), Some(lease), "only its own tab releases it");
        release(&mut shelf, 7, lease.tab);
        assert_eq!(read(&shelf, 7), None);
    }

    #[test]
    fn a_lease_without_a_round_reads_as_round_0_and_a_later_round_outranks() {
        let mut shelf = MemoryShelf::default();
        shelf.set(&key(4), "00000000000000ff 1234").expect("room");
        let old = read(&shelf, 4).expect("an earlier version's lease reads");
        assert_eq!((old.tab, old.at_ms, old.round), (255, 1234, 0));
        shelf.set(&key(4), "00000000000000ff 1234 x").expect("room");
        assert_eq!(read(&shelf, 4), None, "a round that does not read");
        let next = Lease {
            tab: 1,
            round: 1,
            ..old
        };
        assert!(next.outranks(old) && !old.outranks(next));
        let same = Lease { tab: 256, ..old };
        assert!(
            same.outranks(old) && !old.outranks(same),
            "the same round: the larger id"
        );
    }

    #[test]
    fn stale_and_unreadable_leases_are_tidied() {
        let mut shelf = MemoryShelf::default();
        let now = 50_000;
        let lease = |tab, at_ms| Lease {
            tab,
            at_ms,
            round: 0,
        };
        write(&mut shelf, 1, lease(1, now)).expect("room");
        write(&mut shelf, 2, lease(2, 1)).expect("room");
        shelf.set(&key(3), "soon").expect("room");
        let tab = new_tab(&mut shelf, 5);
        tidy(&mut shelf, now);
        assert!(read(&shelf, 1).is_some());
        assert!(shelf.get(&key(2)).is_none() && shelf.get(&key(3)).is_none());
        assert_ne!(new_tab(&mut shelf, 5), tab, "the count tells tabs apart");
    }
}
