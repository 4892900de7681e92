//! Seeded synthetic signals with known lines, shared by the engine tests.

use naff::Complex64;
use std::f64::consts::TAU;

/// A known line: frequency in cycles per sample, amplitude, phase (rad) at sample 0.
#[derive(Debug, Clone, Copy)]
pub struct Line {
    pub cycles: f64,
    pub amplitude: f64,
    pub phase: f64,
}

/// A small deterministic generator (SplitMix64) so tests need no RNG crate.
pub struct SplitMix(pub u64);

impl SplitMix {
    pub fn next_u64(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^ (z >> 31)
    }
    /// Uniform in [0, 1).
    pub fn uniform(&mut self) -> f64 {
        (self.next_u64() >> 11) as f64 / (1u64 << 53) as f64
    }
    /// Standard normal (Box–Muller).
    pub fn normal(&mut self) -> f64 {
        let u1 = self.uniform().max(1e-300);
        let u2 = self.uniform();
        (-2.0 * u1.ln()).sqrt() * (TAU * u2).cos()
    }
}

pub fn complex_signal(lines: &[Line], len: usize) -> Vec<Complex64> {
    (0..len)
        .map(|n| {
            lines
                .iter()
                .map(|l| Complex64::from_polar(l.amplitude, TAU * l.cycles * n as f64 + l.phase))
                .sum()
        })
        .collect()
}

pub fn real_signal(lines: &[Line], len: usize) -> Vec<f64> {
    (0..len)
        .map(|n| {
            lines
                .iter()
                .map(|l| l.amplitude * (TAU * l.cycles * n as f64 + l.phase).cos())
                .sum()
        })
        .collect()
}

pub fn single_tone() -> Vec<Line> {
    vec![Line {
        cycles: 0.123_456_789_012_345,
        amplitude: 1.3,
        phase: 0.7,
    }]
}

/// Ten complex lines spanning four decades of amplitude, signed frequencies.
pub fn ten_terms() -> Vec<Line> {
    let cycles = [
        0.0812, -0.2213, 0.3117, 0.0401, -0.0723, 0.1555, -0.3821, 0.2707, 0.4519, -0.0139,
    ];
    cycles
        .iter()
        .enumerate()
        .map(|(k, &c)| Line {
            cycles: c + 1.234_567e-5 * k as f64,
            amplitude: 10f64.powf(-4.0 * k as f64 / 9.0),
            phase: 0.3 + 0.77 * k as f64,
        })
        .collect()
}

/// Thirty complex lines at integer combinations `k·(f1, f2, f3)` of three base
/// frequencies, with amplitudes falling with the order of the combination.
pub fn combination_terms() -> Vec<Line> {
    let base = [0.031_234_567_8, 0.007_654_321, 0.112_233_445_5];
    let mut combos = Vec::new();
    for a in -3i32..=3 {
        for b in -3i32..=3 {
            for c in -2i32..=2 {
                let order = a.abs() + b.abs() + c.abs();
                if order == 0 || order > 3 {
                    continue;
                }
                combos.push((order, [a, b, c]));
            }
        }
    }
    combos.sort_by_key(|(o, k)| (*o, *k));
    combos
        .iter()
        .take(30)
        .enumerate()
        .map(|(i, (order, k))| Line {
            cycles: k[0] as f64 * base[0] + k[1] as f64 * base[1] + k[2] as f64 * base[2],
            amplitude: 0.5f64.powi(*order) * (1.0 + 0.1 * (i % 7) as f64),
            phase: 0.1 * i as f64 - 1.0,
        })
        .collect()
}

/// Eight real cosines, one of them constant.
pub fn real_cosines() -> Vec<Line> {
    let cycles = [0.0, 0.0123, 0.0577, 0.1001, 0.1999, 0.2501, 0.3333, 0.4444];
    cycles
        .iter()
        .enumerate()
        .map(|(k, &c)| Line {
            cycles: c,
            amplitude: 2.0 / (1.0 + k as f64),
            phase: if c == 0.0 { 0.0 } else { -2.0 + 0.5 * k as f64 },
        })
        .collect()
}
