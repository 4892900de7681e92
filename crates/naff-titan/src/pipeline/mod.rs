//! `naff titan run` as a library: every step of Sects. 4.2 and 5 of Noyelles, Lemaître &
//! Vienne (2008), from the integration to the tables, figures and a side-by-side report.
//!
//! 1. the analytical theory (Sect. 3; [`crate::analytic`]);
//! 2. the integration (Sect. 4.1; [`crate::rotation::run`]), or an earlier run
//!    read back from its directory;
//! 3. the decomposition of P, R, ηq + iξq, σ, ρ, K for both samples (848 and 864 steps),
//!    twelve decompositions, two engine plans, in parallel;
//! 4. the two-sample recovery of the short periods ([`naff::alias`]);
//! 5. the identification against the 13 proper modes ([`naff::identify`]): ten from the
//!    ephemeris' own series ([`modes`]), φu, φv, φw measured here;
//! 6. the tables in the paper's layout, the comparison table, `report.md`, `summary.json`
//!    ([`report`]) and the figures ([`figures`]).
//!
//! The paper's printed values ([`crate::paper_results`]) are only compared
//! with, never used as results.

pub mod constant_distance;
mod decompose;
pub mod figures;
pub mod modes;
pub mod reliability;
pub mod report;
mod stages;
pub mod variants;

pub use decompose::{decompose_all, VariableDecompositions, MIN_SEPARATION_BINS};

use crate::analytic::{AnalyticError, AnalyticTheory};
use crate::constants::{HamiltonianCoefficients, ParametersError, SatelliteParameters};
use crate::ephemeris::EphemerisError;
use crate::paper_results::{self, PaperTable, SeriesForm};
use crate::rotation::run::{Column, Progress, RunOutput, RunSettings, SampleSeries};
use crate::rotation::{ModelVariants, RotationError, RotationModel};
use modes::ModeSource;
use naff::alias::AliasReport;
use naff::identify::JULIAN_YEAR_DAYS;
use naff::identify::{Identification, ModeSet};
use naff::series::Series;
use naff::term::{wrap_phase, Decomposition};
use std::path::{Path, PathBuf};
use std::time::Instant;

/// Errors of the pipeline; each carries what failed and where.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum PipelineError {
    /// A setting is out of range.
    #[error("invalid setting {name} = {value}: {reason}")]
    InvalidSetting {
        name: &'static str,
        value: String,
        reason: String,
    },
    /// The parameters are invalid.
    #[error(transparent)]
    Parameters(#[from] ParametersError),
    /// The analytical theory failed.
    #[error("analytic theory: {0}")]
    Analytic(#[from] AnalyticError),
    /// The ephemeris could not be loaded.
    #[error("ephemeris: {0}")]
    Ephemeris(#[from] EphemerisError),
    /// The integration failed.
    #[error("integration: {0}")]
    Rotation(#[from] RotationError),
    /// A decomposition, the recovery or the identification failed.
    #[error("{stage} of {variable}: {source}")]
    Engine {
        stage: &'static str,
        variable: &'static str,
        source: naff::Error,
    },
    /// A free mode has no term near its analytical frequency (the run is too short to
    /// resolve it, or its line was taken for a recovered short period).
    #[error("{mode} cannot be measured: no term of {variable} within 10% of the analytical period {analytical_period_years:.4} yr over {span_years:.1} years ({excluded_short_periods} terms of {variable} are recovered short periods and were skipped); the run must span several periods of the mode")]
    FreeModeNotMeasured {
        mode: &'static str,
        variable: &'static str,
        analytical_period_years: f64,
        span_years: f64,
        excluded_short_periods: usize,
    },
    /// A variable has no zero-frequency term (K* is the constant term of K).
    #[error("no constant term in the decomposition of {variable} (no term within half a resolution bin of ν = 0)")]
    NoConstantTerm { variable: &'static str },
    /// `--from DIR` is unusable.
    #[error("{path}: {reason}")]
    BadRunDirectory { path: String, reason: String },
    /// Writing an output failed.
    #[error("{path}: {message}")]
    Io { path: String, message: String },
    /// A figure failed.
    #[error("{path}: {source}")]
    Plot {
        path: String,
        source: naff_plot::PlotError,
    },
}

/// Which orbit forces the rotation.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum EphemerisChoice {
    /// The built-in truncation of TASS1.7 ([`crate::ephemeris::compact::compact`]).
    Compact,
    /// The full TASS1.7 series read from a directory.
    Tass(PathBuf),
}

impl EphemerisChoice {
    /// Parses `compact` or `tass:DIR`.
    pub fn parse(spec: &str) -> Result<Self, PipelineError> {
        match spec {
            "compact" => Ok(Self::Compact),
            _ => match spec.strip_prefix("tass:") {
                Some(dir) if !dir.is_empty() => Ok(Self::Tass(PathBuf::from(dir))),
                _ => Err(PipelineError::InvalidSetting {
                    name: "ephemeris",
                    value: spec.to_string(),
                    reason: "expected compact or tass:DIR".into(),
                }),
            },
        }
    }
}

/// The settings of a pipeline run. [`PipelineSettings::validate`] checks them.
#[derive(Debug, Clone, PartialEq)]
pub struct PipelineSettings {
    /// By default, [`EphemerisChoice::Compact`].
    pub ephemeris: EphemerisChoice,
    /// C/MR². By default, 0.31 (Sect. 5.2: 0.31, also 0.35).
    pub c_over_mr2: f64,
    /// The integration. By default, [`RunSettings::default`] (9059.5584 yr, 848 & 864).
    pub run: RunSettings,
    /// Model variants. By default, the corrected forms ([`ModelVariants::default`]).
    pub variants: ModelVariants,
    /// Hold Saturn's distance at d0 (the d = d0 variant, [`constant_distance`]). By
    /// default, false (the orbit's true distance).
    pub constant_distance: bool,
    /// Reuse the run written in this directory instead of integrating. By default, none.
    pub from_dir: Option<PathBuf>,
    /// Write samples, tables, report, summary and figures here. By default, none.
    pub out_dir: Option<PathBuf>,
    /// Draw the figures (needs `out_dir`). By default, true.
    pub figures: bool,
    /// Absolute floor of the σ-based identification tolerance for long-period terms,
    /// rad/yr. A term is accepted by a combination within 3·√(σ_t² + Σ (k_i σ_i)²), where
    /// σ_t is the term's formal standard error and window shift in quadrature and σ_i the
    /// uncertainties of the measured modes ([`reliability`]). By default, 0.
    pub identify_tolerance_rad_per_year: f64,
    /// Two frequencies closer than this fraction of the resolution 2π/T cannot be told
    /// apart by the run (lines that close blend into one; e.g. k·(φ6 + Φ6), 2.6e-6 rad/yr,
    /// is ≈ 0 over 9000 years). A lower-order combination within this distance of the
    /// σ-based best is preferred, and a term that no combination fits within its σ is
    /// identified within this distance. By default, 0.03 (2.1e-5 rad/yr over 9060 years).
    pub resolution_equivalence_fraction: f64,
    /// The same for recovered short periods, rad/yr. By default, 2e-3 (the two-sample
    /// relations amplify frequency errors by h1·h2/|h2 − h1| ≈ 54 h1).
    pub short_period_tolerance_rad_per_year: f64,
}

impl Default for PipelineSettings {
    fn default() -> Self {
        Self {
            ephemeris: EphemerisChoice::Compact,
            c_over_mr2: 0.31,
            run: RunSettings::default(),
            variants: ModelVariants::default(),
            constant_distance: false,
            from_dir: None,
            out_dir: None,
            figures: true,
            identify_tolerance_rad_per_year: 0.0,
            resolution_equivalence_fraction: 0.03,
            short_period_tolerance_rad_per_year: 2e-3,
        }
    }
}

impl PipelineSettings {
    /// Checks every setting; the one place where they are validated.
    pub fn validate(&self) -> Result<(), PipelineError> {
        let bad = |name, value: f64, reason: &str| {
            Err(PipelineError::InvalidSetting {
                name,
                value: value.to_string(),
                reason: reason.into(),
            })
        };
        if !(self.c_over_mr2.is_finite() && self.c_over_mr2 > 0.0 && self.c_over_mr2 < 1.0) {
            return bad("c_over_mr2", self.c_over_mr2, "must be in (0, 1)");
        }
        if !(self.identify_tolerance_rad_per_year.is_finite()
            && self.identify_tolerance_rad_per_year >= 0.0)
        {
            return bad(
                "identify_tolerance_rad_per_year",
                self.identify_tolerance_rad_per_year,
                "must be finite and ≥ 0",
            );
        }
        if !(self.resolution_equivalence_fraction.is_finite()
            && (0.0..1.0).contains(&self.resolution_equivalence_fraction))
        {
            return bad(
                "resolution_equivalence_fraction",
                self.resolution_equivalence_fraction,
                "must be in [0, 1)",
            );
        }
        if !(self.short_period_tolerance_rad_per_year.is_finite()
            && self.short_period_tolerance_rad_per_year >= 0.0)
        {
            return bad(
                "short_period_tolerance_rad_per_year",
                self.short_period_tolerance_rad_per_year,
                "must be finite and ≥ 0",
            );
        }
        if self.from_dir.is_none() {
            if self.run.decimations.len() != 2 {
                return Err(PipelineError::InvalidSetting {
                    name: "decimations",
                    value: format!("{:?}", self.run.decimations),
                    reason: "the two-sample method needs exactly two decimations".into(),
                });
            }
            self.run.validate()?;
        }
        Ok(())
    }
}

/// The six variables of Tables 11 \[tab:P\] to 16 \[tab:K\].
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, serde::Serialize)]
pub enum Variable {
    /// P = G/(nC), cosine series (Table 11 \[tab:P\]).
    BigP,
    /// R, cosine series (Table 12 \[tab:R\]).
    BigR,
    /// ηq + iξq, complex series (Table 13 \[tab:etaxi\]).
    EtaXi,
    /// σ, sine series (Table 14 \[tab:sig\]).
    Sigma,
    /// ρ, sine series (Table 15 \[tab:rho\]).
    Rho,
    /// K, cosine series (Table 16 \[tab:K\]).
    K,
}

impl Variable {
    /// In the paper's order.
    pub const ALL: [Variable; 6] = [
        Variable::BigP,
        Variable::BigR,
        Variable::EtaXi,
        Variable::Sigma,
        Variable::Rho,
        Variable::K,
    ];
    /// Short key for files and JSON.
    pub fn key(self) -> &'static str {
        match self {
            Variable::BigP => "P",
            Variable::BigR => "R",
            Variable::EtaXi => "eta_xi",
            Variable::Sigma => "sigma",
            Variable::Rho => "rho",
            Variable::K => "K",
        }
    }
    /// Display name.
    pub fn name(self) -> &'static str {
        match self {
            Variable::BigP => "P",
            Variable::BigR => "R",
            Variable::EtaXi => "ηq + iξq",
            Variable::Sigma => "σ",
            Variable::Rho => "ρ",
            Variable::K => "K",
        }
    }
    /// The paper's table of this variable.
    pub fn paper_table(self) -> &'static PaperTable {
        match self {
            Variable::BigP => &paper_results::TABLE_P,
            Variable::BigR => &paper_results::TABLE_R,
            Variable::EtaXi => &paper_results::TABLE_ETAXI,
            Variable::Sigma => &paper_results::TABLE_SIGMA,
            Variable::Rho => &paper_results::TABLE_RHO,
            Variable::K => &paper_results::TABLE_K,
        }
    }
    /// Terms extracted: more than the paper prints (so that the printed ones are all
    /// there), 30 for ρ (Table 15 \[tab:rho\] prints 30 rows).
    pub fn n_terms(self) -> usize {
        match self {
            Variable::BigP => 8,
            Variable::BigR => 14,
            Variable::EtaXi => 12,
            Variable::Sigma => 16,
            Variable::Rho => 30,
            Variable::K => 10,
        }
    }
    /// The series of this variable from one sample set (t0 = the first sample).
    pub fn series(self, samples: &SampleSeries) -> naff::Result<Series> {
        match self {
            Variable::EtaXi => samples.wobble_series(),
            other => {
                let c = match other {
                    Variable::BigP => Column::BigP,
                    Variable::BigR => Column::BigR,
                    Variable::Sigma => Column::Sigma,
                    Variable::Rho => Column::Rho,
                    _ => Column::K,
                };
                samples.real_series(c)
            }
        }
    }
}

/// A recovered short period (two-sample relations, paper eqs. (56) \[equ:nu1\]–(61) \[equ:k1\]).
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct ShortPeriod {
    /// True period, days.
    pub period_days: f64,
    /// The integers of eqs. (56) \[equ:nu1\], (57) \[equ:nu2\].
    pub k1: i64,
    pub k2: i64,
    /// k1, k2 as computed minus their nearest integers.
    pub k1_residual: f64,
    pub k2_residual: f64,
    /// The detected (aliased) periods in the two samples, years.
    pub detected_period_h1_years: f64,
    pub detected_period_h2_years: f64,
}

/// The identification of one term: the canonical label of `naff::identify`, with the
/// unidentified term named as the paper names it.
pub use naff::identify::{AlternativeLabel, TermLabel};

/// What the tables and figures show for `label`: the best combination, or `unknown` (the
/// paper's word) when nothing fits.
pub fn combination_text(label: &TermLabel) -> &str {
    label.combination.as_deref().unwrap_or("unknown")
}

/// One term of a variable's final table.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct TermResult {
    /// True frequency, rad/yr (signed for ηq + iξq).
    pub frequency: f64,
    /// Its formal standard error, rad/yr.
    pub frequency_sigma: f64,
    /// Its window shift (see [`reliability`]): `|ν(p = 1) − ν(p = 2)|`, rad/yr; none for a
    /// recovered short period or a term the second window does not confirm.
    pub window_shift_rad_per_year: Option<f64>,
    /// 2π/ν, years.
    pub period_years: f64,
    /// Amplitude (rad for K, σ, ρ).
    pub amplitude: f64,
    /// Phase at J1980 in the table's form (sine phase for σ and ρ), degrees.
    pub phase_deg: f64,
    /// Set for a recovered short period.
    pub short_period: Option<ShortPeriod>,
    /// The identification.
    pub identification: TermLabel,
}

/// The decomposition of one variable.
#[derive(Debug, Clone, PartialEq)]
pub struct VariableResult {
    /// Which variable.
    pub variable: Variable,
    /// The two decompositions (848, 864 steps), phases at J1980.
    pub decompositions: [Decomposition; 2],
    /// The 864-step sample with the window of order
    /// [`reliability::ALTERNATE_WINDOW_ORDER`] (the reliability test).
    pub alternate_window: Decomposition,
    /// The two-sample recovery.
    pub alias: AliasReport,
    /// The final terms, in the order of the second (864-step) decomposition.
    pub terms: Vec<TermResult>,
}

/// The comparison table (Table 17 \[tab:comptit\]) of this run.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct Comparison {
    /// K*: the constant term of K, rad.
    pub k_star_rad: f64,
    /// ε = K* − mean inclination, arcmin.
    pub epsilon_arcmin: f64,
    /// T_u, T_v, T_w measured: periods of the dominant free terms of P, ρ, ηq + iξq.
    pub t_u_years: f64,
    pub t_v_years: f64,
    pub t_w_years: f64,
    /// Mean of Titan's inclination over the samples, rad.
    pub mean_inclination_rad: f64,
    /// The analytical K* (Sect. 3.2), rad.
    pub k_star_analytical_rad: f64,
    /// The analytical periods: Appendix B as printed (the paper's tables).
    pub periods_paper_formulas_years: [f64; 3],
    /// The analytical periods: the exact Hessian route.
    pub periods_exact_years: [f64; 3],
}

/// Wall-clock time of each stage, seconds.
#[derive(Debug, Clone, Default, PartialEq, serde::Serialize)]
pub struct Timings {
    pub analytic: f64,
    pub integrate: f64,
    pub decompose: f64,
    pub recover: f64,
    pub identify: f64,
    pub tables: f64,
    pub plot: f64,
    pub total: f64,
}

/// Everything a run produces.
#[derive(Debug, Clone)]
pub struct PipelineOutput {
    /// The settings used.
    pub settings: PipelineSettings,
    /// The analytical theory.
    pub analytic: AnalyticTheory,
    /// The integration (computed or read back).
    pub run: RunOutput,
    /// Where the 13 modes came from.
    pub modes: Vec<ModeSource>,
    /// φu, φv, φw: the reliability test behind their measurement.
    pub free_modes: Vec<reliability::FreeModeMeasurement>,
    /// The six variables.
    pub variables: Vec<VariableResult>,
    /// The comparison table.
    pub comparison: Comparison,
    /// The text tables (also written to `tables.txt`).
    pub tables_text: String,
    /// `report.md`.
    pub report_markdown: String,
    /// `summary.json`.
    pub summary_json: String,
    /// Files written.
    pub files: Vec<PathBuf>,
    /// Stage timings.
    pub timings: Timings,
}

/// What the pipeline tells its caller as it goes.
#[derive(Debug, Clone, PartialEq)]
pub enum PipelineEvent {
    /// A stage started.
    StageStarted(&'static str),
    /// A stage finished, with a one-line summary.
    StageFinished {
        stage: &'static str,
        seconds: f64,
        summary: String,
    },
    /// Integration progress.
    Integration(Progress),
}

fn io_error(path: &Path, e: impl std::fmt::Display) -> PipelineError {
    PipelineError::Io {
        path: path.display().to_string(),
        message: e.to_string(),
    }
}

fn to_deg(rad: f64) -> f64 {
    rad.to_degrees()
}

/// The phase of a term in the table's form: cosine or exponential phase, or the sine phase.
fn table_phase(form: SeriesForm, cosine_phase_rad: f64) -> f64 {
    match form {
        SeriesForm::Sin => wrap_phase(cosine_phase_rad + std::f64::consts::FRAC_PI_2),
        _ => wrap_phase(cosine_phase_rad),
    }
}

fn label_of(identification: &Identification, modes: &ModeSet) -> TermLabel {
    TermLabel::new(identification, modes, naff::identify::NameStyle::Unicode)
}

/// Emits `StageStarted(name)`, runs `stage` (which may emit events of its own) and
/// returns its output with its duration, seconds.
fn timed_stage<T>(
    name: &'static str,
    events: &mut dyn FnMut(PipelineEvent),
    stage: impl FnOnce(&mut dyn FnMut(PipelineEvent)) -> Result<T, PipelineError>,
) -> Result<(T, f64), PipelineError> {
    events(PipelineEvent::StageStarted(name));
    let started = Instant::now();
    let output = stage(events)?;
    Ok((output, started.elapsed().as_secs_f64()))
}

/// Runs the whole pipeline. `events` hears the stages and the integration's progress.
pub fn run(
    settings: &PipelineSettings,
    events: &mut dyn FnMut(PipelineEvent),
) -> Result<PipelineOutput, PipelineError> {
    settings.validate()?;
    let started = Instant::now();
    let mut timings = Timings::default();
    let finished = |events: &mut dyn FnMut(PipelineEvent), stage, seconds, summary| {
        events(PipelineEvent::StageFinished {
            stage,
            seconds,
            summary,
        })
    };

    // 1. Analytical theory.
    let parameters = SatelliteParameters::titan_2008().with_c_over_mr2(settings.c_over_mr2);
    let (analytic, seconds) = timed_stage("analytic", events, |_| {
        Ok(AnalyticTheory::new(&parameters)?)
    })?;
    timings.analytic = seconds;
    finished(events, "analytic", seconds, analytic_summary(&analytic));

    // 2. Integration (or read back).
    let ((run, (titan, rhea, iapetus)), seconds) = timed_stage("integrate", events, |events| {
        let coefficients = HamiltonianCoefficients::new(&parameters)?;
        let model = RotationModel::new(coefficients, settings.variants);
        let ephemerides = stages::load_ephemerides(&settings.ephemeris)?;
        let run = stages::integrate_or_read(settings, model, &ephemerides.0, events)?;
        Ok((run, ephemerides))
    })?;
    timings.integrate = seconds;
    finished(
        events,
        "integrate",
        seconds,
        format!(
            "{} steps on `{}`, {} + {} samples (dt = {:.5} and {:.5} d)",
            run.steps,
            run.ephemeris,
            run.series[0].samples.len(),
            run.series[1].samples.len(),
            run.series[0].dt_years * JULIAN_YEAR_DAYS,
            run.series[1].dt_years * JULIAN_YEAR_DAYS
        ),
    );

    // 3. Decompositions.
    let (decompositions, seconds) = timed_stage("decompose", events, |_| decompose_all(&run))?;
    timings.decompose = seconds;
    finished(events, "decompose", seconds, format!(
        "18 decompositions: 2 samples × 6 variables, and the 864-step sample with window order {} ({} terms in all)",
        reliability::ALTERNATE_WINDOW_ORDER,
        stages::term_count(&decompositions)
    ));

    // 4. Two-sample recovery.
    let (aliases, seconds) = timed_stage("recover", events, |_| {
        stages::recover_short_periods(&decompositions)
    })?;
    timings.recover = seconds;
    let n_short: usize = aliases
        .iter()
        .map(|a| a.lines.iter().filter(|l| l.aliased).count())
        .sum();
    finished(
        events,
        "recover",
        seconds,
        format!(
            "{n_short} short-period terms recovered (shortest recoverable period {:.2} d)",
            aliases[0].shortest_period * JULIAN_YEAR_DAYS
        ),
    );

    // 5. Identification: the orbital modes of the ephemeris, φu, φv, φw measured here.
    let ((modes, free_modes, variables), seconds) = timed_stage("identify", events, |_| {
        let mut modes = modes::orbital_modes(&titan, rhea.as_ref(), iapetus.as_ref());
        let free = stages::measure_free_modes(&analytic, &decompositions, &aliases)?;
        modes.extend(free.modes.iter().cloned());
        let mode_set = modes::mode_set(&modes).map_err(|source| PipelineError::Engine {
            stage: "mode set",
            variable: "-",
            source,
        })?;
        let resolution_of_run = decompositions[0].samples[1].resolution();
        let identifiers = stages::Identifiers::new(&mode_set, settings, resolution_of_run)?;
        let variables =
            stages::identify_variables(&identifiers, &mode_set, decompositions, aliases)?;
        Ok((modes, free, variables))
    })?;
    timings.identify = seconds;
    let measured = free_modes.frequencies();
    let identified: usize = variables
        .iter()
        .flat_map(|v| &v.terms)
        .filter(|t| t.identification.status != naff::identify::IdentificationStatus::Unidentified)
        .count();
    let total: usize = variables.iter().map(|v| v.terms.len()).sum();
    finished(
        events,
        "identify",
        seconds,
        format!(
            "{identified}/{total} terms named; φu, φv, φw measured at {:.5}, {:.5}, {:.5} yr",
            std::f64::consts::TAU / measured[0],
            std::f64::consts::TAU / measured[1],
            std::f64::consts::TAU / measured[2]
        ),
    );

    // 6. Comparison, tables, report.
    let (mut output, seconds) = timed_stage("tables", events, |_| {
        let comparison = stages::comparison(&analytic, &run, &variables, measured)?;
        let mut output = PipelineOutput {
            settings: settings.clone(),
            analytic,
            run,
            modes,
            free_modes: free_modes.measurements,
            variables,
            comparison,
            tables_text: String::new(),
            report_markdown: String::new(),
            summary_json: String::new(),
            files: Vec::new(),
            timings,
        };
        output.tables_text = report::tables_text(&output);
        output.report_markdown = report::report_markdown(&output);
        Ok(output)
    })?;
    output.timings.tables = seconds;
    let c = &output.comparison;
    let summary = format!(
        "K* = {:.8e} rad, ε = {:.3}′, T_u = {:.5} y, T_v = {:.5} y, T_w = {:.5} y",
        c.k_star_rad, c.epsilon_arcmin, c.t_u_years, c.t_v_years, c.t_w_years
    );
    finished(events, "tables", seconds, summary);

    // 7. Figures.
    if let (Some(dir), true) = (settings.out_dir.clone(), settings.figures) {
        let (files, seconds) = timed_stage("plot", events, |_| figures::draw_all(&output, &dir))?;
        output.timings.plot = seconds;
        finished(events, "plot", seconds, format!("{} figures", files.len()));
        output.files.extend(files);
    }
    output.timings.total = started.elapsed().as_secs_f64();
    output.summary_json = report::summary_json(&output);
    write_outputs(settings, &mut output)?;
    Ok(output)
}

/// The one-line summary of the analytical theory.
fn analytic_summary(analytic: &AnalyticTheory) -> String {
    format!(
        "K* = {:.7e} rad; T_u, T_v, T_w = {:.6}, {:.5}, {:.5} yr (Appendix B as printed), {:.6}, {:.5}, {:.5} yr (exact)",
        analytic.equilibrium.k_star_rad,
        analytic.paper_formulas.periods_years.u,
        analytic.paper_formulas.periods_years.v,
        analytic.paper_formulas.periods_years.w,
        analytic.exact.periods_years.u,
        analytic.exact.periods_years.v,
        analytic.exact.periods_years.w,
    )
}

/// Writes `tables.txt`, `report.md` and `summary.json` to the output directory, if any,
/// and lists them in `output.files`.
fn write_outputs(
    settings: &PipelineSettings,
    output: &mut PipelineOutput,
) -> Result<(), PipelineError> {
    let Some(dir) = &settings.out_dir else {
        return Ok(());
    };
    std::fs::create_dir_all(dir).map_err(|e| io_error(dir, e))?;
    for (name, text) in [
        ("tables.txt", &output.tables_text),
        ("report.md", &output.report_markdown),
        ("summary.json", &output.summary_json),
    ] {
        let path = dir.join(name);
        std::fs::write(&path, text).map_err(|e| io_error(&path, e))?;
        output.files.push(path);
    }
    Ok(())
}
