//! The forward dynamic run: the sampled-data loop over the vehicle plant,
//! recording typed rows into storage sized before the run.

use std::sync::Arc;

use crate::chassis::{StateIndex as S, VehiclePlant, WheelCommand, STATE_DIMENSION};
use crate::error::Result;
use crate::results::Recorder;
use crate::solver::{run_sampled, Integrator, Method, RunProgress, SolverStatistics};

crate::record! {
    /// The plant's recorded signals: body motion in the earth frame (x, y,
    /// heading) and the body frame (speeds, rates, accelerations), each
    /// corner's spin, slip, load and tire forces (FL, FR, RL, RR), and the
    /// energy bookkeeping.
    pub struct ChassisRecord {
        pub position_x_m: f64,
        pub position_y_m: f64,
        pub heading_rad: f64,
        pub speed_x_mps: f64,
        pub speed_y_mps: f64,
        pub yaw_rate_radps: f64,
        pub roll_rad: f64,
        pub roll_rate_radps: f64,
        pub acceleration_x_mps2: f64,
        pub acceleration_y_mps2: f64,
        pub steer_angle_rad: f64,
        pub front_left_wheel_speed_radps: f64,
        pub front_right_wheel_speed_radps: f64,
        pub rear_left_wheel_speed_radps: f64,
        pub rear_right_wheel_speed_radps: f64,
        pub front_left_slip_ratio: f64,
        pub front_right_slip_ratio: f64,
        pub rear_left_slip_ratio: f64,
        pub rear_right_slip_ratio: f64,
        pub front_left_slip_angle_rad: f64,
        pub front_right_slip_angle_rad: f64,
        pub rear_left_slip_angle_rad: f64,
        pub rear_right_slip_angle_rad: f64,
        pub front_left_load_n: f64,
        pub front_right_load_n: f64,
        pub rear_left_load_n: f64,
        pub rear_right_load_n: f64,
        pub front_left_longitudinal_force_n: f64,
        pub front_right_longitudinal_force_n: f64,
        pub rear_left_longitudinal_force_n: f64,
        pub rear_right_longitudinal_force_n: f64,
        pub front_left_lateral_force_n: f64,
        pub front_right_lateral_force_n: f64,
        pub rear_left_lateral_force_n: f64,
        pub rear_right_lateral_force_n: f64,
        /// Drive torque on the two front wheels together.
        pub front_drive_torque_nm: f64,
        pub brake_torque_front_left_nm: f64,
        pub tire_slip_energy_j: f64,
        pub dissipated_energy_j: f64,
        pub mechanical_energy_j: f64,
    }
}

impl ChassisRecord {
    /// The four slip ratios, FL, FR, RL, RR.
    pub fn slip_ratios(&self) -> [f64; 4] {
        [self.front_left_slip_ratio, self.front_right_slip_ratio, self.rear_left_slip_ratio, self.rear_right_slip_ratio]
    }
}

/// How to run.
#[derive(Debug, Clone)]
pub struct DynamicOptions {
    pub method: Method,
    pub duration_s: f64,
    pub control_period_s: f64,
    pub output_interval_s: f64,
    /// The run ends with an error after this many integrator steps.
    pub max_steps: u64,
    /// Where the run reports its simulated time, if anyone watches.
    pub progress: Option<Arc<RunProgress>>,
}

/// What a run leaves.
#[derive(Debug, Clone)]
pub struct DynamicRun {
    pub history: Recorder<ChassisRecord>,
    pub final_state: [f64; STATE_DIMENSION],
    pub statistics: SolverStatistics,
}

fn record(records: &mut Recorder<ChassisRecord>, plant: &VehiclePlant, time_s: f64, state: &[f64]) {
    // The outputs cost a full evaluation: skip it for ticks between rows.
    if !records.is_due(time_s) {
        return;
    }
    let mut rates = [0.0; STATE_DIMENSION];
    let evaluation = plant.evaluate(state, &mut rates);
    let command = &plant.command;
    let row = ChassisRecord {
        position_x_m: state[S::POSITION_X],
        position_y_m: state[S::POSITION_Y],
        heading_rad: state[S::HEADING],
        speed_x_mps: state[S::SPEED_X],
        speed_y_mps: state[S::SPEED_Y],
        yaw_rate_radps: state[S::YAW_RATE],
        roll_rad: state[S::ROLL],
        roll_rate_radps: state[S::ROLL_RATE],
        acceleration_x_mps2: evaluation.acceleration_x_mps2,
        acceleration_y_mps2: evaluation.acceleration_y_mps2,
        steer_angle_rad: command.steer_angle_rad,
        front_left_wheel_speed_radps: state[S::WHEEL_SPEED],
        front_right_wheel_speed_radps: state[S::WHEEL_SPEED + 1],
        rear_left_wheel_speed_radps: state[S::WHEEL_SPEED + 2],
        rear_right_wheel_speed_radps: state[S::WHEEL_SPEED + 3],
        front_left_slip_ratio: state[S::SLIP_RATIO],
        front_right_slip_ratio: state[S::SLIP_RATIO + 1],
        rear_left_slip_ratio: state[S::SLIP_RATIO + 2],
        rear_right_slip_ratio: state[S::SLIP_RATIO + 3],
        front_left_slip_angle_rad: evaluation.slip_angle_rad[0],
        front_right_slip_angle_rad: evaluation.slip_angle_rad[1],
        rear_left_slip_angle_rad: evaluation.slip_angle_rad[2],
        rear_right_slip_angle_rad: evaluation.slip_angle_rad[3],
        front_left_load_n: evaluation.load_n[0],
        front_right_load_n: evaluation.load_n[1],
        rear_left_load_n: evaluation.load_n[2],
        rear_right_load_n: evaluation.load_n[3],
        front_left_longitudinal_force_n: evaluation.longitudinal_force_n[0],
        front_right_longitudinal_force_n: evaluation.longitudinal_force_n[1],
        rear_left_longitudinal_force_n: evaluation.longitudinal_force_n[2],
        rear_right_longitudinal_force_n: evaluation.longitudinal_force_n[3],
        front_left_lateral_force_n: evaluation.lateral_force_n[0],
        front_right_lateral_force_n: evaluation.lateral_force_n[1],
        rear_left_lateral_force_n: evaluation.lateral_force_n[2],
        rear_right_lateral_force_n: evaluation.lateral_force_n[3],
        front_drive_torque_nm: command.drive_torque_nm[0] + command.drive_torque_nm[1],
        brake_torque_front_left_nm: command.brake_torque_nm[0],
        tire_slip_energy_j: state[S::TIRE_SLIP_ENERGY],
        dissipated_energy_j: plant.dissipated_energy_j(state),
        mechanical_energy_j: plant.mechanical_energy_j(state),
    };
    records.record(time_s, row);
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
    let mut integrator = Integrator::new(options.method, STATE_DIMENSION)?.with_max_steps(options.max_steps)?;
    let mut history = Recorder::new(options.duration_s, options.output_interval_s, "outputs.output_interval_s")?;
    let mut state = initial_state;
    let progress = options.progress.as_deref();
    if let Some(progress) = progress {
        progress.start(options.duration_s);
    }
    run_sampled(
        plant,
        &mut integrator,
        &mut state,
        0.0,
        options.duration_s,
        options.control_period_s,
        |time, state, plant| {
            if let Some(progress) = progress {
                progress.advance(time);
            }
            plant.command = driver(time, state, plant);
            record(&mut history, plant, time, state);
            Ok(())
        },
    )?;
    Ok(DynamicRun { history, final_state: state, statistics: integrator.statistics() })
}
