//! numpy arrays in: float64 or complex128 (the Python layer converts other dtypes), one
//! series (1-D) or one per row (2-D). A C-contiguous, aligned array is read where it lies;
//! any other (a Fortran-ordered or strided array, for which `as_slice` would give the
//! samples in the wrong order or fail, or one whose data are not aligned) is copied once
//! into row-major order.

use crate::errors::invalid_series;
use naff::Complex64;
use numpy::{PyReadonlyArray1, PyReadonlyArray2, PyUntypedArrayMethods};
use pyo3::prelude::*;
use std::borrow::Cow;

/// One series, real or complex.
#[derive(FromPyObject)]
pub enum Series1<'py> {
    Real(PyReadonlyArray1<'py, f64>),
    Complex(PyReadonlyArray1<'py, Complex64>),
}

/// One series per row, real or complex.
#[derive(FromPyObject)]
pub enum Series2<'py> {
    Real(PyReadonlyArray2<'py, f64>),
    Complex(PyReadonlyArray2<'py, Complex64>),
}

impl Series2<'_> {
    /// `(rows, samples per row)`.
    pub fn shape(&self) -> (usize, usize) {
        let shape = match self {
            Series2::Real(a) => a.shape(),
            Series2::Complex(a) => a.shape(),
        };
        (shape[0], shape[1])
    }
}

/// The samples of a 1-D series, borrowed when contiguous.
pub enum Samples1<'a> {
    Real(Cow<'a, [f64]>),
    Complex(Cow<'a, [Complex64]>),
}

impl<'py> Series1<'py> {
    pub fn samples(&self) -> Samples1<'_> {
        match self {
            Series1::Real(a) => Samples1::Real(contiguous1(a)),
            Series1::Complex(a) => Samples1::Complex(contiguous1(a)),
        }
    }
}

fn contiguous1<'a, T: numpy::Element + Clone>(a: &'a PyReadonlyArray1<'_, T>) -> Cow<'a, [T]> {
    match a.as_slice() {
        Ok(s) => Cow::Borrowed(s),
        Err(_) => Cow::Owned(a.as_array().iter().cloned().collect()),
    }
}

/// Rows of a 2-D array in row-major order: `rows` series of `len` samples each.
pub struct Rows<'a, T: Clone> {
    pub data: Cow<'a, [T]>,
    pub rows: usize,
    pub len: usize,
}

impl<T: Clone> Rows<'_, T> {
    pub fn row(&self, i: usize) -> &[T] {
        &self.data[i * self.len..(i + 1) * self.len]
    }
}

/// The rows of `a`, borrowed when the array is C-contiguous.
pub fn rows<'a, T: numpy::Element + Clone>(a: &'a PyReadonlyArray2<'_, T>) -> Rows<'a, T> {
    let shape = a.shape();
    let (rows, len) = (shape[0], shape[1]);
    // `as_slice` also fails on a C-contiguous array whose data are not aligned for `T`
    // (numpy allows it; Dask's deserialisation produces such blocks): copy those too.
    let data = match a.as_slice() {
        Ok(s) if a.is_c_contiguous() => Cow::Borrowed(s),
        _ => Cow::Owned(a.as_array().iter().cloned().collect()),
    };
    Rows { data, rows, len }
}

/// Checks that a second array has the shape of the first.
pub fn same_shape(what: &str, expected: (usize, usize), got: &[usize]) -> PyResult<()> {
    if got != [expected.0, expected.1] {
        return Err(invalid_series(format!(
            "{what} has shape {got:?}, the positions have ({}, {})",
            expected.0, expected.1
        )));
    }
    Ok(())
}
