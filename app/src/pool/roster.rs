//! Which worker of a pool holds which trials, and which worker has died or stalled.
//!
//! The page's pool ([`crate::pool`], `web/src/pool.rs`) tells its [`Roster`] every task it
//! posts and every message it hears, with the time. A worker that fails, or that holds tasks
//! and has said nothing for [`Roster::stall_limit`], is replaced: [`Roster::replace`] hands
//! back the indices it held, which go back to the front of the feed, so no trial is lost (and
//! the live ensemble skips any index it already has, so none is counted twice).
//!
//! The stall rule: a worker holding tasks is stalled once it has been silent (no result, no
//! other message, since it was last heard or since it was given work while idle) for
//! max([`STALL_FLOOR_MS`], [`STALL_FACTOR`] × the median time of the pool's recent trials),
//! or for [`STALL_UNTIMED_MS`] before any trial has been timed.

use std::collections::VecDeque;

/// Tasks each worker holds at once before any trial has been timed: one running, one waiting.
pub const DEPTH: usize = 2;
/// Once trials are timed, each worker holds enough tasks for this much work, ms: the page
/// hears a result, and hands out the next trials, only when its thread is free, and on a slow
/// device a frame (100 to 250 ms in a software-rendered browser) and a long task of the page's
/// can follow each other; with 400 ms queued, a page thread busy 250 ms in every 270 kept one
/// worker at 0.79 of its speed (`THROTTLE_MS=250 node tests/e2e/bench.mjs`). A new job waits
/// behind at most this much of the old one's work.
pub const QUEUED_MS: f64 = 1000.0;
/// The most tasks a worker holds at once: [`QUEUED_MS`] of work down to a mean trial of
/// 2 ms (trials that miss the post take well under a millisecond, the mean a few).
pub const MAX_DEPTH: usize = 512;
/// The shortest silence that counts as a stall, ms.
pub const STALL_FLOOR_MS: f64 = 10_000.0;
/// A stall is this many median trial times of silence (or the floor, if longer).
pub const STALL_FACTOR: f64 = 20.0;
/// The silence that counts as a stall before the pool has timed any trial, ms.
pub const STALL_UNTIMED_MS: f64 = 60_000.0;
/// How many recent trial times the mean (for the depth) and the median (for the stall limit)
/// are taken over. Trials read in under the clock's millisecond are not timed, so the mean
/// leans toward stepped ones, and the queue toward shallow.
const TIMES_KEPT: usize = 64;

/// One worker's slot.
#[derive(Clone, Debug, Default)]
struct Hand {
    /// It said it takes tasks.
    ready: bool,
    /// The `(job, index)` of each task given and not yet finished, in the order given.
    held: Vec<(u64, u64)>,
    /// When it was last heard from, or given work while idle, ms.
    heard: f64,
    /// Bumped each time the slot's worker is replaced.
    generation: u64,
}

/// The workers of a pool: which tasks each holds, and when each was last heard from.
#[derive(Clone, Debug)]
pub struct Roster {
    hands: Vec<Hand>,
    /// Recent trial times, ms, newest last.
    times: VecDeque<f64>,
    /// Workers replaced since the pool last heard of a finished trial.
    replaced_lately: usize,
    /// Workers replaced in all.
    replaced: u64,
}

impl Roster {
    /// A roster of `size` workers (at least one), none ready yet.
    pub fn new(size: usize) -> Self {
        Self {
            hands: vec![Hand::default(); size.max(1)],
            times: VecDeque::new(),
            replaced_lately: 0,
            replaced: 0,
        }
    }

    /// How many workers.
    pub fn len(&self) -> usize {
        self.hands.len()
    }

    /// Whether the roster has no worker (never: it has at least one).
    pub fn is_empty(&self) -> bool {
        self.hands.is_empty()
    }

    /// Which worker is in slot `k` now: messages from an earlier one are stale. Slots out
    /// of range are generation 0.
    pub fn generation(&self, k: usize) -> u64 {
        self.hands.get(k).map_or(0, |h| h.generation)
    }

    /// Whether worker `k` has said it takes tasks.
    pub fn is_ready(&self, k: usize) -> bool {
        self.hands.get(k).is_some_and(|h| h.ready)
    }

    /// Worker `k` said it takes tasks, at `now` (ms).
    pub fn ready(&mut self, k: usize, now: f64) {
        if let Some(hand) = self.hands.get_mut(k) {
            hand.ready = true;
            hand.heard = now;
        }
    }

    /// How many tasks each worker holds at once: [`DEPTH`] until trials are timed, then enough
    /// for [`QUEUED_MS`] of work at the recent trials' mean time, at most [`MAX_DEPTH`]. (The
    /// mean, not the median: a queue lasts its trials' sum, and where a third of the trials
    /// miss the post and are read in a fraction of a millisecond, the median is one of those.)
    pub fn depth(&self) -> usize {
        self.mean_ms().filter(|m| *m > 0.0).map_or(DEPTH, |m| {
            ((QUEUED_MS / m).ceil() as usize).clamp(DEPTH, MAX_DEPTH)
        })
    }

    /// How many more tasks worker `k` takes now (none until it is ready).
    pub fn room(&self, k: usize) -> usize {
        let depth = self.depth();
        self.hands
            .get(k)
            .filter(|h| h.ready)
            .map_or(0, |h| depth.saturating_sub(h.held.len()))
    }

    /// How many of the `left` trials still to hand out worker `k` takes now: its
    /// [`Self::room`], but no more than brings it to an even share of the work still to do
    /// (those trials and every worker's held ones), so that near the end no worker sits on a
    /// long queue while the others run out.
    pub fn room_of(&self, k: usize, left: usize) -> usize {
        let held: usize = self.hands.iter().map(|h| h.held.len()).sum();
        let share = (left + held).div_ceil(self.hands.len().max(1));
        self.room(k).min(share.saturating_sub(self.held(k).len()))
    }

    /// Worker `k` was given trial `index` of `job` at `now` (ms).
    pub fn sent(&mut self, k: usize, job: u64, index: u64, now: f64) {
        if let Some(hand) = self.hands.get_mut(k) {
            if hand.held.is_empty() {
                // Its silence counts from when it had work again.
                hand.heard = now;
            }
            hand.held.push((job, index));
        }
    }

    /// Worker `k` finished trial `index` of `job` at `now` (ms), in `millis` of its own time
    /// (0 if it had no clock).
    pub fn finished(&mut self, k: usize, job: u64, index: u64, millis: f64, now: f64) {
        if let Some(hand) = self.hands.get_mut(k) {
            if let Some(at) = hand.held.iter().position(|&t| t == (job, index)) {
                hand.held.remove(at);
            }
            hand.heard = now;
        }
        if millis > 0.0 && millis.is_finite() {
            if self.times.len() == TIMES_KEPT {
                self.times.pop_front();
            }
            self.times.push_back(millis);
        }
        self.replaced_lately = 0;
    }

    /// Worker `k` said something else at `now` (ms).
    pub fn heard(&mut self, k: usize, now: f64) {
        if let Some(hand) = self.hands.get_mut(k) {
            hand.heard = now;
        }
    }

    /// The tasks worker `k` holds, `(job, index)`, in the order given.
    pub fn held(&self, k: usize) -> &[(u64, u64)] {
        self.hands.get(k).map_or(&[], |h| h.held.as_slice())
    }

    /// Forgets the trial times: the next job's trials are of another kind (a field's after a
    /// single post's), so the depth and the stall limit start afresh from their defaults.
    pub fn forget_times(&mut self) {
        self.times.clear();
    }

    /// The mean of the pool's recent trial times, ms, if it has timed any.
    pub fn mean_ms(&self) -> Option<f64> {
        (!self.times.is_empty()).then(|| self.times.iter().sum::<f64>() / self.times.len() as f64)
    }

    /// The median of the pool's recent trial times, ms, if it has timed any.
    pub fn median_ms(&self) -> Option<f64> {
        let mut times: Vec<f64> = self.times.iter().copied().collect();
        times.sort_by(f64::total_cmp);
        times.get(times.len() / 2).copied()
    }

    /// How long a worker holding tasks may be silent before it counts as stalled, ms.
    pub fn stall_limit(&self) -> f64 {
        self.median_ms()
            .map_or(STALL_UNTIMED_MS, |m| (STALL_FACTOR * m).max(STALL_FLOOR_MS))
    }

    /// The workers holding tasks that have been silent for longer than the stall limit at
    /// `now` (ms).
    pub fn stalled(&self, now: f64) -> Vec<usize> {
        let limit = self.stall_limit();
        self.hands
            .iter()
            .enumerate()
            .filter(|(_, h)| !h.held.is_empty() && now - h.heard > limit)
            .map(|(k, _)| k)
            .collect()
    }

    /// Worker `k` is being replaced by a new one (not ready yet): returns the indices of
    /// `job`'s trials it held, in the order given, to hand out again. Tasks of other jobs
    /// are forgotten.
    pub fn replace(&mut self, k: usize, job: Option<u64>) -> Vec<u64> {
        let Some(hand) = self.hands.get_mut(k) else {
            return Vec::new();
        };
        let lost = std::mem::take(&mut hand.held)
            .into_iter()
            .filter(|&(j, _)| Some(j) == job)
            .map(|(_, index)| index)
            .collect();
        *hand = Hand {
            generation: hand.generation + 1,
            ..Hand::default()
        };
        self.replaced_lately += 1;
        self.replaced += 1;
        lost
    }

    /// Whether workers keep dying without any trial finishing in between (more than two
    /// replacements per worker): the pool should give up rather than loop.
    pub fn failing(&self) -> bool {
        self.replaced_lately > 2 * self.hands.len() + 1
    }

    /// How many workers have been replaced in all.
    pub fn replaced(&self) -> u64 {
        self.replaced
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_worker_takes_tasks_up_to_the_depth_once_ready() {
        let mut roster = Roster::new(2);
        assert_eq!(roster.room(0), 0, "not before it is ready");
        roster.ready(0, 0.0);
        assert_eq!(roster.room(0), DEPTH);
        roster.sent(0, 1, 4, 0.0);
        roster.sent(0, 1, 5, 0.0);
        assert_eq!(roster.room(0), 0);
        assert_eq!(roster.held(0), &[(1, 4), (1, 5)]);
        roster.finished(0, 1, 4, 800.0, 900.0);
        assert_eq!(roster.held(0), &[(1, 5)]);
        assert_eq!(roster.room(0), 1);
        assert_eq!(roster.room(7), 0, "no such worker");
    }

    #[test]
    fn near_the_end_a_worker_takes_no_more_than_an_even_share() {
        let mut roster = Roster::new(2);
        for k in 0..2 {
            roster.ready(k, 0.0);
        }
        // Timed at 25 ms a trial: each takes up to 40 while the feed is long.
        roster.sent(0, 1, 0, 0.0);
        roster.finished(0, 1, 0, 25.0, 25.0);
        assert_eq!(roster.room_of(0, 1000), 40);
        // Worker 0 holds 30; 20 are left: 50 to do, 25 each.
        for i in 1..=30 {
            roster.sent(0, 1, i, 30.0);
        }
        assert_eq!(roster.room_of(1, 20), 25, "worker 1 takes its share");
        assert_eq!(
            roster.room_of(0, 20),
            0,
            "worker 0 holds more than its share"
        );
        assert_eq!(roster.room_of(1, 1), 16, "31 to do: 16 each, rounded up");
        assert_eq!(roster.room_of(1, 0), 15);
    }

    #[test]
    fn timed_trials_deepen_the_queue_to_the_queued_work() {
        for (ms, depth) in [(25.0, 40), (1.0, MAX_DEPTH), (1000.0, DEPTH), (150.0, 7)] {
            let mut roster = Roster::new(1);
            roster.ready(0, 0.0);
            roster.sent(0, 1, 0, 0.0);
            roster.finished(0, 1, 0, ms, ms);
            assert_eq!(roster.depth(), depth, "{ms} ms a trial");
            assert_eq!(roster.room(0), depth);
        }
        // Three trials read in 0.2 ms and one stepped in 20 ms: the queue lasts their mean.
        let mut roster = Roster::new(1);
        roster.ready(0, 0.0);
        for (k, ms) in [0.2, 0.2, 20.0, 0.2].into_iter().enumerate() {
            roster.sent(0, 1, k as u64, 0.0);
            roster.finished(0, 1, k as u64, ms, ms);
        }
        assert_eq!(roster.median_ms(), Some(0.2));
        assert_eq!(roster.depth(), (1000.0f64 / 5.15).ceil() as usize);
    }

    #[test]
    fn the_stall_limit_is_twenty_median_trials_but_at_least_ten_seconds() {
        let mut roster = Roster::new(1);
        assert_eq!(roster.stall_limit(), STALL_UNTIMED_MS, "nothing timed yet");
        roster.ready(0, 0.0);
        for (k, ms) in [100.0, 300.0, 200.0].into_iter().enumerate() {
            roster.sent(0, 1, k as u64, 0.0);
            roster.finished(0, 1, k as u64, ms, 0.0);
        }
        assert_eq!(roster.median_ms(), Some(200.0));
        assert_eq!(
            roster.stall_limit(),
            STALL_FLOOR_MS,
            "20 x 200 ms is under the floor"
        );
        // Another kind of trial: the times start afresh, and so does the limit.
        let mut other = roster.clone();
        other.forget_times();
        assert_eq!(
            (other.median_ms(), other.stall_limit()),
            (None, STALL_UNTIMED_MS)
        );
        for k in 3..10 {
            roster.sent(0, 1, k, 0.0);
            roster.finished(0, 1, k, 2_000.0, 0.0);
        }
        assert_eq!(roster.stall_limit(), 40_000.0);
        // Times of no clock (0) do not count.
        roster.finished(0, 1, 99, 0.0, 0.0);
        assert_eq!(roster.median_ms(), Some(2_000.0));
    }

    #[test]
    fn a_silent_worker_holding_tasks_stalls_and_an_idle_one_never_does() {
        let mut roster = Roster::new(2);
        roster.ready(0, 0.0);
        roster.ready(1, 0.0);
        // Idle for an hour: worker 1 holds nothing, so it has not stalled.
        roster.sent(0, 3, 0, 3_600_000.0);
        assert!(roster.stalled(3_600_000.0 + STALL_UNTIMED_MS).is_empty());
        assert_eq!(roster.stalled(3_600_001.0 + STALL_UNTIMED_MS), vec![0]);
        // Hearing from it resets its silence.
        roster.heard(0, 3_650_000.0);
        assert!(roster.stalled(3_650_000.0 + STALL_UNTIMED_MS).is_empty());
    }

    #[test]
    fn a_replaced_worker_gives_back_its_jobs_trials_in_order() {
        let mut roster = Roster::new(2);
        roster.ready(1, 0.0);
        roster.sent(1, 2, 9, 0.0);
        roster.sent(1, 3, 4, 0.0);
        roster.sent(1, 3, 6, 0.0);
        assert_eq!(roster.generation(1), 0);
        assert_eq!(
            roster.replace(1, Some(3)),
            vec![4, 6],
            "job 2's task is forgotten"
        );
        assert_eq!(roster.generation(1), 1);
        assert!(!roster.is_ready(1) && roster.held(1).is_empty());
        assert_eq!(roster.replaced(), 1);
        assert_eq!(roster.replace(1, None), Vec::<u64>::new());
        assert_eq!(
            roster.replace(5, Some(3)),
            Vec::<u64>::new(),
            "no such worker"
        );
    }

    #[test]
    fn workers_that_keep_dying_without_a_result_mean_the_pool_is_failing() {
        let mut roster = Roster::new(2);
        for _ in 0..5 {
            roster.replace(0, None);
        }
        assert!(!roster.failing(), "five replacements of two workers");
        roster.replace(1, None);
        assert!(roster.failing(), "six without a result");
        roster.ready(0, 0.0);
        roster.finished(0, 1, 0, 5.0, 0.0);
        assert!(!roster.failing(), "a result resets the count");
    }
}
