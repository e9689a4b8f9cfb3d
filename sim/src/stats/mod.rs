//! Statistics with no physics in them: deterministic random numbers, quantiles and bootstrap
//! intervals, straight-line fits, and histograms. The lowest layer: it imports nothing else
//! from this crate.

pub mod fit;
pub mod histogram;
pub mod quantile;
pub mod random;

pub use fit::{
    IntervalFit, LineFit, Moments, correlation_interval, fit, least_squares, pearson, t_975,
};
pub use histogram::Histogram;
pub use quantile::{BOOTSTRAP_RESAMPLES, Estimate, bootstrap, bootstrap_quantile, quantile};
pub use random::Stream;
