//! Straight-line fits: one least-squares routine ([`Moments`]) under the plain fit, the
//! correlation and the fit with intervals on its coefficients.

use serde::{Deserialize, Serialize};

/// The sums a straight-line fit needs, over paired values.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Moments {
    /// Points.
    pub n: usize,
    /// Mean of `x`.
    pub mx: f64,
    /// Mean of `y`.
    pub my: f64,
    /// Sum of squared deviations of `x`.
    pub sxx: f64,
    /// Sum of squared deviations of `y`.
    pub syy: f64,
    /// Sum of products of the deviations.
    pub sxy: f64,
}

impl Moments {
    /// The moments of paired values; `None` for fewer than two points or unpaired lengths.
    pub fn of(xs: &[f64], ys: &[f64]) -> Option<Self> {
        let n = xs.len();
        if n < 2 || ys.len() != n {
            return None;
        }
        let (mx, my) = (
            xs.iter().sum::<f64>() / n as f64,
            ys.iter().sum::<f64>() / n as f64,
        );
        Some(Self {
            n,
            mx,
            my,
            sxx: xs.iter().map(|x| (x - mx).powi(2)).sum(),
            syy: ys.iter().map(|y| (y - my).powi(2)).sum(),
            sxy: xs.iter().zip(ys).map(|(x, y)| (x - mx) * (y - my)).sum(),
        })
    }

    /// The least-squares line `y = intercept + slope x`, as `(intercept, slope)`; `None` when
    /// `x` has no spread.
    pub fn line(&self) -> Option<(f64, f64)> {
        (self.sxx > 0.0).then(|| {
            let slope = self.sxy / self.sxx;
            (self.my - slope * self.mx, slope)
        })
    }
}

/// The least-squares line `y = intercept + slope x` through paired values, as
/// `(intercept, slope)`; `None` for fewer than two points or no spread in `x`.
pub fn least_squares(xs: &[f64], ys: &[f64]) -> Option<(f64, f64)> {
    Moments::of(xs, ys)?.line()
}

/// A straight-line fit `y = intercept + slope x`.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct LineFit {
    /// Intercept.
    pub intercept: f64,
    /// Slope.
    pub slope: f64,
    /// Pearson correlation of `x` and `y`.
    pub r: f64,
    /// Points fitted.
    pub n: usize,
}

/// Pearson correlation of paired values.
pub fn pearson(xs: &[f64], ys: &[f64]) -> Option<f64> {
    fit(xs, ys).map(|f| f.r)
}

/// Least-squares line through paired values, with their correlation; needs three or more
/// points and some spread in both.
pub fn fit(xs: &[f64], ys: &[f64]) -> Option<LineFit> {
    if xs.len() < 3 {
        return None;
    }
    let m = Moments::of(xs, ys)?;
    if m.syy <= 0.0 {
        return None;
    }
    let (intercept, slope) = m.line()?;
    Some(LineFit {
        intercept,
        slope,
        r: m.sxy / (m.sxx * m.syy).sqrt(),
        n: m.n,
    })
}

/// The two-sided 97.5 % quantile of Student's t with `df` degrees of freedom.
pub fn t_975(df: usize) -> f64 {
    const TABLE: [f64; 30] = [
        12.706, 4.303, 3.182, 2.776, 2.571, 2.447, 2.365, 2.306, 2.262, 2.228, 2.201, 2.179, 2.160,
        2.145, 2.131, 2.120, 2.110, 2.101, 2.093, 2.086, 2.080, 2.074, 2.069, 2.064, 2.060, 2.056,
        2.052, 2.048, 2.045, 2.042,
    ];
    match df {
        0 => f64::INFINITY,
        1..=30 => TABLE[df - 1],
        _ => 1.96 + 2.4 / df as f64,
    }
}

/// The 95 % interval of a Pearson correlation `r` over `n` pairs, by Fisher's transform
/// (`atanh r` is near normal with standard error `1 / sqrt(n - 3)`); `None` under four pairs.
pub fn correlation_interval(r: f64, n: usize) -> Option<(f64, f64)> {
    if n < 4 || !r.is_finite() {
        return None;
    }
    let z = r.clamp(-1.0, 1.0).atanh();
    let half = 1.96 / ((n - 3) as f64).sqrt();
    Some(((z - half).tanh(), (z + half).tanh()))
}

/// A straight-line fit with 95 % confidence intervals on its coefficients.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct IntervalFit {
    /// The fit.
    pub fit: LineFit,
    /// 95 % interval on the slope.
    pub slope_interval: (f64, f64),
    /// 95 % interval on the intercept.
    pub intercept_interval: (f64, f64),
}

impl IntervalFit {
    /// Fits `(x, y)` points. Needs three or more.
    pub fn of(points: &[(f64, f64)]) -> Option<Self> {
        let (xs, ys): (Vec<f64>, Vec<f64>) = points.iter().copied().unzip();
        let fit = fit(&xs, &ys)?;
        let Moments {
            n, mx: mean, sxx, ..
        } = Moments::of(&xs, &ys)?;
        let ss: f64 = xs
            .iter()
            .zip(&ys)
            .map(|(x, y)| (y - fit.intercept - fit.slope * x).powi(2))
            .sum();
        let s = (ss / (n - 2).max(1) as f64).sqrt();
        let t = t_975(n - 2);
        let slope = t * s / sxx.sqrt();
        let intercept = t * s * (1.0 / n as f64 + mean * mean / sxx).sqrt();
        Some(Self {
            slope_interval: (fit.slope - slope, fit.slope + slope),
            intercept_interval: (fit.intercept - intercept, fit.intercept + intercept),
            fit,
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_correlations_interval_is_fishers() {
        let Some((low, high)) = correlation_interval(0.5, 103) else {
            panic!("103 pairs are enough");
        };
        // atanh 0.5 = 0.5493, plus or minus 1.96 / 10.
        assert!((low - (0.5493f64 - 0.196).tanh()).abs() < 1e-4, "{low}");
        assert!((high - (0.5493f64 + 0.196).tanh()).abs() < 1e-4, "{high}");
        assert_eq!(correlation_interval(0.5, 3), None);
        assert_eq!(correlation_interval(f64::NAN, 50), None);
        // A perfect correlation's interval is the point.
        assert_eq!(correlation_interval(1.0, 50), Some((1.0, 1.0)));
    }

    #[test]
    fn a_line_through_known_points() {
        let xs: Vec<f64> = (0..10).map(f64::from).collect();
        let ys: Vec<f64> = xs.iter().map(|x| 2.0 + 3.0 * x).collect();
        let Some(f) = fit(&xs, &ys) else {
            panic!("a line");
        };
        assert!((f.slope - 3.0).abs() < 1e-12 && (f.intercept - 2.0).abs() < 1e-12);
        assert!((f.r - 1.0).abs() < 1e-12);
        assert_eq!(least_squares(&xs, &ys), Some((f.intercept, f.slope)));
        assert_eq!(
            least_squares(&[1.0, 1.0], &[0.0, 2.0]),
            None,
            "no spread in x"
        );
    }

    #[test]
    fn a_line_with_noise_has_intervals_around_the_truth() {
        let points: Vec<(f64, f64)> = (0..20)
            .map(|i| {
                let x = i as f64;
                (x, 1.0 + 0.5 * x + if i % 2 == 0 { 0.1 } else { -0.1 })
            })
            .collect();
        let Some(f) = IntervalFit::of(&points) else {
            panic!("enough points");
        };
        assert!(
            f.slope_interval.0 < 0.5 && 0.5 < f.slope_interval.1,
            "{f:?}"
        );
        assert!(
            f.intercept_interval.0 < 1.0 && 1.0 < f.intercept_interval.1,
            "{f:?}"
        );
    }
}
