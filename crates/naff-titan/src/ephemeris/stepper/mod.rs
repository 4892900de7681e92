//! The fast cursor of the series ephemerides ("plan once, step many").
//!
//! The grid is `t0 + n·h`, cut into node intervals of `K` steps. At the start of each
//! interval everything is recomputed exactly (double-double grid time, exact angle
//! reduction):
//! - every short-period term (|ν| ≥ [`FAST_CUTOFF_RAD_PER_YEAR`]) gets its phasor
//!   `A·exp(i(φ + ν t + Σ_k m_k Δλ_k(t)))`, which then advances by one complex
//!   multiplication per step by `exp(iνh)·exp(iε_s)`, where ε_s = u_s(t+h) − u_s(t) is
//!   the (tiny, ≲ 1e-6 rad) step of its multiplier phase u_s = Σ_k m_k Δλ_k;
//! - the long-period parts of λ, dn, z and ζ, and the increments ε_s, get Taylor
//!   polynomials about the interval's centre. Their coefficients are exact derivatives
//!   (term by term; a long-period term that carries multipliers through the power-series
//!   exponential `g_n = (1/n) Σ_j j·u_j·g_{n−j}`; ε_s by the binomial expansion of
//!   u_s(τ) − u_s(τ − h)). The long-period terms' phasors at the centre are rotated
//!   from the previous node's by exp(iνKh), and recomputed exactly every 16th node and
//!   after any jump (`CentrePhasors`).
//!
//! The polynomial degrees are chosen once from rigorous majorants of the Taylor
//! coefficients (Σ|A||ν|^p/p!, composed through the exponential), weighted by how much
//! each quantity moves the position (for ε_s, times the K steps over which its error
//! accumulates), so that every truncation is below 1e-16 of `a`; `K` (by default 512
//! steps) is halved until no degree exceeds [`MAX_DEGREE`].
//! Kepler's equation is solved by one Newton step from a quartic extrapolation of the
//! previous solutions (a second step only when the first correction exceeds 1e-7), with
//! cos F and sin F carried by small rotations (Taylor series) from the previous step and
//! recomputed exactly at every node. Nothing allocates per step.
//!
//! Measured against exact-time direct evaluation of every term (tests/ephemeris.rs):
//! relative position error ≤ 6e-15 over 40 000 steps (78 re-anchorings) at ±4500 yr.

// Series arithmetic indexes several arrays in lockstep; indices read clearer there.
#![allow(clippy::needless_range_loop)]

use num_complex::Complex64;

use super::interpolated::{self, InterpolatedStepper};
use super::phasors::{lay_out, PhasorBank};
use super::precise::{grid_time, reduced_angle, wrap};
use super::series::{Element, SeriesEphemeris, SeriesTerm};
use super::{
    kepler_newton_correction, orbit_state_from_elements, saturn_vector_over_a, solve_kepler,
    turn_by_small_angle, Elements, Ephemeris, EphemerisError, EphemerisStepper, OrbitAngles,
    OrbitState, KEPLER_CONVERGED,
};

mod centre;
mod horner;
mod taylor;

use centre::CentrePhasors;
use horner::{evaluate_polynomials, group_degrees, horner_derivative, QCAP};
use taylor::{
    carrier_majorant, convolve, degree_for, element_weight, exp_series, factor_majorant,
    increment_majorant, increment_weights, multiply, phase_majorant, times_i, Series, BOUND_DEGREE,
    INVERSE_INTEGERS, MAX_DEGREE, TERMS, ZERO,
};

/// Terms at least this fast (rad/yr) are stepped as phasors; slower ones go into the
/// node polynomials.
pub const FAST_CUTOFF_RAD_PER_YEAR: f64 = 20.0;
/// Options of [`SeriesStepper`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct StepperOptions {
    /// Longest node interval (re-anchoring period), steps; halved until every degree fits
    /// the highest Taylor degree (16). By default, 512.
    pub max_node_steps: i64,
    /// Truncation target of each node polynomial, in units of `a` (rad for λ).
    /// By default, 1e-16.
    pub tolerance: f64,
}

impl Default for StepperOptions {
    fn default() -> Self {
        StepperOptions {
            max_node_steps: 512,
            tolerance: 1e-16,
        }
    }
}

/// The fast cursor of a [`SeriesEphemeris`] (see the module docs).
pub struct SeriesStepper<'a> {
    eph: &'a SeriesEphemeris,
    t0: f64,
    h: f64,
    index: i64,
    node_steps: i64,
    node_start: i64,
    node_center: i64,
    /// Multiplier sets of the fast terms; set 0 is "none" (factor 1).
    sets: Vec<[i8; 8]>,
    /// Slow terms with their element and multiplier set (set 0: none).
    slow_terms: Vec<(Element, SeriesTerm, usize)>,
    /// Multiplier sets used by slow terms (index into `slow_sets`); slot 0 is "none".
    slow_sets: Vec<[i8; 8]>,
    /// Polynomials: 0 λ, 1 dn, 2/3 z re/im, 4/5 ζ re/im, then 6+2s/7+2s for fast set s.
    degrees: Vec<usize>,
    coeffs: Vec<f64>,
    values: Vec<f64>,
    /// Hot-path layout: quantities sorted by decreasing degree, coefficients power-major
    /// (`coeffs_by_power[p·nq + i]`), and how many sorted quantities reach each power, so
    /// the per-step evaluation is independent multiply-adds across quantities.
    order: Vec<usize>,
    /// Sorted position of each quantity.
    slot_of: Vec<usize>,
    /// The degree of each group of four sorted quantities (its first, highest).
    group_degrees: Vec<usize>,
    coeffs_by_power: Box<[[f64; QCAP]; TERMS]>,
    sorted_values: [f64; QCAP],
    /// Degree of u_s = Σ_k m_k Δλ_k per fast set, and its Taylor coefficients at the
    /// node centre.
    u_degrees: Vec<usize>,
    u_coeffs: Vec<[f64; TERMS]>,
    /// `increment_weights[q][p]` = C(p, q)·(−h)^(p−q) for p > q (else 0): the weight of
    /// u_p in the τ^q coefficient of u(τ − h).
    increment_weights: [[f64; TERMS]; TERMS],
    /// Sorted slots of λ, dn, z re/im, ζ re/im.
    element_slots: [usize; 6],
    /// Fast terms, sorted by element (dn, λ, z, ζ), each element padded with zero terms
    /// to whole groups of four lanes; the layout of `phasors` (`phasors::lay_out`).
    fast_terms: Vec<SeriesTerm>,
    fast_value_index: Vec<usize>,
    /// Number of fast terms without the padding.
    fast_count: usize,
    phasors: PhasorBank,
    /// The Δλ and slow terms' phasors at the node centre (see [`CentrePhasors`]).
    centre_phasors: CentrePhasors,
    /// Whether `evaluate` advances the phasors by one step first (false right after an
    /// exact anchoring).
    rotate_next: bool,
    lambda_linear_center: f64,
    axis_series: [f64; 9],
    w_history: [f64; 5],
    history_len: usize,
    /// cos F, sin F of the previous step, carried by rotation between exact anchors.
    cos_f: f64,
    sin_f: f64,
    /// The next Kepler solution uses exact sin/cos (after a node rebuild or a seek).
    exact_kepler: bool,
    // Current outputs.
    lambda: f64,
    lambda_periodic: f64,
    dn: f64,
    z: Complex64,
    zeta: Complex64,
    w: f64,
    a_km: f64,
    saturn_km: [f64; 3],
    distance_km: f64,
}

/// sin and cos of |x| ≤ [`SMALL_ANGLE_RAD`] by their Taylor series to x¹³ and x¹⁴
/// (truncation below 0.2¹⁵/15! = 3e-23; at Titan's 0.024 rad per step far below).
/// A coarse grid (the interpolated stepper's nodes, 4 steps apart) moves F by ~0.1 rad.
#[inline]
fn small_sin_cos(x: f64) -> (f64, f64) {
    // Estrin's scheme (x², x⁴, x⁸ in parallel) to shorten the dependency chain;
    // reciprocals fold to constants, so there is no division.
    let x2 = x * x;
    let x4 = x2 * x2;
    let x8 = x4 * x4;
    let s_low = (1.0 - x2 * (1.0 / 6.0)) + x4 * (1.0 / 120.0 - x2 * (1.0 / 5040.0));
    let s_high = (1.0 / 362_880.0 - x2 * (1.0 / 39_916_800.0)) + x4 * (1.0 / 6_227_020_800.0);
    let s = x * (s_low + x8 * s_high);
    let c_low = (1.0 - x2 * 0.5) + x4 * (1.0 / 24.0 - x2 * (1.0 / 720.0));
    let c_high = (1.0 / 40_320.0 - x2 * (1.0 / 3_628_800.0))
        + x4 * (1.0 / 479_001_600.0 - x2 * (1.0 / 87_178_291_200.0));
    let c = c_low + x8 * c_high;
    (s, c)
}

/// Largest argument of [`small_sin_cos`], rad.
const SMALL_ANGLE_RAD: f64 = 0.2;

impl<'a> SeriesStepper<'a> {
    /// A cursor at index 0 of the grid `t0 + n·h`.
    pub fn new(
        eph: &'a SeriesEphemeris,
        t0_years: f64,
        step_years: f64,
    ) -> Result<Self, EphemerisError> {
        Self::with_options(eph, t0_years, step_years, StepperOptions::default())
    }

    /// A cursor at index 0 of the grid `t0 + n·h`, with explicit options.
    pub fn with_options(
        eph: &'a SeriesEphemeris,
        t0_years: f64,
        step_years: f64,
        options: StepperOptions,
    ) -> Result<Self, EphemerisError> {
        super::validate_grid(t0_years, step_years)?;
        if options.max_node_steps < 2 || options.tolerance.is_nan() || options.tolerance <= 0.0 {
            return Err(EphemerisError::InvalidStepperOption {
                max_node_steps: options.max_node_steps,
                tolerance: options.tolerance,
            });
        }
        let mut sets: Vec<[i8; 8]> = vec![[0; 8]];
        let mut slow_sets: Vec<[i8; 8]> = vec![[0; 8]];
        let mut fast: Vec<(Element, SeriesTerm, usize)> = Vec::new();
        let mut slow_terms = Vec::new();
        for element in [Element::Dn, Element::Lambda, Element::Z, Element::Zeta] {
            for t in eph.terms(element) {
                let fast_term = t.frequency_rad_per_year.abs() >= FAST_CUTOFF_RAD_PER_YEAR;
                let list = if fast_term { &mut sets } else { &mut slow_sets };
                let set = if t.has_multipliers() {
                    match list.iter().position(|s| *s == t.multipliers) {
                        Some(i) => i,
                        None => {
                            list.push(t.multipliers);
                            list.len() - 1
                        }
                    }
                } else {
                    0
                };
                if fast_term {
                    fast.push((element, *t, set));
                } else {
                    slow_terms.push((element, *t, set));
                }
            }
        }
        // Quantities: 0 λ, 1 dn, 2/3 z, 4/5 ζ, then 6+s: the per-step phase increment
        // ε_s = u_s(τ) − u_s(τ − h) of fast multiplier set s (u_s = Σ_k m_k Δλ_k).
        let nq = 6 + sets.len();
        let fast_per_element: [Vec<(SeriesTerm, usize)>; 4] = std::array::from_fn(|slot| {
            let element = [Element::Dn, Element::Lambda, Element::Z, Element::Zeta][slot];
            fast.iter()
                .filter(|(e, _, _)| *e == element)
                .map(|&(_, t, set)| (t, set))
                .collect()
        });
        // The phasor bank's lane layout; the padding is zero terms without multipliers.
        let (fast_lanes, fast_ranges) =
            lay_out(&fast_per_element, (SeriesTerm::plain(0.0, 0.0, 0.0), 0));
        let (fast_terms, fast_value_index): (Vec<SeriesTerm>, Vec<usize>) =
            fast_lanes.into_iter().unzip();

        // Majorants of every polynomial quantity.
        let mut majorants = vec![vec![0.0; BOUND_DEGREE + 1]; nq];
        let mut weights = vec![0.0; nq];
        let slow_factor: Vec<Vec<f64>> =
            slow_sets.iter().map(|m| factor_majorant(eph, m)).collect();
        for (element, t, set) in &slow_terms {
            let b = convolve(&carrier_majorant(t), &slow_factor[*set]);
            let qs: &[usize] = match element {
                Element::Lambda => &[0],
                Element::Dn => &[1],
                Element::Z => &[2, 3],
                Element::Zeta => &[4, 5],
            };
            for &q in qs {
                for (m, v) in majorants[q].iter_mut().zip(&b) {
                    *m += v;
                }
                weights[q] = element_weight(*element);
            }
        }
        let u_majorants: Vec<Vec<f64>> = sets.iter().map(|m| phase_majorant(eph, m)).collect();
        let mut set_weights = vec![0.0; sets.len()];
        for (e, t, set) in &fast {
            set_weights[*set] += element_weight(*e) * t.amplitude.abs();
        }
        let mut node_steps = options.max_node_steps;
        let (degrees, u_degrees) = loop {
            let tau = (node_steps / 2) as f64 * step_years.abs();
            let mut d: Option<Vec<usize>> = (0..6)
                .map(|q| degree_for(weights[q], &majorants[q], tau, options.tolerance))
                .collect();
            let mut ud: Option<Vec<usize>> = Some(Vec::new());
            for (s, u) in u_majorants.iter().enumerate() {
                if s == 0 {
                    // No multipliers: ε = 0, u = 0.
                    if let (Some(dv), Some(uv)) = (d.as_mut(), ud.as_mut()) {
                        dv.push(0);
                        uv.push(0);
                    }
                    continue;
                }
                // u itself (evaluated at each anchor) and ε, whose truncation error
                // accumulates over up to a whole node of steps.
                let inc = increment_majorant(u, step_years.abs());
                let w = set_weights[s];
                let de = degree_for(w * node_steps as f64, &inc, tau, options.tolerance);
                let du = degree_for(w, u, tau, options.tolerance);
                match (d.as_mut(), ud.as_mut(), de, du) {
                    (Some(dv), Some(uv), Some(de), Some(du)) => {
                        dv.push(de);
                        uv.push(du.max(de + 1));
                    }
                    _ => {
                        d = None;
                        ud = None;
                    }
                }
            }
            match (d, ud) {
                (Some(d), Some(ud)) if ud.iter().all(|&x| x <= MAX_DEGREE) => break (d, ud),
                _ if node_steps > 2 => node_steps /= 2,
                _ => break (vec![MAX_DEGREE; nq], vec![MAX_DEGREE; sets.len()]),
            }
        };

        if nq > QCAP {
            return Err(EphemerisError::TooManyMultiplierSets {
                sets: sets.len(),
                max: QCAP - 6,
            });
        }
        let mut order: Vec<usize> = (0..nq).collect();
        order.sort_by(|a, b| degrees[*b].cmp(&degrees[*a]));
        let mut slot_of = vec![0; nq];
        for (i, &q) in order.iter().enumerate() {
            slot_of[q] = i;
        }
        let sorted_degrees: Vec<usize> = order.iter().map(|&q| degrees[q]).collect();
        let group_degrees = group_degrees(&sorted_degrees);
        let element_slots = [
            slot_of[0], slot_of[1], slot_of[2], slot_of[3], slot_of[4], slot_of[5],
        ];
        let per_element: [Vec<((f64, f64), usize)>; 4] = std::array::from_fn(|e| {
            fast_per_element[e]
                .iter()
                .map(|(t, set)| {
                    let nu = t.frequency_rad_per_year;
                    let (s, c) = reduced_angle(0.0, nu, step_years, 0.0).sin_cos();
                    ((c, s), slot_of[6 + set])
                })
                .collect()
        });
        let phasors = PhasorBank::new(per_element, QCAP);
        debug_assert_eq!(phasors.ranges(), fast_ranges);
        // (1 + dn)^(−2/3) = Σ binom(−2/3, k) dn^k, binom by the recurrence
        // c_k = c_{k−1}·(−2/3 − k + 1)/k.
        let mut axis_series = [0.0; 9];
        axis_series[0] = 1.0;
        for k in 1..9 {
            axis_series[k] = axis_series[k - 1] * (-2.0 / 3.0 - (k as f64 - 1.0)) / k as f64;
        }
        // In `build_node`'s order: the Δλ terms, then the slow terms.
        let centre_phasors = CentrePhasors::new(
            eph.delta_lambda
                .iter()
                .flatten()
                .chain(slow_terms.iter().map(|(_, t, _)| t)),
            t0_years,
            step_years,
            node_steps,
        );
        let mut s = SeriesStepper {
            eph,
            t0: t0_years,
            h: step_years,
            index: 0,
            node_steps,
            node_start: 0,
            node_center: 0,
            sets,
            slow_terms,
            slow_sets,
            degrees,
            coeffs: vec![0.0; nq * TERMS],
            values: vec![0.0; nq],
            order,
            slot_of,
            group_degrees,
            coeffs_by_power: Box::new([[0.0; QCAP]; TERMS]),
            sorted_values: [0.0; QCAP],
            u_coeffs: vec![[0.0; TERMS]; u_degrees.len()],
            increment_weights: increment_weights(step_years),
            u_degrees,
            element_slots,
            centre_phasors,
            fast_count: fast.len(),
            fast_terms,
            fast_value_index,
            phasors,
            rotate_next: false,
            lambda_linear_center: 0.0,
            axis_series,
            w_history: [0.0; 5],
            history_len: 0,
            cos_f: 1.0,
            sin_f: 0.0,
            exact_kepler: true,
            lambda: 0.0,
            lambda_periodic: 0.0,
            dn: 0.0,
            z: ZERO,
            zeta: ZERO,
            w: 0.0,
            a_km: 0.0,
            saturn_km: [0.0; 3],
            distance_km: 0.0,
        };
        s.seek(0);
        Ok(s)
    }

    /// Steps per node interval (re-anchoring period).
    pub fn node_steps(&self) -> i64 {
        self.node_steps
    }

    /// Degrees of the node polynomials: λ, dn, z (re, im), ζ (re, im), then the per-step
    /// phase increments ε_s of the fast multiplier sets (set 0, no multipliers, is 0).
    pub fn polynomial_degrees(&self) -> &[usize] {
        &self.degrees
    }

    /// Number of phasor-stepped terms.
    pub fn fast_term_count(&self) -> usize {
        self.fast_count
    }

    /// Exact recomputation for the node interval containing `index`, and exact phasors
    /// at `index`.
    fn build_node(&mut self, index: i64) {
        let k = self.node_steps;
        self.node_start = index.div_euclid(k) * k;
        self.node_center = self.node_start + k / 2;
        let (hi, lo) = grid_time(self.t0, self.h, self.node_center);
        let eph = self.eph;
        // Only the terms up to the highest polynomial degree are needed.
        let nt = (self
            .degrees
            .iter()
            .chain(&self.u_degrees)
            .copied()
            .max()
            .unwrap_or(0)
            + 2)
        .min(TERMS);

        // The phasors of the Δλ terms (in order), then of the slow terms, at the centre.
        let mut centre_phasors = self.centre_phasors.at(self.node_center, (hi, lo)).iter();
        // Δλ_k Taylor coefficients at the centre.
        let mut dl = [[0.0; TERMS]; 8];
        for (kk, terms) in eph.delta_lambda.iter().enumerate() {
            for t in terms {
                let mut c = *centre_phasors.next().expect("one phasor per Δλ term");
                for (p, d) in dl[kk].iter_mut().enumerate().take(nt) {
                    if p > 0 {
                        c = times_i(c, t.frequency_rad_per_year * INVERSE_INTEGERS[p]);
                    }
                    *d += c.im;
                }
            }
        }
        let factor = |m: &[i8; 8]| -> Series {
            let mut u = [0.0; TERMS];
            for (kk, &mk) in m.iter().enumerate() {
                if mk != 0 {
                    for p in 0..TERMS {
                        u[p] += mk as f64 * dl[kk][p];
                    }
                }
            }
            exp_series(&u, nt)
        };
        let mut one = [ZERO; TERMS];
        one[0] = Complex64::new(1.0, 0.0);
        let slow_factors: Vec<Series> = self
            .slow_sets
            .iter()
            .enumerate()
            .map(|(i, m)| if i == 0 { one } else { factor(m) })
            .collect();

        // The carriers A·exp(i(φ + ν(t_c + τ))) summed per element and multiplier set
        // first: the set's factor multiplies their sum (one series product per set and
        // element, not per term).
        let mut carrier_sums = vec![[[ZERO; TERMS]; 4]; self.slow_sets.len()];
        for (element, t, set) in &self.slow_terms {
            let slot = match element {
                Element::Dn => 0,
                Element::Lambda => 1,
                Element::Z => 2,
                Element::Zeta => 3,
            };
            let sum = &mut carrier_sums[*set][slot];
            let mut carrier = *centre_phasors.next().expect("one phasor per slow term");
            sum[0] += carrier;
            for (p, c) in sum.iter_mut().enumerate().take(nt).skip(1) {
                carrier = times_i(carrier, t.frequency_rad_per_year * INVERSE_INTEGERS[p]);
                *c += carrier;
            }
        }
        let mut sums = carrier_sums[0];
        for (set_sums, factor) in carrier_sums.iter().zip(&slow_factors).skip(1) {
            for (sum, carriers) in sums.iter_mut().zip(set_sums) {
                let series = multiply(carriers, factor, nt);
                for (s, v) in sum.iter_mut().zip(&series) {
                    *s += *v;
                }
            }
        }
        let mut put = |q: usize, f: &dyn Fn(usize) -> f64| {
            for p in 0..TERMS {
                self.coeffs[q * TERMS + p] = f(p);
            }
        };
        put(0, &|p| sums[1][p].im);
        put(1, &|p| sums[0][p].re);
        put(2, &|p| sums[2][p].re);
        put(3, &|p| sums[2][p].im);
        put(4, &|p| sums[3][p].re);
        put(5, &|p| sums[3][p].im);
        // Fast sets: u_s's Taylor coefficients (to its degree) and those of the per-step
        // increment ε_s(τ) = u_s(τ) − u_s(τ − h) = Σ_q τ^q Σ_{p>q} u_p C(p,q) (−1)^(p−q+1) h^(p−q).
        for s in 0..self.sets.len() {
            let mut u = [0.0; TERMS];
            if s > 0 {
                for (kk, &mk) in self.sets[s].iter().enumerate() {
                    if mk != 0 {
                        for p in 0..=self.u_degrees[s] {
                            u[p] += mk as f64 * dl[kk][p];
                        }
                    }
                }
            }
            self.u_coeffs[s] = u;
            let q_index = 6 + s;
            for q in 0..TERMS {
                let weights = &self.increment_weights[q];
                let d: f64 = (q + 1..=self.u_degrees[s]).map(|p| u[p] * weights[p]).sum();
                self.coeffs[q_index * TERMS + q] = -d;
            }
        }
        for (i, &q) in self.order.iter().enumerate() {
            for p in 0..TERMS {
                // Zero above the quantity's degree, so padded lanes add nothing.
                self.coeffs_by_power[p][i] = if p <= self.degrees[q] {
                    self.coeffs[q * TERMS + p]
                } else {
                    0.0
                };
            }
        }
        self.lambda_linear_center =
            reduced_angle(eph.lambda0_rad, eph.lambda_rate_rad_per_year, hi, lo);
        self.anchor_phasors(index);
        self.exact_kepler = true;
    }

    fn anchor_phasors(&mut self, index: i64) {
        self.rotate_next = false;
        let (hi, lo) = grid_time(self.t0, self.h, index);
        let tau = (index - self.node_center) as f64 * self.h;
        let u_at: Vec<f64> = (0..self.sets.len())
            .map(|s| {
                let c = &self.u_coeffs[s];
                (0..=self.u_degrees[s])
                    .rev()
                    .fold(0.0, |v, p| v * tau + c[p])
            })
            .collect();
        for (i, t) in self.fast_terms.iter().enumerate() {
            let theta = reduced_angle(t.phase_rad, t.frequency_rad_per_year, hi, lo)
                + u_at[self.fast_value_index[i]];
            let (s, c) = theta.sin_cos();
            self.phasors
                .set_phasor(i, Complex64::new(t.amplitude * c, t.amplitude * s));
        }
    }

    #[inline]
    fn tau(&self) -> f64 {
        (self.index - self.node_center) as f64 * self.h
    }

    /// Evaluates elements, Kepler and position at the current index.
    #[inline]
    fn evaluate(&mut self) {
        let tau = self.tau();
        evaluate_polynomials(
            &mut self.sorted_values,
            &self.coeffs_by_power,
            &self.group_degrees,
            tau,
        );
        let sv = &self.sorted_values;
        let es = self.element_slots;
        let mut lambda_p = sv[es[0]];
        let mut dn = sv[es[1]];
        let mut z = Complex64::new(sv[es[2]], sv[es[3]]);
        let mut zeta = Complex64::new(sv[es[4]], sv[es[5]]);
        // Each fast term: advance its phasor (unless just anchored) by exp(iνh)·exp(iε_s),
        // summed per element.
        let rotate = std::mem::replace(&mut self.rotate_next, true);
        let acc = self.phasors.advance_and_sum(sv, rotate);
        dn += acc[0].re;
        lambda_p += acc[1].im;
        z += acc[2];
        zeta += acc[3];
        let lambda =
            wrap(self.lambda_linear_center + self.eph.lambda_rate_rad_per_year * tau + lambda_p);
        // Kepler: quartic extrapolation of w = F − λ from the last five steps.
        let guess = if self.history_len >= 5 {
            let w = &self.w_history;
            5.0 * w[0] - 10.0 * w[1] + 10.0 * w[2] - 5.0 * w[3] + w[4]
        } else if self.history_len > 0 {
            self.w_history[0]
        } else {
            0.0
        };
        let (w, cos_f, sin_f) = if self.exact_kepler || self.history_len < 5 {
            self.exact_kepler = false;
            solve_kepler(lambda, z.re, z.im, guess)
        } else {
            self.kepler_by_rotation(lambda, z.re, z.im, guess)
        };
        // Carry (cos F, sin F) renormalised to the unit circle, (3 − r²)/2 ≈ 1/r for r ≈ 1
        // (off the critical path: this step's position uses the unscaled pair, whose
        // norm is 1 to ~1e-16).
        let scale = 0.5 * (3.0 - (cos_f * cos_f + sin_f * sin_f));
        self.cos_f = cos_f * scale;
        self.sin_f = sin_f * scale;
        let mut a = self.axis_series[8];
        for k in (0..8).rev() {
            a = a * dn + self.axis_series[k];
        }
        let a_km = self.eph.reference_semi_major_axis_km * a;
        let (v, r_over_a) = saturn_vector_over_a(z, zeta, cos_f, sin_f);
        self.lambda = lambda;
        self.lambda_periodic = lambda_p;
        self.dn = dn;
        self.z = z;
        self.zeta = zeta;
        self.w = w;
        self.a_km = a_km;
        self.saturn_km = [a_km * v[0], a_km * v[1], a_km * v[2]];
        self.distance_km = a_km * r_over_a;
    }

    /// Newton on w = F − λ with cos F, sin F obtained by rotating the previous step's
    /// values (Taylor series of the small rotation), renormalised to the unit circle.
    /// Falls back to exact evaluation if a rotation would exceed `SMALL_ANGLE_RAD`.
    #[inline]
    fn kepler_by_rotation(&self, lambda: f64, k: f64, h: f64, guess: f64) -> (f64, f64, f64) {
        let mut delta = wrap(lambda - self.lambda) + (guess - self.w);
        let (mut c, mut s) = (self.cos_f, self.sin_f);
        let mut w = guess;
        for _ in 0..4 {
            if delta.abs() > SMALL_ANGLE_RAD {
                return solve_kepler(lambda, k, h, w);
            }
            let (sd, cd) = small_sin_cos(delta);
            (c, s) = (c * cd - s * sd, s * cd + c * sd);
            let dw = kepler_newton_correction(w, k, h, c, s);
            w += dw;
            if dw.abs() < KEPLER_CONVERGED {
                let (c2, s2) = turn_by_small_angle(c, s, dw);
                return (w, c2, s2);
            }
            delta = dw;
        }
        solve_kepler(lambda, k, h, w)
    }

    /// λ unreduced, as [`orbit_state`](EphemerisStepper::orbit_state) gives it.
    fn mean_longitude_unreduced(&self) -> f64 {
        let (hi, lo) = grid_time(self.t0, self.h, self.index);
        let rate = self.eph.lambda_rate_rad_per_year;
        self.eph.lambda0_rad + rate * hi + (rate * lo + self.lambda_periodic)
    }

    fn push_w(&mut self) {
        self.w_history.copy_within(0..4, 1);
        self.w_history[0] = self.w;
        self.history_len = (self.history_len + 1).min(5);
    }
}

impl EphemerisStepper for SeriesStepper<'_> {
    fn index(&self) -> i64 {
        self.index
    }

    fn start_years(&self) -> f64 {
        self.t0
    }

    fn step_years(&self) -> f64 {
        self.h
    }

    #[inline]
    fn saturn_from_satellite_km(&self) -> [f64; 3] {
        self.saturn_km
    }

    #[inline]
    fn distance_km(&self) -> f64 {
        self.distance_km
    }

    /// λ unreduced and ζ.
    fn raw_angles(&self) -> [f64; 3] {
        [self.mean_longitude_unreduced(), self.zeta.re, self.zeta.im]
    }

    fn angles_from_raw(&self, raw: [f64; 3]) -> OrbitAngles {
        // As in `orbit_state_from_elements`.
        let zeta = Complex64::new(raw[1], raw[2]);
        OrbitAngles {
            mean_longitude_rad: raw[0],
            node_longitude_rad: zeta.im.atan2(zeta.re),
            inclination_rad: 2.0 * zeta.norm().asin(),
        }
    }

    fn orbit_state(&self) -> OrbitState {
        let tau = self.tau();
        let nq = self.values.len();
        let mut d = vec![0.0; nq];
        for (q, v) in d.iter_mut().enumerate() {
            *v = horner_derivative(
                &self.coeffs[q * TERMS..(q + 1) * TERMS],
                self.degrees[q],
                tau,
            );
        }
        let mut lambda_rate = self.eph.lambda_rate_rad_per_year + d[0];
        let mut z_rate = Complex64::new(d[2], d[3]);
        let mut zeta_rate = Complex64::new(d[4], d[5]);
        let values: Vec<f64> = (0..nq)
            .map(|q| self.sorted_values[self.slot_of[q]])
            .collect();
        let _ = &values;
        // d/dt of A·exp(i(θ + u_s)) = i(ν + u_s') times itself.
        let product_rate = |j: usize| -> Complex64 {
            let set = self.fast_value_index[j];
            let du = horner_derivative(&self.u_coeffs[set], self.u_degrees[set], tau);
            let p = self.phasors.phasor(j);
            let nu = self.fast_terms[j].frequency_rad_per_year;
            p * Complex64::new(0.0, nu + du)
        };
        let r = self.phasors.ranges();
        for j in r[1].0..r[1].1 {
            lambda_rate += product_rate(j).im;
        }
        for j in r[2].0..r[2].1 {
            z_rate += product_rate(j);
        }
        for j in r[3].0..r[3].1 {
            zeta_rate += product_rate(j);
        }
        let el = Elements {
            lambda_reduced: self.lambda,
            lambda_unreduced: self.mean_longitude_unreduced(),
            lambda_rate,
            dn: self.dn,
            z: self.z,
            z_rate,
            zeta: self.zeta,
            zeta_rate,
        };
        let mut state = orbit_state_from_elements(&el, self.a_km, self.w);
        debug_assert_eq!(state.mean_longitude_rad, self.mean_longitude_unreduced());
        // Keep the hot-path vector (identical up to Kepler round-off).
        state.saturn_from_satellite_km = self.saturn_km;
        state.distance_km = self.distance_km;
        state
    }

    #[inline]
    fn advance(&mut self) {
        self.push_w();
        self.index += 1;
        if self.index >= self.node_start + self.node_steps || self.index < self.node_start {
            self.build_node(self.index);
        }
        self.evaluate();
    }

    fn seek(&mut self, index: i64) {
        self.index = index;
        self.history_len = 0;
        self.exact_kepler = true;
        self.build_node(index);
        self.evaluate();
    }
}

// The steppers of a series ephemeris, here rather than in `series.rs` so that the series
// (data and direct evaluation) do not depend on their steppers.
impl SeriesEphemeris {
    /// A fast stepper on the grid `t0 + n·h` (see [`SeriesStepper`]).
    pub fn series_stepper(
        &self,
        t0_years: f64,
        step_years: f64,
    ) -> Result<SeriesStepper<'_>, EphemerisError> {
        SeriesStepper::new(self, t0_years, step_years)
    }

    /// The exact stepper on the coarse grid `t0 + m·(stride·h)`, interpolated onto the
    /// grid `t0 + n·h` (see [`super::interpolated`]); `stride` must be a power of two.
    pub fn interpolated_stepper(
        &self,
        t0_years: f64,
        step_years: f64,
        stride: i64,
    ) -> Result<InterpolatedStepper<'_>, EphemerisError> {
        let coarse = SeriesStepper::new(self, t0_years, stride as f64 * step_years)?;
        Ok(InterpolatedStepper::new(
            self,
            Box::new(coarse),
            t0_years,
            step_years,
            stride,
        ))
    }
}

impl Ephemeris for SeriesEphemeris {
    fn name(&self) -> &str {
        &self.name
    }

    fn state(&self, t_years: f64) -> OrbitState {
        self.state_split(t_years, 0.0)
    }

    fn state_split(&self, t_hi_years: f64, t_lo_years: f64) -> OrbitState {
        self.direct_state(t_hi_years, t_lo_years)
    }

    fn stepper(
        &self,
        t0_years: f64,
        step_years: f64,
    ) -> Result<Box<dyn EphemerisStepper + '_>, EphemerisError> {
        let stride = interpolated::stride_for(&self.position_spectrum(), step_years);
        if stride == 1 {
            Ok(Box::new(SeriesStepper::new(self, t0_years, step_years)?))
        } else {
            Ok(Box::new(
                self.interpolated_stepper(t0_years, step_years, stride)?,
            ))
        }
    }
}
