//! Planning the ISO 3888-1 path: the least-jerk quadratic programme and the
//! least-peak-curvature linear programme, each solved once per lane-change
//! run before the simulation.
//!
//! Run with `cargo bench -p phevsim --bench lane_change`.

use criterion::{criterion_group, criterion_main, Criterion};
use phevsim::control::course::{BodyOutline, DoubleLaneChange};
use phevsim::control::path_planner::{min_peak_curvature_per_m, plan_path, PlanGrid};

const OUTLINE: BodyOutline = BodyOutline { front_m: 2.28, rear_m: 2.77, half_width_m: 1.007 };
const GRID: PlanGrid = PlanGrid { start_m: -30.0, end_m: 140.0, step_m: 0.5 };

fn benchmarks(c: &mut Criterion) {
    let course = DoubleLaneChange::iso_3888_1(2.014);
    c.bench_function("plan_path least jerk, 0.5 m grid", |b| {
        b.iter(|| plan_path(&course, &OUTLINE, 0.1, GRID).expect("feasible"))
    });
    c.bench_function("least peak curvature LP, 0.5 m grid", |b| {
        b.iter(|| min_peak_curvature_per_m(&course, &OUTLINE, 0.1, GRID).expect("feasible"))
    });
}

criterion_group!(benches, benchmarks);
criterion_main!(benches);
