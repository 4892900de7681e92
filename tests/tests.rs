//! The single integration-test binary. Each area has its own module file.
mod alias;
mod analytic;
mod cli;
mod engine;
mod ephemeris;
mod identify;
mod ode;
mod robustness;
mod rotation;
mod signals;
mod titan_run;
mod util;
