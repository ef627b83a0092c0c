//! The forward run of a conventional vehicle over a drive cycle: the
//! reactive PID driver (control::driver) chases the cycle's speed through
//! the conventional driveline and the brakes with ABS, on the vehicle
//! plant, all ticking at the control period.

use super::{run_dynamic, BrakeSystem, ConventionalDriveline, DynamicOptions, DynamicRun};
use crate::chassis::{StateIndex as S, VehicleModel, VehiclePlant, WheelCommand};
use crate::config::vehicle::{DrivelineLayout, VehicleSpec};
use crate::control::driver::{SpeedTracker, TrackerState};
use crate::cycle::DriveCycle;
use crate::error::Result;

/// The wheels the engine drives, each with its share of the engine's
/// wheel torque (the shares sum to 1), corners FL, FR, RL, RR.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DrivenWheels {
    pub share: [f64; 4],
}

impl DrivenWheels {
    pub fn of(vehicle: &VehicleSpec) -> Self {
        let share = match vehicle.driveline.layout {
            DrivelineLayout::Fwd | DrivelineLayout::ThroughTheRoad => [0.5, 0.5, 0.0, 0.0],
            DrivelineLayout::Rwd => [0.0, 0.0, 0.5, 0.5],
            DrivelineLayout::Awd => {
                let front = vehicle.driveline.awd_front_torque_fraction;
                [0.5 * front, 0.5 * front, 0.5 * (1.0 - front), 0.5 * (1.0 - front)]
            }
        };
        DrivenWheels { share }
    }

    /// The share-weighted mean spin of the driven wheels, rad/s.
    pub fn speed_radps(&self, state: &[f64]) -> f64 {
        (0..4).map(|wheel| self.share[wheel] * state[S::WHEEL_SPEED + wheel]).sum()
    }

    /// A total over the driven wheels (a torque, an inertia), split by share.
    pub fn split(&self, total: f64) -> [f64; 4] {
        self.share.map(|fraction| fraction * total)
    }
}

/// What a forward cycle run leaves.
#[derive(Debug, Clone)]
pub struct ForwardRun {
    pub run: DynamicRun,
    pub fuel_kg: f64,
    pub abs_releases_count: u32,
}

/// Drives `drive_cycle` forward with `vehicle` on `model`, on the cycle's
/// grade at the vehicle's position in time (held over each tick).
pub fn run_forward_cycle(
    vehicle: &VehicleSpec,
    drive_cycle: &DriveCycle,
    model: VehicleModel,
    options: &DynamicOptions,
) -> Result<ForwardRun> {
    let mut plant = VehiclePlant::new(vehicle.chassis_params(), vehicle.tire_params()?, model);
    let initial = plant.initial_state(drive_cycle.speed_mps()[0]);
    let driven = DrivenWheels::of(vehicle);
    let period = options.control_period_s;
    let driver = SpeedTracker::from_spec(&vehicle.control.driver);
    let mut tracker = TrackerState::default();
    let mut driveline = ConventionalDriveline::new(vehicle);
    let mut brakes = BrakeSystem::new(vehicle);
    let run = run_dynamic(&mut plant, initial, options, |time, state, plant| {
        let speed = state[S::SPEED_X];
        let (target, _) = drive_cycle.sample_at(time + driver.preview_time_s);
        plant.grade_fraction = drive_cycle.sample_at(time).1;
        let (pedal, next) = driver.tick(tracker, period, target, speed);
        tracker = next;
        let drive = driveline.tick(period, pedal.max(0.0), driven.speed_radps(state), speed);
        let slip = [0, 1, 2, 3].map(|wheel| state[S::SLIP_RATIO + wheel]);
        WheelCommand {
            steer_angle_rad: 0.0,
            drive_torque_nm: driven.split(drive.wheel_torque_nm),
            brake_torque_nm: brakes.tick(period, (-pedal).max(0.0), &slip, speed),
            driveline_inertia_kgm2: driven.split(drive.reflected_inertia_kgm2),
        }
    })?;
    Ok(ForwardRun { run, fuel_kg: driveline.state.fuel_kg, abs_releases_count: brakes.releases_count })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::config::scenario::SolverSpec;

    /// Holding 15 m/s up a 5 % grade burns more fuel than on the level, by
    /// about the climb's work over the engine and driveline's efficiency.
    #[test]
    fn a_graded_cycle_is_driven_uphill() {
        let vehicle = VehicleSpec::builtin("pacifica-stock").expect("built-in").expect("valid");
        let time: Vec<f64> = (0..=60).map(f64::from).collect();
        let options = DynamicOptions {
            method: SolverSpec::default().method(),
            duration_s: 60.0,
            control_period_s: 0.01,
            output_interval_s: 1.0,
        };
        let run = |grade: f64| {
            let cycle = DriveCycle::new("hill", time.clone(), vec![15.0; 61], Some(vec![grade; 61])).expect("valid");
            run_forward_cycle(&vehicle, &cycle, VehicleModel::Longitudinal, &options).expect("runs")
        };
        let (level, hill) = (run(0.0), run(0.05));
        let extra_kg = hill.fuel_kg - level.fuel_kg;
        // m·g·sin(atan 0.05)·v·t = 2299·9.81·0.04994·15·60 J of climbing.
        let climb_j = 2299.0 * 9.81 * 0.05_f64.atan().sin() * 15.0 * 60.0;
        let efficiency = climb_j / (extra_kg * 44.3e6);
        assert!((0.15..=0.40).contains(&efficiency), "marginal efficiency {efficiency}");
        let speed = hill.run.history.column("speed_x_mps").expect("speed");
        assert!((speed[speed.len() - 1] - 15.0).abs() < 0.5, "holds the speed uphill");
    }
}
