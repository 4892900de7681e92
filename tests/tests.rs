//! The single integration-test binary. Each area has its own module file.
mod analytic;
mod engine;
mod signals;
mod util;

mod ephemeris;
mod ode;
mod rotation;
