//! The physics options every simulating subcommand shares, and the one check of them: the
//! options become a [`sim::Config`] and [`sim::Config::validate`] judges it, so the command
//! line accepts exactly what a configuration file does.

use anyhow::{Context as _, Result};
use clap::{Args, ValueEnum};
use sim::{Config, Engine, Medium, PhysicsConfig, Placement, PostLayout};
use std::path::PathBuf;

/// A post set-up.
#[derive(Clone, Copy, ValueEnum)]
pub enum Posts {
    /// No posts.
    None,
    /// One post.
    Single,
    /// A row of five.
    Row,
}

/// A ground.
#[derive(Clone, Copy, ValueEnum)]
pub enum Ground {
    /// Passive wheels on a hard floor (the measured law).
    Wheels,
    /// Resistive-force drag in glass beads.
    Granular,
    /// Viscous slender-body drag.
    Viscous,
}

impl Ground {
    /// The ground as the simulation has it.
    pub fn medium(self) -> Medium {
        match self {
            Ground::Wheels => Medium::default(),
            Ground::Granular => Medium::Granular,
            Ground::Viscous => Medium::Viscous {
                reference_speed: sim::world::ground::VISCOUS_REFERENCE_SPEED,
            },
        }
    }

    /// Its name on the command line.
    pub fn name(self) -> &'static str {
        match self {
            Ground::Wheels => "wheels",
            Ground::Granular => "granular",
            Ground::Viscous => "viscous",
        }
    }
}

/// A solver.
#[derive(Clone, Copy, ValueEnum)]
pub enum Solver {
    /// Ideal servos: the shape follows the gait exactly (3 degrees of freedom; the default).
    Ideal,
    /// Compliant servos: the joint angles free, each sprung toward the gait (--stiffness,
    /// --servo-damping, --torque-limit).
    Compliant,
    /// rapier2d: thirteen bodies and twelve stiff servo joints.
    Rapier,
}

/// A body by its name.
pub fn parse_body(name: &str) -> Result<sim::Body, String> {
    sim::Body::from_name(name).ok_or_else(|| {
        let names: Vec<&str> = sim::Body::ALL.iter().map(|b| b.name()).collect();
        format!("no body {name:?}: one of {}", names.join(", "))
    })
}

/// The physics every subcommand shares.
#[derive(Args)]
pub struct PhysicsArgs {
    /// Post set-up.
    #[arg(long, value_enum, default_value = "single")]
    pub posts: Posts,
    /// An obstacle of any shape, in place of the posts (repeat it for several):
    /// `disc:R`, `box:LENGTH,WIDTH[,ANGLE]`, `wall:LENGTH,THICKNESS[,ANGLE]`,
    /// `ellipse:A,B[,ANGLE]` or `polygon:N,R[,ANGLE]`, in cm and degrees, each optionally
    /// `@X,Z` (its centre, cm; the origin by default). ANGLE turns the length from across the
    /// robot's heading (`+x`) toward it.
    #[arg(long, value_parser = crate::obstacle_args::parse)]
    pub obstacle: Vec<sim::world::Obstacle>,
    /// Gap between neighbouring post surfaces in a row, cm.
    #[arg(long, default_value_t = 6.9, allow_negative_numbers = true)]
    pub gap: f64,
    /// Post radius, cm.
    #[arg(long, default_value_t = 2.25, allow_negative_numbers = true)]
    pub radius: f64,
    /// The body: `paper` (the paper's simulation: 5.1 cm segments) or `robot` (the real
    /// robot's own: 5.8 cm segments, 3.7 cm wide, 1.13 kg, commanded 40 degrees, its wheels
    /// 6.25 mm ahead of each segment's middle).
    #[arg(long, value_parser = parse_body, default_value = "paper")]
    pub body: sim::Body,
    /// Joint amplitude zeta_max, rad [default: the body's, 0.605 for the paper's and 0.698
    /// (40 degrees) for the robot's].
    #[arg(long, allow_negative_numbers = true)]
    pub amplitude: Option<f64>,
    /// Undulation frequency, Hz.
    #[arg(long, default_value_t = 0.15, allow_negative_numbers = true)]
    pub frequency: f64,
    /// Waves on the body, k: the joints' phases span 2 pi k from head to tail (0.25 to 4).
    #[arg(long, default_value_t = 1.0, allow_negative_numbers = true)]
    pub waves: f64,
    /// Segments, head and tail included [default: the body's, 13].
    #[arg(long)]
    pub segments: Option<usize>,
    #[command(flatten)]
    pub shape: ShapeArgs,
    #[command(flatten)]
    pub give: GiveArgs,
    /// The ground.
    #[arg(long, value_enum, default_value = "wheels")]
    pub medium: Ground,
    /// Robot-post friction coefficient.
    #[arg(long, default_value_t = 0.0, allow_negative_numbers = true)]
    pub post_friction: f64,
    /// Time step, s.
    #[arg(long, allow_negative_numbers = true)]
    pub dt: Option<f64>,
    /// The solver that steps the robot.
    #[arg(long, value_enum, default_value = "ideal")]
    pub engine: Solver,
    /// The compliant engine's servo stiffness, N m/rad.
    #[arg(long, default_value_t = sim::Servos::PAPER.stiffness, allow_negative_numbers = true)]
    pub stiffness: f64,
    /// The compliant engine's servo damping, N m s/rad.
    #[arg(long, default_value_t = sim::Servos::PAPER.damping, allow_negative_numbers = true)]
    pub servo_damping: f64,
    /// The compliant engine's servo torque limit, N m (default: none).
    #[arg(long, allow_negative_numbers = true)]
    pub torque_limit: Option<f64>,
    /// Let segments that are not neighbours pass through each other (compliant engine).
    #[arg(long)]
    pub no_self_contact: bool,
    /// Longest a trial may run, s [default: 120, or --config's].
    #[arg(long, allow_negative_numbers = true)]
    pub time_cap: Option<f64>,
    /// Read the physics and the time cap from this JSON configuration (the format the app
    /// exports); the options above are then ignored, but for --time-cap.
    #[arg(long)]
    pub config: Option<PathBuf>,
}

/// The body's sizes, each in cm, over those of `--body` (whose density is kept, so the mass
/// follows the size).
#[derive(Args)]
pub struct ShapeArgs {
    /// Interior segment length, joint to joint, cm [default: the body's, 5.1].
    #[arg(long, allow_negative_numbers = true)]
    pub segment_length: Option<f64>,
    /// Body width, cm; the discs at the joints keep their size against it [default: the
    /// body's, 3.2].
    #[arg(long, allow_negative_numbers = true)]
    pub body_width: Option<f64>,
    /// Head length, nose tip to the first joint, cm [default: the body's, 6.0].
    #[arg(long, allow_negative_numbers = true)]
    pub head_length: Option<f64>,
    /// Radius of the round nose, cm; at most half the head's length [default: the body's,
    /// 1.92].
    #[arg(long, allow_negative_numbers = true)]
    pub nose_radius: Option<f64>,
    /// Tail length, last joint to the tail tip, cm [default: the body's, 7.5].
    #[arg(long, allow_negative_numbers = true)]
    pub tail_length: Option<f64>,
    /// Radius of the round tail cap, cm; at most half the tail's length [default: the
    /// body's, 1.8].
    #[arg(long, allow_negative_numbers = true)]
    pub tail_radius: Option<f64>,
}

impl ShapeArgs {
    /// `robot` with the sizes given; the joints' discs keep their size against the width.
    fn apply(&self, robot: &mut sim::Robot) {
        if let Some(cm) = self.body_width {
            robot.set_width(cm / 100.0);
        }
        for (given, field) in [
            (self.segment_length, &mut robot.segment_length),
            (self.head_length, &mut robot.head_length),
            (self.nose_radius, &mut robot.nose_radius),
            (self.tail_length, &mut robot.tail_length),
            (self.tail_radius, &mut robot.tail_radius),
        ] {
            if let Some(cm) = given {
                *field = cm / 100.0;
            }
        }
    }
}

/// Posts that yield: each with a mass, sliding on the floor and held by a tether (default:
/// fixed posts).
#[derive(Args)]
pub struct GiveArgs {
    /// Each post's mass, kg: the posts then yield (slide, or stretch their tether).
    #[arg(long, allow_negative_numbers = true)]
    pub post_mass: Option<f64>,
    /// Coulomb friction between a post that yields and the floor [default: 0].
    #[arg(long, allow_negative_numbers = true)]
    pub floor_friction: Option<f64>,
    /// The spring holding a post that yields to where it stood, N/m [default: 0, none].
    #[arg(long, allow_negative_numbers = true)]
    pub tether_stiffness: Option<f64>,
    /// The tether's damper, N s/m [default: 0, none].
    #[arg(long, allow_negative_numbers = true)]
    pub tether_damping: Option<f64>,
}

impl GiveArgs {
    /// How the posts yield: none without `--post-mass`, which the others need.
    fn give(&self) -> Result<Option<sim::Give>> {
        let Some(mass) = self.post_mass else {
            for (given, option) in [
                (self.floor_friction, "--floor-friction"),
                (self.tether_stiffness, "--tether-stiffness"),
                (self.tether_damping, "--tether-damping"),
            ] {
                if given.is_some() {
                    anyhow::bail!("{option} needs --post-mass: fixed posts do not move");
                }
            }
            return Ok(None);
        };
        Ok(Some(sim::Give {
            mass,
            floor_friction: self.floor_friction.unwrap_or(0.0),
            stiffness: self.tether_stiffness.unwrap_or(0.0),
            damping: self.tether_damping.unwrap_or(0.0),
        }))
    }
}

/// Which option sets the field a [`Config::validate`] message starts with, and its value as
/// given.
fn option_of(args: &PhysicsArgs, run: &Config, message: &str) -> Option<String> {
    let cm = |given: Option<f64>| given.map_or(String::new(), |v| format!("{v} cm"));
    let shape = &args.shape;
    let given = |v: Option<f64>| v.map_or(String::new(), |v| v.to_string());
    let give = &args.give;
    let fields: [(&str, &str, String); 26] = [
        (
            "robot.segment_length",
            "--segment-length",
            cm(shape.segment_length),
        ),
        ("robot.width", "--body-width", cm(shape.body_width)),
        // The joints' discs follow the width.
        ("robot.joint_radius", "--body-width", cm(shape.body_width)),
        (
            "the nose and tail caps",
            "--nose-radius",
            format!(
                "{}, --tail-radius {}",
                cm(shape.nose_radius),
                cm(shape.tail_radius)
            ),
        ),
        ("robot.head_length", "--head-length", cm(shape.head_length)),
        ("robot.nose_radius", "--nose-radius", cm(shape.nose_radius)),
        ("robot.tail_length", "--tail-length", cm(shape.tail_length)),
        ("robot.tail_radius", "--tail-radius", cm(shape.tail_radius)),
        (
            "gait.amplitude",
            "--amplitude",
            format!("{}", run.physics.gait.amplitude),
        ),
        (
            "gait.frequency",
            "--frequency",
            format!("{}", args.frequency),
        ),
        ("gait.waves", "--waves", format!("{}", args.waves)),
        (
            "robot.joints",
            "--segments",
            format!("{}", run.physics.robot.joints + 1),
        ),
        (
            "integrator.dt",
            "--dt",
            args.dt.map_or(String::new(), |dt| dt.to_string()),
        ),
        (
            "post_friction",
            "--post-friction",
            format!("{}", args.post_friction),
        ),
        ("posts.gap", "--gap", format!("{} cm", args.gap)),
        (
            "servos.stiffness",
            "--stiffness",
            format!("{}", args.stiffness),
        ),
        (
            "servos.damping",
            "--servo-damping",
            format!("{}", args.servo_damping),
        ),
        (
            "servos.torque_limit",
            "--torque-limit",
            args.torque_limit.map_or(String::new(), |l| l.to_string()),
        ),
        ("post ", "--radius", format!("{} cm", args.radius)),
        ("give.mass", "--post-mass", given(give.post_mass)),
        (
            "give.floor_friction",
            "--floor-friction",
            given(give.floor_friction),
        ),
        (
            "give.stiffness",
            "--tether-stiffness",
            given(give.tether_stiffness),
        ),
        (
            "give.damping",
            "--tether-damping",
            given(give.tether_damping),
        ),
        (
            "posts that yield",
            "--engine",
            args.engine
                .to_possible_value()
                .map_or(String::new(), |v| v.get_name().to_string()),
        ),
        ("time_cap", "--time-cap", format!("{}", run.time_cap)),
        ("trials", "--trials", format!("{}", run.trials)),
    ];
    fields
        .into_iter()
        .find(|(field, _, _)| message.starts_with(field))
        .map(|(_, option, value)| format!("{option} {value}"))
}

impl PhysicsArgs {
    /// The configuration `--config` names, read and checked, if it names one.
    fn file(&self) -> Result<Option<Config>> {
        let Some(path) = &self.config else {
            return Ok(None);
        };
        let text =
            std::fs::read_to_string(path).with_context(|| format!("reading {}", path.display()))?;
        Ok(Some(
            Config::from_json(&text).with_context(|| format!("reading {}", path.display()))?,
        ))
    }

    /// The time cap, s: `--time-cap`, or else `--config`'s, or else 120 s.
    fn time_cap(&self) -> Result<f64> {
        Ok(match self.time_cap {
            Some(cap) => cap,
            None => self
                .file()?
                .map_or(Config::default().time_cap, |c| c.time_cap),
        })
    }

    /// Refuses `--obstacle` for a subcommand that lays out its own posts.
    pub fn no_obstacles(&self, command: &str) -> Result<()> {
        anyhow::ensure!(
            self.obstacle.is_empty(),
            "--obstacle: scatter {command} lays out its own posts"
        );
        Ok(())
    }

    /// The physics: read from `--config`, or built from the options (not yet checked).
    pub fn physics(&self) -> Result<PhysicsConfig> {
        if let Some(file) = self.file()? {
            return Ok(file.physics);
        }
        let radius = self.radius / 100.0;
        let mut config = PhysicsConfig {
            posts: match self.posts {
                Posts::None => PostLayout::None,
                Posts::Single => PostLayout::Single { radius },
                Posts::Row => PostLayout::Row {
                    count: 5,
                    gap: self.gap / 100.0,
                    radius,
                },
            },
            medium: self.medium.medium(),
            post_friction: self.post_friction,
            give: self.give.give()?,
            ..Default::default()
        };
        if !self.obstacle.is_empty() {
            config.posts = PostLayout::Obstacles {
                obstacles: self.obstacle.clone(),
            };
        }
        config = config.with_body(self.body);
        if let Some(amplitude) = self.amplitude {
            config.gait.amplitude = amplitude;
        }
        config.gait.frequency = self.frequency;
        config.gait.waves = self.waves;
        if let Some(segments) = self.segments {
            // Joints between neighbouring segments; 0 segments is refused as 1 is.
            config.robot.joints = segments.saturating_sub(1);
        }
        self.shape.apply(&mut config.robot);
        if let Some(dt) = self.dt {
            config.integrator.dt = dt;
        }
        config.integrator.engine = match self.engine {
            Solver::Ideal => Engine::Ideal,
            Solver::Compliant => Engine::Compliant,
            Solver::Rapier => Engine::Rapier,
        };
        config.servos = sim::Servos {
            stiffness: self.stiffness,
            damping: self.servo_damping,
            torque_limit: self.torque_limit,
            self_contact: !self.no_self_contact,
        };
        Ok(config)
    }

    /// A run of `trials` trials from `seed`, placed at random or (with `grid`) on an even
    /// grid, with the physics and time cap of these options, checked as [`Self::config`].
    pub fn run(&self, grid: bool, trials: u64, seed: u64) -> Result<Config> {
        self.config(Config {
            placement: if grid {
                Placement::Grid
            } else {
                Placement::Random
            },
            trials,
            seed,
            ..Config::default()
        })
    }

    /// `run` (its placement, trials and seed) with the physics and time cap of these
    /// options, checked as a configuration file is. A refusal names the option at fault.
    /// (Physics read from `--config` was checked as the file was read, so then only
    /// `--time-cap` and the trials can be at fault.)
    pub fn config(&self, run: Config) -> Result<Config> {
        let config = Config {
            physics: self.physics()?,
            time_cap: self.time_cap()?,
            ..run
        };
        check(&config).map_err(|err| match option_of(self, &config, &err.to_string()) {
            Some(option) => err.context(option),
            None => err,
        })?;
        Ok(config)
    }
}

/// [`Config::validate`], as an error for the command line.
pub fn check(config: &Config) -> Result<()> {
    Ok(config.validate()?)
}

/// A sweep over the compliant engine's servos: every stiffness with every torque limit. Empty
/// (neither option): no servo axis, the base engine.
#[derive(Args)]
pub struct ServoAxis {
    /// Servo stiffnesses, N m/rad: each point runs on the compliant engine at each (default:
    /// --stiffness, if --torque-limits is given; otherwise the base engine, no servo axis).
    #[arg(long, value_delimiter = ',', allow_hyphen_values = true)]
    pub stiffnesses: Vec<f64>,
    /// Servo torque limits, N m, or `none`: each point runs on the compliant engine at each
    /// (default: --torque-limit, if --stiffnesses is given).
    #[arg(long, value_delimiter = ',', allow_hyphen_values = true, value_parser = parse_limit)]
    pub torque_limits: Vec<Limit>,
}

/// A torque limit as given: N m, or none.
#[derive(Clone, Copy, Debug)]
pub struct Limit(pub Option<f64>);

fn parse_limit(text: &str) -> Result<Limit, String> {
    if text.eq_ignore_ascii_case("none") {
        return Ok(Limit(None));
    }
    text.parse::<f64>()
        .map(|l| Limit(Some(l)))
        .map_err(|_| format!("a torque limit is a number of N m or none, got {text:?}"))
}

/// A servo setting's torque limit as its files and CSV columns write it: N m, or `none`.
pub fn limit_text(servos: &sim::Servos) -> String {
    servos.torque_limit.map_or("none".into(), |l| l.to_string())
}

/// A servo setting in a file or folder name: `k0.5_limitnone`.
pub fn setting_name(servos: &sim::Servos) -> String {
    format!("k{}_limit{}", servos.stiffness, limit_text(servos))
}

/// A servo setting's torque limit for a label: `limit 0.05 N m` or `no limit`.
pub fn limit_label(servos: &sim::Servos) -> String {
    servos
        .torque_limit
        .map_or("no limit".into(), |l| format!("limit {l} N m"))
}

/// What a point's servos are, for labels: `k 0.5 N m/rad, limit 0.05 N m`.
pub fn servo_label(servos: &sim::Servos) -> String {
    format!("k {} N m/rad, {}", servos.stiffness, limit_label(servos))
}

impl ServoAxis {
    /// The settings: `[None]` without the axis; otherwise every stiffness with every limit, the
    /// rest of `base`.
    pub fn settings(&self, base: &sim::Servos) -> Vec<Option<sim::Servos>> {
        if self.stiffnesses.is_empty() && self.torque_limits.is_empty() {
            return vec![None];
        }
        let stiffnesses = if self.stiffnesses.is_empty() {
            vec![base.stiffness]
        } else {
            self.stiffnesses.clone()
        };
        let limits: Vec<Option<f64>> = if self.torque_limits.is_empty() {
            vec![base.torque_limit]
        } else {
            self.torque_limits.iter().map(|l| l.0).collect()
        };
        let mut axis = Vec::new();
        for &stiffness in &stiffnesses {
            for &torque_limit in &limits {
                let setting = Some(sim::Servos {
                    stiffness,
                    torque_limit,
                    ..*base
                });
                // A setting given twice runs once: its files and points would collide.
                if !axis.contains(&setting) {
                    axis.push(setting);
                }
            }
        }
        axis
    }
}
