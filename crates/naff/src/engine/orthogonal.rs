//! Gram–Schmidt orthogonalisation of the found exponentials in the windowed inner product.
//!
//! Laskar's NAFF orthogonalises each new exponential `e_k` against those already found,
//! `u_k = (e_k − Σ_{j<k} ⟨e_k, u_j⟩ u_j)/‖…‖`, projects the data on the orthonormal `u_k`,
//! and converts back to the amplitudes of the original exponentials. In coefficient space
//! this is exactly the Cholesky factorisation of the Gram matrix `A_jk = ⟨e_k, e_j⟩_χ`:
//! `e_k = Σ_j L_kj u_j`, the projections on `u` are a forward substitution, and the
//! amplitudes of the `e_k` a back substitution. With the closed-form overlaps
//! `A_jk = G(ν_k − ν_j)` ([`crate::engine::window::HannWindow::overlap`]) each new term costs
//! O(K²) and never touches the N samples.
//!
//! For real input the basis is `{cos ν_j t, sin ν_j t}` about the centre of the data,
//! whose windowed Gram matrix splits into a cosine block `½[G(ν_j−ν_k) + G(ν_j+ν_k)]` and a
//! sine block `½[G(ν_j−ν_k) − G(ν_j+ν_k)]` (the cross block vanishes for a symmetric
//! window).

use num_complex::Complex64;

/// The new exponential is (numerically) in the span of those already found.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct Degenerate {
    /// Squared norm of its orthogonal part, relative to its own squared norm.
    pub relative_norm_sqr: f64,
}

/// Relative squared norm below which a new basis function counts as dependent.
const DEPENDENCE_FLOOR: f64 = 1e-13;

/// Incremental modified Gram–Schmidt, stored as the Cholesky factor of the Gram matrix.
#[derive(Debug, Clone, Default)]
pub(crate) struct GramSchmidt {
    /// Row-major lower triangle: row k holds `L_k0 … L_kk`.
    rows: Vec<Vec<f64>>,
}

impl GramSchmidt {
    pub fn new() -> Self {
        Self::default()
    }

    /// Appends a basis function with overlaps `⟨e_new, e_j⟩` with the previous ones and
    /// squared norm `⟨e_new, e_new⟩`.
    pub fn push(&mut self, overlaps: &[f64], norm_sqr: f64) -> Result<(), Degenerate> {
        debug_assert_eq!(overlaps.len(), self.rows.len());
        let k = self.rows.len();
        let mut row = Vec::with_capacity(k + 1);
        let mut rest = norm_sqr;
        for j in 0..k {
            let lj = &self.rows[j];
            let mut s = overlaps[j];
            for i in 0..j {
                s -= row[i] * lj[i];
            }
            let l = s / lj[j];
            rest -= l * l;
            row.push(l);
        }
        if rest.is_nan() || rest <= DEPENDENCE_FLOOR * norm_sqr {
            return Err(Degenerate {
                relative_norm_sqr: rest / norm_sqr,
            });
        }
        row.push(rest.sqrt());
        self.rows.push(row);
        Ok(())
    }

    /// Removes the last basis function.
    pub fn pop(&mut self) {
        self.rows.pop();
    }

    /// Amplitudes `a` of the original functions with `A a = b`, where `b_j = ⟨f, e_j⟩`.
    pub fn solve(&self, projections: &[Complex64]) -> Vec<Complex64> {
        let k = self.rows.len();
        // Forward: projections on the orthonormal functions.
        let mut y = vec![Complex64::new(0.0, 0.0); k];
        for i in 0..k {
            let row = &self.rows[i];
            let s = projections[i] - (0..i).map(|j| y[j] * row[j]).sum::<Complex64>();
            y[i] = s / row[i];
        }
        // Backward: amplitudes of the original functions.
        let mut a = vec![Complex64::new(0.0, 0.0); k];
        for i in (0..k).rev() {
            let s = y[i]
                - (i + 1..k)
                    .map(|j| a[j] * self.rows[j][i])
                    .sum::<Complex64>();
            a[i] = s / self.rows[i][i];
        }
        a
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn solves_a_known_symmetric_system() {
        let a = [[4.0, 1.0, 0.5], [1.0, 3.0, 0.2], [0.5, 0.2, 2.0]];
        let x = [
            Complex64::new(1.0, -1.0),
            Complex64::new(0.5, 2.0),
            Complex64::new(-3.0, 0.25),
        ];
        let b: Vec<Complex64> = (0..3)
            .map(|i| (0..3).map(|j| x[j] * a[i][j]).sum())
            .collect();
        let mut gs = GramSchmidt::new();
        for k in 0..3 {
            gs.push(&a[k][..k], a[k][k]).unwrap();
        }
        let got = gs.solve(&b);
        for (g, w) in got.iter().zip(x) {
            assert!((g - w).norm() < 1e-14);
        }
        assert!(
            gs.push(&[4.0, 1.0, 0.5], 4.0).is_err(),
            "a repeated function is dependent"
        );
    }
}
