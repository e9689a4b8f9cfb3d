//! A pair ensemble run live: two robots meeting at a crossing angle, trial after trial, by the
//! host's pool of workers when it has one, or else one whole trial a frame on the UI thread.
//! Each finished trial lights the map of head paths at once; the statistics, with their
//! bootstrap intervals, are worked out again every two seconds or so and once all are in.

use crate::pool::{Finished, Job, PairWork, Trial, TrialPool, Work};
use sim::experiment::pair::{PairRecord, PairSetup, map_grid};
use sim::experiment::pair_stats::PairStatistics;
use web_time::{Duration, Instant};

/// The least wall time between two workings-out of the statistics while trials come in.
const STATISTICS_EVERY: Duration = Duration::from_secs(2);
/// While trials come in, the statistics take at most this share of the page's time: the
/// next working-out waits at least this many times as long as the last took.
const STATISTICS_SPACING: u32 = 20;

/// A pair ensemble being run.
pub struct LivePairs {
    work: PairWork,
    /// The finished trials, in index order.
    records: Vec<PairRecord>,
    /// Trials that stopped on an error, with why, in the order they came.
    failed: Vec<(u64, String)>,
    /// Per pixel of [`map_grid`], the trials in which either head crossed it.
    counts: Vec<u32>,
    /// Trials from this index on may not have been run here yet.
    next: u64,
    /// The pool job running it, if a pool runs it.
    job: Option<u64>,
    statistics: Option<PairStatistics>,
    /// When the statistics were last worked out, over how many trials, and how long until
    /// the next may be.
    reckoned: Option<(Instant, usize, Duration)>,
    started: Instant,
    /// Bumped whenever the map changes, so the view knows to refresh its texture.
    pub revision: u64,
}

impl LivePairs {
    /// The ensemble of `trials` trials of `setup`, placed by `seed`, not yet running.
    pub fn new(setup: PairSetup, seed: u64, trials: u64) -> Self {
        let grid = map_grid();
        Self {
            work: PairWork {
                setup: std::sync::Arc::new(setup),
                seed,
                trials,
            },
            records: Vec::new(),
            failed: Vec::new(),
            counts: vec![0; grid.nx * grid.nz],
            next: 0,
            job: None,
            statistics: None,
            reckoned: None,
            started: Instant::now(),
            revision: 0,
        }
    }

    /// Whether it can run, or why not.
    pub fn check(&self) -> Result<(), String> {
        self.work.check()
    }

    /// Hands the trials not yet done to `pool` as job `id`; the UI thread then runs none.
    pub fn run_on(&mut self, pool: &mut dyn TrialPool, id: u64) {
        let done = self
            .records
            .iter()
            .map(|r| r.index)
            .chain(self.failed.iter().map(|(i, _)| *i))
            .collect();
        pool.start(Job {
            id,
            work: Work::Pair(self.work.clone()),
            done,
        });
        self.job = Some(id);
    }

    /// The pool job running it, if any.
    pub fn job(&self) -> Option<u64> {
        self.job
    }

    /// Carries on without the pool, on the UI thread, from the trials not yet done.
    pub fn fall_back(&mut self) {
        self.job = None;
    }

    /// Adds what the pool finished (results of any other job are ignored).
    pub fn take(&mut self, finished: Vec<Finished>) {
        let job = self.job;
        for f in finished.into_iter().filter(|f| Some(f.job) == job) {
            if let Trial::Pair { record, pixels } = f.trial {
                self.add(f.index, record.map(|r| *r), &pixels);
            }
        }
        self.reckon();
    }

    /// Runs the next trial not yet done here, on the UI thread (a whole trial: some tens of
    /// milliseconds).
    pub fn advance(&mut self) {
        while self.next < self.work.trials && self.has(self.next) {
            self.next += 1;
        }
        if self.next >= self.work.trials {
            return;
        }
        let index = self.next;
        self.next += 1;
        if let Trial::Pair { record, pixels } = self.work.run(index) {
            self.add(index, record.map(|r| *r), &pixels);
        }
        self.reckon();
    }

    /// Adds trial `index`'s record (or why it failed) and lights its pixels, once.
    fn add(&mut self, index: u64, record: Result<PairRecord, String>, pixels: &[u32]) {
        if self.has(index) {
            return;
        }
        match record {
            Ok(record) => {
                let at = self.records.partition_point(|r| r.index < index);
                self.records.insert(at, record);
                for &p in pixels {
                    if let Some(c) = self.counts.get_mut(p as usize) {
                        *c += 1;
                    }
                }
                self.revision += 1;
            }
            Err(why) => self.failed.push((index, why)),
        }
    }

    /// Whether trial `index` has finished (or failed).
    fn has(&self, index: u64) -> bool {
        self.records
            .binary_search_by_key(&index, |r| r.index)
            .is_ok()
            || self.failed.iter().any(|(i, _)| *i == index)
    }

    /// Works the statistics out again if trials came in and it has been a while (two seconds,
    /// or twenty times as long as the last working-out took), or all are in.
    fn reckon(&mut self) {
        let n = self.records.len();
        let due = match self.reckoned {
            None => n > 0,
            Some((at, then, wait)) => n != then && (self.finished() || at.elapsed() >= wait),
        };
        if due {
            let began = Instant::now();
            self.statistics = Some(PairStatistics::of(&self.records, self.work.seed));
            let wait = STATISTICS_EVERY.max(began.elapsed() * STATISTICS_SPACING);
            self.reckoned = Some((Instant::now(), n, wait));
        }
    }

    /// The set-up it runs.
    pub fn setup(&self) -> &PairSetup {
        &self.work.setup
    }

    /// Trials asked for.
    pub fn total(&self) -> u64 {
        self.work.trials
    }

    /// Trials finished or failed.
    pub fn done(&self) -> u64 {
        (self.records.len() + self.failed.len()) as u64
    }

    /// The finished trials, in index order.
    pub fn records(&self) -> &[PairRecord] {
        &self.records
    }

    /// The trials that stopped on an error, and why.
    pub fn failed(&self) -> &[(u64, String)] {
        &self.failed
    }

    /// The statistics of the trials so far (worked out every two seconds or so).
    pub fn statistics(&self) -> Option<&PairStatistics> {
        self.statistics.as_ref()
    }

    /// Per pixel of [`map_grid`], the trials in which either head crossed it.
    pub fn counts(&self) -> &[u32] {
        &self.counts
    }

    /// Whether every trial has finished.
    pub fn finished(&self) -> bool {
        self.done() >= self.work.trials
    }

    /// Finished trials per second of wall time.
    pub fn rate(&self) -> f64 {
        self.done() as f64 / self.started.elapsed().as_secs_f64().max(1e-6)
    }
}

#[cfg(test)]
mod tests {
    use super::LivePairs;
    use sim::PhysicsConfig;
    use sim::experiment::pair::PairSetup;
    use sim::experiment::pair_stats::fingerprint;

    #[test]
    fn trials_run_here_give_the_records_and_map_of_a_direct_run() {
        let setup = PairSetup::new(PhysicsConfig::default(), std::f64::consts::FRAC_PI_2)
            .expect("a valid set-up");
        let mut live = LivePairs::new(setup.clone(), 3, 3);
        assert!(live.check().is_ok());
        while !live.finished() {
            live.advance();
        }
        let direct: Vec<_> = (0..3).map(|i| setup.run(3, i).expect("finite")).collect();
        assert_eq!(fingerprint(live.records()), fingerprint(&direct));
        let lit: usize = direct.iter().map(|r| r.pixels.len()).sum();
        assert_eq!(live.counts().iter().sum::<u32>() as usize, lit);
        let statistics = live.statistics().expect("worked out once all were in");
        assert_eq!(statistics.trials, 3);
        assert_eq!(
            statistics.fingerprint,
            format!("{:016x}", fingerprint(&direct))
        );
    }
}
