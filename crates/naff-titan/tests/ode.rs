//! The Adams–Bashforth–Moulton integrator against problems with known solutions.

use naff_titan::ode::{Abm, AbmOptions, OdeError, OdeSystem};

/// y'' = −ω² y as (y, y'); solution y = cos ωt, y' = −ω sin ωt from (1, 0).
struct Oscillator {
    omega: f64,
}

impl OdeSystem for Oscillator {
    fn dimension(&self) -> usize {
        2
    }
    fn derivatives(&mut self, _t: f64, y: &[f64], dydt: &mut [f64]) {
        dydt[0] = y[1];
        dydt[1] = -self.omega * self.omega * y[0];
    }
}

/// Non-linear, non-autonomous: y' = y cos t, y(0) = 1, so y = exp(sin t); plus
/// u' = −u² with u(0) = 1, so u = 1/(1 + t).
struct NonLinear;

impl OdeSystem for NonLinear {
    fn dimension(&self) -> usize {
        2
    }
    fn derivatives(&mut self, t: f64, y: &[f64], dydt: &mut [f64]) {
        dydt[0] = y[0] * t.cos();
        dydt[1] = -y[1] * y[1];
    }
}

/// y' = −λy + cos ωt, y(0) = 0: a mildly coupled problem (λh ≪ 1) whose error is
/// dominated by the corrector's truncation term, so the asymptotic order shows cleanly.
/// (On stiffer couplings, e.g. the oscillator at ωh ~ 0.1, the O(h^12) predictor term
/// h·β*_0·f_y·γ_10 still rivals the O(h^11) one and the observed ratio is nearer 2^11.)
struct Forced {
    lambda: f64,
    omega: f64,
}

impl OdeSystem for Forced {
    fn dimension(&self) -> usize {
        1
    }
    fn derivatives(&mut self, t: f64, y: &[f64], dydt: &mut [f64]) {
        dydt[0] = -self.lambda * y[0] + (self.omega * t).cos();
    }
}

fn forced_error(h: f64, order: usize) -> f64 {
    let (lambda, omega, t_end) = (0.1, 4.0, 32.0);
    let options = AbmOptions {
        order,
        ..AbmOptions::default()
    };
    let mut abm = Abm::new(Forced { lambda, omega }, 0.0, &[0.0], h, options).unwrap();
    let n = (t_end / h).round() as u64;
    abm.step_n(n - abm.step_count());
    // Dyadic steps: t = n·h is exact, so the reference is exact to round-off.
    let t = abm.time();
    let d = lambda * lambda + omega * omega;
    let exact = -lambda / d * (-lambda * t).exp()
        + (lambda * (omega * t).cos() + omega * (omega * t).sin()) / d;
    (abm.state()[0] - exact).abs()
}

#[test]
fn order_ten_halving_the_step_divides_the_error_by_about_1024() {
    let steps = [1.0 / 16.0, 1.0 / 32.0, 1.0 / 64.0];
    let errors: Vec<f64> = steps.iter().map(|&h| forced_error(h, 10)).collect();
    for w in errors.windows(2) {
        let ratio = w[0] / w[1];
        println!(
            "order 10: errors {:.3e} -> {:.3e}, ratio {ratio:.1}",
            w[0], w[1]
        );
        // 2^10 = 1024, within the O(ωh) correction of the next term.
        assert!(
            (850.0..1300.0).contains(&ratio),
            "ratio {ratio}, errors {errors:?}"
        );
    }
    // The errors are above round-off (|y| ~ 0.25, ~10^3 steps: a few 1e-16), so the
    // ratios measure truncation; the last one is the closest to the floor.
    assert!(errors[1] > 1e-13 && errors[2] > 1e-15, "{errors:?}");
}

#[test]
fn order_four_halving_the_step_divides_the_error_by_about_16() {
    let e1 = forced_error(1.0 / 64.0, 4);
    let e2 = forced_error(1.0 / 128.0, 4);
    let ratio = e1 / e2;
    println!("order 4: errors {e1:.3e} -> {e2:.3e}, ratio {ratio:.2}");
    assert!((13.0..19.0).contains(&ratio), "ratio {ratio}");
}

#[test]
fn long_run_oscillator_keeps_phase_and_energy_errors_bounded() {
    // 10^6 steps of h = 2π/200: 5000 periods.
    let omega = 1.0;
    let h = std::f64::consts::TAU / 200.0;
    let mut abm = Abm::new(
        Oscillator { omega },
        0.0,
        &[1.0, 0.0],
        h,
        AbmOptions::default(),
    )
    .unwrap();
    let mut max_energy_error: f64 = 0.0;
    let mut max_phase_error: f64 = 0.0;
    let total = 1_000_000u64;
    let mut half_run_phase = None;
    while abm.step_count() < total {
        abm.step_n(1000);
        let t = abm.time();
        let y = abm.state();
        let energy = 0.5 * (y[1] * y[1] + omega * omega * y[0] * y[0]);
        max_energy_error = max_energy_error.max((energy - 0.5).abs() / 0.5);
        // Phase of (y, −y'/ω) against ωt, wrapped.
        let phase = (-y[1] / omega).atan2(y[0]);
        let expected = (omega * t).rem_euclid(std::f64::consts::TAU);
        let mut d = (phase - expected).rem_euclid(std::f64::consts::TAU);
        if d > std::f64::consts::PI {
            d -= std::f64::consts::TAU;
        }
        max_phase_error = max_phase_error.max(d.abs());
        if half_run_phase.is_none() && abm.step_count() >= total / 2 {
            half_run_phase = Some(max_phase_error);
        }
    }
    println!(
        "oscillator 5000 periods: max relative energy error {max_energy_error:.3e}, \
         max phase error {max_phase_error:.3e} rad (first half {:.3e})",
        half_run_phase.unwrap_or(f64::NAN)
    );
    assert!(max_energy_error < 1e-11, "{max_energy_error}");
    assert!(max_phase_error < 1e-9, "{max_phase_error}");
    // The phase error of a (non-symplectic) Adams method drifts at most linearly: the
    // full run is no worse than ~2× the first half.
    let first_half = half_run_phase.unwrap();
    assert!(
        max_phase_error < 3.0 * first_half + 1e-13,
        "{max_phase_error} vs {first_half}"
    );
}

#[test]
fn backward_integration_returns_to_the_start() {
    let h = 0.01;
    let y0 = [0.3, -0.7];
    let mut forward = Abm::new(
        Oscillator { omega: 2.0 },
        1.0,
        &y0,
        h,
        AbmOptions::default(),
    )
    .unwrap();
    forward.step_n(10_000 - forward.step_count());
    let t_end = forward.time();
    let y_end = forward.state().to_vec();
    let mut backward = Abm::new(
        Oscillator { omega: 2.0 },
        t_end,
        &y_end,
        -h,
        AbmOptions::default(),
    )
    .unwrap();
    backward.step_n(10_000 - backward.step_count());
    assert!((backward.time() - 1.0).abs() < 1e-12);
    let y_back = backward.state();
    let error = (y_back[0] - y0[0]).abs().max((y_back[1] - y0[1]).abs());
    println!("forward 10^4 steps then backward: |y - y0| = {error:.3e}");
    assert!(error < 1e-12, "{error}");
    // Backward integration is also accurate against the exact solution on its own.
    let (s, c) = (2.0 * (t_end - 1.0)).sin_cos();
    let exact_end = [y0[0] * c + y0[1] / 2.0 * s, -2.0 * y0[0] * s + y0[1] * c];
    let fwd_error = (y_end[0] - exact_end[0])
        .abs()
        .max((y_end[1] - exact_end[1]).abs());
    assert!(fwd_error < 1e-12, "{fwd_error}");
}

#[test]
fn starter_history_is_accurate_to_the_adams_level() {
    // After new(), the state at t0 + 9h comes from the starter only.
    let h = 0.1;
    let abm = Abm::new(NonLinear, 0.0, &[1.0, 1.0], h, AbmOptions::default()).unwrap();
    assert_eq!(abm.step_count(), 9);
    let t = abm.time();
    let y = abm.state();
    let error = ((y[0] - t.sin().exp()) / y[0])
        .abs()
        .max(((y[1] - 1.0 / (1.0 + t)) / y[1]).abs());
    // 18 extrapolated order-16 steps: only round-off is left.
    assert!(error < 2e-13, "{error}");
}

#[test]
fn bad_setups_are_typed_errors() {
    let osc = || Oscillator { omega: 1.0 };
    let opts = AbmOptions::default();
    assert!(matches!(
        Abm::new(osc(), 0.0, &[1.0, 0.0], 0.0, opts),
        Err(OdeError::InvalidStep { .. })
    ));
    assert!(matches!(
        Abm::new(osc(), 0.0, &[1.0], 0.1, opts),
        Err(OdeError::DimensionMismatch {
            len: 1,
            dimension: 2
        })
    ));
    assert!(matches!(
        Abm::new(osc(), 0.0, &[f64::NAN, 0.0], 0.1, opts),
        Err(OdeError::NonFiniteState { index: 0, .. })
    ));
    let bad_order = AbmOptions { order: 40, ..opts };
    assert!(matches!(
        Abm::new(osc(), 0.0, &[1.0, 0.0], 0.1, bad_order),
        Err(OdeError::UnsupportedOrder { order: 40, .. })
    ));
}

/// `Abm::step_fused` compiled with AVX2/FMA (as the rotation run's hot loop uses it)
/// against its portable twin `Abm::step`: both follow the exact solution of the
/// oscillator over 100 periods, they differ by rounding only, and the compiled kernel
/// gives the same bits as `step_fused` without the target features (`f64::mul_add` is
/// correctly rounded on both). Compared only on CPUs with AVX2 and FMA.
#[test]
fn fused_step_matches_portable_step() {
    #[cfg(target_arch = "x86_64")]
    #[target_feature(enable = "avx2,fma")]
    unsafe fn step_n_fused_avx2_fma(abm: &mut Abm<Oscillator>, n: u64) {
        for _ in 0..n {
            abm.step_fused();
        }
    }
    let h = std::f64::consts::TAU / 200.0;
    let new = || {
        Abm::new(
            Oscillator { omega: 1.0 },
            0.0,
            &[1.0, 0.0],
            h,
            AbmOptions::default(),
        )
        .unwrap()
    };
    let steps = 20_000 - new().step_count();
    let mut portable = new();
    portable.step_n(steps);
    let mut fused = new();
    for _ in 0..steps {
        fused.step_fused();
    }
    let t = portable.time();
    let exact = [t.cos(), -t.sin()];
    let error = |y: &[f64]| (y[0] - exact[0]).abs().max((y[1] - exact[1]).abs());
    let (e_portable, e_fused) = (error(portable.state()), error(fused.state()));
    let apart = (portable.state()[0] - fused.state()[0])
        .abs()
        .max((portable.state()[1] - fused.state()[1]).abs());
    println!(
        "100 periods: portable error {e_portable:.2e}, fused {e_fused:.2e}, apart {apart:.2e}"
    );
    assert!(
        e_portable < 1e-12 && e_fused < 1e-12,
        "{e_portable:e} {e_fused:e}"
    );
    assert!(apart < 1e-13, "{apart:e}");
    if !naff::simd::avx2_fma_detected() {
        println!("note: this CPU lacks AVX2/FMA; the compiled fused step is not compared");
        return;
    }
    #[cfg(target_arch = "x86_64")]
    {
        let mut compiled = new();
        // SAFETY: the CPU supports AVX2 and FMA (checked above).
        unsafe { step_n_fused_avx2_fma(&mut compiled, steps) };
        assert_eq!(compiled.state(), fused.state());
    }
}
