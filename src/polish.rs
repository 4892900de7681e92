//! The final least-squares polish (placeholder until implemented).
use crate::refine::Component;
use crate::series::Series;
use num_complex::Complex64;

pub(crate) fn is_white(_residual: &[Complex64]) -> bool {
    false
}

pub(crate) fn least_squares(_series: &Series, _components: &[Component]) -> Option<Vec<Component>> {
    None
}
