//! A maneuver of prescribed wheel torques and an open-loop steer, on either
//! body model: the plant alone, with no powertrain or driver.

use std::path::Path;

use super::common::{common_metrics, motion_figure, options, plant, Outcome};
use crate::chassis::{VehicleModel, WheelCommand};
use crate::config::scenario::Scenario;
use crate::config::vehicle::VehicleSpec;
use crate::control::prescribed::TorqueSchedule;
use crate::control::steer::SteerInput;
use crate::error::Result;
use crate::sim::run_dynamic;

pub(super) fn run(
    scenario: &Scenario,
    vehicle: &VehicleSpec,
    model: VehicleModel,
    (initial_speed_mps, duration_s): (f64, f64),
    steer: &SteerInput,
    torque: Option<&TorqueSchedule>,
    out_dir: &Path,
) -> Result<Outcome> {
    let mut plant = plant(vehicle, model)?;
    let initial = plant.initial_state(initial_speed_mps);
    let run = run_dynamic(&mut plant, initial, &options(scenario, vehicle, duration_s), |time, _, _| {
        let (drive_torque_nm, brake_torque_nm) = torque.map_or(([0.0; 4], [0.0; 4]), |schedule| schedule.at(time));
        WheelCommand {
            steer_angle_rad: steer.angle_rad(time),
            drive_torque_nm,
            brake_torque_nm,
            driveline_inertia_kgm2: [0.0; 4],
        }
    })?;
    let mut figures = Vec::new();
    if scenario.spec.outputs.figures {
        figures.extend(motion_figure(scenario, out_dir, &run.history, &scenario.spec.title)?);
    }
    Ok((common_metrics(&run), Some(run.history.to_history()?), figures))
}
