//! CSV input and output (issue 4).
