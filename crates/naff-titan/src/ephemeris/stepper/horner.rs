//! Evaluation of the node polynomials at one τ: Horner's scheme on groups of four
//! quantities, with an AVX2/FMA kernel chosen at run time ([`naff::simd`]) and its
//! portable twin.

use super::taylor::{MAX_DEGREE, TERMS};

/// Capacity for polynomial quantities (6 + 2 per fast multiplier set).
pub(super) const QCAP: usize = 128; // a power of two (slots are masked with QCAP − 1)

/// The degree of each group of four quantities sorted by decreasing degree: that of
/// its first member (the group is padded with zero coefficients above each member's own
/// degree).
pub(super) fn group_degrees(sorted_degrees: &[usize]) -> Vec<usize> {
    sorted_degrees.chunks(4).map(|g| g[0]).collect()
}

/// Evaluation of all node polynomials at `tau`, four quantities at a time (the sorted
/// quantities come in lanes of four, padded with zero coefficients): Horner's scheme per
/// lane group, to the group's degree, with the accumulators in registers. A separate
/// function so that the slices are known not to alias (which lets the compiler
/// vectorise); fixed-size rows drop the bounds checks.
#[inline(never)]
pub(super) fn evaluate_polynomials(
    vals: &mut [f64; QCAP],
    rows: &[[f64; QCAP]; TERMS],
    group_degrees: &[usize],
    tau: f64,
) {
    #[cfg(target_arch = "x86_64")]
    if naff::simd::use_avx2_fma() {
        // SAFETY: the CPU supports AVX2 and FMA (`use_avx2_fma` checks it).
        return unsafe { evaluate_polynomials_avx2_fma(vals, rows, group_degrees, tau) };
    }
    evaluate_polynomials_body(vals, rows, group_degrees, tau);
}

/// [`evaluate_polynomials`] with the four lanes of a group in one 256-bit register and
/// fused multiply-adds (results differ from the portable path by rounding, ~1e-16).
///
/// # Safety
/// The CPU must support AVX2 and FMA.
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2,fma")]
pub(super) unsafe fn evaluate_polynomials_avx2_fma(
    vals: &mut [f64; QCAP],
    rows: &[[f64; QCAP]; TERMS],
    group_degrees: &[usize],
    tau: f64,
) {
    use std::arch::x86_64::{
        __m256d, _mm256_fmadd_pd, _mm256_loadu_pd, _mm256_set1_pd, _mm256_storeu_pd,
    };
    const LANES: usize = 4;
    /// Horner's scheme to degree D on the lanes `base .. base + 4`, unrolled.
    ///
    /// # Safety
    /// `base + 4 ≤ QCAP`, `D < TERMS`; AVX2 and FMA available.
    #[inline(always)]
    unsafe fn horner<const D: usize>(
        rows: &[[f64; QCAP]; TERMS],
        base: usize,
        t: __m256d,
    ) -> __m256d {
        // SAFETY: the loads stay inside rows 0..=D (< TERMS), lanes base..base + 4
        // (≤ QCAP), as the caller guarantees.
        unsafe {
            let mut acc = _mm256_loadu_pd(rows[D].as_ptr().add(base));
            for p in (0..D).rev() {
                acc = _mm256_fmadd_pd(acc, t, _mm256_loadu_pd(rows[p].as_ptr().add(base)));
            }
            acc
        }
    }
    // `SeriesStepper::with_options` refuses more than QCAP quantities and caps every
    // degree at MAX_DEGREE, so neither the `take` below nor the last match arm drops or
    // truncates anything.
    debug_assert!(
        group_degrees.len() <= QCAP / LANES,
        "{} groups of four quantities exceed the capacity {QCAP}",
        group_degrees.len()
    );
    let t = _mm256_set1_pd(tau);
    for (g, &degree) in group_degrees.iter().take(QCAP / LANES).enumerate() {
        let base = g * LANES;
        debug_assert!(degree <= MAX_DEGREE, "degree {degree} > {MAX_DEGREE}");
        // SAFETY: base + 4 ≤ QCAP (at most QCAP/4 groups) and every degree below is
        // < TERMS, so every load and the store stay inside their rows; AVX2 and FMA are
        // enabled for this function.
        unsafe {
            let acc = match degree {
                0 => horner::<0>(rows, base, t),
                1 => horner::<1>(rows, base, t),
                2 => horner::<2>(rows, base, t),
                3 => horner::<3>(rows, base, t),
                4 => horner::<4>(rows, base, t),
                5 => horner::<5>(rows, base, t),
                6 => horner::<6>(rows, base, t),
                7 => horner::<7>(rows, base, t),
                8 => horner::<8>(rows, base, t),
                9 => horner::<9>(rows, base, t),
                10 => horner::<10>(rows, base, t),
                11 => horner::<11>(rows, base, t),
                12 => horner::<12>(rows, base, t),
                13 => horner::<13>(rows, base, t),
                14 => horner::<14>(rows, base, t),
                15 => horner::<15>(rows, base, t),
                _ => horner::<MAX_DEGREE>(rows, base, t),
            };
            _mm256_storeu_pd(vals.as_mut_ptr().add(base), acc);
        }
    }
}

/// The portable form of [`evaluate_polynomials_avx2_fma`] (same scheme, unfused).
#[inline(always)]
pub(super) fn evaluate_polynomials_body(
    vals: &mut [f64; QCAP],
    rows: &[[f64; QCAP]; TERMS],
    group_degrees: &[usize],
    tau: f64,
) {
    const LANES: usize = 4;
    // As in the AVX2 form: the capacity and the degree cap are enforced at construction.
    debug_assert!(group_degrees.len() <= QCAP / LANES);
    for (g, &degree) in group_degrees.iter().take(QCAP / LANES).enumerate() {
        let base = g * LANES;
        debug_assert!(degree <= MAX_DEGREE, "degree {degree} > {MAX_DEGREE}");
        let degree = degree.min(TERMS - 1);
        let mut acc: [f64; LANES] = std::array::from_fn(|l| rows[degree][base + l]);
        for p in (0..degree).rev() {
            let row = &rows[p];
            for l in 0..LANES {
                acc[l] = acc[l] * tau + row[base + l];
            }
        }
        vals[base..base + LANES].copy_from_slice(&acc);
    }
}

#[inline]
pub(super) fn horner_derivative(c: &[f64], degree: usize, x: f64) -> f64 {
    let mut v = 0.0f64;
    for k in (1..=degree).rev() {
        v = v * x + k as f64 * c[k];
    }
    v
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Degrees sorted downwards, padded lanes zero: the portable evaluation and the
    /// AVX2/FMA one agree with a plain Horner evaluation of each quantity (the AVX2/FMA
    /// one compared only on CPUs with AVX2 and FMA; elsewhere the test says so).
    #[test]
    fn polynomial_evaluation_matches_horner_per_quantity() {
        let degrees = [12, 12, 9, 7, 7, 5, 5, 3, 2, 1, 0];
        let mut rows = Box::new([[0.0; QCAP]; TERMS]);
        let mut seed = 0x9e37_79b9_7f4a_7c15_u64;
        for (i, &d) in degrees.iter().enumerate() {
            for row in rows.iter_mut().take(d + 1) {
                seed ^= seed << 13;
                seed ^= seed >> 7;
                seed ^= seed << 17;
                row[i] = (seed >> 11) as f64 / (1u64 << 53) as f64 - 0.5;
            }
        }
        let groups = group_degrees(&degrees);
        assert_eq!(groups, [12, 7, 2]);
        let tau = 0.37;
        let mut portable = [0.0; QCAP];
        evaluate_polynomials_body(&mut portable, &rows, &groups, tau);
        let horner: Vec<f64> = degrees
            .iter()
            .enumerate()
            .map(|(i, &d)| (0..=d).rev().fold(0.0, |v, p| v * tau + rows[p][i]))
            .collect();
        for (i, h) in horner.iter().enumerate() {
            assert!((portable[i] - h).abs() <= 1e-15, "{i}");
        }
        assert!(portable[degrees.len()..].iter().all(|&v| v == 0.0));
        if !naff::simd::avx2_fma_detected() {
            println!("note: this CPU lacks AVX2/FMA; the fused Horner kernel is not compared");
            return;
        }
        #[cfg(target_arch = "x86_64")]
        {
            let mut fused = [0.0; QCAP];
            // SAFETY: the CPU supports AVX2 and FMA (checked above).
            unsafe { evaluate_polynomials_avx2_fma(&mut fused, &rows, &groups, tau) };
            for (i, h) in horner.iter().enumerate() {
                assert!((fused[i] - h).abs() <= 1e-15, "{i}");
            }
            assert!(fused[degrees.len()..].iter().all(|&v| v == 0.0));
        }
    }
}
