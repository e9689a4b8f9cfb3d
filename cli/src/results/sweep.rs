//! What a sweep holds once run: its results as `sweep.json` has them, the trials its figures
//! count, the groups of points its figures draw (one amplitude, frequency and servo setting
//! each), and what the figures share.

use crate::physics_args::servo_label;
use sim::Servos;
use sim::experiment::sweep::{InverseGapFit, Population, SweepPoint};
use sim::stats::{Estimate, IntervalFit};

/// The sweep's results, as written to `sweep.json`.
#[derive(serde::Serialize, serde::Deserialize)]
pub struct Results {
    /// `scatter.sweep/1`.
    pub schema: String,
    /// Trials per point.
    pub trials_per_point: u64,
    /// The robot's segment length `l`, m.
    pub segment_length: f64,
    /// Seed.
    pub seed: u64,
    /// One per ensemble.
    pub points: Vec<SweepPoint>,
    /// One fit of theta_70 = (180/pi) D/d per (amplitude, frequency), on the base engine.
    pub inverse_gap_fits: Vec<(f64, f64, Option<InverseGapFit>)>,
    /// The same per (servos, amplitude, frequency), for a sweep over the servos.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub servo_fits: Vec<(Servos, f64, f64, Option<InverseGapFit>)>,
    /// D against 2 l sin(zeta_max), over amplitudes (at the first frequency).
    pub d_against_sweep: Option<IntervalFit>,
    /// theta_70 / zeta_max against omega tau_max,70 over every point with head contacts.
    pub collapse: Option<IntervalFit>,
    /// The trials theta_70 against the gap, and its fits, are taken over.
    #[serde(default)]
    pub theta_population: Population,
    /// The trials the collapse's theta_70 is taken over (its tau_max,70 is always over head
    /// trials). A `sweep.json` written before this was a choice used all trials.
    #[serde(default)]
    pub collapse_population: Population,
}

/// The populations a sweep's figures use.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Populations {
    /// For theta_70 against the gap and its fits.
    pub theta: Population,
    /// For the collapse's theta_70.
    pub collapse: Population,
}

/// The points of one amplitude, frequency and servo setting, and their fit against the gap.
pub struct Group {
    /// `zeta_max`, rad.
    pub amplitude: f64,
    /// `f`, Hz.
    pub frequency: f64,
    /// The compliant engine's servos, on a sweep over them.
    pub servos: Option<Servos>,
    /// theta_70 = (180/pi) D/d over the group's gaps.
    pub fit: Option<InverseGapFit>,
}

impl Group {
    /// Whether `p` is one of the group's points.
    pub fn holds(&self, p: &SweepPoint) -> bool {
        (p.amplitude, p.frequency, p.servos) == (self.amplitude, self.frequency, self.servos)
    }

    /// The group, for a legend.
    pub fn label(&self) -> String {
        let servos = self
            .servos
            .map_or(String::new(), |s| format!(", {}", servo_label(&s)));
        format!(
            "zeta_max {} rad, f {} Hz{servos}",
            self.amplitude, self.frequency
        )
    }
}

/// Colours for successive amplitudes or frequencies.
pub const COLOURS: [&str; 6] = sim::io::palette::okabe_ito::SERIES_HEX;

pub fn degrees(e: &Estimate) -> (f64, f64, f64) {
    (
        e.value.to_degrees(),
        e.low.to_degrees(),
        e.high.to_degrees(),
    )
}
