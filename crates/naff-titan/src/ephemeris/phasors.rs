//! The short-period terms of a series ephemeris as phasors advanced by one complex
//! multiplication per step (see [`super::stepper`]), stored in structure-of-arrays form
//! with each element's terms padded to a multiple of four, so that a group of four
//! lanes always belongs to one element and the advance and the per-element sums are one
//! pass in 256-bit registers.

use num_complex::Complex64;

/// Lanes per group.
pub(super) const LANES: usize = 4;

/// Lays out per-element lists (dn, λ, z, ζ) one after another, each padded with `pad`
/// to whole groups of [`LANES`]; returns the lanes and each element's `(start, end)`.
/// The bank and its owner's per-term data share this layout.
pub(super) fn lay_out<T: Copy>(per_element: &[Vec<T>; 4], pad: T) -> (Vec<T>, [(usize, usize); 4]) {
    let mut lanes = Vec::new();
    let mut ranges = [(0, 0); 4];
    for (range, terms) in ranges.iter_mut().zip(per_element) {
        let start = lanes.len();
        lanes.extend_from_slice(terms);
        lanes.resize(start + terms.len().div_ceil(LANES) * LANES, pad);
        *range = (start, lanes.len());
    }
    (lanes, ranges)
}

/// The phasors `A·exp(iθ)` of the fast terms, sorted by element (dn, λ, z, ζ) and
/// padded with zero terms (amplitude 0, rotation 1), which stay 0.
#[derive(Debug, Clone)]
pub(super) struct PhasorBank {
    re: Vec<f64>,
    im: Vec<f64>,
    /// exp(iνh) of each term.
    rot_re: Vec<f64>,
    rot_im: Vec<f64>,
    /// Slot of each term's per-step phase increment ε in the evaluated quantities
    /// (below `values_len`, checked in [`PhasorBank::new`]).
    eps_slot: Vec<usize>,
    /// Term ranges per element, `(start, end)`, multiples of [`LANES`].
    ranges: [(usize, usize); 4],
    /// Every ε slot is below this.
    values_len: usize,
}

impl PhasorBank {
    /// A bank for terms with rotations `exp(iνh)` (`rotations`, as (cos, sin)) and ε
    /// slots, per element; padding is added here. Panics if a slot is not below
    /// `values_len` (an internal invariant of the stepper).
    pub(super) fn new(per_element: [Vec<((f64, f64), usize)>; 4], values_len: usize) -> Self {
        let (lanes, ranges) = lay_out(&per_element, ((1.0, 0.0), 0));
        for &(_, slot) in &lanes {
            assert!(slot < values_len, "ε slot {slot} out of {values_len}");
        }
        PhasorBank {
            re: vec![0.0; lanes.len()],
            im: vec![0.0; lanes.len()],
            rot_re: lanes.iter().map(|&((c, _), _)| c).collect(),
            rot_im: lanes.iter().map(|&((_, s), _)| s).collect(),
            eps_slot: lanes.iter().map(|&(_, slot)| slot).collect(),
            ranges,
            values_len,
        }
    }

    /// Lane ranges per element (dn, λ, z, ζ), padding included.
    pub(super) fn ranges(&self) -> [(usize, usize); 4] {
        self.ranges
    }

    /// The phasor of lane `i`.
    pub(super) fn phasor(&self, i: usize) -> Complex64 {
        Complex64::new(self.re[i], self.im[i])
    }

    /// Sets the phasor of lane `i`.
    pub(super) fn set_phasor(&mut self, i: usize, value: Complex64) {
        self.re[i] = value.re;
        self.im[i] = value.im;
    }

    /// When `rotate`, P ← P·exp(iνh)·exp(iε) for every term, with ε = `values[slot]` and
    /// exp(iε) = 1 − ε²/2 + i(ε − ε³/6) for |ε| ≲ 1e-6 (the next terms are below 1e-24);
    /// then the sum of the phasors per element (dn, λ, z, ζ).
    #[inline]
    pub(super) fn advance_and_sum(&mut self, values: &[f64], rotate: bool) -> [Complex64; 4] {
        #[cfg(target_arch = "x86_64")]
        if naff::simd::use_avx2_fma() {
            // SAFETY: the CPU supports AVX2 and FMA (`use_avx2_fma` checks it).
            return unsafe { self.advance_and_sum_avx2_fma(values, rotate) };
        }
        self.advance_and_sum_portable(values, rotate)
    }

    /// [`PhasorBank::advance_and_sum`] without SIMD (the reference for the AVX2 path).
    pub(super) fn advance_and_sum_portable(
        &mut self,
        values: &[f64],
        rotate: bool,
    ) -> [Complex64; 4] {
        let mut sums = [Complex64::new(0.0, 0.0); 4];
        for (sum, &(start, end)) in sums.iter_mut().zip(&self.ranges) {
            for i in start..end {
                if rotate {
                    let e = values[self.eps_slot[i]];
                    let e2 = e * e;
                    let (er, ei) = (1.0 - 0.5 * e2, e * (1.0 - e2 * (1.0 / 6.0)));
                    let (c, s) = (self.rot_re[i], self.rot_im[i]);
                    let (cr, ci) = (c * er - s * ei, c * ei + s * er);
                    let (x, y) = (self.re[i], self.im[i]);
                    self.re[i] = x * cr - y * ci;
                    self.im[i] = x * ci + y * cr;
                }
                *sum += Complex64::new(self.re[i], self.im[i]);
            }
        }
        sums
    }

    /// [`PhasorBank::advance_and_sum`] four lanes at a time, with the products fused (results differ from the portable path by rounding, ~1e-16).
    ///
    /// # Safety
    /// The CPU must support AVX2 and FMA.
    #[cfg(target_arch = "x86_64")]
    #[target_feature(enable = "avx2,fma")]
    unsafe fn advance_and_sum_avx2_fma(&mut self, values: &[f64], rotate: bool) -> [Complex64; 4] {
        use std::arch::x86_64::*;
        // The layout invariants are established in `new` (and the fields are private to
        // this module); only the caller's slice needs checking.
        assert!(values.len() >= self.values_len);
        debug_assert!(self.ranges.iter().all(|&(start, end)| start % LANES == 0
            && end % LANES == 0
            && start <= end
            && end <= self.re.len()));
        debug_assert!([
            self.im.len(),
            self.rot_re.len(),
            self.rot_im.len(),
            self.eps_slot.len()
        ]
        .iter()
        .all(|&n| n == self.re.len()));
        debug_assert!(self.eps_slot.iter().all(|&slot| slot < self.values_len));
        let values_ptr = values.as_ptr();
        let mut sums = [Complex64::new(0.0, 0.0); 4];
        // SAFETY: every index below is < len (the ranges are multiples of LANES within
        // the arrays, all of length len, see `new`) and every gathered slot is below
        // `values_len` ≤ values.len() (checked above);
        // AVX2 and FMA are enabled for this function.
        unsafe {
            let one = _mm256_set1_pd(1.0);
            let half = _mm256_set1_pd(0.5);
            let sixth = _mm256_set1_pd(1.0 / 6.0);
            for (sum, &(start, end)) in sums.iter_mut().zip(&self.ranges) {
                let mut acc_re = _mm256_setzero_pd();
                let mut acc_im = _mm256_setzero_pd();
                let mut i = start;
                while i < end {
                    let re_ptr = self.re.as_mut_ptr().add(i);
                    let im_ptr = self.im.as_mut_ptr().add(i);
                    let mut x = _mm256_loadu_pd(re_ptr);
                    let mut y = _mm256_loadu_pd(im_ptr);
                    if rotate {
                        // Four scalar loads: the gather instruction is slow on CPUs with
                        // the Gather Data Sampling mitigation.
                        // i + 3 < end ≤ len (asserted above).
                        let slot = |k: usize| {
                            debug_assert!(i + k < self.eps_slot.len());
                            *self.eps_slot.get_unchecked(i + k)
                        };
                        let e = _mm256_set_pd(
                            *values_ptr.add(slot(3)),
                            *values_ptr.add(slot(2)),
                            *values_ptr.add(slot(1)),
                            *values_ptr.add(slot(0)),
                        );
                        let e2 = _mm256_mul_pd(e, e);
                        let er = _mm256_fnmadd_pd(half, e2, one);
                        let ei = _mm256_mul_pd(e, _mm256_fnmadd_pd(e2, sixth, one));
                        let c = _mm256_loadu_pd(self.rot_re.as_ptr().add(i));
                        let s = _mm256_loadu_pd(self.rot_im.as_ptr().add(i));
                        let cr = _mm256_fmsub_pd(c, er, _mm256_mul_pd(s, ei));
                        let ci = _mm256_fmadd_pd(c, ei, _mm256_mul_pd(s, er));
                        let x_new = _mm256_fmsub_pd(x, cr, _mm256_mul_pd(y, ci));
                        let y_new = _mm256_fmadd_pd(x, ci, _mm256_mul_pd(y, cr));
                        x = x_new;
                        y = y_new;
                        _mm256_storeu_pd(re_ptr, x);
                        _mm256_storeu_pd(im_ptr, y);
                    }
                    acc_re = _mm256_add_pd(acc_re, x);
                    acc_im = _mm256_add_pd(acc_im, y);
                    i += LANES;
                }
                let mut lanes_re = [0.0; LANES];
                let mut lanes_im = [0.0; LANES];
                _mm256_storeu_pd(lanes_re.as_mut_ptr(), acc_re);
                _mm256_storeu_pd(lanes_im.as_mut_ptr(), acc_im);
                *sum = Complex64::new(
                    (lanes_re[0] + lanes_re[1]) + (lanes_re[2] + lanes_re[3]),
                    (lanes_im[0] + lanes_im[1]) + (lanes_im[2] + lanes_im[3]),
                );
            }
        }
        sums
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Padding keeps the element ranges in groups of four and adds nothing; the portable
    /// path agrees with a direct complex product to rounding, and the AVX2/FMA path with
    /// the portable one (compared only on CPUs with AVX2 and FMA; elsewhere the test
    /// says so).
    #[test]
    fn both_paths_match_direct_rotation_and_sums() {
        let angle = |k: usize| 0.1 + 0.37 * k as f64;
        let per_element: [Vec<((f64, f64), usize)>; 4] = std::array::from_fn(|e| {
            (0..(3 * e + 1))
                .map(|k| ((angle(k).cos(), angle(k).sin()), (k + e) % 5))
                .collect()
        });
        let values = [1e-7, -3e-7, 0.0, 8e-7, 2e-6];
        let mut bank = PhasorBank::new(per_element.clone(), values.len());
        for (e, &(s, end)) in bank.ranges.iter().enumerate() {
            assert_eq!((end - s) % LANES, 0);
            assert!(end - s >= per_element[e].len());
        }
        for i in 0..bank.re.len() {
            bank.re[i] = 1.0 + i as f64;
            bank.im[i] = 0.5 - i as f64;
        }
        // Padding lanes start at zero, as after an anchoring.
        for (e, &(s, _)) in bank.ranges.iter().enumerate() {
            for i in s + per_element[e].len()..bank.ranges[e].1 {
                bank.re[i] = 0.0;
                bank.im[i] = 0.0;
            }
        }
        let mut expected = [Complex64::new(0.0, 0.0); 4];
        for (e, terms) in per_element.iter().enumerate() {
            let s = bank.ranges[e].0;
            for (k, &((c, sn), slot)) in terms.iter().enumerate() {
                let p = Complex64::new(bank.re[s + k], bank.im[s + k]);
                let r = Complex64::new(c, sn) * Complex64::from_polar(1.0, values[slot]);
                expected[e] += p * r;
            }
        }
        let mut portable = bank.clone();
        let a = portable.advance_and_sum_portable(&values, true);
        for e in 0..4 {
            assert!(
                (a[e] - expected[e]).norm() < 1e-13,
                "{e}: {} {}",
                a[e],
                expected[e]
            );
        }
        // Without rotation, only the sums.
        let c = portable.advance_and_sum_portable(&values, false);
        for e in 0..4 {
            assert!((c[e] - a[e]).norm() < 1e-13);
        }
        if !naff::simd::avx2_fma_detected() {
            println!("note: this CPU lacks AVX2/FMA; the fused phasor advance is not compared");
            return;
        }
        #[cfg(target_arch = "x86_64")]
        {
            let mut fused = bank.clone();
            // SAFETY: the CPU supports AVX2 and FMA (checked above).
            let b = unsafe { fused.advance_and_sum_avx2_fma(&values, true) };
            for e in 0..4 {
                assert!((b[e] - a[e]).norm() < 1e-13, "{e}: {} {}", b[e], a[e]);
            }
            for (x, y) in fused.re.iter().zip(&portable.re) {
                assert!((x - y).abs() < 1e-13, "{x} {y}");
            }
            for (x, y) in fused.im.iter().zip(&portable.im) {
                assert!((x - y).abs() < 1e-13, "{x} {y}");
            }
            // SAFETY: as above.
            let d = unsafe { fused.advance_and_sum_avx2_fma(&values, false) };
            for e in 0..4 {
                assert!((d[e] - b[e]).norm() < 1e-13);
            }
        }
    }
}
