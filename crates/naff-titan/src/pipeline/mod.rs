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
pub mod figures;
pub mod modes;
pub mod reliability;
pub mod report;
pub mod variants;

use crate::analytic::{AnalyticError, AnalyticTheory};
use crate::constants::{HamiltonianCoefficients, ParametersError, SatelliteParameters};
use crate::ephemeris::tass::TassTheory;
use crate::ephemeris::{compact, EphemerisError, SeriesEphemeris};
use crate::paper_results::{self, PaperTable, SeriesForm};
use crate::rotation::run::{integrate, Column, Progress, RunOutput, RunSettings, SampleSeries};
use crate::rotation::{GridOrbit, ModelVariants, RotationError, RotationModel};
use modes::ModeSource;
use naff::alias::{recover, AliasOptions, AliasReport};
use naff::identify::{Combination, Identification, Identifier, ModeSet};
use naff::series::Series;
use naff::term::{wrap_phase, Decomposition};
use naff::Naff;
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
    /// The built-in truncation of TASS1.7 ([`compact::compact`]).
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

/// The six variables of Tables P to K.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, serde::Serialize)]
pub enum Variable {
    /// P = G/(nC), cosine series (Table P).
    BigP,
    /// R, cosine series (Table R).
    BigR,
    /// ηq + iξq, complex series (Table etaxi).
    EtaXi,
    /// σ, sine series (Table sig).
    Sigma,
    /// ρ, sine series (Table rho).
    Rho,
    /// K, cosine series (Table K).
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
    /// there), 30 for ρ (Table rho prints 30 rows).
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

/// A recovered short period (two-sample relations, paper eqs. nu1–k1).
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct ShortPeriod {
    /// True period, days.
    pub period_days: f64,
    /// The integers of eqs. (nu1), (nu2).
    pub k1: i64,
    pub k2: i64,
    /// k1, k2 as computed minus their nearest integers.
    pub k1_residual: f64,
    pub k2_residual: f64,
    /// The detected (aliased) periods in the two samples, years.
    pub detected_period_h1_years: f64,
    pub detected_period_h2_years: f64,
}

/// The identification of one term.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct TermLabel {
    /// `identified`, `ambiguous` or `unidentified`.
    pub status: String,
    /// The best combination, e.g. `φv − Φ6` (`unknown` when unidentified).
    pub label: String,
    /// Its coefficients by mode name.
    pub coefficients: std::collections::BTreeMap<String, i64>,
    /// ν_term − k·ν, rad/yr.
    pub residual_rad_per_year: Option<f64>,
    /// The tolerance it was accepted with, rad/yr.
    pub tolerance_rad_per_year: Option<f64>,
    /// The d'Alembert cause.
    pub cause: Option<String>,
    /// Why the label is not simply the σ-based best: a lower-order combination closer
    /// than the resolution floor, or none within 3σ.
    pub note: Option<String>,
    /// The other accepted combinations: the equally good ones (`same_class`, when
    /// ambiguous), then the runners-up.
    pub alternatives: Vec<Alternative>,
}

/// Another combination accepted within the tolerance.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct Alternative {
    /// e.g. `φ6 − Φ6`.
    pub label: String,
    /// Its coefficients by mode name.
    pub coefficients: std::collections::BTreeMap<String, i64>,
    /// ν_term − k·ν, rad/yr.
    pub residual_rad_per_year: f64,
    /// Same order and number of modes as the best (the term is ambiguous).
    pub same_class: bool,
    /// Accepted within 3σ; false when accepted only within the resolution floor
    /// ([`PipelineSettings::resolution_equivalence_fraction`]).
    pub within_sigma: bool,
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

/// The comparison table (`tab:comptit`) of this run.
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

/// The Titan orbit and, for the full theory, Rhea and Iapetus (for their modes).
fn load_ephemerides(
    choice: &EphemerisChoice,
) -> Result<
    (
        SeriesEphemeris,
        Option<SeriesEphemeris>,
        Option<SeriesEphemeris>,
    ),
    PipelineError,
> {
    match choice {
        EphemerisChoice::Compact => Ok((compact::compact(), None, None)),
        EphemerisChoice::Tass(dir) => {
            let theory = TassTheory::load(dir)?;
            Ok((
                theory.titan()?,
                Some(theory.satellite(5)?),
                Some(theory.satellite(8)?),
            ))
        }
    }
}

/// Reads `manifest.json` and the samples of an earlier `naff titan integrate` run.
fn read_run_directory(dir: &Path, model: &RotationModel) -> Result<RunOutput, PipelineError> {
    let bad = |reason: String| PipelineError::BadRunDirectory {
        path: dir.display().to_string(),
        reason,
    };
    let manifest_path = dir.join("manifest.json");
    let text = std::fs::read_to_string(&manifest_path).map_err(|e| io_error(&manifest_path, e))?;
    let manifest: serde_json::Value =
        serde_json::from_str(&text).map_err(|e| bad(format!("manifest.json: {e}")))?;
    let settings: RunSettings = serde_json::from_value(manifest["settings"].clone())
        .map_err(|e| bad(format!("manifest.json settings: {e}")))?;
    let initial = serde_json::from_value(manifest["initial"].clone())
        .map_err(|e| bad(format!("manifest.json initial: {e}")))?;
    // The run must have been made with this C/MR² (γ1 = J2·MR²/C, eq. gamma1): compare
    // the manifest's γ1 with the model's.
    let gamma1 = manifest["coefficients"]["gamma1"]
        .as_f64()
        .unwrap_or(f64::NAN);
    let expected = model.coefficients().gamma1;
    if (gamma1 - expected).abs() > 1e-12 * expected.abs() {
        return Err(bad(format!(
            "manifest.json: coefficients.gamma1 = {gamma1} but C/MR² of this run gives {expected}: the run was made with another C/MR²"
        )));
    }
    let variants = serde_json::from_value(manifest["variants"].clone())
        .map_err(|e| bad(format!("manifest.json variants: {e}")))?;
    let files = manifest["files"]
        .as_array()
        .ok_or_else(|| bad("manifest.json has no `files` list".into()))?;
    let mut series = Vec::new();
    for f in files {
        let name = f["file"].as_str().unwrap_or_default();
        let decimation = f["decimation"].as_u64().unwrap_or(0) as usize;
        let dt_years = f["dt_years"].as_f64().unwrap_or(f64::NAN);
        if name.is_empty() || decimation == 0 || !dt_years.is_finite() {
            return Err(bad(format!("manifest.json: bad file entry {f}")));
        }
        series.push(SampleSeries::read_csv(
            &dir.join(name),
            decimation,
            dt_years,
        )?);
    }
    if series.len() != 2 {
        return Err(bad(format!(
            "{} sample files; the two-sample method needs exactly two",
            series.len()
        )));
    }
    Ok(RunOutput {
        settings,
        coefficients: *model.coefficients(),
        variants,
        ephemeris: manifest["ephemeris"]
            .as_str()
            .unwrap_or("unknown")
            .to_string(),
        initial,
        steps: manifest["steps"].as_u64().unwrap_or(0),
        series,
        elapsed_seconds: manifest["elapsed_seconds"].as_f64().unwrap_or(0.0),
    })
}

/// The decompositions of one variable: the two samples with the default window, and the
/// second (864-step) sample again with the window of order
/// [`reliability::ALTERNATE_WINDOW_ORDER`], for the reliability test.
#[derive(Debug, Clone, PartialEq)]
pub struct VariableDecompositions {
    /// The 848- and 864-step samples, window order 1.
    pub samples: [Decomposition; 2],
    /// The 864-step sample, window order [`reliability::ALTERNATE_WINDOW_ORDER`].
    pub alternate_window: Decomposition,
}

/// The resolution rule of the Titan decompositions, in bins `2π/T`: super-resolution
/// (the engine's default is the main-lobe half-width, `p + 1`), as in the NAFF of the
/// paper (Sect. 4.2). The integration is quasi-periodic to round-off, so close lines can
/// be split; the reliability test ([`reliability`]) then judges each free mode by its
/// stability under a change of window. With the default rule, a run shorter than about
/// 2400 years merges φw with the forced line φ6 − Φ6 (0.46 bins apart over 1130 years)
/// into one blended term, and T_w is pulled by 2.4 % with a window shift of only 0.1 %;
/// over the full 9059.6 years the two are 3.9 bins apart and either rule gives the same
/// periods.
pub const MIN_SEPARATION_BINS: f64 = 0.25;

/// Decomposes the six variables in both samples, and the second sample once more with the
/// alternate window (eighteen decompositions, in parallel). Phases are at J1980 (the
/// engine's default origin).
pub fn decompose_all(run: &RunOutput) -> Result<Vec<VariableDecompositions>, PipelineError> {
    use rayon::prelude::*;
    let engine_error = |stage, variable: Variable| {
        move |source| PipelineError::Engine {
            stage,
            variable: variable.key(),
            source,
        }
    };
    let alternate = reliability::ALTERNATE_WINDOW_ORDER;
    let jobs: Vec<(Variable, usize, u32)> = Variable::ALL
        .iter()
        .flat_map(|&v| [(v, 0, 1), (v, 1, 1), (v, 1, alternate)])
        .collect();
    let results: Vec<Result<Decomposition, PipelineError>> = jobs
        .par_iter()
        .map(|&(v, sample, window_order)| {
            let samples = &run.series[sample];
            let series = v.series(samples).map_err(engine_error("series", v))?;
            let n_terms = v.n_terms().min(naff::engine::max_supported_terms(
                series.len(),
                window_order,
            ));
            // A plan per (length, term count): cheap next to the decomposition itself.
            let plan = Naff::builder()
                .max_terms(n_terms)
                .window_order(window_order)
                .min_separation(MIN_SEPARATION_BINS)
                .build(series.len())
                .map_err(engine_error("plan", v))?;
            plan.decompose(&series)
                .map_err(engine_error("decomposition", v))
        })
        .collect();
    let mut out = Vec::new();
    let mut it = results.into_iter();
    while let (Some(a), Some(b), Some(c)) = (it.next(), it.next(), it.next()) {
        out.push(VariableDecompositions {
            samples: [a?, b?],
            alternate_window: c?,
        });
    }
    Ok(out)
}

/// Highest total order |k|₁ of a combination: 9, the highest in the paper's tables
/// (`2φv − 7Φ6`, Table ρ).
const MAX_ORDER: u32 = 9;

/// Accepted combinations kept after the best class: enough for the report to tell
/// whether the paper's combination was accepted at all.
const MAX_RUNNERS_UP: usize = 20;

/// Identifies a long-period term in two steps.
///
/// 1. `strict`: the σ-based tolerance (the term's uncertainty and the modes', no floor
///    beyond the settings'), ranked by total order |k|₁, then number of modes, then fit.
/// 2. `blend`: the same with the floor `equivalence` (a fraction of the resolution): two
///    frequencies closer than that are one line for this run. Its best is kept instead
///    when it has a lower order and lies within `equivalence` of the strict best (so
///    `−Φ8` rather than `3φ6 + 3Φ6 − Φ8`: 3(φ6 + Φ6) = 7.9e-6 rad/yr is unresolvable),
///    or when nothing fits within σ.
///
/// The note says which rule applied; the alternatives of both searches are kept.
fn identify_long_period(
    strict: &Identifier,
    blend: &Identifier,
    frequency: f64,
    uncertainty: f64,
    real: bool,
    equivalence: f64,
) -> naff::Result<(Identification, Option<String>, Vec<Combination>)> {
    let s = strict.identify_frequency(frequency, uncertainty, real)?;
    let within_sigma: Vec<Combination> = std::iter::once(&s.best)
        .flatten()
        .chain(&s.equally_good)
        .chain(&s.runners_up)
        .map(|c| c.combination.clone())
        .collect();
    let b = blend.identify_frequency(frequency, uncertainty, real)?;
    let merge = |mut chosen: Identification, other: &Identification| {
        let known: Vec<_> = std::iter::once(&chosen.best)
            .flatten()
            .chain(&chosen.equally_good)
            .chain(&chosen.runners_up)
            .map(|c| c.combination.clone())
            .collect();
        let extra: Vec<_> = std::iter::once(&other.best)
            .flatten()
            .chain(&other.equally_good)
            .chain(&other.runners_up)
            .filter(|c| !known.contains(&c.combination))
            .cloned()
            .collect();
        chosen.runners_up.extend(extra);
        chosen
    };
    match (&s.best, &b.best) {
        (Some(sb), Some(bb))
            if bb.combination.order() < sb.combination.order()
                && (bb.frequency - sb.frequency).abs() <= equivalence =>
        {
            let note = format!(
                "{} fits within σ ({:.1e} rad/yr) but is {:.1e} rad/yr from the simpler {}, closer than the run resolves ({:.1e}): the simpler is kept",
                sb.label,
                sb.residual,
                (bb.frequency - sb.frequency).abs(),
                bb.label,
                equivalence
            );
            Ok((merge(b.clone(), &s), Some(note), within_sigma))
        }
        (None, Some(bb)) => {
            let note = format!(
                "no combination within 3σ ({:.1e} rad/yr); {} accepted within the resolution floor {:.1e} rad/yr",
                3.0 * uncertainty,
                bb.label,
                equivalence
            );
            Ok((b.clone(), Some(note), within_sigma))
        }
        _ => Ok((merge(s, &b), None, within_sigma)),
    }
}

/// The uncertainty of a long-period term's frequency for the identification: the formal
/// standard error and the window shift in quadrature; a term the second window does not
/// confirm gets a quarter bin (the engine's minimum separation of two lines) instead.
fn term_uncertainty(formal_sigma: f64, window_shift: Option<f64>, resolution: f64) -> f64 {
    formal_sigma.hypot(window_shift.unwrap_or(0.25 * resolution))
}

fn to_deg(rad: f64) -> f64 {
    rad.to_degrees()
}

/// The phase of a term in the table's form: cosine or exponential phase, or the sine phase.
fn table_phase(form: SeriesForm, cosine_phase_rad: f64) -> f64 {
    match form {
        SeriesForm::Sine => wrap_phase(cosine_phase_rad + std::f64::consts::FRAC_PI_2),
        _ => wrap_phase(cosine_phase_rad),
    }
}

fn label_of(identification: &Identification, modes: &ModeSet) -> TermLabel {
    use naff::identify::NameStyle;
    match &identification.best {
        Some(best) => TermLabel {
            status: identification.status.to_string(),
            label: best.label.clone(),
            coefficients: best
                .combination
                .coefficients_by_name(modes, NameStyle::Unicode),
            residual_rad_per_year: Some(best.residual),
            tolerance_rad_per_year: Some(best.tolerance),
            cause: best.cause.clone(),
            note: None,
            alternatives: identification
                .equally_good
                .iter()
                .map(|c| (c, true))
                .chain(identification.runners_up.iter().map(|c| (c, false)))
                .map(|(c, same_class)| Alternative {
                    label: c.label.clone(),
                    coefficients: c
                        .combination
                        .coefficients_by_name(modes, NameStyle::Unicode),
                    residual_rad_per_year: c.residual,
                    same_class,
                    within_sigma: true,
                })
                .collect(),
        },
        None => TermLabel {
            status: identification.status.to_string(),
            label: "unknown".into(),
            coefficients: Default::default(),
            residual_rad_per_year: None,
            tolerance_rad_per_year: None,
            cause: None,
            note: None,
            alternatives: Vec::new(),
        },
    }
}

/// Runs the whole pipeline. `events` hears the stages and the integration's progress.
pub fn run(
    settings: &PipelineSettings,
    events: &mut dyn FnMut(PipelineEvent),
) -> Result<PipelineOutput, PipelineError> {
    settings.validate()?;
    let started = Instant::now();
    let mut timings = Timings::default();
    let stage = |name: &'static str, events: &mut dyn FnMut(PipelineEvent)| {
        events(PipelineEvent::StageStarted(name));
        Instant::now()
    };

    // 1. Analytical theory.
    let t = stage("analytic", events);
    let parameters = SatelliteParameters::titan_2008().with_c_over_mr2(settings.c_over_mr2);
    let analytic = AnalyticTheory::new(&parameters)?;
    timings.analytic = t.elapsed().as_secs_f64();
    events(PipelineEvent::StageFinished {
        stage: "analytic",
        seconds: timings.analytic,
        summary: format!(
            "K* = {:.7e} rad; T_u, T_v, T_w = {:.6}, {:.5}, {:.5} yr (Appendix B as printed), {:.6}, {:.5}, {:.5} yr (exact)",
            analytic.equilibrium.k_star_rad,
            analytic.paper_formulas.periods_years.u,
            analytic.paper_formulas.periods_years.v,
            analytic.paper_formulas.periods_years.w,
            analytic.exact.periods_years.u,
            analytic.exact.periods_years.v,
            analytic.exact.periods_years.w,
        ),
    });

    // 2. Integration (or read back).
    let t = stage("integrate", events);
    let coefficients = HamiltonianCoefficients::new(&parameters)?;
    let model = RotationModel::new(coefficients, settings.variants);
    let (titan, rhea, iapetus) = load_ephemerides(&settings.ephemeris)?;
    let run = match &settings.from_dir {
        Some(dir) => {
            let run = read_run_directory(dir, &model)?;
            // The orbit source's name records d = d0 (see [`constant_distance`]).
            let held = run.ephemeris.ends_with(constant_distance::NAME_SUFFIX);
            if held != settings.constant_distance {
                return Err(PipelineError::BadRunDirectory {
                    path: dir.display().to_string(),
                    reason: format!(
                        "the run was integrated on `{}`, {} the distance held at d0, but this run asks {}",
                        run.ephemeris,
                        if held { "with" } else { "without" },
                        if settings.constant_distance { "for d = d0" } else { "for the true distance" }
                    ),
                });
            }
            run
        }
        None => {
            let source = GridOrbit::new(&titan, settings.run.start_years, settings.run.step_years)?;
            let mut progress = |p| events(PipelineEvent::Integration(p));
            let output = if settings.constant_distance {
                let d0_km = model.coefficients().d0_km;
                let source = constant_distance::ConstantDistance::new(source, d0_km);
                integrate(model, source, &settings.run, &mut progress)?
            } else {
                integrate(model, source, &settings.run, &mut progress)?
            };
            if let Some(out) = &settings.out_dir {
                output.write_to_dir(out.join("integration"))?;
            }
            output
        }
    };
    timings.integrate = t.elapsed().as_secs_f64();
    events(PipelineEvent::StageFinished {
        stage: "integrate",
        seconds: timings.integrate,
        summary: format!(
            "{} steps on `{}`, {} + {} samples (dt = {:.5} and {:.5} d)",
            run.steps,
            run.ephemeris,
            run.series[0].samples.len(),
            run.series[1].samples.len(),
            run.series[0].dt_years * 365.25,
            run.series[1].dt_years * 365.25
        ),
    });

    // 3. Decompositions.
    let t = stage("decompose", events);
    let decompositions = decompose_all(&run)?;
    timings.decompose = t.elapsed().as_secs_f64();
    events(PipelineEvent::StageFinished {
        stage: "decompose",
        seconds: timings.decompose,
        summary: format!(
            "18 decompositions: 2 samples × 6 variables, and the 864-step sample with window order {} ({} terms in all)",
            reliability::ALTERNATE_WINDOW_ORDER,
            decompositions
                .iter()
                .map(|d| d.samples[0].terms.len() + d.samples[1].terms.len() + d.alternate_window.terms.len())
                .sum::<usize>()
        ),
    });

    // 4. Two-sample recovery.
    let t = stage("recover", events);
    let alias_options = AliasOptions::builder()
        .phase_origin(0.0)
        .build()
        .map_err(|source| PipelineError::Engine {
            stage: "alias options",
            variable: "-",
            source,
        })?;
    let mut aliases = Vec::new();
    for (v, d) in Variable::ALL.iter().zip(&decompositions) {
        aliases.push(
            recover(&d.samples[0], &d.samples[1], &alias_options).map_err(|source| {
                PipelineError::Engine {
                    stage: "two-sample recovery",
                    variable: v.key(),
                    source,
                }
            })?,
        );
    }
    let n_short: usize = aliases
        .iter()
        .map(|a| a.lines.iter().filter(|l| l.aliased).count())
        .sum();
    timings.recover = t.elapsed().as_secs_f64();
    events(PipelineEvent::StageFinished {
        stage: "recover",
        seconds: timings.recover,
        summary: format!(
            "{n_short} short-period terms recovered (shortest recoverable period {:.2} d)",
            aliases[0].shortest_period * 365.25
        ),
    });

    // 5. Identification.
    let t = stage("identify", events);
    let mut modes = modes::orbital_modes(&titan, rhea.as_ref(), iapetus.as_ref());
    let index = |v: Variable| Variable::ALL.iter().position(|&x| x == v).unwrap_or(0);
    let analytic_frequencies = analytic.exact.frequencies_rad_per_year;
    let free = [
        ("φu", Variable::BigP, analytic_frequencies.u),
        ("φv", Variable::Rho, analytic_frequencies.v),
        ("φw", Variable::EtaXi, analytic_frequencies.w),
    ];
    // φu, φv, φw: Laskar's reliability test (see [`reliability`]): the member of the
    // free term that is stable under a change of window order.
    let mut measured = [0.0; 3];
    let mut free_modes = Vec::new();
    for (slot, &(name, v, f_analytic)) in free.iter().enumerate() {
        let i = index(v);
        let d = &decompositions[i];
        let excluded: Vec<usize> = aliases[i]
            .lines
            .iter()
            .filter(|l| l.aliased)
            .map(|l| l.second_index)
            .collect();
        let measurement = reliability::measure_free_mode(
            &d.samples[1],
            &d.alternate_window,
            &excluded,
            f_analytic.abs(),
            d.samples[1].resolution(),
        );
        // No silent NaN: a run too short to resolve a free mode cannot give its period.
        let m = measurement.ok_or_else(|| PipelineError::FreeModeNotMeasured {
            mode: name,
            variable: v.name(),
            analytical_period_years: std::f64::consts::TAU / f_analytic.abs(),
            span_years: std::f64::consts::TAU / d.samples[1].resolution(),
            excluded_short_periods: excluded.len(),
        })?;
        let (frequency, sigma, source) = {
            {
                let member = m.member();
                let others: Vec<String> = m
                    .members
                    .iter()
                    .enumerate()
                    .filter(|&(j, _)| j != m.chosen)
                    .map(|(_, o)| {
                        format!(
                            "{} member {:.5} yr moves by {}",
                            if o.frequency > 0.0 { "+" } else { "−" },
                            std::f64::consts::TAU / o.frequency.abs(),
                            o.window_shift
                                .map_or("(no counterpart)".to_string(), |x| format!("{x:.1e}"))
                        )
                    })
                    .collect();
                (
                    m.frequency_rad_per_year,
                    m.uncertainty_rad_per_year,
                    format!(
                        "measured: the {}term of {} within 10% of the analytical {:.4} yr most stable under window order 1 → {} (shift {} rad/yr){}",
                        if m.members.len() > 1 {
                            if member.frequency > 0.0 { "+ " } else { "− " }
                        } else {
                            ""
                        },
                        v.name(),
                        std::f64::consts::TAU / f_analytic.abs(),
                        reliability::ALTERNATE_WINDOW_ORDER,
                        member
                            .window_shift
                            .map_or("none: no counterpart".to_string(), |x| format!("{x:.1e}")),
                        if others.is_empty() {
                            String::new()
                        } else {
                            format!("; {}", others.join("; "))
                        }
                    ),
                )
            }
        };
        measured[slot] = frequency;
        free_modes.push(m);
        modes.push(ModeSource {
            name: name.to_string(),
            frequency_rad_per_year: frequency,
            sigma_rad_per_year: sigma,
            source,
            fallback: false,
        });
    }
    let mode_set = modes::mode_set(&modes).map_err(|source| PipelineError::Engine {
        stage: "mode set",
        variable: "-",
        source,
    })?;
    let engine_err = |stage, v: Variable| {
        move |source| PipelineError::Engine {
            stage,
            variable: v.key(),
            source,
        }
    };
    let long = Identifier::builder(mode_set.clone())
        .max_order(MAX_ORDER)
        .max_runners_up(MAX_RUNNERS_UP)
        .tolerance(settings.identify_tolerance_rad_per_year)
        .build()
        .map_err(engine_err("identifier", Variable::BigP))?;
    let resolution_of_run = decompositions[0].samples[1].resolution();
    let equivalence_rad_per_year = settings.resolution_equivalence_fraction * resolution_of_run;
    let long_blend = Identifier::builder(mode_set.clone())
        .max_order(MAX_ORDER)
        .max_runners_up(MAX_RUNNERS_UP)
        .tolerance(equivalence_rad_per_year.max(settings.identify_tolerance_rad_per_year))
        .build()
        .map_err(engine_err("identifier", Variable::BigP))?;
    let short = Identifier::builder(mode_set.clone())
        .tolerance(settings.short_period_tolerance_rad_per_year)
        .build()
        .map_err(engine_err("identifier", Variable::BigP))?;
    let mut variables = Vec::new();
    for ((&v, d), alias) in Variable::ALL.iter().zip(decompositions).zip(aliases) {
        let form = v.paper_table().form;
        let real = form != SeriesForm::Complex;
        let mut terms = Vec::new();
        let resolution = d.samples[1].resolution();
        for (j, term) in d.samples[1].terms.iter().enumerate() {
            let line = alias
                .lines
                .iter()
                .find(|l| l.second_index == j && l.aliased);
            let result = match line {
                Some(l) => {
                    let f = l.solution.frequency;
                    let id = short
                        .identify_frequency(f, l.frequency_sigma, real)
                        .map_err(engine_err("identification", v))?;
                    let h1_term = &d.samples[0].terms[l.first_index];
                    TermResult {
                        frequency: f,
                        frequency_sigma: l.frequency_sigma,
                        window_shift_rad_per_year: None,
                        period_years: std::f64::consts::TAU / f,
                        amplitude: term.amplitude,
                        phase_deg: to_deg(table_phase(form, l.phase)),
                        short_period: Some(ShortPeriod {
                            period_days: std::f64::consts::TAU / f * 365.25,
                            k1: l.solution.k1,
                            k2: l.solution.k2,
                            k1_residual: l.solution.k1_residual,
                            k2_residual: l.solution.k2_residual,
                            detected_period_h1_years: h1_term.period(),
                            detected_period_h2_years: term.period(),
                        }),
                        identification: label_of(&id, &mode_set),
                    }
                }
                None => {
                    let shift = reliability::window_shift(term, &d.alternate_window, resolution);
                    let uncertainty = term_uncertainty(term.frequency_sigma, shift, resolution);
                    let (id, note, within_sigma) = identify_long_period(
                        &long,
                        &long_blend,
                        term.frequency,
                        uncertainty,
                        real,
                        equivalence_rad_per_year,
                    )
                    .map_err(engine_err("identification", v))?;
                    TermResult {
                        frequency: term.frequency,
                        frequency_sigma: term.frequency_sigma,
                        window_shift_rad_per_year: shift,
                        period_years: term.period(),
                        amplitude: term.amplitude,
                        phase_deg: to_deg(table_phase(form, term.phase)),
                        short_period: None,
                        identification: {
                            let mut label = label_of(&id, &mode_set);
                            label.note = note;
                            for (a, c) in label
                                .alternatives
                                .iter_mut()
                                .zip(id.equally_good.iter().chain(&id.runners_up))
                            {
                                a.within_sigma = within_sigma.contains(&c.combination);
                            }
                            label
                        },
                    }
                }
            };
            terms.push(result);
        }
        variables.push(VariableResult {
            variable: v,
            decompositions: d.samples,
            alternate_window: d.alternate_window,
            alias,
            terms,
        });
    }
    timings.identify = t.elapsed().as_secs_f64();
    let identified: usize = variables
        .iter()
        .flat_map(|v| &v.terms)
        .filter(|t| t.identification.status != "unidentified")
        .count();
    let total: usize = variables.iter().map(|v| v.terms.len()).sum();
    events(PipelineEvent::StageFinished {
        stage: "identify",
        seconds: timings.identify,
        summary: format!(
            "{identified}/{total} terms named; φu, φv, φw measured at {:.5}, {:.5}, {:.5} yr",
            std::f64::consts::TAU / measured[0],
            std::f64::consts::TAU / measured[1],
            std::f64::consts::TAU / measured[2]
        ),
    });

    // 6. Comparison, tables, report, summary.
    let t = stage("tables", events);
    let k = &variables[index(Variable::K)];
    // K*: the zero-frequency term of K (by frequency, not by label: the label depends on
    // the identification's tolerance).
    let k_resolution = k.decompositions[1].resolution();
    let k_star_rad = k
        .terms
        .iter()
        .filter(|t| t.short_period.is_none() && t.frequency.abs() < 0.5 * k_resolution)
        .max_by(|a, b| a.amplitude.total_cmp(&b.amplitude))
        .map(|t| t.amplitude * t.phase_deg.to_radians().cos())
        .ok_or(PipelineError::NoConstantTerm { variable: "K" })?;
    let inclination = run.series[1].column(Column::I6);
    let mean_inclination_rad = inclination.iter().sum::<f64>() / inclination.len().max(1) as f64;
    let comparison = Comparison {
        k_star_rad,
        epsilon_arcmin: (k_star_rad - mean_inclination_rad).to_degrees() * 60.0,
        t_u_years: std::f64::consts::TAU / measured[0],
        t_v_years: std::f64::consts::TAU / measured[1],
        t_w_years: std::f64::consts::TAU / measured[2],
        mean_inclination_rad,
        k_star_analytical_rad: analytic.equilibrium.k_star_rad,
        periods_paper_formulas_years: analytic.paper_formulas.periods_years.to_array(),
        periods_exact_years: analytic.exact.periods_years.to_array(),
    };
    let mut output = PipelineOutput {
        settings: settings.clone(),
        analytic,
        run,
        modes,
        free_modes,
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
    output.timings.tables = t.elapsed().as_secs_f64();
    let tables_seconds = output.timings.tables;
    events(PipelineEvent::StageFinished {
        stage: "tables",
        seconds: tables_seconds,
        summary: format!(
            "K* = {:.8e} rad, ε = {:.3}′, T_u = {:.5} y, T_v = {:.5} y, T_w = {:.5} y",
            output.comparison.k_star_rad,
            output.comparison.epsilon_arcmin,
            output.comparison.t_u_years,
            output.comparison.t_v_years,
            output.comparison.t_w_years
        ),
    });

    // 7. Figures.
    if let (Some(dir), true) = (settings.out_dir.clone(), settings.figures) {
        let t = stage("plot", events);
        let files = figures::draw_all(&output, &dir)?;
        output.timings.plot = t.elapsed().as_secs_f64();
        events(PipelineEvent::StageFinished {
            stage: "plot",
            seconds: output.timings.plot,
            summary: format!("{} figures", files.len()),
        });
        output.files.extend(files);
    }
    output.timings.total = started.elapsed().as_secs_f64();
    output.summary_json = report::summary_json(&output);
    if let Some(dir) = &settings.out_dir {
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
    }
    Ok(output)
}

#[cfg(test)]
mod tests {
    use super::*;
    use naff::identify::ProperMode;

    /// φ6, Φ6, Φ8 of TASS1.7 (Table propmodes): φ6 + Φ6 = 2.6e-6 rad/yr, unresolvable over
    /// 9000 years (resolution 6.9e-4 rad/yr).
    fn identifiers(equivalence: f64) -> (Identifier, Identifier) {
        let modes = ModeSet::new(vec![
            ProperMode::new("φ6", 0.00893386),
            ProperMode::new("Φ6", -0.00893124),
            ProperMode::new("Φ8", -0.00192554),
        ])
        .unwrap();
        let build = |floor| {
            Identifier::builder(modes.clone())
                .max_order(MAX_ORDER)
                .max_runners_up(MAX_RUNNERS_UP)
                .tolerance(floor)
                .build()
                .unwrap()
        };
        (build(0.0), build(equivalence))
    }

    /// Table R row 5 with TASS: the line at 0.00193498 rad/yr (σ 6e-7) is 9.4e-6 from −Φ8;
    /// within σ only 3φ6 + 3Φ6 − Φ8 fits, 7.9e-6 away from −Φ8: the simpler is kept.
    #[test]
    fn lower_order_combination_within_the_resolution_is_preferred() {
        let equivalence = 2.1e-5;
        let (strict, blend) = identifiers(equivalence);
        let sigma_only = strict.identify_frequency(0.00193498, 6e-7, true).unwrap();
        assert_eq!(sigma_only.best.as_ref().unwrap().combination.order(), 7);
        let (id, note, within_sigma) =
            identify_long_period(&strict, &blend, 0.00193498, 6e-7, true, equivalence).unwrap();
        let best = id.best.unwrap();
        assert_eq!(best.label, "−Φ8");
        assert!(note.unwrap().contains("3φ6 + 3Φ6 − Φ8"));
        assert!(!within_sigma.contains(&best.combination));
    }

    /// ηq + iξq row 3 with TASS: 0.01786492 ± 3.4e-7 is φ6 − Φ6 (residual −1.9e-7), not
    /// −2Φ6 (2.4e-6, 7σ off): same order, so the σ-based choice stands even though −2Φ6
    /// has fewer modes and is within the resolution floor.
    #[test]
    fn same_order_combination_outside_sigma_does_not_replace_the_fit() {
        let equivalence = 2.1e-5;
        let (strict, blend) = identifiers(equivalence);
        let (id, note, _) =
            identify_long_period(&strict, &blend, 0.01786492, 3.4e-7, false, equivalence).unwrap();
        assert_eq!(id.best.unwrap().label, "φ6 − Φ6");
        assert!(note.is_none());
        // With the old fixed floor alone, −2Φ6 (one mode) would have won.
        let old = blend.identify_frequency(0.01786492, 3.4e-7, false).unwrap();
        assert_eq!(old.best.unwrap().label, "−2Φ6");
    }
}
