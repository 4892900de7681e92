#![doc = include_str!("../README.md")]
//!
//! # Conventions
//! (written with the engine; see `engine`.)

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
pub mod term;
pub mod window;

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
