//! `naff titan analytic`: the JSON layout, the table and its options, and bad parameter
//! files (Noyelles, Lemaître & Vienne 2008, Sect. 3).

use naff_titan::analytic::paper_tables;
use std::path::Path;

fn rel(a: f64, b: f64) -> f64 {
    (a - b) / b
}

fn crate_path(relative: &str) -> std::path::PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join(relative)
}

fn naff(args: &[&str]) -> std::process::Output {
    crate::util::naff_command()
        .args(args)
        .output()
        .expect("runs naff")
}
#[test]
fn cli_json_has_the_documented_layout() {
    let out = naff(&["titan", "analytic", "--format", "json"]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    let d0 = v["coefficients"]["d0_km"].as_f64().unwrap();
    assert!(paper_tables::TABLE_COEF[0].is_reproduced_by(d0));
    for key in [
        "n_star_rad_per_yr",
        "gamma1",
        "gamma2",
        "delta1",
        "delta2",
        "delta_s",
    ] {
        assert!(v["coefficients"][key].is_f64(), "{key}");
    }
    for key in ["K_star_rad", "P_star", "R_star"] {
        assert!(v["equilibrium"][key].is_f64(), "{key}");
    }
    let tu = v["periods_years"]["paper_formulas"]["u"].as_f64().unwrap();
    assert!(rel(tu, 2.0945079794).abs() < 1e-9);
    let tw_exact = v["periods_years"]["exact"]["w"].as_f64().unwrap();
    assert!(rel(tw_exact, 306.62399075).abs() > 5e-5);
    for route in ["paper_formulas", "exact"] {
        for m in ["u", "v", "w"] {
            let w = v["frequencies_rad_per_year"][route][m].as_f64().unwrap();
            let t = v["periods_years"][route][m].as_f64().unwrap();
            assert!(rel(w * t, std::f64::consts::TAU).abs() < 1e-15);
        }
    }
}
#[test]
fn cli_table_and_options() {
    let out = naff(&["titan", "analytic", "--c-mr2", "0.35"]);
    assert!(out.status.success());
    let text = String::from_utf8(out.stdout).unwrap();
    assert!(text.contains("Table 18 [tab:frekdr]"));
    assert!(text.contains("2.225839"), "prints the paper's 0.35 column");
    let path = crate_path("../naff-titan/fixtures/titan_2008.toml");
    let out = naff(&["titan", "analytic", "--params", path.to_str().unwrap()]);
    assert!(out.status.success());
    let text = String::from_utf8(out.stdout).unwrap();
    assert!(text.contains("Table 4 [tab:muga]") && text.contains("306.62399075"));
    let bad = naff(&["titan", "analytic", "--c-mr2", "-1"]);
    assert_eq!(bad.status.code(), Some(2));
    let missing = naff(&["titan", "analytic", "--params", "/nonexistent/params.toml"]);
    assert_eq!(missing.status.code(), Some(1));
    let stderr = String::from_utf8(missing.stderr).unwrap();
    assert!(stderr.contains("/nonexistent/params.toml"), "{stderr}");
}
#[test]
fn cli_rejects_a_bad_parameter_value_with_its_name() {
    let dir = tempfile::tempdir().unwrap();
    let file = dir.path().join("bad.toml");
    let text = std::fs::read_to_string(crate_path("../naff-titan/fixtures/titan_2008.toml"))
        .unwrap()
        .replace("eccentricity = 0.0289", "eccentricity = 1.5");
    std::fs::write(&file, text).unwrap();
    let out = naff(&["titan", "analytic", "--params", file.to_str().unwrap()]);
    assert_eq!(out.status.code(), Some(1));
    let stderr = String::from_utf8(out.stderr).unwrap();
    assert!(
        stderr.contains("eccentricity") && stderr.contains("1.5"),
        "{stderr}"
    );
}
