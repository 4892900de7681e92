//! The proper-mode identifier (`naff::identify`) for Python.

use crate::decomposition::{guarded, to_python, Decomposition};
use crate::errors::{to_py, ModesError};
use naff::identify::{
    CauseOrderRule, Identification, ModeSet, NameStyle, ProperMode, SampledRecord, TermLabel,
    TimeUnit,
};
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyList};

/// Names terms as integer combinations ``k·ν`` of named fundamental frequencies.
///
/// ``modes`` is a dict ``{name: frequency}`` or ``{name: (frequency, sigma)}``, in rad per
/// time unit of the data, a list of modes as :attr:`modes` gives them, or the path of a
/// mode file (``.csv`` or ``.toml``, the format of ``naff identify --modes``) whose units
/// are converted to ``time_unit`` (``"yr"``,
/// ``"d"``, ``"turns"``, …). A term is accepted within ``n_sigma`` combined standard errors
/// (floored by ``tolerance`` and ``relative_tolerance·|ν|``), with total order at most
/// ``max_order`` and at most ``max_modes`` modes; ``modulo_sampling = J`` adds multiples
/// ``j·2π/dt`` (|j| ≤ J) for sampled data (``2Qx − 1``).
#[pyclass(module = "naff_rs._naff", name = "Identifier", frozen)]
pub struct Identifier {
    inner: naff::identify::Identifier,
    /// The constructor's arguments other than the modes, for pickling.
    settings: Settings,
}

#[derive(Clone, Copy)]
struct Settings {
    max_order: u32,
    max_modes: usize,
    n_sigma: f64,
    tolerance: f64,
    relative_tolerance: f64,
    modulo_sampling: Option<u32>,
}

fn modes_err(message: String) -> PyErr {
    ModesError::new_err(message)
}

fn mode_set(
    py: Python<'_>,
    modes: &Bound<'_, PyAny>,
    time_unit: Option<&str>,
) -> PyResult<ModeSet> {
    if modes.cast::<PyList>().is_ok() {
        // The form of `Identifier.modes`: dicts with the fields of `ProperMode`.
        let text: String = py
            .import("json")?
            .call_method1("dumps", (modes,))?
            .extract()?;
        let list: Vec<ProperMode> = serde_json::from_str(&text).map_err(|e| {
            modes_err(format!(
                "not a list of modes as Identifier.modes gives them: {e}"
            ))
        })?;
        return ModeSet::new(list).map_err(|e| to_py(&e, None));
    }
    if let Ok(d) = modes.cast::<PyDict>() {
        let mut list = Vec::with_capacity(d.len());
        for (k, v) in d.iter() {
            let name: String = k
                .extract()
                .map_err(|_| modes_err(format!("mode name {k} is not a string")))?;
            let (frequency, sigma) = match v.extract::<(f64, f64)>() {
                Ok(fs) => fs,
                Err(_) => (
                    v.extract::<f64>().map_err(|_| {
                        modes_err(format!(
                            "mode {name}: {v} is neither a frequency nor (frequency, sigma)"
                        ))
                    })?,
                    0.0,
                ),
            };
            let mut m = ProperMode::new(&name, frequency);
            m.sigma = sigma;
            list.push(m);
        }
        return ModeSet::new(list).map_err(|e| to_py(&e, None));
    }
    let os = py.import("os")?;
    let path: std::path::PathBuf =
        os.call_method1("fspath", (modes,))?
            .extract()
            .map_err(|_| {
                modes_err(
                    "modes must be a dict {name: frequency} or the path of a mode file".into(),
                )
            })?;
    let unit = time_unit.ok_or_else(|| {
        modes_err(format!(
            "{}: a mode file needs time_unit (the data's time unit, such as \"yr\" or \"turns\")",
            path.display()
        ))
    })?;
    let unit = TimeUnit::parse(unit).ok_or_else(|| {
        modes_err(format!(
            "unknown time_unit {unit:?} (s, min, h, d, yr, kyr, Myr or turns)"
        ))
    })?;
    ModeSet::from_path(&path, unit).map_err(|e| to_py(&e, None))
}

fn build(modes: ModeSet, s: Settings) -> PyResult<naff::identify::Identifier> {
    let mut b = naff::identify::Identifier::builder(modes)
        .max_order(s.max_order)
        .max_modes(s.max_modes)
        .n_sigma(s.n_sigma)
        .tolerance(s.tolerance)
        .relative_tolerance(s.relative_tolerance);
    if let Some(j) = s.modulo_sampling {
        b = b.modulo_sampling(j);
    }
    b.build().map_err(|e| to_py(&e, None))
}

#[pymethods]
impl Identifier {
    #[new]
    #[pyo3(signature = (modes, *, time_unit = None, max_order = 8, max_modes = 3, n_sigma = 3.0, tolerance = 0.0, relative_tolerance = 1e-10, modulo_sampling = None))]
    #[allow(clippy::too_many_arguments)]
    fn new(
        py: Python<'_>,
        modes: &Bound<'_, PyAny>,
        time_unit: Option<&str>,
        max_order: u32,
        max_modes: usize,
        n_sigma: f64,
        tolerance: f64,
        relative_tolerance: f64,
        modulo_sampling: Option<u32>,
    ) -> PyResult<Self> {
        let settings = Settings {
            max_order,
            max_modes,
            n_sigma,
            tolerance,
            relative_tolerance,
            modulo_sampling,
        };
        let set = mode_set(py, modes, time_unit)?;
        Ok(Identifier {
            inner: build(set, settings)?,
            settings,
        })
    }

    /// The modes: a list of dicts (``name``, ``ascii_name``, ``frequency`` in rad per time
    /// unit, ``sigma``, ``cause``).
    #[getter]
    fn modes<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        to_python(py, &self.inner.modes().modes())
    }

    /// Labels every term of ``decomposition``, in its order: one dict per term
    /// (``status`` identified/ambiguous/unidentified, ``combination``, ``coefficients``,
    /// ``residual`` and ``tolerance`` in rad per time unit, ``cause``, ``alternatives``,
    /// ``nearest``, ``implausible``). d'Alembert's cause-order rule sets aside the
    /// combinations whose cause predicts an amplitude far below the term's.
    #[pyo3(signature = (decomposition, ascii = false))]
    fn identify<'py>(
        &self,
        py: Python<'py>,
        decomposition: &Decomposition,
        ascii: bool,
    ) -> PyResult<Bound<'py, PyAny>> {
        let d = &decomposition.inner;
        let modes = self.inner.modes();
        let labels: Vec<TermLabel> = py.detach(|| {
            guarded(|| {
                let mut ids = self.inner.identify(d).map_err(|e| to_py(&e, None))?;
                let amplitudes: Vec<f64> = d.terms.iter().map(|t| t.amplitude).collect();
                CauseOrderRule::default().apply(&mut ids, &amplitudes, modes);
                Ok(labels_of(&ids, modes, ascii))
            })
        })?;
        to_python(py, &labels)
    }

    /// Labels one frequency ``frequency`` (rad per time unit) with standard error
    /// ``sigma``; ``real``: the term of a real series (|ν| is matched). With ``dt`` (and
    /// ``n_samples``), multiples of the sampling frequency are tried (``modulo_sampling``)
    /// and the nearest candidate is placed in resolution bins.
    #[pyo3(signature = (frequency, sigma = 0.0, *, real = false, dt = None, n_samples = None, ascii = false))]
    #[allow(clippy::too_many_arguments)]
    fn identify_frequency<'py>(
        &self,
        py: Python<'py>,
        frequency: f64,
        sigma: f64,
        real: bool,
        dt: Option<f64>,
        n_samples: Option<usize>,
        ascii: bool,
    ) -> PyResult<Bound<'py, PyAny>> {
        let id = match dt {
            Some(dt) => self.inner.identify_sampled(
                frequency,
                sigma,
                real,
                &SampledRecord {
                    dt,
                    n_samples: n_samples.unwrap_or(0),
                },
            ),
            None => self.inner.identify_frequency(frequency, sigma, real),
        }
        .map_err(|e| to_py(&e, None))?;
        let label = labels_of(std::slice::from_ref(&id), self.inner.modes(), ascii);
        to_python(py, &label[0])
    }

    /// The constructor's arguments, for pickling: the modes as :attr:`modes` gives them
    /// (causes included) and the settings.
    fn __getnewargs_ex__<'py>(
        &self,
        py: Python<'py>,
    ) -> PyResult<((Bound<'py, PyAny>,), Bound<'py, PyDict>)> {
        let s = self.settings;
        let kwargs = PyDict::new(py);
        kwargs.set_item("max_order", s.max_order)?;
        kwargs.set_item("max_modes", s.max_modes)?;
        kwargs.set_item("n_sigma", s.n_sigma)?;
        kwargs.set_item("tolerance", s.tolerance)?;
        kwargs.set_item("relative_tolerance", s.relative_tolerance)?;
        kwargs.set_item("modulo_sampling", s.modulo_sampling)?;
        Ok(((self.modes(py)?,), kwargs))
    }

    fn __repr__(&self) -> String {
        let names: Vec<&str> = self
            .inner
            .modes()
            .modes()
            .iter()
            .map(|m| m.name.as_str())
            .collect();
        format!(
            "Identifier({} modes: {}; max_order = {}, max_modes = {}, n_sigma = {})",
            names.len(),
            names.join(", "),
            self.settings.max_order,
            self.settings.max_modes,
            self.settings.n_sigma
        )
    }
}

fn labels_of(ids: &[Identification], modes: &ModeSet, ascii: bool) -> Vec<TermLabel> {
    let style = if ascii {
        NameStyle::Ascii
    } else {
        NameStyle::Unicode
    };
    ids.iter()
        .map(|id| TermLabel::new(id, modes, style))
        .collect()
}
