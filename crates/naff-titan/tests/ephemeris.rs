//! TASS1.7, compact and circular ephemerides, and the fast stepper.

use naff_titan::ephemeris::interpolated;
use naff_titan::ephemeris::tass::TassTheory;
use naff_titan::ephemeris::{
    compact, CircularEphemeris, Ephemeris, EphemerisError, EphemerisStepper, GridCursor,
    OrbitState, SeriesEphemeris,
};

fn tass_titan() -> SeriesEphemeris {
    TassTheory::load(crate::util::tass_dir())
        .unwrap()
        .titan()
        .unwrap()
}

/// Dekker's exact product, for building double-double grid times in tests.
fn two_product(a: f64, b: f64) -> (f64, f64) {
    let split = |x: f64| {
        let c = 134_217_729.0 * x;
        let hi = c - (c - x);
        (hi, x - hi)
    };
    let p = a * b;
    let ((ah, al), (bh, bl)) = (split(a), split(b));
    (p, ((ah * bh - p) + ah * bl + al * bh) + al * bl)
}

fn norm(v: [f64; 3]) -> f64 {
    (v[0] * v[0] + v[1] * v[1] + v[2] * v[2]).sqrt()
}

fn diff(a: [f64; 3], b: [f64; 3]) -> f64 {
    norm([a[0] - b[0], a[1] - b[1], a[2] - b[2]])
}

#[test]
#[ignore = "needs ../shared/data/tass17 (TASS1.7 series); 10 positions, under 1 s in release; run by name in .ci/run"]
fn tass_reproduces_imcce_examp7_for_every_satellite() {
    let dir = crate::util::tass_dir();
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
        let t = (jd - 2444240.0) / naff::identify::JULIAN_YEAR_DAYS;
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

/// Max over the run of |Δr|/|r| and |Δd|/d between `stepper` (on the grid `t0 + n·h`)
/// and exact-time direct evaluation, checking the first 64 points and then every
/// `check_every`-th.
fn max_error_against_direct(
    eph: &SeriesEphemeris,
    stepper: &mut dyn EphemerisStepper,
    (t0, h): (f64, f64),
    steps: i64,
    check_every: i64,
) -> (f64, f64) {
    let mut worst_position: f64 = 0.0;
    let mut worst_distance: f64 = 0.0;
    for n in 0..=steps {
        if n > 0 {
            stepper.advance();
        }
        assert_eq!(stepper.index(), n);
        if n < 64 || n % check_every == 0 || n == steps {
            let direct = eph.state_on_grid(t0, h, n);
            let r = direct.saturn_from_satellite_km;
            let e = diff(stepper.saturn_from_satellite_km(), r) / norm(r);
            worst_position = worst_position.max(e);
            let ed = (stepper.distance_km() - direct.distance_km).abs() / direct.distance_km;
            worst_distance = worst_distance.max(ed);
        }
    }
    (worst_position, worst_distance)
}

/// [`max_error_against_direct`] for the exact series stepper.
fn stepper_vs_direct(
    eph: &SeriesEphemeris,
    t0: f64,
    h: f64,
    steps: i64,
    check_every: i64,
) -> (f64, f64) {
    let mut stepper = eph.series_stepper(t0, h).unwrap();
    max_error_against_direct(eph, &mut stepper, (t0, h), steps, check_every)
}

#[test]
fn compact_stepper_matches_direct_evaluation_to_1e13() {
    let eph = compact::compact();
    let s = eph.series_stepper(-4500.0, 1.6e-4).unwrap();
    println!(
        "compact stepper: node {} steps, {} fast terms, degrees {:?}",
        s.node_steps(),
        s.fast_term_count(),
        s.polynomial_degrees()
    );
    for (t0, h) in [(-4500.0, 1.6e-4), (4559.0, -1.6e-4), (0.0, 1.6e-4)] {
        let (p, d) = stepper_vs_direct(&eph, t0, h, 40_000, 7);
        println!("compact stepper t0={t0} h={h}: max rel position {p:.2e}, distance {d:.2e}");
        assert!(p < 1e-13 && d < 1e-13, "{p:e} {d:e}");
    }
}

#[test]
#[ignore = "needs ../shared/data/tass17 (TASS1.7 series); 3 × 40 000 steps against direct evaluation, under 1 s in release; run by name in .ci/run"]
fn tass_stepper_matches_direct_evaluation_to_1e13() {
    let eph = tass_titan();
    let s = eph.series_stepper(-4500.0, 1.6e-4).unwrap();
    println!(
        "tass stepper: node {} steps, {} fast terms, degrees {:?}",
        s.node_steps(),
        s.fast_term_count(),
        s.polynomial_degrees()
    );
    for (t0, h) in [(-4500.0, 1.6e-4), (4559.0, -1.6e-4), (123.4, 1.6e-4)] {
        let (p, d) = stepper_vs_direct(&eph, t0, h, 40_000, 7);
        println!("tass stepper t0={t0} h={h}: max rel position {p:.2e}, distance {d:.2e}");
        assert!(p < 1e-13 && d < 1e-13, "{p:e} {d:e}");
    }
}

/// Not a test of numbers: a manual timing harness (`--ignored`, release) for profiling.
#[test]
#[ignore = "timing harness for profiling, run by hand"]
fn timing_harness_tass_stepper() {
    let eph = if std::env::var("NAFF_COMPACT").is_ok() {
        compact::compact()
    } else {
        tass_titan()
    };
    let steps: i64 = std::env::var("NAFF_STEPS")
        .ok()
        .and_then(|s| s.parse().ok())
        .unwrap_or(5_000_000);
    let options = naff_titan::ephemeris::StepperOptions {
        max_node_steps: std::env::var("NAFF_NODE")
            .ok()
            .and_then(|s| s.parse().ok())
            .unwrap_or(512),
        tolerance: std::env::var("NAFF_TOL")
            .ok()
            .and_then(|s| s.parse().ok())
            .unwrap_or(1e-16),
    };
    let mut s =
        naff_titan::ephemeris::SeriesStepper::with_options(&eph, -4500.0, 1.6e-4, options).unwrap();
    println!(
        "node {} degrees {:?}",
        s.node_steps(),
        s.polynomial_degrees()
    );
    let direct = std::env::var("NAFF_DIRECT").is_ok();
    let start = std::time::Instant::now();
    let mut acc = 0.0;
    for n in 0..steps {
        if direct {
            acc += eph.state_on_grid(-4500.0, 1.6e-4, n).distance_km;
        } else {
            s.advance();
            acc += s.distance_km();
        }
    }
    let ns = start.elapsed().as_secs_f64() / steps as f64 * 1e9;
    let what = if direct { "direct" } else { "stepper" };
    println!("tass {what}: {ns:.1} ns/step ({acc:.3e})");
}

#[test]
#[ignore = "needs ../shared/data/tass17 (TASS1.7 series); 24 000 direct evaluations of both, under 1 s in release; run by name in .ci/run"]
fn compact_against_tass_over_plus_minus_4500_years() {
    let tass = tass_titan();
    let compact = compact::compact();
    let mut max_km: f64 = 0.0;
    let mut max_rel: f64 = 0.0;
    let mut at = 0.0;
    let (mut max_dlambda, mut max_de, mut max_di, mut max_dnode): (f64, f64, f64, f64) =
        (0.0, 0.0, 0.0, 0.0);
    let n = 24_000;
    for i in 0..=n {
        // 0.375 yr spacing, incommensurate with Titan's 16-day period.
        let t = -4500.0 + 9000.0 * i as f64 / n as f64;
        let a = tass.state(t);
        let b = compact.state(t);
        let d = diff(a.saturn_from_satellite_km, b.saturn_from_satellite_km);
        if d > max_km {
            max_km = d;
            at = t;
        }
        max_rel = max_rel.max(d / a.distance_km);
        let wrap = |x: f64| {
            (x + std::f64::consts::PI).rem_euclid(std::f64::consts::TAU) - std::f64::consts::PI
        };
        max_dlambda = max_dlambda.max(wrap(a.mean_longitude_rad - b.mean_longitude_rad).abs());
        max_de = max_de.max((a.eccentricity - b.eccentricity).abs());
        max_di = max_di.max((a.inclination_rad - b.inclination_rad).abs());
        max_dnode = max_dnode.max(wrap(a.node_longitude_rad - b.node_longitude_rad).abs());
    }
    println!(
        "compact vs tass, ±4500 yr: max |Δr| = {max_km:.1} km (relative {max_rel:.2e}) at t = {at:.1} yr; \
         max |Δλ| = {max_dlambda:.2e} rad, |Δe| = {max_de:.2e}, |ΔI| = {max_di:.2e} rad, |ΔΩ| = {max_dnode:.2e} rad"
    );
    // The dropped terms (amplitudes < 1e-5, the short-period dn, the Δλ multipliers)
    // sum to a few 1e-4 in λ and z: the truncation must stay at that level.
    assert!(max_rel < 5e-4, "{max_rel:e}");
    assert!(max_di < 2e-4 && max_de < 3e-4, "{max_di:e} {max_de:e}");
}

#[test]
fn circular_orbit_is_circular_with_fixed_node_and_its_stepper_matches() {
    let c = CircularEphemeris::default();
    let s = c.state(123.0);
    assert!((s.inclination_rad - 2.0 * 5.6024e-3f64.asin()).abs() < 1e-15);
    assert_eq!(s.node_rate_rad_per_year, 0.0);
    assert!((s.distance_km - c.radius_km).abs() < 1e-9 * c.radius_km);
    assert!((norm(s.saturn_from_satellite_km) - c.radius_km).abs() < 1e-9);
    assert!((c.radius_km - 1.22194e6).abs() < 50.0, "{}", c.radius_km);
    // Stepper against exact-time direct evaluation, across 40 re-anchorings.
    let (t0, h) = (-4500.0, 1.6e-4);
    let mut st = c.stepper(t0, h).unwrap();
    let mut worst: f64 = 0.0;
    for n in 1..=40_000i64 {
        st.advance();
        if n % 7 == 0 {
            // Exact grid time as a double-double (t0 + n·h is exact here: h·n is
            // represented to ~1e-20 yr by the pair).
            let (p, e) = two_product(n as f64, h);
            let d = c.state_split(t0 + p, e + ((t0 - (t0 + p)) + p));
            let e = diff(st.saturn_from_satellite_km(), d.saturn_from_satellite_km) / c.radius_km;
            worst = worst.max(e);
        }
    }
    println!("circular stepper vs direct: max relative {worst:.2e}");
    assert!(worst < 1e-13, "{worst:e}");
}

#[test]
fn grid_cursor_advances_on_grid_and_evaluates_off_grid_directly() {
    let eph = compact::compact();
    let (t0, h) = (-4500.0, 1.6e-4);
    let mut cursor = GridCursor::new(&eph, t0, h).unwrap();
    for n in 1..=2000i64 {
        let t = t0 + n as f64 * h;
        // PECE: two calls at each new grid time.
        let (v1, d1) = cursor.at(t);
        let (v2, d2) = cursor.at(t);
        assert_eq!((v1, d1), (v2, d2));
        assert_eq!(cursor.stepper().index(), n);
        if n % 500 == 0 {
            let direct = eph.state_on_grid(t0, h, n);
            assert!(diff(v1, direct.saturn_from_satellite_km) / d1 < 1e-13);
        }
    }
    // Off-grid (the starter's sub-steps): direct evaluation, the stepper is untouched.
    let t_off = t0 + 10.5 * h;
    let (v, _) = cursor.at(t_off);
    let direct = eph.state(t_off);
    assert!(diff(v, direct.saturn_from_satellite_km) < 1e-6);
    assert_eq!(cursor.stepper().index(), 2000);
    assert_eq!(cursor.direct_evaluations(), 1);
    // A jump backward seeks.
    let (v, _) = cursor.at(t0 + 3.0 * h);
    assert_eq!(cursor.stepper().index(), 3);
    let direct = eph.state_on_grid(t0, h, 3);
    assert!(diff(v, direct.saturn_from_satellite_km) / direct.distance_km < 1e-13);
    // The full state at an output time has the rates.
    let st: OrbitState = cursor.state_at(t0 + 3.0 * h);
    assert!(
        (st.mean_longitude_rate_rad_per_year - direct.mean_longitude_rate_rad_per_year).abs()
            < 1e-9
    );
}

#[test]
fn compact_stepper_orbit_state_matches_direct_elements_and_rates() {
    check_stepper_orbit_state(&compact::compact());
}

#[test]
#[ignore = "needs ../shared/data/tass17 (TASS1.7 series); 1234 steps, under 1 s in release; run by name in .ci/run"]
fn tass_stepper_orbit_state_matches_direct_elements_and_rates() {
    check_stepper_orbit_state(&tass_titan());
}

/// The stepper's full orbit state (elements and rates) against direct evaluation.
fn check_stepper_orbit_state(eph: &SeriesEphemeris) {
    let (t0, h) = (-4500.0, 1.6e-4);
    let mut st = eph.series_stepper(t0, h).unwrap();
    for _ in 0..1234 {
        st.advance();
    }
    let a = st.orbit_state();
    let b = eph.state_on_grid(t0, h, 1234);
    let pairs = [
        (
            a.mean_longitude_rate_rad_per_year,
            b.mean_longitude_rate_rad_per_year,
            1e-10,
        ),
        (a.node_rate_rad_per_year, b.node_rate_rad_per_year, 1e-10),
        (
            a.pericentre_rate_rad_per_year,
            b.pericentre_rate_rad_per_year,
            1e-9,
        ),
        (
            a.inclination_rate_rad_per_year,
            b.inclination_rate_rad_per_year,
            1e-12,
        ),
        (a.eccentricity, b.eccentricity, 1e-15),
        (a.inclination_rad, b.inclination_rad, 1e-15),
        (a.node_longitude_rad, b.node_longitude_rad, 1e-13),
        (
            a.pericentre_longitude_rad,
            b.pericentre_longitude_rad,
            1e-12,
        ),
        (a.semi_major_axis_km, b.semi_major_axis_km, 1e-8),
    ];
    for (i, (x, y, tol)) in pairs.iter().enumerate() {
        assert!((x - y).abs() < *tol, "field {i}: {x} vs {y}");
    }
    // λ itself: unreduced values agree to their f64 resolution at t ≈ −4500 yr.
    assert!((a.mean_longitude_rad - b.mean_longitude_rad).abs() < 1e-9);
}

#[test]
fn missing_tass_files_are_one_line_typed_errors() {
    let dir = tempfile::tempdir().unwrap();
    let err = TassTheory::load(dir.path()).unwrap_err();
    assert!(matches!(err, EphemerisError::Io { .. }), "{err:?}");
    let msg = err.to_string();
    assert!(
        !msg.contains('\n') && msg.contains("tass17_constants.csv"),
        "{msg}"
    );
}

#[test]
#[ignore = "needs ../shared/data/tass17 (TASS1.7 series); copies and corrupts the CSV files, under 1 s in release; run by name in .ci/run"]
fn partial_or_malformed_tass_files_are_one_line_typed_errors() {
    let dir = tempfile::tempdir().unwrap();
    let src = crate::util::tass_dir();
    for f in [
        "tass17_constants.csv",
        "tass17_satellites.csv",
        "tass17_terms.csv",
    ] {
        std::fs::copy(src.join(f), dir.path().join(f)).unwrap();
    }
    // Loads without the Hyperion file; only Hyperion then fails.
    let theory = TassTheory::load(dir.path()).unwrap();
    assert!(theory.titan().is_ok());
    assert!(matches!(
        theory.satellite(7),
        Err(EphemerisError::Io { .. })
    ));
    assert!(matches!(
        theory.satellite(9),
        Err(EphemerisError::UnknownSatellite { satellite: 9 })
    ));

    let terms = std::fs::read_to_string(src.join("tass17_terms.csv")).unwrap();
    let mut lines: Vec<String> = terms.lines().map(String::from).collect();
    lines[5] = lines[5].replacen("0.", "0.x", 1);
    std::fs::write(dir.path().join("tass17_terms.csv"), lines.join("\n")).unwrap();
    let err = TassTheory::load(dir.path()).unwrap_err();
    match &err {
        EphemerisError::BadValue { row, .. } => assert_eq!(*row, 6),
        other => panic!("{other:?}"),
    }
    println!("malformed: {err}");
    assert!(!err.to_string().contains('\n'));

    let header_only = "sat,name,elem\n";
    std::fs::write(dir.path().join("tass17_terms.csv"), header_only).unwrap();
    assert!(matches!(
        TassTheory::load(dir.path()),
        Err(EphemerisError::MissingColumn { .. })
    ));
}

#[test]
fn invalid_grids_are_rejected() {
    let eph = compact::compact();
    assert!(matches!(
        eph.stepper(0.0, 0.0),
        Err(EphemerisError::InvalidGrid { .. })
    ));
    assert!(matches!(
        eph.stepper(f64::NAN, 1e-4),
        Err(EphemerisError::InvalidGrid { .. })
    ));
}

/// The intended use inside an ODE right-hand side: an `OdeSystem` holding a
/// `GridCursor`; the ABM's two evaluations per step hit the same grid time.
struct DrivenByOrbit<'a> {
    cursor: GridCursor<'a>,
    a_km: f64,
}

impl naff_titan::ode::OdeSystem for DrivenByOrbit<'_> {
    fn dimension(&self) -> usize {
        2
    }
    fn derivatives(&mut self, t: f64, y: &[f64], dydt: &mut [f64]) {
        let (v, d) = self.cursor.at(t);
        // A forced oscillator driven by Saturn's direction and distance.
        dydt[0] = y[1];
        dydt[1] = -y[0] + v[0] / d + (d / self.a_km - 1.0);
    }
}

/// The same system evaluated directly at every call.
struct DrivenDirect<'a> {
    eph: &'a dyn Ephemeris,
    a_km: f64,
}

impl naff_titan::ode::OdeSystem for DrivenDirect<'_> {
    fn dimension(&self) -> usize {
        2
    }
    fn derivatives(&mut self, t: f64, y: &[f64], dydt: &mut [f64]) {
        let s = self.eph.state(t);
        let (v, d) = (s.saturn_from_satellite_km, s.distance_km);
        dydt[0] = y[1];
        dydt[1] = -y[0] + v[0] / d + (d / self.a_km - 1.0);
    }
}

#[test]
fn compact_abm_with_grid_cursor_matches_abm_with_direct_evaluation() {
    check_abm_with_grid_cursor(&compact::compact());
}

#[test]
#[ignore = "needs ../shared/data/tass17 (TASS1.7 series); 3000 ABM steps with direct evaluation, under 1 s in release; run by name in .ci/run"]
fn tass_abm_with_grid_cursor_matches_abm_with_direct_evaluation() {
    check_abm_with_grid_cursor(&tass_titan());
}

/// The ABM driven through a `GridCursor` against the same ABM evaluating `eph`
/// directly at every call.
fn check_abm_with_grid_cursor(eph: &SeriesEphemeris) {
    use naff_titan::ode::{Abm, AbmOptions};
    let (t0, h) = (-4500.0, 1.6e-4);
    let a_km = eph.reference_semi_major_axis_km();
    let fast = DrivenByOrbit {
        cursor: GridCursor::new(eph, t0, h).unwrap(),
        a_km,
    };
    let slow = DrivenDirect { eph, a_km };
    let mut abm_fast = Abm::new(fast, t0, &[0.1, 0.0], h, AbmOptions::default()).unwrap();
    let mut abm_slow = Abm::new(slow, t0, &[0.1, 0.0], h, AbmOptions::default()).unwrap();
    abm_fast.step_n(3000);
    abm_slow.step_n(3000);
    let (a, b) = (abm_fast.state(), abm_slow.state());
    let e = (a[0] - b[0]).abs().max((a[1] - b[1]).abs());
    println!(
        "ABM with cursor vs direct after 3009 steps: {e:.2e} (direct calls by the starter: {})",
        abm_fast.system().cursor.direct_evaluations()
    );
    // Direct evaluation rounds t to f64 (±1e-12 yr at 4500 yr, i.e. 1e-10 rad in λ), so
    // agreement is at that level, not at the stepper's 1e-15.
    assert!(e < 1e-11, "{e:e}");
    assert_eq!(abm_fast.system().cursor.stepper().index(), 3009);
}

#[test]
#[ignore = "needs ../shared/data/tass17 (TASS1.7 series); 10^6 steps, checked against direct evaluation every 99 991, under 1 s in release; run by name in .ci/run"]
fn tass_stepper_stays_exact_over_a_million_steps() {
    let eph = tass_titan();
    let (p, d) = stepper_vs_direct(&eph, -4500.0, 1.6e-4, 1_000_000, 99_991);
    println!(
        "tass stepper, 10^6 steps (1953 re-anchorings): max rel position {p:.2e}, distance {d:.2e}"
    );
    assert!(p < 1e-13 && d < 1e-13, "{p:e} {d:e}");
}

#[test]
fn ephemerides_are_built_from_their_command_line_names() {
    use naff_titan::ephemeris::from_spec;
    assert_eq!(from_spec("compact").unwrap().name(), "compact");
    assert_eq!(from_spec("circular").unwrap().name(), "circular");
    assert!(matches!(
        from_spec("tass:"),
        Err(EphemerisError::UnknownSpec { .. })
    ));
    assert!(matches!(
        from_spec("jpl"),
        Err(EphemerisError::UnknownSpec { .. })
    ));
    assert!(matches!(
        from_spec("tass:/nonexistent/dir"),
        Err(EphemerisError::Io { .. })
    ));
}

#[test]
#[ignore = "needs ../shared/data/tass17 (TASS1.7 series); loads the series, under 1 s in release; run by name in .ci/run"]
fn tass_ephemeris_is_built_from_its_command_line_name() {
    let e =
        naff_titan::ephemeris::from_spec(&format!("tass:{}", crate::util::tass_dir().display()))
            .unwrap();
    assert_eq!(e.name(), "tass");
}

/// [`max_error_against_direct`] for the interpolated stepper of stride `stride`.
fn interpolated_vs_direct(
    eph: &SeriesEphemeris,
    t0: f64,
    h: f64,
    stride: i64,
    steps: i64,
    check_every: i64,
) -> (f64, f64) {
    let mut stepper = eph.interpolated_stepper(t0, h, stride).unwrap();
    max_error_against_direct(eph, &mut stepper, (t0, h), steps, check_every)
}

/// The stride rule: the chosen stride keeps the interpolated stepper within 1e-13 of
/// direct evaluation, and the next stride up, which the rule rejects, is measurably worse
/// and within its own error estimate (so the estimate is an upper bound where it matters).
fn check_interpolation(eph: &SeriesEphemeris, expected_stride: i64) {
    let spectrum = eph.position_spectrum();
    let h = 1.6e-4;
    let stride = interpolated::stride_for(&spectrum, h);
    assert_eq!(stride, expected_stride, "{}", eph.name());
    for (t0, h) in [(-4500.0, h), (4559.0, -h), (123.4, h)] {
        let (p, d) = interpolated_vs_direct(eph, t0, h, stride, 40_000, 7);
        println!(
            "{} interpolated, stride {stride}, t0={t0}: position {p:.2e}, distance {d:.2e} \
             (estimate {:.1e})",
            eph.name(),
            interpolated::error_estimate(&spectrum, h, stride)
        );
        assert!(p < 1e-13 && d < 1e-13, "{p:e} {d:e}");
    }
    let coarser = 2 * stride;
    let estimate = interpolated::error_estimate(&spectrum, h, coarser);
    let (p, _) = interpolated_vs_direct(eph, -4500.0, h, coarser, 20_000, 13);
    println!(
        "{} stride {coarser}: position {p:.2e}, estimate {estimate:.1e}",
        eph.name()
    );
    assert!(
        estimate > interpolated::TOLERANCE && p <= estimate,
        "{p:e} {estimate:e}"
    );
}

#[test]
fn interpolated_compact_stepper_matches_direct_evaluation_to_1e13() {
    check_interpolation(&compact::compact(), 4);
}

#[test]
#[ignore = "needs ../shared/data/tass17 (TASS1.7 series); 3 × 40 000 interpolated steps against direct evaluation, under 1 s in release; run by name in .ci/run"]
fn interpolated_tass_stepper_matches_direct_evaluation_to_1e13() {
    let eph = tass_titan();
    check_interpolation(&eph, 4);
}

/// The angles that samples use: at nodes they come from the coarse stepper, between
/// nodes from direct evaluation; both agree with direct evaluation.
#[test]
fn interpolated_stepper_angles_match_direct_evaluation() {
    let eph = compact::compact();
    let (t0, h) = (-4500.0, 1.6e-4);
    let mut stepper = eph.interpolated_stepper(t0, h, 4).unwrap();
    let mut worst: f64 = 0.0;
    for n in 1..=5000 {
        stepper.advance();
        if n % 848 == 0 || n % 7 == 0 {
            let direct = eph.state_on_grid(t0, h, n);
            let a = stepper.angles();
            // λ is unreduced (~−6.5e5 rad here): compare relative to its size.
            let dl = (a.mean_longitude_rad - direct.mean_longitude_rad).abs()
                / direct.mean_longitude_rad.abs();
            let dn = (a.node_longitude_rad - direct.node_longitude_rad).abs();
            let di = (a.inclination_rad - direct.inclination_rad).abs();
            worst = worst.max(dl).max(dn).max(di);
        }
    }
    println!("interpolated stepper angles: worst difference {worst:.2e}");
    assert!(worst < 1e-13, "{worst:e}");
}
