//! Dense output between the nodes of a coarse exact stepper, by fixed-weight Lagrange
//! interpolation (Abramowitz & Stegun 1964, eq. 25.2.2; the Newton–Cotes weights of an
//! equispaced grid, Hildebrand, *Introduction to Numerical Analysis*, 2nd ed., Sect. 3.3).
//!
//! The exact cursor (phasors, node polynomials, Kepler's equation) runs on the coarse
//! grid `t0 + m·(s·h)` with a power-of-two stride `s`, so that `s·h` and every coarse time
//! is exactly a fine grid time. Between coarse nodes m and m + 1 the fine points sit at the
//! fixed fractions j/s, so the [`NODES`] Lagrange weights on the nodes m − 13 … m + 14 are
//! computed once per fraction, and each fine step costs [`NODES`] multiply-adds per
//! component of Saturn's vector and distance. At j = 0 the node value is returned as is.
//!
//! Truncation: a component A·exp(iωt) is interpolated to within
//! `A·(ωsh)^N·max_x Π_i|x − x_i|/N!` (the Lagrange remainder, N = [`NODES`]);
//! [`stride_for`] takes the largest stride whose sum of these over the orbit's spectrum
//! is within [`TOLERANCE`]. For Titan with the full TASS1.7 and h = 1.6e-4 yr it is 4: the
//! fastest terms (|ν| ≈ 1531 rad/yr, A ≈ 1.5e-6, ω·4h ≈ 1.07 rad) set it. Measured against
//! direct evaluation in `tests/ephemeris.rs` (`interpolated_*`).

use super::precise::grid_time;
use super::{Ephemeris, EphemerisStepper, OrbitAngles, OrbitState};

/// Interpolation nodes (degree 27), centred on the interval that holds the point.
pub const NODES: usize = 28; // a multiple of 4 (see `weighted_sum`)
/// Nodes before the interval's start node, that node included.
const BEHIND: usize = NODES / 2;
/// Largest stride.
pub const MAX_STRIDE: i64 = 16;
/// Target of the interpolation error estimate, relative to the distance.
pub const TOLERANCE: f64 = 5e-14;

/// The Lagrange remainder factor max_j Π_i |x_j − x_i| / NODES! over the fractions
/// x_j = j/stride actually used: a component A·exp(iωt) is interpolated to within
/// `A·(ω·stride·|h|)^NODES` times this factor.
pub fn remainder_factor(stride: i64) -> f64 {
    let position = |i: usize| i as f64 - (BEHIND - 1) as f64;
    let factorial: f64 = (1..=NODES).map(|k| k as f64).product();
    (1..stride)
        .map(|j| {
            let x = j as f64 / stride as f64;
            (0..NODES).map(|i| (x - position(i)).abs()).product::<f64>() / factorial
        })
        .fold(0.0, f64::max)
}

/// The interpolation error estimate for a signal with the spectrum `components`
/// (amplitude relative to the distance, frequency in rad/yr) on nodes every
/// `stride·|step_years|`.
pub fn error_estimate(components: &[(f64, f64)], step_years: f64, stride: i64) -> f64 {
    let spacing = stride as f64 * step_years.abs();
    let factor = remainder_factor(stride);
    components
        .iter()
        .map(|&(a, w)| a * factor * (w * spacing).powi(NODES as i32))
        .sum()
}

/// The largest power-of-two stride (at most [`MAX_STRIDE`]) whose
/// [`error_estimate`] is within [`TOLERANCE`]; 1 means no interpolation.
pub fn stride_for(components: &[(f64, f64)], step_years: f64) -> i64 {
    let mut stride = 1;
    while stride < MAX_STRIDE && error_estimate(components, step_years, 2 * stride) <= TOLERANCE {
        stride *= 2;
    }
    stride
}

/// Lagrange weights of the nodes at −(BEHIND − 1) … BEHIND for the point x.
fn lagrange_weights(x: f64) -> [f64; NODES] {
    let position = |i: usize| i as f64 - (BEHIND - 1) as f64;
    std::array::from_fn(|i| {
        let xi = position(i);
        (0..NODES)
            .filter(|&l| l != i)
            .map(|l| (x - position(l)) / (xi - position(l)))
            .product()
    })
}

/// A stepper on the fine grid `t0 + n·h` that interpolates a coarse exact stepper
/// (see the module docs). [`EphemerisStepper::orbit_state`] evaluates the ephemeris
/// directly at the exact grid time (runs need it at the start only);
/// [`EphemerisStepper::angles`] is the coarse stepper's at nodes (samples fall on nodes
/// when their decimation is a multiple of the stride) and direct elsewhere.
pub struct InterpolatedStepper<'a> {
    ephemeris: &'a dyn Ephemeris,
    coarse: Box<dyn EphemerisStepper + 'a>,
    t0: f64,
    h: f64,
    stride: i64,
    index: i64,
    /// Fraction index j of `index = m·stride + j`.
    phase: usize,
    /// Saturn's vector (km) and distance (km) at the coarse nodes m − 13 … m + 14: a ring
    /// stored twice (slot `i` at `i` and `i + NODES`), so that the window is always the
    /// contiguous `first .. first + NODES`, oldest first, and a new node costs two writes.
    nodes: [[f64; 4]; 2 * NODES],
    /// The coarse stepper's raw angles at the same nodes, a ring with the same `first`
    /// (for samples, which fall on nodes), see [`EphemerisStepper::raw_angles`].
    node_angles: [[f64; 3]; NODES],
    /// Ring slot of the oldest node.
    first: usize,
    /// Weights per fraction j (entry 0 unused).
    weights: Vec<[f64; NODES]>,
    value: [f64; 4],
    /// Whether the weighted sums use AVX2 and FMA ([`naff::simd::use_avx2_fma`]).
    avx2_fma: bool,
}

impl<'a> InterpolatedStepper<'a> {
    /// Interpolates `coarse`, which must be an exact stepper of `ephemeris` on the grid
    /// `t0_years + m·(stride·step_years)`; `stride` must be a power of two (so the coarse
    /// times are fine grid times exactly). Positioned at n = 0.
    pub fn new(
        ephemeris: &'a dyn Ephemeris,
        coarse: Box<dyn EphemerisStepper + 'a>,
        t0_years: f64,
        step_years: f64,
        stride: i64,
    ) -> Self {
        assert!(
            stride >= 1 && (stride as u64).is_power_of_two(),
            "stride {stride} must be a power of two"
        );
        debug_assert_eq!(coarse.step_years(), stride as f64 * step_years);
        let weights = (0..stride)
            .map(|j| lagrange_weights(j as f64 / stride as f64))
            .collect();
        let mut s = InterpolatedStepper {
            ephemeris,
            coarse,
            t0: t0_years,
            h: step_years,
            stride,
            index: 0,
            phase: 0,
            nodes: [[0.0; 4]; 2 * NODES],
            node_angles: [[0.0; 3]; NODES],
            first: 0,
            weights,
            value: [0.0; 4],
            avx2_fma: naff::simd::use_avx2_fma(),
        };
        s.seek(0);
        s
    }

    /// The stride between coarse nodes, in fine steps.
    pub fn stride(&self) -> i64 {
        self.stride
    }

    fn coarse_value(&self) -> [f64; 4] {
        let v = self.coarse.saturn_from_satellite_km();
        [v[0], v[1], v[2], self.coarse.distance_km()]
    }

    #[inline]
    fn interpolate(&mut self) {
        if self.phase == 0 {
            self.value = self.nodes[self.first + BEHIND - 1];
            return;
        }
        let w = &self.weights[self.phase];
        let nodes: &[[f64; 4]; NODES] = self.nodes[self.first..self.first + NODES]
            .try_into()
            .expect("the window holds NODES nodes");
        #[cfg(target_arch = "x86_64")]
        if self.avx2_fma {
            // SAFETY: the CPU supports AVX2 and FMA (`use_avx2_fma`, asked in `new`).
            self.value = unsafe { weighted_sum_avx2_fma(w, nodes) };
            return;
        }
        self.value = weighted_sum::<false>(w, nodes);
    }
}

/// Σ_i w_i·node_i, component-wise; `FUSED` uses fused multiply-adds. Four partial sums
/// (nodes i mod 4) keep the dependency chains short: the sum is on the path to every
/// vector-field evaluation.
#[inline(always)]
fn weighted_sum<const FUSED: bool>(w: &[f64; NODES], nodes: &[[f64; 4]; NODES]) -> [f64; 4] {
    const LANES: usize = 4;
    let mut acc = [[0.0; 4]; LANES];
    for (w4, n4) in w.chunks_exact(LANES).zip(nodes.chunks_exact(LANES)) {
        for lane in 0..LANES {
            for c in 0..4 {
                acc[lane][c] = if FUSED {
                    w4[lane].mul_add(n4[lane][c], acc[lane][c])
                } else {
                    acc[lane][c] + w4[lane] * n4[lane][c]
                };
            }
        }
    }
    std::array::from_fn(|c| (acc[0][c] + acc[1][c]) + (acc[2][c] + acc[3][c]))
}

/// [`weighted_sum`] with the four components in one 256-bit register and fused
/// multiply-adds (results differ from the portable path by rounding only, ~1e-16).
///
/// # Safety
/// The CPU must support AVX2 and FMA.
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2,fma")]
unsafe fn weighted_sum_avx2_fma(w: &[f64; NODES], nodes: &[[f64; 4]; NODES]) -> [f64; 4] {
    weighted_sum::<true>(w, nodes)
}

impl EphemerisStepper for InterpolatedStepper<'_> {
    fn index(&self) -> i64 {
        self.index
    }
    fn start_years(&self) -> f64 {
        self.t0
    }
    fn step_years(&self) -> f64 {
        self.h
    }
    #[inline]
    fn saturn_from_satellite_km(&self) -> [f64; 3] {
        [self.value[0], self.value[1], self.value[2]]
    }
    #[inline]
    fn distance_km(&self) -> f64 {
        self.value[3]
    }
    #[inline]
    fn saturn_and_distance_km(&self) -> ([f64; 3], f64) {
        let v = self.value;
        ([v[0], v[1], v[2]], v[3])
    }
    fn orbit_state(&self) -> OrbitState {
        let (hi, lo) = grid_time(self.t0, self.h, self.index);
        self.ephemeris.state_split(hi, lo)
    }
    /// At a node, the coarse stepper's; between nodes, by direct evaluation.
    fn angles(&self) -> OrbitAngles {
        if self.phase == 0 {
            self.coarse
                .angles_from_raw(self.node_angles[(self.first + BEHIND - 1) % NODES])
        } else {
            (&self.orbit_state()).into()
        }
    }
    #[inline]
    fn advance(&mut self) {
        self.index += 1;
        self.phase += 1;
        if self.phase as i64 == self.stride {
            self.phase = 0;
            // The oldest slot receives the newest node.
            self.coarse.advance();
            let slot = self.first;
            let value = self.coarse_value();
            self.nodes[slot] = value;
            self.nodes[slot + NODES] = value;
            self.node_angles[slot] = self.coarse.raw_angles();
            self.first = if slot + 1 == NODES { 0 } else { slot + 1 };
        }
        self.interpolate();
    }
    fn seek(&mut self, index: i64) {
        self.index = index;
        let node = index.div_euclid(self.stride);
        self.phase = index.rem_euclid(self.stride) as usize;
        self.coarse.seek(node - (BEHIND as i64 - 1));
        self.first = 0;
        for i in 0..NODES {
            if i > 0 {
                self.coarse.advance();
            }
            let value = self.coarse_value();
            self.nodes[i] = value;
            self.nodes[i + NODES] = value;
            self.node_angles[i] = self.coarse.raw_angles();
        }
        self.interpolate();
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The weights reproduce polynomials of degree < NODES (here x³ − 2x), and the
    /// AVX2/FMA weighted sum agrees with the portable one (compared only on CPUs with
    /// AVX2 and FMA; elsewhere the test says so and checks the portable sum alone).
    #[test]
    fn weights_reproduce_low_degree_polynomials_on_both_paths() {
        let simd = naff::simd::avx2_fma_detected();
        if !simd {
            println!("note: this CPU lacks AVX2/FMA; the fused weighted sum is not compared");
        }
        let f = |x: f64| x * x * x - 2.0 * x;
        let nodes: [[f64; 4]; NODES] = std::array::from_fn(|i| {
            let x = i as f64 - (BEHIND - 1) as f64;
            [f(x), 2.0 * f(x), -f(x), 1.0]
        });
        for stride in [2, 4, 8] {
            for j in 1..stride {
                let x = j as f64 / stride as f64;
                let w = lagrange_weights(x);
                let portable = weighted_sum::<false>(&w, &nodes);
                assert!((portable[0] - f(x)).abs() < 1e-10, "{x}: {}", portable[0]);
                assert!((portable[3] - 1.0).abs() < 1e-12);
                #[cfg(target_arch = "x86_64")]
                if simd {
                    // SAFETY: the CPU supports AVX2 and FMA (checked just above).
                    let fused = unsafe { weighted_sum_avx2_fma(&w, &nodes) };
                    for c in 0..4 {
                        assert!((fused[c] - portable[c]).abs() < 1e-12, "{c}");
                    }
                }
            }
        }
        assert_eq!(stride_for(&[(1.0, 1e4)], 1.6e-4), 1);
    }
}
