//! The long-period terms' phasors at consecutive node centres, rotated from one node to
//! the next and recomputed exactly at intervals.

use num_complex::Complex64;

use super::taylor::ZERO;
use crate::ephemeris::precise::{grid_time, reduced_angle};
use crate::ephemeris::series::SeriesTerm;

/// The phasors A·exp(i(φ + ν t_c)) of a list of terms at the node centre t_c. Consecutive
/// centres are K steps apart, so the next node's phasors are these times exp(iνKh), one
/// complex multiplication per term instead of an exact angle reduction and a sine and a
/// cosine; every [`CentrePhasors::EXACT_EVERY`] nodes, and after any other move, they are
/// recomputed exactly (the rotations' rounding, ~1e-16 rad each, stays below 2e-15 rad).
pub(super) struct CentrePhasors {
    /// (amplitude, phase, frequency) of each term.
    terms: Vec<(f64, f64, f64)>,
    values: Vec<Complex64>,
    /// exp(iνKh) of each term.
    rotations: Vec<Complex64>,
    /// The grid index of the centre of `values`.
    centre: Option<i64>,
    node_steps: i64,
    t0: f64,
    h: f64,
    rotated: u32,
}

impl CentrePhasors {
    pub(super) const EXACT_EVERY: u32 = 16;

    pub(super) fn new<'t>(
        terms: impl Iterator<Item = &'t SeriesTerm>,
        t0_years: f64,
        step_years: f64,
        node_steps: i64,
    ) -> Self {
        let terms: Vec<(f64, f64, f64)> = terms
            .map(|t| (t.amplitude, t.phase_rad, t.frequency_rad_per_year))
            .collect();
        // K·h is exact (K is a power of two).
        let span = node_steps as f64 * step_years;
        let rotations = terms
            .iter()
            .map(|&(_, _, nu)| Complex64::from_polar(1.0, reduced_angle(0.0, nu, span, 0.0)))
            .collect();
        CentrePhasors {
            values: vec![ZERO; terms.len()],
            terms,
            rotations,
            centre: None,
            node_steps,
            t0: t0_years,
            h: step_years,
            rotated: 0,
        }
    }

    /// The phasors at grid index `centre` (time `t_hi + t_lo`).
    pub(super) fn at(&mut self, centre: i64, (t_hi, t_lo): (f64, f64)) -> &[Complex64] {
        debug_assert_eq!((t_hi, t_lo), grid_time(self.t0, self.h, centre));
        let next = self.centre.is_some_and(|c| c + self.node_steps == centre);
        if next && self.rotated + 1 < Self::EXACT_EVERY {
            for (v, r) in self.values.iter_mut().zip(&self.rotations) {
                *v *= r;
            }
            self.rotated += 1;
        } else if self.centre != Some(centre) {
            for (v, &(a, phase, nu)) in self.values.iter_mut().zip(&self.terms) {
                *v = Complex64::from_polar(a, reduced_angle(phase, nu, t_hi, t_lo));
            }
            self.rotated = 0;
        }
        self.centre = Some(centre);
        &self.values
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Node after node, the rotated centre phasors stay within 2e-15 (relative) of the
    /// exact ones, and a jump or the periodic re-anchoring gives the exact ones.
    #[test]
    fn centre_phasors_follow_the_exact_ones() {
        let terms = [
            SeriesTerm::plain(5.6e-3, 3.2, 0.0),
            SeriesTerm::plain(2.8e-3, 6.2, -0.0089),
            SeriesTerm::plain(1.2e-5, 1.28, 364.085),
            SeriesTerm::plain(1.5e-6, 0.4, 1530.94),
        ];
        let (t0, h, k) = (-4500.0, 6.4e-4, 512);
        let mut cp = CentrePhasors::new(terms.iter(), t0, h, k);
        let exact = |centre: i64| -> Vec<Complex64> {
            let (hi, lo) = grid_time(t0, h, centre);
            terms
                .iter()
                .map(|t| {
                    let theta = reduced_angle(t.phase_rad, t.frequency_rad_per_year, hi, lo);
                    Complex64::from_polar(t.amplitude, theta)
                })
                .collect()
        };
        let mut worst: f64 = 0.0;
        for node in 0..40 {
            let centre = 256 + node * k;
            let got = cp.at(centre, grid_time(t0, h, centre)).to_vec();
            for (g, (e, t)) in got.iter().zip(exact(centre).iter().zip(&terms)) {
                worst = worst.max((g - e).norm() / t.amplitude);
            }
            if node % CentrePhasors::EXACT_EVERY as i64 == 0 {
                assert_eq!(got, exact(centre), "node {node} is exact");
            }
        }
        assert!(worst < 2e-15, "{worst:e}");
        assert!(worst > 0.0, "some nodes were rotated");
        let jump = 256 + 1000 * k;
        assert_eq!(cp.at(jump, grid_time(t0, h, jump)), &exact(jump)[..]);
    }
}
