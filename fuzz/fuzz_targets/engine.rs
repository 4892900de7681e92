//! Arbitrary bytes as the samples and options of one NAFF decomposition.
//!
//! Twelve leading bytes choose the options (real or complex input, how the rest is read
//! as samples, the length 16 ≤ N ≤ 4096, dt, window order, max_terms, padding, polish,
//! the stopping thresholds and the phase origin); the rest gives the samples, repeated
//! if it is shorter than N. The strongest line alone (`FundamentalPlan`) runs on the same
//! samples first. Checked: no panic; on `Ok`, the line's and every term's frequency,
//! amplitude, phase and standard errors are finite, as are `dt`, `t0` and the phase
//! origin, and the decomposition records the planned length and window. `Err` is fine.

#![no_main]

use libfuzzer_sys::fuzz_target;
use naff::{Complex64, FundamentalPlan, Naff, Polish, Samples, Series, SignalKind};

/// Longest series: keeps one run well under a second.
const MAX_LEN: usize = 4096;
const HEADER: usize = 12;

fuzz_target!(|data: &[u8]| {
    if data.len() < HEADER {
        return;
    }
    let (h, body) = data.split_at(HEADER);
    let complex = h[0] & 1 != 0;
    let polish = [Polish::Auto, Polish::Off, Polish::On, Polish::Auto][((h[0] >> 1) & 3) as usize];
    let encoding = (h[0] >> 3) & 3;
    let explicit_terms = h[0] & 0x20 != 0;
    let with_origin = h[0] & 0x40 != 0;
    let with_snr = h[0] & 0x80 != 0;
    // 0..=16 are valid window orders; 17 checks the error path.
    let window_order = u32::from(h[1] % 18);
    let max_terms = 1 + usize::from(h[2] % 32);
    let len = 16 + usize::from(u16::from_le_bytes([h[3], h[4]])) % (MAX_LEN - 16 + 1);
    let dt = if h[5] < 200 {
        // 2^-12.5 .. 2^12.4: ordinary steps.
        ((f64::from(h[5]) - 100.0) / 8.0).exp2()
    } else {
        // 1e-308 .. 1e-308·1e(11·55): the extremes of a finite positive step.
        10f64.powf(-308.0 + 11.0 * f64::from(h[5] - 200))
    };
    let padding = usize::from(h[6] % 17); // 0 is invalid.
    let min_relative_amplitude =
        [0.0, 1e-14, 1e-10, 1e-6, 1e-3, 0.1, 0.5, 0.999][usize::from(h[7] % 8)];
    let duplicate_tolerance = [0.1, 1.0, 0.5, 0.01, 1e-6][usize::from(h[8] % 5)];
    let max_refinement_iterations = usize::from(h[9] % 32);
    let refinement_tolerance = [1e-11, 1e-15, 1e-6, 1e-3, 1.0][usize::from(h[10] % 5)];
    let t0 = f64::from(h[11] as i8) * 1000.0;
    let phase_origin = f64::from(h[11].rotate_left(4) as i8) * 37.5;
    let min_signal_to_noise = f64::from(h[11] % 8);

    let samples = samples(body, encoding, len, complex);
    let series = if complex {
        let z: Vec<Complex64> = samples
            .chunks_exact(2)
            .map(|p| Complex64::new(p[0], p[1]))
            .collect();
        Series::complex(z, dt, t0)
    } else {
        Series::real(samples, dt, t0)
    };
    let Ok(series) = series else { return };

    let mut builder = Naff::builder()
        .window_order(window_order)
        .padding(padding)
        .polish(polish)
        .min_relative_amplitude(min_relative_amplitude)
        .duplicate_tolerance(duplicate_tolerance)
        .max_refinement_iterations(max_refinement_iterations)
        .refinement_tolerance(refinement_tolerance);
    if explicit_terms {
        builder = builder.max_terms(max_terms);
    }
    if with_origin {
        builder = builder.phase_origin(phase_origin);
    }
    if with_snr {
        builder = builder.min_signal_to_noise(min_signal_to_noise);
    }
    let origin = if with_origin { phase_origin } else { 0.0 };
    if skip_known() && ((origin - t0) / dt).is_infinite() {
        // Known engine bug 3 (fuzz/README.md): the phase is NaN when the phase origin is
        // more samples away from t0 than f64 holds.
        return;
    }
    // The strongest line alone, on the same samples: no panic, and a line is finite.
    if let Ok(plan) = FundamentalPlan::new(series.len(), window_order, padding) {
        let line = match series.samples() {
            Samples::Real(x) => plan.real(x, dt, t0),
            Samples::Complex(z) => plan.complex(z, dt, t0),
        };
        if let Ok(Some(l)) = line {
            assert!(
                l.frequency.is_finite() && l.amplitude.is_finite() && l.phase.is_finite(),
                "fundamental {l:?}: complex {complex}, N {len}, dt {dt:e}, t0 {t0}, \
                 window {window_order}, padding {padding}"
            );
        }
    }
    let Ok(naff) = builder.build(series.len()) else {
        return;
    };
    let Ok(d) = naff.decompose(&series) else {
        return;
    };

    let what = || {
        format!(
            "complex {complex}, N {len}, dt {dt:e}, t0 {t0}, window {window_order}, \
             max_terms {}, padding {padding}, polish {polish:?}, min_rel_amp \
             {min_relative_amplitude:e}, dup_tol {duplicate_tolerance:e}, refine \
             {max_refinement_iterations}/{refinement_tolerance:e}, phase_origin {}, snr {}",
            if explicit_terms {
                max_terms.to_string()
            } else {
                "default".into()
            },
            if with_origin {
                phase_origin.to_string()
            } else {
                "default".into()
            },
            if with_snr {
                min_signal_to_noise.to_string()
            } else {
                "0".into()
            },
        )
    };
    assert_eq!(d.n_samples, len);
    assert_eq!(d.window_order, window_order);
    assert_eq!(
        d.kind,
        if complex {
            SignalKind::Complex
        } else {
            SignalKind::Real
        }
    );
    assert!(
        d.dt.is_finite() && d.t0.is_finite() && d.phase_origin.is_finite(),
        "{}",
        what()
    );
    if explicit_terms {
        assert!(
            d.terms.len() <= max_terms,
            "{} terms: {}",
            d.terms.len(),
            what()
        );
    }
    for (i, t) in d.terms.iter().enumerate() {
        for (x, name) in [
            (t.frequency, "frequency"),
            (t.amplitude, "amplitude"),
            (t.phase, "phase"),
            (t.frequency_sigma, "frequency_sigma"),
            (t.amplitude_sigma, "amplitude_sigma"),
            (t.phase_sigma, "phase_sigma"),
        ] {
            assert!(x.is_finite(), "term {i}: {name} = {x} ({t:?}); {}", what());
        }
    }
});

/// `NAFF_FUZZ_SKIP_KNOWN=1` steps around the engine bug already reported in
/// fuzz/README.md, so a long run can look for new ones. CI runs without it.
fn skip_known() -> bool {
    static SKIP: std::sync::OnceLock<bool> = std::sync::OnceLock::new();
    *SKIP.get_or_init(|| std::env::var_os("NAFF_FUZZ_SKIP_KNOWN").is_some_and(|v| v == "1"))
}

/// `len` samples (real, or complex as re, im pairs) from `body`, read as `encoding`,
/// repeated to fill.
fn samples(body: &[u8], encoding: u8, len: usize, complex: bool) -> Vec<f64> {
    let count = if complex { 2 * len } else { len };
    let base: Vec<f64> = match encoding {
        // Raw little-endian f64 (non-finite ones as 0, so the engine runs).
        0 => body
            .chunks_exact(8)
            .map(|c| f64::from_le_bytes(c.try_into().unwrap()))
            .map(|x| if x.is_finite() { x } else { 0.0 })
            .collect(),
        // 16-bit integers, scaled.
        1 => body
            .chunks_exact(2)
            .map(|c| f64::from(i16::from_le_bytes([c[0], c[1]])) / 256.0)
            .collect(),
        // A sum of up to 8 lines (4 bytes each: frequency in (−π, π), amplitude, phase,
        // slow amplitude drift) plus the remaining bytes as small noise: the signals NAFF
        // is made for (cosines for real input, exponentials for complex input).
        2 => {
            let (lines, noise) = body.split_at(body.len().min(32));
            let lines: Vec<(f64, f64, f64, f64)> = lines
                .chunks_exact(4)
                .map(|c| {
                    let w = f64::from(i16::from_le_bytes([c[0], c[1]]));
                    (
                        std::f64::consts::PI * w / 32768.0,
                        (f64::from(c[2] >> 4) - 8.0).exp2(),
                        f64::from(c[2] & 15) * 0.4,
                        f64::from(c[3] as i8) * 1e-6,
                    )
                })
                .collect();
            let noise_scale = if noise.is_empty() { 0.0 } else { 1e-9 };
            let e = |k: usize| {
                f64::from(noise.get(k % noise.len().max(1)).copied().unwrap_or(0)) - 127.5
            };
            let mut out = Vec::with_capacity(count);
            for n in 0..len {
                let t = n as f64;
                let z: Complex64 = lines
                    .iter()
                    .map(|&(w, a, p, g)| Complex64::from_polar(a * (1.0 + g * t), w * t + p))
                    .sum();
                if complex {
                    out.push(z.re + noise_scale * e(2 * n));
                    out.push(z.im + noise_scale * e(2 * n + 1));
                } else {
                    out.push(z.re + noise_scale * e(n));
                }
            }
            return out;
        }
        // Bytes, centred.
        _ => body.iter().map(|&b| f64::from(b) - 127.5).collect(),
    };
    if base.is_empty() {
        return vec![0.0; count];
    }
    base.iter().copied().cycle().take(count).collect()
}
