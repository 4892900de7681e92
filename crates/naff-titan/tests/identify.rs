//! Proper-mode identification against the paper's Tables R, σ, ρ, K and η+iξ
//! (Noyelles, Lemaître & Vienne 2008, Sect. 4.2), and the `naff identify` command line.

use naff::identify::{Combination, IdentificationStatus, Identifier, ModeSet, TimeUnit};
use std::f64::consts::TAU;

const DAYS_PER_YEAR: f64 = 365.25;

/// One printed row: table, row number, printed period (years unless it ends in " d"),
/// the paper's identification (`None` for "unknown"), and whether the series is real.
struct Row {
    table: &'static str,
    n: usize,
    period: &'static str,
    paper: Option<&'static str>,
    real: bool,
}

const fn row(
    table: &'static str,
    n: usize,
    period: &'static str,
    paper: Option<&'static str>,
) -> Row {
    Row {
        table,
        n,
        period,
        paper,
        real: true,
    }
}
const fn complex(n: usize, period: &'static str, paper: &'static str) -> Row {
    Row {
        table: "η+iξ",
        n,
        period,
        paper: Some(paper),
        real: false,
    }
}

/// Tables P, R, η+iξ, σ, ρ and K of the paper, periods and labels as printed.
const ROWS: &[Row] = &[
    row("P", 1, "-1.82e13", Some("constant")),
    row("P", 2, "2.09773", Some("φu")),
    row("P", 3, "15.6612 d", None),
    row("R", 1, "6.12e10", Some("constant")),
    row("R", 2, "703.50790", Some("−Φ6")),
    row("R", 3, "167.48834", Some("φv")),
    row("R", 4, "219.82166", Some("Φ6 + φv")),
    row("R", 5, "3252.81", Some("Φ8")),
    row("R", 6, "899.49195", Some("Φ8 − Φ6")),
    row("R", 7, "176.5406", Some("Φ8 + φv")),
    row("R", 8, "14.72857", Some("2λ9")),
    complex(1, "306.33602", "φw"),
    complex(2, "-306.33605", "−φw"),
    complex(3, "351.70284", "φ6 − Φ6"),
    complex(4, "-351.70284", "Φ6 − φ6"),
    complex(5, "135.27368", "φv − Φ6"),
    complex(6, "-135.27368", "Φ6 − φv"),
    row("σ", 1, "2.09773", Some("φu")),
    row("σ", 2, "15.6612 d", None),
    row("σ", 3, "167.47831", Some("φv")),
    row("σ", 4, "703.51797", Some("−Φ6")),
    row("σ", 5, "55.1128 d", None),
    row("σ", 6, "2.11032", Some("φu + 2Φ6")),
    row("σ", 7, "2.08529", Some("φu − 2Φ6")),
    row("σ", 8, "15.6602 d", None),
    row("σ", 9, "219.75766", Some("φv + Φ6")),
    row("ρ", 1, "167.49723", Some("φv")),
    row("ρ", 2, "703.52446", Some("−Φ6")),
    row("ρ", 3, "135.28724", Some("φv − Φ6")),
    row("ρ", 4, "351.75789", Some("2Φ6")),
    row("ρ", 5, "113.46712", Some("φv − 2Φ6")),
    row("ρ", 6, "234.50407", Some("−3Φ6")),
    row("ρ", 7, "97.70793", Some("φv − 3Φ6")),
    row("ρ", 8, "85.79329", Some("φv − 4Φ6")),
    row("ρ", 9, "175.88361", Some("−4Φ6")),
    row("ρ", 10, "76.46679", Some("φv − 5Φ6")),
    row("ρ", 11, "74.84659", Some("2φv − Φ6")),
    row("ρ", 12, "67.64828", Some("2φv − 2Φ6")),
    row("ρ", 13, "140.70722", Some("−5Φ6")),
    row("ρ", 14, "61.71406", Some("φv − 3Φ6")),
    row("ρ", 15, "14.72858", Some("2λ9")),
    row("ρ", 16, "83.76245", Some("2φv")),
    row("ρ", 17, "56.73966", Some("2φv − 4Φ6")),
    row("ρ", 18, "68.97041", Some("φv − 6Φ6")),
    row("ρ", 19, "52.50108", Some("2φv − 5Φ6")),
    row("ρ", 20, "117.25730", Some("−6Φ6")),
    row("ρ", 21, "62.81242", None),
    row("ρ", 22, "15.04352", Some("2λ9 + Φ6")),
    row("ρ", 23, "48.85511", Some("2φv − 6Φ6")),
    row("ρ", 24, "45.68121", Some("2φv − 7Φ6")),
    row("ρ", 25, "100.50834", Some("−7Φ6")),
    row("ρ", 26, "57.66387", None),
    row("ρ", 27, "109.64279", Some("φv − 2Φ6 − Φ8")),
    row("ρ", 28, "129.88963", Some("φv − Φ6 − Φ8")),
    row("ρ", 29, "29.44635", Some("λ9")),
    row("ρ", 30, "317.28640", Some("−2Φ6 − Φ8")),
    row("K", 1, "-2.65e13", Some("constant")),
    row("K", 2, "703.51272", Some("−Φ6")),
    row("K", 3, "167.49146", Some("φv")),
    row("K", 4, "351.76856", Some("−2Φ6")),
    row("K", 5, "219.80041", Some("φv + Φ6")),
];

/// Rows where our best label is not the paper's, with ours and the reason.
const DIFFERENCES: &[(&str, usize, &str, &str)] = &[
    (
        "ρ",
        14,
        "2φv − 3Φ6",
        "paper typo: `φv − 3Φ6` is row 7 (97.7 yr); 61.714 yr is 2φv − 3Φ6 (the 2φv − kΦ6 \
         sequence of rows 11, 12, 17, 19), and `φv − 3Φ6` is 0.0373 rad/yr away",
    ),
    (
        "ρ",
        23,
        "3Φ8 − Φ5 − 2φw",
        "a lower-order combination (order 6) fits within tolerance because σ(Φ8) = 6e-6 \
         rad/yr; the paper's 2φv − 6Φ6 (order 8, residual 7e-6) is a runner-up",
    ),
    (
        "ρ",
        29,
        "λ9 + φ8 + Φ8",
        "printed 29.44635 yr is 7.8e-5 rad/yr from λ9 = 29.4573 yr (Table proper modes), \
         while the 2λ9 rows (ρ15, R8: 14.7286 yr) fit λ9 to 1e-7: a typo in the printed period \
         or another line; λ9 + φ8 + Φ8 fits only marginally (2.9e-5 against 3.0e-5)",
    ),
];

/// `2π/T` and the half-unit of the last printed digit of `T`, propagated to `ν`.
fn printed_frequency(text: &str) -> (f64, f64) {
    let (number, scale) = match text.strip_suffix(" d") {
        Some(n) => (n, 1.0 / DAYS_PER_YEAR),
        None => (text, 1.0),
    };
    let t: f64 = number.parse::<f64>().unwrap() * scale;
    let mantissa = number.split(['e', 'E']).next().unwrap();
    let exponent: i32 = number
        .split(['e', 'E'])
        .nth(1)
        .map_or(0, |e| e.parse().unwrap());
    let decimals = mantissa.split('.').nth(1).map_or(0, str::len) as i32;
    let half_unit = 0.5 * 10f64.powi(exponent - decimals) * scale;
    (TAU / t, TAU * half_unit / (t * t))
}

/// The basis: Table "Proper modes of the system", with each mode's σ raised to the scatter
/// of its own single-mode lines between the paper's tables (the same line is printed with
/// different periods in R, σ, ρ and K: φv from 167.478 to 167.497 yr). The printed digits
/// (σ ≈ 1e-9 rad/yr) are far tighter than the paper's analysis: with them even ρ1 = φv
/// (2e-6 rad/yr off) would be unidentified.
fn paper_basis() -> ModeSet {
    let mut modes = ModeSet::titan_with_printed_sigma(TimeUnit::Years);
    let single: &[(&str, i32, &[&str])] = &[
        (
            "φv",
            1,
            &["167.48834", "167.47831", "167.49723", "167.49146"],
        ),
        (
            "Φ6",
            -1,
            &["703.50790", "703.51797", "703.52446", "703.51272"],
        ),
        ("Φ8", -1, &["3252.81"]),
        ("φw", 1, &["306.33602", "306.33605"]),
        ("φu", 1, &["2.09773"]),
        ("λ9", 2, &["14.72857", "14.72858"]),
    ];
    for &(name, k, periods) in single {
        let i = modes.find(name).unwrap();
        let m = &modes.modes()[i];
        let scatter = periods
            .iter()
            .map(|p| ((printed_frequency(p).0 - k as f64 * m.frequency) / k as f64).abs())
            .fold(m.sigma, f64::max);
        modes = modes.with_sigma(name, scatter).unwrap();
    }
    modes
}

#[test]
fn paper_tables_identified_as_printed_except_documented_rows() {
    let modes = paper_basis();
    // Order 9: the paper's ρ24 is 2φv − 7Φ6. n_σ = 5 against the scatter-based σ; a floor
    // of 1e-9 rad/yr makes the printed constants (|ν| ≤ 1e-10 rad/yr) constants.
    let id = Identifier::builder(modes.clone())
        .max_order(9)
        .max_modes(3)
        .n_sigma(5.0)
        .tolerance(1e-9)
        .build()
        .unwrap();
    let mut failures = Vec::new();
    let (mut same, mut ambiguous, mut differ, mut unknown) = (0, 0, 0, 0);
    eprintln!("table row | period | paper | ours | residual rad/yr | tolerance | status | also");
    for r in ROWS {
        let (nu, sigma) = printed_frequency(r.period);
        let got = id.identify_frequency(nu, sigma, r.real).unwrap();
        let best = got.best.as_ref();
        let ours = best.map_or("unidentified".to_string(), |c| c.label.clone());
        let also: Vec<String> = got.equally_good.iter().map(|c| c.label.clone()).collect();
        eprintln!(
            "{} {} | {} | {} | {} | {} | {} | {} | {}",
            r.table,
            r.n,
            r.period,
            r.paper.unwrap_or("unknown"),
            ours,
            best.map_or(String::new(), |c| format!("{:.2e}", c.residual)),
            best.map_or(String::new(), |c| format!("{:.1e}", c.tolerance)),
            got.status,
            also.join(", ")
        );
        let Some(paper) = r.paper else {
            unknown += 1;
            continue;
        };
        let expected = Combination::parse(paper, &modes).unwrap();
        let matches = |c: &Combination| *c == expected || (r.real && c.negated() == expected);
        let in_best_class = got
            .best
            .iter()
            .chain(&got.equally_good)
            .any(|c| matches(&c.combination));
        let documented = DIFFERENCES.iter().find(|d| d.0 == r.table && d.1 == r.n);
        match (documented, in_best_class) {
            (None, true) => {
                if got.status == IdentificationStatus::Ambiguous {
                    ambiguous += 1;
                } else {
                    same += 1;
                }
            }
            (Some(d), false) if ours == d.2 => differ += 1,
            (Some(d), _) => failures.push(format!(
                "{} {}: documented difference ({}) but ours is {ours}",
                r.table, r.n, d.2
            )),
            (None, false) => failures.push(format!(
                "{} {}: paper {paper}, ours {ours} ({:?})",
                r.table, r.n, got.status
            )),
        }
    }
    eprintln!(
        "{same} rows as the paper, {ambiguous} with the paper's label among equally good ones, \
         {differ} documented differences, {unknown} unknown in the paper"
    );
    assert!(failures.is_empty(), "{failures:#?}");
    assert_eq!(differ, DIFFERENCES.len());
}

#[test]
fn paper_unknown_rows_of_rho_are_phi_v_minus_7_and_8_phi_6() {
    // ρ21 and ρ26 ("unknown" in the paper) continue the φv − kΦ6 sequence of ρ1…ρ18.
    let modes = paper_basis();
    let id = Identifier::builder(modes)
        .max_order(9)
        .n_sigma(5.0)
        .build()
        .unwrap();
    for (period, label) in [("62.81242", "φv − 7Φ6"), ("57.66387", "φv − 8Φ6")] {
        let (nu, sigma) = printed_frequency(period);
        let got = id.identify_frequency(nu, sigma, true).unwrap();
        assert_eq!(got.best.as_ref().unwrap().label, label);
        assert_eq!(got.status, IdentificationStatus::Identified);
    }
}

#[test]
fn fixture_csv_equals_builtin_titan_set() {
    let path = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/fixtures/modes/titan_modes.csv"
    );
    let text = std::fs::read_to_string(path).unwrap();
    let from_csv = ModeSet::from_csv_str(&text, TimeUnit::Years).unwrap();
    assert_eq!(from_csv, ModeSet::titan(TimeUnit::Years));
    let with_sigma = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/fixtures/modes/titan_modes_printed_sigma.csv"
    );
    let text = std::fs::read_to_string(with_sigma).unwrap();
    let from_csv = ModeSet::from_csv_str(&text, TimeUnit::Years).unwrap();
    assert_eq!(from_csv, ModeSet::titan_with_printed_sigma(TimeUnit::Years));
    let days = ModeSet::titan(TimeUnit::Days);
    let lambda6 = &days.modes()[days.find("lambda_6").unwrap()];
    // λ6 = 143.92404729 rad/yr is Titan's 15.9455-day orbit.
    assert!((TAU / lambda6.frequency - 15.9455).abs() < 1e-4);
}

#[test]
fn corrected_short_period_of_table_p_is_near_titan_orbit() {
    // Table P term 3 recovered with the corrected eq. (k1) (tests/alias.rs): 15.94644 d,
    // with σ_ν ≈ 2π·3.2e-6 cycles/yr from the printed digits of T1 = 1.25952 yr.
    let id = Identifier::builder(ModeSet::titan(TimeUnit::Years))
        .build()
        .unwrap();
    let nu = TAU * DAYS_PER_YEAR / 15.94644;
    let got = id.identify_frequency(nu, TAU * 3.2e-6, true).unwrap();
    // Not λ6 alone (9.9e-3 rad/yr away): λ6 − φ6 (anomalistic) or λ6 + Φ6 (draconitic),
    // 2.6e-6 rad/yr apart, which the printed digits cannot separate.
    assert_eq!(got.status, IdentificationStatus::Ambiguous);
    let mut labels: Vec<&str> = got
        .best
        .iter()
        .chain(&got.equally_good)
        .map(|c| c.label.as_str())
        .collect();
    labels.sort();
    assert_eq!(labels, ["λ6 + Φ6", "λ6 − φ6"]);
}

// ---------------------------------------------------------------------------------------
// End to end: a signal built from known combinations, decomposed by the engine.

#[test]
fn engine_terms_of_known_combinations_are_identified() {
    use naff::{Naff, Series};
    let modes = ModeSet::titan(TimeUnit::Years);
    // (combination, amplitude, phase): the largest terms of the paper's Table ρ.
    let truth = [
        ("φv", 0.18, 0.3),
        ("−Φ6", 0.157, -2.9),
        ("φv − Φ6", 0.118, 1.1),
        ("−2Φ6", 0.09, -0.7),
        ("φv − 2Φ6 − Φ8", 0.0058, 2.2),
        ("2λ9 + Φ6", 0.009, 0.5),
        ("φu + 2Φ6", 0.009, -1.4),
        ("φu − 2Φ6", 0.0089, 0.4),
    ];
    let lines: Vec<(Combination, f64, f64)> = truth
        .iter()
        .map(|&(s, a, p)| (Combination::parse(s, &modes).unwrap(), a, p))
        .collect();
    let dt = 848.0 * 1.6e-4;
    let n = 65536;
    let x: Vec<f64> = (0..n)
        .map(|i| {
            let t = i as f64 * dt;
            lines
                .iter()
                .map(|(c, a, p)| a * (c.frequency(&modes) * t + p).cos())
                .sum()
        })
        .collect();
    let series = Series::real(x, dt, 0.0).unwrap();
    let d = Naff::builder()
        .max_terms(truth.len())
        .build(n)
        .unwrap()
        .decompose(&series)
        .unwrap();
    let id = Identifier::builder(modes.clone()).build().unwrap();
    let ids = id.identify(&d).unwrap();
    for (term, got) in d.terms.iter().zip(&ids) {
        let (c, _, _) = lines
            .iter()
            .min_by(|a, b| {
                let da = (a.0.frequency(&modes).abs() - term.frequency).abs();
                let db = (b.0.frequency(&modes).abs() - term.frequency).abs();
                da.total_cmp(&db)
            })
            .unwrap();
        let error = term.frequency - c.frequency(&modes).abs();
        eprintln!(
            "{:<16} error {:+.2e} rad/yr, engine σ {:.2e}: {} {}",
            c.format(&modes, naff::identify::NameStyle::Unicode),
            error,
            term.frequency_sigma,
            got.status,
            got.best.as_ref().map_or("-", |b| b.label.as_str())
        );
        let class: Vec<&Combination> = got
            .best
            .iter()
            .chain(&got.equally_good)
            .map(|b| &b.combination)
            .collect();
        // The basis is exact (σ = 0) and the engine at round-off: one answer each.
        assert_eq!(got.status, IdentificationStatus::Identified);
        assert!(
            class.iter().any(|k| *k == c || k.negated() == *c),
            "{c:?} not among {class:?}"
        );
    }
}
