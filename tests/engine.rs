//! The NAFF engine against analytic signals.

use crate::signals::*;
use naff::{Naff, Series};
use std::f64::consts::TAU;

/// Matches each true line with the closest recovered term and returns the worst
/// frequency error (cycles per sample) and the worst relative amplitude error.
fn worst_errors(lines: &[Line], terms: &[naff::Term]) -> (f64, f64) {
    let mut worst = (0.0f64, 0.0f64);
    for l in lines {
        let t = terms
            .iter()
            .min_by(|a, b| {
                (a.frequency_cycles() - l.cycles)
                    .abs()
                    .total_cmp(&(b.frequency_cycles() - l.cycles).abs())
            })
            .expect("terms");
        worst.0 = worst.0.max((t.frequency_cycles() - l.cycles).abs());
        worst.1 = worst.1.max((t.amplitude - l.amplitude).abs() / l.amplitude);
    }
    worst
}

fn check_complex(lines: &[Line], len: usize, freq_tol: f64, amp_tol: f64) {
    let z = complex_signal(lines, len);
    let series = Series::complex(z, 1.0, 0.0).unwrap();
    let naff = Naff::builder().max_terms(lines.len()).build(len).unwrap();
    let d = naff.decompose(&series).unwrap();
    assert_eq!(d.terms.len(), lines.len(), "{:?}", d.stop_reason);
    let (df, da) = worst_errors(lines, &d.terms);
    eprintln!(
        "complex K={} N={len}: df={df:.2e} da={da:.2e} iters={}",
        lines.len(),
        d.refinement.iterations
    );
    assert!(df < freq_tol, "N={len} frequency error {df:e}");
    assert!(da < amp_tol, "N={len} amplitude error {da:e}");
}

#[test]
fn single_tone_to_machine_precision() {
    for (len, tol) in [(4096, 1e-13), (16384, 1e-13), (65536, 1e-15)] {
        check_complex(&single_tone(), len, tol, 1e-11);
    }
}

#[test]
fn ten_terms_over_four_decades() {
    for (len, tol) in [(4096, 1e-13), (16384, 1e-13), (65536, 1e-15)] {
        check_complex(&ten_terms(), len, tol, 1e-11);
    }
}

#[test]
fn thirty_combination_terms() {
    for (len, tol) in [(4096, 1e-13), (16384, 1e-13), (65536, 1e-15)] {
        check_complex(&combination_terms(), len, tol, 1e-11);
    }
}

#[test]
fn real_cosine_series() {
    let lines = real_cosines();
    for (len, tol) in [(4096, 1e-13), (16384, 1e-13), (65536, 1e-15)] {
        let x = real_signal(&lines, len);
        let series = Series::real(x, 1.0, 0.0).unwrap();
        let naff = Naff::builder().max_terms(lines.len()).build(len).unwrap();
        let d = naff.decompose(&series).unwrap();
        assert_eq!(d.terms.len(), lines.len(), "{:?}", d.stop_reason);
        let (df, da) = worst_errors(&lines, &d.terms);
        eprintln!("real N={len}: df={df:.2e} da={da:.2e}");
        assert!(df < tol, "N={len} frequency error {df:e}");
        assert!(da < 1e-11, "N={len} amplitude error {da:e}");
        for l in &lines {
            let t = d
                .terms
                .iter()
                .find(|t| (t.frequency_cycles() - l.cycles).abs() < 1e-9)
                .unwrap();
            let dphi = naff::term::wrap_phase(t.phase - l.phase).abs();
            assert!(dphi < 1e-9, "phase error {dphi:e} at {}", l.cycles);
        }
    }
    let _ = TAU;
}
