//! The fast cursor of the series ephemerides ("plan once, step many").
//!
//! The grid is `t0 + n·h`, cut into node intervals of `K` steps. At the start of each
//! interval everything is recomputed exactly (double-double grid time, exact angle
//! reduction):
//! - every short-period term (|ν| ≥ [`FAST_CUTOFF_RAD_PER_YEAR`]) gets its phasor
//!   `A·exp(i(φ + ν t))`, which then advances by one complex multiplication per step;
//! - the long-period parts (of λ, dn, z, ζ) and the factors `exp(i Σ m_k Δλ_k)` that the
//!   multipliers attach to the short-period terms get Taylor polynomials about the
//!   interval's centre. Their coefficients are exact derivatives (Δλ_k term by term, the
//!   factor by the power-series exponential `g_n = (1/n) Σ_j j·u_j·g_{n−j}`).
//!
//! The polynomial degrees are chosen once from rigorous majorants of the Taylor
//! coefficients (Σ|A||ν|^p/p!, composed through the exponential), weighted by how much
//! each quantity moves the position, so that every truncation is below 1e-17 of `a`;
//! `K` is halved from 1024 until no degree exceeds [`MAX_DEGREE`].
//! Kepler's equation is solved by one Newton step from a quartic extrapolation of the
//! previous solutions (a second step only when the first correction exceeds 1e-7).

use num_complex::Complex64;

use super::precise::{grid_time, reduced_angle, wrap};
use super::series::{Element, SeriesEphemeris, SeriesTerm};
use super::{
    orbit_state_from_elements, saturn_vector_over_a, solve_kepler, Elements, EphemerisError,
    EphemerisStepper, OrbitState,
};

/// Terms at least this fast (rad/yr) are stepped as phasors; slower ones go into the
/// node polynomials.
pub const FAST_CUTOFF_RAD_PER_YEAR: f64 = 20.0;
/// Highest Taylor degree of a node polynomial.
pub const MAX_DEGREE: usize = 12;
/// Longest node interval, steps.
pub const MAX_NODE_STEPS: i64 = 1024;
const TERMS: usize = MAX_DEGREE + 1;
/// Truncation target per polynomial, in units of `a` (or rad of λ).
const TOLERANCE: f64 = 1e-17;
/// Majorants are summed to this degree to bound the tail.
const BOUND_DEGREE: usize = 40;

type Series = [Complex64; TERMS];

const ZERO: Complex64 = Complex64::new(0.0, 0.0);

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
    /// Fast terms, sorted by element: dn, λ, z, ζ.
    fast_terms: Vec<SeriesTerm>,
    fast_value_index: Vec<usize>,
    fast_ranges: [(usize, usize); 4],
    fast_re: Vec<f64>,
    fast_im: Vec<f64>,
    rot_re: Vec<f64>,
    rot_im: Vec<f64>,
    lambda_linear_center: f64,
    axis_series: [f64; 9],
    w_history: [f64; 5],
    history_len: usize,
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

fn element_weight(e: Element) -> f64 {
    match e {
        Element::Dn => 1.0,
        Element::Lambda => 1.0,
        Element::Z | Element::Zeta => 2.0,
    }
}

/// Majorant of the Taylor coefficients of `Σ_k |m_k| Δλ_k` (p ≥ 1), composed through exp.
fn factor_majorant(eph: &SeriesEphemeris, m: &[i8; 8]) -> Vec<f64> {
    let mut u = vec![0.0; BOUND_DEGREE + 1];
    for (k, terms) in eph.delta_lambda.iter().enumerate() {
        let mk = (m[k] as f64).abs();
        if mk == 0.0 {
            continue;
        }
        for t in terms {
            let mut c = t.amplitude.abs();
            for (p, up) in u.iter_mut().enumerate().skip(1) {
                c *= t.frequency_rad_per_year.abs() / p as f64;
                *up += mk * c;
            }
        }
    }
    let mut g = vec![0.0; BOUND_DEGREE + 1];
    g[0] = 1.0;
    for n in 1..=BOUND_DEGREE {
        let mut s = 0.0;
        for j in 1..=n {
            s += j as f64 * u[j] * g[n - j];
        }
        g[n] = s / n as f64;
    }
    g
}

fn carrier_majorant(t: &SeriesTerm) -> Vec<f64> {
    let mut c = vec![0.0; BOUND_DEGREE + 1];
    c[0] = t.amplitude.abs();
    for p in 1..=BOUND_DEGREE {
        c[p] = c[p - 1] * t.frequency_rad_per_year.abs() / p as f64;
    }
    c
}

fn convolve(a: &[f64], b: &[f64]) -> Vec<f64> {
    let mut c = vec![0.0; a.len()];
    for i in 0..a.len() {
        for j in 0..a.len() - i {
            c[i + j] += a[i] * b[j];
        }
    }
    c
}

/// Smallest degree whose tail is below the tolerance, or `None`.
fn degree_for(weight: f64, majorant: &[f64], tau: f64) -> Option<usize> {
    let mut tail = 0.0;
    let mut powers = vec![1.0; majorant.len()];
    for p in 1..majorant.len() {
        powers[p] = powers[p - 1] * tau;
    }
    // tail(P) = Σ_{p>P} w·B_p·τ^p; scan down from the top.
    let mut best = None;
    for degree in (0..majorant.len()).rev() {
        if weight * tail <= TOLERANCE {
            best = Some(degree);
        } else {
            break;
        }
        tail += majorant[degree] * powers[degree];
    }
    best.filter(|&d| d <= MAX_DEGREE)
}

fn exp_series(u: &[f64; TERMS]) -> Series {
    // exp(i u(τ)): g_0 = exp(i u_0), g_n = (1/n) Σ_{j=1}^{n} j (i u_j) g_{n−j}.
    let mut g = [ZERO; TERMS];
    g[0] = Complex64::from_polar(1.0, u[0]);
    for n in 1..TERMS {
        let mut s = ZERO;
        for j in 1..=n {
            s += Complex64::new(0.0, j as f64 * u[j]) * g[n - j];
        }
        g[n] = s / n as f64;
    }
    g
}

fn multiply(a: &Series, b: &Series) -> Series {
    let mut c = [ZERO; TERMS];
    for i in 0..TERMS {
        for j in 0..TERMS - i {
            c[i + j] += a[i] * b[j];
        }
    }
    c
}

#[inline]
fn horner(c: &[f64], degree: usize, x: f64) -> f64 {
    let mut v = c[degree];
    for k in (0..degree).rev() {
        v = v.mul_add(x, c[k]);
    }
    v
}

#[inline]
fn horner_derivative(c: &[f64], degree: usize, x: f64) -> f64 {
    let mut v = 0.0f64;
    for k in (1..=degree).rev() {
        v = v.mul_add(x, k as f64 * c[k]);
    }
    v
}

impl<'a> SeriesStepper<'a> {
    /// A cursor at index 0 of the grid `t0 + n·h`.
    pub fn new(
        eph: &'a SeriesEphemeris,
        t0_years: f64,
        step_years: f64,
    ) -> Result<Self, EphemerisError> {
        super::validate_grid(t0_years, step_years)?;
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
        let nq = 6 + 2 * sets.len();
        let mut fast_ranges = [(0, 0); 4];
        let mut fast_terms = Vec::new();
        let mut fast_value_index = Vec::new();
        for (slot, element) in [Element::Dn, Element::Lambda, Element::Z, Element::Zeta]
            .into_iter()
            .enumerate()
        {
            let start = fast_terms.len();
            for (e, t, set) in &fast {
                if *e == element {
                    fast_terms.push(*t);
                    fast_value_index.push(6 + 2 * set);
                }
            }
            fast_ranges[slot] = (start, fast_terms.len());
        }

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
        for (s, m) in sets.iter().enumerate() {
            let g = factor_majorant(eph, m);
            majorants[6 + 2 * s] = g.clone();
            majorants[7 + 2 * s] = g;
        }
        for (e, t, set) in &fast {
            let w = element_weight(*e) * t.amplitude.abs();
            weights[6 + 2 * set] += w;
            weights[7 + 2 * set] += w;
        }
        let mut node_steps = MAX_NODE_STEPS;
        let degrees = loop {
            let tau = (node_steps / 2) as f64 * step_years.abs();
            let d: Option<Vec<usize>> = (0..nq)
                .map(|q| {
                    if q == 6 {
                        Some(0) // the constant factor 1 of unmultiplied fast terms
                    } else if q == 7 {
                        Some(0)
                    } else {
                        degree_for(weights[q], &majorants[q], tau)
                    }
                })
                .collect();
            match d {
                Some(d) => break d,
                None if node_steps > 2 => node_steps /= 2,
                None => {
                    break vec![MAX_DEGREE; nq];
                }
            }
        };

        let nf = fast_terms.len();
        let mut rot_re = vec![0.0; nf];
        let mut rot_im = vec![0.0; nf];
        for (i, t) in fast_terms.iter().enumerate() {
            let (s, c) = reduced_angle(0.0, t.frequency_rad_per_year, step_years, 0.0).sin_cos();
            rot_re[i] = c;
            rot_im[i] = s;
        }
        // (1 + dn)^(−2/3) = Σ binom(−2/3, k) dn^k, binom by the recurrence
        // c_k = c_{k−1}·(−2/3 − k + 1)/k.
        let mut axis_series = [0.0; 9];
        axis_series[0] = 1.0;
        for k in 1..9 {
            axis_series[k] = axis_series[k - 1] * (-2.0 / 3.0 - (k as f64 - 1.0)) / k as f64;
        }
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
            fast_terms,
            fast_value_index,
            fast_ranges,
            fast_re: vec![0.0; nf],
            fast_im: vec![0.0; nf],
            rot_re,
            rot_im,
            lambda_linear_center: 0.0,
            axis_series,
            w_history: [0.0; 5],
            history_len: 0,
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

    /// Degrees of the node polynomials: λ, dn, z (re, im), ζ (re, im), then the factors
    /// of the fast multiplier sets (re, im; set 0 is the constant 1).
    pub fn polynomial_degrees(&self) -> &[usize] {
        &self.degrees
    }

    /// Number of phasor-stepped terms.
    pub fn fast_term_count(&self) -> usize {
        self.fast_terms.len()
    }

    /// Exact recomputation for the node interval containing `index`, and exact phasors
    /// at `index`.
    fn build_node(&mut self, index: i64) {
        let k = self.node_steps;
        self.node_start = index.div_euclid(k) * k;
        self.node_center = self.node_start + k / 2;
        let (hi, lo) = grid_time(self.t0, self.h, self.node_center);
        let eph = self.eph;

        // Δλ_k Taylor coefficients at the centre.
        let mut dl = [[0.0; TERMS]; 8];
        for (kk, terms) in eph.delta_lambda.iter().enumerate() {
            for t in terms {
                let theta = reduced_angle(t.phase_rad, t.frequency_rad_per_year, hi, lo);
                let mut c = Complex64::from_polar(t.amplitude, theta);
                for (p, d) in dl[kk].iter_mut().enumerate() {
                    if p > 0 {
                        c *= Complex64::new(0.0, t.frequency_rad_per_year / p as f64);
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
            exp_series(&u)
        };
        let mut one = [ZERO; TERMS];
        one[0] = Complex64::new(1.0, 0.0);
        let slow_factors: Vec<Series> = self
            .slow_sets
            .iter()
            .enumerate()
            .map(|(i, m)| if i == 0 { one } else { factor(m) })
            .collect();

        let mut sums = [[ZERO; TERMS]; 4];
        for (element, t, set) in &self.slow_terms {
            let theta = reduced_angle(t.phase_rad, t.frequency_rad_per_year, hi, lo);
            let mut carrier = [ZERO; TERMS];
            carrier[0] = Complex64::from_polar(t.amplitude, theta);
            for p in 1..TERMS {
                carrier[p] =
                    carrier[p - 1] * Complex64::new(0.0, t.frequency_rad_per_year / p as f64);
            }
            let series = if *set == 0 {
                carrier
            } else {
                multiply(&carrier, &slow_factors[*set])
            };
            let slot = match element {
                Element::Dn => 0,
                Element::Lambda => 1,
                Element::Z => 2,
                Element::Zeta => 3,
            };
            for p in 0..TERMS {
                sums[slot][p] += series[p];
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
        for s in 0..self.sets.len() {
            let g = if s == 0 { one } else { factor(&self.sets[s]) };
            for p in 0..TERMS {
                self.coeffs[(6 + 2 * s) * TERMS + p] = g[p].re;
                self.coeffs[(7 + 2 * s) * TERMS + p] = g[p].im;
            }
        }
        self.lambda_linear_center =
            reduced_angle(eph.lambda0_rad, eph.lambda_rate_rad_per_year, hi, lo);
        self.anchor_phasors(index);
    }

    fn anchor_phasors(&mut self, index: i64) {
        let (hi, lo) = grid_time(self.t0, self.h, index);
        for (i, t) in self.fast_terms.iter().enumerate() {
            let theta = reduced_angle(t.phase_rad, t.frequency_rad_per_year, hi, lo);
            let (s, c) = theta.sin_cos();
            self.fast_re[i] = t.amplitude * c;
            self.fast_im[i] = t.amplitude * s;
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
        for (q, v) in self.values.iter_mut().enumerate() {
            *v = horner(
                &self.coeffs[q * TERMS..(q + 1) * TERMS],
                self.degrees[q],
                tau,
            );
        }
        let values = &self.values;
        let mut lambda_p = values[0];
        let mut dn = values[1];
        let mut z = Complex64::new(values[2], values[3]);
        let mut zeta = Complex64::new(values[4], values[5]);
        let (re, im, vi) = (&self.fast_re, &self.fast_im, &self.fast_value_index);
        let r = self.fast_ranges;
        for j in r[0].0..r[0].1 {
            let (fr, fi) = (values[vi[j]], values[vi[j] + 1]);
            dn += fr * re[j] - fi * im[j];
        }
        for j in r[1].0..r[1].1 {
            let (fr, fi) = (values[vi[j]], values[vi[j] + 1]);
            lambda_p += fr * im[j] + fi * re[j];
        }
        for j in r[2].0..r[2].1 {
            let (fr, fi) = (values[vi[j]], values[vi[j] + 1]);
            z += Complex64::new(fr * re[j] - fi * im[j], fr * im[j] + fi * re[j]);
        }
        for j in r[3].0..r[3].1 {
            let (fr, fi) = (values[vi[j]], values[vi[j] + 1]);
            zeta += Complex64::new(fr * re[j] - fi * im[j], fr * im[j] + fi * re[j]);
        }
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
        let (w, cos_f, sin_f) = solve_kepler(lambda, z.re, z.im, guess);
        let mut a = self.axis_series[8];
        for k in (0..8).rev() {
            a = a.mul_add(dn, self.axis_series[k]);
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
        let values = &self.values;
        let product_rate = |j: usize| -> Complex64 {
            let q = self.fast_value_index[j];
            let f = Complex64::new(values[q], values[q + 1]);
            let df = Complex64::new(d[q], d[q + 1]);
            let p = Complex64::new(self.fast_re[j], self.fast_im[j]);
            let nu = self.fast_terms[j].frequency_rad_per_year;
            df * p + f * p * Complex64::new(0.0, nu)
        };
        let r = self.fast_ranges;
        for j in r[1].0..r[1].1 {
            lambda_rate += product_rate(j).im;
        }
        for j in r[2].0..r[2].1 {
            z_rate += product_rate(j);
        }
        for j in r[3].0..r[3].1 {
            zeta_rate += product_rate(j);
        }
        let (hi, lo) = grid_time(self.t0, self.h, self.index);
        let rate = self.eph.lambda_rate_rad_per_year;
        let el = Elements {
            lambda_reduced: self.lambda,
            lambda_unreduced: self.eph.lambda0_rad + rate * hi + (rate * lo + self.lambda_periodic),
            lambda_rate,
            dn: self.dn,
            z: self.z,
            z_rate,
            zeta: self.zeta,
            zeta_rate,
        };
        let mut state = orbit_state_from_elements(&el, self.a_km, self.w);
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
        } else {
            for i in 0..self.fast_re.len() {
                let (re, im) = (self.fast_re[i], self.fast_im[i]);
                let (c, s) = (self.rot_re[i], self.rot_im[i]);
                self.fast_re[i] = re * c - im * s;
                self.fast_im[i] = re * s + im * c;
            }
        }
        self.evaluate();
    }

    fn seek(&mut self, index: i64) {
        self.index = index;
        self.history_len = 0;
        self.build_node(index);
        self.evaluate();
    }
}
