//! The rotation model of Noyelles, Lemaître & Vienne (2008), Sect. 2 and 4.1: Hamilton's
//! equations against finite differences of H, the body-frame direction against the
//! literal product of eq. (26) [equ:passage], the Jacobi integral on a circular orbit, the
//! free-libration frequencies of the non-averaged problem, and short runs.

use naff_titan::constants::{HamiltonianCoefficients, SatelliteParameters};
use naff_titan::ephemeris::{CircularEphemeris, Ephemeris, OrbitState};
use naff_titan::rotation::run::{self, Column, ObliquityFormula, RunSettings};
use naff_titan::rotation::scalar::Dual6;
use naff_titan::rotation::*;
use std::f64::consts::PI;

fn coefficients() -> HamiltonianCoefficients {
    HamiltonianCoefficients::new(&SatelliteParameters::titan_2008()).unwrap()
}

fn model(variants: ModelVariants) -> RotationModel {
    RotationModel::new(coefficients(), variants)
}

/// A deterministic xorshift generator for the random states.
struct Rng(u64);
impl Rng {
    fn uniform(&mut self, lo: f64, hi: f64) -> f64 {
        self.0 ^= self.0 << 13;
        self.0 ^= self.0 >> 7;
        self.0 ^= self.0 << 17;
        lo + (hi - lo) * ((self.0 >> 11) as f64 / (1u64 << 53) as f64)
    }
}

/// A random state with K in [0.005, 0.5] rad and J up to ~0.2 rad.
fn random_state(rng: &mut Rng) -> (f64, [f64; 6]) {
    let t = rng.uniform(-4500.0, 4500.0);
    let big_p = rng.uniform(0.9, 1.1);
    let k = rng.uniform(0.005, 0.5);
    (
        t,
        [
            rng.uniform(-PI, PI),
            big_p,
            rng.uniform(-PI, PI),
            big_p * (1.0 - k.cos()),
            rng.uniform(-0.1, 0.1),
            rng.uniform(-0.1, 0.1),
        ],
    )
}

fn random_forcing(rng: &mut Rng) -> Forcing {
    let z = rng.uniform(-1.0, 1.0);
    let lon = rng.uniform(-PI, PI);
    let rho = (1.0 - z * z).sqrt();
    Forcing {
        direction: [rho * lon.cos(), rho * lon.sin(), z],
        distance_factor: rng.uniform(0.9, 1.1),
    }
}

/// Hamilton's equations from the gradient of H: (∂H/∂P − n, −∂H/∂p, ∂H/∂R, −∂H/∂r,
/// ∂H/∂η, −∂H/∂ξ).
fn equations_from_gradient(grad: [f64; 6], n: f64) -> [f64; 6] {
    [grad[1] - n, -grad[0], grad[3], -grad[2], grad[5], -grad[4]]
}

/// The hand-derived equations agree with a 4th-order central finite difference of H at
/// random states, for both free-rotation forms and both distance factors.
#[test]
fn equations_match_finite_differences_of_h() {
    let mut rng = Rng(0x9e3779b97f4a7c15);
    for variants in [
        ModelVariants::default(),
        ModelVariants {
            free_rotation: FreeRotation::PrintedTandomod,
            distance_factor: DistanceFactor::PrintedVsnC,
        },
    ] {
        let m = model(variants);
        for _ in 0..200 {
            let (t, y) = random_state(&mut rng);
            let forcing = random_forcing(&mut rng);
            let analytic = m.vector_field(t, &y, &forcing);
            let mut grad = [0.0; 6];
            for (j, g) in grad.iter_mut().enumerate() {
                // Steps scaled to each variable (R can be 1e-5).
                let h = if j == 3 { 1e-3 * y[3] } else { 1e-4 };
                let at = |dx: f64| {
                    let mut z = y;
                    z[j] += dx;
                    m.hamiltonian(t, &z, &forcing)
                };
                *g = (8.0 * (at(h) - at(-h)) - (at(2.0 * h) - at(-2.0 * h))) / (12.0 * h);
            }
            let fd = equations_from_gradient(grad, m.n_rad_per_year());
            for i in 0..6 {
                // Round-off of H (~72) over the step dominates: ~1e-12/h.
                let h = if i == 2 { 1e-3 * y[3] } else { 1e-4 };
                let tolerance = 1e-7 * analytic[i].abs() + 2e-12 / h;
                assert!(
                    (fd[i] - analytic[i]).abs() <= tolerance,
                    "{variants:?} component {i}: analytic {:e}, finite difference {:e} at t={t}, y={y:?}",
                    analytic[i],
                    fd[i]
                );
            }
        }
    }
}

/// The same equations agree with the forward-mode AD gradient of H to round-off.
#[test]
fn equations_match_ad_gradient_of_h() {
    let mut rng = Rng(12345);
    let m = model(ModelVariants::default());
    for _ in 0..200 {
        let (t, y) = random_state(&mut rng);
        let forcing = random_forcing(&mut rng);
        let seeded: [Dual6; 6] = std::array::from_fn(|j| Dual6::variable(y[j], j));
        let h = m.hamiltonian(t, &seeded, &forcing);
        let ad = equations_from_gradient(h.d, m.n_rad_per_year());
        let analytic = m.vector_field(t, &y, &forcing);
        for i in 0..6 {
            let scale = if i == 0 { 144.0 } else { 1e-2 };
            assert!(
                (ad[i] - analytic[i]).abs() <= 1e-13 * scale,
                "component {i}: analytic {:e}, AD {:e}",
                analytic[i],
                ad[i]
            );
        }
    }
}

/// The fused form of the equations (the run's hot loop on FMA hardware) is the same
/// function: against the AD gradient of H, as tight as the unfused form, at random states
/// and for both free-rotation variants. `f64::mul_add` is exact-by-definition on every
/// target, so this holds with or without FMA hardware.
#[test]
fn fused_equations_match_ad_gradient_of_h() {
    let mut rng = Rng(777);
    for free_rotation in [FreeRotation::Derived, FreeRotation::PrintedTandomod] {
        let m = model(ModelVariants {
            free_rotation,
            ..Default::default()
        });
        let mut worst: f64 = 0.0;
        for _ in 0..200 {
            let (t, y) = random_state(&mut rng);
            let forcing = random_forcing(&mut rng);
            let seeded: [Dual6; 6] = std::array::from_fn(|j| Dual6::variable(y[j], j));
            let h = m.hamiltonian(t, &seeded, &forcing);
            let ad = equations_from_gradient(h.d, m.n_rad_per_year());
            let angles = m.angles(t, &y);
            let fused = m.vector_field_with_angles_fused(&y, &forcing, angles);
            let plain = m.vector_field_with_angles(&y, &forcing, angles);
            for i in 0..6 {
                let scale = if i == 0 {
                    144.0
                } else {
                    1e-2f64.max(ad[i].abs())
                };
                assert!(
                    (ad[i] - fused[i]).abs() <= 1e-13 * scale,
                    "component {i}: fused {:e}, AD {:e}",
                    fused[i],
                    ad[i]
                );
                worst = worst.max((fused[i] - plain[i]).abs() / scale);
            }
        }
        println!("{free_rotation:?}: fused − plain ≤ {worst:.1e} (scaled)");
        assert!(
            worst > 0.0,
            "the fused form should round differently somewhere"
        );
    }
}

fn r1(phi: f64) -> [[f64; 3]; 3] {
    let (s, c) = phi.sin_cos();
    [[1.0, 0.0, 0.0], [0.0, c, -s], [0.0, s, c]]
}
fn r3(phi: f64) -> [[f64; 3]; 3] {
    let (s, c) = phi.sin_cos();
    [[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]]
}
fn apply(m: [[f64; 3]; 3], v: [f64; 3]) -> [f64; 3] {
    std::array::from_fn(|i| m[i][0] * v[0] + m[i][1] * v[1] + m[i][2] * v[2])
}

/// Saturn's body-frame direction equals the literal five rotations of eq. (26) [equ:passage]
/// with the Andoyer angles recovered from the state (l = −q, h = −r, g = p − l − h).
#[test]
fn body_direction_matches_literal_passage() {
    let mut rng = Rng(777);
    let m = model(ModelVariants::default());
    for _ in 0..100 {
        let (t, y) = random_state(&mut rng);
        let u = random_forcing(&mut rng).direction;
        let p = y[0] + m.n_rad_per_year() * t;
        let q = y[4].atan2(y[5]);
        let (l, h) = (-q, -y[2]);
        let g = p - l - h;
        let cos_j = 1.0 - (y[4] * y[4] + y[5] * y[5]) / (2.0 * y[1]);
        let cos_k = 1.0 - y[3] / y[1];
        let mut v = apply(r3(-h), u);
        v = apply(r1(-cos_k.acos()), v);
        v = apply(r3(-g), v);
        v = apply(r1(-cos_j.acos()), v);
        v = apply(r3(-l), v);
        let b = m.body_direction(t, &y, u);
        for i in 0..3 {
            assert!((b[i] - v[i]).abs() < 1e-9, "{i}: {} vs {}", b[i], v[i]);
        }
    }
    // At J = 0 exactly the equations stay finite (no singularity in ξq, ηq).
    let f = Forcing {
        direction: [0.6, 0.0, 0.8],
        distance_factor: 1.0,
    };
    let dy = m.vector_field(0.0, &[0.1, 1.0, 0.2, 6e-5, 0.0, 0.0], &f);
    assert!(dy.iter().all(|x| x.is_finite()), "{dy:?}");
}

/// The `circular` ephemeris at the radius d0, so that (d0/d)³ = 1 as in the analytical
/// theory (its default radius is the compact semi-major axis, 3.3e-4 below d0).
fn circular() -> CircularEphemeris {
    CircularEphemeris {
        radius_km: coefficients().d0_km,
        ..Default::default()
    }
}

fn cassini_guess(m: &RotationModel, orbit: &OrbitState, t: f64) -> [f64; 6] {
    [
        orbit.mean_longitude_rad - PI - m.n_rad_per_year() * t,
        1.0,
        -orbit.node_longitude_rad,
        1.0 - orbit.inclination_rad.cos(),
        0.0,
        0.0,
    ]
}

/// Free librations of the paper's averaged theory, Table 6 [tab:frek]: ω_u, ω_v, ω_w (rad/yr).
const AVERAGED_FREQUENCIES: [f64; 3] = [2.999_838_324_4, 3.754_149_215_7e-2, 2.049_149_935_0e-2];

/// On the circular orbit with a fixed node, the Cassini state σ = ρ = 0, P = 1, K = I,
/// J = 0 is an exact periodic orbit of the full problem (the body turns uniformly about
/// the orbit normal with f1 towards Saturn, and the torque vanishes), and the Floquet
/// frequencies about it converge with the RK4 step and sit a few 1e-4 from the averaged
/// theory.
#[test]
fn floquet_frequencies_of_the_non_averaged_problem() {
    let m = model(ModelVariants::default());
    let eph = circular();
    let t0 = -4500.0;
    let mut sys = RotationSystem::new(m, DirectOrbit::new(&eph));
    let guess = cassini_guess(&m, &eph.state(t0), t0);
    let run = |sys: &mut RotationSystem<DirectOrbit>, steps| {
        free_libration_frequencies(
            sys,
            t0,
            guess,
            &FloquetOptions {
                steps_per_period: steps,
                ..Default::default()
            },
        )
        .unwrap()
    };
    let coarse = run(&mut sys, 1024);
    let fine = run(&mut sys, 4096);
    for (i, (found, guessed)) in fine.periodic_state.iter().zip(guess).enumerate() {
        assert!((found - guessed).abs() < 1e-14, "component {i}");
    }
    assert!(fine.max_multiplier_modulus_defect < 1e-12);
    let f = [
        fine.u_rad_per_year,
        fine.v_rad_per_year,
        fine.w_rad_per_year,
    ];
    let c = [
        coarse.u_rad_per_year,
        coarse.v_rad_per_year,
        coarse.w_rad_per_year,
    ];
    for i in 0..3 {
        assert!(
            ((f[i] - c[i]) / f[i]).abs() < 1e-10,
            "mode {i}: {} vs {}",
            f[i],
            c[i]
        );
        let relative = (f[i] - AVERAGED_FREQUENCIES[i]) / AVERAGED_FREQUENCIES[i];
        // Measured: −4.6e-5 (u), −1.3e-4 (v), −2.5e-4 (w).
        assert!(
            relative.abs() < 5e-4,
            "mode {i}: {} vs averaged {}",
            f[i],
            AVERAGED_FREQUENCIES[i]
        );
    }
}

fn jacobi_variation(
    m: &RotationModel,
    eph: &CircularEphemeris,
    s: &run::SampleSeries,
) -> (f64, f64) {
    let (mut c0, mut h0) = (None, None);
    let (mut max_c, mut max_h) = (0.0f64, 0.0f64);
    for row in &s.samples {
        let t = row[0];
        let state = RotationState {
            p_rad: row[3],
            big_p: row[1],
            r_rad: row[4],
            big_r: row[2],
            xi_q: row[5],
            eta_q: row[6],
        };
        let y = m.to_vector(t, &state);
        let orbit = eph.state(t);
        let c = m.jacobi_integral(t, &y, &orbit);
        let h_minus_np = m.hamiltonian(t, &y, &m.forcing(&orbit)) - m.n_rad_per_year() * y[1];
        let c0 = *c0.get_or_insert(c);
        let h0 = *h0.get_or_insert(h_minus_np);
        max_c = max_c.max(((c - c0) / c0).abs());
        max_h = max_h.max(((h_minus_np - h0) / h0).abs());
    }
    (max_c, max_h)
}

/// The Jacobi integral H − ν P (cos K cos I + sin K sin I cos ρ) is conserved by the
/// ABM run on the circular orbit to round-off over 5 years (56 orbits... 31250 steps),
/// while H − nP is not.
#[test]
fn jacobi_integral_is_conserved_on_the_circular_orbit() {
    let m = model(ModelVariants::default());
    let eph = circular();
    let settings = RunSettings {
        span_years: 5.0,
        decimations: vec![16],
        ..Default::default()
    };
    let out = run::integrate(m, DirectOrbit::new(&eph), &settings, &mut |_| {}).unwrap();
    let (jacobi, h_minus_np) = jacobi_variation(&m, &eph, out.series(16).unwrap());
    // Measured: 1.0e-15 and 1.3e-13.
    assert!(jacobi < 1e-14, "Jacobi integral varies by {jacobi:e}");
    assert!(
        h_minus_np > 20.0 * jacobi,
        "H − nP varies by {h_minus_np:e} only"
    );
}

/// The frequency of the term of `decomposition` nearest to `target` (in |ν|).
fn nearest_frequency(decomposition: &naff::Decomposition, target: f64) -> f64 {
    decomposition
        .terms
        .iter()
        .map(|t| t.frequency)
        .min_by(|a, b| {
            (a.abs() - target)
                .abs()
                .total_cmp(&(b.abs() - target).abs())
        })
        .unwrap()
        .abs()
}

/// The full 9059.6-year run on the circular orbit: the Jacobi integral stays constant to
/// 1e-12 relative, and NAFF on σ, ρ and ηq + iξq (every 864th step) finds the Floquet
/// frequencies of the non-averaged problem to 3e-5 relative.
#[test]
#[ignore = "the full 9059.6-year run, 56.6 million steps (~10 s here, more on a loaded machine)"]
fn full_span_on_the_circular_orbit() {
    let m = model(ModelVariants::default());
    let eph = circular();
    let settings = RunSettings::default();
    let source = GridOrbit::new(&eph, settings.start_years, settings.step_years).unwrap();
    let out = run::integrate(m, source, &settings, &mut |_| {}).unwrap();
    let s = out.series(864).unwrap();
    let (jacobi, h_minus_np) = jacobi_variation(&m, &eph, s);
    println!(
        "full span: Jacobi {jacobi:e}, H − nP {h_minus_np:e}, {} steps in {:.1} s ({:.0} ns/step)",
        out.steps,
        out.elapsed_seconds,
        out.elapsed_seconds * 1e9 / out.steps as f64
    );
    assert!(jacobi < 1e-12, "Jacobi integral varies by {jacobi:e}");

    let mut sys = RotationSystem::new(m, DirectOrbit::new(&eph));
    let t0 = settings.start_years;
    let floquet = free_libration_frequencies(
        &mut sys,
        t0,
        cassini_guess(&m, &eph.state(t0), t0),
        &FloquetOptions::default(),
    )
    .unwrap();
    let linear = [
        floquet.u_rad_per_year,
        floquet.v_rad_per_year,
        floquet.w_rad_per_year,
    ];
    let engine = naff::Naff::builder()
        .max_terms(10)
        .build(s.samples.len())
        .unwrap();
    let sigma = s.real_series(Column::Sigma).unwrap();
    let rho = s.real_series(Column::Rho).unwrap();
    let wobble = s.wobble_series().unwrap();
    let found = [
        nearest_frequency(&engine.decompose(&sigma).unwrap(), linear[0]),
        nearest_frequency(&engine.decompose(&rho).unwrap(), linear[1]),
        nearest_frequency(&engine.decompose(&wobble).unwrap(), linear[2]),
    ];
    let analytic = naff_titan::analytic::AnalyticTheory::new(&SatelliteParameters::titan_2008())
        .unwrap()
        .exact
        .frequencies_rad_per_year
        .to_array();
    for (i, name) in ["u", "v", "w"].iter().enumerate() {
        println!(
            "ω_{name}: averaged {:.10} | Floquet {:.10} | NAFF {:.10} rad/yr; NAFF/Floquet − 1 = {:+.2e}, Floquet/averaged − 1 = {:+.2e}",
            analytic[i],
            linear[i],
            found[i],
            found[i] / linear[i] - 1.0,
            linear[i] / analytic[i] - 1.0
        );
    }
    for i in 0..3 {
        assert!(
            ((found[i] - linear[i]) / linear[i]).abs() < 3e-5,
            "mode {i}"
        );
    }
}

/// Table 8 [tab:condini1] ("Initial conditions") with K0 from eq. (38) [equ:hs] and from the printed eq. (55) [equ:kzero].
#[test]
fn initial_conditions_follow_the_table() {
    let c = coefficients();
    let mut orbit = circular().state(-4500.0);
    let ic = run::initial_conditions(&c, &orbit, &Default::default());
    let i6 = orbit.inclination_rad;
    assert_eq!(ic.k0_rad, i6); // Ω̇ = 0: K0 = I
    assert_eq!(ic.state.big_p, 1.0 + 1e-4);
    let one_minus_cos_i = 2.0 * (0.5 * i6).sin().powi(2);
    assert!((ic.state.big_r - 1.0001 * (1.0 + 1e-4) * one_minus_cos_i).abs() < 1e-19);
    assert_eq!(ic.state.p_rad, orbit.mean_longitude_rad - PI);
    assert_eq!(ic.state.r_rad, -orbit.node_longitude_rad);
    assert_eq!((ic.state.xi_q, ic.state.eta_q), (1e-4, 1e-4));

    orbit.node_rate_rad_per_year = -4e-3;
    let ds = c.delta1 + c.delta2;
    let ratio = ds / (ds + 4e-3 / c.n_rad_per_year);
    let with_i = run::initial_conditions(&c, &orbit, &Default::default());
    assert!((with_i.k0_rad - ratio * i6).abs() < 1e-16);
    let k0 = with_i.k0_rad;
    let expected_p = 1.0 + 4e-3 / c.n_rad_per_year * (1.0 - k0.cos()) + 1e-4;
    assert!((with_i.state.big_p - expected_p).abs() < 1e-15);
    let printed = run::initial_conditions(
        &c,
        &orbit,
        &run::InitialConditionSettings {
            obliquity_formula: ObliquityFormula::PrintedKzero,
            ..Default::default()
        },
    );
    assert!((printed.k0_rad - ratio).abs() < 1e-15);
    assert!(
        printed.k0_rad > 0.8,
        "the printed K0 is about 1 rad: {}",
        printed.k0_rad
    );
}

/// A short run: sample times are t0 + k·D·h, the CSV round-trips, the manifest names
/// the settings, and the derived columns follow their definitions.
#[test]
fn short_run_writes_samples_and_manifest() {
    let m = model(ModelVariants::default());
    let eph = circular();
    let settings = RunSettings {
        span_years: 2.0,
        ..Default::default()
    };
    let mut calls = 0;
    let out = run::integrate(m, DirectOrbit::new(&eph), &settings, &mut |p| {
        calls += 1;
        assert_eq!(p.steps_total, 12_500);
    })
    .unwrap();
    assert!(calls >= 1);
    assert_eq!(out.steps, 12_500);
    for d in [848usize, 864] {
        let s = out.series(d).unwrap();
        assert_eq!(s.samples.len(), 12_500 / d + 1);
        for (k, row) in s.samples.iter().enumerate() {
            assert_eq!(row[0], -4500.0 + (k * d) as f64 * 1.6e-4);
            let orbit = eph.state(row[0]);
            let sigma = reduce_angle_rad(row[3] - orbit.mean_longitude_rad + PI);
            assert!((row[7] - sigma).abs() < 1e-9);
            assert!((row[9] - (1.0 - row[2] / row[1]).acos()).abs() < 1e-9);
            let j = (1.0 - (row[5] * row[5] + row[6] * row[6]) / (2.0 * row[1])).acos();
            assert!((row[10] - j).abs() < 1e-7);
            assert_eq!(row[11], orbit.inclination_rad);
        }
        // Near the Cassini state: small librations.
        assert!(s.column(Column::Sigma).iter().all(|x| x.abs() < 1e-2));
    }
    let dir = tempfile::tempdir().unwrap();
    out.write_to_dir(dir.path()).unwrap();
    let s = out.series(864).unwrap();
    let back =
        run::SampleSeries::read_csv(&dir.path().join("samples_864.csv"), 864, s.dt_years).unwrap();
    assert_eq!(&back, s);
    let stored = run::read_run_dir(dir.path()).unwrap();
    assert_eq!(stored.settings, settings);
    assert_eq!(stored.ephemeris, "circular");
    assert_eq!(stored.series, out.series);
    let manifest: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(dir.path().join("manifest.json")).unwrap())
            .unwrap();
    assert_eq!(manifest["settings"]["step_years"], 1.6e-4);
    assert_eq!(manifest["files"][1]["file"], "samples_864.csv");
    assert_eq!(manifest["files"][1]["samples"], 15);
    assert_eq!(manifest["ephemeris"], "circular");
}

#[test]
fn bad_settings_are_refused_with_the_value() {
    let m = model(ModelVariants::default());
    let eph = circular();
    let settings = RunSettings {
        decimations: vec![848, 5],
        ..Default::default()
    };
    match run::integrate(m, DirectOrbit::new(&eph), &settings, &mut |_| {}) {
        Err(RotationError::InvalidSetting { name, value, .. }) => {
            assert_eq!((name, value.as_str()), ("decimations", "5"));
        }
        other => panic!("expected InvalidSetting, got {other:?}"),
    }
    let settings = RunSettings {
        step_years: f64::NAN,
        ..Default::default()
    };
    assert!(matches!(
        run::integrate(m, DirectOrbit::new(&eph), &settings, &mut |_| {}),
        Err(RotationError::InvalidSetting {
            name: "step_years",
            ..
        })
    ));
}

/// The system's fast path (cached sin/cos of nearby angles, sin/cos of n t per time)
/// gives the same derivatives as the direct evaluation, along a short ABM-like walk
/// and after jumps that force a direct re-evaluation.
#[test]
fn system_fast_path_matches_direct_vector_field() {
    use naff_titan::ode::OdeSystem;
    let m = model(ModelVariants::default());
    let eph = circular();
    let mut sys = RotationSystem::new(m, DirectOrbit::new(&eph));
    let mut rng = Rng(4242);
    let (_, mut y) = random_state(&mut rng);
    let mut t = -4500.0;
    let mut dydt = [0.0; 6];
    for k in 0..3000 {
        if k % 700 == 0 {
            y[0] += 0.5; // a jump beyond the Taylor window
        }
        y[0] += 2e-6;
        y[2] -= 1e-7;
        t += 1.6e-4;
        sys.derivatives(t, &y, &mut dydt);
        let direct = m.vector_field(t, &y, &m.forcing(&eph.state(t)));
        for i in 0..6 {
            // The phasor of n t drifts by ~√k ulp between exact anchors.
            let tolerance = 1e-13 * direct[i].abs().max(1e-2);
            assert!(
                (dydt[i] - direct[i]).abs() < tolerance,
                "step {k}, component {i}: {} vs {}",
                dydt[i],
                direct[i]
            );
        }
    }
}

/// Sect. 4.2 of the paper on `compact`: see [`check_full_span_against_the_paper`].
#[test]
#[ignore = "the full 9059.6-year run with compact, ~30 s in release on a loaded 2-core machine; run by name in .ci/run"]
fn full_span_against_the_paper_compact() {
    check_full_span_against_the_paper(&naff_titan::ephemeris::compact::compact());
}

/// Sect. 4.2 of the paper on `tass`: see [`check_full_span_against_the_paper`].
#[test]
#[ignore = "needs ../shared/data/tass17 (TASS1.7 series); the full 9059.6-year run with tass, ~30 s in release on a loaded 2-core machine; run by name in .ci/run"]
fn full_span_against_the_paper_tass() {
    use naff_titan::ephemeris::tass::TassTheory;
    check_full_span_against_the_paper(
        &TassTheory::load(crate::util::tass_dir())
            .unwrap()
            .titan()
            .unwrap(),
    );
}

/// Sect. 4.2 of the paper on `eph`: the free periods, the constant term of K and its
/// −Φ6 term, reported next to the paper's numerical values (which came from TASS1.6 and
/// the printed formulas). Loose checks: periods within 0.5%, K terms within 2%.
fn check_full_span_against_the_paper(eph: &dyn Ephemeris) {
    let paper_periods = [2.09773, 167.49723, 306.33602];
    let (paper_k0, paper_k_phi6) = (1.254_811_64e-2, 6.846_579_9e-3);
    let phi6_rad_per_year = 0.008_931_239_595_3; // TASS1.7 ζ term 2 (compact table)
    let m = model(ModelVariants::default());
    let settings = RunSettings::default();
    let source = GridOrbit::new(eph, settings.start_years, settings.step_years).unwrap();
    let out = run::integrate(m, source, &settings, &mut |_| {}).unwrap();
    let s = out.series(864).unwrap();
    let engine = naff::Naff::builder()
        .max_terms(20)
        .build(s.samples.len())
        .unwrap();
    let real = |c| s.real_series(c).unwrap();
    let wobble = s.wobble_series().unwrap();
    let targets = paper_periods.map(|p| 2.0 * PI / p);
    let found = [
        nearest_frequency(&engine.decompose(&real(Column::Sigma)).unwrap(), targets[0]),
        nearest_frequency(&engine.decompose(&real(Column::Rho)).unwrap(), targets[1]),
        nearest_frequency(&engine.decompose(&wobble).unwrap(), targets[2]),
    ];
    let k = engine.decompose(&real(Column::K)).unwrap();
    let constant = k
        .terms
        .iter()
        .find(|t| t.frequency.abs() < 1e-5)
        .map(|t| t.amplitude * t.phase.cos())
        .unwrap_or(f64::NAN);
    let phi6 = k
        .terms
        .iter()
        .min_by(|a, b| {
            (a.frequency.abs() - phi6_rad_per_year)
                .abs()
                .total_cmp(&(b.frequency.abs() - phi6_rad_per_year).abs())
        })
        .unwrap();
    println!(
        "{}: {} steps in {:.1} s ({:.0} ns/step); K0 = {:.10e} rad",
        out.ephemeris,
        out.steps,
        out.elapsed_seconds,
        out.elapsed_seconds * 1e9 / out.steps as f64,
        out.initial.k0_rad
    );
    for (i, name) in ["u", "v", "w"].iter().enumerate() {
        let period = 2.0 * PI / found[i];
        println!(
            "  T_{name} = {period:.5} yr (paper {}, {:+.3e} relative)",
            paper_periods[i],
            period / paper_periods[i] - 1.0
        );
        assert!((period / paper_periods[i] - 1.0).abs() < 5e-3);
    }
    println!(
        "  K constant = {constant:.8e} rad (paper {paper_k0:e}, {:+.3e}); K at |ν| = {:.7} rad/yr: {:.7e} rad (paper {paper_k_phi6:e}, {:+.3e})",
        constant / paper_k0 - 1.0,
        phi6.frequency.abs(),
        phi6.amplitude,
        phi6.amplitude / paper_k_phi6 - 1.0
    );
    assert!((constant / paper_k0 - 1.0).abs() < 2e-2);
    assert!((phi6.amplitude / paper_k_phi6 - 1.0).abs() < 2e-2);
}

/// A backward run (negative step) samples at t0 − k·D·|h| and stays near the Cassini
/// state, like the forward one.
#[test]
fn backward_run_samples_in_decreasing_time() {
    let m = model(ModelVariants::default());
    let eph = circular();
    let settings = RunSettings {
        start_years: 0.0,
        span_years: 1.0,
        step_years: -1.6e-4,
        decimations: vec![100],
        ..Default::default()
    };
    let out = run::integrate(m, DirectOrbit::new(&eph), &settings, &mut |_| {}).unwrap();
    let s = out.series(100).unwrap();
    assert_eq!(s.samples.len(), 63);
    for (k, row) in s.samples.iter().enumerate() {
        assert_eq!(row[0], -((k * 100) as f64) * 1.6e-4);
        assert!(row[7].abs() < 1e-2 && (row[1] - 1.0).abs() < 1e-3);
    }
}

/// The printed distance factor (d/d0)³ equals (d0/d)³ on the circular orbit at d0, so
/// the runs agree exactly there; on the eccentric `compact` orbit they differ, and so
/// does the printed free-rotation term (whose effect is O(ξq⁴), tiny but non-zero).
#[test]
fn printed_variants_change_the_run_only_where_they_should() {
    use naff_titan::ephemeris::compact;
    let settings = RunSettings {
        span_years: 0.5,
        decimations: vec![100],
        ..Default::default()
    };
    let printed_distance = ModelVariants {
        distance_factor: DistanceFactor::PrintedVsnC,
        ..Default::default()
    };
    let printed_free = ModelVariants {
        free_rotation: FreeRotation::PrintedTandomod,
        ..Default::default()
    };
    let last = |variants, eph: &dyn Ephemeris| {
        let out = run::integrate(
            model(variants),
            DirectOrbit::new(eph),
            &settings,
            &mut |_| {},
        )
        .unwrap();
        *out.series(100).unwrap().samples.last().unwrap()
    };
    let circ = circular();
    assert_eq!(
        last(ModelVariants::default(), &circ),
        last(printed_distance, &circ)
    );
    let compact = compact::compact();
    let reference = last(ModelVariants::default(), &compact);
    let distance = last(printed_distance, &compact);
    let free = last(printed_free, &compact);
    // σ reacts to the 6e-2 relative change of the tidal torque at e = 0.029.
    assert!((distance[7] - reference[7]).abs() > 1e-7);
    assert!(free != reference);
    assert!((free[7] - reference[7]).abs() < 1e-9);
}

/// The run's AVX2/FMA loop (`run::step_n_avx2_fma`: `Abm::step_fused` and the fused
/// vector field compiled with those features) against its portable twin
/// (`run::step_n_portable`) on the compact orbit from the run's initial conditions: the
/// two differ by rounding only, and the compiled loop gives the same bits as the fused
/// step without the target features. Compared only on CPUs with AVX2 and FMA.
#[test]
fn avx2_fma_run_loop_matches_portable_loop() {
    use naff_titan::ode::{Abm, AbmOptions};
    if !naff::simd::avx2_fma_detected() {
        println!("note: this CPU lacks AVX2/FMA; the run's fused loop is not compared");
        return;
    }
    let m = model(ModelVariants::default());
    let eph = naff_titan::ephemeris::compact::compact();
    let settings = RunSettings::default();
    let (t0, h) = (settings.start_years, settings.step_years);
    let new = || {
        let mut system = RotationSystem::new(m, GridOrbit::new(&eph, t0, h).unwrap());
        let orbit0 = system.orbit(t0);
        let initial = run::initial_conditions(m.coefficients(), &orbit0, &settings.initial);
        let y0 = m.to_vector(t0, &initial.state);
        Abm::new(system, t0, &y0, h, AbmOptions::default()).unwrap()
    };
    let steps = 20_000;
    let mut portable = new();
    run::step_n_portable(&mut portable, steps);
    let mut fused = new();
    for _ in 0..steps {
        fused.step_fused();
    }
    #[cfg(target_arch = "x86_64")]
    {
        let mut compiled = new();
        // SAFETY: the CPU supports AVX2 and FMA (checked above).
        unsafe { run::step_n_avx2_fma(&mut compiled, steps) };
        assert_eq!(compiled.state(), fused.state());
    }
    let mut worst: f64 = 0.0;
    for (i, (a, b)) in portable.state().iter().zip(fused.state()).enumerate() {
        // The angle p − nt and the momenta are O(1), ξq and ηq O(1e-3).
        let scale = if i >= 4 { 1e-3 } else { 1.0 };
        worst = worst.max((a - b).abs() / scale);
    }
    println!("{steps} steps: fused − portable ≤ {worst:.2e} (scaled)");
    assert!(worst < 1e-14, "{worst:e}");
}
