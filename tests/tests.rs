//! The single integration-test binary. Each area has its own module file.
mod alias;
mod analytic;
mod engine;
mod identify;
mod signals;
mod util;
