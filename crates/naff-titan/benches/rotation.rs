//! The cost of the rotation model: one evaluation of Hamilton's equations (direct, and
//! through the system's fast path), and one ABM-10 PECE step (two evaluations, one
//! ephemeris stepper advance) on the `circular`, `compact` and (when
//! `../shared/data/tass17` exists) `tass` orbits, through the portable `Abm::step` and
//! through the run's hot loop `run::step_n` (1024 steps per iteration; criterion's
//! throughput line gives steps per second). Run with `cargo bench --bench rotation`.

use criterion::{black_box, criterion_group, criterion_main, BenchmarkId, Criterion, Throughput};
use naff_titan::constants::{HamiltonianCoefficients, SatelliteParameters};
use naff_titan::ephemeris::tass::TassTheory;
use naff_titan::ephemeris::{compact, CircularEphemeris, Ephemeris};
use naff_titan::ode::{Abm, AbmOptions, OdeSystem};
use naff_titan::rotation::run::{initial_conditions, step_n, InitialConditionSettings};
use naff_titan::rotation::{
    DirectOrbit, GridOrbit, ModelVariants, OrbitSource, RotationModel, RotationSystem,
};

const T0_YEARS: f64 = -4500.0;
const STEP_YEARS: f64 = 1.6e-4;
/// Steps per iteration of the `run_step_n` benches (criterion's time / this = ns per step).
const STEPS_PER_ITERATION: u64 = 1024;

fn bench_rotation(c: &mut Criterion) {
    let coefficients = HamiltonianCoefficients::new(&SatelliteParameters::titan_2008()).unwrap();
    let model = RotationModel::new(coefficients, ModelVariants::default());
    let circular = CircularEphemeris {
        radius_km: coefficients.d0_km,
        ..Default::default()
    };
    let orbit = circular.state(T0_YEARS);
    let ic = initial_conditions(&coefficients, &orbit, &InitialConditionSettings::default());
    let y0 = model.to_vector(T0_YEARS, &ic.state);
    let forcing = model.forcing(&orbit);

    let mut group = c.benchmark_group("rotation");
    group.bench_function(BenchmarkId::new("vector_field", "direct"), |b| {
        b.iter(|| model.vector_field(black_box(T0_YEARS), black_box(&y0), black_box(&forcing)))
    });
    group.bench_function(BenchmarkId::new("hamiltonian", "direct"), |b| {
        b.iter(|| model.hamiltonian(black_box(T0_YEARS), black_box(&y0), black_box(&forcing)))
    });
    let mut system = RotationSystem::new(model, DirectOrbit::new(&circular));
    let mut dydt = [0.0; 6];
    group.bench_function(BenchmarkId::new("system_derivatives", "same_time"), |b| {
        b.iter(|| {
            system.derivatives(black_box(T0_YEARS), black_box(&y0), &mut dydt);
            black_box(dydt[0])
        })
    });

    let mut ephemerides: Vec<Box<dyn Ephemeris>> =
        vec![Box::new(circular), Box::new(compact::compact())];
    let tass_dir = concat!(env!("CARGO_MANIFEST_DIR"), "/../../../shared/data/tass17");
    if let Ok(theory) = TassTheory::load(tass_dir) {
        ephemerides.push(Box::new(theory.titan().unwrap()));
    }
    for eph in &ephemerides {
        let source = GridOrbit::new(eph.as_ref(), T0_YEARS, STEP_YEARS).unwrap();
        let name = source.name().to_owned();
        let system = RotationSystem::new(model, source);
        let mut abm = Abm::new(system, T0_YEARS, &y0, STEP_YEARS, AbmOptions::default()).unwrap();
        group.bench_function(BenchmarkId::new("abm10_pece_step_portable", &name), |b| {
            b.iter(|| {
                abm.step();
                black_box(abm.state()[0])
            })
        });
        // The run's hot loop (AVX2/FMA copy where the CPU has them), per step.
        group.throughput(Throughput::Elements(STEPS_PER_ITERATION));
        group.bench_function(BenchmarkId::new("run_step_n", &name), |b| {
            b.iter(|| {
                step_n(&mut abm, STEPS_PER_ITERATION);
                black_box(abm.state()[0])
            })
        });
        group.throughput(Throughput::Elements(1));
    }
    group.finish();
}

criterion_group!(benches, bench_rotation);
criterion_main!(benches);
