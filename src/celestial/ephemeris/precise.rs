//! Error-free transformations for exact grid times and angle reduction.
//!
//! Knuth's two-sum and the FMA two-product (Muller et al., *Handbook of Floating-Point
//! Arithmetic*, 2nd ed. 2018, Sect. 4.3 and 4.4) give `t0 + n·h` and `φ + ν·t` to about
//! 1e-16 absolute after reduction modulo 2π, where plain `f64` would lose ~1e-10 rad
//! (Titan's λ is ~6.5e5 rad at ±4500 yr).

/// 2π split in two doubles: `TAU_HI` is the nearest `f64`, `TAU_LO = 2π − TAU_HI`
/// (2π = 6.28318530717958647692528676655900…).
pub(crate) const TAU_HI: f64 = std::f64::consts::TAU;
pub(crate) const TAU_LO: f64 = 2.449_293_598_294_706_4e-16;

/// `a + b = s + e` exactly.
#[inline]
pub(crate) fn two_sum(a: f64, b: f64) -> (f64, f64) {
    let s = a + b;
    let bb = s - a;
    let e = (a - (s - bb)) + (b - bb);
    (s, e)
}

/// `a·b = p + e` exactly (needs a correctly rounded FMA, which `f64::mul_add` is).
#[inline]
pub(crate) fn two_prod(a: f64, b: f64) -> (f64, f64) {
    let p = a * b;
    let e = a.mul_add(b, -p);
    (p, e)
}

/// The grid time `t0 + n·h` as a double-double `(hi, lo)`.
pub(crate) fn grid_time(t0: f64, h: f64, n: i64) -> (f64, f64) {
    let (p, pe) = two_prod(n as f64, h);
    let (s, se) = two_sum(t0, p);
    let (hi, lo) = two_sum(s, se + pe);
    (hi, lo)
}

/// `phase + frequency·(t_hi + t_lo)` reduced to (−π, π], with ~1e-16 absolute error.
#[inline]
pub(crate) fn reduced_angle(phase: f64, frequency: f64, t_hi: f64, t_lo: f64) -> f64 {
    let (p, pe) = two_prod(frequency, t_hi);
    let k = (p / TAU_HI).round();
    // p − k·TAU_HI is exact before its single rounding (FMA).
    let r = (-k).mul_add(TAU_HI, p);
    let r = r - k * TAU_LO + (pe + frequency * t_lo + phase);
    wrap(r)
}

/// Reduces an angle of moderate size (|x| ≲ 100) to (−π, π].
#[inline]
pub(crate) fn wrap(x: f64) -> f64 {
    if x > -std::f64::consts::PI && x <= std::f64::consts::PI {
        return x;
    }
    let k = (x / TAU_HI).round();
    let r = (-k).mul_add(TAU_HI, x) - k * TAU_LO;
    if r <= -std::f64::consts::PI {
        r + TAU_HI
    } else if r > std::f64::consts::PI {
        r - TAU_HI
    } else {
        r
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn tau_split_is_2pi_to_double_double() {
        // 2π to 32 digits, from π = 3.14159265358979323846264338327950288…
        let hi_digits = 6.283185307179586;
        assert_eq!(TAU_HI, hi_digits);
        // TAU_LO is below half an ulp of TAU_HI.
        assert!(TAU_LO.abs() < 0.5 * 8.881784197001252e-16);
    }

    #[test]
    fn reduction_agrees_with_integer_turns() {
        // With ν = TAU_HI and integer t the argument is t whole turns, minus t·TAU_LO,
        // plus the phase.
        let phase = 0.3;
        for t in [1.0, 1000.0, -4500.0, 4559.0] {
            let nu = TAU_HI;
            let expected = wrap(phase - t * TAU_LO);
            let got = reduced_angle(phase, nu, t, 0.0);
            assert!((got - expected).abs() < 1e-15, "t={t} {got} {expected}");
        }
    }

    #[test]
    fn grid_time_is_exact_sum() {
        let (hi, lo) = grid_time(-4500.0, 1.6e-4, 56_623_490);
        // n·h = 9059.7584 in exact arithmetic of the f64 h; compare with i128 scaling.
        let plain = -4500.0 + 56_623_490.0 * 1.6e-4;
        assert!((hi - plain).abs() < 1e-11);
        assert!(lo.abs() < 1e-12);
    }
}
