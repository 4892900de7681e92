//! The cost of the rotation model: one evaluation of Hamilton's equations, and one ABM
//! PECE step (two evaluations, one orbit call) with a circular orbit. Run with
//! `cargo bench --bench rotation`; criterion reports the time per iteration, i.e.
//! ns per evaluation and ns per step.

use criterion::{black_box, criterion_group, criterion_main, BenchmarkId, Criterion};
use naff::celestial::constants::{HamiltonianCoefficients, SatelliteParameters};
use naff::celestial::ephemeris::OrbitState;
use naff::celestial::rotation::run::{initial_conditions, InitialConditionSettings};
use naff::celestial::rotation::{
    Forcing, ModelVariants, OrbitSource, RotationModel, RotationSystem,
};
use naff::ode::{Abm, AbmOptions, OdeSystem};

/// A circular orbit of Titan (I = 2 asin 5.6024e-3, fixed node, d = d0), evaluated
/// directly: two sin_cos per call.
struct Circular {
    n: f64,
    node: f64,
    inclination: f64,
    d_km: f64,
}

impl OrbitSource for Circular {
    fn name(&self) -> &str {
        "bench-circular"
    }
    #[inline]
    fn orbit(&mut self, t: f64) -> OrbitState {
        let lambda = 4.936_792_168_079_816 + self.n * t;
        let (su, cu) = (lambda - self.node).sin_cos();
        let (so, co) = self.node.sin_cos();
        let (si, ci) = self.inclination.sin_cos();
        let d = self.d_km;
        OrbitState {
            saturn_from_satellite_km: [
                -d * (co * cu - ci * so * su),
                -d * (so * cu + ci * co * su),
                -d * si * su,
            ],
            distance_km: d,
            mean_longitude_rad: lambda,
            pericentre_longitude_rad: 0.0,
            node_longitude_rad: self.node,
            inclination_rad: self.inclination,
            eccentricity: 0.0,
            mean_longitude_rate_rad_per_year: self.n,
            node_rate_rad_per_year: 0.0,
        }
    }
}

fn setup() -> (RotationModel, Circular) {
    let c = HamiltonianCoefficients::new(&SatelliteParameters::titan_2008()).unwrap();
    let orbit = Circular {
        n: c.n_rad_per_year,
        node: 3.221_498_291_239_513,
        inclination: 2.0 * (5.6024e-3f64).asin(),
        d_km: c.d0_km,
    };
    (RotationModel::new(c, ModelVariants::default()), orbit)
}

fn bench_rotation(c: &mut Criterion) {
    let (model, mut orbit) = setup();
    let t0 = -4500.0;
    let o = orbit.orbit(t0);
    let ic = initial_conditions(
        model.coefficients(),
        &o,
        &InitialConditionSettings::default(),
    );
    let y0 = model.to_vector(t0, &ic.state);
    let forcing: Forcing = model.forcing(&o);

    let mut group = c.benchmark_group("rotation");
    group.bench_function(BenchmarkId::new("vector_field", "f64"), |b| {
        b.iter(|| model.vector_field(black_box(t0), black_box(&y0), black_box(&forcing)))
    });
    group.bench_function(BenchmarkId::new("hamiltonian", "f64"), |b| {
        b.iter(|| model.hamiltonian(black_box(t0), black_box(&y0), black_box(&forcing)))
    });
    let mut system = RotationSystem::new(model, orbit);
    let mut dydt = [0.0; 6];
    group.bench_function(
        BenchmarkId::new("system_derivatives", "cached_orbit"),
        |b| {
            b.iter(|| {
                system.derivatives(black_box(t0), black_box(&y0), &mut dydt);
                black_box(dydt[0])
            })
        },
    );
    let mut abm = Abm::new(system, t0, &y0, 1.6e-4, AbmOptions::default()).unwrap();
    group.bench_function(BenchmarkId::new("abm10_pece_step", "circular"), |b| {
        b.iter(|| {
            abm.step();
            black_box(abm.state()[0])
        })
    });
    group.finish();
}

criterion_group!(benches, bench_rotation);
criterion_main!(benches);
