//! Constant-step Adams–Bashforth–Moulton in PECE form.
//!
//! Source: Hairer, Nørsett & Wanner, *Solving ODE I*, Sect. III.1 (predictor–corrector
//! "PECE" mode, p. 360 of the 2nd ed.): predict with Adams–Bashforth of order k, evaluate,
//! correct with Adams–Moulton of order k, evaluate. The pair has order k.

use super::coefficients::{adams_bashforth, adams_moulton, MAX_ORDER, MIN_ORDER};
use super::starter::{gragg_bulirsch_stoer_step, StarterOptions};
use super::{OdeError, OdeSystem};

/// Options of [`Abm`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct AbmOptions {
    /// Order k of both the predictor and the corrector. By default, 10.
    pub order: usize,
    /// How the first k−1 steps are made. By default, [`StarterOptions::default`]
    /// (Gragg–Bulirsch–Stoer of order 16, two extrapolated steps per Adams step).
    pub starter: StarterOptions,
    /// Kahan-compensated accumulation of `y` (cuts the round-off random walk of long
    /// runs). By default, `true`.
    pub compensated: bool,
}

impl Default for AbmOptions {
    fn default() -> Self {
        AbmOptions {
            order: 10,
            starter: StarterOptions::default(),
            compensated: true,
        }
    }
}

/// `acc += Σ_i coefficients[i] · window[i·D .. (i+1)·D]`, with the dimension known at
/// compile time for the common sizes so the inner loop is unrolled.
fn combine(acc: &mut [f64], coefficients: &[f64], window: &[f64]) {
    fn fixed<const D: usize>(acc: &mut [f64], coefficients: &[f64], window: &[f64]) {
        let acc: &mut [f64; D] = acc.try_into().expect("dimension D");
        for (&c, f) in coefficients.iter().zip(window.chunks_exact(D)) {
            let f: &[f64; D] = f.try_into().expect("dimension D");
            for d in 0..D {
                acc[d] += c * f[d];
            }
        }
    }
    match acc.len() {
        1 => fixed::<1>(acc, coefficients, window),
        2 => fixed::<2>(acc, coefficients, window),
        4 => fixed::<4>(acc, coefficients, window),
        6 => fixed::<6>(acc, coefficients, window),
        dim => {
            for (&c, f) in coefficients.iter().zip(window.chunks_exact(dim)) {
                for (a, &fi) in acc.iter_mut().zip(f) {
                    *a += c * fi;
                }
            }
        }
    }
}

/// The predictor's sum Σ_i p_i f_i and the history part of the corrector's Σ_i c_i f_i
/// over a window of K derivatives of dimension D (`window[i·D + d]`, oldest first), both
/// known at compile time (fully unrolled); `FUSED` forms them with fused multiply-adds.
#[inline(always)]
fn window_sums<const D: usize, const K: usize, const FUSED: bool>(
    window: &[f64],
    predictor: &[f64; K],
    corrector: &[f64; K],
) -> ([f64; D], [f64; D]) {
    assert_eq!(window.len(), K * D, "a window of K derivatives");
    let mut predicted = [0.0; D];
    let mut corrected = [0.0; D];
    for i in 0..K {
        for d in 0..D {
            let f = window[i * D + d];
            if FUSED {
                predicted[d] = predictor[i].mul_add(f, predicted[d]);
                corrected[d] = corrector[i].mul_add(f, corrected[d]);
            } else {
                predicted[d] += predictor[i] * f;
                corrected[d] += corrector[i] * f;
            }
        }
    }
    (predicted, corrected)
}

/// [`window_sums`] for an order known at run time only.
#[inline(always)]
fn window_sums_any<const D: usize, const FUSED: bool>(
    window: &[f64],
    predictor: &[f64],
    corrector: &[f64],
) -> ([f64; D], [f64; D]) {
    let mut predicted = [0.0; D];
    let mut corrected = [0.0; D];
    for ((&cp, &cc), f) in predictor.iter().zip(corrector).zip(window.chunks_exact(D)) {
        for d in 0..D {
            if FUSED {
                predicted[d] = cp.mul_add(f[d], predicted[d]);
                corrected[d] = cc.mul_add(f[d], corrected[d]);
            } else {
                predicted[d] += cp * f[d];
                corrected[d] += cc * f[d];
            }
        }
    }
    (predicted, corrected)
}

/// A constant-step Adams–Bashforth–Moulton integrator bound to one system.
///
/// Time after `n` steps is `t0 + n·h` (computed from the step count, so it does not
/// accumulate round-off). [`Abm::step`] does not allocate.
#[derive(Debug, Clone)]
pub struct Abm<S: OdeSystem> {
    system: S,
    dim: usize,
    order: usize,
    t0: f64,
    h: f64,
    steps: u64,
    y: Vec<f64>,
    compensation: Vec<f64>,
    compensated: bool,
    /// Ring of the last `order` derivatives, stored twice (slot `s` at `s` and `s + order`)
    /// so that the last `order` of them are always contiguous, oldest first, at slots
    /// `newest + 1 ..= newest + order`: the step needs no modulo per slot.
    history: Vec<f64>,
    newest: usize,
    /// Adams–Bashforth coefficients in window order: `predictor[i]` multiplies the i-th
    /// oldest of the last `order` derivatives (f_{n−order+1+i}).
    predictor: Vec<f64>,
    /// Adams–Moulton coefficients in the same window order (entry 0, f_{n−order+1}, is 0),
    /// and the coefficient of the predicted derivative.
    corrector: Vec<f64>,
    corrector_new: f64,
    y_predicted: Vec<f64>,
    f_new: Vec<f64>,
    increment: Vec<f64>,
}

impl<S: OdeSystem> Abm<S> {
    /// Plans the integrator and fills its history: derives the coefficients exactly,
    /// makes `order − 1` self-starting steps, so that [`Abm::time`] is `t0 + (order−1)·h`
    /// on return.
    ///
    /// `h < 0` integrates backward.
    pub fn new(
        mut system: S,
        t0: f64,
        y0: &[f64],
        h: f64,
        options: AbmOptions,
    ) -> Result<Self, OdeError> {
        if !h.is_finite() || h == 0.0 {
            return Err(OdeError::InvalidStep { h });
        }
        if !t0.is_finite() {
            return Err(OdeError::InvalidStartTime { t0 });
        }
        let dim = system.dimension();
        if y0.len() != dim {
            return Err(OdeError::DimensionMismatch {
                len: y0.len(),
                dimension: dim,
            });
        }
        if let Some((index, &value)) = y0.iter().enumerate().find(|(_, v)| !v.is_finite()) {
            return Err(OdeError::NonFiniteState { index, value });
        }
        let order = options.order;
        if !(MIN_ORDER..=MAX_ORDER).contains(&order) {
            return Err(OdeError::UnsupportedOrder {
                order,
                min: MIN_ORDER,
                max: MAX_ORDER,
            });
        }
        options.starter.validate()?;
        let ab: Vec<f64> = adams_bashforth(order).iter().map(|r| r.to_f64()).collect();
        let am: Vec<f64> = adams_moulton(order).iter().map(|r| r.to_f64()).collect();
        // ab[j] multiplies f_{n−j}; am[0] multiplies f_{n+1}, am[j] f_{n+1−j}.
        let predictor = (0..order).map(|i| ab[order - 1 - i]).collect();
        let corrector = (0..order)
            .map(|i| if i == 0 { 0.0 } else { am[order - i] })
            .collect();
        let corrector_new = am[0];

        let mut history = vec![0.0; 2 * order * dim];
        let mut y = y0.to_vec();
        let mut f = vec![0.0; dim];
        let sub_h = h / options.starter.substeps as f64;
        for n in 0..order {
            let t = t0 + n as f64 * h;
            if n > 0 {
                for s in 0..options.starter.substeps {
                    let ts = t - h + s as f64 * sub_h;
                    gragg_bulirsch_stoer_step(
                        &mut system,
                        ts,
                        &mut y,
                        sub_h,
                        options.starter.extrapolation_rows,
                    );
                }
            }
            system.derivatives(t, &y, &mut f);
            if let Some(index) = f.iter().position(|v| !v.is_finite()) {
                return Err(OdeError::NonFiniteDerivative { index, t });
            }
            history[n * dim..(n + 1) * dim].copy_from_slice(&f);
            history[(n + order) * dim..(n + order + 1) * dim].copy_from_slice(&f);
        }
        Ok(Abm {
            system,
            dim,
            order,
            t0,
            h,
            steps: (order - 1) as u64,
            y,
            compensation: vec![0.0; dim],
            compensated: options.compensated,
            history,
            newest: order - 1,
            predictor,
            corrector,
            corrector_new,
            y_predicted: vec![0.0; dim],
            f_new: vec![0.0; dim],
            increment: vec![0.0; dim],
        })
    }

    /// One PECE step: `y_{n+1}`, and `f(t_{n+1}, y_{n+1})` enters the history.
    /// Both evaluations of `f` are at `t_{n+1}`.
    #[inline(always)]
    pub fn step(&mut self) {
        match self.dim {
            // Fixed sizes unroll the sums and turn the slice copies into moves.
            6 => self.step_fixed::<6, false>(),
            4 => self.step_fixed::<4, false>(),
            2 => self.step_fixed::<2, false>(),
            _ => self.step_any(),
        }
    }

    /// [`Abm::step`] with the predictor and corrector sums formed by fused multiply-adds
    /// (one rounding per term instead of two), and the system evaluated through
    /// [`OdeSystem::derivatives_fused`]. Meant to be inlined into code compiled with
    /// the `fma` target feature, where it is one instruction per term; elsewhere
    /// `f64::mul_add` is a slow library call.
    #[inline(always)]
    pub fn step_fused(&mut self) {
        match self.dim {
            6 => self.step_fixed::<6, true>(),
            4 => self.step_fixed::<4, true>(),
            2 => self.step_fixed::<2, true>(),
            _ => self.step_any(),
        }
    }

    /// [`Abm::step`] for a dimension known at compile time. The predictor's sum and the
    /// history part of the corrector's sum are formed in one pass before the evaluation
    /// (they do not depend on it), so only `β*_0·f_p` remains after it.
    #[inline(always)]
    fn step_fixed<const D: usize, const FUSED: bool>(&mut self) {
        let k = self.order;
        let t_new = self.t0 + (self.steps + 1) as f64 * self.h;
        let h = self.h;
        let first = (self.newest + 1) * D;
        let window = &self.history[first..first + k * D];
        let (predicted, corrected) = if k == 10 {
            // The default order, with the sums unrolled.
            window_sums::<D, 10, FUSED>(
                window,
                (&self.predictor[..]).try_into().expect("order 10"),
                (&self.corrector[..]).try_into().expect("order 10"),
            )
        } else {
            window_sums_any::<D, FUSED>(window, &self.predictor, &self.corrector)
        };
        let y: &mut [f64; D] = (&mut self.y[..]).try_into().expect("dimension D");
        let compensation: &mut [f64; D] = (&mut self.compensation[..])
            .try_into()
            .expect("dimension D");
        // Fused: the newest derivative reaches y_p through two fused multiply-adds (the
        // last of the window sum, then this one), and y_c below through one FMA and one
        // addition: the parts without it are formed first, off the step's critical path
        // (f_n → y_p → f_p → y_c → f_{n+1}).
        let y_predicted: [f64; D] = if FUSED {
            std::array::from_fn(|d| h.mul_add(predicted[d], y[d] - compensation[d]))
        } else {
            std::array::from_fn(|d| y[d] + (h * predicted[d] - compensation[d]))
        };
        let h_beta0 = h * self.corrector_new;
        let corrected_part: [f64; D] = if FUSED {
            std::array::from_fn(|d| h.mul_add(corrected[d], -compensation[d]))
        } else {
            [0.0; D]
        };
        // E
        let mut f_predicted = [0.0; D];
        if FUSED {
            self.system
                .derivatives_fused(t_new, &y_predicted, &mut f_predicted);
        } else {
            self.system
                .derivatives(t_new, &y_predicted, &mut f_predicted);
        }
        // C
        // Without compensation the compensation stays 0, and `y + (x − 0)` is `y + x`.
        for d in 0..D {
            let add = if FUSED {
                h_beta0.mul_add(f_predicted[d], corrected_part[d])
            } else {
                h * (self.corrector_new * f_predicted[d] + corrected[d]) - compensation[d]
            };
            let sum = y[d] + add;
            if self.compensated {
                compensation[d] = (sum - y[d]) - add;
            }
            y[d] = sum;
        }
        // E: the oldest slot (and its copy) receives f_{n+1}.
        self.newest = if self.newest + 1 == k {
            0
        } else {
            self.newest + 1
        };
        let slot = self.newest;
        let mut f_new = [0.0; D];
        if FUSED {
            self.system.derivatives_fused(t_new, &y[..], &mut f_new);
        } else {
            self.system.derivatives(t_new, &y[..], &mut f_new);
        }
        self.history[slot * D..(slot + 1) * D].copy_from_slice(&f_new);
        self.history[(slot + k) * D..(slot + k + 1) * D].copy_from_slice(&f_new);
        self.steps += 1;
    }

    fn step_any(&mut self) {
        let dim = self.dim;
        let k = self.order;
        let t_new = self.t0 + (self.steps + 1) as f64 * self.h;
        let h = self.h;
        let first = (self.newest + 1) * dim;
        // P: y_p = y_n + h Σ_j β_j f_{n-j}
        self.increment.fill(0.0);
        combine(
            &mut self.increment,
            &self.predictor,
            &self.history[first..first + k * dim],
        );
        for ((p, &y), (&inc, &c)) in self
            .y_predicted
            .iter_mut()
            .zip(&self.y)
            .zip(self.increment.iter().zip(&self.compensation))
        {
            *p = y + (h * inc - c);
        }
        // E
        self.system
            .derivatives(t_new, &self.y_predicted, &mut self.f_new);
        // C: y_{n+1} = y_n + h (β*_0 f_p + Σ_{j≥1} β*_j f_{n+1-j})
        for (acc, &fp) in self.increment.iter_mut().zip(&self.f_new) {
            *acc = self.corrector_new * fp;
        }
        combine(
            &mut self.increment,
            &self.corrector,
            &self.history[first..first + k * dim],
        );
        if self.compensated {
            for ((y, c), &inc) in self
                .y
                .iter_mut()
                .zip(self.compensation.iter_mut())
                .zip(&self.increment)
            {
                let add = h * inc - *c;
                let sum = *y + add;
                *c = (sum - *y) - add;
                *y = sum;
            }
        } else {
            for (y, &inc) in self.y.iter_mut().zip(&self.increment) {
                *y += h * inc;
            }
        }
        // E: the oldest slot (and its copy) receives f_{n+1}.
        self.newest = if self.newest + 1 == k {
            0
        } else {
            self.newest + 1
        };
        let slot = self.newest;
        let (y, history) = (&self.y, &mut self.history);
        let (low, high) = history.split_at_mut(k * dim);
        let target = &mut low[slot * dim..(slot + 1) * dim];
        self.system.derivatives(t_new, y, target);
        high[slot * dim..(slot + 1) * dim].copy_from_slice(target);
        self.steps += 1;
    }

    /// Makes `n` steps.
    pub fn step_n(&mut self, n: u64) {
        for _ in 0..n {
            self.step();
        }
    }

    /// The current state `y_n`.
    pub fn state(&self) -> &[f64] {
        &self.y
    }

    /// The current time `t0 + n·h`.
    pub fn time(&self) -> f64 {
        self.t0 + self.steps as f64 * self.h
    }

    /// Steps made since `t0` (the starter's `order − 1` included).
    pub fn step_count(&self) -> u64 {
        self.steps
    }

    /// The step `h` (negative when integrating backward).
    pub fn step_size(&self) -> f64 {
        self.h
    }

    /// The start time `t0`.
    pub fn start_time(&self) -> f64 {
        self.t0
    }

    /// The order of the method.
    pub fn order(&self) -> usize {
        self.order
    }

    /// The derivative `f(t_n, y_n)` of the current state (the corrector's final E).
    pub fn derivative(&self) -> &[f64] {
        let slot = self.newest;
        &self.history[slot * self.dim..(slot + 1) * self.dim]
    }

    /// The system.
    pub fn system(&self) -> &S {
        &self.system
    }

    /// The system, mutably (e.g. to read counters). Changing its dynamics mid-run
    /// invalidates the history.
    pub fn system_mut(&mut self) -> &mut S {
        &mut self.system
    }

    /// Consumes the integrator and returns the system.
    pub fn into_system(self) -> S {
        self.system
    }
}
