//! What `scatter field` holds once run: each density's results, and the whole output of one
//! servo setting (`field.json`).

use sim::experiment::{FieldSetup, FieldStatistics, SinglePostScattering};
use sim::{Estimate, PostLayout, Servos};

/// A kind of field.
#[derive(Clone, Copy, clap::ValueEnum, serde::Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Kind {
    /// A square lattice, its rows across the heading.
    Square,
    /// A triangular (hexagonal) lattice.
    Triangular,
    /// A random field (random sequential adsorption).
    Random,
}

/// One density's results.
#[derive(serde::Serialize)]
pub struct Point {
    pub area_fraction: f64,
    pub density_per_m2: f64,
    pub posts: usize,
    pub layout: PostLayout,
    pub prediction: Estimate,
    /// Over every field's trials together.
    pub statistics: FieldStatistics,
    /// With several fields (`--fields`), each field's own results.
    #[serde(skip_serializing_if = "Vec::is_empty")]
    pub fields: Vec<Realisation>,
    /// With several fields, their spread over fields.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub over_fields: Option<OverFields>,
}

/// The whole output of one servo setting.
#[derive(serde::Serialize)]
pub struct Output {
    pub schema: &'static str,
    /// The compliant engine's servos, on a sweep over them.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub servos: Option<Servos>,
    pub kind: Kind,
    pub width_m: f64,
    pub depth_m: f64,
    pub trials_per_density: u64,
    pub seed: u64,
    pub single_post: SinglePostScattering,
    pub points: Vec<Point>,
}

/// One random field of a density run over several (`--fields`): its layout's seed and size,
/// and what its own trials measured.
#[derive(Clone, Debug, serde::Serialize)]
pub struct Realisation {
    /// The random field's seed.
    pub field_seed: u64,
    pub posts: usize,
    pub area_fraction: f64,
    pub density_per_m2: f64,
    /// The dilute prediction at this field's density.
    pub prediction: Estimate,
    pub statistics: FieldStatistics,
}

impl Realisation {
    /// The realisation of `layout` on `setup`, with its trials' `statistics`.
    pub fn of(
        layout: &PostLayout,
        setup: &FieldSetup,
        statistics: FieldStatistics,
        single: &SinglePostScattering,
    ) -> Self {
        Self {
            field_seed: match layout {
                PostLayout::Random(field) => field.seed,
                _ => 0,
            },
            posts: layout.posts().len(),
            area_fraction: setup.area_fraction,
            density_per_m2: setup.density,
            prediction: single.spread_rate(setup.density),
            statistics,
        }
    }

    /// The simulated spread per metre over the predicted, if measured.
    pub fn ratio(&self) -> Option<f64> {
        let rate = self.statistics.spread_rate?.value;
        (self.prediction.value > 0.0).then(|| rate / self.prediction.value)
    }
}

/// A density's spread per metre over its fields: the mean of the fields' values with its
/// 95 % interval from Student's t over fields (the field-to-field scatter, where each field's
/// own interval is over its trials).
#[derive(Clone, Debug, serde::Serialize)]
pub struct OverFields {
    /// Fields with a measured spread.
    pub fields: usize,
    /// Their spread per metre, rad^2/m.
    pub spread_rate: Estimate,
    /// Their simulated over predicted spread (each against its own field's prediction).
    pub ratio: Estimate,
}

impl OverFields {
    /// Over `fields`, if two or more measured a spread.
    pub fn of(fields: &[Realisation]) -> Option<Self> {
        let rates: Vec<f64> = fields
            .iter()
            .filter_map(|f| Some(f.statistics.spread_rate?.value))
            .collect();
        let ratios: Vec<f64> = fields.iter().filter_map(Realisation::ratio).collect();
        Some(Self {
            fields: rates.len(),
            spread_rate: mean_interval(&rates)?,
            ratio: mean_interval(&ratios)?,
        })
    }
}

/// The mean of `values` with its 95 % t interval; `None` under two values.
fn mean_interval(values: &[f64]) -> Option<Estimate> {
    let n = values.len();
    if n < 2 {
        return None;
    }
    let mean = values.iter().sum::<f64>() / n as f64;
    let variance = values.iter().map(|v| (v - mean).powi(2)).sum::<f64>() / (n - 1) as f64;
    let half = sim::stats::t_975(n - 1) * (variance / n as f64).sqrt();
    Some(Estimate {
        value: mean,
        low: mean - half,
        high: mean + half,
    })
}
