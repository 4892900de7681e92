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
//! None is on by default. `serde` derives `Serialize`/`Deserialize` on the data model;
//! `parallel` runs [`Naff::decompose_batch`] on rayon's pool.
//!
//! # Environment
//!
//! On x86-64 the data sums of the frequency refinement run an AVX2/FMA kernel when the CPU
//! has both. `NAFF_FORCE_PORTABLE=1` (read once; [`simd`]) forces the
//! portable kernel instead, here and in the crates that use [`simd::use_avx2_fma`]; FMA rounds once where the portable kernel rounds twice, so the
//! two agree to rounding, not bit for bit.

pub mod alias;
pub mod engine;
pub mod error;
pub mod identify;
pub mod series;
pub mod term;
pub mod units;

pub use engine::fundamental::{FundamentalPlan, Line};
pub use engine::{
    decompose, decompose_complex, decompose_real, default_min_separation_bins,
    default_min_signal_to_noise, Naff, NaffBuilder, NaffOptions, Polish,
};
pub use engine::{fundamental, simd, spectrum, stability, window};
pub use error::{Error, Result};
pub use num_complex::Complex64;
pub use series::{Samples, SamplesRef, Series, SeriesRef};
pub use stability::Stability;
pub use term::{
    Decomposition, RefinementReport, RefinementStop, SeriesForm, SignalKind, StopReason, Term,
};
pub use units::JULIAN_YEAR_DAYS;
