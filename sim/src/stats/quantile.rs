//! Quantiles, and bootstrap 95 % intervals on them.

use super::random::Stream;
use serde::{Deserialize, Serialize};

/// A value with its 95 % confidence interval: from the bootstrap ([`bootstrap`],
/// [`bootstrap_quantile`]), or for a fraction the Wilson score interval ([`Estimate::wilson`]).
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct Estimate {
    /// The estimate on the full sample.
    pub value: f64,
    /// Lower end of the interval (the bootstrap distribution's 2.5th percentile).
    pub low: f64,
    /// Upper end of the interval (the bootstrap distribution's 97.5th percentile).
    pub high: f64,
}

impl Estimate {
    /// The fraction `k` of `n`, with the Wilson score interval at 95 % (`NaN` in 0 to 1 when
    /// `n` is 0).
    pub fn wilson(k: usize, n: usize) -> Self {
        if n == 0 {
            return Self {
                value: f64::NAN,
                low: 0.0,
                high: 1.0,
            };
        }
        let (k, n, z) = (k as f64, n as f64, 1.96);
        let p = k / n;
        let centre = (p + z * z / (2.0 * n)) / (1.0 + z * z / n);
        let half = z * (p * (1.0 - p) / n + z * z / (4.0 * n * n)).sqrt() / (1.0 + z * z / n);
        Self {
            value: p,
            low: (centre - half).max(0.0),
            high: (centre + half).min(1.0),
        }
    }
}

/// Resamples drawn for every bootstrap interval.
pub const BOOTSTRAP_RESAMPLES: usize = 1000;

/// The `q`-th quantile (0 to 1) of sorted `values`, linearly interpolated.
pub fn quantile(sorted: &[f64], q: f64) -> f64 {
    if sorted.is_empty() {
        return f64::NAN;
    }
    let h = (sorted.len() - 1) as f64 * q.clamp(0.0, 1.0);
    let (i, w) = (h.floor() as usize, h - h.floor());
    if i + 1 < sorted.len() {
        sorted[i] * (1.0 - w) + sorted[i + 1] * w
    } else {
        sorted[i]
    }
}

/// The `q` quantile of `values` with a bootstrap 95 % interval.
pub fn bootstrap_quantile(values: &[f64], q: f64, stream: &mut Stream) -> Option<Estimate> {
    if values.len() < 2 {
        return None;
    }
    let mut sorted = values.to_vec();
    sorted.sort_by(f64::total_cmp);
    let value = quantile(&sorted, q);
    let mut estimates: Vec<f64> = (0..BOOTSTRAP_RESAMPLES)
        .map(|_| {
            let mut resample: Vec<f64> = (0..values.len())
                .map(|_| values[(stream.uniform() * values.len() as f64) as usize % values.len()])
                .collect();
            resample.sort_by(f64::total_cmp);
            quantile(&resample, q)
        })
        .collect();
    estimates.sort_by(f64::total_cmp);
    Some(Estimate {
        value,
        low: quantile(&estimates, 0.025),
        high: quantile(&estimates, 0.975),
    })
}

/// Any statistic of `items` with a bootstrap 95 % interval: `statistic` is computed on the
/// full sample and on [`BOOTSTRAP_RESAMPLES`] resamples drawn with replacement (indices into
/// `items`); resamples where it is undefined (`None` or not finite) are left out.
pub fn bootstrap<T>(
    items: &[T],
    stream: &mut Stream,
    statistic: impl Fn(&mut dyn Iterator<Item = &T>) -> Option<f64>,
) -> Option<Estimate> {
    if items.len() < 2 {
        return None;
    }
    let value = statistic(&mut items.iter()).filter(|v| v.is_finite())?;
    let n = items.len();
    let mut picks = vec![0usize; n];
    let mut estimates: Vec<f64> = (0..BOOTSTRAP_RESAMPLES)
        .filter_map(|_| {
            for pick in picks.iter_mut() {
                *pick = (stream.uniform() * n as f64) as usize % n;
            }
            statistic(&mut picks.iter().map(|&i| &items[i])).filter(|v| v.is_finite())
        })
        .collect();
    if estimates.is_empty() {
        return None;
    }
    estimates.sort_by(f64::total_cmp);
    Some(Estimate {
        value,
        low: quantile(&estimates, 0.025),
        high: quantile(&estimates, 0.975),
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn quantiles_on_a_known_sample() {
        let values: Vec<f64> = (0..=100).map(f64::from).collect();
        assert_eq!(quantile(&values, 0.7), 70.0);
        let mut stream = Stream::new(1);
        let Some(e) = bootstrap_quantile(&values, 0.7, &mut stream) else {
            panic!("enough values");
        };
        assert!(
            e.low < 70.0 && e.high > 70.0 && e.high - e.low < 20.0,
            "{e:?}"
        );
    }

    #[test]
    fn the_bootstrap_of_a_mean_brackets_it() {
        let values: Vec<f64> = (0..200).map(|i| f64::from(i % 10)).collect();
        let mean = |it: &mut dyn Iterator<Item = &f64>| {
            let (sum, n) = it.fold((0.0, 0usize), |(s, n), v| (s + v, n + 1));
            Some(sum / n as f64)
        };
        let Some(e) = bootstrap(&values, &mut Stream::new(3), mean) else {
            panic!("enough values");
        };
        // The mean is 4.5 and its standard error 2.87 / sqrt(200) = 0.20.
        assert_eq!(e.value, 4.5);
        assert!(e.low < 4.5 && e.high > 4.5, "{e:?}");
        assert!((e.high - e.low - 4.0 * 0.203).abs() < 0.15, "{e:?}");
    }
}
