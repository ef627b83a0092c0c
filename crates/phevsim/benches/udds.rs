//! One benchmark for each run mode on UDDS (1369 s) with the stock
//! Pacifica: the backward quasi-static run, and the forward run with the
//! PID driver, driveline, brakes and ABS on the 5-mass longitudinal model
//! and on the ERS model (adaptive Dormand–Prince 5(4) at its defaults, outputs every 1 s).
//!
//! Run with `cargo bench -p phevsim --bench udds`. The real-time factor is
//! 1369 s over the time per iteration.

use criterion::{criterion_group, criterion_main, Criterion};
use phevsim::chassis::VehicleModel;
use phevsim::config::scenario::SolverSpec;
use phevsim::config::vehicle::VehicleSpec;
use phevsim::cycle;
use phevsim::sim::{run_forward_cycle, run_quasi_static, DynamicOptions};

fn benchmarks(c: &mut Criterion) {
    let vehicle = VehicleSpec::builtin("pacifica-stock").expect("built-in").expect("valid");
    let udds = cycle::builtin("udds").expect("built-in").expect("valid");
    c.bench_function("UDDS backward quasi-static", |b| {
        b.iter(|| run_quasi_static(&vehicle, &udds).expect("runs").fuel_kg)
    });
    let options = DynamicOptions {
        method: SolverSpec::default().method(),
        duration_s: udds.duration_s(),
        control_period_s: vehicle.control.control_period_s,
        output_interval_s: 1.0,
    };
    let mut group = c.benchmark_group("UDDS forward");
    group.sample_size(10);
    for (name, model) in [("longitudinal", VehicleModel::Longitudinal), ("ERS", VehicleModel::Ers)] {
        group.bench_function(name, |b| {
            b.iter(|| run_forward_cycle(&vehicle, &udds, model, &options).expect("runs").fuel_kg)
        });
    }
    group.finish();
}

criterion_group!(benches, benchmarks);
criterion_main!(benches);
