//! The compliant engine's dense algebra: a symmetric positive definite matrix of a few tens of
//! rows, factored in place (Cholesky) and solved against many right-hand sides, and the
//! contact rows' Delassus operator against it, for the shared contact solve ([`project`]).
//! Nothing here allocates once its buffers have grown to size.

use super::pgs::{RowLaw, project};

/// A symmetric positive definite `n x n` matrix, row-major, and after [`Self::factor`] its
/// lower Cholesky factor in the same storage.
#[derive(Default)]
pub(crate) struct Dense {
    n: usize,
    pub(crate) a: Vec<f64>,
}

impl Dense {
    /// Sets the matrix to `n x n` zeros.
    pub(crate) fn zero(&mut self, n: usize) {
        self.n = n;
        self.a.clear();
        self.a.resize(n * n, 0.0);
    }

    /// Adds `value` at `(i, j)`; the caller fills only the lower triangle (`j <= i`).
    #[inline]
    pub(crate) fn add(&mut self, i: usize, j: usize, value: f64) {
        self.a[i * self.n + j] += value;
    }

    /// Factors in place, `A = L L^T`, reading only the lower triangle. Returns false if the
    /// matrix is not positive definite (a pivot at or below zero, or not finite).
    pub(crate) fn factor(&mut self) -> bool {
        let n = self.n;
        let a = &mut self.a;
        for j in 0..n {
            let mut d = a[j * n + j];
            for k in 0..j {
                d -= a[j * n + k] * a[j * n + k];
            }
            if !(d > 0.0 && d.is_finite()) {
                return false;
            }
            let d = d.sqrt();
            a[j * n + j] = d;
            for i in j + 1..n {
                let mut s = a[i * n + j];
                for k in 0..j {
                    s -= a[i * n + k] * a[j * n + k];
                }
                a[i * n + j] = s / d;
            }
        }
        true
    }

    /// Solves `A x = b` in place (`b` becomes `x`), after [`Self::factor`].
    pub(crate) fn solve(&self, b: &mut [f64]) {
        let (n, a) = (self.n, &self.a);
        for i in 0..n {
            let mut s = b[i];
            for k in 0..i {
                s -= a[i * n + k] * b[k];
            }
            b[i] = s / a[i * n + i];
        }
        for i in (0..n).rev() {
            let mut s = b[i];
            for k in i + 1..n {
                s -= a[k * n + i] * b[k];
            }
            b[i] = s / a[i * n + i];
        }
    }
}

/// One contact row: its direction in the generalised velocities, `g`, so that `g . u` is the
/// row's velocity, and its soft law.
#[derive(Clone, Debug, Default)]
pub(crate) struct Row {
    /// `g`, as long as the generalised velocity.
    pub(crate) g: Vec<f64>,
    /// What the row asks of its impulse.
    pub(crate) law: RowLaw,
}

/// The working buffers of [`solve_rows`].
#[derive(Default)]
pub(crate) struct RowScratch {
    inv_g: Vec<f64>,
    w: Vec<f64>,
    free_v: Vec<f64>,
    pub(crate) lambda: Vec<f64>,
}

/// The contact solve ([`project`]) on the `rows` against the factored `a`, starting from the
/// free velocity `u`: adds the rows' impulses' effect to `u`, and leaves each row's impulse in
/// `scratch.lambda`.
pub(crate) fn solve_rows(a: &Dense, rows: &[Row], u: &mut [f64], scratch: &mut RowScratch) {
    let (m, n) = (rows.len(), u.len());
    let RowScratch {
        inv_g,
        w,
        free_v,
        lambda,
    } = scratch;
    inv_g.clear();
    for row in rows {
        let start = inv_g.len();
        inv_g.extend_from_slice(&row.g);
        a.solve(&mut inv_g[start..start + n]);
    }
    w.clear();
    w.resize(m * m, 0.0);
    for i in 0..m {
        for j in 0..m {
            w[i * m + j] = dot(&rows[i].g, &inv_g[j * n..(j + 1) * n]);
        }
    }
    free_v.clear();
    free_v.extend(rows.iter().map(|r| dot(&r.g, u)));
    project(w, free_v, |i| rows[i].law, lambda);
    for (j, &l) in lambda.iter().enumerate() {
        for (ui, gi) in u.iter_mut().zip(&inv_g[j * n..(j + 1) * n]) {
            *ui += gi * l;
        }
    }
}

fn dot(a: &[f64], b: &[f64]) -> f64 {
    a.iter().zip(b).map(|(x, y)| x * y).sum()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn solves_a_known_system_and_refuses_an_indefinite_one() {
        // A = B B^T + I for a fixed B, x known.
        let n = 5;
        let b: Vec<f64> = (0..n * n)
            .map(|k| ((k * 7 % 11) as f64 - 5.0) / 3.0)
            .collect();
        let mut dense = Dense::default();
        dense.zero(n);
        let mut full = vec![0.0; n * n];
        for i in 0..n {
            for j in 0..n {
                let mut s = if i == j { 1.0 } else { 0.0 };
                for k in 0..n {
                    s += b[i * n + k] * b[j * n + k];
                }
                full[i * n + j] = s;
                if j <= i {
                    dense.add(i, j, s);
                }
            }
        }
        let x: Vec<f64> = (0..n).map(|i| i as f64 - 1.5).collect();
        let mut rhs: Vec<f64> = (0..n)
            .map(|i| (0..n).map(|j| full[i * n + j] * x[j]).sum())
            .collect();
        assert!(dense.factor());
        dense.solve(&mut rhs);
        for (got, want) in rhs.iter().zip(&x) {
            assert!((got - want).abs() < 1e-10, "{got} against {want}");
        }
        dense.zero(2);
        dense.add(0, 0, 1.0);
        dense.add(1, 0, 2.0);
        dense.add(1, 1, 1.0);
        assert!(!dense.factor(), "[[1, 2], [2, 1]] is indefinite");
    }

    #[test]
    fn a_stiff_row_stops_the_approach_and_a_separating_one_does_nothing() {
        // Unit mass in 2-D moving at (1, -1); a floor row along +y, rigid (soft 0).
        let mut a = Dense::default();
        a.zero(2);
        a.add(0, 0, 1.0);
        a.add(1, 1, 1.0);
        assert!(a.factor());
        let floor = Row {
            g: vec![0.0, 1.0],
            law: RowLaw::default(),
        };
        let mut scratch = RowScratch::default();
        let mut u = vec![1.0, -1.0];
        solve_rows(&a, std::slice::from_ref(&floor), &mut u, &mut scratch);
        assert!((u[0] - 1.0).abs() < 1e-12 && u[1].abs() < 1e-12, "{u:?}");
        assert!((scratch.lambda[0] - 1.0).abs() < 1e-12);
        let mut away = vec![1.0, 0.5];
        solve_rows(&a, &[floor], &mut away, &mut scratch);
        assert_eq!(away, vec![1.0, 0.5]);
        assert_eq!(scratch.lambda[0], 0.0);
    }
}
