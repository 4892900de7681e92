//! The model: its terms in internal units (rad per sample, centred time), their
//! closed-form windowed projections ([`HannWindow::overlap`]) and their synthesis on the
//! samples.

use crate::engine::jet::Jet;
use crate::engine::window::HannWindow;
use crate::term::phase_advance;
use num_complex::Complex64;

/// A complex value with its first two derivatives.
#[derive(Debug, Clone, Copy, Default)]
pub(crate) struct ComplexJet {
    pub re: Jet,
    pub im: Jet,
}

impl ComplexJet {
    pub fn value(&self) -> Complex64 {
        Complex64::new(self.re.v, self.im.v)
    }
    /// The value at `x + h` from the second-order Taylor series at `x`.
    pub fn taylor(&self, h: f64) -> Complex64 {
        Complex64::new(
            self.re.v + h * (self.re.d1 + 0.5 * h * self.re.d2),
            self.im.v + h * (self.im.d1 + 0.5 * h * self.im.d2),
        )
    }
}

/// A term of the current model, in internal units (rad per sample, centred time).
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) enum Component {
    /// `a · e^{iω n_c}`.
    Exponential { omega: f64, a: Complex64 },
    /// `α cos(ω n_c) + β sin(ω n_c)`.
    Sinusoid { omega: f64, alpha: f64, beta: f64 },
}

impl Component {
    pub fn omega(&self) -> f64 {
        match *self {
            Component::Exponential { omega, .. } | Component::Sinusoid { omega, .. } => omega,
        }
    }

    /// `⟨component, e^{iνt}⟩_χ` at `ν`, closed form (value only).
    pub fn projection_value(&self, window: &HannWindow, nu: f64) -> Complex64 {
        match *self {
            Component::Exponential { omega, a } => a * window.overlap(nu - omega),
            Component::Sinusoid { omega, alpha, beta } => {
                let minus = window.overlap(nu - omega);
                let plus = window.overlap(nu + omega);
                Complex64::new(0.5 * alpha * (minus + plus), -0.5 * beta * (minus - plus))
            }
        }
    }

    /// `⟨component, e^{iνt}⟩_χ` as a function of `ν` (with derivatives), closed form.
    pub fn projection(&self, window: &HannWindow, nu: f64) -> ComplexJet {
        match *self {
            Component::Exponential { omega, a } => {
                let g = window.overlap_jet(Jet::new(nu - omega, 1.0, 0.0));
                ComplexJet {
                    re: g.scale(a.re),
                    im: g.scale(a.im),
                }
            }
            Component::Sinusoid { omega, alpha, beta } => {
                let minus = window.overlap_jet(Jet::new(nu - omega, 1.0, 0.0));
                let plus = window.overlap_jet(Jet::new(nu + omega, 1.0, 0.0));
                // cos → ½[G(ν−ω) + G(ν+ω)], sin → (1/2i)[G(ν−ω) − G(ν+ω)].
                ComplexJet {
                    re: (minus + plus).scale(0.5 * alpha),
                    im: (minus - plus).scale(-0.5 * beta),
                }
            }
        }
    }
}

/// Sum of the closed-form projections of `components` at `nu`.
pub(crate) fn model_projection(
    window: &HannWindow,
    components: &[Component],
    nu: f64,
) -> ComplexJet {
    let mut acc = ComplexJet::default();
    for c in components {
        let p = c.projection(window, nu);
        acc.re = acc.re + p.re;
        acc.im = acc.im + p.im;
    }
    acc
}

/// `Σ components(n)` at every sample, as (real parts, imaginary parts); for sinusoids
/// only the real part is filled. Phasors are anchor × table, both from `sin_cos`, so the
/// error does not grow with N.
pub(crate) fn synthesize(components: &[Component], len: usize) -> (Vec<f64>, Vec<f64>) {
    let half = 0.5 * (len as f64 - 1.0);
    let block = ((len as f64).sqrt() as usize)
        .next_power_of_two()
        .clamp(16, 4096);
    let mut out_re = vec![0.0; len];
    let mut out_im = vec![0.0; len];
    let mut table_re = vec![0.0; block];
    let mut table_im = vec![0.0; block];
    for c in components {
        let (omega, coefficient, real) = match *c {
            Component::Exponential { omega, a } => (omega, a, false),
            // α cos + β sin = Re((α − iβ) e^{iω n_c}).
            Component::Sinusoid { omega, alpha, beta } => {
                (omega, Complex64::new(alpha, -beta), true)
            }
        };
        for j in 0..block {
            let (s, c) = phase_advance(omega, j as f64).sin_cos();
            table_re[j] = c;
            table_im[j] = s;
        }
        let mut start = 0;
        while start < len {
            let end = (start + block).min(len);
            let a =
                coefficient * Complex64::from_polar(1.0, phase_advance(omega, start as f64 - half));
            let (ar, ai) = (a.re, a.im);
            let m = end - start;
            for ((o, tr), ti) in out_re[start..end]
                .iter_mut()
                .zip(&table_re[..m])
                .zip(&table_im[..m])
            {
                *o += ar * tr - ai * ti;
            }
            if !real {
                for ((o, tr), ti) in out_im[start..end]
                    .iter_mut()
                    .zip(&table_re[..m])
                    .zip(&table_im[..m])
                {
                    *o += ar * ti + ai * tr;
                }
            }
            start = end;
        }
    }
    (out_re, out_im)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn synthesis_and_closed_form_projections_match_direct_sums() {
        let len = 300;
        let half = 0.5 * (len as f64 - 1.0);
        let window = HannWindow::new(2, len);
        let components = [
            Component::Exponential {
                omega: 0.37,
                a: Complex64::from_polar(1.2, -0.8),
            },
            Component::Sinusoid {
                omega: 2.9,
                alpha: 0.4,
                beta: -0.25,
            },
        ];
        for c in &components {
            let (re, im) = synthesize(std::slice::from_ref(c), len);
            let samples: Vec<Complex64> = (0..len)
                .map(|n| {
                    let x = n as f64 - half;
                    match *c {
                        Component::Exponential { omega, a } => {
                            a * Complex64::from_polar(1.0, omega * x)
                        }
                        Component::Sinusoid { omega, alpha, beta } => Complex64::new(
                            alpha * (omega * x).cos() + beta * (omega * x).sin(),
                            0.0,
                        ),
                    }
                })
                .collect();
            // Each sample is a product of two phasors from sin_cos (a few ε each) against
            // one from an angle |ω n_c| ≤ π N/2 rounded once: N ε bounds the difference.
            let sample_tolerance = len as f64 * f64::EPSILON * 2.0;
            for (n, s) in samples.iter().enumerate() {
                let got = Complex64::new(re[n], im[n]);
                assert!((got - s).norm() <= sample_tolerance, "n={n}: {got} vs {s}");
            }
            for nu in [0.37, 0.5, -2.9, 2.9, 1.0] {
                let direct: Complex64 = samples
                    .iter()
                    .zip(window.weights())
                    .enumerate()
                    .map(|(n, (s, w))| s * *w * Complex64::from_polar(1.0, -nu * (n as f64 - half)))
                    .sum::<Complex64>()
                    / len as f64;
                let closed = c.projection_value(&window, nu);
                let jet = c.projection(&window, nu);
                // The direct sum: N terms with phasor angles rounded to N ε.
                let tolerance = 4.0 * len as f64 * f64::EPSILON;
                assert!(
                    (closed - direct).norm() <= tolerance,
                    "ν={nu}: {closed} vs {direct}"
                );
                assert!((jet.value() - closed).norm() <= 4.0 * f64::EPSILON);
            }
        }
    }
}
