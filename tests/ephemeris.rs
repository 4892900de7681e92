//! TASS1.7, compact and circular ephemerides, and the fast stepper.

use std::path::PathBuf;

use naff::celestial::ephemeris::tass::TassTheory;
use naff::celestial::ephemeris::{
    compact, CircularEphemeris, Ephemeris, EphemerisError, EphemerisStepper, GridCursor,
    OrbitState, SeriesEphemeris,
};

fn tass_dir() -> Option<PathBuf> {
    let dir = PathBuf::from(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../shared/data/tass17"
    ));
    if dir.join("tass17_terms.csv").exists() {
        Some(dir)
    } else {
        println!(
            "note: {} not found, skipping the TASS1.7 check",
            dir.display()
        );
        None
    }
}

fn tass_titan() -> Option<SeriesEphemeris> {
    tass_dir().map(|d| TassTheory::load(d).unwrap().titan().unwrap())
}

fn norm(v: [f64; 3]) -> f64 {
    (v[0] * v[0] + v[1] * v[1] + v[2] * v[2]).sqrt()
}

fn diff(a: [f64; 3], b: [f64; 3]) -> f64 {
    norm([a[0] - b[0], a[1] - b[1], a[2] - b[2]])
}

#[test]
fn tass_reproduces_imcce_examp7_for_every_satellite() {
    let Some(dir) = tass_dir() else { return };
    let theory = TassTheory::load(&dir).unwrap();
    let text = std::fs::read_to_string(dir.join("tass17_examp7_reference.csv")).unwrap();
    let mut checked = 0;
    let mut worst: f64 = 0.0;
    for line in text.lines().skip(1).filter(|l| !l.trim().is_empty()) {
        let f: Vec<&str> = line.split(',').collect();
        let sat: u8 = f[0].parse().unwrap();
        let jd: f64 = f[2].parse().unwrap();
        let expected = [
            f[3].parse().unwrap(),
            f[4].parse().unwrap(),
            f[5].parse().unwrap(),
        ];
        let t = (jd - 2444240.0) / 365.25;
        let eph = theory.satellite(sat).unwrap();
        let r = theory.tass_to_ecliptic_j2000(eph.position_au(t, 0.0));
        let error = diff(r, expected);
        println!("EXAMP7 sat {sat} JD {jd}: |Δr| = {error:.2e} AU");
        assert!(error < 1e-12, "sat {sat} JD {jd}: error {error:e} AU");
        worst = worst.max(error);
        checked += 1;
    }
    println!("EXAMP7: {checked} positions, max error {worst:.2e} AU");
    assert_eq!(checked, 10);
}
