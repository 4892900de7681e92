//! The closed forms of the paper (Sect. 3 and Appendices A and B), the "paper formulas"
//! route.
//!
//! Appendix B is implemented twice, selected by [`AppendixB`]:
//! * [`AppendixB::AsPrinted`]: exactly as printed, which reproduces Tables 4 \[tab:muga\],
//!   5 \[tab:decoupl\] and 6 \[tab:frek\];
//! * [`AppendixB::Corrected`]: with the errors found by comparing each coefficient with
//!   the exact Hessian of the averaged Hamiltonian (see `exact.rs`):
//!   1. eq. (B.2) \[equ:gsigrho\], γσρ: the b3 term must be `2 b3 sin²K*`, not `b3 sin²K*`
//!      (∂²/∂σ∂ρ of b3 sin²K cos(2σ+2ρ) is −4 b3 sin²K, and γσρ is half of it over 2);
//!   2. eqs. (B.5) \[equ:msigsig\], (B.4) \[equ:gqq\], (B.8) \[equ:mqq\]: the free-rotation parts (the ½ of μσσ and the
//!      ½ (γ1 ± γ2)/(1 ∓ γ1 ± γ2) of γqq and μqq) come from the kinetic energy T, which
//!      in eq. (21) \[equ:hamilton\] does not carry the factor (1 + δs); dividing 𝒩 by n(1 + δs) in
//!      eq. (39) \[equ:N\] therefore divides them by (1 + δs). The paper omits that division.
//!      Also the free-rotation part of γqq, μqq is proportional to P* (T = n P ρq²/… in
//!      eq. (7) \[equ:Tandomod\]), which the paper drops; it matters only when P* ≠ 1 (Ω̇ ≠ 0).
//!   3. eq. (B.5) \[equ:msigsig\], μσσ: the b4 term must have (1 + cos K*)² in the denominator, not
//!      (1 + cos K*), and the b5 term is 3 b5 (1 − cos K*)², not 3 b5 (found term by term
//!      against ½ ∂²/∂P²; invisible for Titan, 2e-8 relative on μσσ at sin(I/2) = 0.1).
//!   4. eqs. (B.4) \[equ:gqq\], (B.8) \[equ:mqq\] away from K* = I (Ω̇ ≠ 0): the perturbative part of γqq needs a
//!      factor 1/P*, and μqq misses the perturbative term (δ1 − δ2)(sin²ε/2 −
//!      (1 − cos ε)²/8)/P*, ε = K* − I (derived in the code below; zero for Titan).

use super::AnalyticError;
use crate::constants::{HamiltonianCoefficients, SatelliteParameters};
use serde::Serialize;
use std::f64::consts::PI;

/// Which form of Appendix B to use.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum AppendixB {
    /// As printed in the paper (reproduces its tables).
    AsPrinted,
    /// With the paper's errors corrected (agrees with the exact Hessian).
    Corrected,
}

/// The coefficients a_i and b_i of eq. (31) \[equ:hamsimp\], Appendix A, Table 3 \[tab:ab\], as functions
/// of γ = sin(I/2) (the right-hand forms of eqs. (A.1) \[equ:a1\]…(A.8) \[equ:b5\]).
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct OrbitCoefficients {
    pub a1: f64,
    pub a2: f64,
    pub a3: f64,
    pub b1: f64,
    pub b2: f64,
    pub b3: f64,
    pub b4: f64,
    pub b5: f64,
}

impl OrbitCoefficients {
    /// Appendix A, eqs. (A.1) \[equ:a1\]–(A.8) \[equ:b5\], from γ = sin(I/2).
    pub fn from_sin_half_inclination(gamma: f64) -> Self {
        let g2 = gamma * gamma;
        let root = (1.0 - g2).sqrt();
        Self {
            a1: -0.5 + 3.0 * g2 - 3.0 * g2 * g2,
            a2: 2.0 * gamma * root * (1.0 - 2.0 * g2),
            a3: 0.5 * g2 * (1.0 - g2),
            b1: 0.25 * (1.0 - g2) * (1.0 - g2),
            b2: gamma * (1.0 - g2) * root,
            b3: 1.5 * g2 * (1.0 - g2),
            b4: gamma * g2 * root,
            b5: 0.25 * g2 * g2,
        }
    }

    /// Appendix A, the left-hand (trigonometric) forms of eqs. (A.1) \[equ:a1\]–(A.8) \[equ:b5\], from I. Used as
    /// a check of the γ forms. b1, b4 and b5 are rewritten with 1 ± cos I as
    /// 2 cos²(I/2), 2 sin²(I/2) (algebraically identical), because (1 − 2 cos I + cos²I)
    /// loses half the digits in f64.
    pub fn from_inclination(inclination_rad: f64) -> Self {
        let (s, c) = inclination_rad.sin_cos();
        let s2 = (2.0 * inclination_rad).sin();
        let one_minus_c = 2.0 * (0.5 * inclination_rad).sin().powi(2);
        let one_plus_c = 2.0 * (0.5 * inclination_rad).cos().powi(2);
        Self {
            a1: 0.5 * s * s - 0.25 * (1.0 + c * c),
            a2: 0.5 * s2,
            a3: s * s / 8.0,
            b1: one_plus_c * one_plus_c / 16.0,
            b2: (2.0 * s + s2) / 8.0,
            b3: 3.0 / 8.0 * s * s,
            b4: s * one_minus_c / 4.0,
            b5: one_minus_c * one_minus_c / 16.0,
        }
    }

    /// Δ(K) of eq. (34) \[equ:gd\].
    pub fn delta_of_k(&self, c: &HamiltonianCoefficients, k_rad: f64) -> f64 {
        let (s, co) = k_rad.sin_cos();
        let (s2, c2) = (2.0 * k_rad).sin_cos();
        c.delta1 * (self.a1 * s2 + self.a2 * c2 + 2.0 * self.a3 * s2)
            + c.delta2
                * (-2.0 * self.b1 * s * (1.0 + co)
                    + self.b2 * (co + c2)
                    + self.b3 * s2
                    + self.b4 * (co - c2)
                    + 2.0 * self.b5 * s * (1.0 - co))
    }

    /// dΔ/dK, for Newton's method.
    fn delta_derivative(&self, c: &HamiltonianCoefficients, k_rad: f64) -> f64 {
        let (s, co) = k_rad.sin_cos();
        let (s2, c2) = (2.0 * k_rad).sin_cos();
        c.delta1 * (2.0 * (self.a1 + 2.0 * self.a3) * c2 - 2.0 * self.a2 * s2)
            + c.delta2
                * (-2.0 * self.b1 * (co + c2)
                    + self.b2 * (-s - 2.0 * s2)
                    + 2.0 * self.b3 * c2
                    + self.b4 * (-s + 2.0 * s2)
                    + 2.0 * self.b5 * (co - c2))
    }
}

/// The Cassini state (σ = ρ = 0, no wobble): the solution of E1 = E2 = 0.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Equilibrium {
    /// K*, the obliquity of the angular momentum on the planet's equator, rad (eq. (35) \[equ:Kstar\]).
    /// Negative K* is the Cassini state on the other side of the orbit normal: the same
    /// geometry as |K*| with ρ* = π (eq. (31) \[equ:hamsimp\] is invariant under (K, ρ) → (−K, ρ + π)).
    pub k_star_rad: f64,
    /// ρ* = 0 for K* ≥ 0, π for K* < 0, rad.
    pub rho_star_rad: f64,
    /// P* = G/(nC) (eq. (36) \[equ:Pstar\]).
    pub p_star: f64,
    /// R* = P*(1 − cos K*) = 2 P* sin²(K*/2) (eq. (37) \[equ:Rstar\]).
    pub r_star: f64,
    /// The approximation of eq. (38) \[equ:hs\]: K* ≈ (δ1 + δ2)/(δ1 + δ2 − Ω̇/n) I.
    pub k_hs_rad: f64,
    /// The orbital inclination I = 2 asin γ, rad.
    pub inclination_rad: f64,
    /// Every root K ∈ (−π, π) of E1 = E2 = 0 found (the Cassini states), rad, ascending.
    pub all_roots_k_rad: Vec<f64>,
}

/// Solves E1 = 0, E2 = 0 (eqs. (32) \[equ:dhsdp2\], (33) \[equ:dhsdr2\] with Δ of eq. (34) \[equ:gd\]) for any node rate.
///
/// Eliminating Δ between E1 and E2 gives P = 1 − (Ω̇/n)(1 − cos K) exactly, which leaves
/// one equation in K:  f(K) = Ω̇ P(K) sin K + (1 + δs) n Δ(K) = 0.
/// All sign changes of f on a fine grid of (−π, π) are bracketed and refined (bisection,
/// then Newton polishing); the root returned as K* is the one closest to the estimate of
/// eq. (38) \[equ:hs\] (the Cassini state 1 continued from K = I at Ω̇ = 0), or to I when eq. (38) is
/// singular (δ1 + δ2 = Ω̇/n) or outside (−π, π).
pub fn solve_equilibrium(
    parameters: &SatelliteParameters,
    coefficients: &HamiltonianCoefficients,
    orbit: &OrbitCoefficients,
) -> Result<Equilibrium, AnalyticError> {
    let n = coefficients.n_rad_per_year;
    let node_rate = parameters.node_rate_rad_per_year;
    let inclination_rad = parameters.inclination_rad();
    let one_ds = 1.0 + coefficients.delta_s;
    let p_of_k = |k: f64| 1.0 - node_rate / n * 2.0 * (0.5 * k).sin().powi(2);
    let f =
        |k: f64| node_rate * p_of_k(k) * k.sin() + one_ds * n * orbit.delta_of_k(coefficients, k);
    let df = |k: f64| {
        let dp = -node_rate / n * k.sin();
        node_rate * (dp * k.sin() + p_of_k(k) * k.cos())
            + one_ds * n * orbit.delta_derivative(coefficients, k)
    };

    // Grid with quadratic spacing: fine near K = 0, where Titan-like states sit.
    const GRID: usize = 4000;
    let mut nodes: Vec<f64> = (1..GRID)
        .flat_map(|i| {
            let k = PI * (i as f64 / GRID as f64).powi(2);
            [k, -k]
        })
        .collect();
    // Make the analytic root K = I at Ω̇ = 0 a grid node, so that it is found exactly.
    let d12 = coefficients.delta1 + coefficients.delta2;
    let k_hs_rad = d12 / (d12 - node_rate / n) * inclination_rad;
    nodes.push(inclination_rad);
    nodes.sort_by(|a, b| a.total_cmp(b));
    let mut roots = Vec::new();
    let mut previous: Option<(f64, f64)> = None;
    for &k in &nodes {
        let fk = f(k);
        if fk == 0.0 {
            roots.push(k);
            previous = Some((k, fk));
            continue;
        }
        if let Some((k0, f0)) = previous {
            if f0 != 0.0 && f0.signum() != fk.signum() {
                roots.push(refine_root(&f, k0, k, f0));
            }
        }
        previous = Some((k, fk));
    }
    // Newton polish (quadratic convergence from a bracketed root, guarded).
    for root in roots.iter_mut() {
        for _ in 0..3 {
            let d = df(*root);
            if d == 0.0 {
                break;
            }
            let step = f(*root) / d;
            if !step.is_finite() || step.abs() > 1e-8 * root.abs().max(1e-300) {
                break;
            }
            *root -= step;
        }
    }
    roots.dedup_by(|a, b| (*a - *b).abs() <= 1e-14 * b.abs());
    // P = G/(nC) must be positive (it is not for large K when Ω̇/n is large).
    roots.retain(|&k| p_of_k(k) > 0.0);
    if roots.is_empty() {
        return Err(AnalyticError::NoEquilibrium {
            node_rate_rad_per_year: node_rate,
        });
    }
    let target = if k_hs_rad.is_finite() && k_hs_rad.abs() < PI {
        k_hs_rad
    } else {
        inclination_rad
    };
    let k_star_rad = *roots
        .iter()
        .min_by(|a, b| (*a - target).abs().total_cmp(&(*b - target).abs()))
        .expect("roots is not empty");
    let p_star = p_of_k(k_star_rad);
    let r_star = 2.0 * p_star * (0.5 * k_star_rad).sin().powi(2);
    Ok(Equilibrium {
        k_star_rad,
        rho_star_rad: if k_star_rad < 0.0 { PI } else { 0.0 },
        p_star,
        r_star,
        k_hs_rad,
        inclination_rad,
        all_roots_k_rad: roots,
    })
}

/// Bisection on a sign change down to adjacent floating-point numbers.
fn refine_root(f: &impl Fn(f64) -> f64, mut lo: f64, mut hi: f64, mut f_lo: f64) -> f64 {
    for _ in 0..200 {
        let mid = 0.5 * (lo + hi);
        if mid <= lo || mid >= hi {
            break;
        }
        let f_mid = f(mid);
        if f_mid == 0.0 {
            return mid;
        }
        if f_mid.signum() == f_lo.signum() {
            lo = mid;
            f_lo = f_mid;
        } else {
            hi = mid;
        }
    }
    0.5 * (lo + hi)
}

/// The coefficients of the quadratic Hamiltonian 𝒩/(n(1+δs)) of eq. (39) \[equ:N\], Table 4 \[tab:muga\].
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct QuadraticCoefficients {
    pub gamma_sigma_sigma: f64,
    pub gamma_sigma_rho: f64,
    pub gamma_rho_rho: f64,
    pub gamma_qq: f64,
    pub mu_sigma_sigma: f64,
    pub mu_sigma_rho: f64,
    pub mu_rho_rho: f64,
    pub mu_qq: f64,
}

impl QuadraticCoefficients {
    /// Appendix B, eqs. (B.1) \[equ:gsigsig\]–(B.8) \[equ:mqq\], as printed or corrected (see the module doc).
    pub fn appendix_b(
        coefficients: &HamiltonianCoefficients,
        orbit: &OrbitCoefficients,
        equilibrium: &Equilibrium,
        form: AppendixB,
    ) -> Self {
        let (d1, d2) = (coefficients.delta1, coefficients.delta2);
        let (g1, g2) = (coefficients.gamma1, coefficients.gamma2);
        let OrbitCoefficients {
            a1,
            a2,
            a3,
            b1,
            b2,
            b3,
            b4,
            b5,
        } = *orbit;
        let k = equilibrium.k_star_rad;
        let p2 = equilibrium.p_star * equilibrium.p_star;
        let (s, c) = k.sin_cos();
        let one_m_c = 2.0 * (0.5 * k).sin().powi(2); // 1 − cos K*, without cancellation
        let s2k = (2.0 * k).sin();
        let c2k = (2.0 * k).cos();
        let (b3_in_sigma_rho, kinetic_scale, kinetic_p) = match form {
            AppendixB::AsPrinted => (1.0, 1.0, 1.0),
            AppendixB::Corrected => (2.0, 1.0 / (1.0 + coefficients.delta_s), equilibrium.p_star),
        };

        // eq. (B.1) [equ:gsigsig]
        let gamma_sigma_sigma = -2.0
            * d2
            * (b1 * (1.0 + c).powi(2)
                + b2 * s * (1.0 + c)
                + b3 * s * s
                + b4 * s * one_m_c
                + b5 * one_m_c * one_m_c);
        // eq. (B.2) [equ:gsigrho]; printed with b3 where 2 b3 is right (see module doc).
        let gamma_sigma_rho = -d2
            * (b2 * s * (1.0 + c)
                + b3_in_sigma_rho * b3 * s * s
                + 3.0 * b4 * s * one_m_c
                + 4.0 * b5 * one_m_c * one_m_c);
        // eq. (B.3) [equ:grhorho]
        let gamma_rho_rho = -(d1 * (0.25 * a2 * s2k + 4.0 * a3 * s * s)
            + d2 * (0.5 * b2 * s * (1.0 + c)
                + 2.0 * b3 * s * s
                + 4.5 * b4 * s * one_m_c
                + 8.0 * b5 * one_m_c * one_m_c));
        // eq. (B.4) [equ:gqq]. Its perturbative part is −(δ1 + δ2)(m1 − m3)/P* with m_i = ⟨d_i²⟩ the
        // λ-averages of Saturn's direction d in the wobble-free body frame at the Cassini
        // state: d = (cos²λ + cos ε sin²λ, (cos ε − 1) sinλ cosλ, −sin ε sinλ), ε = K* − I,
        // so m1 = (3 + 2cos ε + 3cos²ε)/8, m2 = (1 − cos ε)²/8, m3 = sin²ε/2; the paper's
        // cos ε/4 + 7/16 cos 2ε + 5/16 is exactly m1 − m3. The corrected form adds 1/P*.
        let i = equilibrium.inclination_rad;
        let eps = k - i;
        let (sin_eps, cos_eps) = eps.sin_cos();
        let one_m_cos_eps = 2.0 * (0.5 * eps).sin().powi(2);
        let (pert_p, include_mu_qq_perturbation) = match form {
            AppendixB::AsPrinted => (1.0, false),
            AppendixB::Corrected => (1.0 / equilibrium.p_star, true),
        };
        let gamma_qq = kinetic_scale * kinetic_p * 0.5 * (g1 + g2) / (1.0 - g1 - g2)
            - pert_p * (d1 + d2) * (0.25 * cos_eps + 7.0 / 16.0 * (2.0 * eps).cos() + 5.0 / 16.0);
        // eq. (B.5) [equ:msigsig]. Corrected: ½ ∂²/∂P² of b4 sinK(1 − cosK) and b5 (1 − cosK)² at
        // fixed R (cos K = 1 − R/P) are (1 − c) s (1 + 8c + 6c²)/(2(1 + c)²) and
        // 3(1 − c)² over P²; the paper prints (1 + c) for (1 + c)² and 3 b5 for
        // 3 b5 (1 − c)². Both are negligible for Titan (b4, b5 ~ γ³, γ⁴) but not for large I.
        let (b4_power, b5_factor) = match form {
            AppendixB::AsPrinted => (1, 1.0),
            AppendixB::Corrected => (2, one_m_c * one_m_c),
        };
        let mu_sigma_sigma = kinetic_scale * 0.5
            + d1 / p2
                * ((a1 + 2.0 * a3) * one_m_c * (3.0 * c - 1.0)
                    + 0.5 * a2 * s / (1.0 + c).powi(2)
                        * (6.0 * c.powi(3) + 4.0 * c * c - 5.0 * c - 2.0))
            + d2 / p2
                * (b1 * (3.0 * c + 1.0) * (-one_m_c)
                    + 1.5 * b2 * s * c2k / (1.0 + c)
                    + b3 * one_m_c * (3.0 * c - 1.0)
                    + 0.5 * b4 * one_m_c / (1.0 + c).powi(b4_power)
                        * s
                        * (1.0 + 8.0 * c + 6.0 * c * c)
                    + 3.0 * b5 * b5_factor);
        // eq. (B.6) [equ:msigrho]
        let mu_sigma_rho = d1 / p2
            * ((a1 + 2.0 * a3) * (1.0 - 2.0 * c)
                + 0.5 * a2 * (1.0 + 4.0 * c - 2.0 * c * c - 4.0 * c.powi(3)) / (s * (1.0 + c)))
            + d2 / p2
                * (2.0 * b1 * c - b2 * (4.0 * c * c - c - 2.0) / (2.0 * s) - b3 * (2.0 * c - 1.0)
                    + 0.5 * b4 * c / s * (-one_m_c) / (c + 1.0) * (4.0 * c + 5.0)
                    - 2.0 * b5 * s * s / (1.0 + c));
        // eq. (B.7) [equ:mrhorho]
        let s3 = s.powi(3);
        let mu_rho_rho = -d1 / p2 * (a1 + 0.5 * a2 * (3.0 * c - 2.0 * c.powi(3)) / s3 + 2.0 * a3)
            + d2 / p2
                * (b1 + 0.5 * b2 * (2.0 * c.powi(3) - 3.0 * c - 1.0) / s3
                    - b3
                    - 0.5 * b4 * (1.0 - 3.0 * c + 2.0 * c.powi(3)) / s3
                    + b5);
        // eq. (B.8) [equ:mqq]. The paper has the free-rotation part only; the perturbation adds
        // (δ1 − δ2)(m3 − m2)/P* (same m_i as for γqq), which vanishes at K* = I.
        let mu_qq_perturbation = if include_mu_qq_perturbation {
            (d1 - d2) * (0.5 * sin_eps * sin_eps - one_m_cos_eps * one_m_cos_eps / 8.0)
                / equilibrium.p_star
        } else {
            0.0
        };
        let mu_qq =
            kinetic_scale * kinetic_p * 0.5 * (g1 - g2) / (1.0 - g1 + g2) + mu_qq_perturbation;
        Self {
            gamma_sigma_sigma,
            gamma_sigma_rho,
            gamma_rho_rho,
            gamma_qq,
            mu_sigma_sigma,
            mu_sigma_rho,
            mu_rho_rho,
            mu_qq,
        }
    }

    /// The coefficients as (name, value) in the order of Table 4 \[tab:muga\].
    pub fn named(&self) -> [(&'static str, f64); 8] {
        [
            ("gamma_sigma_sigma", self.gamma_sigma_sigma),
            ("gamma_sigma_rho", self.gamma_sigma_rho),
            ("gamma_rho_rho", self.gamma_rho_rho),
            ("gamma_qq", self.gamma_qq),
            ("mu_sigma_sigma", self.mu_sigma_sigma),
            ("mu_sigma_rho", self.mu_sigma_rho),
            ("mu_rho_rho", self.mu_rho_rho),
            ("mu_qq", self.mu_qq),
        ]
    }
}

/// The untangled Hamiltonian of eq. (41) \[equ:nuntang\], Table 5 \[tab:decoupl\].
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Decoupling {
    pub zeta: [f64; 3],
    pub psi: [f64; 3],
    pub alpha: f64,
    pub beta: f64,
}

impl Decoupling {
    /// α and β that cancel both cross terms x1 x2 and y1 y2 of 𝒩 in the variables of
    /// Sect. 3.2, then ζ_i, ψ_i of eqs. (42) \[equ:zeta1\]–(47) \[equ:psi3\].
    ///
    /// Substituting ξσ = x1 − β x2, ξρ = α x1 + (1 − αβ) x2, ησ = (1 − αβ) y1 − α y2,
    /// ηρ = β y1 + y2 into eq. (39) \[equ:N\], the cross terms vanish when
    ///   F(α, β) = −β γσσ + (1 − 2αβ) γσρ + α(1 − αβ) γρρ = 0,
    ///   G(α, β) = −α(1 − αβ) μσσ + (1 − 2αβ) μσρ + β μρρ = 0.
    /// Solved by Newton's method from α = β = 0 (the solution is O(γσρ/γσσ, μσρ/μσσ)).
    pub fn new(q: &QuadraticCoefficients) -> Result<Self, AnalyticError> {
        let (gss, gsr, grr) = (q.gamma_sigma_sigma, q.gamma_sigma_rho, q.gamma_rho_rho);
        let (mss, msr, mrr) = (q.mu_sigma_sigma, q.mu_sigma_rho, q.mu_rho_rho);
        let residual = |a: f64, b: f64| {
            (
                -b * gss + (1.0 - 2.0 * a * b) * gsr + a * (1.0 - a * b) * grr,
                -a * (1.0 - a * b) * mss + (1.0 - 2.0 * a * b) * msr + b * mrr,
            )
        };
        let (mut alpha, mut beta) = (0.0_f64, 0.0_f64);
        // Newton converges quadratically in a few steps; a fixed count avoids a relative
        // step test, which α (a strongly cancelling quantity) may never pass in f64.
        for _ in 0..20 {
            let (f, g) = residual(alpha, beta);
            // Jacobian of (F, G) in (α, β).
            let fa = -2.0 * beta * gsr + (1.0 - 2.0 * alpha * beta) * grr;
            let fb = -gss - 2.0 * alpha * gsr - alpha * alpha * grr;
            let ga = -(1.0 - 2.0 * alpha * beta) * mss - 2.0 * beta * msr;
            let gb = alpha * alpha * mss - 2.0 * alpha * msr + mrr;
            let det = fa * gb - fb * ga;
            if det == 0.0 || !det.is_finite() {
                break;
            }
            alpha -= (f * gb - fb * g) / det;
            beta -= (fa * g - f * ga) / det;
        }
        let (f, g) = residual(alpha, beta);
        let f_scale = (gss * beta).abs() + gsr.abs() + (grr * alpha).abs();
        let g_scale = (mss * alpha).abs() + msr.abs() + (mrr * beta).abs();
        if !(f.abs() <= 1e-12 * f_scale && g.abs() <= 1e-12 * g_scale) {
            return Err(AnalyticError::Decoupling { alpha, beta });
        }
        let omab = 1.0 - alpha * beta;
        let zeta = [
            gss + 2.0 * gsr * alpha + grr * alpha * alpha,
            gss * beta * beta - 2.0 * beta * omab * gsr + grr * omab * omab,
            q.gamma_qq,
        ];
        let psi = [
            mss * omab * omab + 2.0 * beta * omab * msr + beta * beta * mrr,
            alpha * alpha * mss - 2.0 * alpha * msr + mrr,
            q.mu_qq,
        ];
        Ok(Self {
            zeta,
            psi,
            alpha,
            beta,
        })
    }
}

/// ω_u, ω_v, ω_w of eqs. (52) \[equ:omegu\]–(54) \[equ:omegw\]: ω_i = 2 n sqrt(ψ_i ζ_i) (1 + δs), rad/yr.
pub fn frequencies_rad_per_year(
    coefficients: &HamiltonianCoefficients,
    decoupling: &Decoupling,
) -> Result<[f64; 3], AnalyticError> {
    let scale = 2.0 * coefficients.n_rad_per_year * (1.0 + coefficients.delta_s);
    let mut out = [0.0; 3];
    for (i, o) in out.iter_mut().enumerate() {
        let product = decoupling.psi[i] * decoupling.zeta[i];
        if product.is_nan() || product <= 0.0 {
            return Err(AnalyticError::Unstable {
                mode: ["u", "v", "w"][i],
                value: product,
            });
        }
        *o = scale * product.sqrt();
    }
    Ok(out)
}
