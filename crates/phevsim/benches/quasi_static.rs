//! The backward quasi-static run of the stock Pacifica over UDDS (1369 s):
//! the fast path for fuel economy and design sweeps.
//!
//! Run with `cargo bench -p phevsim --bench quasi_static`.

use criterion::{criterion_group, criterion_main, Criterion};
use phevsim::config::vehicle::VehicleSpec;
use phevsim::cycle;
use phevsim::sim::run_quasi_static;

fn benchmarks(c: &mut Criterion) {
    let vehicle = VehicleSpec::builtin("pacifica-stock").expect("built-in").expect("valid");
    let udds = cycle::builtin("udds").expect("built-in").expect("valid");
    c.bench_function("quasi-static UDDS, pacifica-stock", |b| {
        b.iter(|| run_quasi_static(&vehicle, &udds).expect("runs").fuel_kg)
    });
}

criterion_group!(benches, benchmarks);
criterion_main!(benches);
