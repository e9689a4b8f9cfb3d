//! The small dense algebra of the ideal-servo engine's solve: a symmetric positive definite
//! 3 x 3 matrix, factored once (Cholesky) and solved against many right-hand sides.

use glam::{DMat2, DVec2, DVec3};

/// The outer product `a b^T`.
pub(crate) fn outer(a: DVec2, b: DVec2) -> DMat2 {
    DMat2::from_cols(a * b.x, a * b.y)
}

/// A symmetric positive definite 3 x 3 matrix, factored for solves.
pub(crate) struct Sym3 {
    l: [f64; 6],
}

impl Sym3 {
    /// `[[a_vv, a_vw], [a_vw^T, a_ww]]`.
    pub(crate) fn new(a_vv: DMat2, a_vw: DVec2, a_ww: f64) -> Self {
        // Cholesky: rows (0), (1, 2), (3, 4, 5) of the lower triangle.
        let a00 = a_vv.x_axis.x;
        let a10 = a_vv.x_axis.y;
        let a11 = a_vv.y_axis.y;
        let l00 = a00.sqrt();
        let l10 = a10 / l00;
        let l11 = (a11 - l10 * l10).sqrt();
        let l20 = a_vw.x / l00;
        let l21 = (a_vw.y - l20 * l10) / l11;
        let l22 = (a_ww - l20 * l20 - l21 * l21).sqrt();
        Self {
            l: [l00, l10, l11, l20, l21, l22],
        }
    }

    /// The `x` with `A x = b`.
    pub(crate) fn solve(&self, b: DVec3) -> DVec3 {
        let [l00, l10, l11, l20, l21, l22] = self.l;
        let y0 = b.x / l00;
        let y1 = (b.y - l10 * y0) / l11;
        let y2 = (b.z - l20 * y0 - l21 * y1) / l22;
        let x2 = y2 / l22;
        let x1 = (y1 - l21 * x2) / l11;
        let x0 = (y0 - l10 * x1 - l20 * x2) / l00;
        DVec3::new(x0, x1, x2)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn solves_a_known_system() {
        // A = [[4, 1, 0.5], [1, 3, 0.25], [0.5, 0.25, 2]], x = (1, -2, 3).
        let a_vv = DMat2::from_cols(DVec2::new(4.0, 1.0), DVec2::new(1.0, 3.0));
        let a_vw = DVec2::new(0.5, 0.25);
        let x = DVec3::new(1.0, -2.0, 3.0);
        let b = DVec3::new(
            4.0 * x.x + x.y + 0.5 * x.z,
            x.x + 3.0 * x.y + 0.25 * x.z,
            0.5 * x.x + 0.25 * x.y + 2.0 * x.z,
        );
        let got = Sym3::new(a_vv, a_vw, 2.0).solve(b);
        assert!((got - x).length() < 1e-12, "{got:?}");
        assert_eq!(
            outer(DVec2::X, DVec2::Y),
            DMat2::from_cols(DVec2::ZERO, DVec2::X)
        );
    }
}
