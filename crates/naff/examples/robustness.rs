//! Robustness of the engine on non-ideal signals, with default options unless stated:
//! clean tones, a drifting line, nested consistency over the term count, and scale.
//!
//! `cargo run --release --example robustness` prints the tables quoted in the README's
//! "Robustness" section.

use naff::{Complex64, Naff, Series};
use std::f64::consts::TAU;

/// SplitMix64, so the example needs no RNG crate.
struct SplitMix(u64);
impl SplitMix {
    fn next_u64(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^ (z >> 31)
    }
    fn uniform(&mut self) -> f64 {
        (self.next_u64() >> 11) as f64 / (1u64 << 53) as f64
    }
}

/// Rounds to 17 significant digits, as tracking codes write their output.
fn digits17(x: f64) -> f64 {
    format!("{x:.16e}").parse().expect("a number")
}

fn clean_tones(complex: bool) {
    let mut rng = SplitMix(12);
    let len = 1024;
    let (mut wrong, mut worst_df, mut worst_da, mut max_amp) = (0, 0.0f64, 0.0f64, 0.0f64);
    let mut counts = Vec::new();
    for _ in 0..30 {
        let q = 0.05 + 0.4 * rng.uniform();
        let phi = TAU * rng.uniform();
        let series = if complex {
            let z = (0..len)
                .map(|n| {
                    let c = Complex64::from_polar(0.7, TAU * q * n as f64 + phi);
                    Complex64::new(digits17(c.re), digits17(c.im))
                })
                .collect();
            Series::complex(z, 1.0, 0.0).unwrap()
        } else {
            let x = (0..len)
                .map(|n| digits17(0.7 * (TAU * q * n as f64 + phi).cos()))
                .collect();
            Series::real(x, 1.0, 0.0).unwrap()
        };
        let d = Naff::builder()
            .build(len)
            .unwrap()
            .decompose(&series)
            .unwrap();
        let t = &d.terms[0];
        let df = (t.frequency_cycles() - q).abs();
        let da = (t.amplitude - 0.7).abs() / 0.7;
        worst_df = worst_df.max(df);
        worst_da = worst_da.max(da);
        if df > 1e-12 || da > 1e-12 {
            wrong += 1;
        }
        max_amp = d.terms.iter().map(|t| t.amplitude).fold(max_amp, f64::max);
        counts.push(d.terms.len());
    }
    println!(
        "clean tones ({}): {wrong}/30 first terms wrong (>1e-12); worst |Δν| {worst_df:.1e} cycles, \
         worst |ΔA|/A {worst_da:.1e}; largest amplitude {max_amp:.3}; terms returned {:?}",
        if complex { "complex" } else { "real" },
        counts
    );
}

fn drift_table() {
    let len = 4096;
    let nu0 = 0.2;
    println!("\ndrift table (N = {len}, unit line drifting by D bins + 0.01 at 0.31):");
    println!("| drift D | K = 1 | K = 5 | K = 10 | K = 20 | default |");
    println!("|---|---|---|---|---|---|");
    for drift in [0.05, 0.2, 0.5, 1.0, 2.0] {
        let n2 = (len * len) as f64;
        let z: Vec<Complex64> = (0..len)
            .map(|n| {
                let n = n as f64;
                Complex64::from_polar(1.0, TAU * (nu0 * n + 0.5 * drift * n * n / n2))
                    + Complex64::from_polar(0.01, TAU * 0.31 * n)
            })
            .collect();
        let series = Series::complex(z, 1.0, 0.0).unwrap();
        let mean = nu0 + 0.5 * drift / len as f64;
        let mut row = format!("| {drift} bin |");
        for k in [Some(1), Some(5), Some(10), Some(20), None] {
            let mut b = Naff::builder();
            if let Some(k) = k {
                b = b.max_terms(k);
            }
            let d = b.build(len).unwrap().decompose(&series).unwrap();
            let strongest = d
                .terms
                .iter()
                .max_by(|a, b| a.amplitude.total_cmp(&b.amplitude))
                .unwrap();
            let off = (strongest.frequency_cycles() - mean) * len as f64;
            let largest = d.terms.iter().map(|t| t.amplitude).fold(0.0, f64::max);
            let near = d
                .terms
                .iter()
                .filter(|t| ((t.frequency_cycles() - mean) * len as f64).abs() < 3.0)
                .count();
            row += &format!(
                " amp {:.4}, {:+.3} bin, {} near, {} terms, max {:.3} |",
                strongest.amplitude,
                off,
                near,
                d.terms.len(),
                largest
            );
        }
        println!("{row}");
    }
}

fn scale() {
    let len = 1024;
    let x: Vec<f64> = (0..len)
        .map(|n| {
            let n = n as f64;
            0.7 * (TAU * 0.31 * n + 0.4).cos() + 0.05 * (TAU * 0.1234 * n).cos()
        })
        .collect();
    println!("\nscale invariance (real, two tones, default options):");
    let base = Naff::builder()
        .build(len)
        .unwrap()
        .decompose(&Series::real(x.clone(), 1.0, 0.0).unwrap())
        .unwrap();
    for c in [1e-300, 1e-200, 1e-100, 1.0, 1e100, 1e200, 1e300] {
        let y: Vec<f64> = x.iter().map(|v| v * c).collect();
        let d = Naff::builder()
            .build(len)
            .unwrap()
            .decompose(&Series::real(y, 1.0, 0.0).unwrap())
            .unwrap();
        let (df, da) = d
            .terms
            .iter()
            .zip(&base.terms)
            .fold((0.0f64, 0.0f64), |acc, (a, b)| {
                (
                    acc.0.max((a.frequency - b.frequency).abs() / b.frequency),
                    acc.1
                        .max((a.amplitude / c - b.amplitude).abs() / b.amplitude),
                )
            });
        println!(
            "  c = {c:e}: {} terms (base {}), worst rel Δν {df:.1e}, worst rel ΔA {da:.1e}; {}",
            d.terms.len(),
            base.terms.len(),
            d.stop_reason
        );
    }
}

fn main() {
    clean_tones(true);
    clean_tones(false);
    drift_table();
    scale();
}
