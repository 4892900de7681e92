//! Writing decompositions as a paper-style table, CSV or JSON, and reading the JSON back.
//!
//! Every format reports the terms in one of three forms ([`SeriesForm`]):
//! - `cos`: `A·cos(ν(t − t_origin) + φ)` (real input only),
//! - `sin`: `A·sin(ν(t − t_origin) + φ_s)` with `φ_s = φ + π/2` (real input only; the
//!   paper's tables for σ and ρ use it),
//! - `exp`: `A·exp(i(ν(t − t_origin) + φ))`. For real input each cosine of frequency ν > 0
//!   becomes two exponentials, at `+ν` with phase `φ` and at `−ν` with phase `−φ`, each of
//!   amplitude `A/2`.
//!
//! Frequencies are angular, in rad per time unit of the input; `frequency_cycles` is
//! `ν/2π`; the period is `2π/ν` (signed) in the time unit of the input. Phases are in rad
//! (`phase_deg` in degrees), referred to `phase_origin`.

use super::error::IoError;
use naff::term::{
    wrap_phase, Decomposition, RefinementReport, RefinementStop, SeriesForm, SignalKind,
    StopReason, Term,
};
use serde::{Deserialize, Serialize};
use std::collections::BTreeMap;
use std::f64::consts::FRAC_PI_2;
use std::io::Write;

/// Verdict of the identifier on one term.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum LabelStatus {
    /// One combination is best.
    Identified,
    /// Several combinations are equally good; the best-fitting is shown, the others are
    /// listed as alternatives.
    Ambiguous,
    /// Nothing fits: no label is forced.
    Unidentified,
}

/// Identification of one term as an integer combination of named fundamental frequencies
/// (filled by [`naff::identify`]; every writer shows it when present).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct TermLabel {
    /// The verdict.
    pub status: LabelStatus,
    /// Human-readable combination, such as `φv − 2Φ6 − Φ8` (`None` when unidentified).
    pub combination: Option<String>,
    /// Integer coefficient of every mode in the combination (empty when unidentified).
    pub coefficients: BTreeMap<String, i64>,
    /// `ν_term − k·ν`, rad per time unit (`None` when unidentified).
    pub residual: Option<f64>,
    /// The other, equally good combinations of an ambiguous term.
    pub alternatives: Vec<String>,
}

impl TermLabel {
    /// The label of the conjugate line at `−ν`: every coefficient negated.
    fn conjugate(&self) -> TermLabel {
        let negate = |c: &String| format!("−({c})");
        TermLabel {
            status: self.status,
            combination: self.combination.as_ref().map(negate),
            coefficients: self
                .coefficients
                .iter()
                .map(|(k, v)| (k.clone(), -v))
                .collect(),
            residual: self.residual.map(|r| -r),
            alternatives: self.alternatives.iter().map(negate).collect(),
        }
    }

    /// What the table shows: the combination, marked when ambiguous.
    pub fn display(&self) -> String {
        match (self.status, &self.combination) {
            (LabelStatus::Unidentified, _) | (_, None) => "unidentified".to_string(),
            (LabelStatus::Identified, Some(c)) => c.clone(),
            (LabelStatus::Ambiguous, Some(c)) => {
                format!("{c} (ambiguous: also {})", self.alternatives.join(", "))
            }
        }
    }
}

/// One decomposition with what the writers need to present it.
#[derive(Debug, Clone)]
pub struct Report<'a> {
    /// Name of the analysed series (the column name), if any.
    pub name: Option<String>,
    /// The decomposition.
    pub decomposition: &'a Decomposition,
    /// The form of the terms; must be allowed for the decomposition's kind.
    pub form: SeriesForm,
    /// One optional identification per term of `decomposition.terms` (same order), or none.
    pub labels: Option<&'a [Option<TermLabel>]>,
    /// Name of the input's time unit (such as `years`), shown in headers.
    pub time_unit: Option<String>,
    /// Table only: show periods in this unit, `(name, length of one input time unit in it)`.
    pub period_unit: Option<(String, f64)>,
}

/// One output row: a term in the chosen form.
#[derive(Debug, Clone, PartialEq)]
pub struct Row {
    /// 1-based position.
    pub index: usize,
    /// The term in the chosen form (phase is the sine phase for `sin`).
    pub term: Term,
    /// Its identification, if any.
    pub label: Option<TermLabel>,
}

impl Report<'_> {
    /// The rows in the chosen form.
    pub fn rows(&self) -> Vec<Row> {
        let label = |i: usize| self.labels.and_then(|l| l.get(i).cloned().flatten());
        let real = self.decomposition.kind == SignalKind::Real;
        let mut rows = Vec::with_capacity(self.decomposition.terms.len() * 2);
        for (i, t) in self.decomposition.terms.iter().enumerate() {
            match self.form {
                SeriesForm::Cos => rows.push((*t, label(i))),
                SeriesForm::Sin => rows.push((
                    Term {
                        phase: t.sine_phase(),
                        ..*t
                    },
                    label(i),
                )),
                SeriesForm::Exp if real && t.frequency != 0.0 => {
                    let half = Term {
                        amplitude: 0.5 * t.amplitude,
                        amplitude_sigma: 0.5 * t.amplitude_sigma,
                        ..*t
                    };
                    rows.push((half, label(i)));
                    let conjugate = Term {
                        frequency: -t.frequency,
                        phase: wrap_phase(-t.phase),
                        ..half
                    };
                    rows.push((conjugate, label(i).map(|l| l.conjugate())));
                }
                SeriesForm::Exp => rows.push((*t, label(i))),
            }
        }
        rows.into_iter()
            .enumerate()
            .map(|(i, (term, label))| Row {
                index: i + 1,
                term,
                label,
            })
            .collect()
    }

    fn unit(&self) -> &str {
        self.time_unit.as_deref().unwrap_or("time unit")
    }
}

// ---------------------------------------------------------------------------------------
// JSON

/// The JSON form of one decomposition, as `naff decompose --format json` writes it.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct DecompositionJson {
    /// Name of the analysed series, if any.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub name: Option<String>,
    /// `real` or `complex`.
    pub kind: String,
    /// Form of the terms: `cos`, `sin` or `exp`.
    pub series: SeriesForm,
    /// Time step, in the time unit of the input.
    pub dt: f64,
    /// Time of the first sample.
    pub t0: f64,
    /// Number of samples.
    pub n_samples: usize,
    /// Name of the time unit, if given.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub time_unit: Option<String>,
    /// Hann order p of the window.
    pub window_order: u32,
    /// Time to which phases refer.
    pub phase_origin: f64,
    /// Frequency resolution `2π/(N·dt)`, rad per time unit (null if not finite).
    #[serde(with = "nan_as_null")]
    pub resolution: f64,
    /// Why the term search stopped.
    pub stop_reason: StopReasonJson,
    /// What the iterative re-refinement did.
    pub refinement: RefinementJson,
    /// Whether the final least-squares polish was applied.
    pub polished: bool,
    /// RMS of the residual (null if not finite).
    #[serde(with = "nan_as_null")]
    pub residual_rms: f64,
    /// RMS of the input (null if not finite).
    #[serde(with = "nan_as_null")]
    pub signal_rms: f64,
    /// The stability test of the model-error estimates: `off`, `window` or `halves`.
    #[serde(default = "stability_off")]
    pub stability: String,
    /// The terms.
    pub terms: Vec<TermJson>,
}

/// The stop reason: a machine code, its numbers and a sentence.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct StopReasonJson {
    /// `max_terms`, `amplitude_floor`, `duplicate_frequency`, `noise_floor`,
    /// `residual_exhausted` or `data_exhausted`.
    pub code: String,
    /// The same in words.
    pub text: String,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub amplitude: Option<f64>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub floor: Option<f64>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub frequency: Option<f64>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub signal_to_noise: Option<f64>,
}

/// The refinement report.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct RefinementJson {
    /// Number of passes.
    pub iterations: usize,
    /// `converged`, `iteration_cap` or `disabled`.
    pub stop: String,
    /// Largest frequency change in the last pass, rad per time unit (null if not finite).
    #[serde(with = "nan_as_null")]
    pub last_max_shift: f64,
}

/// JSON has no NaN or infinity: such a number is written as `null` and read back as NaN.
mod nan_as_null {
    use serde::{Deserialize, Deserializer, Serializer};

    pub fn serialize<S: Serializer>(x: &f64, s: S) -> Result<S::Ok, S::Error> {
        if x.is_finite() {
            s.serialize_f64(*x)
        } else {
            s.serialize_none()
        }
    }

    pub fn deserialize<'de, D: Deserializer<'de>>(d: D) -> Result<f64, D::Error> {
        Ok(Option::<f64>::deserialize(d)?.unwrap_or(f64::NAN))
    }
}

/// One term. Non-finite numbers (a period of a zero frequency, an unknown σ) are `null`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct TermJson {
    /// 1-based position.
    pub index: usize,
    /// Angular frequency ν, rad per time unit.
    pub frequency: f64,
    /// ν/2π, cycles per time unit.
    pub frequency_cycles: f64,
    /// 2π/ν, time units (null for ν = 0).
    pub period: Option<f64>,
    /// Amplitude A.
    pub amplitude: f64,
    /// Phase, rad, in the form of `series`.
    pub phase: f64,
    /// Phase, degrees.
    pub phase_deg: f64,
    /// Real part of the complex amplitude `A·exp(iφ)`.
    pub re: f64,
    /// Imaginary part of the complex amplitude.
    pub im: f64,
    /// Standard error of ν, rad per time unit.
    pub frequency_sigma: Option<f64>,
    /// Standard error of A.
    pub amplitude_sigma: Option<f64>,
    /// Standard error of φ, rad.
    pub phase_sigma: Option<f64>,
    /// The model-error estimate of ν (rad per time unit) from the stability test.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub frequency_stability: Option<f64>,
    /// The model-error estimate of A from the stability test.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub amplitude_stability: Option<f64>,
    /// Peaks closer than the resolution merged into this term (non-zero: a blend).
    #[serde(default)]
    pub unresolved_neighbours: u32,
    /// `identified`, `ambiguous` or `unidentified`, when the run had `--modes`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub identification: Option<LabelStatus>,
    /// The combination, when the run had `--modes` (null when unidentified).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub combination: Option<String>,
    /// Integer coefficient per mode, when identified.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub coefficients: Option<BTreeMap<String, i64>>,
    /// `ν − k·ν_modes`, rad per time unit, when identified.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub identification_residual: Option<f64>,
    /// Equally good combinations of an ambiguous term.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub alternatives: Option<Vec<String>>,
}

fn stability_off() -> String {
    "off".to_string()
}

fn finite(x: f64) -> Option<f64> {
    x.is_finite().then_some(x)
}

impl DecompositionJson {
    /// The JSON record of a report.
    pub fn from_report(report: &Report<'_>) -> DecompositionJson {
        let d = report.decomposition;
        let terms = report
            .rows()
            .into_iter()
            .map(|row| {
                let t = row.term;
                let c = t.complex_amplitude();
                TermJson {
                    index: row.index,
                    frequency: t.frequency,
                    frequency_cycles: t.frequency_cycles(),
                    period: finite(t.period()),
                    amplitude: t.amplitude,
                    phase: t.phase,
                    phase_deg: t.phase.to_degrees(),
                    re: c.re,
                    im: c.im,
                    frequency_sigma: finite(t.frequency_sigma),
                    amplitude_sigma: finite(t.amplitude_sigma),
                    phase_sigma: finite(t.phase_sigma),
                    frequency_stability: t.frequency_stability.and_then(finite),
                    amplitude_stability: t.amplitude_stability.and_then(finite),
                    unresolved_neighbours: t.unresolved_neighbours,
                    identification: row.label.as_ref().map(|l| l.status),
                    combination: row.label.as_ref().and_then(|l| l.combination.clone()),
                    coefficients: row.label.as_ref().map(|l| l.coefficients.clone()),
                    identification_residual: row.label.as_ref().and_then(|l| l.residual),
                    alternatives: row
                        .label
                        .as_ref()
                        .filter(|l| !l.alternatives.is_empty())
                        .map(|l| l.alternatives.clone()),
                }
            })
            .collect();
        DecompositionJson {
            name: report.name.clone(),
            kind: match d.kind {
                SignalKind::Real => "real",
                SignalKind::Complex => "complex",
            }
            .to_string(),
            series: report.form,
            dt: d.dt,
            t0: d.t0,
            n_samples: d.n_samples,
            time_unit: report.time_unit.clone(),
            window_order: d.window_order,
            phase_origin: d.phase_origin,
            resolution: d.resolution(),
            stop_reason: stop_reason_json(&d.stop_reason),
            refinement: RefinementJson {
                iterations: d.refinement.iterations,
                stop: match d.refinement.stop {
                    RefinementStop::Converged => "converged",
                    RefinementStop::IterationCap => "iteration_cap",
                    RefinementStop::ConvergedJointly => "converged_jointly",
                    RefinementStop::Disabled => "disabled",
                    // RefinementStop is #[non_exhaustive]-style growing; keep JSON total.
                    #[allow(unreachable_patterns)]
                    _ => "other",
                }
                .to_string(),
                last_max_shift: d.refinement.last_max_shift,
            },
            polished: d.polished,
            residual_rms: d.residual_rms,
            signal_rms: d.signal_rms,
            stability: d.stability.as_str().to_string(),
            terms,
        }
    }

    /// Back to a [`Decomposition`] in its natural form (cosines for real input), with the
    /// identifications of its terms. `file` names the source in errors.
    pub fn to_decomposition(
        &self,
        file: &str,
    ) -> Result<(Decomposition, Vec<Option<TermLabel>>), IoError> {
        let bad = |message: String| IoError::Json {
            file: file.to_string(),
            message,
        };
        let kind = match self.kind.as_str() {
            "real" => SignalKind::Real,
            "complex" => SignalKind::Complex,
            other => {
                return Err(bad(format!(
                    "kind must be \"real\" or \"complex\", got {other:?}"
                )))
            }
        };
        if !self.series.allowed_for(kind) {
            return Err(bad(format!(
                "a complex decomposition cannot be a {} series",
                self.series.name()
            )));
        }
        if !(self.dt.is_finite() && self.dt > 0.0) {
            return Err(bad(format!("dt must be finite and > 0, got {}", self.dt)));
        }
        let mut terms = Vec::with_capacity(self.terms.len());
        let mut labels = Vec::with_capacity(self.terms.len());
        for t in &self.terms {
            // A real series written as exponentials: keep ν ≥ 0 and undo the halving.
            let split = kind == SignalKind::Real && self.series == SeriesForm::Exp;
            if split && t.frequency < 0.0 {
                continue;
            }
            let scale = if split && t.frequency > 0.0 { 2.0 } else { 1.0 };
            let phase = match self.series {
                SeriesForm::Sin => wrap_phase(t.phase - FRAC_PI_2),
                _ => t.phase,
            };
            // After the doubling, which can overflow; a null σ reads as NaN.
            if !(t.frequency.is_finite()
                && (scale * t.amplitude).is_finite()
                && phase.is_finite()
                && !(scale * t.amplitude_sigma.unwrap_or(0.0)).is_infinite())
            {
                return Err(bad(format!("term {} is not finite", t.index)));
            }
            terms.push(Term {
                frequency: t.frequency,
                amplitude: scale * t.amplitude,
                phase,
                frequency_sigma: t.frequency_sigma.unwrap_or(f64::NAN),
                amplitude_sigma: scale * t.amplitude_sigma.unwrap_or(f64::NAN),
                phase_sigma: t.phase_sigma.unwrap_or(f64::NAN),
                frequency_stability: t.frequency_stability,
                amplitude_stability: t.amplitude_stability.map(|a| scale * a),
                unresolved_neighbours: t.unresolved_neighbours,
            });
            labels.push(t.identification.map(|status| TermLabel {
                status,
                combination: t.combination.clone(),
                coefficients: t.coefficients.clone().unwrap_or_default(),
                residual: t.identification_residual,
                alternatives: t.alternatives.clone().unwrap_or_default(),
            }));
        }
        let s = &self.stop_reason;
        let need = |x: Option<f64>, what: &str| {
            x.ok_or_else(|| bad(format!("stop_reason {} lacks {what}", s.code)))
        };
        let stop_reason = match s.code.as_str() {
            "max_terms" => StopReason::MaxTerms,
            "amplitude_floor" => StopReason::AmplitudeFloor {
                amplitude: need(s.amplitude, "amplitude")?,
                floor: need(s.floor, "floor")?,
            },
            "duplicate_frequency" => StopReason::DuplicateFrequency {
                frequency: need(s.frequency, "frequency")?,
            },
            "noise_floor" => StopReason::NoiseFloor {
                signal_to_noise: need(s.signal_to_noise, "signal_to_noise")?,
            },
            "residual_exhausted" => StopReason::ResidualExhausted,
            "data_exhausted" => StopReason::DataExhausted,
            "zero_series" => StopReason::ZeroSeries,
            "unresolved" => StopReason::Unresolved,
            other => return Err(bad(format!("unknown stop_reason code {other:?}"))),
        };
        let stop = match self.refinement.stop.as_str() {
            "converged" => RefinementStop::Converged,
            "iteration_cap" => RefinementStop::IterationCap,
            "converged_jointly" => RefinementStop::ConvergedJointly,
            "disabled" => RefinementStop::Disabled,
            other => return Err(bad(format!("unknown refinement stop {other:?}"))),
        };
        Ok((
            Decomposition {
                terms,
                kind,
                dt: self.dt,
                t0: self.t0,
                n_samples: self.n_samples,
                window_order: self.window_order,
                phase_origin: self.phase_origin,
                stop_reason,
                refinement: RefinementReport {
                    iterations: self.refinement.iterations,
                    stop,
                    last_max_shift: self.refinement.last_max_shift,
                },
                polished: self.polished,
                residual_rms: self.residual_rms,
                signal_rms: self.signal_rms,
                stability: self.stability.parse().map_err(bad)?,
            },
            labels,
        ))
    }
}

fn stop_reason_json(s: &StopReason) -> StopReasonJson {
    let mut j = StopReasonJson {
        code: String::new(),
        text: s.to_string(),
        amplitude: None,
        floor: None,
        frequency: None,
        signal_to_noise: None,
    };
    j.code = match *s {
        StopReason::MaxTerms => "max_terms",
        StopReason::AmplitudeFloor { amplitude, floor } => {
            j.amplitude = Some(amplitude);
            j.floor = Some(floor);
            "amplitude_floor"
        }
        StopReason::DuplicateFrequency { frequency } => {
            j.frequency = Some(frequency);
            "duplicate_frequency"
        }
        StopReason::NoiseFloor { signal_to_noise } => {
            j.signal_to_noise = Some(signal_to_noise);
            "noise_floor"
        }
        StopReason::ResidualExhausted => "residual_exhausted",
        StopReason::DataExhausted => "data_exhausted",
        StopReason::ZeroSeries => "zero_series",
        StopReason::Unresolved => "unresolved",
        _ => "other",
    }
    .to_string();
    j
}

/// Writes one report as a JSON object, or several as a JSON array of objects.
pub fn write_json<W: Write>(mut out: W, reports: &[Report<'_>]) -> Result<(), IoError> {
    let records: Vec<DecompositionJson> =
        reports.iter().map(DecompositionJson::from_report).collect();
    let result = if records.len() == 1 {
        serde_json::to_writer_pretty(&mut out, &records[0])
    } else {
        serde_json::to_writer_pretty(&mut out, &records)
    };
    result.map_err(|e| IoError::Write(e.into()))?;
    writeln!(out)?;
    Ok(())
}

/// A decomposition read back from JSON.
#[derive(Debug, Clone, PartialEq)]
pub struct LoadedDecomposition {
    /// The series name recorded in the file, if any.
    pub name: Option<String>,
    /// The decomposition, in its natural form (cosines for real input).
    pub decomposition: Decomposition,
    /// One optional identification per term.
    pub labels: Vec<Option<TermLabel>>,
    /// The time unit recorded in the file, if any.
    pub time_unit: Option<String>,
}

/// Parses the JSON written by [`write_json`] (an object, or an array of objects).
pub fn parse_decompositions_json(
    file: &str,
    text: &str,
) -> Result<Vec<LoadedDecomposition>, IoError> {
    let bad = |e: serde_json::Error| IoError::Json {
        file: file.to_string(),
        message: format!("line {}, column {}: {e}", e.line(), e.column()),
    };
    let value: serde_json::Value = serde_json::from_str(text).map_err(bad)?;
    let records: Vec<DecompositionJson> = if value.is_array() {
        serde_json::from_value(value).map_err(bad)?
    } else {
        vec![serde_json::from_value(value).map_err(bad)?]
    };
    records
        .iter()
        .map(|r| {
            let (decomposition, labels) = r.to_decomposition(file)?;
            Ok(LoadedDecomposition {
                name: r.name.clone(),
                decomposition,
                labels,
                time_unit: r.time_unit.clone(),
            })
        })
        .collect()
}

/// Reads every decomposition of a JSON file written by `naff decompose --format json`.
pub fn read_decompositions_json(
    path: &std::path::Path,
) -> Result<Vec<LoadedDecomposition>, IoError> {
    let file = path.display().to_string();
    let text = std::fs::read_to_string(path).map_err(|source| IoError::Open {
        file: file.clone(),
        source,
    })?;
    parse_decompositions_json(&file, &text)
}

/// Reads the single decomposition of a JSON file written by `naff decompose --format json`
/// (the input of `naff alias`). A file with several (a `--batch` run) is an error naming
/// them.
pub fn read_decomposition_json(path: &std::path::Path) -> Result<Decomposition, IoError> {
    let mut all = read_decompositions_json(path)?;
    if all.len() != 1 {
        let names: Vec<String> = all
            .iter()
            .map(|d| d.name.clone().unwrap_or_else(|| "?".into()))
            .collect();
        return Err(IoError::Json {
            file: path.display().to_string(),
            message: format!(
                "expected one decomposition, found {} ({})",
                all.len(),
                names.join(", ")
            ),
        });
    }
    Ok(all.remove(0).decomposition)
}

// ---------------------------------------------------------------------------------------
// CSV

/// The CSV columns, in order (a leading `series` column is added for several reports).
pub const CSV_COLUMNS: [&str; 16] = [
    "index",
    "frequency",
    "frequency_cycles",
    "period",
    "amplitude",
    "phase",
    "phase_deg",
    "re",
    "im",
    "frequency_sigma",
    "amplitude_sigma",
    "phase_sigma",
    "frequency_stability",
    "amplitude_stability",
    "unresolved_neighbours",
    "combination",
];

/// Writes reports as CSV: `#` comment lines with the metadata, one header, one row per
/// term. Numbers are written with 17 significant digits, so they read back exactly.
pub fn write_csv<W: Write>(mut out: W, reports: &[Report<'_>]) -> Result<(), IoError> {
    let several = reports.len() > 1;
    for r in reports {
        let d = r.decomposition;
        writeln!(
            out,
            "# series {}: {} input, {} form, n_samples {}, dt {:e}, t0 {:e}, window_order {}, \
             phase_origin {:e}, time_unit {}",
            r.name.as_deref().unwrap_or("-"),
            kind_name(d.kind),
            r.form.name(),
            d.n_samples,
            d.dt,
            d.t0,
            d.window_order,
            d.phase_origin,
            r.unit()
        )?;
        writeln!(
            out,
            "# stop: {}; refinement: {} after {} iterations; stability: {}",
            d.stop_reason, d.refinement.stop, d.refinement.iterations, d.stability
        )?;
    }
    let mut w = csv::WriterBuilder::new().from_writer(out);
    let csv_err = |e: csv::Error| match e.into_kind() {
        csv::ErrorKind::Io(io) => IoError::Write(io),
        other => IoError::Write(std::io::Error::other(format!("{other:?}"))),
    };
    let mut header: Vec<&str> = Vec::new();
    if several {
        header.push("series");
    }
    header.extend(CSV_COLUMNS);
    w.write_record(&header).map_err(csv_err)?;
    let num = |x: f64| {
        if x.is_finite() {
            format!("{x:.16e}")
        } else {
            String::new()
        }
    };
    for r in reports {
        for row in r.rows() {
            let t = row.term;
            let c = t.complex_amplitude();
            let mut record = Vec::with_capacity(14);
            if several {
                record.push(r.name.clone().unwrap_or_default());
            }
            record.push(row.index.to_string());
            for x in [
                t.frequency,
                t.frequency_cycles(),
                t.period(),
                t.amplitude,
                t.phase,
                t.phase.to_degrees(),
                c.re,
                c.im,
                t.frequency_sigma,
                t.amplitude_sigma,
                t.phase_sigma,
                t.frequency_stability.unwrap_or(f64::NAN),
                t.amplitude_stability.unwrap_or(f64::NAN),
            ] {
                record.push(num(x));
            }
            record.push(t.unresolved_neighbours.to_string());
            record.push(row.label.map(|l| l.display()).unwrap_or_default());
            w.write_record(&record).map_err(csv_err)?;
        }
    }
    w.flush()?;
    Ok(())
}

fn kind_name(kind: SignalKind) -> &'static str {
    match kind {
        SignalKind::Real => "real",
        SignalKind::Complex => "complex",
    }
}

// ---------------------------------------------------------------------------------------
// Table

/// Length of one `unit` in days, for the units a period can be shown in (`s`, `min`, `h`,
/// `d`, `yr` as the Julian year of 365.25 d, `kyr`, with common spellings).
pub fn unit_in_days(unit: &str) -> Option<f64> {
    Some(match unit.trim().to_ascii_lowercase().as_str() {
        "s" | "sec" | "second" | "seconds" => 1.0 / 86_400.0,
        "min" | "minute" | "minutes" => 1.0 / 1_440.0,
        "h" | "hour" | "hours" => 1.0 / 24.0,
        "d" | "day" | "days" => 1.0,
        "y" | "yr" | "year" | "years" | "a" => 365.25,
        "kyr" | "ka" => 365_250.0,
        _ => return None,
    })
}

/// Writes reports as a table laid out like the paper's tables: N°, amplitude, phase (°),
/// frequency, period, σ(frequency) and the identification when present.
pub fn write_table<W: Write>(mut out: W, reports: &[Report<'_>]) -> Result<(), IoError> {
    for (k, r) in reports.iter().enumerate() {
        if k > 0 {
            writeln!(out)?;
        }
        let d = r.decomposition;
        let unit = r.unit().to_string();
        let (period_unit, period_scale) = match &r.period_unit {
            Some((name, scale)) => (name.clone(), *scale),
            None => (unit.clone(), 1.0),
        };
        writeln!(
            out,
            "# {}{} input, {} series: N = {}, dt = {} {unit}, t0 = {}, window p = {}, \
             phases at t = {}",
            r.name.as_ref().map_or(String::new(), |n| format!("{n}: ")),
            kind_name(d.kind),
            r.form.name(),
            d.n_samples,
            d.dt,
            d.t0,
            d.window_order,
            d.phase_origin
        )?;
        writeln!(
            out,
            "# stop: {}; refinement: {} after {} iterations{}; residual rms {:.3e} of {:.3e}",
            d.stop_reason,
            d.refinement.stop,
            d.refinement.iterations,
            if d.polished { ", polished" } else { "" },
            d.residual_rms,
            d.signal_rms
        )?;
        let rows = r.rows();
        let identified = rows.iter().any(|row| row.label.is_some());
        let with_stability = d.stability != naff::stability::Stability::Off;
        let blends = rows.iter().any(|row| row.term.is_blend());
        if with_stability {
            writeln!(
                out,
                "# stab(freq): the frequency's model-error estimate, its shift {}",
                match d.stability {
                    naff::stability::Stability::Halves => "between the two halves of the record",
                    _ => "when the window order goes from p to p + 1",
                }
            )?;
        }
        if blends {
            writeln!(
                out,
                "# blend ×n: n peaks closer than the resolution rule were merged into the term"
            )?;
        }
        let frequency_header = format!("frequency (rad/{unit})");
        let period_header = format!("period ({period_unit})");
        write!(
            out,
            "{:>4}  {:>22}  {:>16}  {:>24}  {:>16}  {:>10}",
            "N°", "amplitude", "phase (°)", frequency_header, period_header, "σ(freq)"
        )?;
        if with_stability {
            write!(out, "  {:>10}", "stab(freq)")?;
        }
        if blends {
            write!(out, "  {:>8}", "blend")?;
        }
        if identified {
            write!(out, "  identification")?;
        }
        writeln!(out)?;
        for row in &rows {
            let t = row.term;
            write!(
                out,
                "{:>4}  {:>22}  {:>16.10}  {:>24}  {:>16}  {:>10}",
                row.index,
                sci(t.amplitude, 15),
                t.phase.to_degrees(),
                sci(t.frequency, 16),
                sci(t.period() * period_scale, 9),
                sci(t.frequency_sigma, 2)
            )?;
            if with_stability {
                write!(
                    out,
                    "  {:>10}",
                    t.frequency_stability
                        .map_or_else(|| "-".to_string(), |x| sci(x, 2))
                )?;
            }
            if blends {
                let mark = if t.is_blend() {
                    format!("×{}", t.unresolved_neighbours)
                } else {
                    String::new()
                };
                write!(out, "  {mark:>8}")?;
            }
            if identified {
                let label = row.label.as_ref().map_or_else(String::new, |l| l.display());
                write!(out, "  {label}")?;
            }
            writeln!(out)?;
        }
    }
    Ok(())
}

/// Scientific notation with a signed two-digit exponent, as in Fortran and C
/// (`1.500e-03`); non-finite values print as `inf`, `-inf` or `NaN`.
fn sci(x: f64, digits: usize) -> String {
    if !x.is_finite() {
        return x.to_string();
    }
    let text = format!("{x:.digits$e}");
    let (mantissa, exponent) = text.split_once('e').expect("`e` format has an exponent");
    let exponent: i32 = exponent.parse().expect("an integer exponent");
    let sign = if exponent < 0 { '-' } else { '+' };
    format!("{mantissa}e{sign}{:02}", exponent.abs())
}

#[cfg(test)]
mod tests {
    use super::*;

    fn sample() -> Decomposition {
        Decomposition {
            terms: vec![
                Term {
                    frequency: 0.3,
                    amplitude: 1.0,
                    phase: 0.5,
                    frequency_sigma: 1e-15,
                    amplitude_sigma: 1e-14,
                    phase_sigma: 1e-13,
                    ..Default::default()
                },
                Term {
                    frequency: 1.1,
                    amplitude: 0.25,
                    phase: -1.0,
                    frequency_sigma: f64::NAN,
                    amplitude_sigma: 2e-14,
                    phase_sigma: 2e-13,
                    ..Default::default()
                },
            ],
            kind: SignalKind::Real,
            dt: 0.5,
            t0: 0.0,
            n_samples: 512,
            window_order: 1,
            phase_origin: 0.0,
            stop_reason: StopReason::AmplitudeFloor {
                amplitude: 1e-12,
                floor: 1e-10,
            },
            refinement: RefinementReport {
                iterations: 3,
                stop: RefinementStop::Converged,
                last_max_shift: 1e-17,
            },
            polished: false,
            residual_rms: 1e-15,
            signal_rms: 0.73,
            stability: naff::stability::Stability::Off,
        }
    }

    fn report(d: &Decomposition, form: SeriesForm) -> Report<'_> {
        Report {
            name: Some("x".into()),
            decomposition: d,
            form,
            labels: None,
            time_unit: Some("days".into()),
            period_unit: None,
        }
    }

    #[test]
    fn scientific_notation_has_signed_exponents() {
        assert_eq!(sci(1.5e-3, 3), "1.500e-03");
        assert_eq!(sci(-2.0, 1), "-2.0e+00");
        assert_eq!(sci(6.02e123, 2), "6.02e+123");
        assert_eq!(sci(f64::INFINITY, 2), "inf");
    }

    #[test]
    fn json_round_trips_in_every_form() {
        let d = sample();
        for form in [SeriesForm::Cos, SeriesForm::Sin, SeriesForm::Exp] {
            let mut buf = Vec::new();
            write_json(&mut buf, &[report(&d, form)]).unwrap();
            let text = String::from_utf8(buf).unwrap();
            let back = parse_decompositions_json("mem", &text).unwrap();
            assert_eq!(back.len(), 1);
            let b = &back[0].decomposition;
            assert_eq!(b.terms.len(), 2, "{form:?}");
            for (x, y) in b.terms.iter().zip(&d.terms) {
                assert_eq!(x.frequency, y.frequency);
                assert!((x.amplitude - y.amplitude).abs() <= 1e-16, "{form:?}");
                assert!((x.phase - y.phase).abs() <= 1e-15, "{form:?}");
            }
            assert_eq!(b.stop_reason, d.stop_reason);
            assert_eq!(b.refinement, d.refinement);
            assert!(b.terms[1].frequency_sigma.is_nan());
        }
        // Non-finite summary numbers survive as null.
        let mut odd = d.clone();
        odd.residual_rms = f64::NAN;
        let mut buf = Vec::new();
        write_json(&mut buf, &[report(&odd, SeriesForm::Cos)]).unwrap();
        let text = String::from_utf8(buf).unwrap();
        assert!(text.contains("\"residual_rms\": null"), "{text}");
        let back = parse_decompositions_json("mem", &text).unwrap();
        assert!(back[0].decomposition.residual_rms.is_nan());
    }

    fn sample_json(form: SeriesForm) -> serde_json::Value {
        let d = sample();
        let mut buf = Vec::new();
        write_json(&mut buf, &[report(&d, form)]).unwrap();
        serde_json::from_slice(&buf).unwrap()
    }

    // Regression (cargo fuzz, decomposition_json): serde_json's default float parser can
    // be 1 ulp off (`1e-30` read as 9.999999999999999e-31), so numbers did not read back
    // as written; the crate now enables serde_json's `float_roundtrip`.
    #[test]
    fn json_numbers_read_back_exactly() {
        let mut v = sample_json(SeriesForm::Cos);
        v["residual_rms"] = serde_json::json!(1e-30);
        v["terms"][0]["frequency"] = serde_json::json!(1.2345678901234568e-300);
        let back = parse_decompositions_json("mem", &v.to_string()).unwrap();
        let d = &back[0].decomposition;
        assert_eq!(d.residual_rms.to_bits(), 1e-30f64.to_bits());
        assert_eq!(
            d.terms[0].frequency.to_bits(),
            1.2345678901234568e-300f64.to_bits()
        );
    }

    // Regression (seen in review; the decomposition_json fuzz target checks it): the
    // amplitude of a real series written as exponentials is doubled on reading, which
    // could overflow to infinity.
    #[test]
    fn doubled_amplitude_overflow_is_an_error() {
        for key in ["amplitude", "amplitude_sigma"] {
            let mut v = sample_json(SeriesForm::Exp);
            v["terms"][0][key] = serde_json::json!(1.5e308);
            let e = parse_decompositions_json("mem", &v.to_string()).unwrap_err();
            assert!(e.to_string().contains("term 1 is not finite"), "{key}: {e}");
        }
    }

    // Regression (seen in review; the decomposition_json fuzz target checks it): a
    // resolution 2π/(N·dt) that is not finite (N = 0, or a tiny dt) was written as null,
    // which did not read back.
    #[test]
    fn infinite_resolution_reads_back() {
        let mut d = sample();
        d.dt = 1e-320;
        let mut buf = Vec::new();
        write_json(&mut buf, &[report(&d, SeriesForm::Cos)]).unwrap();
        let text = String::from_utf8(buf).unwrap();
        assert!(text.contains("\"resolution\": null"), "{text}");
        let back = parse_decompositions_json("mem", &text).unwrap();
        assert_eq!(back[0].decomposition.dt, 1e-320);
    }

    #[test]
    fn exp_form_of_real_input_splits_each_cosine() {
        let d = sample();
        let rows = report(&d, SeriesForm::Exp).rows();
        assert_eq!(rows.len(), 4);
        assert_eq!(rows[1].term.frequency, -0.3);
        assert_eq!(rows[1].term.amplitude, 0.5);
        assert_eq!(rows[1].term.phase, -0.5);
        // A·cos(νt+φ) = A/2·e^{i(νt+φ)} + A/2·e^{−i(νt+φ)} at any t.
        let t = 3.7;
        let sum: f64 = rows
            .iter()
            .map(|r| r.term.amplitude * (r.term.frequency * t + r.term.phase).cos())
            .sum();
        assert!((sum - d.evaluate(t).re).abs() < 1e-15);
    }

    #[test]
    fn table_has_paper_columns_and_unit() {
        let d = sample();
        let mut r = report(&d, SeriesForm::Sin);
        let labels = [
            Some(TermLabel {
                status: LabelStatus::Identified,
                combination: Some("φv − 2Φ6".into()),
                coefficients: BTreeMap::from([("φv".into(), 1), ("Φ6".into(), -2)]),
                residual: Some(1e-12),
                alternatives: vec![],
            }),
            Some(TermLabel {
                status: LabelStatus::Unidentified,
                combination: None,
                coefficients: BTreeMap::new(),
                residual: None,
                alternatives: vec![],
            }),
        ];
        r.labels = Some(&labels);
        let mut buf = Vec::new();
        write_table(&mut buf, &[r.clone()]).unwrap();
        let text = String::from_utf8(buf).unwrap();
        let header = text.lines().nth(2).unwrap();
        for col in [
            "N°",
            "amplitude",
            "phase (°)",
            "frequency (rad/days)",
            "period (days)",
            "σ(freq)",
            "identification",
        ] {
            assert!(header.contains(col), "{header}");
        }
        let first = text.lines().nth(3).unwrap();
        assert!(first.ends_with("φv − 2Φ6"), "{first}");
        // Sine phase = cosine phase + 90°.
        assert!(
            first.contains(&format!("{:.10}", 0.5f64.to_degrees() + 90.0)),
            "{first}"
        );
        assert!(text.lines().nth(4).unwrap().ends_with("unidentified"));
        // The labels survive JSON, in the exponential form too (conjugates negated).
        let mut buf = Vec::new();
        write_json(
            &mut buf,
            &[Report {
                form: SeriesForm::Exp,
                ..r.clone()
            }],
        )
        .unwrap();
        let back = parse_decompositions_json("mem", &String::from_utf8(buf).unwrap()).unwrap();
        assert_eq!(back[0].labels, labels);
        let v: serde_json::Value = serde_json::from_slice(&{
            let mut b = Vec::new();
            write_json(
                &mut b,
                &[Report {
                    form: SeriesForm::Exp,
                    ..r
                }],
            )
            .unwrap();
            b
        })
        .unwrap();
        assert_eq!(v["terms"][1]["combination"], "−(φv − 2Φ6)");
        assert_eq!(v["terms"][1]["coefficients"]["Φ6"], 2);
        assert_eq!(v["terms"][2]["identification"], "unidentified");
        assert!(v["terms"][2]["combination"].is_null());
    }

    #[test]
    fn reads_one_or_rejects_several() {
        let d = sample();
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("d.json");
        let mut buf = Vec::new();
        write_json(
            &mut buf,
            &[report(&d, SeriesForm::Cos), report(&d, SeriesForm::Cos)],
        )
        .unwrap();
        std::fs::write(&path, &buf).unwrap();
        assert_eq!(read_decompositions_json(&path).unwrap().len(), 2);
        let e = read_decomposition_json(&path).unwrap_err();
        assert!(
            e.to_string()
                .contains("expected one decomposition, found 2"),
            "{e}"
        );
        std::fs::write(&path, b"{\"kind\": 3}").unwrap();
        assert!(matches!(
            read_decomposition_json(&path),
            Err(IoError::Json { .. })
        ));
    }
}
