//! Shared helpers for the Titan integration tests.

use std::path::Path;

/// Width, height, the fraction of pixels that are not the white background, and the
/// number of dark pixels (text, traces) of a PNG.
pub fn png_stats(path: &Path) -> (u32, u32, f64, usize) {
    let s = naff_plot::PngSummary::read(path).unwrap();
    (s.width, s.height, s.ink_fraction, s.dark_pixels)
}
