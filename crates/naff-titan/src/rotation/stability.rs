//! The free librations of the full, non-averaged problem on a circular orbit.
//!
//! On the `circular` orbit (constant inclination, fixed node, uniform mean motion ν) the
//! Cassini state is a periodic orbit of period T = 2π/ν in the inertial Andoyer
//! variables (p advances by 2π per period). Its Floquet multipliers e^{±iωT} give the
//! exact linear frequencies ω_u, ω_v, ω_w of the free librations, without the averaging
//! over λ of Sect. 3. The periodic orbit is found by Newton's method on the flow map
//! over one period; the flow and its monodromy matrix come from a classical RK4
//! integration of the variational equations with the exact (AD) Jacobian, independent
//! of the ABM integrator used for the runs.

use super::error::RotationError;
use super::hamiltonian::STATE_DIMENSION;
use super::system::{OrbitSource, RotationSystem};
use nalgebra::{Matrix6, Vector6};
use std::f64::consts::PI;

/// Options of [`free_libration_frequencies`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FloquetOptions {
    /// RK4 steps per orbital period. By default, 2048.
    pub steps_per_period: usize,
    /// Newton iterations at most. By default, 12.
    pub max_newton_iterations: usize,
    /// Newton stops when the max-norm of the periodicity defect is below this. By
    /// default, 1e-13.
    pub tolerance: f64,
}

impl Default for FloquetOptions {
    fn default() -> Self {
        Self {
            steps_per_period: 2048,
            max_newton_iterations: 12,
            tolerance: 1e-13,
        }
    }
}

/// The result of [`free_libration_frequencies`].
#[derive(Debug, Clone, PartialEq)]
pub struct FreeLibrations {
    /// ω_u (libration in longitude, the σ/P pair), rad/yr.
    pub u_rad_per_year: f64,
    /// ω_v (precession of the angular momentum, the ρ/R pair), rad/yr.
    pub v_rad_per_year: f64,
    /// ω_w (wobble, the ξq/ηq pair), rad/yr.
    pub w_rad_per_year: f64,
    /// The orbital period T = 2π/ν, yr.
    pub orbital_period_years: f64,
    /// The periodic orbit's state vector at the start time.
    pub periodic_state: [f64; STATE_DIMENSION],
    /// The final periodicity defect (max-norm).
    pub newton_residual: f64,
    /// The largest | |μ| − 1 | over the six multipliers (0 for an exactly symplectic map).
    pub max_multiplier_modulus_defect: f64,
}

/// The flow over one period and its monodromy matrix, by RK4 on the variational
/// equations dΦ/dt = ∂f/∂y Φ.
fn flow_and_monodromy<O: OrbitSource>(
    system: &mut RotationSystem<O>,
    t0_years: f64,
    y0: &[f64; STATE_DIMENSION],
    period_years: f64,
    steps: usize,
) -> (Vector6<f64>, Matrix6<f64>) {
    let h = period_years / steps as f64;
    let mut y = Vector6::from_column_slice(y0);
    let mut phi = Matrix6::<f64>::identity();
    let mut eval = |t: f64, y: &Vector6<f64>, phi: &Matrix6<f64>| {
        let arr: [f64; 6] = std::array::from_fn(|i| y[i]);
        let (f, jac) = system.vector_field_and_jacobian(t, &arr);
        let jm = Matrix6::from_fn(|i, j| jac[i][j]);
        (Vector6::from_column_slice(&f), jm * phi)
    };
    for k in 0..steps {
        let t = t0_years + k as f64 * h;
        let (k1, m1) = eval(t, &y, &phi);
        let (k2, m2) = eval(t + 0.5 * h, &(y + k1 * (0.5 * h)), &(phi + m1 * (0.5 * h)));
        let (k3, m3) = eval(t + 0.5 * h, &(y + k2 * (0.5 * h)), &(phi + m2 * (0.5 * h)));
        let (k4, m4) = eval(t + h, &(y + k3 * h), &(phi + m3 * h));
        y += (k1 + k2 * 2.0 + k3 * 2.0 + k4) * (h / 6.0);
        phi += (m1 + m2 * 2.0 + m3 * 2.0 + m4) * (h / 6.0);
    }
    (y, phi)
}

/// The exact linear free-libration frequencies about the periodic Cassini state of the
/// full problem on a circular orbit, from the monodromy matrix.
///
/// `guess` is a state vector near the Cassini state at `t0_years` (for example
/// σ = ρ = 0, P = 1, K = I, ξq = ηq = 0). The orbital period is taken from the source's
/// mean-longitude rate at `t0_years`.
pub fn free_libration_frequencies<O: OrbitSource>(
    system: &mut RotationSystem<O>,
    t0_years: f64,
    guess: [f64; STATE_DIMENSION],
    options: &FloquetOptions,
) -> Result<FreeLibrations, RotationError> {
    let nu = system.orbit(t0_years).mean_longitude_rate_rad_per_year;
    if !(nu.is_finite() && nu > 0.0) {
        return Err(RotationError::InvalidSetting {
            name: "mean_longitude_rate_rad_per_year",
            value: nu.to_string(),
            reason: "the orbit must have a positive mean motion",
        });
    }
    if options.steps_per_period < 16 {
        return Err(RotationError::InvalidSetting {
            name: "steps_per_period",
            value: options.steps_per_period.to_string(),
            reason: "at least 16",
        });
    }
    let period = 2.0 * PI / nu;
    let n = system.model().n_rad_per_year();
    // Over one period p gains 2π, so p − n t gains 2π − nT.
    let mut offset = Vector6::zeros();
    offset[0] = 2.0 * PI - n * period;

    let mut x = Vector6::from_column_slice(&guess);
    let mut residual = f64::INFINITY;
    let mut monodromy = Matrix6::identity();
    for _ in 0..options.max_newton_iterations {
        let arr: [f64; 6] = std::array::from_fn(|i| x[i]);
        let (end, m) = flow_and_monodromy(system, t0_years, &arr, period, options.steps_per_period);
        monodromy = m;
        let defect = end - x - offset;
        residual = defect.amax();
        if residual < options.tolerance {
            break;
        }
        let step = (m - Matrix6::identity())
            .lu()
            .solve(&defect)
            .ok_or_else(|| RotationError::Monodromy {
                reason: "M − I is singular".into(),
            })?;
        x -= step;
    }
    if residual >= options.tolerance {
        // One more evaluation at the last iterate, to report its defect honestly.
        let arr: [f64; 6] = std::array::from_fn(|i| x[i]);
        let (end, m) = flow_and_monodromy(system, t0_years, &arr, period, options.steps_per_period);
        monodromy = m;
        residual = (end - x - offset).amax();
        if residual >= options.tolerance {
            return Err(RotationError::NoConvergence {
                iterations: options.max_newton_iterations,
                residual,
            });
        }
    }

    let multipliers = monodromy.complex_eigenvalues();
    let max_modulus_defect = multipliers
        .iter()
        .map(|z| (z.norm() - 1.0).abs())
        .fold(0.0, f64::max);
    let mut frequencies: Vec<f64> = multipliers
        .iter()
        .filter(|z| z.im > 0.0)
        .map(|z| z.im.atan2(z.re) / period)
        .collect();
    if frequencies.len() != 3 {
        return Err(RotationError::Monodromy {
            reason: format!(
                "expected 3 elliptic pairs of multipliers, found {} with Im > 0: {:?}",
                frequencies.len(),
                multipliers.as_slice()
            ),
        });
    }
    // ω_u ≈ 3.0 > ω_v ≈ 0.0375 > ω_w ≈ 0.0205 rad/yr (paper, Table 6 [tab:frek]).
    frequencies.sort_by(|a, b| b.total_cmp(a));
    Ok(FreeLibrations {
        u_rad_per_year: frequencies[0],
        v_rad_per_year: frequencies[1],
        w_rad_per_year: frequencies[2],
        orbital_period_years: period,
        periodic_state: std::array::from_fn(|i| x[i]),
        newton_residual: residual,
        max_multiplier_modulus_defect: max_modulus_defect,
    })
}
