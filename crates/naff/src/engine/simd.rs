//! The switch of the SIMD kernels: with the environment variable `NAFF_FORCE_PORTABLE`
//! set to `1`, the engine runs its portable kernels even where runtime CPU detection would
//! choose an AVX2/FMA one (to test the portable paths on any machine, or to get the
//! results of a machine without AVX2/FMA).

use std::sync::OnceLock;

/// The environment variable that forces the portable kernels.
#[cfg_attr(not(target_arch = "x86_64"), allow(dead_code))]
pub(crate) const FORCE_PORTABLE_VAR: &str = "NAFF_FORCE_PORTABLE";

/// False when `NAFF_FORCE_PORTABLE=1`: read once per process, on first use.
#[cfg_attr(not(target_arch = "x86_64"), allow(dead_code))]
pub(crate) fn simd_allowed() -> bool {
    static ALLOWED: OnceLock<bool> = OnceLock::new();
    *ALLOWED.get_or_init(|| std::env::var_os(FORCE_PORTABLE_VAR).is_none_or(|v| v != "1"))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_switch_follows_the_environment() {
        // The variable is read once; this process's value decides both sides.
        let forced = std::env::var_os(FORCE_PORTABLE_VAR).is_some_and(|v| v == "1");
        assert_eq!(simd_allowed(), !forced);
    }
}
