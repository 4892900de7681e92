//! Shared helpers for the Titan integration tests.

use std::path::{Path, PathBuf};

/// The TASS1.7 data folder (`../shared/data/tass17` beside the repository). The tests that
/// need it are `#[ignore]`d, run by name in `.ci/run`, and panic when run without it.
pub fn tass_dir() -> PathBuf {
    let dir = PathBuf::from(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../../shared/data/tass17"
    ));
    assert!(
        dir.join("tass17_terms.csv").exists(),
        "this test needs the TASS1.7 series in {} (tass17_terms.csv not found)",
        dir.display()
    );
    dir
}

/// Width, height, the fraction of pixels that are not the white background, and the
/// number of dark pixels (text, traces) of a PNG.
pub fn png_stats(path: &Path) -> (u32, u32, f64, usize) {
    let s = naff_plot::PngSummary::read(path).unwrap();
    (s.width, s.height, s.ink_fraction, s.dark_pixels)
}
