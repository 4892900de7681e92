//! The computations: one series, a batch of rows in parallel, the tunes of many particles.
//! Each runs with the GIL released (`Python::detach`): rayon's threads never touch Python,
//! so they cannot wait on a GIL held by the caller.

use crate::arrays::{rows, same_shape, Rows, Samples1, Series1, Series2};
use crate::decomposition::{guarded, Decomposition};
use crate::errors::{invalid_option, invalid_series, to_py, NaffError};
use crate::options::builder;
use naff::{Complex64, Naff};
use numpy::{PyArray1, PyReadonlyArray2, PyUntypedArrayMethods};
use pyo3::prelude::*;
use pyo3::types::PyDict;
use rayon::prelude::*;
use std::collections::HashMap;
use std::sync::{Arc, Mutex, OnceLock};

/// Decomposes one series (the Python `naff_rs.decompose`).
#[pyfunction]
#[pyo3(signature = (x, dt = 1.0, t0 = 0.0, options = None))]
pub fn decompose(
    py: Python<'_>,
    x: Series1<'_>,
    dt: f64,
    t0: f64,
    options: Option<&Bound<'_, PyDict>>,
) -> PyResult<Decomposition> {
    let b = builder(options)?;
    let samples = x.samples();
    let len = match &samples {
        Samples1::Real(s) => s.len(),
        Samples1::Complex(s) => s.len(),
    };
    let inner = py.detach(|| {
        guarded(|| {
            let naff = b.build(len).map_err(|e| to_py(&e, None))?;
            match &samples {
                Samples1::Real(s) => naff.decompose_real(s, dt, t0),
                Samples1::Complex(s) => naff.decompose_complex(s, dt, t0),
            }
            .map_err(|e| to_py(&e, None))
        })
    })?;
    Ok(Decomposition { inner })
}

/// Decomposes every row of a 2-D array with one plan, on `n_threads` threads (the Python
/// `naff_rs.decompose_many`).
#[pyfunction]
#[pyo3(signature = (x, dt = 1.0, t0 = 0.0, options = None, n_threads = None))]
pub fn decompose_many(
    py: Python<'_>,
    x: Series2<'_>,
    dt: f64,
    t0: f64,
    options: Option<&Bound<'_, PyDict>>,
    n_threads: Option<usize>,
) -> PyResult<Vec<Decomposition>> {
    let b = builder(options)?;
    let results: Vec<naff::Decomposition> = match &x {
        Series2::Real(a) => {
            let r = rows(a);
            py.detach(|| run_rows(&b, &r, n_threads, |naff, s| naff.decompose_real(s, dt, t0)))?
        }
        Series2::Complex(a) => {
            let r = rows(a);
            py.detach(|| {
                run_rows(&b, &r, n_threads, |naff, s| naff.decompose_complex(s, dt, t0))
            })?
        }
    };
    Ok(results
        .into_iter()
        .map(|inner| Decomposition { inner })
        .collect())
}

fn run_rows<T: Clone + Sync>(
    b: &naff::NaffBuilder,
    r: &Rows<'_, T>,
    n_threads: Option<usize>,
    f: impl Fn(&Naff, &[T]) -> naff::Result<naff::Decomposition> + Sync,
) -> PyResult<Vec<naff::Decomposition>> {
    guarded(|| {
        if r.rows == 0 {
            return Ok(Vec::new());
        }
        let naff = b.clone().build(r.len).map_err(|e| to_py(&e, None))?;
        let out: Vec<naff::Result<naff::Decomposition>> =
            in_pool(n_threads, || {
                (0..r.rows).into_par_iter().map(|i| f(&naff, r.row(i))).collect()
            })?;
        out.into_iter()
            .enumerate()
            .map(|(i, d)| d.map_err(|e| to_py(&e, Some(&format!("row {i}")))))
            .collect()
    })
}

/// Runs `work` on rayon's global pool (`None`), on the calling thread alone (`Some(1)`),
/// or on a pool of `n` threads, made once per `n` and kept.
fn in_pool<R: Send>(n_threads: Option<usize>, work: impl FnOnce() -> R + Send) -> PyResult<R> {
    static POOLS: OnceLock<Mutex<HashMap<usize, Arc<rayon::ThreadPool>>>> = OnceLock::new();
    let Some(n) = n_threads else {
        return Ok(work());
    };
    if n == 0 {
        return Err(invalid_option("n_threads = 0: must be ≥ 1 (or None for every core)"));
    }
    let pool = {
        let mut pools = POOLS
            .get_or_init(Default::default)
            .lock()
            .unwrap_or_else(|p| p.into_inner());
        match pools.get(&n) {
            Some(p) => p.clone(),
            None => {
                let p = rayon::ThreadPoolBuilder::new()
                    .num_threads(n)
                    .thread_name(|i| format!("naff-{i}"))
                    .build()
                    .map_err(|e| NaffError::new_err(format!("cannot start {n} threads: {e}")))?;
                let p = Arc::new(p);
                pools.insert(n, p.clone());
                p
            }
        }
    };
    Ok(pool.install(work))
}

/// The tune of every row: the frequency, in cycles per sample, of the strongest line, with
/// its standard error and amplitude (the Python `naff_rs.tunes`). With `px`, the series is
/// `x − i·px`.
#[allow(clippy::type_complexity)]
#[pyfunction]
#[pyo3(signature = (x, px = None, options = None, n_threads = None, nan_on_error = false))]
pub fn tunes<'py>(
    py: Python<'py>,
    x: Series2<'py>,
    px: Option<PyReadonlyArray2<'py, f64>>,
    options: Option<&Bound<'py, PyDict>>,
    n_threads: Option<usize>,
    nan_on_error: bool,
) -> PyResult<(
    Bound<'py, PyArray1<f64>>,
    Bound<'py, PyArray1<f64>>,
    Bound<'py, PyArray1<f64>>,
)> {
    let b = builder(options)?;
    let lines: Vec<PyResult<(f64, f64, f64)>> = match (&x, &px) {
        (Series2::Real(xa), None) => {
            let r = rows(xa);
            py.detach(|| tune_rows(&b, &r, n_threads, |naff, s, _| naff.decompose_real(s, 1.0, 0.0)))?
        }
        (Series2::Complex(za), None) => {
            let r = rows(za);
            py.detach(|| {
                tune_rows(&b, &r, n_threads, |naff, s, _| naff.decompose_complex(s, 1.0, 0.0))
            })?
        }
        (Series2::Real(xa), Some(pa)) => {
            let r = rows(xa);
            same_shape("px", (r.rows, r.len), pa.shape())?;
            let p = rows(pa);
            py.detach(|| {
                tune_rows(&b, &r, n_threads, |naff, s, i| {
                    thread_local! {
                        static Z: std::cell::RefCell<Vec<Complex64>> = const { std::cell::RefCell::new(Vec::new()) };
                    }
                    Z.with_borrow_mut(|z| {
                        z.clear();
                        z.extend(s.iter().zip(p.row(i)).map(|(&x, &px)| Complex64::new(x, -px)));
                        naff.decompose_complex(z, 1.0, 0.0)
                    })
                })
            })?
        }
        (Series2::Complex(_), Some(_)) => {
            return Err(invalid_series(
                "x is complex and px is given: pass either z = x − i·px alone, or real x and px",
            ))
        }
    };
    let n = lines.len();
    let (mut q, mut sigma, mut amp) = (Vec::with_capacity(n), Vec::with_capacity(n), Vec::with_capacity(n));
    for line in lines {
        let (a, b, c) = match line {
            Ok(v) => v,
            Err(e) if nan_on_error => {
                drop(e);
                (f64::NAN, f64::NAN, f64::NAN)
            }
            Err(e) => return Err(e),
        };
        q.push(a);
        sigma.push(b);
        amp.push(c);
    }
    Ok((
        PyArray1::from_vec(py, q),
        PyArray1::from_vec(py, sigma),
        PyArray1::from_vec(py, amp),
    ))
}

fn tune_rows<T: Clone + Sync>(
    b: &naff::NaffBuilder,
    r: &Rows<'_, T>,
    n_threads: Option<usize>,
    f: impl Fn(&Naff, &[T], usize) -> naff::Result<naff::Decomposition> + Sync,
) -> PyResult<Vec<PyResult<(f64, f64, f64)>>> {
    guarded(|| {
        if r.rows == 0 {
            return Ok(Vec::new());
        }
        let naff = b.clone().build(r.len).map_err(|e| to_py(&e, None))?;
        in_pool(n_threads, || {
            (0..r.rows)
                .into_par_iter()
                .map(|i| {
                    let d = f(&naff, r.row(i), i).map_err(|e| to_py(&e, Some(&format!("row {i}"))))?;
                    let t = d.terms.first().ok_or_else(|| {
                        crate::errors::InvalidSeriesError::new_err(format!(
                            "row {i}: no line: {}",
                            d.stop_reason
                        ))
                    })?;
                    Ok((t.frequency_cycles(), t.frequency_sigma_cycles(), t.amplitude))
                })
                .collect()
        })
    })
}

/// The most terms a series of `n_samples` supports with a window of order `window_order`.
#[pyfunction]
#[pyo3(signature = (n_samples, window_order = 1))]
pub fn max_supported_terms(n_samples: usize, window_order: u32) -> usize {
    naff::engine::options::max_supported_terms(n_samples, window_order)
}
