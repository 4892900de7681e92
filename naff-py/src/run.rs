//! The computations: one series, a batch of rows in parallel, the tunes of many particles.
//! Each runs with the GIL released (`Python::detach`): rayon's threads never touch Python,
//! so they cannot wait on a GIL held by the caller.

use crate::arrays::{rows, same_shape, Samples1, Series1, Series2};
use crate::decomposition::{guarded, Decomposition};
use crate::errors::{invalid_option, invalid_series, to_py, InvalidSeriesError, NaffError};
use crate::options::builder;
use naff::{Complex64, FundamentalPlan};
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
    let (n_rows, len) = x.shape();
    if n_rows == 0 {
        return Ok(Vec::new());
    }
    let naff = b.build(len).map_err(|e| to_py(&e, None))?;
    let rows = per_row(py, &x, None, n_threads, |row| {
        Ok(Ok(match row {
            Row::Real(s) => naff.decompose_real(s, dt, t0)?,
            Row::Complex(s) => naff.decompose_complex(s, dt, t0)?,
        }))
    })?;
    rows.into_iter()
        .map(|d| d.map(|inner| Decomposition { inner }))
        .collect()
}

/// `g(scratch, i)` for every row `i < rows`, each thread with its own `scratch` from
/// `init`: on the calling thread for one row or `n_threads = Some(1)` (a hop to a pool's
/// thread and back costs more than a short series: ~1 ms against 20 µs for one tune),
/// otherwise in parallel ([`in_pool`]).
fn map_rows<S, T: Send>(
    rows: usize,
    n_threads: Option<usize>,
    init: impl Fn() -> S + Sync + Send,
    g: impl Fn(&mut S, usize) -> T + Sync + Send,
) -> PyResult<Vec<T>> {
    if n_threads == Some(0) {
        return Err(invalid_option(
            "n_threads = 0: must be ≥ 1 (or None for every core)",
        ));
    }
    if rows <= 1 || n_threads == Some(1) {
        let mut scratch = init();
        return Ok((0..rows).map(|i| g(&mut scratch, i)).collect());
    }
    in_pool(n_threads, || {
        (0..rows).into_par_iter().map_init(&init, &g).collect()
    })
}

/// Runs `work` on rayon's global pool (`None`: every core, or `RAYON_NUM_THREADS`) or on a
/// pool of `n` threads, made once per `n` and kept.
fn in_pool<R: Send>(n_threads: Option<usize>, work: impl FnOnce() -> R + Send) -> PyResult<R> {
    static POOLS: OnceLock<Mutex<HashMap<usize, Arc<rayon::ThreadPool>>>> = OnceLock::new();
    let Some(n) = n_threads else {
        return Ok(work());
    };
    if n == 0 {
        return Err(invalid_option(
            "n_threads = 0: must be ≥ 1 (or None for every core)",
        ));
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

/// One row as the engine takes it.
enum Row<'a> {
    Real(&'a [f64]),
    Complex(&'a [Complex64]),
}

/// `f` on every row of `x` (or of `x − i·px`), in parallel, with the GIL released; each
/// row's error, an engine error or the row's own reason for having no result
/// (`Ok(Err(why))`), names the row.
fn per_row<T: Send>(
    py: Python<'_>,
    x: &Series2<'_>,
    px: Option<&PyReadonlyArray2<'_, f64>>,
    n_threads: Option<usize>,
    f: impl Fn(Row<'_>) -> naff::Result<Result<T, String>> + Sync,
) -> PyResult<Vec<PyResult<T>>> {
    let finish = |i: usize, r: naff::Result<Result<T, String>>| -> PyResult<T> {
        match r {
            Ok(Ok(v)) => Ok(v),
            Ok(Err(why)) => Err(InvalidSeriesError::new_err(format!("row {i}: {why}"))),
            Err(e) => Err(to_py(&e, Some(&format!("row {i}")))),
        }
    };
    match (x, px) {
        (Series2::Real(xa), None) => {
            let r = rows(xa);
            py.detach(|| {
                guarded(|| {
                    map_rows(
                        r.rows,
                        n_threads,
                        || (),
                        |_, i| finish(i, f(Row::Real(r.row(i)))),
                    )
                })
            })
        }
        (Series2::Complex(za), None) => {
            let r = rows(za);
            py.detach(|| {
                guarded(|| {
                    map_rows(
                        r.rows,
                        n_threads,
                        || (),
                        |_, i| finish(i, f(Row::Complex(r.row(i)))),
                    )
                })
            })
        }
        (Series2::Real(xa), Some(pa)) => {
            let r = rows(xa);
            same_shape("px", (r.rows, r.len), pa.shape())?;
            let p = rows(pa);
            py.detach(|| {
                guarded(|| {
                    map_rows(r.rows, n_threads, Vec::new, |z: &mut Vec<Complex64>, i| {
                        z.clear();
                        z.extend(
                            r.row(i)
                                .iter()
                                .zip(p.row(i))
                                .map(|(&x, &px)| Complex64::new(x, -px)),
                        );
                        finish(i, f(Row::Complex(z)))
                    })
                })
            })
        }
        (Series2::Complex(_), Some(_)) => Err(invalid_series(
            "x is complex and px is given: pass either z = x − i·px alone, or real x and px",
        )),
    }
}

/// `(values, or NaN for the rows that failed)`, or the first row's error.
fn collect_rows<const K: usize>(
    rows: Vec<PyResult<[f64; K]>>,
    nan_on_error: bool,
) -> PyResult<[Vec<f64>; K]> {
    let mut out: [Vec<f64>; K] = std::array::from_fn(|_| Vec::with_capacity(rows.len()));
    for row in rows {
        let values = match row {
            Ok(v) => v,
            Err(_) if nan_on_error => [f64::NAN; K],
            Err(e) => return Err(e),
        };
        for (column, v) in out.iter_mut().zip(values) {
            column.push(v);
        }
    }
    Ok(out)
}

/// The tune of every row by a one-term decomposition: the frequency, in cycles per
/// sample, of the strongest line, with its standard error and amplitude (the Python
/// `naff_rs.tunes`). With `px`, the series is `x − i·px`.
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
    let (_, len) = x.shape();
    let naff = builder(options)?.build(len).map_err(|e| to_py(&e, None))?;
    let lines = per_row(py, &x, px.as_ref(), n_threads, |row| {
        let d = match row {
            Row::Real(s) => naff.decompose_real(s, 1.0, 0.0),
            Row::Complex(s) => naff.decompose_complex(s, 1.0, 0.0),
        }?;
        Ok(match d.terms.first() {
            Some(t) => Ok([
                t.frequency_cycles(),
                t.frequency_sigma_cycles(),
                t.amplitude,
            ]),
            None => Err(format!("no line ({})", d.stop_reason)),
        })
    })?;
    let [q, sigma, amplitude] = collect_rows(lines, nan_on_error)?;
    Ok((
        PyArray1::from_vec(py, q),
        PyArray1::from_vec(py, sigma),
        PyArray1::from_vec(py, amplitude),
    ))
}

/// The strongest line of every row alone (`naff::FundamentalPlan`, what nafflib computes
/// for a tune): its frequency in cycles per sample, in (−½, ½] (complex) or [0, ½]
/// (real), and its complex amplitude `A·exp(iφ)`, φ at the first sample. With `px`, the
/// series is `x − i·px`. A row of zeros has no line: an error, or NaN with
/// `nan_on_error`.
#[allow(clippy::type_complexity)]
#[pyfunction]
#[pyo3(signature = (x, px = None, window_order = 1, padding = 2, n_threads = None, nan_on_error = false))]
pub fn fundamental<'py>(
    py: Python<'py>,
    x: Series2<'py>,
    px: Option<PyReadonlyArray2<'py, f64>>,
    window_order: u32,
    padding: usize,
    n_threads: Option<usize>,
    nan_on_error: bool,
) -> PyResult<(Bound<'py, PyArray1<f64>>, Bound<'py, PyArray1<Complex64>>)> {
    let (_, len) = x.shape();
    let plan = FundamentalPlan::new(len, window_order, padding).map_err(|e| to_py(&e, None))?;
    let lines = per_row(py, &x, px.as_ref(), n_threads, |row| {
        let line = match row {
            Row::Real(s) => plan.real(s, 1.0, 0.0),
            Row::Complex(s) => plan.complex(s, 1.0, 0.0),
        }?;
        Ok(match line {
            Some(l) => {
                let a = l.complex_amplitude();
                Ok([l.frequency_cycles(), a.re, a.im])
            }
            None => Err("every sample is zero: there is no line".to_string()),
        })
    })?;
    let [q, re, im] = collect_rows(lines, nan_on_error)?;
    let amplitude: Vec<Complex64> = re
        .into_iter()
        .zip(im)
        .map(|(r, i)| Complex64::new(r, i))
        .collect();
    Ok((PyArray1::from_vec(py, q), PyArray1::from_vec(py, amplitude)))
}

/// The most terms a series of `n_samples` supports with a window of order `window_order`.
#[pyfunction]
#[pyo3(signature = (n_samples, window_order = 1))]
pub fn max_supported_terms(n_samples: usize, window_order: u32) -> usize {
    naff::engine::options::max_supported_terms(n_samples, window_order)
}
