//! placeholder: identify (issue 3)
