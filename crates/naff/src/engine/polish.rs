//! The final least-squares polish.
//!
//! A window trades statistical efficiency for low leakage: with white noise the Hann
//! (p = 1) frequency estimate has about 1.6× the Cramér–Rao standard deviation. Once every
//! significant line is in the model, the leakage argument is gone, and an unweighted
//! (rectangular) nonlinear least-squares fit of all terms jointly is the maximum-likelihood
//! estimate for white Gaussian noise, which reaches the bound. The fit is Gauss–Newton on
//! `(Re a_j, Im a_j, ω_j)`, with the normal matrix in closed form from the Dirichlet kernel
//! `D` and its derivatives (`Σ_n n_c^m e^{iΔ n_c} = N (−i)^m D^{(m)}(Δ)`), so each
//! iteration costs one O(N) data projection per term.
//!
//! It is applied automatically only when the residual is white (see [`crate::engine::spectrum::is_white_periodogram`]) and above
//! round-off: with unmodelled lines left in the data, a rectangular fit would let their
//! leakage bias the result, and the windowed estimate is the better one. It applies to
//! complex input, and to real input as conjugate pairs of exponentials.

use crate::engine::jet::Jet;
use crate::engine::model::{synthesize, ComplexJet, Component};
use crate::engine::refine::Projector;
use crate::engine::window::HannWindow;
use crate::series::{SamplesRef, SeriesRef};
use nalgebra::{DMatrix, DVector};
use num_complex::Complex64;
use std::f64::consts::{PI, TAU};

/// Gauss–Newton iterations at most.
const MAX_ITERATIONS: usize = 40;
/// Terms whose amplitude is below this multiple of its standard error keep their
/// frequency: a line buried in the noise has no frequency to polish.
const MIN_SIGNAL_TO_NOISE: f64 = 10.0;
/// The rectangular window of the polish, made once per plan.
pub(crate) struct PolishPlan {
    rectangular: HannWindow,
}

impl PolishPlan {
    pub fn new(len: usize) -> Self {
        Self {
            rectangular: HannWindow::new(0, len),
        }
    }
}

/// Which columns of the Jacobian a term contributes.
#[derive(Clone, Copy)]
struct Unknowns {
    first: usize,
    with_frequency: bool,
}

/// Jointly refits all complex terms by unweighted least squares; `None` when the fit does
/// not converge or would move a frequency by more than half a resolution bin.
pub(crate) fn least_squares(
    series: SeriesRef<'_>,
    components: &[Component],
    plan: &PolishPlan,
) -> Option<Vec<Component>> {
    let rectangular = &plan.rectangular;
    let projector = Projector::new(rectangular.weights(), series.samples());
    weighted_least_squares(series, components, rectangular, &projector)
}

/// The same Gauss–Newton fit in the windowed inner product of `window` (whose weights
/// `projector` carries). With the engine's own window this is a joint Newton step on all
/// frequencies: its fixed point is the NAFF fixed point, and it converges quadratically
/// where term-by-term re-refinement of strongly overlapping lines converges slowly.
pub(crate) fn weighted_least_squares(
    series: SeriesRef<'_>,
    components: &[Component],
    window: &HannWindow,
    projector: &Projector,
) -> Option<Vec<Component>> {
    let len = series.len();
    let rectangular = window;
    let bin = TAU / len as f64;
    // A real sinusoid is the pair a e^{iωt} + conj(a) e^{−iωt}. Fitted as two free
    // exponentials to real data, the least-squares optimum is itself such a pair (the
    // objective is invariant under conjugation), so the complex fit serves both inputs.
    let real = components
        .iter()
        .any(|c| matches!(c, Component::Sinusoid { .. }));
    let mut terms: Vec<(f64, Complex64)> = Vec::with_capacity(2 * components.len());
    // An edge term of a real series (ν = 0 or Nyquist) is one real function: one
    // exponential of fixed frequency, with the full coefficient.
    let mut fixed = Vec::with_capacity(2 * components.len());
    for c in components {
        match *c {
            Component::Exponential { omega, a } => {
                terms.push((omega, a));
                fixed.push(false);
            }
            Component::Sinusoid {
                omega: 0.0, alpha, ..
            } => {
                terms.push((0.0, Complex64::new(alpha, 0.0)));
                fixed.push(true);
            }
            Component::Sinusoid {
                omega: PI,
                alpha,
                beta,
            } => {
                terms.push((PI, Complex64::new(alpha, -beta)));
                fixed.push(true);
            }
            Component::Sinusoid { omega, alpha, beta } => {
                let a = 0.5 * Complex64::new(alpha, -beta);
                terms.push((omega, a));
                terms.push((-omega, a.conj()));
                fixed.extend([false, false]);
            }
        }
    }
    if terms.is_empty() {
        return None;
    }
    let start: Vec<f64> = terms.iter().map(|t| t.0).collect();

    // Noise level from the windowed fit's residual, for the significance of each line.
    let residual_var = {
        let (re, im) = synthesize(components, len);
        match series.samples() {
            SamplesRef::Complex(z) => {
                z.iter()
                    .zip(re.iter().zip(&im))
                    .map(|(z, (r, i))| (z.re - r).powi(2) + (z.im - i).powi(2))
                    .sum::<f64>()
                    / len as f64
            }
            SamplesRef::Real(x) => {
                x.iter().zip(&re).map(|(x, r)| (x - r).powi(2)).sum::<f64>() / len as f64
            }
        }
    };
    let amplitude_sigma = (0.5 * residual_var / len as f64).sqrt();
    let mut layout = Vec::with_capacity(terms.len());
    let mut unknowns = 0;
    for ((_, a), &fixed) in terms.iter().zip(&fixed) {
        let with_frequency = !fixed && a.norm() > MIN_SIGNAL_TO_NOISE * amplitude_sigma;
        layout.push(Unknowns {
            first: unknowns,
            with_frequency,
        });
        unknowns += if with_frequency { 3 } else { 2 };
    }

    for _ in 0..MAX_ITERATIONS {
        // Right-hand side: J^H r / N, with r = f − model.
        let data: Vec<ComplexJet> = terms.iter().map(|t| projector.project(t.0)).collect();
        let mut normal = DMatrix::<f64>::zeros(unknowns, unknowns);
        let mut rhs = DVector::<f64>::zeros(unknowns);
        for (j, &(wj, aj)) in terms.iter().enumerate() {
            // Σ_n n_c^m e^{−iω_j n_c} r_n / N for m = 0, 1.
            let mut r0 = data[j].value();
            // (1/N) Σ n_c f e^{−iωn_c} = i φ'(ω).
            let mut r1 = Complex64::new(-data[j].im.d1, data[j].re.d1);
            let mut blocks = Vec::with_capacity(terms.len());
            for &(wk, ak) in &terms {
                let d = rectangular.overlap_jet(Jet::variable(wk - wj));
                // R_0 = D, R_1 = −i D', R_2 = −D'' at Δ = ω_k − ω_j.
                let r_0 = Complex64::new(d.v, 0.0);
                let r_1 = Complex64::new(0.0, -d.d1);
                let r_2 = Complex64::new(-d.d2, 0.0);
                r0 -= ak * r_0;
                r1 -= ak * r_1;
                blocks.push((r_0, r_1, r_2));
            }
            let cols_j = columns(aj);
            let lj = layout[j];
            for (c, (coef, power)) in cols_j.iter().enumerate() {
                if c == 2 && !lj.with_frequency {
                    continue;
                }
                let row = lj.first + c;
                let r = if *power == 0 { r0 } else { r1 };
                rhs[row] = (coef.conj() * r).re;
                for (k, &(_, ak)) in terms.iter().enumerate() {
                    let lk = layout[k];
                    let (r_0, r_1, r_2) = blocks[k];
                    for (d, (coef_k, power_k)) in columns(ak).iter().enumerate() {
                        if d == 2 && !lk.with_frequency {
                            continue;
                        }
                        let kernel = match power + power_k {
                            0 => r_0,
                            1 => r_1,
                            _ => r_2,
                        };
                        normal[(row, lk.first + d)] = (coef.conj() * coef_k * kernel).re;
                    }
                }
            }
        }
        let step = normal.lu().solve(&rhs)?;
        // Converged when every frequency step is negligible against its own statistical
        // error (Gauss–Newton converges only linearly when the residual is noise).
        let mut converged = true;
        for (t, l) in terms.iter_mut().zip(&layout) {
            t.1 += Complex64::new(step[l.first], step[l.first + 1]);
            if l.with_frequency {
                let dw = step[l.first + 2];
                t.0 += dw;
                let sigma = frequency_sigma(residual_var, t.1.norm(), len);
                converged &= dw.abs() < (1e-4 * sigma).max(1e-10 * bin);
            }
        }
        if terms
            .iter()
            .zip(&start)
            .any(|(t, w0)| (t.0 - w0).abs() > 0.5 * bin || !t.0.is_finite())
        {
            return None;
        }
        if converged {
            if !real {
                return Some(
                    terms
                        .into_iter()
                        .map(|(omega, a)| Component::Exponential { omega, a })
                        .collect(),
                );
            }
            return Some(back_to_sinusoids(components, &terms, len));
        }
    }
    None
}

/// Folds the fitted exponential pairs back into sinusoids (in the order of `components`),
/// averaging the two members of each pair: `α − iβ = a + conj(b)` at `(ω_a − ω_b)/2`.
fn back_to_sinusoids(
    components: &[Component],
    terms: &[(f64, Complex64)],
    len: usize,
) -> Vec<Component> {
    let mut out = Vec::with_capacity(components.len());
    let mut next = 0;
    for c in components {
        if matches!(c, Component::Sinusoid { omega: 0.0, .. }) {
            out.push(Component::Sinusoid {
                omega: 0.0,
                alpha: terms[next].1.re,
                beta: 0.0,
            });
            next += 1;
        } else if matches!(c, Component::Sinusoid { omega: PI, .. }) {
            // Re(a e^{iπ n_c}) = Re a · cos(π n_c) − Im a · sin(π n_c), of which only the
            // sine exists for even N (n_c half-integer) and only the cosine for odd N.
            let a = terms[next].1;
            let (alpha, beta) = if len % 2 == 0 {
                (0.0, -a.im)
            } else {
                (a.re, 0.0)
            };
            out.push(Component::Sinusoid {
                omega: PI,
                alpha,
                beta,
            });
            next += 1;
        } else {
            let ((wa, a), (wb, b)) = (terms[next], terms[next + 1]);
            let c = a + b.conj();
            out.push(Component::Sinusoid {
                omega: 0.5 * (wa - wb),
                alpha: c.re,
                beta: -c.im,
            });
            next += 2;
        }
    }
    out
}

/// Cramér–Rao standard deviation (rad per sample) of the frequency of a line of amplitude
/// `a` in complex white noise of variance `var` over `len` samples: `√(6 var / (a² N³))`.
fn frequency_sigma(var: f64, a: f64, len: usize) -> f64 {
    let n = len as f64;
    (6.0 * var / (a * a * n * (n * n - 1.0))).sqrt()
}

/// The three Jacobian columns of a term `a e^{iω n_c}` as (coefficient, power of n_c):
/// `∂/∂Re a = e`, `∂/∂Im a = i e`, `∂/∂ω = i a n_c e`.
fn columns(a: Complex64) -> [(Complex64, u32); 3] {
    [
        (Complex64::new(1.0, 0.0), 0),
        (Complex64::new(0.0, 1.0), 0),
        (Complex64::new(0.0, 1.0) * a, 1),
    ]
}

#[cfg(test)]
mod tests {
    use super::*;

    use crate::engine::test_rng::SplitMix;

    /// Unweighted least squares of `Σ a_j e^{iω_j n_c}` to `z`, by Gauss–Newton on the
    /// full `2N × 3K` real Jacobian (solved by SVD), from `start` until the steps stop
    /// shrinking: an independent solve, with no closed-form kernel.
    fn direct_fit(z: &[Complex64], start: &[(f64, Complex64)]) -> Vec<(f64, Complex64)> {
        let len = z.len();
        let half = 0.5 * (len as f64 - 1.0);
        let k = start.len();
        let mut p = start.to_vec();
        for _ in 0..50 {
            let mut jac = DMatrix::<f64>::zeros(2 * len, 3 * k);
            let mut r = DVector::<f64>::zeros(2 * len);
            for n in 0..len {
                let x = n as f64 - half;
                let mut model = Complex64::new(0.0, 0.0);
                for (j, &(w, a)) in p.iter().enumerate() {
                    let e = Complex64::from_polar(1.0, w * x);
                    model += a * e;
                    let columns = [
                        e,
                        Complex64::new(0.0, 1.0) * e,
                        Complex64::new(0.0, x) * a * e,
                    ];
                    for (c, v) in columns.iter().enumerate() {
                        jac[(2 * n, 3 * j + c)] = v.re;
                        jac[(2 * n + 1, 3 * j + c)] = v.im;
                    }
                }
                let d = z[n] - model;
                r[2 * n] = d.re;
                r[2 * n + 1] = d.im;
            }
            let step = jac.svd(true, true).solve(&r, 1e-14).expect("an SVD");
            for (j, t) in p.iter_mut().enumerate() {
                t.1 += Complex64::new(step[3 * j], step[3 * j + 1]);
                t.0 += step[3 * j + 2];
            }
            if step.iter().skip(2).step_by(3).all(|dw| dw.abs() < 1e-15) {
                break;
            }
        }
        p
    }

    #[test]
    fn polish_reaches_the_direct_least_squares_solution() {
        let len = 512;
        let bin = TAU / len as f64;
        let sigma = 1e-3;
        let truth = [
            (0.61, Complex64::from_polar(1.0, 0.4)),
            (0.61 + 4.3 * bin, Complex64::from_polar(0.5, -2.0)),
            (-1.7, Complex64::from_polar(0.2, 1.0)),
        ];
        let half = 0.5 * (len as f64 - 1.0);
        let mut rng = SplitMix(99);
        let z: Vec<Complex64> = (0..len)
            .map(|n| {
                let x = n as f64 - half;
                let noise = Complex64::new(rng.normal(), rng.normal()) * (sigma / 2f64.sqrt());
                truth
                    .iter()
                    .map(|(w, a)| a * Complex64::from_polar(1.0, w * x))
                    .sum::<Complex64>()
                    + noise
            })
            .collect();
        // A start a few hundredths of a bin off, as the windowed estimate leaves it.
        let start: Vec<Component> = truth
            .iter()
            .enumerate()
            .map(|(j, &(omega, a))| Component::Exponential {
                omega: omega + 0.03 * (j as f64 - 1.0) * bin,
                a: a * 0.999,
            })
            .collect();
        let series = SeriesRef::complex(&z, 1.0, 0.0).unwrap();
        let polished =
            least_squares(series, &start, &PolishPlan::new(len)).expect("a converged polish");
        let direct = direct_fit(&z, &truth);
        for (c, &(w, a)) in polished.iter().zip(&direct) {
            let Component::Exponential { omega, a: got } = *c else {
                panic!("complex input gives exponentials");
            };
            // The polish stops when every frequency step is below 1e-4 of its Cramér–Rao
            // σ_ω = √(6σ²/(|a|² N³)) (Gauss–Newton on a noisy residual converges
            // linearly); 1e-3 σ_ω is ten times that. The amplitudes move with the
            // frequencies by at most a comparable fraction of their σ_a = σ/√N.
            let sigma_omega = frequency_sigma(sigma * sigma, a.norm(), len);
            let sigma_a = sigma / (len as f64).sqrt();
            assert!(
                (omega - w).abs() <= 1e-3 * sigma_omega,
                "{omega} vs {w}: σ_ω {sigma_omega:e}"
            );
            assert!((got - a).norm() <= 1e-2 * sigma_a, "{got} vs {a}");
        }
    }

    #[test]
    fn polish_of_exact_data_is_exact() {
        let len = 256;
        let bin = TAU / len as f64;
        let truth = [
            (0.3, Complex64::from_polar(2.0, 1.0)),
            (2.2, Complex64::from_polar(0.7, -0.5)),
        ];
        let half = 0.5 * (len as f64 - 1.0);
        let z: Vec<Complex64> = (0..len)
            .map(|n| {
                let x = n as f64 - half;
                truth
                    .iter()
                    .map(|(w, a)| a * Complex64::from_polar(1.0, w * x))
                    .sum()
            })
            .collect();
        let start: Vec<Component> = truth
            .iter()
            .map(|&(omega, a)| Component::Exponential {
                omega: omega + 0.01 * bin,
                a,
            })
            .collect();
        let polished = least_squares(
            SeriesRef::complex(&z, 1.0, 0.0).unwrap(),
            &start,
            &PolishPlan::new(len),
        )
        .expect("a converged polish");
        for (c, &(w, a)) in polished.iter().zip(&truth) {
            let Component::Exponential { omega, a: got } = *c else {
                panic!("complex input gives exponentials");
            };
            // Without noise the lines' own σ is zero: the polish stops at its floor
            // of 1e-10 bins, and the data (N-term sums of e^{iωn_c}) hold the
            // amplitudes to N ε.
            assert!((omega - w).abs() <= 1e-10 * bin, "{omega} vs {w}");
            assert!(
                (got - a).norm() <= 4.0 * len as f64 * f64::EPSILON * a.norm(),
                "{got} vs {a}"
            );
        }
    }
}
