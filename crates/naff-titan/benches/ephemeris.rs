//! ns per step of the ephemeris cursors (`advance` + reading Saturn's vector) and of
//! direct evaluation, for `compact` and (when `../shared/data/tass17` exists) `tass`.
//!
//! `cargo bench --bench ephemeris`

use std::hint::black_box;
use std::path::PathBuf;

use criterion::{criterion_group, criterion_main, BenchmarkId, Criterion};
use naff_titan::ephemeris::tass::TassTheory;
use naff_titan::ephemeris::{compact, CircularEphemeris, Ephemeris};

const STEP_YEARS: f64 = 1.6e-4;
const START_YEARS: f64 = -4500.0;

fn ephemerides() -> Vec<Box<dyn Ephemeris>> {
    let mut v: Vec<Box<dyn Ephemeris>> = vec![
        Box::new(compact::compact()),
        Box::new(CircularEphemeris::default()),
    ];
    let dir = PathBuf::from(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../../shared/data/tass17"
    ));
    match TassTheory::load(&dir).and_then(|t| t.titan()) {
        Ok(t) => v.push(Box::new(t)),
        Err(e) => eprintln!("note: tass skipped ({e})"),
    }
    v
}

fn bench_stepper(c: &mut Criterion) {
    let mut group = c.benchmark_group("ephemeris_step");
    for eph in ephemerides() {
        let mut stepper = eph.stepper(START_YEARS, STEP_YEARS).unwrap();
        group.bench_function(BenchmarkId::new("stepper", eph.name()), |b| {
            b.iter(|| {
                stepper.advance();
                black_box(stepper.saturn_from_satellite_km());
                black_box(stepper.distance_km())
            })
        });
        let mut n = 0i64;
        group.bench_function(BenchmarkId::new("direct", eph.name()), |b| {
            b.iter(|| {
                n += 1;
                black_box(eph.state(START_YEARS + n as f64 * STEP_YEARS))
            })
        });
        let mut s2 = eph.stepper(START_YEARS, STEP_YEARS).unwrap();
        group.bench_function(BenchmarkId::new("orbit_state", eph.name()), |b| {
            b.iter(|| {
                s2.advance();
                black_box(s2.orbit_state())
            })
        });
    }
    group.finish();
}

criterion_group!(benches, bench_stepper);
criterion_main!(benches);
