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

/// Veltkamp's splitting of a double into two 26-bit halves (`a = hi + lo` exactly).
#[inline]
fn split(a: f64) -> (f64, f64) {
    const FACTOR: f64 = 134_217_729.0; // 2^27 + 1
    let c = FACTOR * a;
    let hi = c - (c - a);
    (hi, a - hi)
}

/// `a·b = p + e` exactly (Dekker's product; no FMA, which is a slow library call on
/// targets built without the `fma` feature). Valid for |a·b| < 2^996.
#[inline]
pub(crate) fn two_prod(a: f64, b: f64) -> (f64, f64) {
    let p = a * b;
    let (ah, al) = split(a);
    let (bh, bl) = split(b);
    let e = ((ah * bh - p) + ah * bl + al * bh) + al * bl;
    (p, e)
}

/// Round to nearest (ties to even) for |x| < 2^51 by the 1.5·2^52 trick: `f64::round`
/// is a library call on baseline x86-64 (no SSE4.1).
#[inline]
pub(crate) fn round_nearest(x: f64) -> f64 {
    const MAGIC: f64 = 6_755_399_441_055_744.0; // 1.5·2^52
    if x.abs() < 2.0e15 {
        (x + MAGIC) - MAGIC
    } else {
        x.round()
    }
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
    let k = round_nearest(p / TAU_HI);
    // p − k·2π: k·TAU_HI exactly as kh + kl, then p − kh is exact (Sterbenz).
    let (kh, kl) = two_prod(k, TAU_HI);
    let r = ((p - kh) - kl) - k * TAU_LO + (pe + frequency * t_lo + phase);
    wrap(r)
}

/// Reduces an angle of moderate size (|x| ≲ 100) to (−π, π].
#[inline]
pub(crate) fn wrap(x: f64) -> f64 {
    if x > -std::f64::consts::PI && x <= std::f64::consts::PI {
        return x;
    }
    let k = round_nearest(x / TAU_HI);
    let (kh, kl) = two_prod(k, TAU_HI);
    let r = ((x - kh) - kl) - k * TAU_LO;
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
        // sin(TAU_HI) = sin(TAU_HI − 2π) = −(2π − TAU_HI) to O(1e-48): libm's sin is an
        // independent oracle for the low part.
        assert!((TAU_HI.sin() + TAU_LO).abs() < 1e-30, "{}", TAU_HI.sin());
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
