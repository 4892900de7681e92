//! Run-time choice between the AVX2/FMA kernels and their portable twins, for this crate
//! and for the crates built on it (the Titan model's stepper and integrator use the same
//! switch).
//!
//! Every kernel with an AVX2/FMA form asks [`use_avx2_fma`]. Setting the environment
//! variable [`FORCE_PORTABLE_VAR`] (`NAFF_FORCE_PORTABLE=1`; any value but empty or `0`)
//! makes every one of them take its portable path, so that a whole run or test suite can
//! be checked on the code that CPUs without AVX2/FMA execute. The variable is read once
//! per process.

use std::sync::OnceLock;

/// The environment variable that forces the portable paths.
pub const FORCE_PORTABLE_VAR: &str = "NAFF_FORCE_PORTABLE";

/// Whether SIMD paths may be used: false when [`FORCE_PORTABLE_VAR`] is set (read once).
pub fn simd_allowed() -> bool {
    static ALLOWED: OnceLock<bool> = OnceLock::new();
    *ALLOWED.get_or_init(|| !portable_forced_by_environment())
}

/// Whether the environment asks for the portable paths now (not cached).
fn portable_forced_by_environment() -> bool {
    std::env::var(FORCE_PORTABLE_VAR).is_ok_and(|v| !v.is_empty() && v != "0")
}

/// Whether this CPU has AVX2 and FMA (regardless of [`simd_allowed`]); tests use it to
/// compare a kernel with its portable twin.
pub fn avx2_fma_detected() -> bool {
    #[cfg(target_arch = "x86_64")]
    {
        std::arch::is_x86_feature_detected!("avx2") && std::arch::is_x86_feature_detected!("fma")
    }
    #[cfg(not(target_arch = "x86_64"))]
    {
        false
    }
}

/// Whether the AVX2/FMA kernels are used: the CPU has them and [`simd_allowed`] (cached
/// after the first call: it is on per-step paths).
#[inline]
pub fn use_avx2_fma() -> bool {
    static USE: OnceLock<bool> = OnceLock::new();
    *USE.get_or_init(|| simd_allowed() && avx2_fma_detected())
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The choice follows the environment of the test process: CI runs the suites once
    /// more with `NAFF_FORCE_PORTABLE=1`, where every kernel takes its portable path.
    #[test]
    fn the_environment_variable_forces_the_portable_paths() {
        let forced = portable_forced_by_environment();
        assert_eq!(simd_allowed(), !forced);
        assert_eq!(use_avx2_fma(), !forced && avx2_fma_detected());
    }
}
