//! The Design window's search: CMA-ES (the `basin` crate) over a design's unit cube, asked for
//! one generation at a time.
//!
//! basin's CMA-ES scores a candidate by calling back and waiting, but the page's candidates
//! are scored by its workers, a generation at a time. So [`Search::ask`] replays the search
//! from its start with every score told so far: the search is deterministic (its own seed),
//! and a generation's candidates depend only on the scores of the generations before it. The
//! first generation with a candidate not yet scored is the one to hand out next. A replay is
//! only the distribution's arithmetic, well under a millisecond for a few generations.
//!
//! As in `scatter design`, every candidate of a generation runs the same starts (common random
//! numbers) and each generation new ones; the layout kept is one of the distribution's means,
//! picked on trials of their own, and it is verified on fresh trials the search never used
//! (`docs/design.md`).

use basin::{CmaEs, CostFunction, DenseMatrix, Executor};
use sim::experiment::design::fold;
use std::cell::{Cell, RefCell};
use std::collections::HashMap;
use std::convert::Infallible;

/// A search's fixed inputs: where it starts, its first step size, its candidates a generation
/// and its seed.
#[derive(Clone, Debug, PartialEq)]
pub struct Search {
    /// The start, a point of the unit cube.
    pub start: Vec<f64>,
    /// The first step size, in the cube's units.
    pub sigma: f64,
    /// Candidates a generation (at least 4), besides the mean, which basin scores too.
    pub population: usize,
    /// The search's own seed (its samples; the trials' seeds are the caller's).
    pub seed: u64,
    /// Every score told so far, by generation and the candidate's coordinates' bits.
    scores: HashMap<(usize, Vec<u64>), f64>,
}

/// What the search asks for next.
#[derive(Clone, Debug, PartialEq)]
pub enum Asked {
    /// Score these candidates (points CMA-ES sampled, the last the distribution's mean) on
    /// generation `generation`'s trials.
    Score {
        /// From 0.
        generation: usize,
        /// Their coordinates, in the order to tell their scores.
        candidates: Vec<Vec<f64>>,
    },
    /// Every generation asked for is scored: the means it went through, folded into the cube
    /// (the start, then the mean after each generation).
    Done {
        /// `generations + 1` means.
        means: Vec<Vec<f64>>,
    },
    /// The search could not go on (basin stopped it, or a generation was empty): why.
    Stopped(String),
}

/// The cost basin calls back: a score told, or a stand-in noted as missing.
struct Replay<'a> {
    scores: &'a HashMap<(usize, Vec<u64>), f64>,
    generation: Cell<usize>,
    missing: RefCell<Vec<Vec<f64>>>,
}

impl CostFunction for &Replay<'_> {
    type Param = Vec<f64>;
    type Output = f64;
    type Error = Infallible;

    fn cost(&self, x: &Vec<f64>) -> Result<f64, Infallible> {
        let key = (self.generation.get(), bits(x));
        Ok(self.scores.get(&key).copied().unwrap_or_else(|| {
            self.missing.borrow_mut().push(x.clone());
            0.0
        }))
    }
}

/// A point's coordinates as bits, a key that tells every point apart.
fn bits(x: &[f64]) -> Vec<u64> {
    x.iter().map(|v| v.to_bits()).collect()
}

impl Search {
    /// A search from `start` with nothing scored yet.
    pub fn new(start: Vec<f64>, sigma: f64, population: usize, seed: u64) -> Self {
        Self {
            start,
            sigma,
            population: population.max(4),
            seed,
            scores: HashMap::new(),
        }
    }

    /// Tells the scores of generation `generation`'s `candidates`, in order.
    pub fn tell(&mut self, generation: usize, candidates: &[Vec<f64>], scores: &[f64]) {
        for (x, &s) in candidates.iter().zip(scores) {
            self.scores.insert((generation, bits(x)), s);
        }
    }

    /// What to score next for a search of `generations` generations.
    pub fn ask(&self, generations: usize) -> Asked {
        if self.start.is_empty() {
            return Asked::Stopped("the design has no coordinates to search".into());
        }
        let replay = Replay {
            scores: &self.scores,
            generation: Cell::new(0),
            missing: RefCell::new(Vec::new()),
        };
        let solver =
            CmaEs::<Vec<f64>, DenseMatrix>::new(self.seed, self.sigma).with_lambda(self.population);
        // Generation 0 is sampled and scored as the stepper is made.
        let Ok(mut stepper) =
            Executor::from_start(&replay, solver, self.start.clone()).into_stepper();
        let mut means = vec![fold(&self.start)];
        for generation in 0..=generations {
            if generation > 0 {
                replay.generation.set(generation);
                let Ok(outcome) = stepper.step();
                if let Some(report) = outcome.report() {
                    return Asked::Stopped(format!("{:?}", report.termination));
                }
                // The mean now is the one generation - 1's scores moved it to.
                if let Some(mean) = stepper.solver().mean() {
                    means.push(fold(mean));
                }
            }
            if generation == generations {
                // Only the last mean was wanted from this step: its samples are not scored.
                break;
            }
            let missing = replay.missing.take();
            if !missing.is_empty() {
                return Asked::Score {
                    generation,
                    candidates: missing,
                };
            }
        }
        Asked::Done { means }
    }
}

#[cfg(test)]
mod tests {
    use super::{Asked, Search};

    /// Scores every candidate it is asked for with `cost`, and returns the means.
    fn run(search: &mut Search, generations: usize, cost: impl Fn(&[f64]) -> f64) -> Vec<Vec<f64>> {
        loop {
            match search.ask(generations) {
                Asked::Score {
                    generation,
                    candidates,
                } => {
                    let scores: Vec<f64> = candidates.iter().map(|x| cost(x)).collect();
                    search.tell(generation, &candidates, &scores);
                }
                Asked::Done { means } => return means,
                Asked::Stopped(why) => panic!("stopped: {why}"),
            }
        }
    }

    #[test]
    fn a_replayed_search_asks_for_each_generation_once_and_closes_in_on_a_bowl() {
        let bowl = |x: &[f64]| x.iter().map(|v| (v - 0.7) * (v - 0.7)).sum::<f64>();
        let mut search = Search::new(vec![0.3, 0.3], 0.2, 6, 5);
        let mut asked = Vec::new();
        let means = loop {
            match search.ask(15) {
                Asked::Score {
                    generation,
                    candidates,
                } => {
                    assert_eq!(candidates.len(), 7, "six samples and the mean");
                    asked.push(generation);
                    let scores: Vec<f64> = candidates.iter().map(|x| bowl(x)).collect();
                    search.tell(generation, &candidates, &scores);
                }
                Asked::Done { means } => break means,
                Asked::Stopped(why) => panic!("stopped: {why}"),
            }
        };
        assert_eq!(asked, (0..15).collect::<Vec<_>>());
        assert_eq!(means.len(), 16);
        assert_eq!(means[0], vec![0.3, 0.3]);
        let last = means.last().expect("means");
        assert!(bowl(last) < 0.01 * bowl(&means[0]), "{last:?}");
    }

    #[test]
    fn the_same_scores_give_the_same_search() {
        let cost = |x: &[f64]| (x[0] - 0.2).abs() + (x[1] - 0.9).abs();
        let a = run(&mut Search::new(vec![0.5, 0.5], 0.25, 5, 9), 6, cost);
        let b = run(&mut Search::new(vec![0.5, 0.5], 0.25, 5, 9), 6, cost);
        assert_eq!(a, b);
        let c = run(&mut Search::new(vec![0.5, 0.5], 0.25, 5, 10), 6, cost);
        assert_ne!(a, c, "another seed samples other candidates");
    }
}
