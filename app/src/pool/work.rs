//! What a job's trials are ([`Work`]): an ensemble's [`Plan`], a field of posts
//! ([`FieldWork`]), two robots meeting ([`PairWork`]) or a round of a design search
//! ([`DesignWork`]); whether they can run ([`check_plan`], [`Work::check`]); and what one trial
//! of each gives back ([`Trial`]).

use serde::{Deserialize, Serialize};
use sim::experiment::design::{DesignSetup, MOST_DESIGN_POSTS};
use sim::experiment::ensemble::{MapGrid, Summary};
use sim::experiment::pair::{PHASES, PairRecord, PairSetup};
use sim::experiment::trial::Failure;
use sim::experiment::{FieldOutcome, FieldRecord, FieldSetup};
use sim::world::Post;
use sim::{Placement, Plan};
use std::sync::Arc;

/// The trials of a field of posts: its calibrated set-up, the seed that places the heads, and
/// how many there are (indices `0..trials`).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct FieldWork {
    /// The field's calibration, extents and start box.
    pub setup: FieldSetup,
    /// The placement seed.
    pub seed: u64,
    /// How many trials.
    pub trials: u64,
}

impl FieldWork {
    /// Whether it can run, or why not: its physics, size and seed are ones a config may have
    /// ([`sim::Config::validate`]), and it counts at least one undulation as trapped.
    pub fn check(&self) -> Result<(), String> {
        if self.setup.trap_cycles < 1 {
            return Err("its field counts no undulations as trapped".into());
        }
        let s = &self.setup.setup;
        let config = sim::Config {
            physics: s.physics.clone(),
            trials: self.trials,
            seed: self.seed,
            time_cap: s.time_cap,
            ..sim::Config::default()
        };
        config.validate().map_err(|e| e.to_string())
    }

    /// Runs trial `index` to its end.
    pub fn run(&self, index: u64) -> FieldRecord {
        self.setup.run(index, self.setup.place(self.seed, index))
    }
}

/// The trials of a pair ensemble: two robots meeting at the set-up's crossing angle, the
/// seed that places them, and how many trials there are (indices `0..trials`).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct PairWork {
    /// The calibrated pair, shared by every task of the job (so that the free runs its trials
    /// keep are made once, not once a task).
    pub setup: Arc<PairSetup>,
    /// The placement seed.
    pub seed: u64,
    /// How many trials.
    pub trials: u64,
}

impl PairWork {
    /// Whether it can run, or why not: its physics, size and seed are ones a config may have,
    /// its crossing angle is one a pair may meet at, and it has a start at every gait phase.
    pub fn check(&self) -> Result<(), String> {
        self.setup
            .turned(self.setup.beta)
            .map_err(|e| e.to_string())?;
        let other = self.setup.other.as_ref().map(|o| o.phases.len());
        for phases in std::iter::once(self.setup.phases.len()).chain(other) {
            if phases != PHASES {
                return Err(format!(
                    "its pair has starts at {phases} gait phases, not {PHASES}"
                ));
            }
        }
        let config = sim::Config {
            physics: self.setup.physics.clone(),
            trials: self.trials,
            seed: self.seed,
            ..sim::Config::default()
        };
        config.validate().map_err(|e| e.to_string())
    }

    /// Runs trial `index` to its end: its record and the pixels of the pair's map its heads
    /// crossed, or why it stopped.
    pub fn run(&self, index: u64) -> Trial {
        match self.setup.run(self.seed, index) {
            Ok(mut record) => Trial::Pair {
                pixels: std::mem::take(&mut record.pixels),
                record: Ok(Box::new(record)),
            },
            Err(why) => Trial::Pair {
                record: Err(why.to_string()),
                pixels: Vec::new(),
            },
        }
    }
}

/// The trials of a round of a design search: every layout's trials through the design's beam,
/// each gait's, from one seed (trial `i` of every layout and gait from the same start). Trial
/// `index` is layout `index / (gaits * trials)`, then gait, then trial.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct DesignWork {
    /// The design: its space, beam, diffuser and calibrated gaits (shared, so that every
    /// trial of the job reads one free run).
    pub design: Arc<DesignSetup>,
    /// The layouts, each its posts in the region (the diffuser is added).
    pub layouts: Vec<Vec<Post>>,
    /// The placement seed.
    pub seed: u64,
    /// Trials a layout and gait.
    pub trials: u64,
}

impl DesignWork {
    /// How many trials in all.
    pub fn count(&self) -> u64 {
        self.layouts.len() as u64 * self.design.gaits() as u64 * self.trials
    }

    /// Trial `index`'s layout, gait and trial of that layout and gait.
    pub fn locate(&self, index: u64) -> (usize, usize, u64) {
        let trials = self.trials.max(1);
        let per_layout = self.design.gaits() as u64 * trials;
        let rest = index % per_layout;
        (
            (index / per_layout) as usize,
            (rest / trials) as usize,
            rest % trials,
        )
    }

    /// The plan that layout `layout`'s trials on gait `gait` come from.
    pub fn plan(&self, layout: usize, gait: usize) -> Plan {
        let posts = &self.layouts[layout];
        let setup = self.design.setup(gait, posts);
        Plan::new(setup, Placement::Random, self.seed, self.trials)
    }

    /// Whether it can run, or why not: it has layouts of at most [`MOST_DESIGN_POSTS`] posts
    /// with the diffuser, and its plans are ones a config may have.
    pub fn check(&self) -> Result<(), String> {
        if self.layouts.is_empty() {
            return Err("its design round has no layouts".into());
        }
        let most = self.layouts.iter().map(Vec::len).max().unwrap_or(0);
        if most + self.design.diffuser.len() > MOST_DESIGN_POSTS {
            return Err(format!(
                "a layout of its design round has more than {MOST_DESIGN_POSTS} posts"
            ));
        }
        (0..self.design.gaits()).try_for_each(|k| check_plan(&self.plan(0, k)))
    }

    /// Runs trial `index` to its end.
    pub fn run(&self, index: u64) -> Trial {
        let (layout, gait, i) = self.locate(index);
        ensemble_trial(&self.plan(layout, gait), i)
    }
}

/// Runs trial `index` of `plan`: its summary and the map pixels its head crossed.
fn ensemble_trial(plan: &Plan, index: u64) -> Trial {
    let record = plan.run(index);
    Trial::Ensemble {
        pixels: MapGrid::default().pixels_crossed(&record.path),
        summary: Summary::of(&record),
    }
}

/// What a job runs.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Work {
    /// An ensemble at one post, a row or custom posts: its plan.
    Ensemble(Plan),
    /// A field of posts.
    Field(FieldWork),
    /// Two robots meeting.
    Pair(PairWork),
    /// A round of a design search.
    Design(DesignWork),
}

/// What one trial gave back.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
#[allow(
    clippy::large_enum_variant,
    reason = "one is made, sent and taken apart per trial; on wasm32 the summary outweighs the \
              boxed record"
)]
pub enum Trial {
    /// An ensemble's trial: its summary, and the pixels of the default [`MapGrid`] its head
    /// crossed.
    Ensemble {
        /// The trial's summary.
        summary: Summary,
        /// The map's pixels its head crossed.
        pixels: Vec<u32>,
    },
    /// A field trial's record, with its head path (for the field's own map).
    Field(Box<FieldRecord>),
    /// A pair trial's record, or why it stopped, and the pixels of the pair's map
    /// ([`sim::experiment::pair::map_grid`]) either head crossed (the record does not carry
    /// them across).
    Pair {
        /// The record, or why the trial stopped.
        record: Result<Box<PairRecord>, String>,
        /// The map's pixels its heads crossed.
        pixels: Vec<u32>,
    },
}

impl Work {
    /// The indices of the trials it runs, in order.
    pub fn indices(&self) -> Box<dyn Iterator<Item = u64> + '_> {
        match self {
            Self::Ensemble(plan) => Box::new(plan.indices()),
            Self::Field(field) => Box::new(0..field.trials),
            Self::Pair(pair) => Box::new(0..pair.trials),
            Self::Design(design) => Box::new(0..design.count()),
        }
    }

    /// The placement seed.
    pub fn seed(&self) -> u64 {
        match self {
            Self::Ensemble(plan) => plan.seed,
            Self::Field(field) => field.seed,
            Self::Pair(pair) => pair.seed,
            Self::Design(design) => design.seed,
        }
    }

    /// Whether it can run, or why not: an ensemble's plan is one a config may have
    /// ([`check_plan`]), and so is a field's ([`FieldWork::check`]) and a pair's
    /// ([`PairWork::check`]).
    pub fn check(&self) -> Result<(), String> {
        match self {
            Self::Ensemble(plan) => check_plan(plan),
            Self::Field(field) => field.check(),
            Self::Pair(pair) => pair.check(),
            Self::Design(design) => design.check(),
        }
    }

    /// Whether trial `index` is one of its trials, or why not.
    pub fn check_index(&self, index: u64) -> Result<(), String> {
        match self {
            Self::Ensemble(plan) => check_index(plan, index),
            Self::Field(field) if index < field.trials => Ok(()),
            Self::Field(field) => Err(format!(
                "trial {index} is not one of its field's {}",
                field.trials
            )),
            Self::Pair(pair) if index < pair.trials => Ok(()),
            Self::Pair(pair) => Err(format!(
                "trial {index} is not one of its pair ensemble's {}",
                pair.trials
            )),
            Self::Design(design) if index < design.count() => Ok(()),
            Self::Design(design) => Err(format!(
                "trial {index} is not one of its design round's {}",
                design.count()
            )),
        }
    }

    /// Runs trial `index` to its end.
    pub fn run(&self, index: u64) -> Trial {
        match self {
            Self::Ensemble(plan) => ensemble_trial(plan, index),
            Self::Field(field) => Trial::Field(Box::new(field.run(index))),
            Self::Pair(pair) => pair.run(index),
            Self::Design(design) => design.run(index),
        }
    }

    /// Trial `index` as failed, `failure` saying why (it stopped on an internal error).
    pub fn failed(&self, index: u64, failure: Failure) -> Trial {
        let why = match &failure {
            Failure::Panicked(why) | Failure::BlewUp(why) => {
                format!("{} ({why})", failure.in_words())
            }
            _ => failure.in_words().to_owned(),
        };
        match self {
            Self::Ensemble(plan) => Trial::Ensemble {
                summary: Summary::failed(index, plan.start(index), failure),
                pixels: Vec::new(),
            },
            Self::Field(field) => {
                // Built here, not by starting the trial again: that may be what failed.
                let start = field.setup.place(field.seed, index);
                Trial::Field(Box::new(FieldRecord::empty(
                    index,
                    start,
                    FieldOutcome::BlewUp(why),
                )))
            }
            Self::Pair(_) => Trial::Pair {
                record: Err(why),
                pixels: Vec::new(),
            },
            Self::Design(design) => {
                let (layout, gait, i) = design.locate(index);
                Trial::Ensemble {
                    summary: Summary::failed(i, design.plan(layout, gait).start(i), failure),
                    pixels: Vec::new(),
                }
            }
        }
    }
}

/// Whether `plan` can run, or why not: its set-up, placement and size are ones a config may
/// have ([`sim::Config::validate`]), and its shard is one.
pub fn check_plan(plan: &Plan) -> Result<(), String> {
    let config = sim::Config {
        physics: plan.setup.physics.clone(),
        placement: plan.placement,
        trials: plan.trials,
        seed: plan.seed,
        time_cap: plan.setup.time_cap,
        ..sim::Config::default()
    };
    config.validate().map_err(|e| e.to_string())?;
    let sim::Shard { index, count } = plan.shard;
    if index >= count {
        return Err(format!("its shard {index}/{count} is not one"));
    }
    Ok(())
}

/// Whether trial `index` is one of `plan`'s, or why not.
pub fn check_index(plan: &Plan, index: u64) -> Result<(), String> {
    if index >= plan.trials || !plan.shard.holds(index) {
        let sim::Shard {
            index: shard,
            count,
        } = plan.shard;
        return Err(format!(
            "trial {index} is not one of its plan's {} (shard {shard}/{count})",
            plan.trials
        ));
    }
    Ok(())
}
