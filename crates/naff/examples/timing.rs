//! Times one decomposition: `cargo run --release --example timing -- [N] [K] [complex|real]`.
//! The signal is K complex (or real) lines at integer combinations of three frequencies.

use naff::{Complex64, Naff, Series};
use std::f64::consts::TAU;
use std::time::Instant;

fn main() {
    let args: Vec<String> = std::env::args().collect();
    let len: usize = args.get(1).and_then(|s| s.parse().ok()).unwrap_or(65536);
    let terms: usize = args.get(2).and_then(|s| s.parse().ok()).unwrap_or(30);
    let real = args.get(3).map(|s| s == "real").unwrap_or(false);
    let base = [0.031_234_567_8, 0.007_654_321, 0.112_233_445_5];
    let mut lines = Vec::new();
    'outer: for order in 1..=6i32 {
        for a in -order..=order {
            for b in -order..=order {
                let c = order - a.abs() - b.abs();
                for c in [c, -c] {
                    if c.abs() + a.abs() + b.abs() != order || lines.len() >= terms {
                        continue;
                    }
                    let f = a as f64 * base[0] + b as f64 * base[1] + c as f64 * base[2];
                    if real && f <= 0.0 {
                        continue;
                    }
                    if lines.iter().any(|(g, _): &(f64, f64)| (g - f).abs() < 1e-6) {
                        continue;
                    }
                    lines.push((f, 0.5f64.powi(order)));
                    if lines.len() >= terms {
                        break 'outer;
                    }
                }
            }
        }
    }
    let series = if real {
        let x = (0..len)
            .map(|n| {
                lines
                    .iter()
                    .map(|(f, a)| a * (TAU * f * n as f64).cos())
                    .sum()
            })
            .collect();
        Series::real(x, 1.0, 0.0).unwrap()
    } else {
        let z = (0..len)
            .map(|n| {
                lines
                    .iter()
                    .map(|(f, a)| Complex64::from_polar(*a, TAU * f * n as f64))
                    .sum()
            })
            .collect();
        Series::complex(z, 1.0, 0.0).unwrap()
    };
    let naff = Naff::builder().max_terms(terms).build(len).unwrap();
    let mut times = Vec::new();
    let mut last = None;
    for _ in 0..7 {
        let start = Instant::now();
        last = Some(naff.decompose(&series).unwrap());
        times.push(start.elapsed().as_secs_f64());
    }
    times.sort_by(f64::total_cmp);
    let d = last.unwrap();
    println!(
        "N={len} K={terms} {}: median {:.2} ms (min {:.2} ms), {} terms, {} re-refinement passes ({})",
        if real { "real" } else { "complex" },
        times[3] * 1e3,
        times[0] * 1e3,
        d.terms.len(),
        d.refinement.iterations,
        d.refinement.stop
    );
}
