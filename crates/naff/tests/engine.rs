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

/// Monte Carlo over white-noise realisations: returns (RMS frequency error of the strongest
/// line / Cramér–Rao bound, mean reported σ / observed RMS), both in rad per sample.
fn noisy_efficiency(polish: naff::Polish, trials: usize, len: usize) -> (f64, f64) {
    let lines = ten_terms();
    let clean = complex_signal(&lines, len);
    // 40 dB below the strongest line: E|ε|² = 1e-4 |a_0|².
    let noise_var = 1e-4 * lines[0].amplitude.powi(2);
    let sd = (0.5 * noise_var).sqrt();
    let naff = Naff::builder()
        .max_terms(lines.len())
        .polish(polish)
        .build(len)
        .unwrap();
    let mut rng = SplitMix(0x5eed);
    let mut sum_sq = 0.0;
    let mut sum_sigma = 0.0;
    let truth = TAU * lines[0].cycles;
    for _ in 0..trials {
        let z: Vec<naff::Complex64> = clean
            .iter()
            .map(|c| c + naff::Complex64::new(sd * rng.normal(), sd * rng.normal()))
            .collect();
        let d = naff
            .decompose(&Series::complex(z, 1.0, 0.0).unwrap())
            .unwrap();
        let t = d
            .terms
            .iter()
            .min_by(|a, b| {
                (a.frequency - truth)
                    .abs()
                    .total_cmp(&(b.frequency - truth).abs())
            })
            .unwrap();
        sum_sq += (t.frequency - truth).powi(2);
        sum_sigma += t.frequency_sigma;
    }
    let rms = (sum_sq / trials as f64).sqrt();
    let n = len as f64;
    let crb = (6.0 * noise_var / (lines[0].amplitude.powi(2) * n * (n * n - 1.0))).sqrt();
    (rms / crb, sum_sigma / trials as f64 / rms)
}

#[test]
fn noisy_strongest_line_reaches_the_cramer_rao_bound() {
    let (ratio, sigma_ratio) = noisy_efficiency(naff::Polish::Auto, 200, 4096);
    eprintln!("auto: RMS/CRB = {ratio:.3}, reported σ / observed = {sigma_ratio:.3}");
    assert!(ratio < 1.2, "RMS error {ratio:.3} × CRB");
    assert!(
        (0.5..2.0).contains(&sigma_ratio),
        "σ ratio {sigma_ratio:.3}"
    );
}

#[test]
fn windowed_estimate_without_polish_is_within_the_window_loss() {
    let (ratio, sigma_ratio) = noisy_efficiency(naff::Polish::Off, 200, 4096);
    eprintln!("off: RMS/CRB = {ratio:.3}, reported σ / observed = {sigma_ratio:.3}");
    // Hann (p = 1) costs efficiency in noise: the linearised variance ratio
    // Σw²n²·Σn² / (Σwn²)² is 2.6 for N = 4096, i.e. 1.61× the bound in RMS.
    assert!((1.45..1.8).contains(&ratio), "RMS error {ratio:.3} × CRB");
    assert!(
        (0.5..2.0).contains(&sigma_ratio),
        "σ ratio {sigma_ratio:.3}"
    );
}

#[test]
fn plan_is_send_and_sync() {
    fn assert_send_sync<T: Send + Sync>() {}
    assert_send_sync::<Naff>();
    assert_send_sync::<naff::Decomposition>();
}

#[test]
fn bad_input_gives_structured_errors() {
    use naff::Error;
    let nan = Series::real([0.0, 1.0, f64::NAN].repeat(10), 1.0, 0.0);
    assert!(
        matches!(nan, Err(Error::NonFinite { index: 2, .. })),
        "{nan:?}"
    );
    let inf = Series::complex(vec![naff::Complex64::new(0.0, f64::INFINITY); 32], 1.0, 0.0);
    assert!(matches!(inf, Err(Error::NonFinite { index: 0, .. })));
    for dt in [0.0, -1.0, f64::NAN] {
        let r = Series::real(vec![0.0; 32], dt, 0.0);
        assert!(matches!(r, Err(Error::InvalidTimeStep { .. })), "dt={dt}");
    }
    assert!(matches!(
        Series::real(vec![1.0; 3], 1.0, 0.0),
        Err(Error::SeriesTooShort { len: 3, min: 16 })
    ));
    assert!(matches!(
        Naff::builder().max_terms(100).build(64),
        Err(Error::TooManyTerms {
            requested: 100,
            len: 64,
            max: 16
        })
    ));
    assert!(matches!(
        Naff::builder().max_terms(0).build(64),
        Err(Error::InvalidOption {
            name: "max_terms",
            ..
        })
    ));
    assert!(matches!(
        Naff::builder().window_order(40).build(64),
        Err(Error::InvalidOption {
            name: "window_order",
            ..
        })
    ));
    let naff = Naff::builder().build(64).unwrap();
    let other = Series::real(vec![1.0; 65], 1.0, 0.0).unwrap();
    assert!(matches!(
        naff.decompose(&other),
        Err(Error::LengthMismatch {
            planned: 64,
            len: 65
        })
    ));
}

#[test]
fn a_zero_series_has_no_terms() {
    let d = naff::decompose(
        &Series::real(vec![0.0; 256], 1.0, 0.0).unwrap(),
        Naff::builder(),
    )
    .unwrap();
    assert!(d.terms.is_empty());
    assert_eq!(d.stop_reason, naff::StopReason::ZeroSeries);
}

#[test]
fn phases_refer_to_the_requested_origin_and_time_axis() {
    // x(t) = 2 cos(ν t + φ) sampled from t0 = -4500 with dt = 0.13, phase at t = 0.
    let (nu, phi, t0, dt) = (0.731, 0.4, -4500.0, 0.13);
    let len = 8192;
    let x: Vec<f64> = (0..len)
        .map(|n| 2.0 * (nu * (t0 + n as f64 * dt) + phi).cos())
        .collect();
    let series = Series::real(x, dt, t0).unwrap();
    let d = naff::decompose(&series, Naff::builder().max_terms(1)).unwrap();
    let t = d.terms[0];
    assert!((t.frequency - nu).abs() < 1e-12, "{}", t.frequency);
    assert!((t.amplitude - 2.0).abs() < 1e-10);
    assert!(
        naff::term::wrap_phase(t.phase - phi).abs() < 1e-8,
        "{}",
        t.phase
    );
    // Referred to t = t0 instead, the phase is ν t0 + φ.
    let d0 = naff::decompose(&series, Naff::builder().max_terms(1).phase_origin(t0)).unwrap();
    let expected = naff::term::wrap_phase(nu * t0 + phi);
    assert!(naff::term::wrap_phase(d0.terms[0].phase - expected).abs() < 1e-8);
    // And as a sine series the phase is shifted by π/2.
    assert!(
        naff::term::wrap_phase(t.sine_phase() - (phi + std::f64::consts::FRAC_PI_2)).abs() < 1e-8
    );
}

#[test]
fn batch_matches_one_by_one() {
    let lines = ten_terms();
    let len = 2048;
    let series: Vec<Series> = (0..4)
        .map(|k| {
            let shifted: Vec<Line> = lines
                .iter()
                .map(|l| Line {
                    phase: l.phase + k as f64,
                    ..*l
                })
                .collect();
            Series::complex(complex_signal(&shifted, len), 1.0, 0.0).unwrap()
        })
        .collect();
    let naff = Naff::builder().max_terms(10).build(len).unwrap();
    let batch = naff.decompose_batch(&series);
    for (s, b) in series.iter().zip(batch) {
        assert_eq!(naff.decompose(s).unwrap(), b.unwrap());
    }
}

/// Regression: with the default term limit (20) on a two-line signal, the first-pass error
/// of the strong line (refined while the other line still leaked into it) was taken as a
/// third line 0.93 bins away, and re-refinement of the artificial close pair degraded both.
#[test]
fn spare_term_budget_adds_no_artefact_next_to_a_strong_line() {
    let x: Vec<f64> = (0..512)
        .map(|n| {
            let t = 0.5 * n as f64;
            (0.3 * t + 0.5).cos() + 0.25 * (1.1 * t - 1.0).cos()
        })
        .collect();
    let d = naff::decompose(&Series::real(x, 0.5, 0.0).unwrap(), Naff::builder()).unwrap();
    assert_eq!(d.terms.len(), 2, "{:?}", d.stop_reason);
    assert!((d.terms[0].frequency - 0.3).abs() < 1e-14);
    assert!((d.terms[0].amplitude - 1.0).abs() < 1e-12);
    assert!((d.terms[1].frequency - 1.1).abs() < 1e-14);
}

#[test]
fn noisy_real_line_reaches_the_cramer_rao_bound() {
    // x = cos(2π·0.1234 n + 0.3) + 0.3 cos(2π·0.2871 n − 1) + white noise, σ = 0.01.
    let len = 4096;
    let sd = 0.01;
    let naff = Naff::builder().max_terms(2).build(len).unwrap();
    let mut rng = SplitMix(0xfeed);
    let truth = TAU * 0.1234;
    let (mut sum_sq, mut sum_sigma, trials) = (0.0, 0.0, 200);
    let mut polished = 0;
    for _ in 0..trials {
        let x: Vec<f64> = (0..len)
            .map(|n| {
                let n = n as f64;
                (TAU * 0.1234 * n + 0.3).cos()
                    + 0.3 * (TAU * 0.2871 * n - 1.0).cos()
                    + sd * rng.normal()
            })
            .collect();
        let d = naff.decompose(&Series::real(x, 1.0, 0.0).unwrap()).unwrap();
        polished += d.polished as usize;
        let t = d.terms[0];
        sum_sq += (t.frequency - truth).powi(2);
        sum_sigma += t.frequency_sigma;
    }
    let rms = (sum_sq / trials as f64).sqrt();
    let n = len as f64;
    // Real CRB: var(ω) = 24 σ² / (A² N (N² − 1)).
    let crb = (24.0 * sd * sd / (n * (n * n - 1.0))).sqrt();
    let sigma_ratio = sum_sigma / trials as f64 / rms;
    eprintln!(
        "real: RMS/CRB = {:.3}, σ ratio {sigma_ratio:.3}, polished {polished}/{trials}",
        rms / crb
    );
    assert!(rms / crb < 1.2, "RMS {:.3} × CRB", rms / crb);
    assert!((0.5..2.0).contains(&sigma_ratio));
}

/// Bit for bit: `{:?}` of f64 round-trips, so equal strings mean equal bits (up to NaN
/// payloads, which a decomposition never holds).
fn bits(d: &naff::Decomposition) -> String {
    format!("{d:?}")
}

#[test]
fn borrowed_samples_give_bit_identical_decompositions() {
    let len = 1000;
    let lines = ten_terms();
    let z = complex_signal(&lines, len);
    let mut rng = SplitMix(4);
    let x: Vec<f64> = z.iter().map(|z| z.re + 1e-3 * rng.normal()).collect();
    let (dt, t0) = (0.3, -2.0);
    for builder in [
        Naff::builder(),
        Naff::builder().stability(naff::Stability::Halves),
        Naff::builder()
            .stability(naff::Stability::Window)
            .polish(naff::Polish::On),
        Naff::builder().max_terms(5).phase_origin(10.0),
    ] {
        let naff = builder.clone().build(len).unwrap();
        let owned_real = naff
            .decompose(&Series::real(x.clone(), dt, t0).unwrap())
            .unwrap();
        let owned_complex = naff
            .decompose(&Series::complex(z.clone(), dt, t0).unwrap())
            .unwrap();
        let view = naff::SeriesRef::real(&x, dt, t0).unwrap();
        for borrowed in [
            naff.decompose_real(&x, dt, t0).unwrap(),
            naff.decompose_ref(view).unwrap(),
            naff::decompose_real(&x, dt, t0, builder.clone()).unwrap(),
        ] {
            assert_eq!(bits(&owned_real), bits(&borrowed));
        }
        for borrowed in [
            naff.decompose_complex(&z, dt, t0).unwrap(),
            naff::decompose_complex(&z, dt, t0, builder.clone()).unwrap(),
        ] {
            assert_eq!(bits(&owned_complex), bits(&borrowed));
        }
    }
}

#[test]
fn borrowed_samples_are_validated_as_a_series_is() {
    let naff = Naff::builder().build(32).unwrap();
    let mut x = vec![1.0; 32];
    x[5] = f64::NAN;
    let z = vec![naff::Complex64::new(0.0, f64::INFINITY); 32];
    let cases_real = [
        (x.clone(), 1.0, 0.0),
        (vec![1.0; 32], 0.0, 0.0),
        (vec![1.0; 32], f64::NAN, 0.0),
        (vec![1.0; 32], 1.0, f64::INFINITY),
        (vec![1.0; 3], 1.0, 0.0),
    ];
    // Compared as text: an error may carry a NaN, which equals nothing.
    let text = |e: naff::Error| format!("{e:?}");
    for (x, dt, t0) in cases_real {
        let owned = text(Series::real(x.clone(), dt, t0).unwrap_err());
        assert_eq!(text(naff.decompose_real(&x, dt, t0).unwrap_err()), owned);
        assert_eq!(
            text(naff::decompose_real(&x, dt, t0, Naff::builder()).unwrap_err()),
            owned
        );
    }
    let owned = text(Series::complex(z.clone(), 1.0, 0.0).unwrap_err());
    assert_eq!(
        text(naff.decompose_complex(&z, 1.0, 0.0).unwrap_err()),
        owned
    );
    let wrong_length = naff.decompose_real(&[1.0; 40], 1.0, 0.0).unwrap_err();
    assert!(matches!(
        wrong_length,
        naff::Error::LengthMismatch {
            planned: 32,
            len: 40
        }
    ));
}

#[test]
fn options_read_back_and_rebuild_the_same_plan() {
    let builder = Naff::builder()
        .window_order(2)
        .max_terms(7)
        .min_relative_amplitude(1e-8)
        .duplicate_tolerance(0.2)
        .max_refinement_iterations(9)
        .refinement_tolerance(1e-10)
        .phase_origin(3.0)
        .padding(4)
        .polish(naff::Polish::Off)
        .min_signal_to_noise(4.0)
        .min_separation(2.5)
        .stability(naff::Stability::Halves);
    let o = builder.clone().options().unwrap();
    assert_eq!(o.window_order(), 2);
    assert_eq!(o.max_terms(), 7);
    assert!(o.max_terms_is_explicit());
    assert_eq!(o.min_relative_amplitude(), 1e-8);
    assert_eq!(o.duplicate_tolerance(), 0.2);
    assert_eq!(o.max_refinement_iterations(), 9);
    assert_eq!(o.refinement_tolerance(), 1e-10);
    assert_eq!(o.phase_origin(), Some(3.0));
    assert_eq!(o.padding(), 4);
    assert_eq!(o.polish(), naff::Polish::Off);
    assert_eq!(o.min_signal_to_noise(), Some(4.0));
    assert_eq!(o.min_signal_to_noise_for(1024), 4.0);
    assert_eq!(o.min_separation(), Some(2.5));
    assert_eq!(o.min_separation_in_bins(), 2.5);
    assert_eq!(o.stability(), naff::Stability::Halves);

    let defaults = naff::NaffOptions::default();
    assert_eq!(defaults.min_signal_to_noise(), None);
    assert_eq!(
        defaults.min_signal_to_noise_for(1024),
        naff::default_min_signal_to_noise(1024)
    );
    assert_eq!(defaults.min_separation(), None);
    assert!(!defaults.max_terms_is_explicit());

    let len = 512;
    let series = Series::complex(complex_signal(&ten_terms(), len), 1.0, 0.0).unwrap();
    let naff = builder.build(len).unwrap();
    let again = naff::NaffBuilder::from_options(naff.options().clone())
        .build(len)
        .unwrap();
    assert_eq!(naff.options(), again.options());
    assert_eq!(
        bits(&naff.decompose(&series).unwrap()),
        bits(&again.decompose(&series).unwrap())
    );
    // Options given to a builder are validated again when built.
    assert!(matches!(
        naff::NaffBuilder::from_options(naff::NaffOptions::default())
            .padding(0)
            .build(len),
        Err(naff::Error::InvalidOption {
            name: "padding",
            ..
        })
    ));
}
