//! A satellite theory in the TASS form: trigonometric series of the elements
//! (dn, λ, z, ζ), each argument linear in time plus integer multiples of the long-period
//! parts Δλ_k of the satellites' mean longitudes.
//!
//! Source: Vienne & Duriez (1995), *TASS1.6: Ephemerides of the major Saturnian
//! satellites*, A&A 297, 588; Duriez & Vienne (1997), A&A 324, 366 (TASS1.7); the
//! evaluation recipe of `shared/data/tass17/README.md` ("How to evaluate Titan").

use num_complex::Complex64;

use super::precise::{grid_time, reduced_angle};
use super::{orbit_state_from_elements, Elements, OrbitState};

/// One term `A·f(φ + ν t + Σ_k m_k Δλ_k)`, with `f` = cos (dn), sin (λ) or exp(i·) (z, ζ).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SeriesTerm {
    /// Amplitude A (dimensionless; rad for λ).
    pub amplitude: f64,
    /// Phase φ at t = 0, rad.
    pub phase_rad: f64,
    /// Frequency ν, rad per Julian year.
    pub frequency_rad_per_year: f64,
    /// Multipliers m_1..m_8 of Δλ_1..Δλ_8.
    pub multipliers: [i8; 8],
}

impl SeriesTerm {
    /// A term without multipliers.
    pub const fn plain(amplitude: f64, phase_rad: f64, frequency_rad_per_year: f64) -> Self {
        SeriesTerm {
            amplitude,
            phase_rad,
            frequency_rad_per_year,
            multipliers: [0; 8],
        }
    }

    pub(crate) fn has_multipliers(&self) -> bool {
        self.multipliers.iter().any(|&m| m != 0)
    }
}

/// Which element a term belongs to.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum Element {
    Dn,
    Lambda,
    Z,
    Zeta,
}

/// One satellite's orbit from TASS-form series (the `tass` and `compact` ephemerides).
#[derive(Debug, Clone, PartialEq)]
pub struct SeriesEphemeris {
    pub(crate) name: String,
    pub(crate) satellite: u8,
    /// λ = lambda0 + lambda_rate·t + Σ A sin θ.
    pub(crate) lambda0_rad: f64,
    pub(crate) lambda_rate_rad_per_year: f64,
    /// a = a_ref·(1 + dn)^(−2/3) with a_ref = (GM_Saturn(1 + m/M)/n0²)^(1/3), in km.
    pub(crate) reference_semi_major_axis_km: f64,
    pub(crate) dn: Vec<SeriesTerm>,
    pub(crate) lambda: Vec<SeriesTerm>,
    pub(crate) z: Vec<SeriesTerm>,
    pub(crate) zeta: Vec<SeriesTerm>,
    /// Long-period λ terms of satellite k+1 (Δλ_{k+1}); empty when no multiplier uses it.
    pub(crate) delta_lambda: [Vec<SeriesTerm>; 8],
}

/// Δλ_k and their rates at one time.
pub(crate) type DeltaLambdas = ([f64; 8], [f64; 8]);

impl SeriesEphemeris {
    /// The satellite number (1 Mimas … 6 Titan … 8 Iapetus).
    pub fn satellite(&self) -> u8 {
        self.satellite
    }

    /// Number of terms (dn, λ, z, ζ, and the Δλ_k terms of other satellites it uses).
    pub fn term_counts(&self) -> [usize; 5] {
        let own = self.satellite as usize - 1;
        let others: usize = self
            .delta_lambda
            .iter()
            .enumerate()
            .filter(|(k, _)| *k != own)
            .map(|(_, v)| v.len())
            .sum();
        [
            self.dn.len(),
            self.lambda.len(),
            self.z.len(),
            self.zeta.len(),
            others,
        ]
    }

    /// `a_ref = (GM(1+m/M)/n0²)^(1/3)`, km: the semi-major axis at dn = 0.
    pub fn reference_semi_major_axis_km(&self) -> f64 {
        self.reference_semi_major_axis_km
    }

    pub(crate) fn terms(&self, element: Element) -> &[SeriesTerm] {
        match element {
            Element::Dn => &self.dn,
            Element::Lambda => &self.lambda,
            Element::Z => &self.z,
            Element::Zeta => &self.zeta,
        }
    }

    /// Δλ_k(t) and dΔλ_k/dt for every satellite that a multiplier refers to.
    pub(crate) fn delta_lambdas(&self, t_hi: f64, t_lo: f64) -> DeltaLambdas {
        let mut value = [0.0; 8];
        let mut rate = [0.0; 8];
        for (k, terms) in self.delta_lambda.iter().enumerate() {
            for term in terms {
                let arg = reduced_angle(term.phase_rad, term.frequency_rad_per_year, t_hi, t_lo);
                let (s, c) = arg.sin_cos();
                value[k] += term.amplitude * s;
                rate[k] += term.amplitude * term.frequency_rad_per_year * c;
            }
        }
        (value, rate)
    }

    /// The elements and their rates at `t_hi + t_lo`, by direct summation of every term.
    pub(crate) fn elements(&self, t_hi: f64, t_lo: f64) -> Elements {
        let (dl, dl_rate) = self.delta_lambdas(t_hi, t_lo);
        let argument = |term: &SeriesTerm| -> (f64, f64) {
            let mut theta = reduced_angle(term.phase_rad, term.frequency_rad_per_year, t_hi, t_lo);
            let mut theta_rate = term.frequency_rad_per_year;
            for k in 0..8 {
                let m = term.multipliers[k];
                if m != 0 {
                    theta += m as f64 * dl[k];
                    theta_rate += m as f64 * dl_rate[k];
                }
            }
            (theta, theta_rate)
        };
        let mut el = Elements::default();
        for term in &self.dn {
            let (theta, _) = argument(term);
            el.dn += term.amplitude * theta.cos();
        }
        let mut lambda_periodic = 0.0;
        let mut lambda_periodic_rate = 0.0;
        for term in &self.lambda {
            let (theta, theta_rate) = argument(term);
            let (s, c) = theta.sin_cos();
            lambda_periodic += term.amplitude * s;
            lambda_periodic_rate += term.amplitude * theta_rate * c;
        }
        let sum_complex = |terms: &[SeriesTerm]| -> (Complex64, Complex64) {
            let mut v = Complex64::new(0.0, 0.0);
            let mut r = Complex64::new(0.0, 0.0);
            for term in terms {
                let (theta, theta_rate) = argument(term);
                let (s, c) = theta.sin_cos();
                let p = Complex64::new(term.amplitude * c, term.amplitude * s);
                v += p;
                r += p * Complex64::new(0.0, theta_rate);
            }
            (v, r)
        };
        (el.z, el.z_rate) = sum_complex(&self.z);
        (el.zeta, el.zeta_rate) = sum_complex(&self.zeta);
        let lambda_linear =
            reduced_angle(self.lambda0_rad, self.lambda_rate_rad_per_year, t_hi, t_lo);
        el.lambda_reduced = super::precise::wrap(lambda_linear + lambda_periodic);
        el.lambda_unreduced = self.lambda0_rad
            + self.lambda_rate_rad_per_year * t_hi
            + (self.lambda_rate_rad_per_year * t_lo + lambda_periodic);
        el.lambda_rate = self.lambda_rate_rad_per_year + lambda_periodic_rate;
        el
    }

    /// a = a_ref·(1 + dn)^(−2/3), from n = n0(1 + dn) and Kepler's third law (README,
    /// step 5).
    pub(crate) fn semi_major_axis_km(&self, dn: f64) -> f64 {
        self.reference_semi_major_axis_km * (-2.0 / 3.0 * dn.ln_1p()).exp()
    }

    /// The state at `t_hi + t_lo` by direct summation of every term (the ephemeris'
    /// [`state_split`](super::Ephemeris::state_split)).
    pub(crate) fn direct_state(&self, t_hi_years: f64, t_lo_years: f64) -> OrbitState {
        let el = self.elements(t_hi_years, t_lo_years);
        orbit_state_from_elements(&el, self.semi_major_axis_km(el.dn), 0.0)
    }

    /// The satellite's position in the TASS frame, AU (= −Saturn-from-satellite).
    pub fn position_au(&self, t_hi_years: f64, t_lo_years: f64) -> [f64; 3] {
        let s = self.direct_state(t_hi_years, t_lo_years);
        let f = -1.0 / super::KM_PER_AU;
        let v = s.saturn_from_satellite_km;
        [f * v[0], f * v[1], f * v[2]]
    }

    /// An estimate of the spectrum of Saturn's vector seen from the satellite, relative to
    /// `a`: (amplitude, |frequency| rad/yr) pairs, used to choose the interpolation
    /// stride (see [`super::interpolated::stride_for`]).
    ///
    /// The vector is `a·(e^{iλ} + ½ z̄ e^{2iλ} − (3/2) z + …)` in the plane and
    /// `≈ 2a·Im(ζ̄ e^{iλ})` out of it (the first-order expansion in e and sin(I/2)), so
    /// to first order a term of frequency ν enters at |λ̇ ± ν| (dn, λ, ζ) or at |ν| and
    /// |2λ̇ − ν| (z); each gets twice its amplitude at the larger frequency, and its
    /// products with the eccentricity e (the largest z amplitude) a further harmonic of
    /// λ. The Keplerian harmonics k·λ̇ get (2e)^(k−1), for k ≤ 16 (their true size is of
    /// the order of J_{k−1}(ke) ≤ (ke/2)^(k−1)/(k−1)!, below (2e)^(k−1)).
    pub fn position_spectrum(&self) -> Vec<(f64, f64)> {
        let rate = self.lambda_rate_rad_per_year.abs();
        let e = self.z.iter().map(|t| t.amplitude.abs()).fold(0.0, f64::max);
        let mut spectrum: Vec<(f64, f64)> = (1..=16)
            .map(|k| ((2.0 * e).powi(k - 1), k as f64 * rate))
            .collect();
        let terms = [
            (&self.dn, false),
            (&self.lambda, false),
            (&self.z, true),
            (&self.zeta, false),
        ];
        for (terms, is_z) in terms {
            for t in terms {
                let nu = t.frequency_rad_per_year;
                let w = if is_z {
                    nu.abs().max((2.0 * rate - nu).abs())
                } else {
                    rate + nu.abs()
                };
                let a = 2.0 * t.amplitude.abs();
                spectrum.push((a, w));
                spectrum.push((2.0 * e * a, w + rate));
            }
        }
        spectrum
    }

    /// The state at grid index `n` of `t0 + n·h`, by direct evaluation at the exact grid
    /// time (for checking steppers).
    pub fn state_on_grid(&self, t0_years: f64, step_years: f64, n: i64) -> OrbitState {
        let (hi, lo) = grid_time(t0_years, step_years, n);
        self.direct_state(hi, lo)
    }
}
