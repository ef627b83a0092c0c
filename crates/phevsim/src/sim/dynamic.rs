//! The forward dynamic run: the sampled-data loop over the vehicle plant,
//! recording into preallocated history columns.

use crate::chassis::{StateIndex as S, VehiclePlant, WheelCommand, STATE_DIMENSION};
use crate::error::Result;
use crate::results::History;
use crate::solver::{run_sampled, Integrator, Method, SolverStatistics};

/// The recorded signals, in column order.
pub const SIGNALS: [&str; 41] = [
    "time_s",
    "position_x_m",
    "position_y_m",
    "heading_rad",
    "speed_x_mps",
    "speed_y_mps",
    "yaw_rate_radps",
    "roll_rad",
    "roll_rate_radps",
    "acceleration_x_mps2",
    "acceleration_y_mps2",
    "steer_angle_rad",
    "front_left_wheel_speed_radps",
    "front_right_wheel_speed_radps",
    "rear_left_wheel_speed_radps",
    "rear_right_wheel_speed_radps",
    "front_left_slip_ratio",
    "front_right_slip_ratio",
    "rear_left_slip_ratio",
    "rear_right_slip_ratio",
    "front_left_slip_angle_rad",
    "front_right_slip_angle_rad",
    "rear_left_slip_angle_rad",
    "rear_right_slip_angle_rad",
    "front_left_load_n",
    "front_right_load_n",
    "rear_left_load_n",
    "rear_right_load_n",
    "front_left_longitudinal_force_n",
    "front_right_longitudinal_force_n",
    "rear_left_longitudinal_force_n",
    "rear_right_longitudinal_force_n",
    "front_left_lateral_force_n",
    "front_right_lateral_force_n",
    "rear_left_lateral_force_n",
    "rear_right_lateral_force_n",
    "front_drive_torque_nm",
    "brake_torque_front_left_nm",
    "tire_slip_energy_j",
    "dissipated_energy_j",
    "mechanical_energy_j",
];

/// How to run.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DynamicOptions {
    pub method: Method,
    pub duration_s: f64,
    pub control_period_s: f64,
    pub output_interval_s: f64,
}

/// What a run leaves.
#[derive(Debug, Clone)]
pub struct DynamicRun {
    pub history: History,
    pub final_state: [f64; STATE_DIMENSION],
    pub statistics: SolverStatistics,
}

fn record(history: &mut History, plant: &VehiclePlant, time_s: f64, state: &[f64]) {
    // The outputs cost a full evaluation: skip it for ticks between rows.
    if !history.is_due(time_s) {
        return;
    }
    let mut rates = [0.0; STATE_DIMENSION];
    let evaluation = plant.evaluate(state, &mut rates);
    let command = &plant.command;
    let mut values = [0.0; SIGNALS.len() - 1];
    let head = [
        state[S::POSITION_X],
        state[S::POSITION_Y],
        state[S::HEADING],
        state[S::SPEED_X],
        state[S::SPEED_Y],
        state[S::YAW_RATE],
        state[S::ROLL],
        state[S::ROLL_RATE],
        evaluation.acceleration_x_mps2,
        evaluation.acceleration_y_mps2,
        command.steer_angle_rad,
    ];
    values[..11].copy_from_slice(&head);
    values[11..15].copy_from_slice(&state[S::WHEEL_SPEED..S::WHEEL_SPEED + 4]);
    values[15..19].copy_from_slice(&state[S::SLIP_RATIO..S::SLIP_RATIO + 4]);
    values[19..23].copy_from_slice(&evaluation.slip_angle_rad);
    values[23..27].copy_from_slice(&evaluation.load_n);
    values[27..31].copy_from_slice(&evaluation.longitudinal_force_n);
    values[31..35].copy_from_slice(&evaluation.lateral_force_n);
    values[35] = command.drive_torque_nm[0] + command.drive_torque_nm[1];
    values[36] = command.brake_torque_nm[0];
    values[37] = state[S::TIRE_SLIP_ENERGY];
    values[38] = plant.dissipated_energy_j(state);
    values[39] = plant.mechanical_energy_j(state);
    history.record(time_s, &values);
}

/// Runs `plant` from `initial_state` for the options' duration. At each
/// tick `driver(time, state, plant)` returns the commands to hold; it may
/// also set the plant's road inputs for the tick (its grade).
pub fn run_dynamic(
    plant: &mut VehiclePlant,
    initial_state: [f64; STATE_DIMENSION],
    options: &DynamicOptions,
    mut driver: impl FnMut(f64, &[f64], &mut VehiclePlant) -> WheelCommand,
) -> Result<DynamicRun> {
    let mut integrator = Integrator::new(options.method, STATE_DIMENSION)?;
    let mut history = History::new(&SIGNALS, options.duration_s, options.output_interval_s)?;
    let mut state = initial_state;
    run_sampled(
        plant,
        &mut integrator,
        &mut state,
        0.0,
        options.duration_s,
        options.control_period_s,
        |time, state, plant| {
            plant.command = driver(time, state, plant);
            record(&mut history, plant, time, state);
            Ok(())
        },
    )?;
    Ok(DynamicRun { history, final_state: state, statistics: integrator.statistics() })
}
