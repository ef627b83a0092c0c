//! The component kernels the runs are made of, one call at a time: the
//! Magic Formula (pure and combined slip), map interpolation (the engine's
//! fuel map and full-load curve), one right-hand side of each vehicle
//! model, and one torque-converter solve.
//!
//! Each benchmark sweeps 64 inputs spread over the range a UDDS run visits,
//! so that neither a cached cell nor one branch flatters it; criterion
//! reports the time per call (its throughput in elements).
//!
//! Run with `cargo bench -p phevsim --bench kernels`.

use std::hint::black_box;

use criterion::{criterion_group, criterion_main, Criterion, Throughput};
use phevsim::chassis::{StateIndex, VehicleModel, VehiclePlant, WheelCommand, STATE_DIMENSION};
use phevsim::solver::OdeSystem;
use phevsim::vehicle::{EngineDrive, Powertrain, Vehicle};

const CALLS: usize = 64;

/// `CALLS` values from `low` to `high`.
fn spread(low: f64, high: f64) -> Vec<f64> {
    (0..CALLS).map(|index| low + (high - low) * index as f64 / (CALLS - 1) as f64).collect()
}

fn magic_formula(criterion: &mut Criterion, vehicle: &Vehicle) {
    let tire = &vehicle.tire;
    let loads_n = spread(3000.0, 7000.0);
    let slips = spread(-0.05, 0.05);
    let angles_rad = spread(-0.05, 0.05);
    let mut group = criterion.benchmark_group("kernel magic formula");
    group.throughput(Throughput::Elements(CALLS as u64));
    group.bench_function("pure slip", |b| {
        b.iter(|| {
            let calls = loads_n.iter().zip(&slips);
            calls.map(|(load, slip)| tire.forces(black_box(*load), black_box(*slip), 0.0).longitudinal_n).sum::<f64>()
        })
    });
    group.bench_function("combined slip", |b| {
        b.iter(|| {
            let calls = loads_n.iter().zip(&slips).zip(&angles_rad);
            let forces =
                calls.map(|((load, slip), angle)| tire.forces(black_box(*load), black_box(*slip), black_box(*angle)));
            forces.map(|forces| forces.longitudinal_n + forces.lateral_n).sum::<f64>()
        })
    });
    group.finish();
}

/// `CALLS` values from `low` to `low + span` in a scrambled order, so that
/// successive calls read different cells.
fn scrambled(low: f64, span: f64, stride: usize) -> Vec<f64> {
    (0..CALLS).map(|index| low + span * ((index * stride) % CALLS) as f64 / CALLS as f64).collect()
}

fn engine_drive(vehicle: &Vehicle) -> &EngineDrive {
    match &vehicle.powertrain {
        Powertrain::Conventional { engine } => engine,
        _ => panic!("the stock car is conventional"),
    }
}

fn map_interpolation(criterion: &mut Criterion, vehicle: &Vehicle) {
    let engine = &engine_drive(vehicle).engine;
    let speeds_radps = spread(engine.idle_speed_radps, engine.redline_radps);
    let torques_nm = scrambled(10.0, 300.0, 37);
    let mut group = criterion.benchmark_group("kernel map interpolation");
    group.throughput(Throughput::Elements(CALLS as u64));
    group.bench_function("engine fuel map (2-D)", |b| {
        b.iter(|| {
            let calls = speeds_radps.iter().zip(&torques_nm);
            calls.map(|(speed, torque)| engine.fuel_rate_kg_per_s(black_box(*speed), black_box(*torque))).sum::<f64>()
        })
    });
    group.bench_function("engine full-load curve (1-D)", |b| {
        b.iter(|| speeds_radps.iter().map(|speed| engine.full_load_torque_nm(black_box(*speed))).sum::<f64>())
    });
    group.finish();
}

fn converter_solve(criterion: &mut Criterion, vehicle: &Vehicle) {
    let drive = engine_drive(vehicle);
    let converter = &drive.converter;
    let redline = drive.engine.redline_radps;
    // Turbine speeds from a crawl to a cruise in first, with torques from a
    // light to a heavy pull: speed ratios across the converter's table.
    let turbine_radps = spread(5.0, 300.0);
    let turbine_nm = scrambled(20.0, 400.0, 23);
    let mut group = criterion.benchmark_group("kernel torque converter");
    group.throughput(Throughput::Elements(CALLS as u64));
    group.bench_function("pump for turbine torque", |b| {
        b.iter(|| {
            let calls = turbine_radps.iter().zip(&turbine_nm);
            let solves = calls.filter_map(|(speed, torque)| {
                converter.pump_for_turbine_torque(black_box(*speed), black_box(*torque), redline)
            });
            solves.map(|(pump_radps, _)| pump_radps).sum::<f64>()
        })
    });
    group.finish();
}

fn right_hand_side(criterion: &mut Criterion, vehicle: &Vehicle) {
    let mut group = criterion.benchmark_group("kernel right-hand side");
    group.throughput(Throughput::Elements(CALLS as u64));
    let speeds_mps = spread(1.0, 30.0);
    for (name, model, steer_angle_rad) in [
        ("ERS, straight", VehicleModel::Ers, 0.0),
        ("ERS, steering", VehicleModel::Ers, 0.02),
        ("5-mass longitudinal", VehicleModel::Longitudinal, 0.0),
    ] {
        let mut plant = VehiclePlant::new(vehicle.chassis.clone(), vehicle.tire.clone(), model);
        plant.command =
            WheelCommand { steer_angle_rad, drive_torque_nm: [300.0, 300.0, 0.0, 0.0], ..WheelCommand::default() };
        // States rolling at each speed, the driven wheels 1 % ahead of the
        // road (the slips are states of the tires' relaxation); steering,
        // in a gentle turn with the tires at slip angles.
        let states: Vec<[f64; STATE_DIMENSION]> = speeds_mps
            .iter()
            .map(|speed| {
                let mut state = plant.initial_state(*speed);
                for wheel in 0..2 {
                    state[StateIndex::WHEEL_SPEED + wheel] *= 1.01;
                    state[StateIndex::SLIP_RATIO + wheel] = 0.01;
                }
                if steer_angle_rad != 0.0 {
                    state[StateIndex::YAW_RATE] = 0.02;
                    for (wheel, tan_slip_angle) in [0.015, 0.015, 0.01, 0.01].into_iter().enumerate() {
                        state[StateIndex::SLIP_ANGLE_STATE + wheel] = tan_slip_angle;
                    }
                }
                state
            })
            .collect();
        let mut rates = [0.0; STATE_DIMENSION];
        group.bench_function(name, |b| {
            b.iter(|| {
                let mut acceleration_sum = 0.0;
                for state in &states {
                    plant.derivatives(0.0, black_box(state), &mut rates);
                    acceleration_sum += rates[StateIndex::SPEED_X];
                }
                acceleration_sum
            })
        });
    }
    group.finish();
}

fn benchmarks(criterion: &mut Criterion) {
    let vehicle = Vehicle::builtin("pacifica-stock").expect("built-in");
    magic_formula(criterion, &vehicle);
    map_interpolation(criterion, &vehicle);
    converter_solve(criterion, &vehicle);
    right_hand_side(criterion, &vehicle);
}

criterion_group!(benches, benchmarks);
criterion_main!(benches);
