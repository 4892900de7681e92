//! The rotation model of Noyelles, Lemaître & Vienne (2008), Sect. 2 and 4.1: Hamilton's
//! equations against finite differences of H, the body-frame direction against the
//! literal product of eq. (passage), the Jacobi integral on a circular orbit, the
//! free-libration frequencies of the non-averaged problem, and short runs.

use naff::celestial::constants::{HamiltonianCoefficients, SatelliteParameters};
use naff::celestial::ephemeris::{Ephemeris, OrbitState};
use naff::celestial::rotation::scalar::{Dual6, Scalar};
use naff::celestial::rotation::*;
use naff::ode::OdeSystem;
use std::f64::consts::PI;

fn coefficients() -> HamiltonianCoefficients {
    HamiltonianCoefficients::new(&SatelliteParameters::titan_2008()).unwrap()
}

fn model(variants: ModelVariants) -> RotationModel {
    RotationModel::new(coefficients(), variants)
}

/// A deterministic xorshift generator for the random states.
struct Rng(u64);
impl Rng {
    fn uniform(&mut self, lo: f64, hi: f64) -> f64 {
        self.0 ^= self.0 << 13;
        self.0 ^= self.0 >> 7;
        self.0 ^= self.0 << 17;
        lo + (hi - lo) * ((self.0 >> 11) as f64 / (1u64 << 53) as f64)
    }
}

/// A random state with K in [0.005, 0.5] rad and J up to ~0.2 rad.
fn random_state(rng: &mut Rng) -> (f64, [f64; 6]) {
    let t = rng.uniform(-4500.0, 4500.0);
    let big_p = rng.uniform(0.9, 1.1);
    let k = rng.uniform(0.005, 0.5);
    (
        t,
        [
            rng.uniform(-PI, PI),
            big_p,
            rng.uniform(-PI, PI),
            big_p * (1.0 - k.cos()),
            rng.uniform(-0.1, 0.1),
            rng.uniform(-0.1, 0.1),
        ],
    )
}

fn random_forcing(rng: &mut Rng) -> Forcing {
    let z = rng.uniform(-1.0, 1.0);
    let lon = rng.uniform(-PI, PI);
    let rho = (1.0 - z * z).sqrt();
    Forcing {
        direction: [rho * lon.cos(), rho * lon.sin(), z],
        distance_factor: rng.uniform(0.9, 1.1),
    }
}

/// Hamilton's equations from the gradient of H: (∂H/∂P − n, −∂H/∂p, ∂H/∂R, −∂H/∂r,
/// ∂H/∂η, −∂H/∂ξ).
fn equations_from_gradient(grad: [f64; 6], n: f64) -> [f64; 6] {
    [grad[1] - n, -grad[0], grad[3], -grad[2], grad[5], -grad[4]]
}

/// The hand-derived equations agree with a 4th-order central finite difference of H at
/// random states, for both free-rotation forms and both distance factors.
#[test]
fn equations_match_finite_differences_of_h() {
    let mut rng = Rng(0x9e3779b97f4a7c15);
    for variants in [
        ModelVariants::default(),
        ModelVariants {
            free_rotation: FreeRotation::PrintedTandomod,
            distance_factor: DistanceFactor::PrintedVsnC,
        },
    ] {
        let m = model(variants);
        for _ in 0..200 {
            let (t, y) = random_state(&mut rng);
            let forcing = random_forcing(&mut rng);
            let analytic = m.vector_field(t, &y, &forcing);
            let mut grad = [0.0; 6];
            for (j, g) in grad.iter_mut().enumerate() {
                // Steps scaled to each variable (R can be 1e-5).
                let h = if j == 3 { 1e-3 * y[3] } else { 1e-4 };
                let at = |dx: f64| {
                    let mut z = y;
                    z[j] += dx;
                    m.hamiltonian(t, &z, &forcing)
                };
                *g = (8.0 * (at(h) - at(-h)) - (at(2.0 * h) - at(-2.0 * h))) / (12.0 * h);
            }
            let fd = equations_from_gradient(grad, m.n_rad_per_year());
            for i in 0..6 {
                // Round-off of H (~72) over the step dominates: ~1e-12/h.
                let h = if i == 2 { 1e-3 * y[3] } else { 1e-4 };
                let tolerance = 1e-7 * analytic[i].abs() + 2e-12 / h;
                assert!(
                    (fd[i] - analytic[i]).abs() <= tolerance,
                    "{variants:?} component {i}: analytic {:e}, finite difference {:e} at t={t}, y={y:?}",
                    analytic[i],
                    fd[i]
                );
            }
        }
    }
}

/// The same equations agree with the forward-mode AD gradient of H to round-off.
#[test]
fn equations_match_ad_gradient_of_h() {
    let mut rng = Rng(12345);
    let m = model(ModelVariants::default());
    for _ in 0..200 {
        let (t, y) = random_state(&mut rng);
        let forcing = random_forcing(&mut rng);
        let seeded: [Dual6; 6] = std::array::from_fn(|j| Dual6::variable(y[j], j));
        let h = m.hamiltonian(t, &seeded, &forcing);
        let ad = equations_from_gradient(h.d, m.n_rad_per_year());
        let analytic = m.vector_field(t, &y, &forcing);
        for i in 0..6 {
            let scale = if i == 0 { 144.0 } else { 1e-2 };
            assert!(
                (ad[i] - analytic[i]).abs() <= 1e-13 * scale,
                "component {i}: analytic {:e}, AD {:e}",
                analytic[i],
                ad[i]
            );
        }
    }
}

fn r1(phi: f64) -> [[f64; 3]; 3] {
    let (s, c) = phi.sin_cos();
    [[1.0, 0.0, 0.0], [0.0, c, -s], [0.0, s, c]]
}
fn r3(phi: f64) -> [[f64; 3]; 3] {
    let (s, c) = phi.sin_cos();
    [[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]]
}
fn apply(m: [[f64; 3]; 3], v: [f64; 3]) -> [f64; 3] {
    std::array::from_fn(|i| m[i][0] * v[0] + m[i][1] * v[1] + m[i][2] * v[2])
}

/// Saturn's body-frame direction equals the literal five rotations of eq. (passage)
/// with the Andoyer angles recovered from the state (l = −q, h = −r, g = p − l − h).
#[test]
fn body_direction_matches_literal_passage() {
    let mut rng = Rng(777);
    let m = model(ModelVariants::default());
    for _ in 0..100 {
        let (t, y) = random_state(&mut rng);
        let u = random_forcing(&mut rng).direction;
        let p = y[0] + m.n_rad_per_year() * t;
        let q = y[4].atan2(y[5]);
        let (l, h) = (-q, -y[2]);
        let g = p - l - h;
        let cos_j = 1.0 - (y[4] * y[4] + y[5] * y[5]) / (2.0 * y[1]);
        let cos_k = 1.0 - y[3] / y[1];
        let mut v = apply(r3(-h), u);
        v = apply(r1(-cos_k.acos()), v);
        v = apply(r3(-g), v);
        v = apply(r1(-cos_j.acos()), v);
        v = apply(r3(-l), v);
        let b = m.body_direction(t, &y, u);
        for i in 0..3 {
            assert!((b[i] - v[i]).abs() < 1e-9, "{i}: {} vs {}", b[i], v[i]);
        }
    }
    // At J = 0 exactly the equations stay finite (no singularity in ξq, ηq).
    let f = Forcing {
        direction: [0.6, 0.0, 0.8],
        distance_factor: 1.0,
    };
    let dy = m.vector_field(0.0, &[0.1, 1.0, 0.2, 6e-5, 0.0, 0.0], &f);
    assert!(dy.iter().all(|x| x.is_finite()), "{dy:?}");
}
