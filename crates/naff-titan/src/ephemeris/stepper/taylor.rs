//! Taylor series of the node quantities: their arithmetic (products, the exponential,
//! the coefficients of A·exp(iνt)) and rigorous majorants of their coefficients, from
//! which [`degree_for`] picks each polynomial's degree (see [`super`]).

// Series arithmetic indexes several arrays in lockstep; indices read clearer there.
#![allow(clippy::needless_range_loop)]

use num_complex::Complex64;

use crate::ephemeris::series::{Element, SeriesEphemeris, SeriesTerm};

/// Highest Taylor degree of a node polynomial. 16 (rather than 12) lets the interpolated
/// stepper's coarse grid (4h apart) keep node intervals of 512 of its steps instead of
/// 256, which halves the node rebuilds (measured: ~2 % of a full TASS run).
pub(super) const MAX_DEGREE: usize = 16;

/// Coefficients of a polynomial of the highest degree.
pub(super) const TERMS: usize = MAX_DEGREE + 1;

/// Majorants are summed to this degree to bound the tail.
pub(super) const BOUND_DEGREE: usize = 40;

/// A truncated complex Taylor series.
pub(super) type Series = [Complex64; TERMS];

pub(super) const ZERO: Complex64 = Complex64::new(0.0, 0.0);

/// How much a unit error in an element moves the position, relative to `a`.
pub(super) fn element_weight(e: Element) -> f64 {
    match e {
        Element::Dn => 1.0,
        Element::Lambda => 1.0,
        Element::Z | Element::Zeta => 2.0,
    }
}

/// Majorant of the Taylor coefficients of `exp(i Σ_k m_k Δλ_k)`: [`phase_majorant`]
/// composed through the exponential's power series (`g_n = (1/n) Σ_j j·u_j·g_{n−j}`).
pub(super) fn factor_majorant(eph: &SeriesEphemeris, m: &[i8; 8]) -> Vec<f64> {
    let u = phase_majorant(eph, m);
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

/// Majorant of the Taylor coefficients of u = Σ_k m_k Δλ_k (p ≥ 1; p = 0 set to 0).
pub(super) fn phase_majorant(eph: &SeriesEphemeris, m: &[i8; 8]) -> Vec<f64> {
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
    u
}

/// Majorant of the coefficients of ε(τ) = u(τ) − u(τ − h):
/// d_q ≤ Σ_{p>q} U_p C(p, q) h^(p−q).
pub(super) fn increment_majorant(u: &[f64], h: f64) -> Vec<f64> {
    let n = u.len();
    let mut d = vec![0.0; n];
    for q in 0..n {
        let mut binom = 1.0; // C(p, q) for p = q
        let mut hp = 1.0;
        for p in q + 1..n {
            binom *= p as f64 / (p - q) as f64;
            hp *= h;
            d[q] += u[p] * binom * hp;
        }
    }
    d
}

pub(super) fn carrier_majorant(t: &SeriesTerm) -> Vec<f64> {
    let mut c = vec![0.0; BOUND_DEGREE + 1];
    c[0] = t.amplitude.abs();
    for p in 1..=BOUND_DEGREE {
        c[p] = c[p - 1] * t.frequency_rad_per_year.abs() / p as f64;
    }
    c
}

pub(super) fn convolve(a: &[f64], b: &[f64]) -> Vec<f64> {
    let mut c = vec![0.0; a.len()];
    for i in 0..a.len() {
        for j in 0..a.len() - i {
            c[i + j] += a[i] * b[j];
        }
    }
    c
}

/// 1/p for p < TERMS (entry 0 unused): the Taylor recurrences multiply by ν/p.
pub(super) const INVERSE_INTEGERS: [f64; TERMS] = {
    let mut inverse = [0.0; TERMS];
    let mut p = 1;
    while p < TERMS {
        inverse[p] = 1.0 / p as f64;
        p += 1;
    }
    inverse
};

/// c·(i x), with two multiplications (the Taylor coefficients of A·exp(iνt) are
/// c_p = c_{p−1}·iν/p).
#[inline]
pub(super) fn times_i(c: Complex64, x: f64) -> Complex64 {
    Complex64::new(-c.im * x, c.re * x)
}

/// C(p, q)·(−h)^(p−q) for p > q, by C(p, q) = C(p − 1, q)·p/(p − q) (see
/// [`SeriesStepper::build_node`]).
pub(super) fn increment_weights(h: f64) -> [[f64; TERMS]; TERMS] {
    let mut w = [[0.0; TERMS]; TERMS];
    for (q, row) in w.iter_mut().enumerate() {
        let mut binom = 1.0;
        let mut hp = 1.0;
        for p in q + 1..TERMS {
            binom *= p as f64 / (p - q) as f64;
            hp *= -h;
            row[p] = binom * hp;
        }
    }
    w
}

/// Smallest degree whose tail is below the tolerance, or `None`.
pub(super) fn degree_for(weight: f64, majorant: &[f64], tau: f64, tolerance: f64) -> Option<usize> {
    let mut tail = 0.0;
    let mut powers = vec![1.0; majorant.len()];
    for p in 1..majorant.len() {
        powers[p] = powers[p - 1] * tau;
    }
    // tail(P) = Σ_{p>P} w·B_p·τ^p; scan down from the top.
    let mut best = None;
    for degree in (0..majorant.len()).rev() {
        if weight * tail <= tolerance {
            best = Some(degree);
        } else {
            break;
        }
        tail += majorant[degree] * powers[degree];
    }
    best.filter(|&d| d <= MAX_DEGREE)
}

/// exp(i u(τ)) to `nt` terms: g_0 = exp(i u_0), g_n = (1/n) Σ_{j=1}^{n} j (i u_j) g_{n−j}.
pub(super) fn exp_series(u: &[f64; TERMS], nt: usize) -> Series {
    let mut g = [ZERO; TERMS];
    g[0] = Complex64::from_polar(1.0, u[0]);
    for n in 1..nt {
        let mut s = ZERO;
        for j in 1..=n {
            s += Complex64::new(0.0, j as f64 * u[j]) * g[n - j];
        }
        g[n] = s / n as f64;
    }
    g
}

/// Product of two series, to `nt` terms.
pub(super) fn multiply(a: &Series, b: &Series, nt: usize) -> Series {
    let mut c = [ZERO; TERMS];
    for i in 0..nt {
        for j in 0..nt - i {
            c[i + j] += a[i] * b[j];
        }
    }
    c
}
