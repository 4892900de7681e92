//! The NAFF loop (Laskar 1988, 1993; Laskar, Froeschlé & Celletti 1992), with the
//! iterative re-refinement of every frequency of Champenois (1998) as used in
//! Noyelles, Lemaître & Vienne (2008), Sect. 4.2.
//!
//! 1. Coarse search: strongest peak of the residual's windowed FFT ([`crate::spectrum`]).
//! 2. Refinement: root of `dE/dν` near that peak ([`crate::refine`]).
//! 3. Gram–Schmidt against the terms already found, amplitudes of the original
//!    exponentials ([`crate::orthogonal`]); stop on the term limit, the amplitude floor or
//!    a duplicate frequency.
//! 4. Re-refinement: every frequency again against the data minus all the other terms,
//!    then all amplitudes, until no frequency moves by more than the tolerance.
//! 5. Residual, noise level and the standard error of every term.

use crate::engine::{Naff, Polish};
use crate::error::Result;
use crate::orthogonal::{Degenerate, GramSchmidt};
use crate::refine::{maximize, model_projection, synthesize, Bracket, Component, Projector};
use crate::series::{Samples, Series};
use crate::spectrum::CoarseSpectrum;
use crate::term::{
    wrap_phase, Decomposition, RefinementReport, RefinementStop, SignalKind, StopReason, Term,
};
use crate::window::HannWindow;
use num_complex::Complex64;
use std::f64::consts::{PI, TAU};

/// Newton tolerance of the first pass (error after it ~1e-12 bins; re-refinement follows).
const FIRST_PASS_ACCEPT_BINS: f64 = 1e-6;
/// Newton tolerance of re-refinement and of a first pass without it (machine precision).
const FINAL_ACCEPT_BINS: f64 = 1e-10;

/// The closest two terms may come during refinement, in resolution bins `2π/T`.
const MIN_SEPARATION_BINS: f64 = 0.25;

/// Joint re-refinement sweeps over a cluster of close terms during the first pass.
const CLUSTER_SWEEPS: usize = 30;

/// A refined frequency with the data's projection on it.
#[derive(Debug, Clone, Copy)]
struct Found {
    /// rad per sample.
    omega: f64,
    /// `φ_f(ω) = ⟨f, e^{iωt}⟩_χ` of the data (not of the residual).
    projection: Complex64,
}

/// The Gram–Schmidt bases of the found terms: one for complex input; a cosine and a sine
/// block for real input (a constant term has no sine part).
struct Basis {
    real: bool,
    main: GramSchmidt,
    sine: GramSchmidt,
    sine_members: Vec<usize>,
}

fn is_constant(real: bool, omega: f64) -> bool {
    real && omega == 0.0
}

impl Basis {
    fn new(real: bool) -> Self {
        Self {
            real,
            main: GramSchmidt::new(),
            sine: GramSchmidt::new(),
            sine_members: Vec::new(),
        }
    }

    /// Adds the last of `found` to the basis.
    fn push(&mut self, window: &HannWindow, found: &[Found]) -> Result<(), Degenerate> {
        let (new, previous) = found.split_last().expect("a term to add");
        let w = new.omega;
        if !self.real {
            let overlaps: Vec<f64> = previous
                .iter()
                .map(|f| window.overlap(w - f.omega))
                .collect();
            return self.main.push(&overlaps, 1.0);
        }
        let cos_overlaps: Vec<f64> = previous
            .iter()
            .map(|f| 0.5 * (window.overlap(w - f.omega) + window.overlap(w + f.omega)))
            .collect();
        self.main
            .push(&cos_overlaps, 0.5 * (1.0 + window.overlap(2.0 * w)))?;
        if !is_constant(true, w) {
            let sin_overlaps: Vec<f64> = self
                .sine_members
                .iter()
                .map(|&j| {
                    let o = found[j].omega;
                    0.5 * (window.overlap(w - o) - window.overlap(w + o))
                })
                .collect();
            if let Err(e) = self
                .sine
                .push(&sin_overlaps, 0.5 * (1.0 - window.overlap(2.0 * w)))
            {
                self.main.pop();
                return Err(e);
            }
            self.sine_members.push(found.len() - 1);
        }
        Ok(())
    }

    fn rebuild(window: &HannWindow, real: bool, found: &[Found]) -> Result<Self, Degenerate> {
        let mut basis = Basis::new(real);
        for k in 1..=found.len() {
            basis.push(window, &found[..k])?;
        }
        Ok(basis)
    }

    /// The amplitudes of the original basis functions, as model components.
    fn solve(&self, found: &[Found]) -> Vec<Component> {
        if !self.real {
            let b: Vec<Complex64> = found.iter().map(|f| f.projection).collect();
            return self
                .main
                .solve(&b)
                .into_iter()
                .zip(found)
                .map(|(a, f)| Component::Exponential { omega: f.omega, a })
                .collect();
        }
        // ⟨x, cos ωt⟩ = Re φ(ω), ⟨x, sin ωt⟩ = −Im φ(ω).
        let c: Vec<Complex64> = found
            .iter()
            .map(|f| Complex64::new(f.projection.re, 0.0))
            .collect();
        let s: Vec<Complex64> = self
            .sine_members
            .iter()
            .map(|&j| Complex64::new(-found[j].projection.im, 0.0))
            .collect();
        let alpha = self.main.solve(&c);
        let beta_members = self.sine.solve(&s);
        let mut beta = vec![0.0; found.len()];
        for (&j, b) in self.sine_members.iter().zip(beta_members) {
            beta[j] = b.re;
        }
        found
            .iter()
            .zip(alpha)
            .zip(beta)
            .map(|((f, a), b)| Component::Sinusoid {
                omega: f.omega,
                alpha: a.re,
                beta: b,
            })
            .collect()
    }
}

/// Physical amplitude of a component (of the cosine for real input).
fn amplitude(c: &Component) -> f64 {
    match *c {
        Component::Exponential { a, .. } => a.norm(),
        Component::Sinusoid { alpha, beta, .. } => alpha.hypot(beta),
    }
}

fn residual(series: &Series, components: &[Component]) -> Vec<Complex64> {
    let (model_re, model_im) = synthesize(components, series.len());
    match series.samples() {
        Samples::Real(x) => x
            .iter()
            .zip(&model_re)
            .map(|(x, m)| Complex64::new(x - m, 0.0))
            .collect(),
        Samples::Complex(z) => z
            .iter()
            .zip(model_re.iter().zip(&model_im))
            .map(|(z, (r, i))| Complex64::new(z.re - r, z.im - i))
            .collect(),
    }
}

/// Restarts the coarse spectrum from an FFT of the true residual of `components`;
/// returns the far-field bound of the local updates, now zero.
fn restart_spectrum(
    spectrum: &mut CoarseSpectrum,
    naff: &Naff,
    series: &Series,
    components: &[Component],
) -> f64 {
    spectrum.reset(
        naff.spectrum_plan(),
        naff.window(),
        &residual(series, components),
        components,
    );
    0.0
}

pub(crate) fn run(naff: &Naff, series: &Series) -> Result<Decomposition> {
    let opts = naff.options();
    let window = naff.window();
    let len = series.len();
    let real = series.is_real();
    let bin = TAU / len as f64;
    let (lowest, highest) = if real { (0.0, PI) } else { (-PI, PI) };
    let projector = Projector::new(window.weights(), series.samples());
    let mut spectrum = CoarseSpectrum::new(naff.spectrum_plan(), window, series.samples());

    let mut found: Vec<Found> = Vec::new();
    let mut components: Vec<Component> = Vec::new();
    let mut basis = Basis::new(real);
    let mut strongest: f64 = 0.0;
    let mut first_peak = None;
    let mut leak = 0.0;
    let mut stop = StopReason::MaxTerms;
    // The number of terms at the last clean-up re-refinement (see below).
    let mut cleaned_at = None;
    let first_accept = if opts.max_refinement_iterations == 0 {
        FINAL_ACCEPT_BINS
    } else {
        FIRST_PASS_ACCEPT_BINS
    };

    while found.len() < opts.max_terms {
        let (mut m, mut peak) = spectrum.peak();
        if peak < 100.0 * leak {
            // The far fields neglected by the local updates could fake this peak.
            spectrum.rebuild(naff.spectrum_plan(), window, &residual(series, &components));
            spectrum.mark_rebuilt(&components);
            (m, peak) = spectrum.peak();
        }
        let first = *first_peak.get_or_insert(peak);
        if peak.is_nan() || peak <= 1e-15 * first || peak == 0.0 {
            stop = StopReason::ResidualExhausted;
            break;
        }
        let padded = spectrum.bin_width();
        let start = spectrum.bin_omega(m) + spectrum.interpolate(m) * padded;
        let candidate = if real && m == 0 {
            refine_near_zero(&projector, window, &components, bin, first_accept)
        } else {
            let r = maximize(
                &projector,
                window,
                &components,
                real,
                Bracket {
                    start,
                    lower: (start - 1.5 * padded).max(lowest),
                    upper: (start + 1.5 * padded).min(highest),
                    accept_bins: first_accept,
                },
            );
            Found {
                omega: r.omega,
                projection: r.data_projection,
            }
        };
        // A peak inside the main lobe of a term already found may be the first-pass error of
        // that term (refined while later lines still leaked into it) rather than a line.
        // Re-refine everything found so far, start again from the true residual, and look
        // again; a real close line survives this, an artefact does not.
        let cluster_radius = 2.0 * (opts.window_order as f64 + 1.0) * bin;
        if cleaned_at != Some(found.len())
            && found
                .iter()
                .any(|f| (f.omega - candidate.omega).abs() < cluster_radius)
        {
            cleaned_at = Some(found.len());
            rerefine(
                naff,
                &projector,
                window,
                real,
                bin,
                &mut found,
                &mut components,
            );
            leak = restart_spectrum(&mut spectrum, naff, series, &components);
            continue;
        }
        if let Some(f) = found
            .iter()
            .find(|f| (f.omega - candidate.omega).abs() < opts.duplicate_tolerance * bin)
        {
            stop = StopReason::DuplicateFrequency {
                frequency: f.omega / series.dt(),
            };
            break;
        }
        found.push(candidate);
        if basis.push(window, &found).is_err() {
            found.pop();
            stop = StopReason::DuplicateFrequency {
                frequency: candidate.omega / series.dt(),
            };
            break;
        }
        let trial = basis.solve(&found);
        let new_amplitude = amplitude(trial.last().expect("just added"));
        let floor = opts.min_relative_amplitude * strongest.max(new_amplitude);
        if new_amplitude < floor || new_amplitude == 0.0 {
            stop = StopReason::AmplitudeFloor {
                amplitude: new_amplitude,
                floor,
            };
            found.pop();
            break;
        }
        strongest = strongest.max(new_amplitude);
        components = trial;
        if resolve_cluster(
            &projector,
            window,
            real,
            bin,
            opts.window_order,
            &mut found,
            &mut components,
        ) {
            // Terms moved: their cached local spectra are stale.
            leak = restart_spectrum(&mut spectrum, naff, series, &components);
        } else {
            spectrum.add_component(window, components.last().expect("just added"));
            leak = spectrum.update(&components);
        }
    }

    let mut refinement = rerefine(
        naff,
        &projector,
        window,
        real,
        bin,
        &mut found,
        &mut components,
    );
    if refinement.stop == RefinementStop::IterationCap
        && refinement.iterations == opts.max_refinement_iterations
    {
        if let Some(joint) =
            crate::polish::weighted_least_squares(series, &components, window, &projector)
        {
            components = joint;
            refinement.stop = RefinementStop::ConvergedJointly;
        }
    }

    let mut residual_samples = residual(series, &components);
    let mut polished = false;
    if should_polish(opts.polish, series, &residual_samples) {
        if let Some(better) = crate::polish::least_squares(series, &components) {
            components = better;
            residual_samples = residual(series, &components);
            polished = true;
        }
    }
    Ok(finish(
        naff,
        series,
        &components,
        &residual_samples,
        stop,
        refinement,
        polished,
    ))
}

/// When the new term lies within the main lobes of terms already found (closer than
/// `2(p + 1)` resolution bins), the first of them was refined against a blend of lines.
/// Re-refine the whole cluster jointly, each against the data minus all other terms, before
/// the search goes on; otherwise the blend leaves a spurious third term. Returns whether
/// any term moved.
fn resolve_cluster(
    projector: &Projector,
    window: &HannWindow,
    real: bool,
    bin: f64,
    window_order: u32,
    found: &mut [Found],
    components: &mut Vec<Component>,
) -> bool {
    let newest = found.len() - 1;
    let radius = 2.0 * (window_order as f64 + 1.0) * bin;
    let cluster: Vec<usize> = (0..found.len())
        .filter(|&j| (found[j].omega - found[newest].omega).abs() < radius)
        .collect();
    if cluster.len() < 2 {
        return false;
    }
    let mut moved = false;
    for _ in 0..CLUSTER_SWEEPS {
        let mut trial = found.to_vec();
        let mut largest: f64 = 0.0;
        for &k in &cluster {
            if is_constant(real, trial[k].omega) {
                continue;
            }
            let w = trial[k].omega;
            let Some(refined) = refine_against_others(
                projector,
                window,
                real,
                bin,
                (&trial, components),
                k,
                bin,
                FIRST_PASS_ACCEPT_BINS,
            ) else {
                continue;
            };
            largest = largest.max((refined.omega - w).abs());
            trial[k] = refined;
        }
        let Ok(basis) = Basis::rebuild(window, real, &trial) else {
            break;
        };
        found.copy_from_slice(&trial);
        *components = basis.solve(found);
        moved = true;
        if largest < FIRST_PASS_ACCEPT_BINS * bin {
            break;
        }
    }
    moved
}

/// Term `k` of `found` refined against the data minus every other term of
/// `components`, within `half_width` rad of where it is (and kept apart from its
/// neighbours, see [`keep_apart`]). `None` when the neighbours leave it no room.
#[allow(clippy::too_many_arguments)]
fn refine_against_others(
    projector: &Projector,
    window: &HannWindow,
    real: bool,
    bin: f64,
    (found, components): (&[Found], &[Component]),
    k: usize,
    half_width: f64,
    accept_bins: f64,
) -> Option<Found> {
    let (lowest, highest) = if real { (0.0, PI) } else { (-PI, PI) };
    let w = found[k].omega;
    let (lower, upper) = keep_apart(
        found,
        k,
        (w - half_width).max(lowest),
        (w + half_width).min(highest),
        bin,
    )?;
    let others: Vec<Component> = components
        .iter()
        .enumerate()
        .filter(|(j, _)| *j != k)
        .map(|(_, c)| *c)
        .collect();
    let r = maximize(
        projector,
        window,
        &others,
        real,
        Bracket {
            start: w,
            lower,
            upper,
            accept_bins,
        },
    );
    Some(Found {
        omega: r.omega,
        projection: r.data_projection,
    })
}

/// Narrows the search interval of term `k` so that it stays at least
/// [`MIN_SEPARATION_BINS`] away from every other term. Without this, re-refinement can pull
/// two terms onto one broad line, where they fit it as a near-degenerate pair with large,
/// cancelling amplitudes. `None` when no room is left (the term keeps its frequency).
fn keep_apart(found: &[Found], k: usize, lower: f64, upper: f64, bin: f64) -> Option<(f64, f64)> {
    let w = found[k].omega;
    let gap = MIN_SEPARATION_BINS * bin;
    let (mut lo, mut hi) = (lower, upper);
    for (j, f) in found.iter().enumerate() {
        if j == k {
            continue;
        }
        if f.omega <= w {
            lo = lo.max(f.omega + gap);
        } else {
            hi = hi.min(f.omega - gap);
        }
    }
    (lo <= w && w <= hi).then_some((lo, hi))
}

/// For real input, a peak in the first bin is either a constant or a line below one
/// resolution unit whose two images merge; keep whichever explains more energy.
fn refine_near_zero(
    projector: &Projector,
    window: &HannWindow,
    components: &[Component],
    bin: f64,
    first_accept: f64,
) -> Found {
    let phi0 = projector.project(0.0).value();
    let model0 = model_projection(window, components, 0.0).value();
    let constant_energy = (phi0.re - model0.re).powi(2);
    let line = maximize(
        projector,
        window,
        components,
        true,
        Bracket {
            start: 0.5 * bin,
            lower: 0.02 * bin,
            upper: 2.0 * bin,
            accept_bins: first_accept,
        },
    );
    if line.energy > constant_energy * (1.0 + 1e-9) {
        Found {
            omega: line.omega,
            projection: line.data_projection,
        }
    } else {
        Found {
            omega: 0.0,
            projection: phi0,
        }
    }
}

/// Champenois (1998): re-refine every frequency against the data minus all the other
/// terms, then recompute every amplitude; repeat until nothing moves.
fn rerefine(
    naff: &Naff,
    projector: &Projector,
    window: &HannWindow,
    real: bool,
    bin: f64,
    found: &mut Vec<Found>,
    components: &mut Vec<Component>,
) -> RefinementReport {
    let opts = naff.options();
    if opts.max_refinement_iterations == 0 || found.is_empty() {
        return RefinementReport {
            iterations: 0,
            stop: RefinementStop::Disabled,
            last_max_shift: 0.0,
        };
    }
    let mut report = RefinementReport {
        iterations: 0,
        stop: RefinementStop::IterationCap,
        last_max_shift: 0.0,
    };
    for iteration in 1..=opts.max_refinement_iterations {
        let mut next = Vec::with_capacity(found.len());
        let mut max_shift: f64 = 0.0;
        for (k, f) in found.iter().enumerate() {
            if is_constant(real, f.omega) {
                next.push(*f);
                continue;
            }
            let Some(refined) = refine_against_others(
                projector,
                window,
                real,
                bin,
                (found, components),
                k,
                0.5 * bin,
                FINAL_ACCEPT_BINS,
            ) else {
                next.push(*f);
                continue;
            };
            max_shift = max_shift.max((refined.omega - f.omega).abs());
            next.push(refined);
        }
        let Ok(basis) = Basis::rebuild(window, real, &next) else {
            // Two terms merged: keep the last consistent set.
            report.stop = RefinementStop::IterationCap;
            break;
        };
        *found = next;
        *components = basis.solve(found);
        report.iterations = iteration;
        report.last_max_shift = max_shift;
        if max_shift <= opts.refinement_tolerance * bin {
            report.stop = RefinementStop::Converged;
            break;
        }
    }
    report
}

/// Whether the final least-squares polish applies: on request, or (auto) when the residual
/// is above round-off and has no line left in it, i.e. looks like white noise.
fn should_polish(polish: Polish, series: &Series, residual: &[Complex64]) -> bool {
    match polish {
        Polish::Off => false,
        Polish::On => true,
        Polish::Auto => {
            let signal: f64 = match series.samples() {
                Samples::Real(x) => x.iter().map(|v| v * v).sum(),
                Samples::Complex(z) => z.iter().map(|v| v.norm_sqr()).sum(),
            };
            let noise: f64 = residual.iter().map(|r| r.norm_sqr()).sum();
            noise > 1e-20 * signal && crate::polish::is_white(residual)
        }
    }
}

fn finish(
    naff: &Naff,
    series: &Series,
    components: &[Component],
    residual: &[Complex64],
    stop_reason: StopReason,
    mut refinement: RefinementReport,
    polished: bool,
) -> Decomposition {
    let opts = naff.options();
    let len = series.len();
    let dt = series.dt();
    let real = series.is_real();
    let half = 0.5 * (len as f64 - 1.0);
    let origin = opts.phase_origin.unwrap_or(0.0);
    // Samples from the centre of the data to the phase origin.
    let to_origin = (origin - series.t0()) / dt - half;

    let residual_energy: f64 = residual.iter().map(|r| r.norm_sqr()).sum();
    let signal_energy: f64 = match series.samples() {
        Samples::Real(x) => x.iter().map(|v| v * v).sum(),
        Samples::Complex(z) => z.iter().map(|v| v.norm_sqr()).sum(),
    };
    // Noise variance per sample (E|ε|²), with the fitted parameters removed.
    let params = 3.0 * components.len() as f64;
    let dof = if real {
        len as f64 - params
    } else {
        len as f64 - 0.5 * params
    };
    let noise_var = residual_energy / dof.max(1.0);
    let (mut gain_frequency, mut gain_amplitude) = naff.noise_gains();
    if polished {
        // Rectangular weights: Σn²/(Σn²)² and N/N².
        let n = len as f64;
        gain_frequency = 12.0 / (n * (n * n - 1.0));
        gain_amplitude = 1.0 / n;
    }

    let terms = components
        .iter()
        .map(|c| {
            let (omega, amp, centre_phase, exponential_amp, constant) = match *c {
                Component::Exponential { omega, a } => (omega, a.norm(), a.arg(), a.norm(), false),
                Component::Sinusoid { omega, alpha, beta } => {
                    let amp = alpha.hypot(beta);
                    (
                        omega,
                        amp,
                        (-beta).atan2(alpha),
                        0.5 * amp,
                        is_constant(real, omega),
                    )
                }
            };
            let omega_sigma = if constant || exponential_amp == 0.0 {
                0.0
            } else {
                (noise_var * gain_frequency / (2.0 * exponential_amp * exponential_amp)).sqrt()
            };
            let amplitude_sigma = if !real {
                (0.5 * noise_var * gain_amplitude).sqrt()
            } else if constant {
                (noise_var * gain_amplitude).sqrt()
            } else {
                (2.0 * noise_var * gain_amplitude).sqrt()
            };
            let centre_phase_sigma = if amp > 0.0 { amplitude_sigma / amp } else { PI };
            Term {
                frequency: omega / dt,
                amplitude: amp,
                phase: wrap_phase(centre_phase + omega * to_origin),
                frequency_sigma: omega_sigma / dt,
                amplitude_sigma,
                phase_sigma: centre_phase_sigma.hypot(to_origin * omega_sigma),
            }
        })
        .collect();
    refinement.last_max_shift /= dt;
    Decomposition {
        terms,
        kind: if real {
            SignalKind::Real
        } else {
            SignalKind::Complex
        },
        dt,
        t0: series.t0(),
        n_samples: len,
        window_order: opts.window_order,
        phase_origin: origin,
        stop_reason,
        refinement,
        polished,
        residual_rms: (residual_energy / len as f64).sqrt(),
        signal_rms: (signal_energy / len as f64).sqrt(),
    }
}
