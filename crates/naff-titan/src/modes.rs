//! The proper modes of the Titan system, Table 10 \[tab:propmodes\], and the one place where
//! a modes argument (`titan` or a file) becomes a [`ModeSet`].

use naff::identify::{ModeSet, TimeUnit};
use std::path::Path;

/// The keyword naming the built-in set in `--modes` arguments and pipeline settings.
pub const TITAN_MODES_KEYWORD: &str = "titan";

/// The 13 proper modes of Table 10 \[tab:propmodes\] in rad per `time` unit, taken as exact
/// (σ = 0): the printed values define the basis, and only the terms' uncertainties and the
/// caller's floor set the tolerance.
pub fn titan_mode_set(time: TimeUnit) -> ModeSet {
    // The table still lives in `naff::identify` for callers outside this crate.
    ModeSet::titan(time)
}

/// [`titan_mode_set`] with each mode's σ set to half a unit of the last printed digit of
/// Table 10 \[tab:propmodes\] (5e-9 rad/yr for the frequencies; 5e-6, 5e-5 and 5e-5 yr on the
/// periods of φu, φv, φw).
pub fn titan_mode_set_with_printed_sigma(time: TimeUnit) -> ModeSet {
    ModeSet::titan_with_printed_sigma(time)
}

/// Resolves a modes argument: [`TITAN_MODES_KEYWORD`] is [`titan_mode_set`], anything else
/// a `.csv` or `.toml` file read by [`ModeSet::from_path`].
pub fn load_mode_set(spec: impl AsRef<Path>, time: TimeUnit) -> naff::Result<ModeSet> {
    let spec = spec.as_ref();
    if spec.as_os_str() == TITAN_MODES_KEYWORD {
        Ok(titan_mode_set(time))
    } else {
        ModeSet::from_path(spec, time)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn keyword_is_the_built_in_set_and_files_go_to_the_file_reader() {
        assert_eq!(
            load_mode_set("titan", TimeUnit::Days).unwrap(),
            titan_mode_set(TimeUnit::Days)
        );
        let fixture = concat!(
            env!("CARGO_MANIFEST_DIR"),
            "/fixtures/modes/titan_modes.csv"
        );
        assert_eq!(
            load_mode_set(fixture, TimeUnit::Years).unwrap(),
            titan_mode_set(TimeUnit::Years)
        );
        let missing = load_mode_set("no_such_modes.csv", TimeUnit::Years).unwrap_err();
        assert!(
            missing.to_string().contains("no_such_modes.csv"),
            "{missing}"
        );
    }
}
