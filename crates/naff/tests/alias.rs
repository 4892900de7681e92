//! Two-sample alias recovery: synthetic signals through the engine, the paper's
//! and the paper's Table 11 [tab:P] numbers.

use naff::alias::{recover, AliasOptions};
use naff::term::{SignalKind, Term};
use naff::{Decomposition, Naff, Series, JULIAN_YEAR_DAYS};
use std::f64::consts::TAU;

/// The paper's integration step (Sect. 4.2), years.
const H_YEARS: f64 = 1.6e-4;
/// Decimations of the two samples (Sect. 4.2: one point every 848, and every 864).
const Q1: usize = 848;
const Q2: usize = 864;

/// A real signal with a 15.95-day line, the free libration φu (2.09773 yr, Table 11 [tab:P]) and a
/// constant, sampled every `q·h` from t = 0 with `n` points.
fn titan_like(q: usize, n: usize, short_period_days: f64) -> Series {
    let dt = q as f64 * H_YEARS;
    let nu_short = TAU * JULIAN_YEAR_DAYS / short_period_days;
    let nu_u = TAU / 2.09773;
    let x = (0..n)
        .map(|i| {
            let t = i as f64 * dt;
            1.0 + 9.9514e-5 * (nu_u * t + 0.0133).cos() + 2.5104e-5 * (nu_short * t + 2.5133).cos()
        })
        .collect();
    Series::real(x, dt, 0.0).unwrap()
}

fn decompose(s: &Series) -> Decomposition {
    Naff::builder()
        .max_terms(3)
        .build(s.len())
        .unwrap()
        .decompose(s)
        .unwrap()
}

#[test]
fn fifteen_day_line_recovered_from_steps_848h_and_864h() {
    // 65536 points per sample, as in the paper.
    let n = 65536;
    let period_days = 15.95;
    let a = decompose(&titan_like(Q1, n, period_days));
    let b = decompose(&titan_like(Q2, n, period_days));
    let r = recover(&a, &b, &AliasOptions::default()).unwrap();
    let short: Vec<_> = r.lines.iter().filter(|l| l.aliased).collect();
    assert_eq!(short.len(), 1, "{r:#?}");
    let l = short[0];
    let period = l.solution.period * JULIAN_YEAR_DAYS;
    let rel = (period - period_days).abs() / period_days;
    eprintln!(
        "15.95-d line: period {period:.12} d, relative error {rel:.2e}, k1 = {} (residual {:.2e}), k2 = {} (residual {:.2e}), threshold {:.2e}",
        l.solution.k1, l.solution.k1_residual, l.solution.k2, l.solution.k2_residual, l.integer_threshold
    );
    assert!(rel < 1e-8, "relative period error {rel:e}");
    assert!(l.solution.k1_residual.abs() < 1e-6);
    assert!(l.solution.k2_residual.abs() < 1e-6);
    // 15.95 d sampled every 49.557 d and 50.492 d: ν·h1 = 3.107, ν·h2 = 3.166.
    assert_eq!((l.solution.k1, l.solution.k2), (-3, -3));
    assert!((l.phase - 2.5133).abs() < 1e-6, "phase {}", l.phase);
    // The slow lines are the same in both samples.
    let slow: Vec<_> = r.lines.iter().filter(|l| !l.aliased).collect();
    assert_eq!(slow.len(), 2);
    let u = slow.iter().find(|l| l.solution.frequency > 1.0).unwrap();
    assert!((u.solution.period - 2.09773).abs() < 1e-9 * 2.09773);
    // Validity limit: periods longer than 2·16h = 1.87 days.
    assert!(
        (r.shortest_period * JULIAN_YEAR_DAYS - 2.0 * 16.0 * H_YEARS * JULIAN_YEAR_DAYS).abs()
            < 1e-12
    );
    assert!(r.branches_indistinguishable);
}

#[test]
fn several_short_lines_including_equal_amplitudes_are_all_recovered() {
    // Titan-like forcing (Table "Proper modes", rad/yr): λ6, 2λ6, 3λ6, λ5, λ6 − λ8, the last
    // two with the same amplitude and phase so that only the integer test can pair them,
    // plus the slow φu and φv.
    let lines: [(f64, f64, f64); 7] = [
        (143.92404729, 1.0, 0.4),
        (2.0 * 143.92404729, 0.1, -1.3),
        (3.0 * 143.92404729, 0.02, 2.9),
        (508.00932017, 0.05, 0.0),
        (143.92404729 - 28.92852233, 0.05, 0.0),
        (TAU / 2.09773, 0.5, 1.0),
        (TAU / 167.4883, 0.2, -2.0),
    ];
    let n = 16384;
    let sample = |q: usize| {
        let dt = q as f64 * H_YEARS;
        let x = (0..n)
            .map(|i| {
                let t = i as f64 * dt;
                lines.iter().map(|(w, a, p)| a * (w * t + p).cos()).sum()
            })
            .collect();
        let s = Series::real(x, dt, 0.0).unwrap();
        Naff::builder()
            .max_terms(lines.len())
            .build(n)
            .unwrap()
            .decompose(&s)
            .unwrap()
    };
    let r = recover(&sample(Q1), &sample(Q2), &AliasOptions::default()).unwrap();
    assert_eq!(r.lines.len(), lines.len(), "{r:#?}");
    for (w, a, p) in lines {
        let l = r
            .lines
            .iter()
            .find(|l| (l.solution.frequency - w).abs() < 1e-6 * w)
            .unwrap_or_else(|| panic!("{w} rad/yr not recovered: {r:#?}"));
        let rel = (l.solution.frequency - w).abs() / w;
        assert!(rel < 1e-8, "{w}: relative error {rel:e}");
        assert!(l.solution.k1_residual.abs() < 1e-6);
        assert!((l.amplitude - a).abs() < 1e-8);
        assert!(naff::term::wrap_phase(l.phase - p).abs() < 1e-6);
    }
}

#[test]
fn noisy_samples_recover_the_period_within_its_uncertainty() {
    // White noise (deterministic LCG, σ = 1e-6) on the 15.95-day signal: the engine's
    // frequency errors set the integer threshold, and the true period stays within a few
    // of its standard errors.
    let n = 16384;
    let mut state: u64 = 0x2545_f491_4f6c_dd1d;
    let mut noise = move || {
        // Sum of 12 uniforms − 6: unit variance, close to normal.
        (0..12)
            .map(|_| {
                state = state
                    .wrapping_mul(6364136223846793005)
                    .wrapping_add(1442695040888963407);
                (state >> 11) as f64 / (1u64 << 53) as f64
            })
            .sum::<f64>()
            - 6.0
    };
    let mut noisy = |q: usize| {
        let clean = titan_like(q, n, 15.95);
        let x: Vec<f64> = match clean.samples() {
            naff::Samples::Real(v) => v.iter().map(|x| x + 1e-6 * noise()).collect(),
            naff::Samples::Complex(_) => unreachable!(),
        };
        decompose(&Series::real(x, clean.dt(), 0.0).unwrap())
    };
    let (a, b) = (noisy(Q1), noisy(Q2));
    let r = recover(&a, &b, &AliasOptions::default()).unwrap();
    let l = r.lines.iter().find(|l| l.aliased).expect("the short line");
    let nu_true = JULIAN_YEAR_DAYS / 15.95;
    let z = (l.solution.frequency_cycles - nu_true).abs() / (l.frequency_sigma / TAU);
    eprintln!(
        "noisy: k1 = {} residual {:.2e} (threshold {:.2e}), period error {:.2e} relative, {z:.2} σ",
        l.solution.k1,
        l.solution.k1_residual,
        l.integer_threshold,
        (l.solution.frequency_cycles - nu_true).abs() / nu_true
    );
    assert_eq!((l.solution.k1, l.solution.k2), (-3, -3));
    assert!(l.solution.k1_residual.abs() <= l.integer_threshold);
    assert!(z < 5.0, "{z} σ");
}

/// A hand-made decomposition holding one line per `(period in years, amplitude, phase°)`.
fn table(dt: f64, lines: &[(f64, f64, f64)]) -> Decomposition {
    Decomposition::from_terms(
        SignalKind::Real,
        lines
            .iter()
            .map(|&(p, a, deg)| Term {
                frequency: TAU / p,
                amplitude: a,
                phase: deg.to_radians(),
                frequency_sigma: 0.0,
                amplitude_sigma: 0.0,
                phase_sigma: 0.0,
                ..Default::default()
            })
            .collect(),
        dt,
        0.0,
        65536,
    )
}

/// The paper's Table "Ptits1" (decomposition of P with both steps; phases at the origin of
/// the analysis, which is the first sample of both).
fn paper_table_p() -> (Decomposition, Decomposition) {
    let h1 = 49.55712 / JULIAN_YEAR_DAYS;
    let h2 = 50.49216 / JULIAN_YEAR_DAYS;
    let first = table(
        h1,
        &[(2.09773, 0.000099514, 0.76), (1.25952, 0.000025104, 144.00)],
    );
    let second = table(
        h2,
        &[(2.09773, 0.000099514, 0.77), (0.83097, 0.000025104, 144.00)],
    );
    (first, second)
}

#[test]
fn paper_table_p_corrected_k1_gives_titan_period_and_literal_gives_15_6612_days() {
    let (first, second) = paper_table_p();
    // Printed periods have 6 digits: σ_ν ≈ 5e-6/T² cycles/yr, amplified by h1h2/|h1 − h2|
    // ≈ 7.3 yr into k: σ_k ≈ 6e-5. Allow 3σ.
    let opts = AliasOptions::builder()
        .integer_tolerance(2e-4)
        .build()
        .unwrap();
    let r = recover(&first, &second, &opts).unwrap();
    assert_eq!(r.lines.len(), 2, "{r:#?}");
    let l = r.lines.iter().find(|l| l.aliased).unwrap();
    assert_eq!((l.solution.k1, l.solution.k2), (-3, -3));
    let period_days = l.solution.period * JULIAN_YEAR_DAYS;
    eprintln!(
        "Table 11 [tab:P] term 3: k1 residual {:.2e}, period {period_days:.5} d",
        l.solution.k1_residual
    );
    assert!(l.solution.k1_residual.abs() < 2e-4);
    assert!((period_days - 15.9464).abs() < 1e-3, "{period_days}");
    // λ6 = 143.92404729 rad/yr (Table "Proper modes") is 15.9455 d: within 6e-5.
    let lambda6_days = TAU / 143.92404729 * JULIAN_YEAR_DAYS;
    assert!((period_days - lambda6_days).abs() / lambda6_days < 1e-4);

    // The paper's printed eq. (61) [equ:k1], prefactor h2/(h1 − h2), used without rounding,
    // reproduces its "15.6612 days": the number in its Tables 11 [tab:P] and 14 [tab:sig] is this typo.
    let (h1, h2) = (first.dt, second.dt);
    let (nu1, nu2) = (1.0 / 1.25952, 1.0 / 0.83097);
    let bracket = (nu2 * h2 - nu1 * h1).round();
    let k1_literal = h2 / (h1 - h2) * ((nu2 - nu1) * h2 - bracket);
    assert!((k1_literal + 3.0566).abs() < 1e-3, "{k1_literal}");
    let literal_days = JULIAN_YEAR_DAYS / (nu1 - k1_literal / h1);
    assert!((literal_days - 15.6612).abs() < 1e-3, "{literal_days}");
}

#[test]
fn next_branch_moves_by_one_over_h2_minus_h1() {
    let (first, second) = paper_table_p();
    let opts = AliasOptions::builder()
        .integer_tolerance(2e-4)
        .build()
        .unwrap();
    let r = recover(&first, &second, &opts).unwrap();
    let l = r.lines.iter().find(|l| l.aliased).unwrap();
    // 848/16 = 53: the branch m = ±1 gives exact integers too (k1 − 53m, k2 − 54m) and a
    // frequency shifted by m/(h2 − h1); the data cannot choose (paper eq. (62) [equ:k11] adds 1 to k1,
    // which is not a solution of eqs. (56)–(57) [equ:nu1, equ:nu2]).
    for alt in &l.alternatives {
        assert!(alt.consistent, "{alt:?}");
        assert!(!alt.within_validity_limit);
        assert_eq!(alt.k1 - l.solution.k1, -53 * alt.branch);
        assert_eq!(alt.k2 - l.solution.k2, -54 * alt.branch);
        let shift = alt.frequency_cycles - l.solution.frequency_cycles;
        assert!((shift - alt.branch as f64 / (r.h2 - r.h1)).abs() < 1e-6);
    }
}

#[test]
fn paper_k11_value_5_22008_days_mixes_rad_and_cycles() {
    // The paper's σ term 5: 55.1128 d with eq. (61) [equ:k1], "5.22008 days" with eq. (62) [equ:k11]. That
    // number is reproduced by adding 54/h1 (the k1 shift of the printed h2/(h1 − h2) form,
    // in cycles per day) to the frequency 2π/55.1128 in rad per day: the two are mixed.
    // The consistent branch shift is 1/(h2 − h1) in cycles (module docs of naff::alias),
    // and |m| = 1 lands below the validity limit of 1.87 d, so no 5.2 d line follows.
    let h1_days = 49.55712;
    let mixed = TAU / (TAU / 55.1128 + 54.0 / h1_days);
    assert!((mixed - 5.22008).abs() < 1e-5, "{mixed}");
    let h2_days = 50.49216;
    let consistent = 1.0 / (1.0 / 55.1128 + 1.0 / (h2_days - h1_days));
    assert!(consistent < 2.0 * (h2_days - h1_days), "{consistent}");
}
