#![doc = include_str!("../README.md")]
//!
//! # Conventions
//! (written with the engine; see `engine`.)

pub mod alias;
pub mod engine;
mod naff_loop;
mod orthogonal;
mod polish;
mod refine;
mod spectrum;
mod jet;
pub mod window;
pub mod error;
pub mod identify;
pub mod ode;
pub mod series;
pub mod term;

#[cfg(feature = "titan")]
pub mod celestial;
#[cfg(feature = "csv")]
pub mod io;
#[cfg(feature = "plot")]
pub mod plot;

pub use engine::{decompose, Naff, NaffBuilder, NaffOptions, Polish};
pub use error::{Error, Result};
pub use num_complex::Complex64;
pub use series::{Samples, Series};
pub use term::{Decomposition, RefinementReport, RefinementStop, SignalKind, StopReason, Term};
