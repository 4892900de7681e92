//! Integrators that know nothing of Titan (issue 6).
