//! Robots meeting robots, live: a pair trial at a crossing angle, or a crowd on a periodic
//! floor, stepped on the page's thread in real time (a few hundred steps a frame at most),
//! with each robot's head trail. A pair starts its next trial once the last one is done.

use sim::experiment::arena::{ArenaSetup, Edges};
use sim::experiment::pair::PairSetup;
use sim::glam::DVec2;
use sim::physics::{Crowd, SimError};
use sim::{Gait, Robot};

/// The largest simulated time advanced per frame, s, so that a slow frame never stalls.
const MAX_FRAME_ADVANCE: f64 = 0.25;
/// How many head points a trail keeps (a point every gait period's tenth or so).
const TRAIL_POINTS: usize = 600;
/// A trail gains a point each time the head has moved this far, m.
const TRAIL_STEP: f64 = 0.005;
/// The live crowd runs this long before it starts again from its next seed, s.
const CROWD_RUN: f64 = 600.0;

/// What runs live.
pub enum Kind {
    /// A pair trial: its set-up and index.
    Pair {
        /// The calibrated pair.
        setup: Box<PairSetup>,
        /// The trial running.
        index: u64,
    },
    /// A crowd: its arena, and the seed it started from.
    Crowd {
        /// The arena.
        setup: Box<ArenaSetup>,
        /// The run's seed.
        seed: u64,
    },
}

/// The robots running, their trails, and how often they touched.
pub struct LiveRobots {
    kind: Kind,
    crowd: Crowd,
    trails: Vec<Vec<DVec2>>,
    /// Steps in which any two robots touched.
    contact_steps: u64,
}

impl LiveRobots {
    /// A pair of `setup` running trial `index`.
    pub fn pair(setup: PairSetup, index: u64) -> Result<Self, SimError> {
        let crowd = setup.crowd(1, index)?;
        Ok(Self::of(
            Kind::Pair {
                setup: Box::new(setup),
                index,
            },
            crowd,
        ))
    }

    /// `robots` robots on a periodic floor `side` m a side, from `seed`; half of them (the
    /// last placed) of a second kind if `other` gives one (a gait of the crowd's frequency,
    /// and a body of their own if given).
    pub fn crowd(
        physics: sim::PhysicsConfig,
        (robots, side): (usize, f64),
        other: Option<(Gait, Option<Robot>)>,
        seed: u64,
    ) -> Result<Self, SimError> {
        let setup = ArenaSetup::new(physics, robots, (side, Edges::Periodic), CROWD_RUN)?;
        let setup = match other {
            Some(kind) => setup.with_mix(kind, 0.5)?,
            None => setup,
        };
        let crowd = setup.crowd(seed)?;
        Ok(Self::of(
            Kind::Crowd {
                setup: Box::new(setup),
                seed,
            },
            crowd,
        ))
    }

    fn of(kind: Kind, crowd: Crowd) -> Self {
        let trails = (0..crowd.robots()).map(|r| vec![crowd.head(r)]).collect();
        Self {
            kind,
            crowd,
            trails,
            contact_steps: 0,
        }
    }

    /// What runs.
    pub fn kind(&self) -> &Kind {
        &self.kind
    }

    /// The robots.
    pub fn sim(&self) -> &Crowd {
        &self.crowd
    }

    /// Each robot's head trail, on the floor (a crowd's wraps with its robot: a trail breaks
    /// where it jumps across the floor).
    pub fn trails(&self) -> &[Vec<DVec2>] {
        &self.trails
    }

    /// Steps in which any two robots touched.
    pub fn contact_steps(&self) -> u64 {
        self.contact_steps
    }

    /// The floor's side, m, for a crowd.
    pub fn side(&self) -> Option<f64> {
        match &self.kind {
            Kind::Crowd { setup, .. } => Some(setup.side),
            Kind::Pair { .. } => None,
        }
    }

    /// The square of floor to show, its middle and half its side (m): a crowd's floor, or a
    /// pair's map's.
    pub fn floor(&self) -> (DVec2, f64) {
        match &self.kind {
            Kind::Crowd { setup, .. } => (DVec2::ZERO, setup.side / 2.0),
            Kind::Pair { setup, .. } => {
                let grid = setup.grid();
                let half = grid.pixel * grid.nx as f64 / 2.0;
                let tall = grid.pixel * grid.nz as f64 / 2.0;
                (grid.min + DVec2::new(half, tall), half.max(tall))
            }
        }
    }

    /// Advances by `dt` s of wall time (at most a quarter of a second); a pair whose trial is
    /// done starts the next, a crowd past its run starts again from its next seed.
    pub fn advance(&mut self, dt: f64) -> Result<(), SimError> {
        let step = self.crowd.config().integrator.dt;
        let steps = (dt.clamp(0.0, MAX_FRAME_ADVANCE) / step).round() as usize;
        for _ in 0..steps {
            self.crowd.step()?;
            self.contact_steps += u64::from(!self.crowd.meetings().is_empty());
            for (r, trail) in self.trails.iter_mut().enumerate() {
                let head = self.crowd.head(r);
                if trail
                    .last()
                    .is_none_or(|p| (head - *p).length() >= TRAIL_STEP)
                {
                    trail.push(head);
                    if trail.len() > TRAIL_POINTS {
                        trail.remove(0);
                    }
                }
            }
            if self.restart()? {
                break;
            }
        }
        Ok(())
    }

    /// Starts again if the run is done; returns whether it did.
    fn restart(&mut self) -> Result<bool, SimError> {
        let time = self.crowd.time();
        let next = match &mut self.kind {
            Kind::Pair { setup, index } if time >= setup.duration => {
                *index += 1;
                setup.crowd(1, *index)?
            }
            Kind::Crowd { setup, seed } if time >= setup.duration => {
                *seed += 1;
                setup.crowd(*seed)?
            }
            _ => return Ok(false),
        };
        self.trails = (0..next.robots()).map(|r| vec![next.head(r)]).collect();
        self.crowd = next;
        Ok(true)
    }
}
