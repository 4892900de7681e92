//! The Hamiltonian of Titan's rotation, eq. (21) \[equ:hamilton\] of Noyelles, Lemaître & Vienne
//! (2008), and Hamilton's equations derived from it by hand.
//!
//! # Variables
//! The modified Andoyer variables of Sect. 2.1, momenta normalised by nC and time in
//! Julian years: (p, P), (r, R), (ξq, ηq) with ξq the coordinate and ηq the momentum
//! (dξq ∧ dηq = dq ∧ dQ/(nC), so the pair is canonical). The Hamiltonian is in rad/yr.
//!
//! # The state vector
//! The integrated state is `y = [p − n t, P, r, R, ξq, ηq]` (see [`STATE_DIMENSION`]).
//! The first component is p minus the uniform rotation n·t of the Hamiltonian's scale
//! n; p itself grows to 1.3e6 rad over the run, and integrating it directly would lose
//! ~1e-10 rad per step to rounding (a 1e-6 rad random walk over 56 million steps). The
//! reduction is the canonical change p' = p − n t with H' = H − nP, so Hamilton's
//! equations are unchanged except dp'/dt = ∂H/∂P − n.
//!
//! # Singularities
//! None at J = 0 (the wobble pair is Cartesian). The pair (r, R) is polar: K = 0 (the
//! angular momentum on Saturn's equator pole) is singular, as in the paper's variables;
//! Titan's K stays near 0.011–0.016 rad.
//!
//! # Departures from the printed equations (typos)
//! * Eq. (16) \[equ:VsnC\] prints the factor (d/d0)³; eq. (15) \[equ:Vsatudevxyd0\] and eq. (21) \[equ:hamilton\] have
//!   (d0/d)³, which is what V ∝ 1/d³ requires. [`DistanceFactor::D0OverD`] (the default)
//!   implements (d0/d)³; [`DistanceFactor::PrintedVsnC`] keeps the printed (d/d0)³.
//! * Eq. (7) \[equ:Tandomod\], repeated in eq. (21) \[equ:hamilton\], prints the free rotation as
//!   (nP/8)(4 − ξq² − ηq²)[…]. Substituting G = nCP, L = G − Q, Q = nC(ξq² + ηq²)/2,
//!   sin² l = ξq²/(ξq² + ηq²) into eq. (6) \[equ:Tando\] gives instead
//!   nP²/2 + (n/8)(4P − ξq² − ηq²)[(γ1+γ2)/(1−γ1−γ2) ξq² + (γ1−γ2)/(1−γ1+γ2) ηq²]
//!   (derivation in `FreeRotation::Derived`). The two agree at P = 1 and differ by
//!   O(ξq⁴ (P − 1)) in H, O(ξq⁴) in ∂H/∂P. [`FreeRotation::Derived`] is the default;
//!   [`FreeRotation::PrintedTandomod`] keeps the printed form.

use super::scalar::Scalar;
use crate::constants::HamiltonianCoefficients;
use crate::ephemeris::{OrbitAngles, OrbitState};

/// Length of the state vector `[p − n t, P, r, R, ξq, ηq]`.
pub const STATE_DIMENSION: usize = 6;

/// The kinetic energy of the free rotation (eq. (6) \[equ:Tando\] in modified Andoyer variables).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum FreeRotation {
    /// T/(nC) = nP²/2 + (n/8)(4P − ξq² − ηq²)[α ξq² + β ηq²], derived from eq. (6) \[equ:Tando\]:
    /// with Q' = (ξq² + ηq²)/2, G² − L² = (nC)² Q'(2P − Q'), sin² l = ξq²/(2Q'),
    /// cos² l = ηq²/(2Q'), C/A − 1 = α = (γ1+γ2)/(1−γ1−γ2), C/B − 1 = β =
    /// (γ1−γ2)/(1−γ1+γ2). The default.
    #[default]
    Derived,
    /// T/(nC) = nP²/2 + (nP/8)(4 − ξq² − ηq²)[α ξq² + β ηq²], as printed in eqs.
    /// (7) \[equ:Tandomod\] and (21) \[equ:hamilton\].
    PrintedTandomod,
}

/// The distance factor of Saturn's tidal potential.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum DistanceFactor {
    /// (d0/d)³ (1 + δs (d0/d)²), eqs. (15) \[equ:Vsatudevxyd0\], (19) \[equ:vo\] and (21) \[equ:hamilton\]. The default.
    #[default]
    D0OverD,
    /// (d/d0)³ (1 + δs (d0/d)²): the printed eq. (16) \[equ:VsnC\] with the oblateness term of
    /// eq. (21) \[equ:hamilton\]. Physically wrong; kept for variant runs.
    PrintedVsnC,
}

/// Which of the printed forms to use (see the module documentation).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, serde::Serialize, serde::Deserialize)]
pub struct ModelVariants {
    /// By default, [`FreeRotation::Derived`].
    pub free_rotation: FreeRotation,
    /// By default, [`DistanceFactor::D0OverD`].
    pub distance_factor: DistanceFactor,
}

/// Saturn as the rotation model sees it at one instant: its unit direction from Titan in
/// the inertial (TASS) frame and the scalar distance factor of the potential.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Forcing {
    /// Unit vector from Titan to Saturn, inertial frame (eq. (22) \[equ:vecei\], but from the
    /// ephemeris' true position rather than the circular model's x_i, y_i, z_i).
    pub direction: [f64; 3],
    /// (d0/d)³ (1 + δs (d0/d)²), or the printed variant.
    pub distance_factor: f64,
}

/// sin and cos of p and r, the two angles of the state that enter eq. (26) \[equ:passage\]. The
/// hot path ([`super::RotationSystem`]) gets them cheaply from cached neighbours;
/// [`RotationModel::angles`] computes them directly.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Angles<S> {
    /// sin p.
    pub sin_p: S,
    /// cos p.
    pub cos_p: S,
    /// sin r.
    pub sin_r: S,
    /// cos r.
    pub cos_r: S,
}

/// The canonical state in the paper's variables (p not reduced).
#[derive(Debug, Clone, Copy, PartialEq, Default, serde::Serialize, serde::Deserialize)]
pub struct RotationState {
    /// p = l + g + h, rad.
    pub p_rad: f64,
    /// P = G/(nC).
    pub big_p: f64,
    /// r = −h, rad.
    pub r_rad: f64,
    /// R = (G − H)/(nC) = P(1 − cos K).
    pub big_r: f64,
    /// ξq = sqrt(2Q/(nC)) sin q, the coordinate of the wobble pair.
    pub xi_q: f64,
    /// ηq = sqrt(2Q/(nC)) cos q, the momentum of the wobble pair.
    pub eta_q: f64,
}

/// The angles derived from a state and the orbit (Sect. 3.1 and 4.1).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct DerivedAngles {
    /// σ = p − λ6 + π, reduced to [−π, π), rad.
    pub sigma_rad: f64,
    /// ρ = r + Ω6, reduced to [−π, π), rad.
    pub rho_rad: f64,
    /// The obliquity K, cos K = 1 − R/P, rad.
    pub obliquity_k_rad: f64,
    /// The wobble J, cos J = 1 − (ξq² + ηq²)/(2P), rad.
    pub wobble_j_rad: f64,
}

/// Reduces an angle to [−π, π).
pub fn reduce_angle_rad(x: f64) -> f64 {
    use std::f64::consts::PI;
    (x + PI).rem_euclid(2.0 * PI) - PI
}

/// The rotation model: coefficients of eq. (21) \[equ:hamilton\] with everything the derivative
/// needs precomputed.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RotationModel {
    coefficients: HamiltonianCoefficients,
    variants: ModelVariants,
    /// n, rad/yr.
    n: f64,
    /// δ1 + δ2 and δ1 − δ2: V/(nC) = n f [(δ1+δ2) x² + (δ1−δ2) y²].
    c_x: f64,
    c_y: f64,
    /// (γ1+γ2)/(1−γ1−γ2) = (C − A)/A and (γ1−γ2)/(1−γ1+γ2) = (C − B)/B.
    alpha: f64,
    beta: f64,
}

impl RotationModel {
    /// The model with the given coefficients (Table 2 \[tab:coef\]) and variants.
    pub fn new(coefficients: HamiltonianCoefficients, variants: ModelVariants) -> Self {
        let (g1, g2) = (coefficients.gamma1, coefficients.gamma2);
        Self {
            coefficients,
            variants,
            n: coefficients.n_rad_per_year,
            c_x: coefficients.delta1 + coefficients.delta2,
            c_y: coefficients.delta1 - coefficients.delta2,
            alpha: (g1 + g2) / (1.0 - g1 - g2),
            beta: (g1 - g2) / (1.0 - g1 + g2),
        }
    }

    /// The coefficients.
    pub fn coefficients(&self) -> &HamiltonianCoefficients {
        &self.coefficients
    }

    /// The variants.
    pub fn variants(&self) -> ModelVariants {
        self.variants
    }

    /// The Hamiltonian's scale n (rad/yr), also the rate removed from p in the state.
    pub fn n_rad_per_year(&self) -> f64 {
        self.n
    }

    /// Saturn's unit direction and the distance factor from an ephemeris state.
    #[inline]
    pub fn forcing(&self, orbit: &OrbitState) -> Forcing {
        self.forcing_from(orbit.saturn_from_satellite_km, orbit.distance_km)
    }

    /// Saturn's unit direction and the distance factor from Saturn's position seen from
    /// Titan (km) and its norm d (km).
    #[inline]
    pub fn forcing_from(&self, saturn_from_satellite_km: [f64; 3], distance_km: f64) -> Forcing {
        let inv_d = 1.0 / distance_km;
        let s = saturn_from_satellite_km;
        let ratio = self.coefficients.d0_km * inv_d;
        let ratio2 = ratio * ratio;
        let cube = match self.variants.distance_factor {
            DistanceFactor::D0OverD => ratio2 * ratio,
            DistanceFactor::PrintedVsnC => 1.0 / (ratio2 * ratio),
        };
        Forcing {
            direction: [s[0] * inv_d, s[1] * inv_d, s[2] * inv_d],
            distance_factor: cube * (1.0 + self.coefficients.delta_s * ratio2),
        }
    }

    /// The state vector `[p − n t, P, r, R, ξq, ηq]` of a state at time t.
    pub fn to_vector(&self, t_years: f64, state: &RotationState) -> [f64; STATE_DIMENSION] {
        [
            state.p_rad - self.n * t_years,
            state.big_p,
            state.r_rad,
            state.big_r,
            state.xi_q,
            state.eta_q,
        ]
    }

    /// The state of a state vector at time t.
    pub fn from_vector(&self, t_years: f64, y: &[f64]) -> RotationState {
        RotationState {
            p_rad: y[0] + self.n * t_years,
            big_p: y[1],
            r_rad: y[2],
            big_r: y[3],
            xi_q: y[4],
            eta_q: y[5],
        }
    }

    /// σ, ρ, K and J of a state vector at time t (Sect. 3.1, 4.1).
    pub fn derived_angles(&self, t_years: f64, y: &[f64], orbit: &OrbitAngles) -> DerivedAngles {
        // λ6 − n t first, so that the large parts cancel exactly as far as possible.
        let lambda_reduced = orbit.mean_longitude_rad - self.n * t_years;
        let (big_p, big_r) = (y[1], y[3]);
        let m = y[4] * y[4] + y[5] * y[5];
        DerivedAngles {
            sigma_rad: reduce_angle_rad(y[0] - lambda_reduced + std::f64::consts::PI),
            rho_rad: reduce_angle_rad(y[2] + orbit.node_longitude_rad),
            // 1 − cos K = 2 sin²(K/2): accurate for small K.
            obliquity_k_rad: 2.0 * (0.5 * big_r / big_p).sqrt().asin(),
            wobble_j_rad: 2.0 * (0.25 * m / big_p).sqrt().asin(),
        }
    }

    /// Saturn's unit direction (x, y, z) in the body frame, eq. (26) \[equ:passage\]:
    /// R3(−l) R1(−J) R3(−g) R1(−K) R3(−h) = W(q, J) R3(−p) Kr(r, K) with
    /// W = R3(q) R1(−J) R3(−q) (rotation by −J about (cos q, sin q, 0)) and
    /// Kr = R3(−r) R1(−K) R3(r) (rotation by −K about (cos r, −sin r, 0)), using l = −q,
    /// h = −r, g = p + q + r. W is written in ξq, ηq (no singularity at J = 0).
    pub fn body_direction<S: Scalar>(&self, t_years: f64, y: &[S; 6], u: [f64; 3]) -> [S; 3] {
        let frame = Frame::new::<false>(y, u, self.angles(t_years, y));
        [frame.b[0], frame.b[1], frame.b[2]]
    }

    /// The Hamiltonian (eq. (21) \[equ:hamilton\], with the variants), rad/yr.
    pub fn hamiltonian<S: Scalar>(&self, t_years: f64, y: &[S; 6], forcing: &Forcing) -> S {
        let frame = Frame::new::<false>(y, forcing.direction, self.angles(t_years, y));
        let [bx, by, _] = frame.b;
        let potential =
            (bx * bx * self.c_x + by * by * self.c_y) * (self.n * forcing.distance_factor);
        self.free_rotation(y) + potential
    }

    fn free_rotation<S: Scalar>(&self, y: &[S; 6]) -> S {
        let (big_p, xi, eta) = (y[1], y[4], y[5]);
        let xi2 = xi * xi;
        let eta2 = eta * eta;
        let shape = xi2 * self.alpha + eta2 * self.beta;
        let spin = big_p * big_p * (0.5 * self.n);
        match self.variants.free_rotation {
            FreeRotation::Derived => spin + (big_p * 4.0 - xi2 - eta2) * shape * (self.n / 8.0),
            FreeRotation::PrintedTandomod => {
                spin + big_p * (S::constant(4.0) - xi2 - eta2) * shape * (self.n / 8.0)
            }
        }
    }

    /// sin and cos of p = `y[0] + n t` and r = `y[2]`, directly. p is formed by the
    /// addition formulas from `y[0]` and the exact product n t: adding them first would
    /// round p (up to 1.3e6 rad) to 1e-10 rad.
    #[inline]
    pub fn angles<S: Scalar>(&self, t_years: f64, y: &[S; 6]) -> Angles<S> {
        let (sin_phi, cos_phi) = y[0].sin_cos();
        let (sin_nt, cos_nt) = spin_phase(self.n, t_years);
        let (sin_r, cos_r) = y[2].sin_cos();
        Angles {
            sin_p: sin_phi * cos_nt + cos_phi * sin_nt,
            cos_p: cos_phi * cos_nt - sin_phi * sin_nt,
            sin_r,
            cos_r,
        }
    }

    /// Hamilton's equations for the state vector `[p − n t, P, r, R, ξq, ηq]`:
    /// (∂H/∂P − n, −∂H/∂p, ∂H/∂R, −∂H/∂r, ∂H/∂ηq, −∂H/∂ξq), derived by hand.
    #[inline]
    pub fn vector_field<S: Scalar>(&self, t_years: f64, y: &[S; 6], forcing: &Forcing) -> [S; 6] {
        self.vector_field_with_angles(y, forcing, self.angles(t_years, y))
    }

    /// [`RotationModel::vector_field`] with sin and cos of p and r supplied by the
    /// caller (they must be those of `y[0] + n t` and `y[2]`).
    #[inline(always)]
    pub fn vector_field_with_angles<S: Scalar>(
        &self,
        y: &[S; 6],
        forcing: &Forcing,
        angles: Angles<S>,
    ) -> [S; 6] {
        self.vector_field_impl::<S, false>(y, forcing, angles)
    }

    /// [`RotationModel::vector_field_with_angles`] with its sums of products as fused
    /// multiply-adds (results differ by rounding, ~1e-16 relative). For code compiled
    /// with the `fma` target feature (see [`crate::rotation::run::step_n`]).
    #[inline(always)]
    pub fn vector_field_with_angles_fused<S: Scalar>(
        &self,
        y: &[S; 6],
        forcing: &Forcing,
        angles: Angles<S>,
    ) -> [S; 6] {
        self.vector_field_impl::<S, true>(y, forcing, angles)
    }

    #[inline(always)]
    fn vector_field_impl<S: Scalar, const F: bool>(
        &self,
        y: &[S; 6],
        forcing: &Forcing,
        angles: Angles<S>,
    ) -> [S; 6] {
        let fm = |a: S, b: S, c: S| a.mul_add_if::<F>(b, c);
        let n = self.n;
        let u = forcing.direction;
        let frame = Frame::new::<F>(y, u, angles);
        let Frame {
            sp,
            cp,
            sr,
            cr,
            a,
            s,
            e_dot_u,
            e_cross_u,
            w,
            half_inv_p,
            k,
            inv_sk,
            b,
        } = frame;
        let (big_p, big_r, xi, eta) = (y[1], y[3], y[4], y[5]);
        let bb = half_inv_p;
        // ∂V/∂b_x, ∂V/∂b_y.
        let scale = n * forcing.distance_factor * 2.0;
        let g0 = b[0] * (scale * self.c_x);
        let g1 = b[1] * (scale * self.c_y);

        // Rows 0 and 1 of W.
        let xi_eta_b = xi * eta * bb;
        let w00 = fm(-(xi * xi), bb, S::constant(1.0));
        let w01 = xi_eta_b;
        let w02 = -(xi * k);
        let w10 = xi_eta_b;
        let w11 = fm(-(eta * eta), bb, S::constant(1.0));
        let w12 = eta * k;

        // Through W: ξq, ηq and B = 1/(2P).
        // One division for both 1/k and 1/sin K (in the frame).
        let inv_k = inv_sk * s;
        let inv_s = inv_sk * k;
        let bb2_over_k = bb * bb * inv_k;
        // ∂k/∂ξ = −ξ B²/k, ∂k/∂η = −η B²/k, ∂k/∂B = (1 − mB)/k.
        let m = fm(xi, xi, eta * eta);
        let dk_db = fm(-m, bb, S::constant(1.0)) * inv_k;
        let xi_b = xi * bb;
        let eta_b = eta * bb;
        let xi_eta_b2k = xi * eta * bb2_over_k;
        let dbx_dxi = fm(
            fm(xi * xi, bb2_over_k, -k),
            w[2],
            fm(xi_b * (-2.0), w[0], eta_b * w[1]),
        );
        let dby_dxi = fm(eta_b, w[0], -(xi_eta_b2k * w[2]));
        let dbx_deta = fm(xi_b, w[1], xi_eta_b2k * w[2]);
        let dby_deta = fm(
            fm(-(eta * eta), bb2_over_k, k),
            w[2],
            fm(xi_b, w[0], -(eta_b * 2.0 * w[1])),
        );
        let dbx_db = fm(-(xi * dk_db), w[2], fm(-(xi * xi), w[0], xi * eta * w[1]));
        let dby_db = fm(eta * dk_db, w[2], fm(xi * eta, w[0], -(eta * eta * w[1])));
        let v_xi = fm(g0, dbx_dxi, g1 * dby_dxi);
        let v_eta = fm(g0, dbx_deta, g1 * dby_deta);
        let v_bb = fm(g0, dbx_db, g1 * dby_db);

        // The gradient pulled back to w: gw = Wᵀ g.
        let gw0 = fm(g0, w00, g1 * w10);
        let gw1 = fm(g0, w01, g1 * w11);
        let gw2 = fm(g0, w02, g1 * w12);
        // Through R3(−p): ∂w/∂p = (w_y, −w_x, 0).
        let v_p = fm(gw0, w[1], -(gw1 * w[0]));

        // Through Kr(r, K): pulled back to v, gv = R3(p) gw.
        let gv0 = fm(cp, gw0, -(sp * gw1));
        let gv1 = fm(sp, gw0, cp * gw1);
        let gv2 = gw2;
        let (u0, u1, u2) = (S::constant(u[0]), S::constant(u[1]), S::constant(u[2]));
        // ∂v/∂r = −sin K (e' × u) + A (e'·u) e + A (e·u) e', e' = ∂e/∂r = (−sin r, −cos r, 0),
        // e'·u = −(e × u)_z, e' × u = (−cos r u_z, sin r u_z, e·u).
        let a_ez = a * e_cross_u[2];
        let a_eu = a * e_dot_u;
        let s_u2 = s * u2;
        let dv_dr0 = fm(s_u2 - a_ez, cr, -(a_eu * sr));
        let dv_dr1 = fm(a_ez - s_u2, sr, -(a_eu * cr));
        let dv_dr2 = -(s * e_dot_u);
        let v_r = fm(gv0, dv_dr0, fm(gv1, dv_dr1, gv2 * dv_dr2));
        // ∂v/∂A = −u + (e·u) e − (d sin K/dA)(e × u), A = 1 − cos K = R/P,
        // d sin K/dA = (1 − A)/sin K.
        let ds_da = (S::constant(1.0) - a) * inv_s;
        let dv_da0 = fm(e_dot_u, cr, fm(-ds_da, e_cross_u[0], -u0));
        let dv_da1 = fm(-e_dot_u, sr, fm(-ds_da, e_cross_u[1], -u1));
        let dv_da2 = fm(-ds_da, e_cross_u[2], -u2);
        let v_a = fm(gv0, dv_da0, fm(gv1, dv_da1, gv2 * dv_da2));

        // Free rotation.
        let xi2 = xi * xi;
        let eta2 = eta * eta;
        let shape = fm(xi2, S::constant(self.alpha), eta2 * self.beta);
        let (t_p, t_xi, t_eta) = match self.variants.free_rotation {
            FreeRotation::Derived => {
                let four_p_minus_m = big_p * 4.0 - m;
                (
                    fm(big_p, S::constant(n), shape * (0.5 * n)),
                    (xi * fm(
                        shape,
                        S::constant(-2.0),
                        four_p_minus_m * (2.0 * self.alpha),
                    )) * (n / 8.0),
                    (eta * fm(shape, S::constant(-2.0), four_p_minus_m * (2.0 * self.beta)))
                        * (n / 8.0),
                )
            }
            FreeRotation::PrintedTandomod => {
                let four_minus_m = S::constant(4.0) - m;
                (
                    big_p * n + four_minus_m * shape * (n / 8.0),
                    (xi * shape * (-2.0) + xi * four_minus_m * (2.0 * self.alpha))
                        * big_p
                        * (n / 8.0),
                    (eta * shape * (-2.0) + eta * four_minus_m * (2.0 * self.beta))
                        * big_p
                        * (n / 8.0),
                )
            }
        };

        let inv_p = bb * 2.0;
        // A = R/P: ∂A/∂R = 1/P, ∂A/∂P = −R/P²; B = 1/(2P): ∂B/∂P = −2B².
        let h_big_p = fm(
            -(v_a * big_r),
            inv_p * inv_p,
            fm(-(v_bb * bb), bb * 2.0, t_p),
        );
        let h_big_r = v_a * inv_p;
        [
            h_big_p - n,
            -v_p,
            h_big_r,
            -v_r,
            t_eta + v_eta,
            -(t_xi + v_xi),
        ]
    }

    /// The exact integral on a circular orbit of constant inclination I, fixed node Ω and
    /// uniform mean motion ν (the `circular` ephemeris): the problem is invariant under a
    /// rotation of the body about the orbit normal N combined with a shift of time, so
    /// C = H − ν (G·N)/(nC) = H − ν P (cos K cos I + sin K sin I cos(r + Ω)) is conserved
    /// (a Jacobi integral). H − νP is only its I = 0, K = 0 limit.
    pub fn jacobi_integral(&self, t_years: f64, y: &[f64; 6], orbit: &OrbitState) -> f64 {
        let forcing = self.forcing(orbit);
        let h = self.hamiltonian(t_years, y, &forcing);
        let (big_p, big_r) = (y[1], y[3]);
        let a = big_r / big_p;
        let (cos_k, sin_k) = (1.0 - a, (a * (2.0 - a)).sqrt());
        let (sin_i, cos_i) = orbit.inclination_rad.sin_cos();
        let momentum_on_normal =
            big_p * (cos_k * cos_i + sin_k * sin_i * (y[2] + orbit.node_longitude_rad).cos());
        h - orbit.mean_longitude_rate_rad_per_year * momentum_on_normal
    }
}

/// The intermediate quantities of eq. (26) \[equ:passage\] shared by H and its gradient.
struct Frame<S> {
    sp: S,
    cp: S,
    sr: S,
    cr: S,
    /// A = 1 − cos K = R/P.
    a: S,
    /// sin K.
    s: S,
    /// e·u and e × u, e = (cos r, −sin r, 0) the axis of Kr.
    e_dot_u: S,
    e_cross_u: [S; 3],
    /// w = R3(−p) v.
    w: [S; 3],
    /// B = 1/(2P).
    half_inv_p: S,
    /// k = sin J / sqrt(2Q/(nC)) = sqrt(B (2 − (ξq² + ηq²) B)).
    k: S,
    /// 1/(sin K · k).
    inv_sk: S,
    /// b = W w, Saturn's direction in the body frame.
    b: [S; 3],
}

impl<S: Scalar> Frame<S> {
    /// `F`: sums of products as fused multiply-adds (see [`Scalar::mul_add_if`]).
    #[inline(always)]
    fn new<const F: bool>(y: &[S; 6], u: [f64; 3], angles: Angles<S>) -> Self {
        let fm = |a: S, b: S, c: S| a.mul_add_if::<F>(b, c);
        let (sp, cp, sr, cr) = (angles.sin_p, angles.cos_p, angles.sin_r, angles.cos_r);
        let (big_p, big_r, xi, eta) = (y[1], y[3], y[4], y[5]);
        let inv_p = S::constant(1.0) / big_p;
        let a = big_r * inv_p;
        // sin K = sqrt(A(2 − A)) = sqrt(R(2P − R))/P and k = sqrt(B(2 − mB)) =
        // sqrt(4P − m)·B (below): the roots are taken from the state in parallel with
        // the division, which shortens the dependency chain of the vector field.
        let root_s = (big_r * fm(big_p, S::constant(2.0), -big_r)).sqrt();
        let s = root_s * inv_p;
        let (u0, u1, u2) = (S::constant(u[0]), S::constant(u[1]), S::constant(u[2]));
        // Kr = (1 − A) I − sin K [e]× + A e eᵀ with e = (cos r, −sin r, 0) (Rodrigues).
        let e_dot_u = fm(cr, u0, -(sr * u1));
        let e_cross_u = [-(sr * u2), -(cr * u2), fm(cr, u1, sr * u0)];
        let one_minus_a = S::constant(1.0) - a;
        let a_eu = a * e_dot_u;
        // sin K enters last (it is the latest input).
        let v = [
            fm(-s, e_cross_u[0], fm(a_eu, cr, one_minus_a * u0)),
            fm(-s, e_cross_u[1], fm(-a_eu, sr, one_minus_a * u1)),
            fm(-s, e_cross_u[2], one_minus_a * u2),
        ];
        let w = [fm(cp, v[0], sp * v[1]), fm(cp, v[1], -(sp * v[0])), v[2]];
        let bb = inv_p * 0.5;
        let m = fm(xi, xi, eta * eta);
        let root_k = fm(big_p, S::constant(4.0), -m).sqrt();
        let k = root_k * bb;
        // 1/(sin K · k) = 2P²/(root_s·root_k), also in parallel with 1/P.
        let inv_sk = (big_p * big_p * 2.0) / (root_s * root_k);
        let xi_eta_b = xi * eta * bb;
        let xi_k = xi * k;
        let eta_k = eta * k;
        let b = [
            fm(
                -xi_k,
                w[2],
                fm(xi_eta_b, w[1], fm(-(xi * xi), bb, S::constant(1.0)) * w[0]),
            ),
            fm(
                eta_k,
                w[2],
                fm(
                    xi_eta_b,
                    w[0],
                    fm(-(eta * eta), bb, S::constant(1.0)) * w[1],
                ),
            ),
            fm(
                xi_k,
                w[0],
                fm(-eta_k, w[1], fm(-m, bb, S::constant(1.0)) * w[2]),
            ),
        ];
        Self {
            sp,
            cp,
            sr,
            cr,
            a,
            s,
            e_dot_u,
            e_cross_u,
            w,
            half_inv_p: bb,
            k,
            inv_sk,
            b,
        }
    }
}

/// sin and cos of the exact product n·t (its rounding error, up to 6e-11 rad at 4500 yr,
/// is recovered with a fused multiply-add and added to first order).
pub fn spin_phase(n_rad_per_year: f64, t_years: f64) -> (f64, f64) {
    let hi = n_rad_per_year * t_years;
    let lo = n_rad_per_year.mul_add(t_years, -hi);
    let (s, c) = hi.sin_cos();
    (s + c * lo, c - s * lo)
}
