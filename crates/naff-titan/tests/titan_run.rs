//! `naff titan run` through the library: a shortened run that checks the shape
//! of every output and a few physically meaningful numbers, and the full 9000-year run
//! (ignored) against the paper's Table 17 [tab:comptit].

use naff_titan::paper_results::{COMPTIT, TABLE_SIGMA};
use naff_titan::pipeline::{self, PipelineOutput, PipelineSettings, Variable};
use naff_titan::rotation::run::RunSettings;
use std::f64::consts::TAU;
use std::sync::OnceLock;

/// 1200 years, ≤ 8192 samples per decimation (≈ 1130 years analysed, an eighth of the
/// paper's run): φu (2.1 y, 540 cycles), φw (306 y, 3.7 cycles) and the λ6 short period
/// are resolved; Φ6 (703 y) and Φ8 (3263 y) are not, so the forced long-period terms and
/// K* are not checked here (420 years were tried: the unresolved lines then split into
/// ill-conditioned pairs).
fn shortened() -> &'static (PipelineOutput, tempfile::TempDir) {
    static RUN: OnceLock<(PipelineOutput, tempfile::TempDir)> = OnceLock::new();
    RUN.get_or_init(|| {
        let dir = tempfile::tempdir().unwrap();
        let settings = PipelineSettings {
            run: RunSettings {
                span_years: 1200.0,
                max_samples: 8192,
                ..Default::default()
            },
            out_dir: Some(dir.path().to_path_buf()),
            ..Default::default()
        };
        let output = pipeline::run(&settings, &mut |_| {}).unwrap();
        (output, dir)
    })
}

fn variable(output: &PipelineOutput, v: Variable) -> &pipeline::VariableResult {
    output.variables.iter().find(|x| x.variable == v).unwrap()
}

#[test]
fn shortened_run_writes_every_output() {
    let (output, dir) = shortened();
    for name in ["tables.txt", "report.md", "summary.json"] {
        assert!(dir.path().join(name).is_file(), "{name} missing");
    }
    assert!(dir.path().join("integration/manifest.json").is_file());
    // Tables in the paper's layout.
    for caption in [
        "Decomposition of the solution for P with the two timesteps",
        "Proper modes of the system",
        "Quasiperiodic decomposition of P",
        "Quasiperiodic decomposition of R",
        "Quasiperiodic decomposition of ηq + iξq",
        "Quasiperiodic decomposition of σ",
        "Quasiperiodic decomposition of ρ",
        "Quasiperiodic decomposition of K",
        "Comparison between our analytical and numerical results",
        "Mean inclination of Titan over the run",
    ] {
        assert!(
            output.tables_text.contains(caption),
            "tables lack {caption}"
        );
    }
    // report.md sections.
    for section in [
        "## Comparison between the analytical and numerical results",
        "## Free modes: reliability under a change of window",
        "## Proper modes",
        "## Tables P, R, ηq + iξq, σ, ρ, K side by side",
        "## Labels this run disagrees with",
        "## Paper \"unknown\" terms this run identifies",
        "## Amplitudes differing from the paper by more than 5%",
        "## Recovered short periods",
        "## Where and why this reproduction differs from the paper",
        "## Timings",
    ] {
        assert!(
            output.report_markdown.contains(section),
            "report lacks {section}"
        );
    }
    // Every paper row of Table 15 [tab:rho] appears in the report (30 rows, matched or not).
    let rho = output.report_markdown.split("### ρ").nth(1).unwrap();
    let rho = rho.split("### K").next().unwrap();
    assert_eq!(rho.lines().filter(|l| l.starts_with("| ")).count(), 1 + 30);
    // summary.json fields.
    let json: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(dir.path().join("summary.json")).unwrap())
            .unwrap();
    for key in [
        "K_star_rad",
        "epsilon_arcmin",
        "T_u_years",
        "T_v_years",
        "T_w_years",
        "mean_inclination_rad",
    ] {
        assert!(
            json["comparison"].get(key).is_some(),
            "comparison.{key} missing"
        );
    }
    // The reliability test behind T_u, T_v, T_w: one entry per free mode, the chosen
    // member confirmed by the second window (its shift the distance to its counterpart's
    // frequency, and no other member more stable), within 10% of the analytical
    // frequency, and the reported period the chosen member's.
    let free = json["free_mode_reliability"].as_array().unwrap();
    assert_eq!(free.len(), 3);
    let names = ["T_u_years", "T_v_years", "T_w_years"];
    for ((m, t), exact_period) in free
        .iter()
        .zip(names)
        .zip(output.comparison.periods_exact_years)
    {
        let members = m["members"].as_array().unwrap();
        let chosen = &members[m["chosen"].as_u64().unwrap() as usize];
        let shift = chosen["window_shift"].as_f64().unwrap();
        let f_signed = chosen["frequency"].as_f64().unwrap();
        let f_alternate = chosen["alternate_frequency"].as_f64().unwrap();
        assert_eq!(shift, (f_alternate - f_signed).abs(), "{m}");
        for other in members {
            let other_shift = other["window_shift"].as_f64().unwrap_or(f64::INFINITY);
            assert!(shift <= other_shift, "{m}");
        }
        let f = m["frequency_rad_per_year"].as_f64().unwrap();
        assert_eq!(f, f_signed.abs());
        let exact = TAU / exact_period;
        assert!(
            (f - exact).abs() < 0.1 * exact,
            "{t}: {f} vs analytical {exact}"
        );
        let period = json["comparison"][t].as_f64().unwrap();
        assert!((period - TAU / f).abs() < 1e-9 * period, "{t}");
    }
    for key in ["integrate", "decompose", "recover", "identify", "plot"] {
        assert!(json["timings"][key].is_number(), "timings.{key} missing");
    }
    for v in Variable::ALL {
        let terms = json["variables"][v.key()]["terms"].as_array().unwrap();
        // Over 1130 years the engine may stop early (unresolved long periods); the full
        // run is checked for the paper's counts in `titan_full_run_compact`.
        assert!(!terms.is_empty(), "{}", v.key());
        for t in terms {
            for field in [
                "frequency",
                "period_years",
                "amplitude",
                "phase_deg",
                "combination",
                "coefficients",
            ] {
                assert!(t.get(field).is_some(), "{}: {field} missing", v.key());
            }
        }
    }
    let short: Vec<&serde_json::Value> = json["variables"]["P"]["terms"]
        .as_array()
        .unwrap()
        .iter()
        .filter(|t| t.get("period_days").is_some())
        .collect();
    assert!(!short.is_empty(), "no recovered short period in P");
    assert!(short.iter().all(|t| t["k1"].is_i64() && t["k2"].is_i64()));
    // Figures: the obliquity figure and one spectrum per variable, not blank.
    let pngs: Vec<_> = output
        .files
        .iter()
        .filter(|p| p.extension().is_some_and(|e| e == "png"))
        .collect();
    assert_eq!(pngs.len(), 7, "{pngs:?}");
    for p in pngs {
        let (w, h, ink, _) = crate::util::png_stats(p);
        assert_eq!((w, h), (1400, 900), "{}", p.display());
        assert!(
            ink > 0.02 && ink < 0.9,
            "{}: ink fraction {ink}",
            p.display()
        );
    }
}

#[test]
fn shortened_run_measures_phi_u_and_titan_orbital_period() {
    let (output, _) = shortened();
    let c = &output.comparison;
    // T_u measured against the exact analytical period: the paper finds 0.15% between its
    // numerical and analytical values over 9000 years (amplitude of the libration and the
    // eccentric, inclined orbit); 410 years resolve φu (≈ 200 cycles) just as well.
    let t_u_exact = c.periods_exact_years[0];
    assert!(
        ((c.t_u_years - t_u_exact) / t_u_exact).abs() < 2e-3,
        "T_u = {} vs analytical {t_u_exact}",
        c.t_u_years
    );
    // T_w (306 y) over 1130 years: the resolution 2π/T = 5.6e-3 rad/yr is twice the
    // distance from φw (0.0205) to the line φ6 − Φ6 (0.0179), so the two are not resolved
    // (the pipeline decomposes with super-resolution, `pipeline::MIN_SEPARATION_BINS`).
    // The +φw member is pulled by it and moves with the window order; the reliability
    // test takes the member that moves least. So T_w is within 2% here, and the reported
    // uncertainty covers the difference from the exact analytical period up to the gap
    // between the averaged theory and the integration: 0.225% over the full 9059.6 years
    // (305.952 y against 306.642 y, `titan_full_run_compact`, README), plus the 0.021% by
    // which the integration's own T_w over 1130 years (305.887 y) differs from the full
    // run's. That last shift is 6× the window shift of the chosen member: over 1130 years
    // the window test underestimates the model error of T_w.
    let t_w_exact = c.periods_exact_years[2];
    assert!(
        ((c.t_w_years - t_w_exact) / t_w_exact).abs() < 0.02,
        "T_w = {} vs analytical {t_w_exact}",
        c.t_w_years
    );
    let w = &output.free_modes[2];
    let f = w.frequency_rad_per_year;
    let t_w_uncertainty = TAU * w.uncertainty_rad_per_year / (f * f);
    assert!(
        (c.t_w_years - t_w_exact).abs() < 3.0 * t_w_uncertainty + 2.5e-3 * t_w_exact,
        "T_w = {} ± {t_w_uncertainty} vs analytical {t_w_exact}",
        c.t_w_years
    );
    // The φu amplitude of σ against Table 14 [tab:sig] row 1 (4.78176461e-3 rad): same initial
    // conditions, so within 5%.
    let sigma = variable(output, Variable::Sigma);
    let phi_u = sigma
        .terms
        .iter()
        .find(|t| t.identification.combination.as_deref() == Some("φu"))
        .expect("φu in σ");
    let paper = TABLE_SIGMA.terms[0].amplitude;
    assert!(
        ((phi_u.amplitude - paper) / paper).abs() < 0.05,
        "σ φu amplitude {} vs paper {paper}",
        phi_u.amplitude
    );
    // P's constant term is 1 + ΔP-ish: the paper prints 1.000000002.
    let p = variable(output, Variable::BigP);
    let constant = p
        .terms
        .iter()
        .find(|t| t.identification.combination.as_deref() == Some("constant"))
        .expect("constant in P");
    assert!(
        (constant.amplitude - 1.0).abs() < 1e-6,
        "{}",
        constant.amplitude
    );
    // The strongest short period of P is Titan's orbital period λ6 (the paper's "15.6612
    // days" comes from its eq. (61) [equ:k1] typo): within 0.01 day of 2π/λ6, with exact integers.
    let lambda6 = output.modes.iter().find(|m| m.name == "λ6").unwrap();
    let orbital_days = TAU / lambda6.frequency_rad_per_year * naff::identify::JULIAN_YEAR_DAYS;
    let short = p
        .terms
        .iter()
        .filter_map(|t| t.short_period.as_ref().map(|s| (t.amplitude, s)))
        .max_by(|a, b| a.0.total_cmp(&b.0))
        .expect("a short period in P");
    assert!(
        (short.1.period_days - orbital_days).abs() < 0.01,
        "{} d vs 2π/λ6 = {orbital_days} d",
        short.1.period_days
    );
    assert!(short.1.k1_residual.abs() < 1e-3 && short.1.k1 != 0);
}

#[test]
fn modes_come_from_the_ephemeris_not_the_printed_table() {
    let (output, _) = shortened();
    let find = |n: &str| output.modes.iter().find(|m| m.name == n).unwrap();
    // λ6 is the compact ephemeris' own mean motion (143.9240478491 rad/yr), not the
    // printed 143.92404729.
    let lambda6 = find("λ6");
    assert!(!lambda6.fallback);
    assert_eq!(
        lambda6.frequency_rad_per_year,
        naff_titan::ephemeris::compact::MEAN_MOTION_RAD_PER_YEAR
    );
    for n in ["λ5", "φ6", "Φ6", "φ8", "Φ8", "λ9"] {
        let m = find(n);
        assert!(!m.fallback, "{n}: {}", m.source);
        assert!(m.source.starts_with("compact"), "{n}: {}", m.source);
    }
    assert_eq!(output.modes.len(), 13);
    // φu is measured in this run.
    assert!(find("φu").source.starts_with("measured"));
}

#[test]
#[ignore = "full 9059.6-year run with compact, ~15 s"]
fn titan_full_run_compact() {
    let output = pipeline::run(
        &PipelineSettings {
            figures: false,
            ..Default::default()
        },
        &mut |_| {},
    )
    .unwrap();
    // At least as many terms as the paper prints, 30 for ρ.
    for v in Variable::ALL {
        let n = variable(&output, v).terms.len();
        assert!(n >= v.paper_table().terms.len(), "{}: {n} terms", v.key());
    }
    assert_eq!(variable(&output, Variable::Rho).terms.len(), 30);
    // K* (the constant of K) within 1% of the paper's 1.25481164e-2 rad with the compact
    // orbit (0.06% measured).
    let c = &output.comparison;
    assert!(
        ((c.k_star_rad - COMPTIT.k_star_numerical_rad) / COMPTIT.k_star_numerical_rad).abs() < 1e-2,
        "K* = {}",
        c.k_star_rad
    );
    let measured = [c.t_u_years, c.t_v_years, c.t_w_years];
    for (i, name) in ["T_u", "T_v", "T_w"].iter().enumerate() {
        let paper = COMPTIT.periods_numerical_years[i];
        let rel = (measured[i] - paper) / paper;
        assert!(
            rel.abs() < 2e-3,
            "{name} = {} vs paper {paper} ({rel:+.2e})",
            measured[i]
        );
    }
}

#[test]
fn bad_settings_and_run_directories_are_structured_errors() {
    use naff_titan::pipeline::{EphemerisChoice, PipelineError};
    assert!(matches!(
        EphemerisChoice::parse("tass:"),
        Err(PipelineError::InvalidSetting {
            name: "ephemeris",
            ..
        })
    ));
    assert_eq!(
        EphemerisChoice::parse("tass:/data").unwrap(),
        EphemerisChoice::Tass("/data".into())
    );
    let bad = PipelineSettings {
        c_over_mr2: 1.5,
        ..Default::default()
    };
    let err = pipeline::run(&bad, &mut |_| {}).unwrap_err();
    assert!(err.to_string().contains("c_over_mr2 = 1.5"), "{err}");
    let empty = tempfile::tempdir().unwrap();
    let from = PipelineSettings {
        from_dir: Some(empty.path().to_path_buf()),
        figures: false,
        ..Default::default()
    };
    let err = pipeline::run(&from, &mut |_| {}).unwrap_err();
    assert!(matches!(err, PipelineError::Io { .. }), "{err}");
    assert!(err.to_string().contains("manifest.json"), "{err}");
}

#[test]
fn reusing_the_shortened_run_directory_gives_the_same_tables() {
    let (output, dir) = shortened();
    let again = pipeline::run(
        &PipelineSettings {
            from_dir: Some(dir.path().join("integration")),
            figures: false,
            ..Default::default()
        },
        &mut |_| {},
    )
    .unwrap();
    // The CSV round trip keeps 17 significant digits: identical decompositions.
    let c = (&output.comparison, &again.comparison);
    assert_eq!(c.0.t_u_years, c.1.t_u_years);
    assert_eq!(c.0.k_star_rad, c.1.k_star_rad);
    // A different C/MR² is refused: the samples were integrated with 0.31.
    let err = pipeline::run(
        &PipelineSettings {
            from_dir: Some(dir.path().join("integration")),
            c_over_mr2: 0.35,
            figures: false,
            ..Default::default()
        },
        &mut |_| {},
    )
    .unwrap_err();
    assert!(err.to_string().contains("another C/MR²"), "{err}");
}

/// Regression: a run too short to resolve a free mode used to report its period as NaN
/// (T_v and T_w over 60 years). It is now an error naming the mode.
#[test]
fn run_too_short_for_a_free_mode_is_an_error_not_a_nan_period() {
    use naff_titan::pipeline::PipelineError;
    let settings = PipelineSettings {
        run: RunSettings {
            span_years: 60.0,
            max_samples: 4096,
            ..Default::default()
        },
        figures: false,
        ..Default::default()
    };
    let err = pipeline::run(&settings, &mut |_| {}).unwrap_err();
    match &err {
        PipelineError::FreeModeNotMeasured {
            mode,
            analytical_period_years,
            span_years,
            ..
        } => {
            // φu (2.1 y) is resolved over 60 years; φv (167 y) is the first that is not.
            assert_eq!(*mode, "φv", "{err}");
            assert!((analytical_period_years - 167.366).abs() < 0.01, "{err}");
            assert!((span_years - 60.0).abs() < 1.0, "{err}");
        }
        other => panic!("expected FreeModeNotMeasured, got {other}"),
    }
}

/// The full theory: T_u, T_v, T_w within 0.2% of the paper's
/// numerical values (Table 17 [tab:comptit]) with `--ephemeris tass`. Measured: −0.103%, −0.153%,
/// −0.125% (T_w was −0.23% before the reliability test took the stable −φw member).
#[test]
#[ignore = "needs ../shared/data/tass17 (TASS1.7 series); full 9059.6-year run with tass, ~30 s in release on a loaded 2-core machine; run by name in .ci/run"]
fn titan_full_run_tass_periods_within_0_2_percent() {
    use naff_titan::pipeline::EphemerisChoice;
    let dir = crate::util::tass_dir();
    let output = pipeline::run(
        &PipelineSettings {
            ephemeris: EphemerisChoice::Tass(dir),
            figures: false,
            ..Default::default()
        },
        &mut |_| {},
    )
    .unwrap();
    let c = &output.comparison;
    let measured = [c.t_u_years, c.t_v_years, c.t_w_years];
    for (i, name) in ["T_u", "T_v", "T_w"].iter().enumerate() {
        let paper = COMPTIT.periods_numerical_years[i];
        let rel = (measured[i] - paper) / paper;
        assert!(
            rel.abs() < 2e-3,
            "{name} = {} vs paper {paper} ({rel:+.2e})",
            measured[i]
        );
    }
}
