//! The single integration-test binary. Each area has its own module file.
mod alias;
mod analytic;
mod cli;
mod engine;
mod ephemeris;
mod identify;
mod ode;
mod rotation;
mod signals;
mod util;
