//! The ERS model over 1369 s (the length of UDDS) under prescribed wheel
//! torques and a sinusoidal steer, in each solver mode, with the
//! `ode_solvers` crate's Dopri5 on the same right-hand side for comparison.
//! Also the quasi-static UDDS cycle statistics.
//!
//! Run with `cargo bench -p phevsim --bench ers`. The real-time factor is
//! 1369 s divided by the time per iteration.

use criterion::{criterion_group, criterion_main, Criterion};
use phevsim::chassis::{VehicleModel, VehiclePlant, WheelCommand, STATE_DIMENSION};
use phevsim::config::vehicle::VehicleSpec;
use phevsim::cycle;
use phevsim::solver::{Integrator, Method, OdeSystem};
use phevsim::vehicle::build;

const DURATION_S: f64 = 1369.0;
const PERIOD_S: f64 = 0.01;
const SPEED_MPS: f64 = 20.0;

fn plant() -> VehiclePlant {
    let spec = VehicleSpec::builtin("pacifica-stock").expect("built-in").expect("valid");
    let tire = build::tire(&spec).expect("valid tire");
    VehiclePlant::new(build::chassis(&spec), tire, VehicleModel::Ers)
}

/// Road load at 20 m/s shared by the front wheels, with a 0.02 rad, 0.2 Hz
/// sinusoidal steer.
fn command(time_s: f64) -> WheelCommand {
    let front_nm = 0.5 * 0.432 * (0.5 * 1.23 * 1.008 * SPEED_MPS * SPEED_MPS + 0.009 * 2299.0 * 9.81);
    WheelCommand {
        steer_angle_rad: 0.02 * (2.0 * std::f64::consts::PI * 0.2 * time_s).sin(),
        drive_torque_nm: [front_nm, front_nm, 0.0, 0.0],
        brake_torque_nm: [0.0; 4],
        driveline_inertia_kgm2: [0.0; 4],
    }
}

fn run_phevsim(method: Method) -> f64 {
    let mut plant = plant();
    let mut state = plant.initial_state(SPEED_MPS);
    let mut integrator = Integrator::new(method, STATE_DIMENSION).expect("valid method");
    let ticks = (DURATION_S / PERIOD_S) as u32;
    for tick in 0..ticks {
        let time = f64::from(tick) * PERIOD_S;
        plant.command = command(time);
        integrator.advance(&plant, time, time + PERIOD_S, &mut state).expect("integrates");
    }
    state[3]
}

type Vector = ode_solvers::SVector<f64, STATE_DIMENSION>;

struct Crate<'a>(&'a VehiclePlant);

impl ode_solvers::System<f64, Vector> for Crate<'_> {
    fn system(&self, time_s: f64, state: &Vector, rates: &mut Vector) {
        self.0.derivatives(time_s, state.as_slice(), rates.as_mut_slice());
    }
}

fn run_ode_solvers() -> f64 {
    let mut plant = plant();
    let mut state = Vector::from_column_slice(&plant.initial_state(SPEED_MPS));
    let ticks = (DURATION_S / PERIOD_S) as u32;
    for tick in 0..ticks {
        let time = f64::from(tick) * PERIOD_S;
        plant.command = command(time);
        let mut stepper = ode_solvers::Dopri5::new(Crate(&plant), time, time + PERIOD_S, PERIOD_S, state, 1e-3, 1e-6);
        stepper.integrate().expect("integrates");
        state = *stepper.y_out().last().expect("an output");
    }
    state[3]
}

fn benchmarks(criterion: &mut Criterion) {
    let mut group = criterion.benchmark_group("ers_1369s_sine_steer");
    group.sample_size(10);
    group.bench_function("phevsim_dormand_prince45_ode45_tolerances", |b| {
        b.iter(|| run_phevsim(Method::default()));
    });
    group.bench_function("phevsim_runge_kutta4_5ms", |b| b.iter(|| run_phevsim(Method::RungeKutta4 { step_s: 0.005 })));
    group.bench_function("phevsim_runge_kutta4_10ms", |b| b.iter(|| run_phevsim(Method::RungeKutta4 { step_s: 0.01 })));
    group.bench_function("ode_solvers_dopri5_ode45_tolerances", |b| b.iter(run_ode_solvers));
    group.finish();
    let spec = VehicleSpec::builtin("pacifica-stock").expect("built-in").expect("valid");
    let udds = cycle::builtin("udds").expect("built-in").expect("valid");
    criterion.bench_function("udds_cycle_statistics", |b| {
        b.iter(|| cycle::statistics(&udds, &build::road_load(&spec)));
    });
}

criterion_group!(benches, benchmarks);
criterion_main!(benches);
