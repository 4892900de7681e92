//! `naff_rs.Decomposition`: one decomposition, its terms as numpy arrays.

use crate::errors::{internal, NaffError};
use naff::{Complex64, SignalKind, StopReason};
use numpy::{PyArray1, PyReadonlyArray1};
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyType};

/// A quasi-periodic decomposition of one series.
///
/// Terms are in the order they were found (strongest first). Complex input:
/// ``z(t) ≈ Σ A_k exp(i(ν_k (t − t_origin) + φ_k))``, signed ν; real input:
/// ``x(t) ≈ Σ A_k cos(ν_k (t − t_origin) + φ_k)``, ν ≥ 0. Frequencies are angular, in rad
/// per time unit of ``dt`` (``frequency_cycles`` = ν/2π); phases in rad, in (−π, π], at
/// ``phase_origin``. Standard errors are NaN where they could not be estimated.
///
/// Picklable (through its exact JSON form), comparable with ``==``.
#[pyclass(module = "naff_rs._naff", name = "Decomposition", frozen)]
pub struct Decomposition {
    pub inner: naff::Decomposition,
}

impl Decomposition {
    fn column<'py>(
        &self,
        py: Python<'py>,
        f: impl Fn(&naff::Term) -> f64,
    ) -> Bound<'py, PyArray1<f64>> {
        PyArray1::from_vec(py, self.inner.terms.iter().map(f).collect())
    }
}

fn stop_code(reason: &StopReason) -> &'static str {
    match reason {
        StopReason::MaxTerms => "max_terms",
        StopReason::AmplitudeFloor { .. } => "amplitude_floor",
        StopReason::DuplicateFrequency { .. } => "duplicate_frequency",
        StopReason::NoiseFloor { .. } => "noise_floor",
        StopReason::ResidualExhausted => "residual_exhausted",
        StopReason::DataExhausted => "data_exhausted",
        StopReason::ZeroSeries => "zero_series",
        StopReason::Unresolved => "unresolved",
        StopReason::NothingInBand => "nothing_in_band",
        _ => "other",
    }
}

#[pymethods]
impl Decomposition {
    /// Angular frequencies ν, rad per time unit.
    #[getter]
    fn frequency<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        self.column(py, |t| t.frequency)
    }
    /// Frequencies in cycles per time unit, ν/2π (tunes, for turn-by-turn data with dt = 1).
    #[getter]
    fn frequency_cycles<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        self.column(py, |t| t.frequency_cycles())
    }
    /// Periods 2π/ν, time units (signed; infinite for ν = 0).
    #[getter]
    fn period<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        self.column(py, |t| t.period())
    }
    /// Amplitudes A ≥ 0.
    #[getter]
    fn amplitude<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        self.column(py, |t| t.amplitude)
    }
    /// Phases φ, rad, in (−π, π], at ``phase_origin``.
    #[getter]
    fn phase<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        self.column(py, |t| t.phase)
    }
    /// Complex amplitudes A·exp(iφ).
    #[getter]
    fn complex_amplitude<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<Complex64>> {
        PyArray1::from_vec(
            py,
            self.inner
                .terms
                .iter()
                .map(|t| t.complex_amplitude())
                .collect(),
        )
    }
    /// Standard errors of ``frequency`` (rad per time unit), from the residual.
    #[getter]
    fn frequency_sigma<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        self.column(py, |t| t.frequency_sigma)
    }
    /// Standard errors of ``frequency_cycles``.
    #[getter]
    fn frequency_sigma_cycles<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        self.column(py, |t| t.frequency_sigma_cycles())
    }
    /// Standard errors of ``amplitude``.
    #[getter]
    fn amplitude_sigma<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        self.column(py, |t| t.amplitude_sigma)
    }
    /// Standard errors of ``phase`` (rad).
    #[getter]
    fn phase_sigma<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        self.column(py, |t| t.phase_sigma)
    }
    /// Model-error estimates of ``frequency`` from the ``stability`` test (rad per time
    /// unit); NaN when no test ran.
    #[getter]
    fn frequency_stability<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        self.column(py, |t| t.frequency_stability.unwrap_or(f64::NAN))
    }
    /// Model-error estimates of ``amplitude``; NaN when no test ran.
    #[getter]
    fn amplitude_stability<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        self.column(py, |t| t.amplitude_stability.unwrap_or(f64::NAN))
    }
    /// √(σ² + stability²) of ``frequency`` (σ alone when no test ran).
    #[getter]
    fn frequency_uncertainty<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        self.column(py, |t| t.frequency_uncertainty())
    }
    /// Peaks closer to each term than the resolution rule, merged into it (non-zero: a blend).
    #[getter]
    fn unresolved_neighbours<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<u32>> {
        PyArray1::from_vec(
            py,
            self.inner
                .terms
                .iter()
                .map(|t| t.unresolved_neighbours)
                .collect(),
        )
    }
    /// ``"real"`` (cosine series, ν ≥ 0) or ``"complex"`` (exponential series, signed ν).
    #[getter]
    fn kind(&self) -> &'static str {
        match self.inner.kind {
            SignalKind::Real => "real",
            SignalKind::Complex => "complex",
        }
    }
    /// Time step of the series.
    #[getter]
    fn dt(&self) -> f64 {
        self.inner.dt
    }
    /// Time of the first sample.
    #[getter]
    fn t0(&self) -> f64 {
        self.inner.t0
    }
    /// Number of samples.
    #[getter]
    fn n_samples(&self) -> usize {
        self.inner.n_samples
    }
    /// Hann order p of the window.
    #[getter]
    fn window_order(&self) -> u32 {
        self.inner.window_order
    }
    /// The time the phases refer to.
    #[getter]
    fn phase_origin(&self) -> f64 {
        self.inner.phase_origin
    }
    /// Frequency resolution 2π/(N·dt), rad per time unit.
    #[getter]
    fn resolution(&self) -> f64 {
        self.inner.resolution()
    }
    /// Why the term search stopped, as a code: ``max_terms``, ``amplitude_floor``,
    /// ``duplicate_frequency``, ``noise_floor``, ``residual_exhausted``,
    /// ``data_exhausted``, ``zero_series``, ``unresolved`` or ``nothing_in_band``.
    #[getter]
    fn stop_reason(&self) -> &'static str {
        stop_code(&self.inner.stop_reason)
    }
    /// The stop reason in words, with its numbers.
    #[getter]
    fn stop_message(&self) -> String {
        self.inner.stop_reason.to_string()
    }
    /// Whether the final least-squares polish was applied.
    #[getter]
    fn polished(&self) -> bool {
        self.inner.polished
    }
    /// RMS of the residual (data minus every term).
    #[getter]
    fn residual_rms(&self) -> f64 {
        self.inner.residual_rms
    }
    /// RMS of the input.
    #[getter]
    fn signal_rms(&self) -> f64 {
        self.inner.signal_rms
    }
    /// The stability test that gave the model-error estimates: ``off``, ``window`` or ``halves``.
    #[getter]
    fn stability(&self) -> &'static str {
        self.inner.stability.as_str()
    }
    /// The iterative re-refinement: ``{"iterations", "stop", "last_max_shift"}``.
    #[getter]
    fn refinement<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let d = PyDict::new(py);
        let r = &self.inner.refinement;
        d.set_item("iterations", r.iterations)?;
        d.set_item(
            "stop",
            serde_json::to_value(r.stop)
                .map(|v| v.as_str().unwrap_or("").to_string())
                .unwrap_or_default(),
        )?;
        d.set_item("last_max_shift", r.last_max_shift)?;
        Ok(d)
    }

    /// The series of terms evaluated at times ``t`` (complex; for a real series the real
    /// part is the cosine series).
    fn evaluate<'py>(
        &self,
        py: Python<'py>,
        t: PyReadonlyArray1<'py, f64>,
    ) -> Bound<'py, PyArray1<Complex64>> {
        let t = t.as_array();
        PyArray1::from_vec(py, t.iter().map(|&t| self.inner.evaluate(t)).collect())
    }

    /// The same decomposition with phases referred to ``t_origin``.
    fn with_phase_origin(&self, t_origin: f64) -> Decomposition {
        Decomposition {
            inner: self.inner.with_phase_origin(t_origin),
        }
    }

    /// The exact JSON form (numbers round-trip bit for bit; a NaN σ is ``null``).
    fn to_json(&self) -> PyResult<String> {
        serde_json::to_string(&self.inner).map_err(|e| NaffError::new_err(e.to_string()))
    }

    /// A decomposition from :meth:`to_json`.
    #[classmethod]
    fn from_json(_cls: &Bound<'_, PyType>, text: &str) -> PyResult<Decomposition> {
        let inner = serde_json::from_str(text)
            .map_err(|e| NaffError::new_err(format!("not a decomposition: {e}")))?;
        Ok(Decomposition { inner })
    }

    fn __reduce__<'py>(slf: &Bound<'py, Self>) -> PyResult<(Bound<'py, PyAny>, (String,))> {
        let from_json = slf.get_type().getattr("from_json")?;
        Ok((from_json, (slf.get().to_json()?,)))
    }

    fn __len__(&self) -> usize {
        self.inner.terms.len()
    }

    fn __eq__(&self, other: &Bound<'_, PyAny>) -> bool {
        match other.cast::<Decomposition>() {
            Ok(o) => json_eq(&self.inner, &o.get().inner),
            Err(_) => false,
        }
    }

    fn __repr__(&self) -> String {
        let d = &self.inner;
        let mut s = format!(
            "Decomposition({} terms, {} series of {} samples, dt = {}, stop: {})",
            d.terms.len(),
            self.kind(),
            d.n_samples,
            d.dt,
            stop_code(&d.stop_reason)
        );
        for (k, t) in d.terms.iter().enumerate().take(8) {
            s.push_str(&format!(
                "\n  {k:>2}  ν = {:+.12e} rad  ({:+.12e} cycles)  A = {:.6e}  φ = {:+.6}",
                t.frequency,
                t.frequency_cycles(),
                t.amplitude,
                t.phase
            ));
        }
        if d.terms.len() > 8 {
            s.push_str(&format!("\n  … {} more", d.terms.len() - 8));
        }
        s
    }
}

/// Equality as the JSON form sees it: NaN σ's (not estimated) compare equal.
fn json_eq(a: &naff::Decomposition, b: &naff::Decomposition) -> bool {
    match (serde_json::to_value(a), serde_json::to_value(b)) {
        (Ok(x), Ok(y)) => x == y,
        _ => false,
    }
}

/// A serde value of the engine as Python data (dicts, lists, floats; a NaN is `None`), by
/// its JSON form: the same field names as the command line's JSON output.
pub fn to_python<'py>(
    py: Python<'py>,
    value: &impl serde::Serialize,
) -> PyResult<Bound<'py, PyAny>> {
    let text = serde_json::to_string(value).map_err(|e| NaffError::new_err(e.to_string()))?;
    py.import("json")?.call_method1("loads", (text,))
}

/// Runs `f`, turning a panic into a `NaffError`.
pub fn guarded<T>(f: impl FnOnce() -> PyResult<T>) -> PyResult<T> {
    std::panic::catch_unwind(std::panic::AssertUnwindSafe(f)).unwrap_or_else(|p| Err(internal(p)))
}
