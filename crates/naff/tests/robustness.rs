//! The engine on signals that are not exact sums with the right term count: default
//! options, clean tones written at 17 digits, drifting and modulated lines, noise, short
//! records, the band edges, the scale of the data and the phase at the origin.

use crate::signals::{combination_terms, SplitMix};
use naff::{Complex64, Naff, Series, Stability, StopReason, Term};
use proptest::prelude::*;
use std::f64::consts::TAU;

/// Rounds to 17 significant digits, as tracking codes write their output.
fn digits17(x: f64) -> f64 {
    format!("{x:.16e}").parse().unwrap()
}

/// `ω·n + φ` reduced to (−π, π] without rounding error beyond the last bit (an
/// error-free product and a two-part 2π), so a test signal at `N = 65536` is exact to
/// ~1e-16 and not to `ulp(ω n) ≈ 1e-11`.
fn exact_angle(omega: f64, n: f64, phase: f64) -> f64 {
    const TAU_LO: f64 = 2.449_293_598_294_706_4e-16;
    let p = omega * n;
    let e = omega.mul_add(n, -p);
    let k = (p / TAU).round();
    (-k).mul_add(TAU, p) - k * TAU_LO + e + phase
}

fn strongest(terms: &[Term]) -> &Term {
    terms
        .iter()
        .max_by(|a, b| a.amplitude.total_cmp(&b.amplitude))
        .expect("a term")
}

fn largest_amplitude(terms: &[Term]) -> f64 {
    terms.iter().map(|t| t.amplitude).fold(0.0, f64::max)
}

fn default_decomposition(series: &Series) -> naff::Decomposition {
    Naff::builder()
        .build(series.len())
        .unwrap()
        .decompose(series)
        .unwrap()
}

/// A clean tone written at 17 digits, default options: the first term is the tone to
/// 1e-12 in frequency and amplitude, and nothing larger than it is returned.
#[test]
fn clean_tones_at_17_digits_with_default_options() {
    let mut rng = SplitMix(12);
    let len = 1024;
    for case in 0..30 {
        let q = 0.02 + 0.46 * rng.uniform();
        let phi = TAU * rng.uniform();
        for complex in [true, false] {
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
            let d = default_decomposition(&series);
            let t = &d.terms[0];
            assert!(
                (t.frequency_cycles() - q).abs() < 1e-12,
                "case {case} complex={complex}: ν = {} vs {q}",
                t.frequency_cycles()
            );
            assert!(
                (t.amplitude - 0.7).abs() < 1e-12 * 0.7,
                "case {case} complex={complex}: A = {}",
                t.amplitude
            );
            assert!(
                largest_amplitude(&d.terms) <= 0.7 * (1.0 + 1e-12),
                "case {case}: {:?}",
                d.terms
            );
        }
    }
}

/// Two real tones, the second random and at least three bins away: both to 1e-12.
#[test]
fn two_tones_at_17_digits_with_default_options() {
    let mut rng = SplitMix(34);
    let len = 1024;
    let bin = 1.0 / len as f64;
    for case in 0..30 {
        let q2 = loop {
            let q = 0.01 + 0.48 * rng.uniform();
            if (q - 0.31).abs() > 3.0 * bin {
                break q;
            }
        };
        let phi2 = TAU * rng.uniform();
        let x: Vec<f64> = (0..len)
            .map(|n| {
                let n = n as f64;
                digits17(0.7 * (TAU * 0.31 * n + 0.4).cos() + 0.05 * (TAU * q2 * n + phi2).cos())
            })
            .collect();
        let d = default_decomposition(&Series::real(x, 1.0, 0.0).unwrap());
        for (q, a) in [(0.31, 0.7), (q2, 0.05)] {
            let t = d
                .terms
                .iter()
                .min_by(|s, t| {
                    (s.frequency_cycles() - q)
                        .abs()
                        .total_cmp(&(t.frequency_cycles() - q).abs())
                })
                .unwrap();
            assert!(
                (t.frequency_cycles() - q).abs() < 1e-12,
                "case {case}: {q} found at {}",
                t.frequency_cycles()
            );
            assert!((t.amplitude - a).abs() < 1e-12 * 0.7, "case {case}: {t:?}");
        }
        assert!(largest_amplitude(&d.terms) <= 0.7 * (1.0 + 1e-12));
    }
}

/// A unit line whose frequency drifts linearly by `drift` bins over the record, plus a
/// weak line: `z_n = exp(2πi(ν0 n + ½ (D/N) n²/N)) + 0.01 exp(2πi·0.31 n)`.
fn drifting_line(len: usize, drift: f64) -> (Series, f64) {
    let nu0 = 0.2;
    let n2 = (len * len) as f64;
    let z = (0..len)
        .map(|n| {
            let n = n as f64;
            Complex64::from_polar(1.0, TAU * (nu0 * n + 0.5 * drift * n * n / n2))
                + Complex64::from_polar(0.01, TAU * 0.31 * n)
        })
        .collect();
    let mean = nu0 + 0.5 * drift / len as f64;
    (Series::complex(z, 1.0, 0.0).unwrap(), mean)
}

/// The drift table of the README: whatever the term count, the strongest line stays at
/// the mean frequency (within 0.02 bin) with amplitude within 1 % of 1, and no term is
/// larger than the data hold.
#[test]
fn a_drifting_line_stays_one_line_whatever_the_term_count() {
    let len = 4096;
    for drift in [0.05, 0.2, 0.5] {
        let (series, mean) = drifting_line(len, drift);
        for k in [Some(1), Some(5), Some(10), Some(20), None] {
            let mut b = Naff::builder();
            if let Some(k) = k {
                b = b.max_terms(k);
            }
            let d = b.build(len).unwrap().decompose(&series).unwrap();
            let s = strongest(&d.terms);
            let off_bins = (s.frequency_cycles() - mean) * len as f64;
            assert!(
                off_bins.abs() < 0.02,
                "D = {drift}, K = {k:?}: {off_bins} bins"
            );
            assert!(
                (s.amplitude - 1.0).abs() < 0.01,
                "D = {drift}, K = {k:?}: A = {}",
                s.amplitude
            );
            assert!(largest_amplitude(&d.terms) < 1.01, "D = {drift}, K = {k:?}");
            let near = d
                .terms
                .iter()
                .filter(|t| ((t.frequency_cycles() - mean) * len as f64).abs() < 2.0)
                .count();
            assert_eq!(near, 1, "D = {drift}, K = {k:?}: {:?}", d.terms);
            // The drift's side lobes are not lines: the two lines are the only terms.
            assert!(d.terms.len() <= 2, "D = {drift}, K = {k:?}: {:?}", d.terms);
        }
    }
}

/// Two equal lines one bin apart cannot be told apart with the default rule: one term,
/// flagged as a blend. Asked for super-resolution, exact data give both lines.
#[test]
fn lines_closer_than_the_resolution_are_one_flagged_term_unless_super_resolution_is_asked() {
    let len = 2048;
    let (q1, q2) = (0.2, 0.2 + 1.0 / len as f64);
    let z: Vec<Complex64> = (0..len)
        .map(|n| {
            let n = n as f64;
            Complex64::from_polar(1.0, TAU * q1 * n)
                + Complex64::from_polar(0.6, TAU * q2 * n + 1.0)
        })
        .collect();
    let series = Series::complex(z, 1.0, 0.0).unwrap();
    let d = default_decomposition(&series);
    // One term for the pair, between the two lines, flagged; nothing else within the
    // resolution rule (2 bins) of it.
    let s = strongest(&d.terms);
    let bins = |t: &Term| (t.frequency_cycles() - q1) * len as f64;
    assert!((-0.5..1.5).contains(&bins(s)), "{s:?}");
    assert!(s.is_blend(), "{s:?}");
    let near = d
        .terms
        .iter()
        .filter(|t| (bins(t) - bins(s)).abs() < 2.0)
        .count();
    assert_eq!(near, 1, "{:?}", d.terms);
    // The blend's side lobes are not lines: the pair is the only term.
    assert_eq!(d.terms.len(), 1, "{:?}", d.terms);
    assert_eq!(d.stop_reason, StopReason::Unresolved);
    let super_resolved = Naff::builder()
        .max_terms(2)
        .min_separation(0.5)
        .build(len)
        .unwrap()
        .decompose(&series)
        .unwrap();
    let mut found: Vec<f64> = super_resolved
        .terms
        .iter()
        .map(|t| t.frequency_cycles())
        .collect();
    found.sort_by(f64::total_cmp);
    assert!(
        (found[0] - q1).abs() < 1e-12 && (found[1] - q2).abs() < 1e-12,
        "{found:?}"
    );
}

/// Ten lines in noise with thirty terms asked: the search stops at the noise, with the
/// ten lines and hardly anything else.
#[test]
fn noisy_lines_stop_at_the_noise() {
    let len = 8192;
    let mut rng = SplitMix(99);
    let lines: Vec<(f64, f64)> = (0..10)
        .map(|k| {
            (
                -0.45 + 0.09 * k as f64 + 0.003 * rng.uniform(),
                1.0 / (1.0 + k as f64),
            )
        })
        .collect();
    let sigma = 0.01;
    let z: Vec<Complex64> = (0..len)
        .map(|n| {
            let n = n as f64;
            lines
                .iter()
                .map(|&(q, a)| Complex64::from_polar(a, TAU * q * n))
                .sum::<Complex64>()
                + Complex64::new(sigma * rng.normal(), sigma * rng.normal()) / 2f64.sqrt()
        })
        .collect();
    let series = Series::complex(z, 1.0, 0.0).unwrap();
    let d = Naff::builder()
        .max_terms(30)
        .build(len)
        .unwrap()
        .decompose(&series)
        .unwrap();
    assert!(
        (10..=11).contains(&d.terms.len()),
        "{} terms: {}",
        d.terms.len(),
        d.stop_reason
    );
    assert!(
        matches!(d.stop_reason, StopReason::NoiseFloor { .. }),
        "{}",
        d.stop_reason
    );
    // A floor far above the lines stops at once, and says why.
    let strict = Naff::builder()
        .max_terms(30)
        .min_signal_to_noise(1e6)
        .build(len)
        .unwrap()
        .decompose(&series)
        .unwrap();
    assert!(strict.terms.is_empty(), "{:?}", strict.terms);
    assert!(matches!(strict.stop_reason, StopReason::NoiseFloor { .. }));
}

/// Short records with default options never fail on the default term count.
#[test]
fn short_records_with_default_options() {
    for len in [16, 17, 31, 64, 100, 250] {
        let x: Vec<f64> = (0..len)
            .map(|n| (TAU * 0.31 * n as f64 + 0.2).cos() + 0.3 * (TAU * 0.07 * n as f64).cos())
            .collect();
        let d = default_decomposition(&Series::real(x, 1.0, 0.0).unwrap());
        assert!(!d.terms.is_empty(), "N = {len}: {}", d.stop_reason);
        assert!(
            largest_amplitude(&d.terms) <= 2.0 * 1.3,
            "N = {len}: {:?}",
            d.terms
        );
    }
}

/// Real input at the band edges: a line at Nyquist is one function, and no term near the
/// edges holds more than the data.
#[test]
fn real_lines_at_the_band_edges() {
    for len in [250usize, 251] {
        let x: Vec<f64> = (0..len)
            .map(|n| {
                let n = n as f64;
                0.5 + 0.3 * (std::f64::consts::PI * n).cos() + (TAU * 0.2 * n + 0.4).cos()
            })
            .collect();
        let d = default_decomposition(&Series::real(x, 1.0, 0.0).unwrap());
        let at = |cycles: f64| {
            d.terms
                .iter()
                .find(|t| (t.frequency_cycles() - cycles).abs() < 1e-12)
                .unwrap_or_else(|| panic!("N = {len}: no term at {cycles}: {:?}", d.terms))
        };
        assert!((at(0.0).amplitude - 0.5).abs() < 1e-12, "N = {len}");
        assert!(
            (at(0.5).amplitude - 0.3).abs() < 1e-12,
            "N = {len}: {:?}",
            at(0.5)
        );
        assert!((at(0.2).amplitude - 1.0).abs() < 1e-12, "N = {len}");
        // The reconstruction holds at the samples.
        for n in [0usize, 1, 2, 117] {
            let t = n as f64;
            let v = 0.5 + 0.3 * (std::f64::consts::PI * t).cos() + (TAU * 0.2 * t + 0.4).cos();
            assert!((d.evaluate(t).re - v).abs() < 1e-12, "N = {len}, n = {n}");
        }
    }
    // A line just below Nyquist in noise, with more terms asked than there are lines.
    let len = 250;
    let mut rng = SplitMix(5);
    let x: Vec<f64> = (0..len)
        .map(|n| 0.8 * (TAU * 0.49999 * n as f64 + 0.3).cos() + 0.05 * rng.normal())
        .collect();
    let largest = x.iter().fold(0.0f64, |m, v| m.max(v.abs()));
    let d = Naff::builder()
        .max_terms(20)
        .build(len)
        .unwrap()
        .decompose(&Series::real(x, 1.0, 0.0).unwrap())
        .unwrap();
    assert!(largest_amplitude(&d.terms) <= largest, "{:?}", d.terms);
}

/// `c·x` gives the same frequencies and amplitudes scaled by `c`, from subnormal data to
/// 1e300; the zero series says so.
#[test]
fn decomposition_is_invariant_under_the_scale_of_the_data() {
    let len = 1024;
    let x: Vec<f64> = (0..len)
        .map(|n| {
            let n = n as f64;
            0.7 * (TAU * 0.31 * n + 0.4).cos() + 0.05 * (TAU * 0.1234 * n).cos()
        })
        .collect();
    let base = default_decomposition(&Series::real(x.clone(), 1.0, 0.0).unwrap());
    assert_eq!(base.terms.len(), 2, "{:?}", base.terms);
    for c in [1e-310, 1e-300, 1e-200, 1e-100, 3.7, 1e100, 1e200, 1e300] {
        let y: Vec<f64> = x.iter().map(|v| v * c).collect();
        let d = default_decomposition(&Series::real(y, 1.0, 0.0).unwrap());
        // Subnormal samples keep ~44 bits (5e-324 against 5e-312): compare at that
        // precision; normal ones to 1e-14 in frequency and 1e-12 in amplitude.
        let (frequency_tolerance, amplitude_tolerance) = if c < 1e-300 {
            (1e-9, 1e-9)
        } else {
            (1e-14, 1e-12)
        };
        assert_eq!(d.terms.len(), 2, "c = {c:e}: {:?}", d.terms);
        for (a, b) in d.terms.iter().zip(&base.terms) {
            let df = ((a.frequency - b.frequency) / b.frequency).abs();
            assert!(df <= frequency_tolerance, "c = {c:e}: Δν/ν = {df:e}");
            let da = (a.amplitude / c - b.amplitude).abs() / b.amplitude;
            assert!(da <= amplitude_tolerance, "c = {c:e}: ΔA/A = {da:e}");
        }
    }
    let zero = default_decomposition(
        &Series::complex(vec![Complex64::new(0.0, 0.0); 64], 1.0, 0.0).unwrap(),
    );
    assert!(zero.terms.is_empty());
    assert_eq!(zero.stop_reason, StopReason::ZeroSeries);
}

/// The complex amplitude at the first sample of an exact line over N = 65536 samples is
/// right to 1e-14 relative: the phase is carried from the window's centre by an
/// error-free product. Every line of a 30-line sum to 1e-12.
#[test]
fn phase_at_the_origin_to_machine_precision() {
    let len = 65536;
    let omega = 2.0f64.sqrt() - 1.0; // rad per sample, an exact double
    let (amplitude, phase) = (0.8, 2.5);
    let z: Vec<Complex64> = (0..len)
        .map(|n| Complex64::from_polar(amplitude, exact_angle(omega, n as f64, phase)))
        .collect();
    let d = Naff::builder()
        .max_terms(1)
        .build(len)
        .unwrap()
        .decompose(&Series::complex(z, 1.0, 0.0).unwrap())
        .unwrap();
    let truth = Complex64::from_polar(amplitude, phase);
    let got = d.terms[0].complex_amplitude();
    assert!((got - truth).norm() < 1e-14 * amplitude, "{got} vs {truth}");

    let lines = combination_terms();
    let z: Vec<Complex64> = (0..len)
        .map(|n| {
            lines
                .iter()
                .map(|l| {
                    Complex64::from_polar(
                        l.amplitude,
                        exact_angle(TAU * l.cycles, n as f64, l.phase),
                    )
                })
                .sum()
        })
        .collect();
    let d = Naff::builder()
        .max_terms(lines.len())
        .build(len)
        .unwrap()
        .decompose(&Series::complex(z, 1.0, 0.0).unwrap())
        .unwrap();
    for l in &lines {
        let t = d
            .terms
            .iter()
            .find(|t| (t.frequency - TAU * l.cycles).abs() < 1e-9)
            .expect("every line");
        let truth = Complex64::from_polar(l.amplitude, l.phase);
        let error = (t.complex_amplitude() - truth).norm() / l.amplitude;
        assert!(
            error < 1e-12,
            "line at {}: relative error {error:e}",
            l.cycles
        );
    }
}

/// A test signal of the nested-consistency property.
#[derive(Debug, Clone)]
enum Kind {
    Noisy { sigma: f64 },
    Drifting { drift_bins: f64 },
    Modulated { depth: f64, modulation_bins: f64 },
    Close { separation_bins: f64 },
}

fn property_signal(kind: &Kind, seed: u64, len: usize) -> Series {
    let mut rng = SplitMix(seed);
    let lines: Vec<(f64, f64, f64)> = (0..4)
        .map(|k| {
            (
                -0.4 + 0.2 * k as f64 + 0.05 * rng.uniform(),
                1.0 / (1.0 + 2.0 * k as f64),
                TAU * rng.uniform(),
            )
        })
        .collect();
    let bin = 1.0 / len as f64;
    let z = (0..len)
        .map(|n| {
            let t = n as f64;
            let mut v: Complex64 = lines
                .iter()
                .map(|&(q, a, p)| Complex64::from_polar(a, TAU * q * t + p))
                .sum();
            match *kind {
                Kind::Noisy { sigma } => {
                    v += Complex64::new(sigma * rng.normal(), sigma * rng.normal());
                }
                Kind::Drifting { drift_bins } => {
                    let q = 0.33;
                    v += Complex64::from_polar(
                        0.8,
                        TAU * (q * t + 0.5 * drift_bins * bin * t * t / len as f64),
                    );
                }
                Kind::Modulated {
                    depth,
                    modulation_bins,
                } => {
                    let m = 1.0 + depth * (TAU * modulation_bins * bin * t).cos();
                    v += Complex64::from_polar(0.8 * m, TAU * 0.33 * t);
                }
                Kind::Close { separation_bins } => {
                    v += Complex64::from_polar(0.8, TAU * 0.33 * t)
                        + Complex64::from_polar(
                            0.3,
                            TAU * (0.33 + separation_bins * bin) * t + 1.0,
                        );
                }
            }
            v
        })
        .collect();
    Series::complex(z, 1.0, 0.0).unwrap()
}

fn kind_strategy() -> impl Strategy<Value = Kind> {
    prop_oneof![
        (1e-4f64..0.05).prop_map(|sigma| Kind::Noisy { sigma }),
        (0.01f64..1.0).prop_map(|drift_bins| Kind::Drifting { drift_bins }),
        (0.0f64..0.3, 0.2f64..6.0).prop_map(|(depth, modulation_bins)| Kind::Modulated {
            depth,
            modulation_bins
        }),
        (0.3f64..5.0).prop_map(|separation_bins| Kind::Close { separation_bins }),
    ]
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 48, ..ProptestConfig::default() })]

    /// The terms found with `k` terms asked are found again, at the same place, with
    /// `K > k`: each frequency within 3× its total uncertainty (σ combined with the window
    /// stability estimate) or 1e-13·|ν|, each amplitude likewise.
    #[test]
    fn more_terms_do_not_move_the_terms_already_found(
        kind in kind_strategy(),
        seed in 0u64..1000,
        k in 1usize..5,
        extra in 1usize..20,
    ) {
        let len = 2048;
        let series = property_signal(&kind, seed, len);
        let decompose = |terms: usize| {
            Naff::builder()
                .max_terms(terms)
                .stability(Stability::Window)
                .build(len)
                .unwrap()
                .decompose(&series)
                .unwrap()
        };
        let few = decompose(k);
        let many = decompose(k + extra);
        for t in &few.terms {
            let u = many
                .terms
                .iter()
                .min_by(|a, b| (a.frequency - t.frequency).abs().total_cmp(&(b.frequency - t.frequency).abs()))
                .expect("terms");
            let frequency_tolerance = (3.0 * t.frequency_uncertainty().max(u.frequency_uncertainty()))
                .max(1e-13 * t.frequency.abs());
            prop_assert!(
                (u.frequency - t.frequency).abs() <= frequency_tolerance,
                "{kind:?} k={k} K={}: ν {} → {} (tolerance {frequency_tolerance:e})",
                k + extra, t.frequency, u.frequency
            );
            let amplitude_tolerance = (3.0 * t.amplitude_uncertainty().max(u.amplitude_uncertainty()))
                .max(1e-13 * t.amplitude);
            prop_assert!(
                (u.amplitude - t.amplitude).abs() <= amplitude_tolerance,
                "{kind:?} k={k} K={}: A {} → {} (tolerance {amplitude_tolerance:e})",
                k + extra, t.amplitude, u.amplitude
            );
        }
    }
}

/// Turn-by-turn data of a tracked particle: the 2D Hénon map
/// `x′ = x cos ω + (p + x²) sin ω, p′ = −x sin ω + (p + x²) cos ω`, for which
/// `z = x − i·p` turns by `e^{+iω}`, over 250 turns with beam-position-monitor noise.
/// The tune must not depend on the number of terms asked, and it must agree, within its
/// uncertainty, with the tune of a long noiseless record of the same orbit.
#[test]
fn tune_of_a_short_noisy_henon_record_does_not_depend_on_the_term_count() {
    let omega = TAU * 0.205;
    let (c, s) = (omega.cos(), omega.sin());
    let orbit = |x0: f64, turns: usize| {
        let (mut x, mut p) = (x0, 0.0f64);
        let mut out = Vec::with_capacity(turns);
        for _ in 0..turns {
            out.push((x, p));
            let q = p + x * x;
            (x, p) = (x * c + q * s, -x * s + q * c);
        }
        out
    };
    let long = {
        let z: Vec<Complex64> = orbit(0.15, 8192)
            .into_iter()
            .map(|(x, p)| Complex64::new(x, -p))
            .collect();
        let d = default_decomposition(&Series::complex(z, 1.0, 0.0).unwrap());
        strongest(&d.terms).frequency_cycles()
    };
    let mut rng = SplitMix(77);
    let z: Vec<Complex64> = orbit(0.15, 250)
        .into_iter()
        .map(|(x, p)| Complex64::new(x + 1e-4 * rng.normal(), -(p + 1e-4 * rng.normal())))
        .collect();
    let series = Series::complex(z, 1.0, 0.0).unwrap();
    let tune = |k: Option<usize>| {
        let mut b = Naff::builder().stability(Stability::Window);
        if let Some(k) = k {
            b = b.max_terms(k);
        }
        let d = b.build(250).unwrap().decompose(&series).unwrap();
        *strongest(&d.terms)
    };
    let reference = tune(Some(3));
    let u = TAU * reference.frequency_uncertainty();
    assert!(
        (reference.frequency_cycles() - long).abs() < 3.0 * u / TAU,
        "250 turns: {} ± {}, 8192 turns: {long}",
        reference.frequency_cycles(),
        u / TAU
    );
    for k in [Some(8), Some(20), Some(30), None] {
        let t = tune(k);
        let tolerance = 3.0
            * t.frequency_uncertainty()
                .max(reference.frequency_uncertainty());
        assert!(
            (t.frequency - reference.frequency).abs() < tolerance,
            "K = {k:?}: {} against {} (tolerance {tolerance:e})",
            t.frequency_cycles(),
            reference.frequency_cycles()
        );
    }
}

/// A mean longitude, `exp(iλ)` with `λ = n t` plus small periodic perturbations, as a
/// planet's from an N-body integration: one line of amplitude ~1 at `n`, whatever the
/// number of terms asked.
#[test]
fn a_mean_longitude_stays_one_line_whatever_the_term_count() {
    let len = 8192;
    let dt = 2.5; // years
    let n = TAU / 11.86; // rad/yr, Jupiter's mean motion
    let (nu1, nu2) = (TAU / 883.0, TAU / 59.0); // great-inequality-like and synodic terms
    let z: Vec<Complex64> = (0..len)
        .map(|k| {
            let t = k as f64 * dt;
            let lambda = n * t + 0.3 + 3e-3 * (nu1 * t + 1.0).sin() + 4e-4 * (nu2 * t).sin();
            Complex64::from_polar(1.0, lambda)
        })
        .collect();
    let series = Series::complex(z, dt, 0.0).unwrap();
    let resolution = TAU / (len as f64 * dt);
    let mut first: Option<Term> = None;
    for k in [3usize, 10, 30] {
        let d = Naff::builder()
            .max_terms(k)
            .build(len)
            .unwrap()
            .decompose(&series)
            .unwrap();
        let s = *strongest(&d.terms);
        assert!(
            (s.frequency - n).abs() < 1e-3 * resolution,
            "K = {k}: {s:?}"
        );
        assert!((s.amplitude - 1.0).abs() < 1e-5, "K = {k}: {s:?}");
        let near = d
            .terms
            .iter()
            .filter(|t| (t.frequency - n).abs() < 2.0 * resolution)
            .count();
        assert_eq!(near, 1, "K = {k}: {:?}", d.terms);
        if let Some(f) = first {
            assert!(
                (s.frequency - f.frequency).abs()
                    <= 1e-13 * n + 3.0 * f.frequency_sigma.max(s.frequency_sigma),
                "K = {k}"
            );
        }
        first.get_or_insert(s);
    }
}

/// A planet's eccentricity vector `e·exp(iϖ)` in a secular theory: the Laplace–Lagrange
/// frequencies g1…g8 of the planets (arcsec/yr, Laskar 1990, Table 3; g3 and g4 a bin
/// apart over this record, so unresolved) with Earth-like amplitudes, plus a forced
/// short-period term and integration noise. The terms found with 3 terms asked are found
/// again, within 3× their total uncertainty, with 8, 15 and 30 asked.
#[test]
fn secular_eccentricity_terms_do_not_move_with_the_term_count() {
    let arcsec_per_year = TAU / (360.0 * 3600.0);
    let g = [5.59, 7.45, 17.37, 17.92, 4.26, 28.22, 3.09, 0.67];
    let amplitude = [
        0.0187, 0.0163, 0.0278, 0.0080, 0.0044, 0.0019, 0.0012, 0.0006,
    ];
    let len = 8192;
    let dt = 250.0; // years: 2.05 Myr
    let mut rng = SplitMix(1990);
    let phases: Vec<f64> = (0..8).map(|_| TAU * rng.uniform()).collect();
    let z: Vec<Complex64> = (0..len)
        .map(|k| {
            let t = k as f64 * dt;
            let secular: Complex64 = (0..8)
                .map(|j| {
                    Complex64::from_polar(amplitude[j], g[j] * arcsec_per_year * t + phases[j])
                })
                .sum();
            secular
                + Complex64::from_polar(2e-4, TAU * t / 1100.0)
                + Complex64::new(1e-6 * rng.normal(), 1e-6 * rng.normal())
        })
        .collect();
    let series = Series::complex(z, dt, 0.0).unwrap();
    let decompose = |k: usize| {
        Naff::builder()
            .max_terms(k)
            .stability(Stability::Window)
            .build(len)
            .unwrap()
            .decompose(&series)
            .unwrap()
    };
    let few = decompose(3);
    for k in [8, 15, 30] {
        let many = decompose(k);
        for t in &few.terms {
            let u = many
                .terms
                .iter()
                .min_by(|a, b| {
                    (a.frequency - t.frequency)
                        .abs()
                        .total_cmp(&(b.frequency - t.frequency).abs())
                })
                .unwrap();
            let tolerance = 3.0 * t.frequency_uncertainty().max(u.frequency_uncertainty());
            assert!(
                (u.frequency - t.frequency).abs() <= tolerance,
                "K = {k}: {} → {} rad/yr (tolerance {tolerance:e}; σ {:e}, stability {:?})",
                t.frequency,
                u.frequency,
                t.frequency_sigma,
                t.frequency_stability
            );
            let tolerance = 3.0 * t.amplitude_uncertainty().max(u.amplitude_uncertainty());
            assert!(
                (u.amplitude - t.amplitude).abs() <= tolerance,
                "K = {k}: {t:?} → {u:?}"
            );
        }
    }
}

/// Found by the engine fuzz target: a window longer than a short series is a structured
/// error, and huge samples give finite standard errors.
#[test]
fn fuzzed_engine_inputs() {
    let e = Naff::builder()
        .window_order(8)
        .build(16)
        .err()
        .expect("an error");
    assert!(e.to_string().contains("window"), "{e}");
    assert!(Naff::builder().window_order(7).build(16).is_ok());
    let x: Vec<f64> = [-6.677614145500822e153, -1.0474638392330504e-133]
        .iter()
        .copied()
        .cycle()
        .take(180)
        .collect();
    let d = Naff::builder()
        .window_order(8)
        .padding(6)
        .polish(naff::Polish::Off)
        .min_relative_amplitude(0.0)
        .duplicate_tolerance(0.01)
        .max_refinement_iterations(8)
        .refinement_tolerance(1e-3)
        .build(180)
        .unwrap()
        .decompose(&Series::real(x, 1e-110, -33000.0).unwrap())
        .unwrap();
    for t in &d.terms {
        assert!(
            t.amplitude_sigma.is_finite()
                && t.phase_sigma.is_finite()
                && t.frequency_sigma.is_finite(),
            "{t:?}"
        );
    }
    assert!(d.residual_rms.is_finite() && d.signal_rms.is_finite());
    // A phase origin 1e311 steps away is an error, not a NaN phase.
    let far = Naff::builder()
        .build(16)
        .unwrap()
        .decompose(&Series::real(vec![1.0; 16], 1e-308, -1000.0).unwrap());
    assert!(
        matches!(far, Err(naff::Error::PhaseOriginTooFar { .. })),
        "{far:?}"
    );
    // A rectangular window on a short, padded record: quick (it took 7.6 s when the local
    // spectrum updates wrapped around the whole spectrum).
    let z: Vec<Complex64> = (0..146)
        .map(|n| {
            let n = n as f64;
            (0..8)
                .map(|k| Complex64::from_polar(1.0 / (1.0 + k as f64), 0.37 * k as f64 * n + 0.1))
                .sum()
        })
        .collect();
    let start = std::time::Instant::now();
    let d = Naff::builder()
        .window_order(0)
        .padding(16)
        .max_terms(16)
        .min_relative_amplitude(1e-14)
        .refinement_tolerance(1e-15)
        .build(146)
        .unwrap()
        .decompose(&Series::complex(z, 1.0, 0.0).unwrap())
        .unwrap();
    assert!(!d.terms.is_empty());
    eprintln!("rectangular N = 146: {:?}", start.elapsed());
}
