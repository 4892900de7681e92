//! Two-sample recovery of frequencies above the Nyquist limit (Laskar 2004, as used by
//! Noyelles, Lemaître & Vienne 2008, Sect. 4.2, eqs. 56–62 \[equ:nu1–equ:k11\]).
//!
//! # The method
//! The same signal is sampled twice, with close steps `h1` and `h2` (the paper: `h1 = 848·h`,
//! `h2 = 864·h`, `h = 1.6e-4 yr`). In cycles per time unit, a line of true frequency `ν`
//! appears as
//!
//! ```text
//! ν1 = ν + k1/h1        (paper eq. 56 [equ:nu1])
//! ν2 = ν + k2/h2        (paper eq. 57 [equ:nu2])
//! ```
//!
//! for unknown integers `k1`, `k2`. Subtracting gives `(ν2 − ν1)·h2 = k2 − k1·h2/h1`
//! (eq. 58 \[equ:diff1\]) and `ν2·h2 − ν1·h1 = ν·(h2 − h1) + k2 − k1`
//! (eq. 59 \[equ:diff2\]). With `[x]` the nearest integer and `m = [ν·(h2 − h1)]` (the
//! *branch*), `k2 − k1 = [ν2·h2 − ν1·h1] − m` (eq. 60 \[equ:diff3\] is the case `m = 0`).
//! Putting `k2 = k1 + [ν2h2 − ν1h1] − m` into eq. 58:
//!
//! ```text
//! k1 = h1/(h1 − h2) · ((ν2 − ν1)·h2 − [ν2·h2 − ν1·h1] + m)
//! k2 = h2/(h1 − h2) · ((ν2 − ν1)·h1 − [ν2·h2 − ν1·h1] + m)
//! ```
//!
//! **Paper typo.** The paper's eq. 61 \[equ:k1\] reads `k1 = h2/(h1 − h2)·(…)`: the sign
//! (the `h1 − h2` denominator) is right, but the prefactor must be `h1`, not `h2`. With the
//! printed form `k1` comes out as `(h2/h1)·k1 = 1.0189·k1`, never an integer. Used without
//! rounding, it reproduces the paper's "15.6612 days" for the third term of its
//! Table 11 \[tab:P\] (T1 = 1.25952 y, T2 = 0.83097 y); the correct form gives
//! k1 = −3.000 and 15.946 days, Titan's orbital period λ6 (the integration test
//! `alias::paper_table_p_*` checks both).
//!
//! **The next branch (paper eq. 62 \[equ:k11\]).** If `|ν·(h2 − h1)| ≥ 1/2`, then
//! `m = ±1, …`. The paper's eq. 62 adds 1 to `k1`; the correct shift, from the formula
//! above, is `Δk1 = m·h1/(h1 − h2)` and `Δk2 = m·h2/(h1 − h2)`, which moves `ν` by
//! `m/(h2 − h1)`. When `h1/(h2 − h1)` is an integer (848/16 = 53 in the paper), both
//! samples lie on the common grid of step `h2 − h1` and **every branch gives exact
//! integers**: the data cannot choose, and branch 0 is the only one inside the validity
//! limit. Otherwise the other branches leave a non-integer `k1` and are rejected by the
//! integer test. Both cases are reported ([`AliasBranch::consistent`],
//! [`AliasReport::branches_indistinguishable`]).
//! (The paper's "5.22008 days" for term 5 of σ, Table 14 \[tab:sig\], is `2π/55.1128`
//! rad/d plus `54/h1` cycles/d: rad and cycles mixed; see `tests/alias.rs`.)
//! The validity limit `|ν·(h2 − h1)| < 1/2` means periods longer than `2·|h2 − h1|`
//! (1.87 days for the paper's steps; the paper's "0.54 d⁻¹ … 11.75 days" reads the
//! limit in cycles as if it were in rad, which is 2π too strict).
//!
//! **Acceptance.** `(ν2 − ν1)·h2` is one real number for two integers, so the fractional
//! parts of `k1` and `k2` computed above are equal up to round-off: the distance of `k1`
//! from its nearest integer is the test that the pairing is right. It is accepted when it is
//! within `n_sigma` standard errors (propagated from the two frequency errors, amplified by
//! `h1·h2/|h1 − h2|`), floored by [`AliasBuilder::integer_tolerance`].
//!
//! # Pairing by amplitude and phase, at a common epoch
//! Lines are paired by amplitude and phase, never by frequency (an aliased line has a
//! different frequency in each sample). At the sample times `t_n = t0 + n·h1`,
//! `cos(2π(ν + k1/h1)(t_n − t₀) + φ) = cos(2πν(t_n − t₀) + φ)` only when `k1·(t0 − t₀)/h1`
//! is an integer, i.e. when the phase origin `t₀` is **a sample time of that series**.
//! A phase referred to any other origin with the aliased frequency is off by
//! `2π·k1·(t₀ − t0)/h1`. So each decomposition's phases are first moved, with its own
//! (aliased) frequency, to its own first sample `t0`, where aliased and true phases agree.
//! If both series start at the same `t0` (the paper's case: both start at the origin of the
//! analysis, and Table 9 \[tab:Ptits1\] shows 144.00° in both), those phases are compared
//! directly; otherwise the second is carried to the first `t0` with the recovered true
//! frequency of the candidate pair. Recovered phases are then referred to the requested
//! origin with the **true** frequency.
//!
//! For a real series a line is detected at `|ν + k/h|`: when `ν + k/h < 0` the cosine is
//! mirrored and its phase negated. Each pairing is therefore tried with the second line both
//! as detected and mirrored (`(−ν2, −φ2)`); the first line's sign is fixed, and a negative
//! recovered frequency is flipped at the end (negating `ν`, `φ`, `k1`, `k2`).

use crate::error::{Error, Result};
use crate::term::{wrap_phase, Decomposition, SignalKind};
use std::f64::consts::TAU;

/// Options of the alias recovery, validated by [`AliasBuilder::build`].
#[derive(Debug, Clone, PartialEq)]
pub struct AliasOptions {
    n_sigma: f64,
    amplitude_tolerance: f64,
    phase_tolerance: f64,
    integer_tolerance: f64,
    phase_origin: Option<f64>,
    max_branch: u32,
}

impl Default for AliasOptions {
    fn default() -> Self {
        Self {
            n_sigma: 3.0,
            amplitude_tolerance: 1e-3,
            phase_tolerance: 1e-2,
            integer_tolerance: 1e-3,
            phase_origin: None,
            max_branch: 1,
        }
    }
}

/// Builds [`AliasOptions`]. Every setter documents its default; [`build`](Self::build)
/// validates them all at once.
#[derive(Debug, Clone, Default)]
pub struct AliasBuilder {
    options: AliasOptions,
}

impl AliasBuilder {
    /// Number of standard errors allowed in the amplitude, phase and integer tests.
    /// By default, 3. Must be finite and > 0.
    pub fn n_sigma(mut self, n: f64) -> Self {
        self.options.n_sigma = n;
        self
    }
    /// Floor of the amplitude test, relative to the larger amplitude of the pair.
    /// By default, 1e-3. Must be in (0, 1).
    pub fn amplitude_tolerance(mut self, relative: f64) -> Self {
        self.options.amplitude_tolerance = relative;
        self
    }
    /// Floor of the phase test, rad. By default, 1e-2. Must be in (0, π).
    pub fn phase_tolerance(mut self, rad: f64) -> Self {
        self.options.phase_tolerance = rad;
        self
    }
    /// Floor of the integer test: the largest accepted distance of `k1` from an integer.
    /// By default, 1e-3. Must be in (0, 0.25].
    pub fn integer_tolerance(mut self, distance: f64) -> Self {
        self.options.integer_tolerance = distance;
        self
    }
    /// Time to which recovered phases refer. By default, the phase origin of the first
    /// decomposition.
    pub fn phase_origin(mut self, t: f64) -> Self {
        self.options.phase_origin = Some(t);
        self
    }
    /// Largest `|m|` of the other branches `[ν(h2 − h1)] = m` that are reported as
    /// alternatives. By default, 1 (the paper's eq. 62 \[equ:k11\]). At most 16.
    pub fn max_branch(mut self, m: u32) -> Self {
        self.options.max_branch = m;
        self
    }

    /// Validates the options.
    pub fn build(self) -> Result<AliasOptions> {
        let o = self.options;
        let bad = |what: &str, v: f64, why: &str| Error::Alias {
            reason: format!("option {what} = {v}: {why}"),
        };
        if !(o.n_sigma.is_finite() && o.n_sigma > 0.0) {
            return Err(bad("n_sigma", o.n_sigma, "must be finite and > 0"));
        }
        if !(o.amplitude_tolerance > 0.0 && o.amplitude_tolerance < 1.0) {
            return Err(bad(
                "amplitude_tolerance",
                o.amplitude_tolerance,
                "must be in (0, 1)",
            ));
        }
        if !(o.phase_tolerance > 0.0 && o.phase_tolerance < std::f64::consts::PI) {
            return Err(bad(
                "phase_tolerance",
                o.phase_tolerance,
                "must be in (0, π) rad",
            ));
        }
        if !(o.integer_tolerance > 0.0 && o.integer_tolerance <= 0.25) {
            return Err(bad(
                "integer_tolerance",
                o.integer_tolerance,
                "must be in (0, 0.25]",
            ));
        }
        if let Some(t) = o.phase_origin {
            if !t.is_finite() {
                return Err(bad("phase_origin", t, "must be finite"));
            }
        }
        if o.max_branch > 16 {
            return Err(bad("max_branch", o.max_branch as f64, "must be at most 16"));
        }
        Ok(o)
    }
}

impl AliasOptions {
    /// A builder with every option at its default.
    pub fn builder() -> AliasBuilder {
        AliasBuilder::default()
    }
}

/// The solution of the two relations for one branch `m = [ν(h2 − h1)]`.
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct AliasBranch {
    /// The branch `m`.
    pub branch: i64,
    /// `k1`, rounded.
    pub k1: i64,
    /// `k2`, rounded.
    pub k2: i64,
    /// `k1` as computed minus its nearest integer.
    pub k1_residual: f64,
    /// `k2` as computed minus its nearest integer (equal to `k1_residual` up to round-off,
    /// see the module docs).
    pub k2_residual: f64,
    /// True angular frequency, rad per time unit.
    pub frequency: f64,
    /// True frequency in cycles per time unit.
    pub frequency_cycles: f64,
    /// Period `2π/ν`, time units (infinite for ν = 0).
    #[cfg_attr(feature = "serde", serde(with = "crate::term::non_finite_as_null"))]
    pub period: f64,
    /// `|ν·(h2 − h1)| < 1/2`: inside the validity limit of the method.
    pub within_validity_limit: bool,
    /// The integers pass the integer test and `[ν(h2 − h1)] = m` holds.
    pub consistent: bool,
}

/// One physical line found in both samples.
#[derive(Debug, Clone, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct AliasedLine {
    /// Index of the term in the first decomposition.
    pub first_index: usize,
    /// Index of the term in the second decomposition.
    pub second_index: usize,
    /// Amplitude in the first decomposition.
    pub amplitude: f64,
    /// Amplitude in the second decomposition.
    pub amplitude_second: f64,
    /// Phase of the true line (rad) at [`AliasReport::phase_origin`], for the sign of
    /// `solution.frequency`.
    pub phase: f64,
    /// Detected frequency in the first sample, rad per time unit, with the sign used in
    /// `ν1 = ν + k1/h1`.
    pub first_frequency: f64,
    /// Detected frequency in the second sample, rad per time unit, signed likewise.
    pub second_frequency: f64,
    /// For a real series: the second line was mirrored (`−ν2`, `−φ2`) to match the first.
    pub second_mirrored: bool,
    /// The accepted branch (0 unless only another branch is consistent).
    pub solution: AliasBranch,
    /// Standard error of the true frequency, rad per time unit.
    #[cfg_attr(feature = "serde", serde(with = "crate::term::non_finite_as_null"))]
    pub frequency_sigma: f64,
    /// The threshold the integer residual was compared with.
    pub integer_threshold: f64,
    /// `k1 ≠ 0` or `k2 ≠ 0`: the line was aliased in at least one sample.
    pub aliased: bool,
    /// The other branches `m = ±1, …` (paper eq. 62 \[equ:k11\]), consistent or not.
    pub alternatives: Vec<AliasBranch>,
    /// Relative amplitude difference `|A1 − A2|/max(A1, A2)` (NaN when both are zero).
    #[cfg_attr(feature = "serde", serde(with = "crate::term::non_finite_as_null"))]
    pub amplitude_mismatch: f64,
    /// Phase difference at the common epoch, rad.
    pub phase_mismatch: f64,
}

/// A pair that matched in amplitude and phase but failed the integer test.
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct RejectedPair {
    /// Index in the first decomposition.
    pub first_index: usize,
    /// Index in the second decomposition.
    pub second_index: usize,
    /// Distance of `k1` from its nearest integer.
    pub k1_residual: f64,
    /// The threshold it exceeded.
    pub integer_threshold: f64,
}

/// The result of [`recover`].
#[derive(Debug, Clone, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct AliasReport {
    /// Paired lines, in the order of the first decomposition.
    pub lines: Vec<AliasedLine>,
    /// Terms of the first decomposition left without a partner.
    pub unpaired_first: Vec<usize>,
    /// Terms of the second decomposition left without a partner.
    pub unpaired_second: Vec<usize>,
    /// Amplitude-and-phase matches that failed the integer test.
    pub rejected: Vec<RejectedPair>,
    /// Step of the first series, `h1`.
    pub h1: f64,
    /// Step of the second series, `h2`.
    pub h2: f64,
    /// Highest recoverable frequency `1/(2|h2 − h1|)`, cycles per time unit.
    pub validity_limit_cycles: f64,
    /// The same in rad per time unit, `π/|h2 − h1|`.
    pub validity_limit_rad: f64,
    /// Shortest recoverable period `2|h2 − h1|`.
    pub shortest_period: f64,
    /// `h1/(h2 − h1)` is an integer: the branches `m ≠ 0` also give exact integers and
    /// cannot be told apart from branch 0 by these data.
    pub branches_indistinguishable: bool,
    /// Time to which [`AliasedLine::phase`] refers.
    pub phase_origin: f64,
}

/// One term as seen at the first sample time of its own series.
#[derive(Debug, Clone, Copy)]
struct GridTerm {
    frequency_cycles: f64,
    sigma_cycles: f64,
    amplitude: f64,
    amplitude_sigma: f64,
    phase: f64,
    phase_sigma: f64,
}

fn grid_terms(d: &Decomposition) -> Vec<GridTerm> {
    let at_start = d.with_phase_origin(d.t0);
    at_start
        .terms
        .iter()
        .map(|k| GridTerm {
            frequency_cycles: k.frequency / TAU,
            sigma_cycles: k.frequency_sigma / TAU,
            amplitude: k.amplitude,
            amplitude_sigma: k.amplitude_sigma,
            phase: k.phase,
            phase_sigma: k.phase_sigma,
        })
        .collect()
}

fn validate(first: &Decomposition, second: &Decomposition) -> Result<()> {
    let bad = |reason: String| Err(Error::Alias { reason });
    if first.kind != second.kind {
        return bad(format!(
            "the two decompositions are of different kinds ({:?} and {:?})",
            first.kind, second.kind
        ));
    }
    for (which, d) in [("first", first), ("second", second)] {
        if !(d.dt.is_finite() && d.dt > 0.0) {
            return bad(format!("{which} decomposition: dt = {} is not > 0", d.dt));
        }
        if !d.t0.is_finite() || !d.phase_origin.is_finite() {
            return bad(format!(
                "{which} decomposition: t0 = {} or phase_origin = {} is not finite",
                d.t0, d.phase_origin
            ));
        }
        for (i, k) in d.terms.iter().enumerate() {
            let fields = [
                ("frequency", k.frequency),
                ("amplitude", k.amplitude),
                ("phase", k.phase),
                ("frequency_sigma", k.frequency_sigma),
                ("amplitude_sigma", k.amplitude_sigma),
                ("phase_sigma", k.phase_sigma),
            ];
            if let Some((name, v)) = fields.iter().find(|(_, v)| !v.is_finite()) {
                return bad(format!("{which} decomposition, term {i}: {name} = {v}"));
            }
        }
    }
    let (h1, h2) = (first.dt, second.dt);
    if ((h2 - h1) / h1).abs() < 1e-12 {
        return bad(format!(
            "the steps are equal (h1 = {h1}, h2 = {h2}): two samples with the same step carry no alias information"
        ));
    }
    Ok(())
}

/// One candidate pair, in cycles per time unit, with the steps and the integer threshold.
#[derive(Debug, Clone, Copy)]
struct Pair {
    nu1: f64,
    nu2: f64,
    sigma1: f64,
    sigma2: f64,
    h1: f64,
    h2: f64,
    threshold: f64,
}

/// Solves the two relations for branch `m` (see the module docs for the formulas).
fn solve_branch(p: &Pair, m: i64) -> AliasBranch {
    let Pair {
        nu1,
        nu2,
        sigma1,
        sigma2,
        h1,
        h2,
        threshold,
    } = *p;
    let d = (nu2 * h2 - nu1 * h1).round();
    let inner_h2 = (nu2 - nu1) * h2 - d + m as f64;
    let inner_h1 = (nu2 - nu1) * h1 - d + m as f64;
    let k1_raw = h1 / (h1 - h2) * inner_h2;
    let k2_raw = h2 / (h1 - h2) * inner_h1;
    let (k1, k2) = (k1_raw.round(), k2_raw.round());
    // Two estimates of ν, one per sample; weighted by their variances when known.
    let est1 = nu1 - k1 / h1;
    let est2 = nu2 - k2 / h2;
    let nu = if sigma1 > 0.0 && sigma2 > 0.0 {
        let (w1, w2) = (1.0 / (sigma1 * sigma1), 1.0 / (sigma2 * sigma2));
        (w1 * est1 + w2 * est2) / (w1 + w2)
    } else {
        0.5 * (est1 + est2)
    };
    let k1_residual = k1_raw - k1;
    let k2_residual = k2_raw - k2;
    let branch_check = (nu * (h2 - h1)).round() as i64 == m;
    AliasBranch {
        branch: m,
        k1: k1 as i64,
        k2: k2 as i64,
        k1_residual,
        k2_residual,
        frequency: nu * TAU,
        frequency_cycles: nu,
        period: 1.0 / nu,
        within_validity_limit: (nu * (h2 - h1)).abs() < 0.5,
        consistent: k1_residual.abs() <= threshold
            && k2_residual.abs() <= threshold
            && branch_check,
    }
}

fn flip(b: AliasBranch) -> AliasBranch {
    AliasBranch {
        k1: -b.k1,
        k2: -b.k2,
        k1_residual: -b.k1_residual,
        k2_residual: -b.k2_residual,
        frequency: -b.frequency,
        frequency_cycles: -b.frequency_cycles,
        period: -b.period,
        ..b
    }
}

/// Pairs the lines of two decompositions of the same signal sampled with steps
/// `h1 = first.dt` and `h2 = second.dt`, and recovers the true frequency of every pair.
///
/// See the module docs for the method, the branch ambiguity and the phase convention.
/// A pair whose integer threshold reaches 1/2 (frequencies too uncertain for the integer
/// test to mean anything) is never accepted; its terms are reported as unpaired.
/// Errors ([`Error::Alias`]) when the kinds differ, the steps are equal, or a value is not
/// finite.
pub fn recover(
    first: &Decomposition,
    second: &Decomposition,
    options: &AliasOptions,
) -> Result<AliasReport> {
    validate(first, second)?;
    let (h1, h2) = (first.dt, second.dt);
    let g1 = grid_terms(first);
    let g2 = grid_terms(second);
    let real = first.kind == SignalKind::Real;
    let n = options.n_sigma;
    let dt0 = second.t0 - first.t0;
    // ∂k1/∂(ν2 − ν1) = h1·h2/(h1 − h2), in cycles.
    let k_gain = (h1 * h2 / (h1 - h2)).abs();

    struct Candidate {
        score: f64,
        line: AliasedLine,
    }
    let mut candidates: Vec<Candidate> = Vec::new();
    let mut rejected = Vec::new();
    for (i, a) in g1.iter().enumerate() {
        for (j, b) in g2.iter().enumerate() {
            let amp_scale = a.amplitude.max(b.amplitude);
            let amp_tol = (n * a.amplitude_sigma.hypot(b.amplitude_sigma))
                .max(options.amplitude_tolerance * amp_scale);
            let amp_diff = (a.amplitude - b.amplitude).abs();
            if amp_diff > amp_tol {
                continue;
            }
            let mirrors: &[bool] = if real { &[false, true] } else { &[false] };
            for &mirrored in mirrors {
                let s = if mirrored { -1.0 } else { 1.0 };
                let nu2 = s * b.frequency_cycles;
                let phi2 = s * b.phase;
                let sigma_k = k_gain * a.sigma_cycles.hypot(b.sigma_cycles);
                let threshold = (n * sigma_k).max(options.integer_tolerance);
                let pair = Pair {
                    nu1: a.frequency_cycles,
                    nu2,
                    sigma1: a.sigma_cycles,
                    sigma2: b.sigma_cycles,
                    h1,
                    h2,
                    threshold,
                };
                let main = solve_branch(&pair, 0);
                // Phase of the second line carried back to the first series' start.
                let phi2_at_t0 = phi2 - TAU * main.frequency_cycles * dt0;
                let phase_diff = wrap_phase(a.phase - phi2_at_t0).abs();
                let sigma_nu = a.sigma_cycles.min(b.sigma_cycles);
                let phase_sigma = a
                    .phase_sigma
                    .hypot(b.phase_sigma)
                    .hypot(TAU * sigma_nu * dt0.abs());
                let phase_tol = (n * phase_sigma).max(options.phase_tolerance);
                if phase_diff > phase_tol {
                    continue;
                }
                let mut alternatives = Vec::new();
                for m in 1..=options.max_branch as i64 {
                    for mm in [m, -m] {
                        alternatives.push(solve_branch(&pair, mm));
                    }
                }
                // Branch 0 when it passes; otherwise the smallest |m| that does.
                let solution = if main.consistent {
                    main
                } else if let Some(alt) = alternatives.iter().find(|b| b.consistent) {
                    *alt
                } else {
                    if threshold < 0.5 {
                        rejected.push(RejectedPair {
                            first_index: i,
                            second_index: j,
                            k1_residual: main.k1_residual,
                            integer_threshold: threshold,
                        });
                    }
                    continue;
                };
                if threshold >= 0.5 {
                    // The integer test cannot fail: the frequencies are too uncertain.
                    continue;
                }
                let score = (amp_diff / amp_tol).powi(2)
                    + (phase_diff / phase_tol).powi(2)
                    + (solution.k1_residual / threshold).powi(2);
                let sigma_nu_true = if a.sigma_cycles > 0.0 && b.sigma_cycles > 0.0 {
                    1.0 / (a.sigma_cycles.powi(-2) + b.sigma_cycles.powi(-2)).sqrt()
                } else {
                    a.sigma_cycles.max(b.sigma_cycles)
                };
                candidates.push(Candidate {
                    score,
                    line: AliasedLine {
                        first_index: i,
                        second_index: j,
                        amplitude: a.amplitude,
                        amplitude_second: b.amplitude,
                        phase: a.phase, // at first.t0 for now
                        first_frequency: a.frequency_cycles * TAU,
                        second_frequency: nu2 * TAU,
                        second_mirrored: mirrored,
                        solution,
                        frequency_sigma: sigma_nu_true * TAU,
                        integer_threshold: threshold,
                        aliased: solution.k1 != 0 || solution.k2 != 0,
                        alternatives: alternatives
                            .into_iter()
                            .filter(|b| b.branch != solution.branch)
                            .chain((solution.branch != 0).then_some(main))
                            .collect(),
                        amplitude_mismatch: amp_diff / amp_scale,
                        phase_mismatch: phase_diff,
                    },
                });
            }
        }
    }

    // Greedy assignment, best score first; each term is used once.
    candidates.sort_by(|a, b| a.score.total_cmp(&b.score));
    let mut used1 = vec![false; g1.len()];
    let mut used2 = vec![false; g2.len()];
    let phase_origin = options.phase_origin.unwrap_or(first.phase_origin);
    let mut lines = Vec::new();
    for c in candidates {
        let mut line = c.line;
        if used1[line.first_index] || used2[line.second_index] {
            continue;
        }
        used1[line.first_index] = true;
        used2[line.second_index] = true;
        // Refer the phase to the requested origin with the true frequency.
        line.phase = wrap_phase(
            line.phase + line.solution.frequency_cycles * TAU * (phase_origin - first.t0),
        );
        if real && line.solution.frequency < 0.0 {
            line.solution = flip(line.solution);
            line.alternatives = line.alternatives.into_iter().map(flip).collect();
            line.phase = wrap_phase(-line.phase);
            line.first_frequency = -line.first_frequency;
            line.second_frequency = -line.second_frequency;
        }
        lines.push(line);
    }
    lines.sort_by_key(|l| l.first_index);
    rejected.retain(|r| !used1[r.first_index] && !used2[r.second_index]);
    let ratio = h1 / (h2 - h1);
    Ok(AliasReport {
        lines,
        unpaired_first: (0..g1.len()).filter(|&i| !used1[i]).collect(),
        unpaired_second: (0..g2.len()).filter(|&j| !used2[j]).collect(),
        rejected,
        h1,
        h2,
        validity_limit_cycles: 0.5 / (h2 - h1).abs(),
        validity_limit_rad: std::f64::consts::PI / (h2 - h1).abs(),
        shortest_period: 2.0 * (h2 - h1).abs(),
        branches_indistinguishable: (ratio - ratio.round()).abs() < 1e-9 * ratio.abs().max(1.0),
        phase_origin,
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::term::Term;

    const H: f64 = 1.6e-4; // yr, the paper's integration step (Sect. 4.2)

    /// A decomposition whose terms are what an exact NAFF would report for the true lines
    /// `(ν cycles/yr, A, φ at t = 0)` sampled from t0 = 0 with step `dt`: each line folded
    /// into the Nyquist band (mirrored for a real series).
    fn folded(lines: &[(f64, f64, f64)], dt: f64, kind: SignalKind) -> Decomposition {
        let terms = lines
            .iter()
            .map(|&(nu, a, phi)| {
                let mut f = nu - (nu * dt).round() / dt;
                let mut p = phi;
                if kind == SignalKind::Real && f < 0.0 {
                    f = -f;
                    p = -p;
                }
                Term {
                    frequency: f * TAU,
                    amplitude: a,
                    phase: wrap_phase(p),
                    frequency_sigma: 1e-12,
                    amplitude_sigma: 1e-9,
                    phase_sigma: 1e-8,
                    ..Default::default()
                }
            })
            .collect();
        Decomposition::from_terms(kind, terms, dt, 0.0, 65536)
    }

    fn titan_cycles_per_year() -> f64 {
        // λ6 = 143.92404729 rad/yr, Table 10 [tab:propmodes].
        143.92404729 / TAU
    }

    #[test]
    fn folding_round_trip_recovers_titan_period_real() {
        let lines = [
            (titan_cycles_per_year(), 2.5e-5, 2.5),
            (1.0 / 2.09773, 1e-4, 0.3), // φu, below Nyquist: not aliased
        ];
        let a = folded(&lines, 848.0 * H, SignalKind::Real);
        let b = folded(&lines, 864.0 * H, SignalKind::Real);
        let opts = AliasOptions::builder().build().unwrap();
        let r = recover(&a, &b, &opts).unwrap();
        assert_eq!(r.lines.len(), 2, "{r:#?}");
        let titan = &r.lines[0];
        assert!(titan.aliased);
        let rel = (titan.solution.frequency_cycles - lines[0].0).abs() / lines[0].0;
        assert!(rel < 1e-12, "relative error {rel}");
        assert!(titan.solution.k1_residual.abs() < 1e-6);
        assert!((titan.phase - 2.5).abs() < 1e-9, "phase {}", titan.phase);
        let slow = &r.lines[1];
        assert!(!slow.aliased);
        assert_eq!((slow.solution.k1, slow.solution.k2), (0, 0));
        assert!((slow.solution.period - 2.09773).abs() < 1e-9);
        // 848/16 = 53: every branch gives exact integers.
        assert!(r.branches_indistinguishable);
        assert!(titan.alternatives.iter().all(|b| b.consistent));
        assert!(titan.alternatives.iter().all(|b| !b.within_validity_limit));
        let m1 = titan.alternatives.iter().find(|b| b.branch == 1).unwrap();
        assert_eq!(m1.k1 - titan.solution.k1, -53);
        assert_eq!(m1.k2 - titan.solution.k2, -54);
        assert!(
            (m1.frequency_cycles - titan.solution.frequency_cycles - 1.0 / (16.0 * H)).abs() < 1e-6
        );
    }

    #[test]
    fn complex_series_recovers_negative_frequency() {
        let lines = [(-titan_cycles_per_year(), 1.0, -1.0)];
        let a = folded(&lines, 848.0 * H, SignalKind::Complex);
        let b = folded(&lines, 864.0 * H, SignalKind::Complex);
        let r = recover(&a, &b, &AliasOptions::default()).unwrap();
        assert_eq!(r.lines.len(), 1);
        let l = &r.lines[0];
        assert!((l.solution.frequency_cycles - lines[0].0).abs() < 1e-10);
        assert!((l.phase + 1.0).abs() < 1e-9);
        assert!(!l.second_mirrored);
    }

    #[test]
    fn other_branch_rejected_when_steps_not_commensurate() {
        // h1/(h2 − h1) = 848/15 is not an integer: branches m = ±1 leave a fraction.
        let lines = [(titan_cycles_per_year(), 1.0, 0.7)];
        let a = folded(&lines, 848.0 * H, SignalKind::Real);
        let b = folded(&lines, 863.0 * H, SignalKind::Real);
        let r = recover(&a, &b, &AliasOptions::default()).unwrap();
        assert!(!r.branches_indistinguishable);
        let l = &r.lines[0];
        assert_eq!(l.solution.branch, 0);
        assert!(l.alternatives.iter().all(|b| !b.consistent), "{l:#?}");
        assert!((l.solution.frequency_cycles - lines[0].0).abs() < 1e-9);
    }

    #[test]
    fn pairs_by_amplitude_and_phase_not_frequency() {
        // Two aliased lines whose folded frequencies swap order between the samples.
        let lines = [
            (titan_cycles_per_year(), 1.0, 0.4),
            (3.0 * titan_cycles_per_year() + 0.37, 0.6, -2.0),
        ];
        let a = folded(&lines, 848.0 * H, SignalKind::Real);
        let mut b = folded(&lines, 864.0 * H, SignalKind::Real);
        b.terms.reverse();
        let r = recover(&a, &b, &AliasOptions::default()).unwrap();
        assert_eq!(r.lines.len(), 2);
        assert_eq!((r.lines[0].first_index, r.lines[0].second_index), (0, 1));
        assert_eq!((r.lines[1].first_index, r.lines[1].second_index), (1, 0));
        for (l, truth) in r.lines.iter().zip(lines) {
            assert!((l.solution.frequency_cycles - truth.0).abs() < 1e-9);
        }
    }

    #[test]
    fn phase_origin_off_grid_is_handled() {
        // Phases of both decompositions referred (with the aliased frequency) to an origin
        // that is not a sample time: the recovery must undo it before comparing.
        let lines = [(titan_cycles_per_year(), 1.0, 1.2)];
        let a = folded(&lines, 848.0 * H, SignalKind::Real).with_phase_origin(0.123_456);
        let b = folded(&lines, 864.0 * H, SignalKind::Real).with_phase_origin(-7.654_321);
        let opts = AliasOptions::builder().phase_origin(0.0).build().unwrap();
        let r = recover(&a, &b, &opts).unwrap();
        assert_eq!(r.lines.len(), 1, "{r:#?}");
        assert!((r.lines[0].phase - 1.2).abs() < 1e-7);
    }

    #[test]
    fn different_start_times_use_true_frequency_for_phase() {
        let nu = titan_cycles_per_year();
        let lines = [(nu, 1.0, 0.9)];
        let a = folded(&lines, 848.0 * H, SignalKind::Real);
        // Second series starts at t0 = 0.37 yr: phase at its own start is φ + 2πν·0.37.
        let t0 = 0.37;
        let mut b = folded(
            &[(nu, 1.0, 0.9 + TAU * nu * t0)],
            864.0 * H,
            SignalKind::Real,
        );
        b.t0 = t0;
        b.phase_origin = t0;
        let r = recover(&a, &b, &AliasOptions::default()).unwrap();
        assert_eq!(r.lines.len(), 1, "{r:#?}");
        assert!((r.lines[0].solution.frequency_cycles - nu).abs() < 1e-9);
        assert!(r.lines[0].phase_mismatch < 1e-6);
    }

    #[test]
    fn mismatched_amplitudes_stay_unpaired() {
        let a = folded(
            &[(titan_cycles_per_year(), 1.0, 0.4)],
            848.0 * H,
            SignalKind::Real,
        );
        let b = folded(
            &[(titan_cycles_per_year(), 0.5, 0.4)],
            864.0 * H,
            SignalKind::Real,
        );
        let r = recover(&a, &b, &AliasOptions::default()).unwrap();
        assert!(r.lines.is_empty());
        assert_eq!(r.unpaired_first, vec![0]);
        assert_eq!(r.unpaired_second, vec![0]);
    }

    #[test]
    fn wrong_pair_fails_integer_test() {
        // Same amplitude and phase, unrelated frequencies: the integers are not integers.
        let a = folded(
            &[(titan_cycles_per_year(), 1.0, 0.4)],
            848.0 * H,
            SignalKind::Real,
        );
        let b = folded(&[(1.234_567, 1.0, 0.4)], 864.0 * H, SignalKind::Real);
        let r = recover(&a, &b, &AliasOptions::default()).unwrap();
        assert!(r.lines.is_empty());
        assert_eq!(r.rejected.len(), 1, "{r:#?}");
        assert!(r.rejected[0].k1_residual.abs() > 1e-3);
    }

    proptest::proptest! {
        /// Folding a line into both Nyquist bands and recovering it round-trips, for any
        /// frequency inside the validity limit `|ν(h2 − h1)| < 1/2`.
        #[test]
        fn folding_round_trips(
            fraction in 0.001f64..0.98,
            amplitude in 0.1f64..10.0,
            phase in -3.1f64..3.1,
        ) {
            let limit = 0.5 / (16.0 * H);
            let nu = fraction * limit;
            let lines = [(nu, amplitude, phase)];
            let a = folded(&lines, 848.0 * H, SignalKind::Real);
            let b = folded(&lines, 864.0 * H, SignalKind::Real);
            let r = recover(&a, &b, &AliasOptions::default()).unwrap();
            proptest::prop_assert_eq!(r.lines.len(), 1);
            let l = &r.lines[0];
            proptest::prop_assert!((l.solution.frequency_cycles - nu).abs() <= 1e-9 * nu.max(1.0));
            proptest::prop_assert!(l.solution.k1_residual.abs() < 1e-6);
            proptest::prop_assert!(wrap_phase(l.phase - phase).abs() < 1e-6);
        }
    }

    #[test]
    fn errors_are_typed() {
        let a = folded(&[(1.0, 1.0, 0.0)], 848.0 * H, SignalKind::Real);
        let same = folded(&[(1.0, 1.0, 0.0)], 848.0 * H, SignalKind::Real);
        assert!(matches!(
            recover(&a, &same, &AliasOptions::default()),
            Err(Error::Alias { .. })
        ));
        let c = folded(&[(1.0, 1.0, 0.0)], 864.0 * H, SignalKind::Complex);
        assert!(matches!(
            recover(&a, &c, &AliasOptions::default()),
            Err(Error::Alias { .. })
        ));
        let mut nan = folded(&[(1.0, 1.0, 0.0)], 864.0 * H, SignalKind::Real);
        nan.terms[0].amplitude = f64::NAN;
        let e = recover(&a, &nan, &AliasOptions::default()).unwrap_err();
        assert!(e.to_string().contains("term 0: amplitude"), "{e}");
        assert!(AliasOptions::builder()
            .integer_tolerance(0.6)
            .build()
            .is_err());
    }
}
