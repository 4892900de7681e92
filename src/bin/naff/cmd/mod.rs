//! One file per subcommand.
pub mod alias;
pub mod decompose;
pub mod identify;
pub mod plot;
pub mod spectrum;
pub mod titan;
