//! Integrators that know nothing of Titan: a system of first-order ODEs `dy/dt = f(t, y)`
//! and constant-step Adams–Bashforth–Moulton.

/// A system of first-order ordinary differential equations `dy/dt = f(t, y)`.
pub trait OdeSystem {
    /// Dimension of the state.
    fn dimension(&self) -> usize;
    /// Writes `f(t, y)` into `dydt`.
    fn derivatives(&mut self, t: f64, y: &[f64], dydt: &mut [f64]);
}
