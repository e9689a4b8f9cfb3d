//! The search behind `scatter design`: CMA-ES (the `cmaes` crate) over a design's unit cube of
//! post coordinates.
//!
//! The objective is noisy: each candidate is scored on a few dozen trials. Three things keep
//! the noise from steering the search:
//! - every candidate of a generation runs the same starts (common random numbers,
//!   [`sim::experiment::design::generation_seed`]), so candidates are compared on the same
//!   robots, and each generation draws new ones, so no layout is tuned to one set of starts;
//! - the layout returned is one of the distribution's means (the start, or the mean after some
//!   generation), each of which averages over a generation's selection, rather than the best
//!   single candidate, which is the luckiest; which mean is picked on trials of their own
//!   ([`sim::experiment::design::selection_seed`], [`SELECTION_TRIALS`] times a candidate's),
//!   so a search that wandered off ends no worse than where it was best;
//! - the caller verifies it on fresh trials the search never used.

use crate::design_journal::Journal;
use anyhow::{Result, anyhow};
use cmaes::{CMAESOptions, DVector};
use rayon::prelude::*;
use sim::Shard;
use sim::experiment::design::{DesignSetup, fold, generation_seed, selection_seed};
use sim::experiment::design_score::Objective;
use sim::stats::random::splitmix;
use sim::world::Post;
use std::sync::Mutex;
use std::sync::atomic::{AtomicU64, AtomicUsize, Ordering};

/// How a search runs.
#[derive(Clone, Copy, Debug)]
pub struct Options {
    /// Generations to run.
    pub generations: usize,
    /// Candidates a generation (`None`: CMA-ES's default for the dimension).
    pub population: Option<usize>,
    /// Trials a candidate is scored on (each gait).
    pub trials: u64,
    /// The seed of the search and its trials.
    pub seed: u64,
    /// The first step size, in the unit cube's units.
    pub sigma: f64,
    /// The share of the candidates this run scores (the others' scores come from their
    /// shards' journals).
    pub shard: Shard,
}

/// One generation's figures.
#[derive(Clone, Debug, serde::Serialize)]
pub struct Generation {
    /// From 0.
    pub generation: usize,
    /// The seed its candidates' trials ran from.
    pub seed: u64,
    /// Its best candidate's score (penalties included), in the objective's unit.
    pub best: f64,
    /// Its candidates' median score, in the objective's unit.
    pub median: f64,
    /// The step size after it.
    pub sigma: f64,
    /// The distribution's mean after it, scored on the selection trials.
    pub selection: Option<f64>,
}

/// How many times a candidate's trials each mean is scored on when the search picks one.
pub const SELECTION_TRIALS: u64 = 2;

/// What a search found.
#[derive(Clone, Debug)]
pub struct Found {
    /// The mean picked, in the unit cube.
    pub x: Vec<f64>,
    /// Its layout.
    pub posts: Vec<Post>,
    /// Its score on the selection trials (penalties included), in the objective's unit; with
    /// no generations, the start's on generation 0's trials.
    pub score: f64,
    /// The generation after which the picked mean was the distribution's (`None`: the start).
    pub picked: Option<usize>,
    /// The start's score on the selection trials (`None` with no generations).
    pub start_score: Option<f64>,
    /// Every generation, in order.
    pub history: Vec<Generation>,
    /// Candidates scored.
    pub evaluations: usize,
    /// Why the search stopped.
    pub stopped: String,
}

/// A candidate's score: the objective over its trials from `seed`, plus the penalty for the
/// gap it still breaks once repaired ([`Objective::penalised`]).
pub fn score(design: &DesignSetup, objective: Objective, x: &[f64], seed: u64, trials: u64) -> f64 {
    let posts = design.space.candidate(x);
    let measured = objective.score(&design.run(&posts, seed, trials));
    objective.penalised(measured, design.space.shortfall(&posts))
}

/// How a search ended.
#[derive(Debug)]
pub enum Searched {
    /// Every generation ran: what it found.
    Found(Found),
    /// A shard scored its share of `generation`, and `waiting` of its candidates are other
    /// shards' to score: run it again once they have.
    Waiting {
        /// The first generation not yet scored whole.
        generation: usize,
        /// Its candidates another shard scores.
        waiting: usize,
    },
}

/// Which shard of `count` scores the candidate `x`: a hash of its coordinates' bits, the same
/// in every shard.
pub fn owner(x: &[f64], count: u64) -> u64 {
    let hash = x
        .iter()
        .fold(0x006f_776e_6572_u64, |h, v| splitmix(h ^ v.to_bits()));
    hash % count.max(1)
}

/// Scores a search's candidates: from the journal where it holds them, by running their
/// trials where this shard owns them, and otherwise not (they wait for another shard).
struct Scorer<'a> {
    design: &'a DesignSetup,
    objective: Objective,
    options: Options,
    journal: Option<&'a Journal>,
    /// The generation being scored.
    generation: AtomicU64,
    /// This generation's scores, its candidates left to other shards, and a journal error.
    scores: Mutex<Vec<f64>>,
    waiting: AtomicUsize,
    failed: Mutex<Option<anyhow::Error>>,
}

impl Scorer<'_> {
    /// Readies it for generation `generation`.
    fn begin(&self, generation: usize) {
        self.generation.store(generation as u64, Ordering::SeqCst);
        self.waiting.store(0, Ordering::SeqCst);
    }

    /// `x`'s score. One another shard scores gets a stand-in, and the generation is waiting.
    fn evaluate(&self, x: &[f64]) -> f64 {
        let g = self.generation.load(Ordering::SeqCst);
        if let Some(s) = self.journal.and_then(|j| j.score(g, x)) {
            return self.keep(s);
        }
        let shard = self.options.shard;
        if owner(x, shard.count) != shard.index {
            self.waiting.fetch_add(1, Ordering::SeqCst);
            return 0.0;
        }
        let seed = generation_seed(self.options.seed, g);
        let s = score(self.design, self.objective, x, seed, self.options.trials);
        if let Some(Err(e)) = self.journal.map(|j| j.keep(g, x, s)) {
            *self.failed.lock().unwrap_or_else(|e| e.into_inner()) = Some(e);
        }
        self.keep(s)
    }

    fn keep(&self, s: f64) -> f64 {
        self.scores
            .lock()
            .unwrap_or_else(|e| e.into_inner())
            .push(s);
        s
    }

    /// The generation's scores, sorted, and how many of its candidates wait for other shards;
    /// or the journal's error.
    fn end(&self) -> Result<(Vec<f64>, usize)> {
        if let Some(e) = self.failed.lock().unwrap_or_else(|e| e.into_inner()).take() {
            return Err(e);
        }
        let mut scores =
            std::mem::take(&mut *self.scores.lock().unwrap_or_else(|e| e.into_inner()));
        scores.sort_by(f64::total_cmp);
        Ok((scores, self.waiting.load(Ordering::SeqCst)))
    }
}

/// Searches from `start` (a point of the unit cube), calling `progress` after each generation.
/// With a `journal`, a candidate it holds takes its score from there, and every other this
/// shard owns is kept in it as it is scored.
pub fn search(
    design: &DesignSetup,
    objective: Objective,
    start: Vec<f64>,
    options: Options,
    journal: Option<&Journal>,
    mut progress: impl FnMut(&Generation),
) -> Result<Searched> {
    if options.generations == 0 {
        let start = fold(&start);
        let seed = generation_seed(options.seed, 0);
        return Ok(Searched::Found(Found {
            posts: design.space.candidate(&start),
            score: score(design, objective, &start, seed, options.trials),
            x: start,
            picked: None,
            start_score: None,
            history: Vec::new(),
            evaluations: 0,
            stopped: "no generations asked for".into(),
        }));
    }
    let scorer = Scorer {
        design,
        objective,
        options,
        journal,
        generation: AtomicU64::new(0),
        scores: Mutex::new(Vec::new()),
        waiting: AtomicUsize::new(0),
        failed: Mutex::new(None),
    };
    let mut means = vec![fold(&start)];
    let function = |x: &DVector<f64>| scorer.evaluate(x.as_slice());
    let mut cmaes = CMAESOptions::new(start, options.sigma)
        .population_size(
            options
                .population
                .unwrap_or(4 + (3.0 * (design.space.dimension() as f64).ln()) as usize),
        )
        .max_generations(options.generations)
        // The objective is noisy: a flat stretch of it is not convergence.
        .tol_fun(0.0)
        .tol_fun_hist(0.0)
        .seed(options.seed)
        .build(function)
        .map_err(|e| anyhow!("the search's options: {e:?}"))?;
    let mut history = Vec::new();
    let mut generation = 0;
    let stopped = loop {
        scorer.begin(generation);
        let end = cmaes.next_parallel();
        let (scores, waiting) = scorer.end()?;
        if waiting > 0 {
            return Ok(Searched::Waiting {
                generation,
                waiting,
            });
        }
        if !scores.is_empty() {
            let g = Generation {
                generation,
                seed: generation_seed(options.seed, generation as u64),
                best: scores[0],
                median: scores[scores.len() / 2],
                sigma: cmaes.sigma(),
                selection: None,
            };
            progress(&g);
            history.push(g);
            means.push(fold(cmaes.mean().as_slice()));
        }
        if let Some(end) = end {
            break format!("{:?}", end.reasons);
        }
        generation += 1;
    };
    let evaluations = cmaes.function_evals();
    let (picked, selection) = pick(design, objective, &means, options);
    for (g, score) in history.iter_mut().zip(&selection[1..]) {
        g.selection = Some(*score);
    }
    let x = means.swap_remove(picked);
    Ok(Searched::Found(Found {
        posts: design.space.candidate(&x),
        x,
        score: selection[picked],
        picked: picked.checked_sub(1),
        start_score: selection.first().copied(),
        history,
        evaluations,
        stopped,
    }))
}

/// Which of `means` (the start, then the mean after each generation) scores best on the
/// selection trials (the first of equals), and every mean's score there.
fn pick(
    design: &DesignSetup,
    objective: Objective,
    means: &[Vec<f64>],
    options: Options,
) -> (usize, Vec<f64>) {
    let seed = selection_seed(options.seed, options.generations as u64);
    let trials = SELECTION_TRIALS * options.trials;
    let scores: Vec<f64> = means
        .par_iter()
        .map(|x| score(design, objective, x, seed, trials))
        .collect();
    let best = (0..scores.len())
        .min_by(|&a, &b| scores[a].total_cmp(&scores[b]))
        .unwrap_or(0);
    (best, scores)
}

#[cfg(test)]
mod tests {
    use super::*;
    use sim::PhysicsConfig;
    use sim::experiment::design::{Family, PENALTY_PER_METRE, Region, Space};
    use sim::glam::DVec2;

    /// A whole search's options: `generations` of `population` candidates on `trials` trials.
    fn whole(generations: usize, population: usize, trials: u64, seed: u64, sigma: f64) -> Options {
        Options {
            generations,
            population: Some(population),
            trials,
            seed,
            sigma,
            shard: Shard::WHOLE,
        }
    }

    /// What a whole search found.
    fn found(searched: Result<Searched>) -> Found {
        match searched.expect("a search") {
            Searched::Found(found) => found,
            Searched::Waiting { .. } => panic!("a whole search waits for no shard"),
        }
    }

    fn one_post() -> DesignSetup {
        let space = Space {
            family: Family::Free,
            region: Region {
                min: DVec2::new(-0.3, 0.0),
                max: DVec2::new(0.3, 0.1),
            },
            posts: 1,
            radius: 0.0225,
            gap: 0.0,
        };
        DesignSetup::new(&PhysicsConfig::default(), None, space, 0.04, 120.0).expect("set-up")
    }

    /// The best layout for steering straight on is known: a post out of every robot's reach,
    /// which turns none of them. Started with the post in the beam's middle, the search finds
    /// one at least as good on fresh trials, within the known post's interval.
    #[test]
    fn the_search_finds_a_layout_as_good_as_a_known_one() {
        let design = one_post();
        let objective = Objective::Steer { target: 0.0 };
        let fresh = 0xf7e5;
        let known = design.run(&design.space.layout(&[0.0, 0.5]), fresh, 60);
        let known_estimate = objective.estimate(&known, 1).expect("an interval");
        let middle = design.run(&design.space.layout(&[0.5, 0.5]), fresh, 60);
        let start_score = objective.score(&middle).expect("a score");
        assert!(
            start_score > known_estimate.high + 0.05,
            "the start is worse: {start_score} against {known_estimate:?}"
        );
        let options = whole(8, 6, 16, 4, 0.2);
        let found = found(search(
            &design,
            objective,
            vec![0.5, 0.5],
            options,
            None,
            |_| {},
        ));
        assert_eq!(found.history.len(), 8);
        let got = objective
            .score(&design.run(&found.posts, fresh, 60))
            .expect("a score");
        assert!(
            // Free runs turn by rounding errors alone (1e-13 degrees): ties are equal.
            got <= known_estimate.high + 1e-9,
            "found {:?} scoring {got}, the known post {known_estimate:?}",
            found.posts
        );
    }

    #[test]
    fn a_search_repeats_from_its_seed() {
        let design = one_post();
        let objective = Objective::Steer { target: 0.3 };
        let options = whole(2, 4, 4, 9, 0.3);
        let run = || {
            found(search(
                &design,
                objective,
                vec![0.5, 0.5],
                options,
                None,
                |_| {},
            ))
        };
        let (a, b) = (run(), run());
        assert_eq!(a.x, b.x);
        assert_eq!(a.score, b.score);
        assert_eq!(a.evaluations, 8);
    }

    /// The layout kept is whichever of the start and the generations' means scores best on
    /// the selection trials, and its score is its own there.
    #[test]
    fn the_layout_kept_is_the_mean_best_on_the_selection_trials() {
        let design = one_post();
        let objective = Objective::Steer { target: 0.3 };
        let options = whole(3, 4, 4, 2, 0.3);
        let found = found(search(
            &design,
            objective,
            vec![0.5, 0.5],
            options,
            None,
            |_| {},
        ));
        let mut all = vec![found.start_score.expect("the start's score")];
        all.extend(
            found
                .history
                .iter()
                .map(|g| g.selection.expect("a mean's score")),
        );
        assert_eq!(all.len(), 4);
        let least = all.iter().copied().fold(f64::INFINITY, f64::min);
        assert_eq!(found.score, least);
        assert_eq!(all[found.picked.map_or(0, |g| g + 1)], least);
        let seed = selection_seed(options.seed, 3);
        let again = score(&design, objective, &found.x, seed, SELECTION_TRIALS * 4);
        assert_eq!(again, found.score);
    }

    /// Two shards sharing a directory's journals, run in turn until both have scored every
    /// generation, leave a search without shards nothing to score, and it finds what a
    /// search of its own finds.
    #[test]
    fn shards_together_find_what_one_search_finds() {
        let design = one_post();
        let objective = Objective::Steer { target: 0.3 };
        let options = whole(3, 4, 4, 6, 0.3);
        let start = || vec![0.5, 0.5];
        let alone = found(search(&design, objective, start(), options, None, |_| {}));
        let dir = std::env::temp_dir().join(format!("search-shards-{}", std::process::id()));
        let _ = std::fs::remove_dir_all(&dir);
        let header = serde_json::json!({"search": "shards"});
        let mut rounds = 0;
        loop {
            let mut done = 0;
            for i in 0..2 {
                let shard = Shard::new(i, 2).expect("a shard");
                let journal = Journal::open(&dir, header.clone(), true, shard).expect("a journal");
                let options = Options { shard, ..options };
                match search(&design, objective, start(), options, Some(&journal), |_| {}) {
                    Ok(Searched::Found(_)) => done += 1,
                    Ok(Searched::Waiting { waiting, .. }) => assert!(waiting > 0),
                    Err(e) => panic!("{e}"),
                }
            }
            rounds += 1;
            if done == 2 {
                break;
            }
            assert!(rounds <= 3, "each round scores at least a generation");
        }
        let journal = Journal::open(&dir, header, true, Shard::WHOLE).expect("the whole");
        assert_eq!(journal.len(), 12, "the shards scored every candidate");
        let joined = found(search(
            &design,
            objective,
            start(),
            options,
            Some(&journal),
            |_| {},
        ));
        assert_eq!(joined.x, alone.x);
        assert_eq!(joined.score, alone.score);
        assert_eq!(joined.picked, alone.picked);
        let _ = std::fs::remove_dir_all(&dir);
    }

    #[test]
    fn a_point_outside_is_its_mirror_image_inside() {
        assert_eq!(
            fold(&[0.25, 1.25, -0.25, 2.25, -1.75]),
            [0.25, 0.75, 0.25, 0.25, 0.25]
        );
        let design = one_post();
        let objective = Objective::Steer { target: 0.0 };
        let inside = score(&design, objective, &[0.75, 0.25], 3, 4);
        assert_eq!(score(&design, objective, &[1.25, -0.25], 3, 4), inside);
    }

    #[test]
    fn posts_too_crowded_to_repair_cost_their_shortfall() {
        let mut design = one_post();
        design.space.posts = 2;
        design.space.gap = 0.05;
        let objective = Objective::Steer { target: 0.0 };
        // Both posts far out of the beam's reach: repaired apart, they cost nothing.
        let apart = score(&design, objective, &[0.0, 0.5, 1.0, 0.5], 3, 4);
        let repaired = score(&design, objective, &[0.0, 0.5, 0.0, 0.5], 3, 4);
        assert_eq!(design.space.candidate(&[0.0, 0.5, 0.0, 0.5]).len(), 2);
        assert!((repaired - apart).abs() < 1e-6, "{apart} {repaired}");
        // A region too shallow and narrow for two: what is left costs its shortfall.
        design.space.region.max.x = design.space.region.min.x + 0.1;
        let posts = design.space.candidate(&[0.5, 0.5, 0.5, 0.5]);
        let short = design.space.shortfall(&posts);
        assert!(short > 0.0);
        let got = score(&design, objective, &[0.5, 0.5, 0.5, 0.5], 3, 4);
        let measured = objective.score(&design.run(&posts, 3, 4)).expect("a score");
        assert!((got - measured - PENALTY_PER_METRE * short).abs() < 1e-9);
    }
}
