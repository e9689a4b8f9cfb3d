//! A design search run live: a generation of candidate layouts at a time, every candidate's
//! trials on the host's pool of workers (or one trial a frame on the UI thread), then the
//! means it went through scored on selection trials of their own to pick one, and, when asked,
//! that layout and the baselines on fresh trials the search never used, with the map of the
//! design's head paths. The search itself is [`super::design_search`].

use super::design_search::{Asked, Search};
use crate::pool::{DesignWork, Finished, Job, Trial, TrialPool, Work};
use sim::experiment::design::{Baseline, DesignSetup, fresh_seed, generation_seed, selection_seed};
use sim::experiment::design_score::{Objective, beats_every_baseline};
use sim::experiment::ensemble::{MapGrid, Summary};
use sim::stats::quantile::Estimate;
use sim::world::Post;
use std::sync::Arc;

/// How many times a candidate's trials a mean is scored on when the search picks one.
pub const SELECTION_TRIALS: u64 = 2;

/// One generation's figures.
#[derive(Clone, Debug, PartialEq)]
pub struct Generation {
    /// Its best candidate's score (penalties included), in the objective's unit.
    pub best: f64,
    /// Its candidates' median score.
    pub median: f64,
    /// The score of the mean its candidates were drawn around, on the same trials.
    pub mean: f64,
    /// Its best candidate's layout.
    pub best_posts: Vec<Post>,
}

/// One layout on fresh trials.
#[derive(Clone, Debug, PartialEq)]
pub struct Verified {
    /// "design", or the baseline's name.
    pub name: String,
    /// Its score with its 95 % interval (`None`: fewer than two robots got through).
    pub estimate: Option<Estimate>,
}

/// Where the search stands.
#[derive(Clone, Debug, PartialEq)]
pub enum Phase {
    /// Scoring this generation's candidates (from 0).
    Searching(usize),
    /// Scoring the means on the selection trials.
    Picking,
    /// A layout is picked; it waits to be verified.
    Picked,
    /// Running the layout and the baselines on fresh trials.
    Verifying,
    /// Verified: whether it beats every baseline.
    Verified(bool),
    /// It could not go on: why.
    Stopped(String),
}

/// What a round of trials is for.
#[derive(Clone, Copy, Debug, PartialEq)]
enum Kind {
    Generation(usize),
    Selection,
    Verify,
}

/// A round: its work, and its trials' summaries as they come in.
struct Round {
    kind: Kind,
    /// The candidates' coordinates (a generation's, or the means), none for verifying.
    xs: Vec<Vec<f64>>,
    work: DesignWork,
    summaries: Vec<Option<Summary>>,
    done: u64,
    /// The next trial the UI thread may run.
    next: u64,
}

/// A design search being run.
pub struct LiveDesign {
    design: Arc<DesignSetup>,
    objective: Objective,
    search: Search,
    generations: usize,
    trials: u64,
    fresh: u64,
    /// The trials' seed (each generation's, the selection's and the fresh one come from it).
    seed: u64,
    round: Option<Round>,
    job: Option<u64>,
    /// Whether its rounds run on the UI thread (there is no working pool).
    here: bool,
    /// How many workers the last round handed to a pool had.
    workers: usize,
    phase: Phase,
    history: Vec<Generation>,
    /// The mean kept (0: the start; `g`: after generation `g`, counted from 1), its score on
    /// the selection trials and its layout.
    picked: Option<(usize, f64, Vec<Post>)>,
    verified: Vec<Verified>,
    /// Per pixel of the default [`MapGrid`], the fresh trials of the design whose head crossed
    /// it, and over how many trials.
    map: (Vec<u32>, u64),
    /// Bumped when the map changes.
    pub revision: u64,
}

/// A search's size: generations, candidates a generation, trials a candidate, fresh trials and
/// the seed.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Size {
    /// Generations.
    pub generations: usize,
    /// Candidates a generation (at least 4).
    pub population: usize,
    /// Trials a candidate and gait.
    pub trials: u64,
    /// Fresh trials a layout and gait when verifying.
    pub fresh: u64,
    /// Seed of the search and its trials.
    pub seed: u64,
}

impl LiveDesign {
    /// A search of `design` for `objective` from its default start, with step size `sigma`;
    /// its first generation ready to hand out.
    pub fn new(design: DesignSetup, objective: Objective, sigma: f64, size: Size) -> Self {
        let start = design.space.start(objective.side());
        let grid = MapGrid::default();
        let mut live = Self {
            search: Search::new(start, sigma, size.population, size.seed),
            design: Arc::new(design),
            objective,
            generations: size.generations,
            trials: size.trials,
            fresh: size.fresh,
            seed: size.seed,
            round: None,
            job: None,
            here: false,
            workers: 0,
            phase: Phase::Searching(0),
            history: Vec::new(),
            picked: None,
            verified: Vec::new(),
            map: (vec![0; grid.nx * grid.nz], 0),
            revision: 0,
        };
        live.next_round();
        live
    }

    /// Sets up the next round from what the search asks, or the selection once it is done.
    fn next_round(&mut self) {
        match self.search.ask(self.generations) {
            Asked::Score {
                generation,
                candidates,
            } => {
                let seed = generation_seed(self.seed, generation as u64);
                self.phase = Phase::Searching(generation);
                self.begin(Kind::Generation(generation), candidates, seed, self.trials);
            }
            Asked::Done { means } => {
                let seed = selection_seed(self.seed, self.generations as u64);
                self.phase = Phase::Picking;
                self.begin(Kind::Selection, means, seed, SELECTION_TRIALS * self.trials);
            }
            Asked::Stopped(why) => self.stop(why),
        }
    }

    fn stop(&mut self, why: String) {
        self.round = None;
        self.job = None;
        self.phase = Phase::Stopped(why);
    }

    /// A round of `xs` (points of the unit cube, laid out as candidates) or of layouts given
    /// by [`Self::verify`].
    fn begin(&mut self, kind: Kind, xs: Vec<Vec<f64>>, seed: u64, trials: u64) {
        let layouts = xs.iter().map(|x| self.design.space.candidate(x)).collect();
        self.begin_layouts(kind, xs, layouts, (seed, trials));
    }

    fn begin_layouts(
        &mut self,
        kind: Kind,
        xs: Vec<Vec<f64>>,
        layouts: Vec<Vec<Post>>,
        (seed, trials): (u64, u64),
    ) {
        let work = DesignWork {
            design: Arc::clone(&self.design),
            layouts,
            seed,
            trials,
        };
        if let Err(why) = work.check() {
            return self.stop(format!("the search cannot run: {why}"));
        }
        self.job = None;
        self.round = Some(Round {
            kind,
            xs,
            summaries: vec![None; work.count() as usize],
            work,
            done: 0,
            next: 0,
        });
    }

    /// Runs the picked layout and the baselines on fresh trials (once picked).
    pub fn verify(&mut self) {
        let Some((_, _, posts)) = &self.picked else {
            return;
        };
        let space = &self.design.space;
        let layouts = std::iter::once(posts.clone())
            .chain(Baseline::ALL.iter().map(|b| b.posts(space)))
            .collect();
        let seed = fresh_seed(self.seed, self.generations as u64);
        self.map = (vec![0; self.map.0.len()], 0);
        self.revision += 1;
        self.phase = Phase::Verifying;
        self.begin_layouts(Kind::Verify, Vec::new(), layouts, (seed, self.fresh));
    }

    /// The round's trials not yet done, handed to `pool` as job `id`.
    pub fn run_on(&mut self, pool: &mut dyn TrialPool, id: u64) {
        let Some(round) = &self.round else {
            return;
        };
        let done = (0..round.summaries.len() as u64)
            .filter(|&i| round.summaries[i as usize].is_some())
            .collect();
        pool.start(Job {
            id,
            work: Work::Design(round.work.clone()),
            done,
        });
        self.job = Some(id);
        self.workers = pool.size();
    }

    /// The pool job running its round, if any.
    pub fn job(&self) -> Option<u64> {
        self.job
    }

    /// Hands the round to a pool again on the next frame (the pool's job was cancelled under
    /// it: the set-up changed, say); the trials in stay in.
    pub fn requeue(&mut self) {
        self.job = None;
    }

    /// Stops the round under way, keeping what is done: a search stopped before it picked a
    /// layout says so, and a verification stopped leaves the picked layout to verify again.
    pub fn halt(&mut self) {
        if self.round.take().is_none() {
            return;
        }
        self.job = None;
        self.phase = if self.picked.is_some() {
            Phase::Picked
        } else {
            Phase::Stopped("stopped before it picked a layout".into())
        };
    }

    /// Whether it has a new round for a pool job (unless it runs on the UI thread).
    pub fn wants_job(&self) -> bool {
        self.round.is_some() && self.job.is_none() && !self.here
    }

    /// Carries on without the pool, on the UI thread, this round and every later one.
    pub fn fall_back(&mut self) {
        self.job = None;
        self.here = true;
        self.workers = 0;
    }

    /// How many workers run its rounds (0: the UI thread does).
    pub fn workers(&self) -> usize {
        self.workers
    }

    /// Adds what the pool finished (results of any other job are ignored); a finished round
    /// moves the search on.
    pub fn take(&mut self, finished: Vec<Finished>) {
        let job = self.job;
        for f in finished.into_iter().filter(|f| Some(f.job) == job) {
            if let Trial::Ensemble { summary, pixels } = f.trial {
                self.add(f.index, summary, &pixels);
            }
        }
        self.follow();
    }

    /// Runs the round's next trial not yet done, on the UI thread.
    pub fn advance(&mut self) {
        let Some(round) = &mut self.round else {
            return;
        };
        let count = round.summaries.len() as u64;
        while round.next < count && round.summaries[round.next as usize].is_some() {
            round.next += 1;
        }
        if round.next < count {
            let index = round.next;
            round.next += 1;
            if let Trial::Ensemble { summary, pixels } = round.work.run(index) {
                self.add(index, summary, &pixels);
            }
        }
        self.follow();
    }

    fn add(&mut self, index: u64, summary: Summary, pixels: &[u32]) {
        let Some(round) = &mut self.round else {
            return;
        };
        let Some(slot) = round.summaries.get_mut(index as usize) else {
            return;
        };
        if slot.is_some() {
            return;
        }
        *slot = Some(summary);
        round.done += 1;
        let (layout, _, _) = round.work.locate(index);
        if round.kind == Kind::Verify && layout == 0 {
            for &p in pixels {
                if let Some(c) = self.map.0.get_mut(p as usize) {
                    *c += 1;
                }
            }
            self.map.1 += 1;
            self.revision += 1;
        }
    }

    /// Once the round is in: its layouts' trials, one list a gait.
    fn layouts_trials(round: &Round) -> Vec<Vec<Vec<Summary>>> {
        let trials = (round.work.trials as usize).max(1);
        let gaits = round.work.design.gaits();
        round
            .summaries
            .chunks(gaits * trials)
            .map(|layout| {
                layout
                    .chunks(trials)
                    .map(|gait| gait.iter().flatten().cloned().collect())
                    .collect()
            })
            .collect()
    }

    /// Moves on once the round is in.
    fn follow(&mut self) {
        let Some(round) = self.round.as_ref().filter(|r| r.done == r.work.count()) else {
            return;
        };
        let scores: Vec<f64> = Self::layouts_trials(round)
            .iter()
            .zip(&round.work.layouts)
            .map(|(trials, posts)| {
                let shortfall = self.design.space.shortfall(posts);
                self.objective
                    .penalised(self.objective.score(trials), shortfall)
            })
            .collect();
        let round = self.round.take().expect("checked above");
        self.job = None;
        match round.kind {
            Kind::Generation(g) => {
                self.search.tell(g, &round.xs, &scores);
                self.history
                    .push(generation_figures(&scores, &round.work.layouts));
                self.next_round();
            }
            Kind::Selection => {
                let best = lowest(&scores);
                let posts = round.work.layouts.get(best).cloned().unwrap_or_default();
                self.picked = scores.get(best).map(|&score| (best, score, posts));
                self.phase = Phase::Picked;
            }
            Kind::Verify => self.verified(&round),
        }
    }

    fn verified(&mut self, round: &Round) {
        // The bootstrap's seed is the search's, as on the command line.
        let seed = self.seed;
        self.verified = Self::layouts_trials(round)
            .iter()
            .enumerate()
            .map(|(k, trials)| Verified {
                name: k
                    .checked_sub(1)
                    .map_or("design".into(), |b| Baseline::ALL[b].name().into()),
                estimate: self.objective.estimate(trials, seed),
            })
            .collect();
        let baselines: Vec<Option<Estimate>> =
            self.verified[1..].iter().map(|v| v.estimate).collect();
        let shortfall = self.design.space.shortfall(&round.work.layouts[0]);
        let beats = beats_every_baseline(self.verified[0].estimate.as_ref(), &baselines, shortfall);
        self.phase = Phase::Verified(beats);
    }

    /// Where it stands.
    pub fn phase(&self) -> &Phase {
        &self.phase
    }

    /// Whether trials are being run (a round is under way).
    pub fn running(&self) -> bool {
        self.round.is_some()
    }

    /// The round's trials done and in all.
    pub fn progress(&self) -> (u64, u64) {
        self.round
            .as_ref()
            .map_or((0, 0), |r| (r.done, r.work.count()))
    }

    /// Every generation scored so far.
    pub fn history(&self) -> &[Generation] {
        &self.history
    }

    /// The picked layout's mean index (0: the start; `g`: after generation `g`, counted from
    /// 1), its selection score and its posts.
    pub fn picked(&self) -> Option<(usize, f64, Vec<Post>)> {
        self.picked.clone()
    }

    /// The layout to draw: the picked one, or else the last generation's best candidate.
    pub fn shown_posts(&self) -> Vec<Post> {
        match self.picked() {
            Some((_, _, posts)) => posts,
            None => self
                .history
                .last()
                .map(|g| g.best_posts.clone())
                .unwrap_or_default(),
        }
    }

    /// The fresh trials' estimates: the design's first, then each baseline's.
    pub fn verified_rows(&self) -> &[Verified] {
        &self.verified
    }

    /// The design: its space, beam, diffuser and gaits.
    pub fn design(&self) -> &DesignSetup {
        &self.design
    }

    /// What it is for.
    pub fn objective(&self) -> Objective {
        self.objective
    }

    /// Generations asked for.
    pub fn generations(&self) -> usize {
        self.generations
    }

    /// The map of the design's fresh trials: per pixel of the default [`MapGrid`], how many
    /// trials' heads crossed it, and the trials.
    pub fn map(&self) -> (&[u32], u64) {
        (&self.map.0, self.map.1)
    }
}

/// The index of the lowest of `scores` (the first of equals; 0 if there are none).
fn lowest(scores: &[f64]) -> usize {
    (0..scores.len())
        .min_by(|&a, &b| scores[a].total_cmp(&scores[b]))
        .unwrap_or(0)
}

/// A generation's figures from its candidates' scores (the last the mean's) and layouts.
fn generation_figures(scores: &[f64], layouts: &[Vec<Post>]) -> Generation {
    let (mean, samples) = scores.split_last().unwrap_or((&f64::NAN, &[]));
    let mut sorted = samples.to_vec();
    sorted.sort_by(f64::total_cmp);
    let best = lowest(samples);
    Generation {
        best: samples.get(best).copied().unwrap_or(f64::NAN),
        median: sorted.get(sorted.len() / 2).copied().unwrap_or(f64::NAN),
        mean: *mean,
        best_posts: layouts.get(best).cloned().unwrap_or_default(),
    }
}

#[cfg(test)]
mod tests;
