//! The contact solve both reduced-coordinate engines (ideal and compliant) share: projected
//! Gauss-Seidel on contact rows, each normal impulse at least zero and each friction impulse
//! within its Coulomb cone, given the rows' Delassus operator and free velocities. Each engine
//! builds those from its own coordinates; the sweeps, the soft law's update and the one rule
//! for a degenerate row are here.

/// Sweeps of projected Gauss-Seidel per step.
pub(crate) const CONTACT_SWEEPS: usize = 30;

/// A row whose own inverse mass (its Delassus diagonal times one plus its softness) is at most
/// this, per kg, is left out: it barely moves the system (as for two segments' capsules that
/// overlap along the chain), so it would take an impulse without bound.
pub(crate) const MIN_INVERSE_MASS: f64 = 1e-6;

/// What a row asks of its impulse `lambda`: that `v + bias + soft * w_ii * lambda = 0` (or
/// more, for a normal row), where `v` is the row's velocity with every impulse applied.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub(crate) struct RowLaw {
    /// Velocity bias (m/s): a gap the step may close, or the soft law's push-out.
    pub(crate) bias: f64,
    /// Softness, relative to the row's own inverse mass.
    pub(crate) soft: f64,
    /// For a friction row: the index of its normal row and the Coulomb coefficient; its
    /// impulse then stays within the coefficient times the normal one, of either sign.
    pub(crate) friction: Option<(usize, f64)>,
}

/// Projected Gauss-Seidel over `m` rows: `w` is their Delassus operator `G A^-1 G^T` (m x m,
/// row-major), `free_v` their velocities before any impulse, and `law(i)` row `i`'s law.
/// Leaves each row's impulse in `lambda` (resized to `m`, starting from zero).
pub(crate) fn project(
    w: &[f64],
    free_v: &[f64],
    law: impl Fn(usize) -> RowLaw,
    lambda: &mut Vec<f64>,
) {
    let m = free_v.len();
    debug_assert_eq!(w.len(), m * m);
    lambda.clear();
    lambda.resize(m, 0.0);
    for _ in 0..CONTACT_SWEEPS {
        for i in 0..m {
            let row = law(i);
            let mut v = free_v[i] + row.bias;
            for j in 0..m {
                v += w[i * m + j] * lambda[j];
            }
            let diag = w[i * m + i] * (1.0 + row.soft);
            if diag <= MIN_INVERSE_MASS {
                continue;
            }
            let proposed = lambda[i] - (v + row.soft * w[i * m + i] * lambda[i]) / diag;
            lambda[i] = match row.friction {
                Some((normal, mu)) => {
                    let limit = mu * lambda[normal];
                    proposed.clamp(-limit, limit)
                }
                None => proposed.max(0.0),
            };
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn normal() -> RowLaw {
        RowLaw::default()
    }

    #[test]
    fn a_rigid_row_stops_an_approach_and_leaves_a_separation_alone() {
        let mut lambda = Vec::new();
        // Approaching at 2 m/s with inverse mass 0.5 /kg: an impulse of 4 N s stops it.
        project(&[0.5], &[-2.0], |_| normal(), &mut lambda);
        assert!((lambda[0] - 4.0).abs() < 1e-12, "{lambda:?}");
        // Separating: no impulse.
        project(&[0.5], &[1.0], |_| normal(), &mut lambda);
        assert_eq!(lambda, [0.0]);
    }

    #[test]
    fn friction_stays_inside_its_cone() {
        // A normal row and a tangent row, uncoupled: the tangent wants 10 N s, the cone
        // allows 0.3 times the normal's 4 N s.
        let w = [0.5, 0.0, 0.0, 0.5];
        let laws = [
            normal(),
            RowLaw {
                friction: Some((0, 0.3)),
                ..normal()
            },
        ];
        let mut lambda = Vec::new();
        project(&w, &[-2.0, 5.0], |i| laws[i], &mut lambda);
        assert!((lambda[0] - 4.0).abs() < 1e-12);
        assert!((lambda[1] + 1.2).abs() < 1e-12, "{lambda:?}");
    }

    #[test]
    fn a_soft_row_gives_way_and_a_degenerate_row_is_left_out() {
        let mut lambda = Vec::new();
        // soft = 1: the row settles at half the rigid impulse.
        let soft = RowLaw {
            soft: 1.0,
            ..normal()
        };
        project(&[0.5], &[-2.0], |_| soft, &mut lambda);
        assert!((lambda[0] - 2.0).abs() < 1e-9, "{lambda:?}");
        // An inverse mass at the threshold takes no impulse at all.
        project(&[MIN_INVERSE_MASS], &[-2.0], |_| normal(), &mut lambda);
        assert_eq!(lambda, [0.0]);
    }
}
