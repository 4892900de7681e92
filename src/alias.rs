//! placeholder: alias (issue 3)
