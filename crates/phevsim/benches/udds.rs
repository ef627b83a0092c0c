//! One benchmark for each run mode on UDDS (1369 s): the backward
//! quasi-static run of the stock Pacifica and of the PHEV in EV and in
//! blend mode (its built-in mode, under every hybrid controller), the
//! stock car and blend mode also as a sweep runs them (totals alone), and
//! the forward run with the PID driver, powertrain, brakes and ABS on the
//! 5-mass longitudinal model and on the ERS model (adaptive Dormand–Prince
//! 5(4) at its defaults, and fixed-step RK4 at the 10 ms control period;
//! outputs every 1 s).
//!
//! Run with `cargo bench -p phevsim --bench udds`. The real-time factor is
//! 1369 s over the time per iteration.

use criterion::{criterion_group, criterion_main, Criterion};
use phevsim::chassis::VehicleModel;
use phevsim::config::scenario::SolverSpec;
use phevsim::cycle;
use phevsim::sim::{run_backward, run_backward_recording, run_forward_cycle, DynamicOptions, Recording};
use phevsim::vehicle::Vehicle;

fn benchmarks(c: &mut Criterion) {
    let stock = Vehicle::builtin("pacifica-stock").expect("built-in");
    let blend = Vehicle::builtin("pacifica-phev").expect("built-in");
    let phev = blend.in_ev_mode();
    let udds = cycle::builtin("udds").expect("built-in").expect("valid");
    c.bench_function("UDDS backward quasi-static", |b| {
        b.iter(|| run_backward(&stock, &udds, None).expect("runs").fuel_kg)
    });
    // What one Python `phevsim.run` does natively: build the vehicle, run,
    // and report the metrics (docs/PERFORMANCE.md compares the two).
    let phev_spec = phevsim::config::vehicle::VehicleSpec::builtin("pacifica-phev")
        .expect("built-in")
        .expect("valid")
        .with_hybrid_mode(phevsim::config::vehicle::HybridMode::Ev);
    c.bench_function("UDDS drive (spec to metrics), PHEV in EV mode", |b| {
        b.iter(|| {
            phevsim::study::drive(&phev_spec, &udds, phevsim::study::RunMode::Backward, None)
                .expect("runs")
                .metrics
                .len()
        })
    });
    c.bench_function("UDDS backward quasi-static, PHEV in EV mode", |b| {
        b.iter(|| run_backward(&phev, &udds, None).expect("runs").distance_m)
    });
    c.bench_function("UDDS backward quasi-static, PHEV in blend mode", |b| {
        b.iter(|| run_backward(&blend, &udds, None).expect("runs").fuel_kg)
    });
    // As a sweep runs them: the totals alone, no time series.
    for (name, vehicle) in [("stock", &stock), ("PHEV in blend mode", &blend)] {
        c.bench_function(&format!("UDDS backward quasi-static, totals only, {name}"), |b| {
            b.iter(|| run_backward_recording(vehicle, &udds, None, Recording::TotalsOnly).expect("runs").fuel_kg)
        });
    }
    let options = DynamicOptions {
        method: SolverSpec::default().method(),
        duration_s: udds.duration_s(),
        control_period_s: stock.control_period_s,
        output_interval_s: 1.0,
        max_steps: phevsim::solver::DEFAULT_MAX_STEPS,
        progress: None,
    };
    let mut group = c.benchmark_group("UDDS forward");
    group.sample_size(10);
    for (name, model) in [("longitudinal", VehicleModel::Longitudinal), ("ERS", VehicleModel::Ers)] {
        group.bench_function(name, |b| {
            b.iter(|| run_forward_cycle(&stock, &udds, model, &options, None).expect("runs").fuel_kg)
        });
    }
    group.bench_function("ERS, PHEV in EV mode", |b| {
        b.iter(|| run_forward_cycle(&phev, &udds, VehicleModel::Ers, &options, None).expect("runs").fuel_kg)
    });
    group.bench_function("ERS, PHEV in blend mode", |b| {
        b.iter(|| run_forward_cycle(&blend, &udds, VehicleModel::Ers, &options, None).expect("runs").fuel_kg)
    });
    // The fixed-step mode: classical Runge–Kutta at the 10 ms control period.
    let fixed = DynamicOptions { method: phevsim::solver::Method::RungeKutta4 { step_s: 0.01 }, ..options.clone() };
    group.bench_function("ERS, RK4 10 ms", |b| {
        b.iter(|| run_forward_cycle(&stock, &udds, VehicleModel::Ers, &fixed, None).expect("runs").fuel_kg)
    });
    group.bench_function("ERS, RK4 10 ms, PHEV in blend mode", |b| {
        b.iter(|| run_forward_cycle(&blend, &udds, VehicleModel::Ers, &fixed, None).expect("runs").fuel_kg)
    });
    group.finish();
}

criterion_group!(benches, benchmarks);
criterion_main!(benches);
