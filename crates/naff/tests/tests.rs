//! The engine's integration tests, one module per area.
mod alias;
mod engine;
mod robustness;
mod signals;
