//! The single integration-test binary. Each area has its own module file.
mod analytic;
mod engine;
mod signals;
mod util;
mod alias;
mod identify;
