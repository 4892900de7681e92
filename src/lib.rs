#![doc = include_str!("../README.md")]
//!
//! # The method
//!
//! [`Naff`] follows Laskar (1988, 1993) and Laskar, Froeschlé & Celletti (1992), as
//! Noyelles, Lemaître & Vienne (2008, Sect. 4.2) use it, with the re-refinement of
//! Champenois (1998):
//!
//! 1. the strongest peak of the windowed, zero-padded FFT of the residual (`spectrum`);
//! 2. the frequency refined to machine precision as the root of `d|φ|²/dν` by safeguarded
//!    Newton with exact derivatives (`refine`);
//! 3. Gram–Schmidt against the terms already found, with the closed-form overlaps of the
//!    Hann^p window ([`window::HannWindow::overlap`]), so a term costs O(K²) and not O(N·K²)
//!    (`orthogonal`);
//! 4. when the term search stops, every frequency re-refined against the data minus all
//!    the other terms, until nothing moves ([`RefinementReport`]);
//! 5. standard errors from the residual, and a final least-squares polish when the
//!    residual is white noise ([`Polish`]).
//!
//! Phasors `e^{iνn}` are products of two tables, each from `sin_cos`. Their error does
//! not grow with `N`, as it would with a running product.
//!
//! # Features
//!
//! `csv` (CSV in and out), `plot` (PNG through plotters), `titan` (the Titan model),
//! `parallel` (rayon batches) and `cli` (the binary) are all on by default. The engine
//! needs none of them.

pub mod alias;
pub mod engine;
pub mod error;
pub mod identify;
mod jet;
mod naff_loop;
pub mod ode;
mod orthogonal;
mod polish;
mod refine;
pub mod series;
mod spectrum;
pub mod stability;
pub mod term;
pub mod window;

#[cfg(feature = "titan")]
pub mod celestial;
#[cfg(feature = "csv")]
pub mod io;
#[cfg(feature = "plot")]
pub mod plot;

pub use engine::{
    decompose, default_min_separation_bins, default_min_signal_to_noise, Naff, NaffBuilder,
    NaffOptions, Polish,
};
pub use error::{Error, Result};
pub use num_complex::Complex64;
pub use series::{Samples, Series};
pub use stability::Stability;
pub use term::{Decomposition, RefinementReport, RefinementStop, SignalKind, StopReason, Term};
