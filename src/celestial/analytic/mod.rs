//! The analytical theory of Sect. 3 of Noyelles, Lemaître & Vienne (2008): the Cassini
//! state of a synchronous triaxial satellite on a circular, inclined orbit with node rate
//! Ω̇, and the frequencies of the three free librations around it.
//!
//! Two routes, side by side:
//! * **paper formulas** ([`paper`]): Appendix A (a_i, b_i), eqs. (dhsdp2), (dhsdr2), (gd)
//!   for the equilibrium, Appendix B (γ_xx, μ_xx), the untangling α, β, ζ_i, ψ_i and
//!   eqs. (omegu)–(omegw). [`AppendixB::AsPrinted`] reproduces the paper's tables;
//!   [`AppendixB::Corrected`] fixes the errors found below.
//! * **exact** ([`exact`]): the averaged Hamiltonian built from the five rotations of
//!   eq. (passage) and the free rotation from A, B, C, its Hessian at the equilibrium by
//!   automatic differentiation, and the eigenfrequencies of the linearised flow; checked by
//!   finite differences in another chart.
//!
//! # What is wrong in Appendix B (measured for Titan, C/MR² = 0.31; see `tests/analytic.rs`)
//! Each coefficient of eq. (N) was compared with the exact Hessian (divided by
//! 2n(1 + δs)). γσσ, γρρ, μσρ and μρρ agree to round-off. The others do not:
//! * γσρ (eq. gsigrho): relative error 4.7e-5; the b3 term must be 2 b3 sin²K*.
//! * μσσ (eq. msigsig): relative error 9.2e-5 = δs; its ½ (from nP²/2) must be ½/(1 + δs).
//! * γqq (eq. gqq): relative error 2.3e-5; its free-rotation part must be divided by
//!   (1 + δs) (the perturbative part −(δ1 + δ2)(…) is right).
//! * μqq (eq. mqq): relative error 9.2e-5 = δs; same cause.
//!
//! With these corrections the formulas agree with the exact route to round-off. The
//! effect on the periods (paper formulas vs exact): T_u −4.6e-5, T_v −2.5e-9 (through γσρ
//! only), T_w −5.8e-5 relative (2.09451 vs 2.09460, 167.36642435 vs 167.36642476,
//! 306.624 vs 306.642 years).

pub mod exact;
pub mod paper;
pub mod paper_tables;
pub mod scalar;

pub use exact::{AveragedHamiltonian, EigenModes};
pub use paper::{AppendixB, Decoupling, Equilibrium, OrbitCoefficients, QuadraticCoefficients};

use crate::celestial::constants::{HamiltonianCoefficients, ParametersError, SatelliteParameters};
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
    /// The Hessian divided by 2n(1 + δs), in the layout of Table `tab:muga`.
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
