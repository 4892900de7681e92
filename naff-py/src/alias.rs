//! The two-sample alias recovery (`naff::alias::recover`) for Python.

use crate::decomposition::{guarded, to_python, Decomposition};
use crate::errors::{to_py, NaffError};
use pyo3::prelude::*;
use pyo3::types::PyType;

/// The lines of two samplings of one signal, paired, with their true frequencies
/// (Laskar 2004; Noyelles, Lemaître & Vienne 2008, eqs. 56–62).
///
/// ``lines`` are dicts (``first_index``, ``second_index``, ``amplitude``, ``phase``,
/// ``solution`` with ``k1``, ``k2``, ``frequency`` in rad per time unit,
/// ``frequency_cycles``, ``period``, …); ``frequency``/``frequency_cycles``/``period``/
/// ``aliased`` are the same as arrays, in the order of ``lines``.
#[pyclass(module = "naff_rs._naff", name = "AliasReport", frozen)]
pub struct AliasReport {
    inner: naff::alias::AliasReport,
}

#[pymethods]
impl AliasReport {
    /// The paired lines, as dicts.
    #[getter]
    fn lines<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        to_python(py, &self.inner.lines)
    }
    /// True frequencies of the paired lines, rad per time unit.
    #[getter]
    fn frequency(&self) -> Vec<f64> {
        self.inner
            .lines
            .iter()
            .map(|l| l.solution.frequency)
            .collect()
    }
    /// True frequencies, cycles per time unit.
    #[getter]
    fn frequency_cycles(&self) -> Vec<f64> {
        self.inner
            .lines
            .iter()
            .map(|l| l.solution.frequency_cycles)
            .collect()
    }
    /// True periods, time units.
    #[getter]
    fn period(&self) -> Vec<f64> {
        self.inner.lines.iter().map(|l| l.solution.period).collect()
    }
    /// Whether each line was aliased (k1 ≠ 0 or k2 ≠ 0).
    #[getter]
    fn aliased(&self) -> Vec<bool> {
        self.inner.lines.iter().map(|l| l.aliased).collect()
    }
    /// Indices of the first decomposition's terms left without a partner.
    #[getter]
    fn unpaired_first(&self) -> Vec<usize> {
        self.inner.unpaired_first.clone()
    }
    /// Indices of the second decomposition's terms left without a partner.
    #[getter]
    fn unpaired_second(&self) -> Vec<usize> {
        self.inner.unpaired_second.clone()
    }
    /// Highest recoverable frequency 1/(2|h2 − h1|), cycles per time unit.
    #[getter]
    fn validity_limit_cycles(&self) -> f64 {
        self.inner.validity_limit_cycles
    }
    /// Whether h1/(h2 − h1) is an integer (then the branches m ≠ 0 cannot be told apart).
    #[getter]
    fn branches_indistinguishable(&self) -> bool {
        self.inner.branches_indistinguishable
    }
    /// The whole report as a dict.
    fn to_dict<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        to_python(py, &self.inner)
    }
    /// The exact JSON form.
    fn to_json(&self) -> PyResult<String> {
        serde_json::to_string(&self.inner).map_err(|e| NaffError::new_err(e.to_string()))
    }
    /// A report from :meth:`to_json`.
    #[classmethod]
    fn from_json(_cls: &Bound<'_, PyType>, text: &str) -> PyResult<AliasReport> {
        let inner = serde_json::from_str(text)
            .map_err(|e| NaffError::new_err(format!("not an alias report: {e}")))?;
        Ok(AliasReport { inner })
    }
    fn __reduce__<'py>(slf: &Bound<'py, Self>) -> PyResult<(Bound<'py, PyAny>, (String,))> {
        let from_json = slf.get_type().getattr("from_json")?;
        Ok((from_json, (slf.get().to_json()?,)))
    }
    fn __len__(&self) -> usize {
        self.inner.lines.len()
    }
    fn __repr__(&self) -> String {
        let mut s = format!(
            "AliasReport({} lines, h1 = {}, h2 = {}, valid below {:.6e} cycles per time unit)",
            self.inner.lines.len(),
            self.inner.h1,
            self.inner.h2,
            self.inner.validity_limit_cycles
        );
        for l in &self.inner.lines {
            s.push_str(&format!(
                "\n  ν = {:+.12e} rad  k1 = {:+}  k2 = {:+}  period {:.6e}{}",
                l.solution.frequency,
                l.solution.k1,
                l.solution.k2,
                l.solution.period,
                if l.aliased { "  (aliased)" } else { "" }
            ));
        }
        s
    }
}

/// Recovers the true frequencies of two decompositions of one signal sampled with steps
/// `first.dt` and `second.dt` (the Python `naff_rs.recover_aliases`).
#[pyfunction]
#[pyo3(signature = (first, second, n_sigma = None, amplitude_tolerance = None, phase_tolerance = None, integer_tolerance = None, phase_origin = None, max_branch = None))]
#[allow(clippy::too_many_arguments)]
pub fn recover_aliases(
    py: Python<'_>,
    first: &Decomposition,
    second: &Decomposition,
    n_sigma: Option<f64>,
    amplitude_tolerance: Option<f64>,
    phase_tolerance: Option<f64>,
    integer_tolerance: Option<f64>,
    phase_origin: Option<f64>,
    max_branch: Option<u32>,
) -> PyResult<AliasReport> {
    let mut b = naff::alias::AliasOptions::builder();
    if let Some(v) = n_sigma {
        b = b.n_sigma(v);
    }
    if let Some(v) = amplitude_tolerance {
        b = b.amplitude_tolerance(v);
    }
    if let Some(v) = phase_tolerance {
        b = b.phase_tolerance(v);
    }
    if let Some(v) = integer_tolerance {
        b = b.integer_tolerance(v);
    }
    if let Some(v) = phase_origin {
        b = b.phase_origin(v);
    }
    if let Some(v) = max_branch {
        b = b.max_branch(v);
    }
    let options = b.build().map_err(|e| to_py(&e, None))?;
    let (a, c) = (&first.inner, &second.inner);
    let inner = py
        .detach(|| guarded(|| naff::alias::recover(a, c, &options).map_err(|e| to_py(&e, None))))?;
    Ok(AliasReport { inner })
}
