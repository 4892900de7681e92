//! The single integration-test binary. Each area has its own module file.
mod cli;
mod engine;
mod signals;
mod util;
mod alias;
mod identify;
