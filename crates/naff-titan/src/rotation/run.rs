//! The numerical run of Sect. 4.1: initial conditions (Table 8 \[tab:condini1\]),
//! constant-step ABM integration, decimated samples, CSV and a JSON manifest.
//!
//! See the module documentation of [`super`] for a complete call.

use super::error::RotationError;
use super::hamiltonian::{ModelVariants, RotationModel, RotationState};
use super::system::{OrbitSource, RotationSystem};
use crate::constants::HamiltonianCoefficients;
use crate::ephemeris::OrbitState;
use crate::ode::{Abm, AbmOptions};
use serde::{Deserialize, Serialize};
use std::io::{BufRead, BufWriter, Write};
use std::path::Path;

/// How K0 of Table 8 \[tab:condini1\] is computed.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum ObliquityFormula {
    /// K0 = (δ1+δ2)/(δ1+δ2 − Ω̇60/n6) · I60, eq. (38) \[equ:hs\] of Henrard & Schwanen (2004) at the
    /// initial epoch. The default. The printed eq. (55) \[equ:kzero\] lacks the factor I: it is a
    /// ratio close to 1 (K0 ≈ 1 rad, 57°), not an obliquity near the Cassini state, and
    /// the text says the equation "is very similar to (hs)" (eq. (38)) and is used "to be sure that
    /// the system is near the equilibrium"; only the form with I does that.
    #[default]
    WithInclination,
    /// K0 = (δ1+δ2)/(δ1+δ2 − Ω̇60/n6), eq. (55) \[equ:kzero\] as printed. Kept for variant runs.
    PrintedKzero,
}

/// The initial conditions of Table 8 \[tab:condini1\] ("Initial conditions"), at t0:
/// p0 = λ60 − π, r0 = −Ω60, ξ0, η0, P0 = 1 − (Ω̇60/n6)(1 − cos K0) + ΔP,
/// R0 = f_R · P0 (1 − cos K0).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct InitialConditionSettings {
    /// By default, [`ObliquityFormula::WithInclination`].
    pub obliquity_formula: ObliquityFormula,
    /// ξ0. By default, 1e-4 (Table 8 \[tab:condini1\]).
    pub xi_q: f64,
    /// η0. By default, 1e-4 (Table 8 \[tab:condini1\]).
    pub eta_q: f64,
    /// ΔP added to P0. By default, 1e-4 (Table 8 \[tab:condini1\]).
    pub big_p_offset: f64,
    /// f_R in R0. By default, 1.0001 (Table 8 \[tab:condini1\]).
    pub big_r_factor: f64,
}

impl Default for InitialConditionSettings {
    fn default() -> Self {
        Self {
            obliquity_formula: ObliquityFormula::WithInclination,
            xi_q: 1e-4,
            eta_q: 1e-4,
            big_p_offset: 1e-4,
            big_r_factor: 1.0001,
        }
    }
}

/// The initial state and the K0 that produced it.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct InitialConditions {
    /// The state at t0.
    pub state: RotationState,
    /// K0, rad.
    pub k0_rad: f64,
}

/// Table 8 \[tab:condini1\] ("Initial conditions") from the orbit at t0.
pub fn initial_conditions(
    coefficients: &HamiltonianCoefficients,
    orbit: &OrbitState,
    settings: &InitialConditionSettings,
) -> InitialConditions {
    let n6 = coefficients.n_rad_per_year;
    let node_rate_over_n = orbit.node_rate_rad_per_year / n6;
    let delta_sum = coefficients.delta1 + coefficients.delta2;
    let ratio = delta_sum / (delta_sum - node_rate_over_n);
    let k0_rad = match settings.obliquity_formula {
        ObliquityFormula::WithInclination => ratio * orbit.inclination_rad,
        ObliquityFormula::PrintedKzero => ratio,
    };
    let one_minus_cos_k0 = 2.0 * (0.5 * k0_rad).sin().powi(2);
    let big_p = 1.0 - node_rate_over_n * one_minus_cos_k0 + settings.big_p_offset;
    InitialConditions {
        state: RotationState {
            p_rad: orbit.mean_longitude_rad - std::f64::consts::PI,
            big_p,
            r_rad: -orbit.node_longitude_rad,
            big_r: settings.big_r_factor * big_p * one_minus_cos_k0,
            xi_q: settings.xi_q,
            eta_q: settings.eta_q,
        },
        k0_rad,
    }
}

/// The settings of a run. [`RunSettings::validate`] checks them (called by
/// [`integrate`]).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct RunSettings {
    /// Start time, Julian years from J1980. By default, −4500 (Sect. 4.1).
    pub start_years: f64,
    /// Length of the run, years; the run makes ceil(span/h) steps, so it covers at least
    /// this. By default, 9059.5584 = 65536 × 864 × 1.6e-4 (Sect. 4.2).
    pub span_years: f64,
    /// The constant step h, years; negative integrates backward. By default, 1.6e-4
    /// (Sect. 4.1).
    pub step_years: f64,
    /// Keep every D-th step, for each D. By default, [848, 864] (Sect. 4.2).
    pub decimations: Vec<usize>,
    /// At most this many samples per decimation. By default, 65536 (Sect. 4.2).
    pub max_samples: usize,
    /// By default, [`InitialConditionSettings::default`].
    pub initial: InitialConditionSettings,
    /// Report progress every this many steps. By default, 65536.
    pub progress_every_steps: u64,
}

impl Default for RunSettings {
    fn default() -> Self {
        Self {
            start_years: -4500.0,
            span_years: 9059.5584,
            step_years: 1.6e-4,
            decimations: vec![848, 864],
            max_samples: 65536,
            initial: InitialConditionSettings::default(),
            progress_every_steps: 65536,
        }
    }
}

/// The ABM order; a decimation must be at least this (the first samples after t0 come
/// after the starter).
const MIN_DECIMATION: usize = 10;

impl RunSettings {
    /// Checks every setting; the one place where they are validated.
    pub fn validate(&self) -> Result<(), RotationError> {
        let invalid = |name, value: String, reason| {
            Err(RotationError::InvalidSetting {
                name,
                value,
                reason,
            })
        };
        if !self.start_years.is_finite() {
            return invalid(
                "start_years",
                self.start_years.to_string(),
                "must be finite",
            );
        }
        if !(self.span_years.is_finite() && self.span_years > 0.0) {
            return invalid(
                "span_years",
                self.span_years.to_string(),
                "must be finite and > 0",
            );
        }
        if !(self.step_years.is_finite() && self.step_years != 0.0) {
            return invalid(
                "step_years",
                self.step_years.to_string(),
                "must be finite and non-zero",
            );
        }
        if self.span_years / self.step_years.abs() > 1e12 {
            return invalid(
                "step_years",
                self.step_years.to_string(),
                "more than 1e12 steps",
            );
        }
        if self.total_steps() < MIN_DECIMATION as u64 {
            return invalid(
                "span_years",
                self.span_years.to_string(),
                "the run must make at least 10 steps",
            );
        }
        if self.decimations.is_empty() {
            return invalid("decimations", "[]".into(), "at least one decimation");
        }
        if let Some(&d) = self.decimations.iter().find(|&&d| d < MIN_DECIMATION) {
            return invalid(
                "decimations",
                d.to_string(),
                "each must be at least 10 (the ABM order)",
            );
        }
        let mut sorted = self.decimations.clone();
        sorted.sort_unstable();
        sorted.dedup();
        if sorted.len() != self.decimations.len() {
            return invalid(
                "decimations",
                format!("{:?}", self.decimations),
                "must be distinct",
            );
        }
        if self.max_samples < 2 {
            return invalid("max_samples", self.max_samples.to_string(), "at least 2");
        }
        if self.progress_every_steps == 0 {
            return invalid("progress_every_steps", "0".into(), "must be > 0");
        }
        let i = &self.initial;
        for (name, v) in [
            ("initial.xi_q", i.xi_q),
            ("initial.eta_q", i.eta_q),
            ("initial.big_p_offset", i.big_p_offset),
            ("initial.big_r_factor", i.big_r_factor),
        ] {
            if !v.is_finite() {
                return invalid(name, v.to_string(), "must be finite");
            }
        }
        if i.big_r_factor <= 0.0 {
            return invalid(
                "initial.big_r_factor",
                i.big_r_factor.to_string(),
                "must be > 0",
            );
        }
        Ok(())
    }

    /// The number of steps, ceil(span/|h|) (with a 1e-9 relative tolerance so that
    /// 9059.5584 / 1.6e-4 gives exactly 56 622 240).
    pub fn total_steps(&self) -> u64 {
        let ratio = self.span_years / self.step_years.abs();
        (ratio * (1.0 - 1e-9)).ceil() as u64
    }

    /// Samples per decimation D: min(max_samples, total_steps / D + 1).
    pub fn samples_for(&self, decimation: usize) -> usize {
        let possible = self.total_steps() / decimation as u64 + 1;
        possible.min(self.max_samples as u64) as usize
    }
}

/// Progress of a run.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Progress {
    /// Steps done.
    pub steps_done: u64,
    /// Steps in the run.
    pub steps_total: u64,
}

/// The columns of a sample, in CSV order.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Column {
    /// t, Julian years from J1980.
    T,
    /// P.
    BigP,
    /// R.
    BigR,
    /// p, rad (not reduced).
    P,
    /// r, rad.
    R,
    /// ξq.
    XiQ,
    /// ηq.
    EtaQ,
    /// σ = p − λ6 + π in [−π, π), rad.
    Sigma,
    /// ρ = r + Ω6 in [−π, π), rad.
    Rho,
    /// K, rad.
    K,
    /// J, rad.
    J,
    /// Titan's inclination I6, rad.
    I6,
}

impl Column {
    /// All columns, in CSV order.
    pub const ALL: [Column; 12] = [
        Column::T,
        Column::BigP,
        Column::BigR,
        Column::P,
        Column::R,
        Column::XiQ,
        Column::EtaQ,
        Column::Sigma,
        Column::Rho,
        Column::K,
        Column::J,
        Column::I6,
    ];
    /// The CSV header name.
    pub fn name(self) -> &'static str {
        match self {
            Column::T => "t",
            Column::BigP => "P",
            Column::BigR => "R",
            Column::P => "p",
            Column::R => "r",
            Column::XiQ => "xi_q",
            Column::EtaQ => "eta_q",
            Column::Sigma => "sigma",
            Column::Rho => "rho",
            Column::K => "K",
            Column::J => "J",
            Column::I6 => "I6",
        }
    }
}

/// One sample: the values of [`Column::ALL`] in order.
pub type Sample = [f64; 12];

/// The samples of one decimation.
#[derive(Debug, Clone, PartialEq)]
pub struct SampleSeries {
    /// D: one sample every D steps.
    pub decimation: usize,
    /// The sample spacing D·h, years.
    pub dt_years: f64,
    /// The samples, the first at t0.
    pub samples: Vec<Sample>,
}

impl SampleSeries {
    /// One column as a vector.
    pub fn column(&self, column: Column) -> Vec<f64> {
        let index = Column::ALL.iter().position(|&c| c == column).unwrap_or(0);
        self.samples.iter().map(|s| s[index]).collect()
    }

    /// One column as a real series, with t0 the first sample's time.
    pub fn real_series(&self, column: Column) -> naff::Result<naff::Series> {
        naff::Series::real(self.column(column), self.dt_years, self.first_time())
    }

    /// ηq + iξq as a complex series, with t0 the first sample's time.
    pub fn wobble_series(&self) -> naff::Result<naff::Series> {
        let z = self
            .column(Column::EtaQ)
            .iter()
            .zip(self.column(Column::XiQ))
            .map(|(&eta, xi)| naff::Complex64::new(eta, xi))
            .collect();
        naff::Series::complex(z, self.dt_years, self.first_time())
    }

    fn first_time(&self) -> f64 {
        self.samples.first().map_or(0.0, |s| s[0])
    }

    /// The file name in an output directory, `samples_<D>.csv`.
    pub fn file_name(decimation: usize) -> String {
        format!("samples_{decimation}.csv")
    }

    /// Writes the CSV (header `t,P,R,p,r,xi_q,eta_q,sigma,rho,K,J,I6`, shortest
    /// round-trip decimal representation).
    pub fn write_csv(&self, path: &Path) -> Result<(), RotationError> {
        let io = |e: std::io::Error| RotationError::Io {
            path: path.display().to_string(),
            message: e.to_string(),
        };
        let mut out = BufWriter::new(std::fs::File::create(path).map_err(io)?);
        let header: Vec<&str> = Column::ALL.iter().map(|c| c.name()).collect();
        writeln!(out, "{}", header.join(",")).map_err(io)?;
        for s in &self.samples {
            let mut line = String::with_capacity(256);
            for (i, v) in s.iter().enumerate() {
                if i > 0 {
                    line.push(',');
                }
                line.push_str(&format!("{v:e}"));
            }
            writeln!(out, "{line}").map_err(io)?;
        }
        out.flush().map_err(io)
    }

    /// Reads a CSV written by [`SampleSeries::write_csv`]. The decimation and spacing are
    /// not in the file: pass them (from the manifest).
    pub fn read_csv(path: &Path, decimation: usize, dt_years: f64) -> Result<Self, RotationError> {
        let shown = path.display().to_string();
        let file = std::fs::File::open(path).map_err(|e| RotationError::Io {
            path: shown.clone(),
            message: e.to_string(),
        })?;
        let mut samples = Vec::new();
        for (row, line) in std::io::BufReader::new(file).lines().enumerate() {
            let line = line.map_err(|e| RotationError::Io {
                path: shown.clone(),
                message: e.to_string(),
            })?;
            let fields: Vec<&str> = line.split(',').collect();
            if row == 0 {
                let expected: Vec<&str> = Column::ALL.iter().map(|c| c.name()).collect();
                if fields != expected {
                    return Err(RotationError::BadSamples {
                        path: shown,
                        row: 1,
                        column: "header".into(),
                        message: format!("expected {}, got {line}", expected.join(",")),
                    });
                }
                continue;
            }
            if fields.len() != Column::ALL.len() {
                return Err(RotationError::BadSamples {
                    path: shown,
                    row: row + 1,
                    column: "*".into(),
                    message: format!("{} fields, expected {}", fields.len(), Column::ALL.len()),
                });
            }
            let mut sample = [0.0; 12];
            for (i, f) in fields.iter().enumerate() {
                sample[i] = match f.trim().parse::<f64>() {
                    Ok(v) if v.is_finite() => v,
                    _ => {
                        return Err(RotationError::BadSamples {
                            path: shown,
                            row: row + 1,
                            column: Column::ALL[i].name().into(),
                            message: format!("not a finite number: {f:?}"),
                        })
                    }
                };
            }
            samples.push(sample);
        }
        Ok(Self {
            decimation,
            dt_years,
            samples,
        })
    }
}

/// The result of a run.
#[derive(Debug, Clone, PartialEq)]
pub struct RunOutput {
    /// The settings of the run.
    pub settings: RunSettings,
    /// The model's coefficients.
    pub coefficients: HamiltonianCoefficients,
    /// The model's variants.
    pub variants: ModelVariants,
    /// The orbit source's name.
    pub ephemeris: String,
    /// The initial conditions.
    pub initial: InitialConditions,
    /// Steps made.
    pub steps: u64,
    /// One series per decimation, in the order of the settings.
    pub series: Vec<SampleSeries>,
    /// Wall-clock time of the integration, seconds (for the manifest only).
    pub elapsed_seconds: f64,
}

/// The JSON manifest of an output directory.
#[derive(Debug, Clone, Serialize)]
struct Manifest<'a> {
    paper: &'static str,
    section: &'static str,
    state_vector: &'static str,
    ephemeris: &'a str,
    settings: &'a RunSettings,
    coefficients: &'a HamiltonianCoefficients,
    variants: &'a ModelVariants,
    initial: &'a InitialConditions,
    steps: u64,
    elapsed_seconds: f64,
    files: Vec<ManifestFile>,
}

#[derive(Debug, Clone, Serialize)]
struct ManifestFile {
    file: String,
    decimation: usize,
    dt_years: f64,
    samples: usize,
    t_first_years: f64,
    t_last_years: f64,
    columns: Vec<&'static str>,
}

impl RunOutput {
    /// The series of decimation D.
    pub fn series(&self, decimation: usize) -> Option<&SampleSeries> {
        self.series.iter().find(|s| s.decimation == decimation)
    }

    /// The JSON manifest (settings, coefficients, variants, initial state, files).
    pub fn manifest_json(&self) -> String {
        let files = self
            .series
            .iter()
            .map(|s| ManifestFile {
                file: SampleSeries::file_name(s.decimation),
                decimation: s.decimation,
                dt_years: s.dt_years,
                samples: s.samples.len(),
                t_first_years: s.samples.first().map_or(f64::NAN, |x| x[0]),
                t_last_years: s.samples.last().map_or(f64::NAN, |x| x[0]),
                columns: Column::ALL.iter().map(|c| c.name()).collect(),
            })
            .collect();
        let manifest = Manifest {
            paper: "Noyelles, Lemaitre & Vienne (2008), A&A 478, 959",
            section: "4.1",
            state_vector: "[p - n t, P, r, R, xi_q, eta_q]",
            ephemeris: &self.ephemeris,
            settings: &self.settings,
            coefficients: &self.coefficients,
            variants: &self.variants,
            initial: &self.initial,
            steps: self.steps,
            elapsed_seconds: self.elapsed_seconds,
            files,
        };
        serde_json::to_string_pretty(&manifest).unwrap_or_else(|e| format!("{{\"error\":\"{e}\"}}"))
    }

    /// Writes `samples_<D>.csv` per decimation and `manifest.json` into `dir` (created
    /// if needed).
    pub fn write_to_dir(&self, dir: impl AsRef<Path>) -> Result<(), RotationError> {
        let dir = dir.as_ref();
        std::fs::create_dir_all(dir).map_err(|e| RotationError::Io {
            path: dir.display().to_string(),
            message: e.to_string(),
        })?;
        for s in &self.series {
            s.write_csv(&dir.join(SampleSeries::file_name(s.decimation)))?;
        }
        let path = dir.join("manifest.json");
        std::fs::write(&path, self.manifest_json()).map_err(|e| RotationError::Io {
            path: path.display().to_string(),
            message: e.to_string(),
        })
    }
}

/// A run read back from an output directory written by [`RunOutput::write_to_dir`].
#[derive(Debug, Clone, PartialEq)]
pub struct StoredRun {
    /// The settings, from `manifest.json`.
    pub settings: RunSettings,
    /// The orbit source's name, from `manifest.json`.
    pub ephemeris: String,
    /// One series per file listed in the manifest, in its order.
    pub series: Vec<SampleSeries>,
}

impl StoredRun {
    /// The series of decimation D.
    pub fn series(&self, decimation: usize) -> Option<&SampleSeries> {
        self.series.iter().find(|s| s.decimation == decimation)
    }
}

/// Reads `manifest.json` and the sample files it lists from `dir`, so that a long run
/// can be analysed again without integrating it again.
pub fn read_run_dir(dir: impl AsRef<Path>) -> Result<StoredRun, RotationError> {
    let dir = dir.as_ref();
    let path = dir.join("manifest.json");
    let shown = path.display().to_string();
    let bad = |column: &str, message: String| RotationError::BadSamples {
        path: shown.clone(),
        row: 0,
        column: column.to_owned(),
        message,
    };
    let text = std::fs::read_to_string(&path).map_err(|e| RotationError::Io {
        path: shown.clone(),
        message: e.to_string(),
    })?;
    let manifest: serde_json::Value =
        serde_json::from_str(&text).map_err(|e| bad("manifest", e.to_string()))?;
    let settings: RunSettings = serde_json::from_value(manifest["settings"].clone())
        .map_err(|e| bad("settings", e.to_string()))?;
    let ephemeris = manifest["ephemeris"]
        .as_str()
        .ok_or_else(|| bad("ephemeris", "missing".into()))?
        .to_owned();
    let files = manifest["files"]
        .as_array()
        .ok_or_else(|| bad("files", "missing".into()))?;
    let mut series = Vec::with_capacity(files.len());
    for file in files {
        let name = file["file"]
            .as_str()
            .ok_or_else(|| bad("files.file", format!("{file}")))?;
        let decimation = file["decimation"]
            .as_u64()
            .ok_or_else(|| bad("files.decimation", format!("{file}")))?
            as usize;
        let dt_years = file["dt_years"]
            .as_f64()
            .ok_or_else(|| bad("files.dt_years", format!("{file}")))?;
        series.push(SampleSeries::read_csv(
            &dir.join(name),
            decimation,
            dt_years,
        )?);
    }
    Ok(StoredRun {
        settings,
        ephemeris,
        series,
    })
}

fn sample<O: OrbitSource>(system: &mut RotationSystem<O>, t: f64, y: &[f64]) -> Sample {
    let model = *system.model();
    let orbit = system.angles(t);
    let derived = model.derived_angles(t, y, &orbit);
    [
        t,
        y[1],
        y[3],
        y[0] + model.n_rad_per_year() * t,
        y[2],
        y[4],
        y[5],
        derived.sigma_rad,
        derived.rho_rad,
        derived.obliquity_k_rad,
        derived.wobble_j_rad,
        orbit.inclination_rad,
    ]
}

/// Makes `n` PECE steps of the rotation's integrator: the hot loop of a run.
///
/// On x86-64 CPUs with AVX2 and FMA it runs a copy of the loop compiled with those
/// features (three-operand encodings, and the integrator's sums as fused multiply-adds,
/// see [`Abm::step_fused`]), chosen at run time; results then differ from the portable
/// loop by rounding only (~1e-16 per step).
pub fn step_n<O: OrbitSource>(abm: &mut Abm<RotationSystem<O>>, n: u64) {
    #[cfg(target_arch = "x86_64")]
    if naff::simd::use_avx2_fma() {
        // SAFETY: the CPU supports AVX2 and FMA (`use_avx2_fma` checks it).
        unsafe { step_n_avx2_fma(abm, n) };
        return;
    }
    step_n_portable(abm, n);
}

/// [`step_n`]'s portable loop (the reference for the AVX2/FMA one).
pub fn step_n_portable<O: OrbitSource>(abm: &mut Abm<RotationSystem<O>>, n: u64) {
    for _ in 0..n {
        abm.step();
    }
}

/// [`step_n`]'s loop with AVX2 and FMA; the integrator step and the vector field are
/// `#[inline(always)]`, so they are compiled into it with these features.
///
/// # Safety
/// The CPU must support AVX2 and FMA.
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2,fma")]
pub unsafe fn step_n_avx2_fma<O: OrbitSource>(abm: &mut Abm<RotationSystem<O>>, n: u64) {
    for _ in 0..n {
        abm.step_fused();
    }
}

/// Integrates the rotation of `model` forced by `source` with the settings, calling
/// `progress` every `settings.progress_every_steps` steps and at the end.
pub fn integrate<O: OrbitSource>(
    model: RotationModel,
    source: O,
    settings: &RunSettings,
    progress: &mut dyn FnMut(Progress),
) -> Result<RunOutput, RotationError> {
    settings.validate()?;
    let started = std::time::Instant::now();
    let t0 = settings.start_years;
    let h = settings.step_years;
    let total = settings.total_steps();
    let mut system = RotationSystem::new(model, source);
    let ephemeris = system.source().name().to_owned();
    let orbit0 = system.orbit(t0);
    let initial = initial_conditions(model.coefficients(), &orbit0, &settings.initial);
    let y0 = model.to_vector(t0, &initial.state);
    if let Some(component) = y0.iter().position(|v| !v.is_finite()) {
        return Err(RotationError::NonFinite {
            step: 0,
            t_years: t0,
            component,
        });
    }

    let wanted: Vec<usize> = settings
        .decimations
        .iter()
        .map(|&d| settings.samples_for(d))
        .collect();
    let mut series: Vec<SampleSeries> = settings
        .decimations
        .iter()
        .zip(&wanted)
        .map(|(&d, &count)| SampleSeries {
            decimation: d,
            dt_years: d as f64 * h,
            samples: Vec::with_capacity(count),
        })
        .collect();
    let first = sample(&mut system, t0, &y0);
    for s in &mut series {
        s.samples.push(first);
    }

    let mut abm = Abm::new(system, t0, &y0, h, AbmOptions::default())?;
    let mut next_progress = settings.progress_every_steps;
    while abm.step_count() < total {
        // Step in one stretch up to the next sample or progress report.
        let k = abm.step_count();
        let next_sample = series
            .iter()
            .zip(&wanted)
            .filter(|(s, &count)| s.samples.len() < count)
            .map(|(s, _)| (k / s.decimation as u64 + 1) * s.decimation as u64)
            .min()
            .unwrap_or(total);
        let target = next_sample.min(next_progress).min(total);
        step_n(&mut abm, target - k);
        let k = abm.step_count();
        for (s, &count) in series.iter_mut().zip(&wanted) {
            if k % s.decimation as u64 == 0 && s.samples.len() < count {
                let t = abm.time();
                let y: [f64; 6] = std::array::from_fn(|i| abm.state()[i]);
                if let Some(component) = y.iter().position(|v| !v.is_finite()) {
                    return Err(RotationError::NonFinite {
                        step: k,
                        t_years: t,
                        component,
                    });
                }
                let row = sample(abm.system_mut(), t, &y);
                s.samples.push(row);
            }
        }
        if k >= next_progress {
            progress(Progress {
                steps_done: k,
                steps_total: total,
            });
            next_progress += settings.progress_every_steps;
        }
    }
    progress(Progress {
        steps_done: abm.step_count(),
        steps_total: total,
    });
    Ok(RunOutput {
        settings: settings.clone(),
        coefficients: *model.coefficients(),
        variants: model.variants(),
        ephemeris,
        initial,
        steps: abm.step_count(),
        series,
        elapsed_seconds: started.elapsed().as_secs_f64(),
    })
}
