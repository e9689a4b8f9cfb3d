//! The *Design* window's settings: what the layout is for, how many posts, how big a search,
//! and its seed; what they set up (the space, the beam, the second gait, the diffuser); and
//! their form in a link, `design=steer,target:15,posts:3,generations:6,population:6,trials:8,
//! fresh:60,seed:1`.

use sim::PhysicsConfig;
use sim::experiment::design::{DesignSetup, Family, Region, Space};
use sim::experiment::design_score::Objective;
use sim::glam::DVec2;

/// What a layout is for.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Goal {
    /// Turn the robots to a heading.
    Steer,
    /// Send two gaits (the lab's and one of another amplitude) apart.
    Sort,
    /// Narrow the spread of headings of a beam a diffuser spread.
    Collimate,
    /// Send as many robots as it can through a window of headings.
    Gate,
}

impl Goal {
    /// Every goal, in the order the window offers them.
    pub const ALL: [Self; 4] = [Self::Steer, Self::Sort, Self::Collimate, Self::Gate];

    /// Its region's width and depth by default, cm: 40 by 30 to steer and gate, 60 by 40 to
    /// sort and collimate, where the searches that worked on the command line had room for a
    /// long wall.
    pub fn region(self) -> (f64, f64) {
        match self {
            Self::Steer | Self::Gate => (40.0, 30.0),
            Self::Sort | Self::Collimate => (60.0, 40.0),
        }
    }

    /// Its name in the window and in links.
    pub fn key(self) -> &'static str {
        match self {
            Self::Steer => "steer",
            Self::Sort => "sort",
            Self::Collimate => "collimate",
            Self::Gate => "gate",
        }
    }
}

/// The window's settings.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Settings {
    /// What the layout is for.
    pub goal: Goal,
    /// The heading to steer to, or the gate's middle, degrees (positive toward +x).
    pub target: f64,
    /// The gate's width, degrees.
    pub window: f64,
    /// To sort: the second gait's joint amplitude, rad.
    pub other_amplitude: f64,
    /// The region's width and depth, cm (the robots come from its front, `-z`).
    pub region: (f64, f64),
    /// Posts to lay out.
    pub posts: usize,
    /// Generations of the search.
    pub generations: usize,
    /// Candidates a generation.
    pub population: usize,
    /// Trials a candidate is scored on.
    pub trials: u64,
    /// Fresh trials the layout and each baseline are verified on.
    pub fresh: u64,
    /// Seed of the search and every trial it runs.
    pub seed: u64,
}

impl Default for Settings {
    fn default() -> Self {
        // A gate that a short search makes work: on two cores, about ten seconds natively.
        Self {
            goal: Goal::Gate,
            target: 30.0,
            window: 20.0,
            other_amplitude: 0.45,
            region: Goal::Gate.region(),
            posts: 4,
            generations: 10,
            population: 8,
            trials: 16,
            fresh: 200,
            seed: 1,
        }
    }
}

/// Each decimal setting's link key and range.
const DECIMALS: [(&str, (f64, f64)); 5] = [
    ("target", (-60.0, 60.0)),
    ("window", (5.0, 60.0)),
    ("other", (0.2, 1.2)),
    ("width", WIDTHS),
    ("depth", DEPTHS),
];

/// The region's widths and depths the window offers, cm.
pub const WIDTHS: (f64, f64) = (20.0, 80.0);
/// See [`WIDTHS`].
pub const DEPTHS: (f64, f64) = (10.0, 50.0);

/// The most posts, generations, candidates and trials the window offers: a generation of the
/// most is some thousand trials, a minute or two in a browser.
pub const MOST_POSTS: usize = 6;
/// See [`MOST_POSTS`].
pub const MOST_GENERATIONS: usize = 20;
/// See [`MOST_POSTS`].
pub const MOST_POPULATION: usize = 12;
/// See [`MOST_POSTS`].
pub const MOST_TRIALS: u64 = 32;
/// See [`MOST_POSTS`].
pub const MOST_FRESH: u64 = 300;

impl Settings {
    /// The objective they ask for.
    pub fn objective(self) -> Objective {
        match self.goal {
            Goal::Steer => Objective::Steer {
                target: self.target.to_radians(),
            },
            Goal::Sort => Objective::Sort,
            Goal::Collimate => Objective::Collimate,
            Goal::Gate => Objective::Gate {
                target: self.target.to_radians(),
                width: self.window.to_radians(),
            },
        }
    }

    /// The first step size of the search, a share of the region: a quarter to steer and gate,
    /// a tenth in the wider region where sorting and collimating start from a long wall.
    pub fn sigma(self) -> f64 {
        match self.goal {
            Goal::Steer | Goal::Gate => 0.25,
            Goal::Sort | Goal::Collimate => 0.1,
        }
    }

    /// The design they set up with the lab's `physics` (its posts aside) and `time_cap` (s):
    /// a chain of posts in the region, centred across the robots' path, crossed by a beam as
    /// wide (at most 40 cm to sort, and 12 cm wide behind a diffuser of three posts 20 cm in
    /// front to collimate), posts 3 cm apart at least. Calibrating runs the free runs here.
    pub fn design(&self, physics: &PhysicsConfig, time_cap: f64) -> Result<DesignSetup, String> {
        let (half, depth) = (self.region.0 / 200.0, self.region.1 / 100.0);
        let space = Space {
            family: Family::Chain,
            region: Region {
                min: DVec2::new(-half, 0.0),
                max: DVec2::new(half, depth),
            },
            posts: self.posts,
            radius: sim::POST_RADIUS,
            gap: 0.03,
        };
        let other = (self.goal == Goal::Sort).then_some(sim::Gait {
            amplitude: self.other_amplitude,
            ..physics.gait
        });
        let beam = match self.goal {
            Goal::Collimate => 0.12,
            Goal::Sort => (2.0 * half).min(0.4),
            _ => 2.0 * half,
        };
        let design =
            DesignSetup::new(physics, other, space, beam, time_cap).map_err(|e| e.to_string())?;
        match self.goal {
            Goal::Collimate => design
                .with_diffuser(0.2, 3, 0.057)
                .map_err(|e| e.to_string()),
            _ => Ok(design),
        }
    }

    /// The search's size.
    pub fn size(self) -> crate::live::design::Size {
        crate::live::design::Size {
            generations: self.generations,
            population: self.population,
            trials: self.trials,
            fresh: self.fresh,
            seed: self.seed,
        }
    }

    /// Their link value: the goal, then `key:value` for each setting.
    pub fn to_link(self) -> String {
        format!(
            "{},target:{},window:{},other:{},width:{},depth:{},posts:{},generations:{},\
             population:{},trials:{},fresh:{},seed:{}",
            self.goal.key(),
            self.target,
            self.window,
            self.other_amplitude,
            self.region.0,
            self.region.1,
            self.posts,
            self.generations,
            self.population,
            self.trials,
            self.fresh,
            self.seed
        )
    }

    /// Reads a link value ([`Self::to_link`]'s form; settings left out keep their defaults,
    /// the region the goal's), or says what is wrong with it.
    pub fn from_link(value: &str) -> Result<Self, String> {
        let mut parts = value.split(',');
        let goal = parts.next().unwrap_or_default();
        let goal = Goal::ALL
            .into_iter()
            .find(|g| g.key() == goal)
            .ok_or_else(|| {
                format!(
                    "the design's goal {goal:?} is unknown (known: steer, sort, collimate, gate)"
                )
            })?;
        let mut settings = Self {
            goal,
            region: goal.region(),
            ..Self::default()
        };
        for part in parts {
            let (key, text) = part.split_once(':').unwrap_or((part, ""));
            settings.read(key, text)?;
        }
        Ok(settings)
    }

    /// Reads one `key:value` of a link.
    fn read(&mut self, key: &str, text: &str) -> Result<(), String> {
        if let Some((_, (low, high))) = DECIMALS.iter().find(|(k, _)| *k == key) {
            let value = text
                .parse::<f64>()
                .ok()
                .filter(|v| (*low..=*high).contains(v))
                .ok_or_else(|| {
                    format!(
                        "the design's {key} must be from {low} to {high}; the link has {text:?}"
                    )
                })?;
            match key {
                "target" => self.target = value,
                "window" => self.window = value,
                "width" => self.region.0 = value,
                "depth" => self.region.1 = value,
                _ => self.other_amplitude = value,
            }
            return Ok(());
        }
        let (low, high) = match key {
            "posts" => (1, MOST_POSTS as u64),
            "generations" => (1, MOST_GENERATIONS as u64),
            "population" => (4, MOST_POPULATION as u64),
            "trials" => (2, MOST_TRIALS),
            "fresh" => (10, MOST_FRESH),
            "seed" => (0, u64::from(u32::MAX)),
            _ => {
                return Err(format!(
                    "the design's setting {key:?} is unknown (known: target, window, other, \
                     width, depth, posts, generations, population, trials, fresh, seed)"
                ));
            }
        };
        let value = text
            .parse::<u64>()
            .ok()
            .filter(|v| (low..=high).contains(v))
            .ok_or_else(|| {
                format!(
                    "the design's {key} must be a whole number from {low} to {high}; the link \
                     has {text:?}"
                )
            })?;
        match key {
            "posts" => self.posts = value as usize,
            "generations" => self.generations = value as usize,
            "population" => self.population = value as usize,
            "trials" => self.trials = value,
            "fresh" => self.fresh = value,
            _ => self.seed = value,
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::{Goal, Settings};

    #[test]
    fn settings_round_trip_through_a_link_and_bad_ones_say_why() {
        let settings = Settings {
            goal: Goal::Gate,
            target: -12.5,
            posts: 4,
            seed: 9,
            ..Settings::default()
        };
        assert_eq!(Settings::from_link(&settings.to_link()), Ok(settings));
        assert_eq!(
            Settings::from_link("sort,posts:2").map(|s| (s.goal, s.posts, s.trials, s.region)),
            Ok((Goal::Sort, 2, Settings::default().trials, (60.0, 40.0)))
        );
        assert_eq!(
            Settings::from_link("steer,depth:20").map(|s| s.region),
            Ok((40.0, 20.0))
        );
        for (link, says) in [
            ("lens", "goal \"lens\" is unknown"),
            ("steer,posts:7", "posts must be a whole number from 1 to 6"),
            ("steer,target:90", "target must be from -60 to 60"),
            ("steer,width:100", "width must be from 20 to 80"),
            (
                "steer,population:3",
                "population must be a whole number from 4",
            ),
            ("steer,speed:2", "setting \"speed\" is unknown"),
            ("steer,trials:x", "the link has \"x\""),
        ] {
            let why = Settings::from_link(link).expect_err(link);
            assert!(why.contains(says), "{link}: {why}");
        }
    }
}
