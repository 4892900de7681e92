//! PNG plots (issue 4).
