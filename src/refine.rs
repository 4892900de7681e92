//! Frequency refinement to machine precision.
//!
//! For a residual `r = f − Σ_{j≠k} (terms)`, the next frequency maximises the windowed
//! energy of `r` projected on the term's own basis: `E(ν) = |ψ(ν)|²` for complex input,
//! with `ψ(ν) = ⟨r, e^{iνt}⟩_χ`, and `E(ν) = c²/C + s²/S` for real input (the projection on
//! `{cos νt, sin νt}`, whose windowed Gram matrix is `diag(C, S)`). `ψ` is computed as
//! the projection of the data minus the closed-form overlaps of the other terms
//! ([`crate::window::HannWindow::overlap`]), so only the data sum is O(N).
//!
//! The maximum is found as the root of `dE/dν` by safeguarded Newton, with `E'` and `E''`
//! exact (forward-mode differentiation of the data sums and of the kernel). Maximising
//! `E` by comparing its values (golden section, parabolas) stalls at `√ε` relative,
//! because `E` is flat to second order at its peak; its derivative is not.

use crate::jet::Jet;
use crate::series::Samples;
use crate::window::HannWindow;
use num_complex::Complex64;
use std::f64::consts::TAU;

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

/// The windowed projections of one series, `φ(ω) = (1/N) Σ w_n f_n e^{−iω n_c}` with its
/// first two derivatives in ω (rad per sample).
pub(crate) struct Projector {
    len: usize,
    half: f64,
    block: usize,
    /// `g_n = w_n f_n / N`, `n_c g_n`, `n_c² g_n` (real parts).
    re: [Vec<f64>; 3],
    /// Imaginary parts, for complex input.
    im: Option<[Vec<f64>; 3]>,
}

fn moments(g: Vec<f64>, half: f64) -> [Vec<f64>; 3] {
    let g1: Vec<f64> = g
        .iter()
        .enumerate()
        .map(|(n, v)| v * (n as f64 - half))
        .collect();
    let g2: Vec<f64> = g1
        .iter()
        .enumerate()
        .map(|(n, v)| v * (n as f64 - half))
        .collect();
    [g, g1, g2]
}

impl Projector {
    /// Projector of `samples` weighted by `weights` (which must have the same length).
    pub fn new(weights: &[f64], samples: &Samples) -> Self {
        let len = weights.len();
        let half = 0.5 * (len as f64 - 1.0);
        let inv = 1.0 / len as f64;
        let (re, im) = match samples {
            Samples::Real(x) => (
                moments(
                    x.iter().zip(weights).map(|(x, w)| x * w * inv).collect(),
                    half,
                ),
                None,
            ),
            Samples::Complex(z) => (
                moments(
                    z.iter().zip(weights).map(|(z, w)| z.re * w * inv).collect(),
                    half,
                ),
                Some(moments(
                    z.iter().zip(weights).map(|(z, w)| z.im * w * inv).collect(),
                    half,
                )),
            ),
        };
        // Phasors are anchor × table with both factors from sin_cos, so no error accumulates;
        // a block near √N balances the two tables.
        let block = ((len as f64).sqrt() as usize)
            .next_power_of_two()
            .clamp(16, 4096);
        Self {
            len,
            half,
            block,
            re,
            im,
        }
    }

    /// `φ(ω)`, `φ'(ω)` and `φ''(ω)`.
    pub fn project(&self, omega: f64) -> ComplexJet {
        let b = self.block;
        let mut table_re = vec![0.0; b];
        let mut table_im = vec![0.0; b];
        for j in 0..b {
            let (s, c) = (omega * j as f64).sin_cos();
            table_re[j] = c;
            table_im[j] = -s;
        }
        // Sums S_k = Σ g_k,n e^{−iω n_c}, k = 0, 1, 2, as (re, im).
        let mut sums = [[0.0f64; 2]; 3];
        let mut start = 0;
        while start < self.len {
            let end = (start + b).min(self.len);
            let (s, c) = (omega * (start as f64 - self.half)).sin_cos();
            let anchor = (c, -s);
            let part = match &self.im {
                None => accumulate_real(
                    anchor,
                    &table_re[..end - start],
                    &table_im[..end - start],
                    [
                        &self.re[0][start..end],
                        &self.re[1][start..end],
                        &self.re[2][start..end],
                    ],
                ),
                Some(im) => accumulate_complex(
                    anchor,
                    &table_re[..end - start],
                    &table_im[..end - start],
                    [
                        &self.re[0][start..end],
                        &self.re[1][start..end],
                        &self.re[2][start..end],
                    ],
                    [&im[0][start..end], &im[1][start..end], &im[2][start..end]],
                ),
            };
            for k in 0..3 {
                sums[k][0] += part[k][0];
                sums[k][1] += part[k][1];
            }
            start = end;
        }
        // φ = S0, φ' = −i S1, φ'' = −S2.
        ComplexJet {
            re: Jet::new(sums[0][0], sums[1][1], -sums[2][0]),
            im: Jet::new(sums[0][1], -sums[1][0], -sums[2][1]),
        }
    }
}

const LANES: usize = 4;

/// One block of `Σ g_k e_n` for real `g`, with `e_n = anchor · table_j`.
#[inline(always)]
fn accumulate_real_body(
    anchor: (f64, f64),
    tr: &[f64],
    ti: &[f64],
    g: [&[f64]; 3],
) -> [[f64; 2]; 3] {
    let (ar, ai) = anchor;
    let mut acc = [[[0.0f64; LANES]; 2]; 3];
    let n = tr.len();
    let chunks = n / LANES;
    for c in 0..chunks {
        let o = c * LANES;
        for l in 0..LANES {
            let j = o + l;
            let er = ar * tr[j] - ai * ti[j];
            let ei = ar * ti[j] + ai * tr[j];
            for k in 0..3 {
                acc[k][0][l] += g[k][j] * er;
                acc[k][1][l] += g[k][j] * ei;
            }
        }
    }
    let mut out = [[0.0; 2]; 3];
    for j in chunks * LANES..n {
        let er = ar * tr[j] - ai * ti[j];
        let ei = ar * ti[j] + ai * tr[j];
        for k in 0..3 {
            out[k][0] += g[k][j] * er;
            out[k][1] += g[k][j] * ei;
        }
    }
    for k in 0..3 {
        for p in 0..2 {
            out[k][p] += acc[k][p].iter().sum::<f64>();
        }
    }
    out
}

/// One block of `Σ g_k e_n` for complex `g = gr + i gi`.
#[inline(always)]
fn accumulate_complex_body(
    anchor: (f64, f64),
    tr: &[f64],
    ti: &[f64],
    gr: [&[f64]; 3],
    gi: [&[f64]; 3],
) -> [[f64; 2]; 3] {
    let (ar, ai) = anchor;
    let mut acc = [[[0.0f64; LANES]; 2]; 3];
    let n = tr.len();
    let chunks = n / LANES;
    for c in 0..chunks {
        let o = c * LANES;
        for l in 0..LANES {
            let j = o + l;
            let er = ar * tr[j] - ai * ti[j];
            let ei = ar * ti[j] + ai * tr[j];
            for k in 0..3 {
                acc[k][0][l] += gr[k][j] * er - gi[k][j] * ei;
                acc[k][1][l] += gr[k][j] * ei + gi[k][j] * er;
            }
        }
    }
    let mut out = [[0.0; 2]; 3];
    for j in chunks * LANES..n {
        let er = ar * tr[j] - ai * ti[j];
        let ei = ar * ti[j] + ai * tr[j];
        for k in 0..3 {
            out[k][0] += gr[k][j] * er - gi[k][j] * ei;
            out[k][1] += gr[k][j] * ei + gi[k][j] * er;
        }
    }
    for k in 0..3 {
        for p in 0..2 {
            out[k][p] += acc[k][p].iter().sum::<f64>();
        }
    }
    out
}

#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2")]
unsafe fn accumulate_real_avx2(
    anchor: (f64, f64),
    tr: &[f64],
    ti: &[f64],
    g: [&[f64]; 3],
) -> [[f64; 2]; 3] {
    accumulate_real_body(anchor, tr, ti, g)
}

#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2")]
unsafe fn accumulate_complex_avx2(
    anchor: (f64, f64),
    tr: &[f64],
    ti: &[f64],
    gr: [&[f64]; 3],
    gi: [&[f64]; 3],
) -> [[f64; 2]; 3] {
    accumulate_complex_body(anchor, tr, ti, gr, gi)
}

fn accumulate_real(anchor: (f64, f64), tr: &[f64], ti: &[f64], g: [&[f64]; 3]) -> [[f64; 2]; 3] {
    #[cfg(target_arch = "x86_64")]
    if std::arch::is_x86_feature_detected!("avx2") {
        // SAFETY: the CPU supports AVX2 (checked just above).
        return unsafe { accumulate_real_avx2(anchor, tr, ti, g) };
    }
    accumulate_real_body(anchor, tr, ti, g)
}

fn accumulate_complex(
    anchor: (f64, f64),
    tr: &[f64],
    ti: &[f64],
    gr: [&[f64]; 3],
    gi: [&[f64]; 3],
) -> [[f64; 2]; 3] {
    #[cfg(target_arch = "x86_64")]
    if std::arch::is_x86_feature_detected!("avx2") {
        // SAFETY: the CPU supports AVX2 (checked just above).
        return unsafe { accumulate_complex_avx2(anchor, tr, ti, gr, gi) };
    }
    accumulate_complex_body(anchor, tr, ti, gr, gi)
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

/// The energy criterion `E(ν)` from `ψ(ν)` (see the module docs).
pub(crate) fn energy(window: &HannWindow, real: bool, psi: ComplexJet, nu: f64) -> Jet {
    if !real {
        return psi.re.square() + psi.im.square();
    }
    let g2 = window.overlap_jet(Jet::new(2.0 * nu, 2.0, 0.0));
    let one = Jet::constant(1.0);
    let cos_norm = (one + g2).scale(0.5);
    let sin_norm = (one - g2).scale(0.5);
    let c = psi.re;
    let s = -psi.im;
    let mut e = c.square() / cos_norm;
    if sin_norm.v > 1e-13 {
        e = e + s.square() / sin_norm;
    }
    e
}

/// The outcome of one refinement.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Refined {
    /// The frequency, rad per sample.
    pub omega: f64,
    /// The data projection `φ_f(ω)` (not the residual's).
    pub data_projection: Complex64,
    /// The energy of the residual at ω.
    pub energy: f64,
}

/// Search interval and starting point for one refinement, rad per sample.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Bracket {
    pub start: f64,
    pub lower: f64,
    pub upper: f64,
}

/// Finds the maximum of `E` in `bracket` by safeguarded Newton on `E'`.
pub(crate) fn maximize(
    projector: &Projector,
    window: &HannWindow,
    others: &[Component],
    real: bool,
    bracket: Bracket,
) -> Refined {
    let bin = TAU / window.len() as f64;
    let accept = 1e-10 * bin;
    let max_step = 0.25 * bin;
    let mut omega = bracket.start.clamp(bracket.lower, bracket.upper);
    let mut last = None;
    for _ in 0..60 {
        let phi = projector.project(omega);
        let model = model_projection(window, others, omega);
        let psi = ComplexJet {
            re: phi.re - model.re,
            im: phi.im - model.im,
        };
        let e = energy(window, real, psi, omega);
        let mut step = if e.d2 < 0.0 {
            -e.d1 / e.d2
        } else {
            // Not concave here: move uphill by a fraction of a bin.
            max_step.copysign(e.d1)
        };
        step = step.clamp(-max_step, max_step);
        let next = (omega + step).clamp(bracket.lower, bracket.upper);
        let taken = next - omega;
        last = Some(Refined {
            omega: next,
            data_projection: phi.taylor(taken),
            energy: e.v + taken * (e.d1 + 0.5 * taken * e.d2),
        });
        if taken.abs() <= accept {
            break;
        }
        omega = next;
    }
    last.expect("at least one iteration")
}

/// `Σ components(n)` at every sample, as complex values (real input: imaginary part 0).
/// Phasors are anchor × table, both from `sin_cos`, so the error does not grow with N.
pub(crate) fn synthesize(components: &[Component], len: usize) -> Vec<Complex64> {
    let half = 0.5 * (len as f64 - 1.0);
    let block = ((len as f64).sqrt() as usize)
        .next_power_of_two()
        .clamp(16, 4096);
    let mut out = vec![Complex64::new(0.0, 0.0); len];
    let mut table = vec![Complex64::new(0.0, 0.0); block];
    for c in components {
        let (omega, coefficient, real) = match *c {
            Component::Exponential { omega, a } => (omega, a, false),
            // α cos + β sin = Re((α − iβ) e^{iω n_c}).
            Component::Sinusoid { omega, alpha, beta } => {
                (omega, Complex64::new(alpha, -beta), true)
            }
        };
        for (j, t) in table.iter_mut().enumerate() {
            *t = Complex64::from_polar(1.0, omega * j as f64);
        }
        let mut start = 0;
        while start < len {
            let end = (start + block).min(len);
            let anchor = coefficient * Complex64::from_polar(1.0, omega * (start as f64 - half));
            for (o, t) in out[start..end].iter_mut().zip(&table) {
                let v = anchor * t;
                if real {
                    o.re += v.re;
                } else {
                    *o += v;
                }
            }
            start = end;
        }
    }
    out
}
