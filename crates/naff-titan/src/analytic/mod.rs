//! The analytical theory of Sect. 3 of Noyelles, Lemaître & Vienne (2008): the Cassini
//! state of a synchronous triaxial satellite on a circular, inclined orbit with node rate
//! Ω̇, and the frequencies of the three free librations around it.
//!
//! Two routes, side by side:
//! * **paper formulas** ([`paper`]): Appendix A (a_i, b_i), eqs. (32) \[equ:dhsdp2\], (33) \[equ:dhsdr2\], (34) \[equ:gd\]
//!   for the equilibrium, Appendix B (γ_xx, μ_xx), the untangling α, β, ζ_i, ψ_i and
//!   eqs. (52) \[equ:omegu\]–(54) \[equ:omegw\]. [`AppendixB::AsPrinted`] reproduces the paper's tables;
//!   [`AppendixB::Corrected`] fixes the errors found below.
//! * **exact** ([`exact`]): the averaged Hamiltonian built from the five rotations of
//!   eq. (26) \[equ:passage\] and the free rotation from A, B, C, its Hessian at the equilibrium by
//!   automatic differentiation, and the eigenfrequencies of the linearised flow; checked by
//!   finite differences in another chart.
//!
//! # What is wrong in Appendix B
//! Each coefficient of eq. (39) \[equ:N\] was compared with the exact Hessian (divided by
//! 2n(1 + δs)), and each a_i, b_i term of μσσ, μσρ, μρρ with ½ ∂²/∂P², ∂²/∂P∂R, ∂²/∂R²
//! of its term of eq. (31) \[equ:hamsimp\]. γσσ, γρρ, μσρ and μρρ are right. The others:
//! * γσρ (eq. (B.2) \[equ:gsigrho\]): the b3 term must be 2 b3 sin²K*. Titan: 4.7e-5 relative on γσρ.
//! * μσσ (eq. (B.5) \[equ:msigsig\]): its ½ (from nP²/2) must be ½/(1 + δs), because only the
//!   perturbation carries (1 + δs) in eq. (21) \[equ:hamilton\] and eq. (39) \[equ:N\] divides all of 𝒩 by
//!   n(1 + δs). Titan: −9.25e-5 = −δs relative. Also its b4 term needs (1 + cos K*)² in
//!   the denominator and its b5 term is 3 b5 (1 − cos K*)², not 3 b5 (negligible for
//!   Titan; 1.8e-8 relative on μσσ at sin(I/2) = 0.1).
//! * γqq, μqq (eqs. (B.4) \[equ:gqq\], (B.8) \[equ:mqq\]): their free-rotation parts need the same 1/(1 + δs), and a
//!   factor P*; away from K* = I their perturbative parts need 1/P*, and μqq misses
//!   (δ1 − δ2)(sin²ε/2 − (1 − cos ε)²/8)/P*, ε = K* − I (derived in `paper.rs`). Titan:
//!   −2.3e-5 (γqq) and −9.25e-5 (μqq) relative.
//!
//! [`AppendixB::Corrected`] agrees with the exact route to ~1e-13 for Titan, for
//! sin(I/2) up to 0.3 and node rates from −0.05 to 10 rad/yr (see `tests/analytic.rs`).
//! On Titan's periods the paper's errors amount to (exact − paper)/paper = +4.62e-5 (T_u,
//! 2.0945080 → 2.0946048 y), +2.46e-9 (T_v, through γσρ only) and +5.78e-5 (T_w,
//! 306.62399 → 306.64172 y).
//!
//! # Values of the paper that cannot be reproduced
//! * R* = 6.2773771522e-5: 2 sin²(K*/2) with K* = I gives 6.2773771520e-5; the paper's
//!   value is what the *rounded* K* = 1.1204858615e-2 gives.
//! * α (Table 5 \[tab:decoupl\]) = −6.1404734778e-9, ours −6.1404738519e-9 (6.1e-8 relative): α is
//!   a 2e4-fold cancellation, dα/α ≈ 6.4e4 dK*/K*, so the paper's α corresponds to its K*
//!   being 9.5e-13 relative off I (a root-finder tolerance).
//! * Table 18 \[tab:frekdr\] (C/MR² = 0.35): each printed period equals the paper-formula period
//!   times the same factor 1 + 1.3483e-4 for u, v and w. No change of C/MR², J2 or C22
//!   can scale all three alike (ω_u goes as their square root, ω_v and ω_w linearly); a
//!   mean motion (or time unit) 1.35e-4 off would. The cause is not identified. The
//!   factors (1.34833e-4, 1.34837e-4, 1.34834e-4 for u, v, w) are close to
//!   `1/(1 + dn) − 1 = 1.34827e-4`, with TASS1.7's constant Titan `dn = −1.348089930929860e-4`
//!   (a mean motion `n(1 + dn)`), but T_v's differs from it by 1e-8, four times its
//!   printed precision, so that is not the whole story.

pub mod exact;
pub mod paper;
pub mod paper_tables;
pub mod scalar;

pub use exact::{AveragedHamiltonian, EigenModes};
pub use paper::{AppendixB, Decoupling, Equilibrium, OrbitCoefficients, QuadraticCoefficients};

use crate::constants::{HamiltonianCoefficients, ParametersError, SatelliteParameters};
use serde::Serialize;
use std::f64::consts::TAU;
use thiserror::Error;

/// Errors of the analytical theory.
#[derive(Debug, Clone, PartialEq, Error)]
#[non_exhaustive]
pub enum AnalyticError {
    /// The parameters are invalid.
    #[error(transparent)]
    Parameters(#[from] ParametersError),
    /// E1 = E2 = 0 has no root with K in (0, π).
    #[error("no Cassini state found for node rate {node_rate_rad_per_year} rad/yr")]
    NoEquilibrium { node_rate_rad_per_year: f64 },
    /// Newton's method for α, β did not cancel the cross terms.
    #[error("could not untangle the variables (alpha = {alpha}, beta = {beta})")]
    Decoupling { alpha: f64, beta: f64 },
    /// The equilibrium is not linearly stable (a squared frequency is not positive).
    #[error("the equilibrium is unstable: {mode} has squared frequency {value}")]
    Unstable { mode: &'static str, value: f64 },
    /// The Hessian couples an angle and a momentum, which the mode labelling excludes.
    #[error("the Hessian couples angle {row} and momentum {column} ({value})")]
    CoupledAnglesAndMomenta {
        row: usize,
        column: usize,
        value: f64,
    },
}

/// Three values, one per proper mode.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Modes {
    pub u: f64,
    pub v: f64,
    pub w: f64,
}

impl Modes {
    pub fn from_array(a: [f64; 3]) -> Self {
        Self {
            u: a[0],
            v: a[1],
            w: a[2],
        }
    }
    pub fn to_array(self) -> [f64; 3] {
        [self.u, self.v, self.w]
    }
    /// 2π/ω for each mode.
    pub fn periods_from_frequencies(self) -> Self {
        Self::from_array(self.to_array().map(|w| TAU / w))
    }
}

/// One closed-form route (Appendix B as printed or corrected).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct FormulaRoute {
    pub appendix_b: AppendixB,
    pub quadratic: QuadraticCoefficients,
    pub decoupling: Decoupling,
    pub frequencies_rad_per_year: Modes,
    pub periods_years: Modes,
}

impl FormulaRoute {
    fn new(
        coefficients: &HamiltonianCoefficients,
        orbit: &OrbitCoefficients,
        equilibrium: &Equilibrium,
        form: AppendixB,
    ) -> Result<Self, AnalyticError> {
        let quadratic = QuadraticCoefficients::appendix_b(coefficients, orbit, equilibrium, form);
        let decoupling = Decoupling::new(&quadratic)?;
        let frequencies =
            Modes::from_array(paper::frequencies_rad_per_year(coefficients, &decoupling)?);
        Ok(Self {
            appendix_b: form,
            quadratic,
            decoupling,
            frequencies_rad_per_year: frequencies,
            periods_years: frequencies.periods_from_frequencies(),
        })
    }
}

/// The exact route: Hessian of the averaged Hamiltonian and its eigenfrequencies.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ExactRoute {
    /// The Hessian at the equilibrium in z = (σ, ρ, ξq, P, R, ηq) (automatic
    /// differentiation).
    pub hessian: [[f64; 6]; 6],
    /// The largest |∂H/∂z_i| at the equilibrium (zero for an exact critical point).
    pub max_gradient: f64,
    /// The Hessian divided by 2n(1 + δs), in the layout of Table 4 \[tab:muga\].
    pub quadratic: QuadraticCoefficients,
    pub frequencies_rad_per_year: Modes,
    pub periods_years: Modes,
    /// The same frequencies from the finite-difference Hessian (the independent check).
    pub frequencies_finite_differences_rad_per_year: Modes,
}

impl ExactRoute {
    fn new(
        parameters: &SatelliteParameters,
        coefficients: &HamiltonianCoefficients,
        equilibrium: &Equilibrium,
    ) -> Result<Self, AnalyticError> {
        let hamiltonian = AveragedHamiltonian::new(parameters, coefficients);
        let z0 = [
            0.0,
            equilibrium.rho_star_rad,
            0.0,
            equilibrium.p_star,
            equilibrium.r_star,
            0.0,
        ];
        let d = hamiltonian.derivatives_ad(z0);
        let max_gradient = d.gradient.iter().fold(0.0_f64, |m, g| m.max(g.abs()));
        let hessian = d.hessian;
        let scale = 2.0 * coefficients.n_rad_per_year * (1.0 + coefficients.delta_s);
        use exact::{ETA_Q, P, R, RHO, SIGMA, XI_Q};
        let quadratic = QuadraticCoefficients {
            gamma_sigma_sigma: hessian[SIGMA][SIGMA] / scale,
            gamma_sigma_rho: hessian[SIGMA][RHO] / scale,
            gamma_rho_rho: hessian[RHO][RHO] / scale,
            gamma_qq: hessian[XI_Q][XI_Q] / scale,
            mu_sigma_sigma: hessian[P][P] / scale,
            mu_sigma_rho: hessian[P][R] / scale,
            mu_rho_rho: hessian[R][R] / scale,
            mu_qq: hessian[ETA_Q][ETA_Q] / scale,
        };
        let frequencies = Modes::from_array(exact::eigen_modes(&hessian)?.frequencies_rad_per_year);
        let fd = hamiltonian.hessian_finite_differences(z0, exact::DEFAULT_FD_STEPS);
        let frequencies_fd = Modes::from_array(exact::eigen_modes(&fd)?.frequencies_rad_per_year);
        Ok(Self {
            hessian,
            max_gradient,
            quadratic,
            frequencies_rad_per_year: frequencies,
            periods_years: frequencies.periods_from_frequencies(),
            frequencies_finite_differences_rad_per_year: frequencies_fd,
        })
    }
}

/// Everything Sect. 3 computes, for one parameter set.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct AnalyticTheory {
    pub parameters: SatelliteParameters,
    pub coefficients: HamiltonianCoefficients,
    pub orbit: OrbitCoefficients,
    pub equilibrium: Equilibrium,
    /// Appendix B as printed: the paper's tables.
    pub paper_formulas: FormulaRoute,
    /// Appendix B with its errors corrected.
    pub corrected_formulas: FormulaRoute,
    pub exact: ExactRoute,
}

impl AnalyticTheory {
    /// Runs both routes. Validates the parameters first.
    pub fn new(parameters: &SatelliteParameters) -> Result<Self, AnalyticError> {
        let coefficients = HamiltonianCoefficients::new(parameters)?;
        let orbit = OrbitCoefficients::from_sin_half_inclination(parameters.sin_half_inclination);
        let equilibrium = paper::solve_equilibrium(parameters, &coefficients, &orbit)?;
        let paper_formulas =
            FormulaRoute::new(&coefficients, &orbit, &equilibrium, AppendixB::AsPrinted)?;
        let corrected_formulas =
            FormulaRoute::new(&coefficients, &orbit, &equilibrium, AppendixB::Corrected)?;
        let exact = ExactRoute::new(parameters, &coefficients, &equilibrium)?;
        Ok(Self {
            parameters: parameters.clone(),
            coefficients,
            orbit,
            equilibrium,
            paper_formulas,
            corrected_formulas,
            exact,
        })
    }
}
