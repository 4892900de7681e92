//! Self-starting one-step method that fills the Adams history: the Gragg–Bulirsch–Stoer
//! extrapolation of the explicit midpoint rule.
//!
//! Source: Hairer, Nørsett & Wanner, *Solving ODE I*, Sect. II.9: Gragg's midpoint rule
//! with an even number of sub-steps has an asymptotic error expansion in even powers of
//! the sub-step (Gragg 1965), so Aitken–Neville extrapolation in `H²` over the step
//! sequence 2, 4, 6, … , 2R (the "harmonic" sequence) gives order 2R. With the default
//! R = 8 the starter has order 16, far beyond the order-10 Adams method it feeds.

use super::{OdeError, OdeSystem};

/// Options of the starter.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct StarterOptions {
    /// Number of extrapolation rows R (sub-step counts 2, 4, …, 2R; order 2R).
    /// By default, 8.
    pub extrapolation_rows: usize,
    /// Each Adams step is covered by this many extrapolated steps. By default, 2.
    pub substeps: usize,
}

impl Default for StarterOptions {
    fn default() -> Self {
        StarterOptions {
            extrapolation_rows: 8,
            substeps: 2,
        }
    }
}

impl StarterOptions {
    pub(crate) fn validate(&self) -> Result<(), OdeError> {
        if !(1..=12).contains(&self.extrapolation_rows) {
            return Err(OdeError::InvalidStarterOption {
                name: "extrapolation_rows",
                value: self.extrapolation_rows,
                reason: "must be in 1..=12",
            });
        }
        if self.substeps == 0 {
            return Err(OdeError::InvalidStarterOption {
                name: "substeps",
                value: self.substeps,
                reason: "must be at least 1",
            });
        }
        Ok(())
    }
}

/// One extrapolated step of size `big_h` from `(t, y)`; the result overwrites `y`.
///
/// Allocates its work arrays: it is meant for starting, not for the hot loop.
pub fn gragg_bulirsch_stoer_step<S: OdeSystem + ?Sized>(
    system: &mut S,
    t: f64,
    y: &mut [f64],
    big_h: f64,
    rows: usize,
) {
    let dim = y.len();
    // Aitken–Neville tableau in (H/n)^2 (HNW I, Sect. II.9), first column.
    let mut table: Vec<Vec<f64>> = Vec::with_capacity(rows);
    let mut f0 = vec![0.0; dim];
    system.derivatives(t, y, &mut f0);
    let mut z_prev = vec![0.0; dim];
    let mut z_cur = vec![0.0; dim];
    let mut f = vec![0.0; dim];
    for row in 0..rows {
        let n = 2 * (row + 1);
        let sub = big_h / n as f64;
        // Gragg: z_0 = y, z_1 = z_0 + h f(z_0), z_{m+1} = z_{m-1} + 2h f(z_m).
        z_prev.copy_from_slice(y);
        for i in 0..dim {
            z_cur[i] = y[i] + sub * f0[i];
        }
        for m in 1..n {
            system.derivatives(t + m as f64 * sub, &z_cur, &mut f);
            for i in 0..dim {
                let next = z_prev[i] + 2.0 * sub * f[i];
                z_prev[i] = z_cur[i];
                z_cur[i] = next;
            }
        }
        table.push(z_cur.clone());
    }
    extrapolate(&mut table);
    y.copy_from_slice(&table[rows - 1]);
}

/// Aitken–Neville: `table[j]` holds T_{j,1} (sub-steps 2(j+1)); on return
/// `table[rows-1]` holds T_{rows,rows}.
fn extrapolate(table: &mut [Vec<f64>]) {
    let rows = table.len();
    let steps: Vec<f64> = (0..rows).map(|j| 2.0 * (j + 1) as f64).collect();
    // Column by column, in place from the bottom: T_{j,c} uses T_{j,c-1}, T_{j-1,c-1}.
    for c in 1..rows {
        for j in (c..rows).rev() {
            let ratio = (steps[j] / steps[j - c]).powi(2) - 1.0;
            let (lower, upper) = table.split_at_mut(j);
            let prev = &lower[j - 1];
            for (cur, p) in upper[0].iter_mut().zip(prev.iter()) {
                *cur += (*cur - *p) / ratio;
            }
        }
    }
}
