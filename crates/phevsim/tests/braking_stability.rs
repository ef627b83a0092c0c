//! Straight-line braking stability on the 8-DOF model (thesis section
//! 6.2.1, Fig. 6.9): with the rear wheels locked first a small steer
//! disturbance spins the car; with the front wheels locked first it does
//! not. This holds only if a locked tire loses its cornering force
//! (docs/DECISIONS.md D36), and its sliding force grows with its load.

use phevsim::chassis::{VehicleModel, VehiclePlant, WheelCommand};
use phevsim::config::scenario::SolverSpec;
use phevsim::config::vehicle::VehicleSpec;
use phevsim::sim::{run_dynamic, DynamicOptions};
use phevsim::vehicle::build;

/// The largest and the final |yaw rate| (deg/s) and the final |heading|
/// (deg) of a stop
/// from 25 m/s on a μ = 0.8 road with these brake torques (FL, FR, RL, RR)
/// and a 0.01 rad steer pulse in the first half second.
fn brake_with_disturbance(brake_torque_nm: [f64; 4], combined_slip: &str) -> (f64, f64, f64) {
    let mut spec = VehicleSpec::builtin("pacifica-stock").expect("built-in").expect("valid");
    spec.tires.road_friction_scale = 0.8;
    // Bakker's single-humped set: Table A.2's locked force collapses above
    // 6 kN (D36), which makes even a front lock unstable.
    spec.tires.longitudinal_coefficients = "phevsim-default".to_string();
    spec.tires.combined_slip = combined_slip.to_string();
    spec.validate().expect("valid spec");
    let mut plant = VehiclePlant::new(build::chassis(&spec), build::tire(&spec).expect("tire"), VehicleModel::Ers);
    let initial = plant.initial_state(25.0);
    let options = DynamicOptions {
        method: SolverSpec::default().method(),
        duration_s: 2.5,
        control_period_s: spec.control.control_period_s,
        output_interval_s: 0.01,
        max_steps: phevsim::solver::DEFAULT_MAX_STEPS,
        progress: None,
    };
    let run = run_dynamic(&mut plant, initial, &options, |time, _, _| WheelCommand {
        steer_angle_rad: if time < 0.5 { 0.01 } else { 0.0 },
        drive_torque_nm: [0.0; 4],
        brake_torque_nm,
        driveline_inertia_kgm2: [0.0; 4],
    })
    .expect("runs");
    let yaw = run.history.series(|row| row.yaw_rate_radps);
    let heading = run.history.series(|row| row.heading_rad);
    let max_yaw = yaw.iter().fold(0.0_f64, |worst, rate| worst.max(rate.abs())).to_degrees();
    let last = |series: &[f64]| series.last().copied().unwrap_or(f64::NAN).abs().to_degrees();
    (max_yaw, last(&yaw), last(&heading))
}

/// Enough torque to lock an axle on μ = 0.8, none on the other.
const LOCK_NM: f64 = 4000.0;

#[test]
fn rear_wheels_locked_first_spin_the_car_and_front_wheels_locked_first_do_not() {
    let (rear_yaw, _, rear_heading) = brake_with_disturbance([0.0, 0.0, LOCK_NM, LOCK_NM], "normalised-slip");
    let (front_yaw, front_final_yaw, front_heading) =
        brake_with_disturbance([LOCK_NM, LOCK_NM, 0.0, 0.0], "normalised-slip");
    // Spun round: the yaw rate grew far past the pulse's few deg/s.
    assert!(rear_yaw > 30.0 && rear_heading > 90.0, "rear lock: {rear_yaw} deg/s, heading {rear_heading} deg");
    // The pulse's yaw dies away and the car stops nearly straight.
    assert!(
        front_final_yaw < 1.0 && front_heading < 5.0,
        "front lock: peak {front_yaw}, final {front_final_yaw} deg/s, heading {front_heading} deg"
    );
}

/// Regression: with the friction ellipse a locked rear axle kept its full
/// cornering force and the car stopped straight.
#[test]
fn the_friction_ellipse_could_not_spin_a_car_on_locked_rear_wheels() {
    let (ellipse_yaw, _, _) = brake_with_disturbance([0.0, 0.0, LOCK_NM, LOCK_NM], "friction-ellipse");
    let (normalised_yaw, _, _) = brake_with_disturbance([0.0, 0.0, LOCK_NM, LOCK_NM], "normalised-slip");
    assert!(ellipse_yaw < 0.3 * normalised_yaw, "ellipse {ellipse_yaw} vs normalised {normalised_yaw} deg/s");
}
