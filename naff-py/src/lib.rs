//! `naff_rs._naff`: the NAFF engine for Python.
//!
//! The Python layer (`python/naff_rs/`) coerces inputs to float64 or complex128 arrays and
//! documents the conventions; this module runs the engine on them without copying a
//! C-contiguous array, releases the GIL for every computation, and turns engine errors
//! into `naff_rs.NaffError` (a `ValueError`) with the engine's message.

mod alias;
mod arrays;
mod decomposition;
mod errors;
mod identify;
mod options;
mod run;

use pyo3::prelude::*;

/// The engine's buffers (≈ 12 MB for N = 65536 and 30 terms) come from mimalloc, which
/// keeps freed memory for the next call. With glibc's malloc inside a Python process the
/// top of the heap is returned to the kernel after every call and faulted back in by the
/// next: 3150 page faults a call, +38 % on the time of the Rust call (measured with
/// naff-py/benches/compare.py); with mimalloc, none. Only this extension's allocations
/// are affected, not the interpreter's.
#[global_allocator]
static ALLOCATOR: mimalloc::MiMalloc = mimalloc::MiMalloc;

/// The extension module. Classes carry `module = "naff_rs._naff"`, so that pickle finds
/// them on a worker that imports the package.
#[pymodule]
#[pyo3(name = "_naff")]
fn naff_module(m: &Bound<'_, PyModule>) -> PyResult<()> {
    let py = m.py();
    m.add("__version__", env!("CARGO_PKG_VERSION"))?;
    m.add("NaffError", py.get_type::<errors::NaffError>())?;
    m.add(
        "InvalidSeriesError",
        py.get_type::<errors::InvalidSeriesError>(),
    )?;
    m.add(
        "InvalidOptionError",
        py.get_type::<errors::InvalidOptionError>(),
    )?;
    m.add("AliasError", py.get_type::<errors::AliasError>())?;
    m.add("ModesError", py.get_type::<errors::ModesError>())?;
    m.add_class::<decomposition::Decomposition>()?;
    m.add_class::<alias::AliasReport>()?;
    m.add_class::<identify::Identifier>()?;
    m.add_function(wrap_pyfunction!(run::decompose, m)?)?;
    m.add_function(wrap_pyfunction!(run::decompose_many, m)?)?;
    m.add_function(wrap_pyfunction!(run::tunes, m)?)?;
    m.add_function(wrap_pyfunction!(run::fundamental, m)?)?;
    m.add_function(wrap_pyfunction!(alias::recover_aliases, m)?)?;
    m.add_function(wrap_pyfunction!(run::max_supported_terms, m)?)?;
    Ok(())
}
