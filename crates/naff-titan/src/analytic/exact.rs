//! The "exact" route: the averaged Hamiltonian as code, its Hessian at the Cassini state,
//! and the frequencies of the free librations as the eigenfrequencies of the linearised
//! Hamiltonian flow (the eigenvalues ±iω of J·Hessian).
//!
//! The Hamiltonian is built from first principles, not from eq. (31) \[equ:hamsimp\]:
//! * the free rotation T (eq. (6) \[equ:Tando\]) from A, B, C in Andoyer variables, with
//!   A/C = 1 − γ1 − γ2 and B/C = 1 − γ1 + γ2 (eqs. (8) \[equ:gamma1\], (9) \[equ:gamma2\]), scaled by nC:
//!   T = n P²/2 + n (4P − ξq² − ηq²)/8 [ξq² (γ1+γ2)/(1−γ1−γ2) + ηq² (γ1−γ2)/(1−γ1+γ2)].
//!   (Eq. (7) \[equ:Tandomod\] prints the prefactor as n P (4 − ξq² − ηq²)/8; the two agree at P = 1
//!   and to second order in (ξq, ηq) for any P, so the Hessian is the same.)
//! * the time-dependence terms −nP + Ω̇R of eq. (31) \[equ:hamsimp\];
//! * the perturbation n(1 + δs)[δ1(x² + y²) + δ2(x² − y²)] of eq. (21) \[equ:hamilton\] at d = d0,
//!   with (x, y, z) Saturn's direction in the body frame from the five rotations of
//!   eq. (26) \[equ:passage\], averaged over the mean longitude λ on a circular orbit of
//!   inclination I (node at 0, which the average does not depend on). In the variables
//!   of Sect. 3.1, R3(−l)R1(−J)R3(−g) = W R3(−(p − h)) with W = R3(−l)R1(−J)R3(l) the
//!   rotation by −J about (ηq, ξq, 0)/|…|, written without l or J so that it is smooth
//!   at ξq = ηq = 0. The integrand is a trigonometric polynomial of degree 4 in λ, so
//!   the trapezoidal rule with [`LAMBDA_SAMPLES`] points is exact. x² + y² = 1 − z² is
//!   evaluated as −z² (a constant does not change the dynamics).
//!
//! Variables z = (σ, ρ, ξq, P, R, ηq): coordinates (σ, ρ, ξq), conjugate momenta
//! (P, R, ηq) (Sect. 3.1–3.2), so ż = 𝕁 ∇H with 𝕁 = [[0, I], [−I, 0]].
//!
//! The Hessian is computed twice: by forward-mode automatic differentiation
//! ([`Dual2`], exact up to round-off) and, as the independent check, by 8th-order central
//! finite differences in the chart (σ, ρ, ξq, P, K, ηq), transformed to (P, R) by the
//! chain rule.

use super::scalar::{Dual2, Scalar, NVARS};
use super::AnalyticError;
use crate::constants::{HamiltonianCoefficients, SatelliteParameters};
use nalgebra::{Matrix3, SymmetricEigen};
use serde::Serialize;
use std::f64::consts::PI;

/// Points of the trapezoidal rule over λ (exact for trigonometric degree < 16).
pub const LAMBDA_SAMPLES: usize = 16;

/// Index of each variable in z.
pub const SIGMA: usize = 0;
pub const RHO: usize = 1;
pub const XI_Q: usize = 2;
pub const P: usize = 3;
pub const R: usize = 4;
pub const ETA_Q: usize = 5;

/// The averaged Hamiltonian of the synchronous rotation on a circular inclined orbit
/// (divided by nC, as in the paper).
#[derive(Debug, Clone, PartialEq)]
pub struct AveragedHamiltonian {
    n_rad_per_year: f64,
    node_rate_rad_per_year: f64,
    cos_inclination: f64,
    sin_inclination: f64,
    delta1: f64,
    delta2: f64,
    delta_s: f64,
    /// (γ1 + γ2)/(1 − γ1 − γ2) = C/A − 1.
    free_xi: f64,
    /// (γ1 − γ2)/(1 − γ1 + γ2) = C/B − 1.
    free_eta: f64,
}

impl AveragedHamiltonian {
    pub fn new(parameters: &SatelliteParameters, coefficients: &HamiltonianCoefficients) -> Self {
        let (g1, g2) = (coefficients.gamma1, coefficients.gamma2);
        let i = parameters.inclination_rad();
        Self {
            n_rad_per_year: coefficients.n_rad_per_year,
            node_rate_rad_per_year: parameters.node_rate_rad_per_year,
            cos_inclination: i.cos(),
            sin_inclination: i.sin(),
            delta1: coefficients.delta1,
            delta2: coefficients.delta2,
            delta_s: coefficients.delta_s,
            free_xi: (g1 + g2) / (1.0 - g1 - g2),
            free_eta: (g1 - g2) / (1.0 - g1 + g2),
        }
    }

    /// T − nP + Ω̇R: the free rotation and the terms of the time-dependent change of
    /// variables.
    pub fn kinetic<S: Scalar>(&self, p: S, r: S, xi: S, eta: S) -> S {
        self.kinetic_rigid(p, r) + self.kinetic_wobble(p, xi, eta)
    }

    /// n P²/2 − nP + Ω̇R: the part of [`Self::kinetic`] without wobble.
    pub fn kinetic_rigid<S: Scalar>(&self, p: S, r: S) -> S {
        let c = S::constant;
        let n = c(self.n_rad_per_year);
        n * p * p * c(0.5) - n * p + c(self.node_rate_rad_per_year) * r
    }

    /// n (4P − ξq² − ηq²)/8 [ξq² (C/A − 1) + ηq² (C/B − 1)]: the wobble part of T.
    pub fn kinetic_wobble<S: Scalar>(&self, p: S, xi: S, eta: S) -> S {
        let c = S::constant;
        let n = c(self.n_rad_per_year);
        let rq2 = xi * xi + eta * eta;
        n * (c(4.0) * p - rq2)
            * c(0.125)
            * (xi * xi * c(self.free_xi) + eta * eta * c(self.free_eta))
    }

    /// The λ-averaged perturbation n(1 + δs)⟨δ1(x² + y²) + δ2(x² − y²)⟩ (minus the constant
    /// n(1 + δs)δ1), with K given by its cosine and sine.
    #[allow(clippy::too_many_arguments)]
    pub fn potential<S: Scalar>(
        &self,
        sigma: S,
        rho: S,
        xi: S,
        eta: S,
        p: S,
        cos_k: S,
        sin_k: S,
    ) -> S {
        let c = S::constant;
        let zero = c(0.0);
        // W = cos J·1 − sin J [u]× + (1 − cos J) u uᵀ, u = (ηq, ξq, 0)/|…|, with
        // sin(J/2) = |…|/(2√P) (ξq² + ηq² = 4P sin²(J/2)).
        let rq2 = xi * xi + eta * eta;
        let cos_j = c(1.0) - rq2 / (c(2.0) * p);
        let half = (c(1.0) - rq2 / (c(4.0) * p)).sqrt() / p.sqrt(); // cos(J/2)/√P
        let v = [eta * half, xi * half]; // sin J · u (third component 0)
        let w = [eta, xi];
        let inv2p = c(1.0) / (c(2.0) * p);
        let wm = [
            [cos_j + w[0] * w[0] * inv2p, w[0] * w[1] * inv2p, -v[1]],
            [w[1] * w[0] * inv2p, cos_j + w[1] * w[1] * inv2p, v[0]],
            [v[1], -v[0], cos_j],
        ];
        let mut acc = zero;
        let (ci, si) = (self.cos_inclination, self.sin_inclination);
        let (c_rho, s_rho) = (rho.cos(), rho.sin());
        for k in 0..LAMBDA_SAMPLES {
            let lambda = 2.0 * PI * k as f64 / LAMBDA_SAMPLES as f64;
            let (sl, cl) = lambda.sin_cos();
            // Saturn seen from the satellite, inertial frame (eqs. (23) [equ:xi6]–(25) [equ:zi6], Ω6 = 0).
            let xi0 = -cl;
            let yi0 = -ci * sl;
            let zi0 = -si * sl;
            // R3(−h) with h = −ρ, i.e. R3(ρ) = [[c, −s], [s, c]].
            let x1 = c_rho * c(xi0) - s_rho * c(yi0);
            let y1 = s_rho * c(xi0) + c_rho * c(yi0);
            let z1 = c(zi0);
            // R1(−K) = [[1,0,0],[0,c,s],[0,−s,c]].
            let y2 = cos_k * y1 + sin_k * z1;
            let z2 = -sin_k * y1 + cos_k * z1;
            // R3(−φ), φ = p − h = σ + ρ + λ − π: [[c, s], [−s, c]].
            let phi = sigma + rho + c(lambda - PI);
            let (cp, sp) = (phi.cos(), phi.sin());
            let x3 = cp * x1 + sp * y2;
            let y3 = -sp * x1 + cp * y2;
            let z3 = z2;
            let xb = wm[0][0] * x3 + wm[0][1] * y3 + wm[0][2] * z3;
            let yb = wm[1][0] * x3 + wm[1][1] * y3 + wm[1][2] * z3;
            let zb = wm[2][0] * x3 + wm[2][1] * y3 + wm[2][2] * z3;
            acc = acc - c(self.delta1) * zb * zb + c(self.delta2) * (xb * xb - yb * yb);
        }
        c(self.n_rad_per_year * (1.0 + self.delta_s) / LAMBDA_SAMPLES as f64) * acc
    }

    /// H(z), z = (σ, ρ, ξq, P, R, ηq), with cos K = 1 − R/P.
    pub fn value<S: Scalar>(&self, z: [S; NVARS]) -> S {
        let c = S::constant;
        let [sigma, rho, xi, p, r, eta] = z;
        let u = r / p;
        let cos_k = c(1.0) - u;
        let sin_k = (u * (c(2.0) - u)).sqrt(); // sqrt(1 − cos²K) without cancellation
        self.kinetic(p, r, xi, eta) + self.potential(sigma, rho, xi, eta, p, cos_k, sin_k)
    }

    /// Eq. (31) \[equ:hamsimp\] literally (wobble-free, ξq = ηq = 0), for checking [`Self::value`].
    pub fn hamsimp(
        &self,
        orbit: &super::paper::OrbitCoefficients,
        sigma: f64,
        rho: f64,
        p: f64,
        r: f64,
    ) -> f64 {
        let n = self.n_rad_per_year;
        let u = r / p;
        let ck = 1.0 - u;
        let sk = (u * (2.0 - u)).sqrt();
        let o = orbit;
        n * p * p / 2.0 - n * p
            + self.node_rate_rad_per_year * r
            + n * self.delta1
                * (1.0 + self.delta_s)
                * (o.a1 * sk * sk
                    + o.a2 * sk * ck * rho.cos()
                    + o.a3 * (2.0 * rho).cos() * 2.0 * sk * sk)
            + n * self.delta2
                * (1.0 + self.delta_s)
                * (o.b1 * (1.0 + ck).powi(2) * (2.0 * sigma).cos()
                    + o.b2 * sk * (1.0 + ck) * (2.0 * sigma + rho).cos()
                    + o.b3 * sk * sk * (2.0 * sigma + 2.0 * rho).cos()
                    + o.b4 * sk * (1.0 - ck) * (2.0 * sigma + 3.0 * rho).cos()
                    + o.b5 * (1.0 - ck).powi(2) * (2.0 * sigma + 4.0 * rho).cos())
    }

    /// Gradient and Hessian at z by automatic differentiation.
    pub fn derivatives_ad(&self, z: [f64; NVARS]) -> Dual2 {
        let vars = std::array::from_fn(|i| Dual2::variable(i, z[i]));
        self.value(vars)
    }

    /// The Hessian at the critical point z by 8th-order central finite differences in the
    /// chart y = (σ, ρ, ξq, P, K, ηq), mapped to (P, R) by the chain rule (including the
    /// gradient term, which vanishes at an exact critical point). `steps` are the steps in
    /// y. The rigid kinetic part, the wobble part and the potential are differenced
    /// separately so that the large n P²/2 does not absorb the others' low-order bits.
    pub fn hessian_finite_differences(
        &self,
        z: [f64; NVARS],
        steps: [f64; NVARS],
    ) -> [[f64; NVARS]; NVARS] {
        let (p0, r0) = (z[P], z[R]);
        let cos_k0 = 1.0 - r0 / p0;
        // K from R/P = 2 sin²(K/2), without the cancellation of acos(1 − R/P).
        let k0 = 2.0 * (0.5 * r0 / p0).sqrt().asin();
        let y0 = [z[SIGMA], z[RHO], z[XI_Q], p0, k0, z[ETA_Q]];
        let rigid = |y: &[f64; NVARS]| {
            let r = 2.0 * y[P] * (0.5 * y[R]).sin().powi(2);
            self.kinetic_rigid(y[P], r)
        };
        let wobble = |y: &[f64; NVARS]| self.kinetic_wobble(y[P], y[XI_Q], y[ETA_Q]);
        let potential = |y: &[f64; NVARS]| {
            self.potential(
                y[SIGMA],
                y[RHO],
                y[XI_Q],
                y[ETA_Q],
                y[P],
                y[R].cos(),
                y[R].sin(),
            )
        };
        let mut hess_y = [[0.0; NVARS]; NVARS];
        let mut grad_y = [0.0; NVARS];
        for f in [&rigid as &dyn Fn(&[f64; NVARS]) -> f64, &wobble, &potential] {
            let g = fd_gradient(f, y0, steps);
            let h = fd_hessian(f, y0, steps);
            for i in 0..NVARS {
                grad_y[i] += g[i];
                for j in 0..NVARS {
                    hess_y[i][j] += h[i][j];
                }
            }
        }
        // Jacobian ∂y/∂z: identity except K(P, R) = acos(1 − R/P).
        let s = k0.sin();
        let u = cos_k0;
        let k_r = 1.0 / (p0 * s);
        let k_p = -r0 / (p0 * p0 * s);
        let k_rr = -u / (p0 * p0 * s.powi(3));
        let k_pr = -1.0 / (p0 * p0 * s) + u * r0 / (p0.powi(3) * s.powi(3));
        let k_pp = 2.0 * r0 / (p0.powi(3) * s) - u * r0 * r0 / (p0.powi(4) * s.powi(3));
        let mut jac = [[0.0; NVARS]; NVARS];
        for (i, row) in jac.iter_mut().enumerate() {
            row[i] = 1.0;
        }
        jac[R][R] = k_r;
        jac[R][P] = k_p;
        let mut out = [[0.0; NVARS]; NVARS];
        for a in 0..NVARS {
            for b in 0..NVARS {
                let mut sum = 0.0;
                for i in 0..NVARS {
                    for j in 0..NVARS {
                        sum += jac[i][a] * hess_y[i][j] * jac[j][b];
                    }
                }
                out[a][b] = sum;
            }
        }
        out[P][P] += grad_y[R] * k_pp;
        out[P][R] += grad_y[R] * k_pr;
        out[R][P] += grad_y[R] * k_pr;
        out[R][R] += grad_y[R] * k_rr;
        out
    }
}

/// 8th-order central first-derivative weights for offsets 1..=4 (antisymmetric).
const D1: [f64; 4] = [4.0 / 5.0, -1.0 / 5.0, 4.0 / 105.0, -1.0 / 280.0];
/// 8th-order central second-derivative weights for offsets 0..=4 (symmetric).
const D2: [f64; 5] = [
    -205.0 / 72.0,
    8.0 / 5.0,
    -1.0 / 5.0,
    8.0 / 315.0,
    -1.0 / 560.0,
];

fn fd_gradient(
    f: &dyn Fn(&[f64; NVARS]) -> f64,
    y0: [f64; NVARS],
    h: [f64; NVARS],
) -> [f64; NVARS] {
    let mut g = [0.0; NVARS];
    for i in 0..NVARS {
        let mut sum = 0.0;
        for (k, w) in D1.iter().enumerate() {
            let off = (k + 1) as f64 * h[i];
            let mut yp = y0;
            yp[i] += off;
            let mut ym = y0;
            ym[i] -= off;
            sum += w * (f(&yp) - f(&ym));
        }
        g[i] = sum / h[i];
    }
    g
}

fn fd_hessian(
    f: &dyn Fn(&[f64; NVARS]) -> f64,
    y0: [f64; NVARS],
    h: [f64; NVARS],
) -> [[f64; NVARS]; NVARS] {
    let mut out = [[0.0; NVARS]; NVARS];
    let f0 = f(&y0);
    for i in 0..NVARS {
        // Differences from f0 first: the weights sum to zero only up to round-off, which
        // times a large f0 would swamp a small curvature.
        let mut sum = 0.0;
        for (k, w) in D2.iter().enumerate().skip(1) {
            let mut yp = y0;
            yp[i] += k as f64 * h[i];
            let mut ym = y0;
            ym[i] -= k as f64 * h[i];
            sum += w * ((f(&yp) - f0) + (f(&ym) - f0));
        }
        out[i][i] = sum / (h[i] * h[i]);
        for j in (i + 1)..NVARS {
            let mut sum = 0.0;
            for (a, wa) in D1.iter().enumerate() {
                for (b, wb) in D1.iter().enumerate() {
                    let (da, db) = ((a + 1) as f64 * h[i], (b + 1) as f64 * h[j]);
                    let eval = |sa: f64, sb: f64| {
                        let mut y = y0;
                        y[i] += sa * da;
                        y[j] += sb * db;
                        f(&y)
                    };
                    sum += wa
                        * wb
                        * (eval(1.0, 1.0) - eval(1.0, -1.0) - eval(-1.0, 1.0) + eval(-1.0, -1.0));
                }
            }
            out[i][j] = sum / (h[i] * h[j]);
            out[j][i] = out[i][j];
        }
    }
    out
}

/// Default finite-difference steps in the chart (σ, ρ, ξq, P, K, ηq): large for the
/// angles (the potential is a low-degree trigonometric polynomial in them, and ρ's
/// curvature is 1e-8 of the potential, so round-off dominates at small steps), moderate
/// for the rest. Chosen by the step-halving study in the tests.
pub const DEFAULT_FD_STEPS: [f64; NVARS] = [2e-2, 1e-1, 2e-2, 1e-2, 2e-3, 2e-2];

/// Frequencies of the free librations from a Hessian at the Cassini state.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct EigenModes {
    /// ω_u, ω_v, ω_w, rad/yr.
    pub frequencies_rad_per_year: [f64; 3],
}

/// ω_u, ω_v, ω_w from the Hessian S of H in z = (q, p), q = (σ, ρ, ξq), p = (P, R, ηq).
///
/// When S has no q–p block (true here: H is even in the angles about the Cassini
/// state), the linearised flow is q̈ = −S_pp S_qq q, so ω² are the eigenvalues of
/// S_pp S_qq. When S_pp is definite (flipping the sign of both blocks if needed, which
/// leaves the product unchanged), they are computed as those of the symmetric
/// Lᵀ S_qq L with ±S_pp = L Lᵀ (Cholesky), which keeps the small ω_v accurate, and each
/// mode is labelled by its eigenvector: w has the largest ξq component, then u the larger
/// σ share of the other two. Otherwise the eigenvalues of S_pp S_qq are taken directly
/// and labelled by closeness to the uncoupled estimates sqrt(S_σσ S_PP), sqrt(S_ρρ S_RR),
/// sqrt(S_ξξ S_ηη). Equivalent to the eigenvalues ±iω of 𝕁 S.
pub fn eigen_modes(hessian: &[[f64; NVARS]; NVARS]) -> Result<EigenModes, AnalyticError> {
    let q = [SIGMA, RHO, XI_Q];
    let p = [P, R, ETA_Q];
    let scale = hessian
        .iter()
        .flatten()
        .fold(0.0_f64, |m, v| m.max(v.abs()));
    for &i in &q {
        for &j in &p {
            if hessian[i][j].abs() > 1e-12 * scale {
                return Err(AnalyticError::CoupledAnglesAndMomenta {
                    row: i,
                    column: j,
                    value: hessian[i][j],
                });
            }
        }
    }
    let mut s_qq = Matrix3::from_fn(|a, b| hessian[q[a]][q[b]]);
    let mut s_pp = Matrix3::from_fn(|a, b| hessian[p[a]][p[b]]);
    if s_pp[(0, 0)] < 0.0 {
        s_qq = -s_qq;
        s_pp = -s_pp;
    }
    let product = s_pp * s_qq;
    let Some(chol) = s_pp.cholesky() else {
        return general_modes(&product, hessian);
    };
    let l = chol.l();
    let m = l.transpose() * s_qq * l;
    let m = (m + m.transpose()) * 0.5;
    let eig = SymmetricEigen::new(m);
    // Back to q: q = L^{-T} y.
    let l_t_inv = l
        .transpose()
        .try_inverse()
        .expect("Cholesky factor of a positive-definite matrix is invertible");
    let mut modes: Vec<(f64, [f64; 3])> = Vec::with_capacity(3); // (ω², |q| shares)
    for k in 0..3 {
        let w2 = eig.eigenvalues[k];
        if w2.is_nan() || w2 <= 0.0 {
            return Err(AnalyticError::Unstable {
                mode: "libration",
                value: w2,
            });
        }
        let qv = l_t_inv * eig.eigenvectors.column(k);
        let norm = qv.norm();
        modes.push((
            w2,
            [qv[0].abs() / norm, qv[1].abs() / norm, qv[2].abs() / norm],
        ));
    }
    let w_index = (0..3)
        .max_by(|&a, &b| modes[a].1[2].total_cmp(&modes[b].1[2]))
        .expect("three modes");
    let rest: Vec<usize> = (0..3).filter(|&k| k != w_index).collect();
    let (u_index, v_index) = if modes[rest[0]].1[0] >= modes[rest[1]].1[0] {
        (rest[0], rest[1])
    } else {
        (rest[1], rest[0])
    };
    Ok(EigenModes {
        frequencies_rad_per_year: [
            modes[u_index].0.sqrt(),
            modes[v_index].0.sqrt(),
            modes[w_index].0.sqrt(),
        ],
    })
}

/// The indefinite case of [`eigen_modes`].
fn general_modes(
    product: &Matrix3<f64>,
    hessian: &[[f64; NVARS]; NVARS],
) -> Result<EigenModes, AnalyticError> {
    let eigenvalues = product.complex_eigenvalues();
    let mut omegas = Vec::with_capacity(3);
    for e in eigenvalues.iter() {
        if e.re.is_nan() || e.re <= 0.0 || e.im.abs() > 1e-9 * e.re {
            return Err(AnalyticError::Unstable {
                mode: "libration",
                value: e.re,
            });
        }
        omegas.push(e.re.sqrt());
    }
    let estimates = [
        (hessian[SIGMA][SIGMA] * hessian[P][P]).abs().sqrt(),
        (hessian[RHO][RHO] * hessian[R][R]).abs().sqrt(),
        (hessian[XI_Q][XI_Q] * hessian[ETA_Q][ETA_Q]).abs().sqrt(),
    ];
    let mut out = [0.0; 3];
    let mut free: Vec<f64> = omegas;
    for (slot, estimate) in out.iter_mut().zip(estimates) {
        let best = (0..free.len())
            .min_by(|&a, &b| {
                (free[a] / estimate)
                    .ln()
                    .abs()
                    .total_cmp(&(free[b] / estimate).ln().abs())
            })
            .expect("one frequency per mode");
        *slot = free.remove(best);
    }
    Ok(EigenModes {
        frequencies_rad_per_year: out,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The stencils are 8th order: halving the step divides the error by about 2^8.
    #[test]
    fn finite_difference_stencils_are_eighth_order() {
        let f = |y: &[f64; NVARS]| (y[0]).sin() * (2.0 * y[1]).cos() + y[3].exp() * y[4];
        let y0 = [0.3, -0.2, 0.0, 0.1, 0.7, 0.0];
        // Exact ∂²f/∂y0², ∂²f/∂y0∂y1, ∂²f/∂y3∂y4.
        let exact = [
            -(0.3f64).sin() * (-0.4f64).cos(),
            -2.0 * (0.3f64).cos() * (-0.4f64).sin(),
            (0.1f64).exp(),
        ];
        let errors = |h: f64| {
            let hess = fd_hessian(&f, y0, [h; NVARS]);
            [
                hess[0][0] - exact[0],
                hess[0][1] - exact[1],
                hess[3][4] - exact[2],
            ]
        };
        let (coarse, fine) = (errors(0.2), errors(0.1));
        for (c, f) in coarse.iter().zip(fine) {
            let ratio = (c / f).abs();
            assert!(
                (150.0..400.0).contains(&ratio),
                "error ratio {ratio} (coarse {c:e}, fine {f:e})"
            );
        }
    }
}
