//! The Titan model (issues 5, 6, 7).
