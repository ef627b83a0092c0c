//! The through-the-road hybrid's controls, assembled: the supervisor
//! (control::hybrid), the regenerative-braking controller (control::regen)
//! and what they need of the engine's map. Its methods turn the engine's
//! driveline into the supervisor's limits: the band of ground forces its
//! BSFC allows in a gear (eq. 6.2), and the motor's into what it can drive
//! and regenerate now.
//!
//! Forces at the ground, N; a gear's force is T·i·η/r at the engine speed
//! the gear gives the road speed (idle at least).

use super::{EngineDrive, MotorDrive};
use crate::control::hybrid::{EngineWindow, HybridController};
use crate::control::pps::PpsController;
use crate::control::regen::RegenController;

/// The hybrid's controllers and their constants.
#[derive(Debug, Clone, PartialEq)]
pub struct HybridControls {
    pub supervisor: HybridController,
    pub regen: RegenController,
    pub pps: PpsController,
    /// BSFC_min of eq. 6.2: the map's best, kg/J.
    pub best_bsfc_kg_per_j: f64,
    /// Fuel a start costs, kg.
    pub engine_start_fuel_kg: f64,
}

impl HybridControls {
    /// The engine's window in `gear` at `speed_mps` for a tolerated BSFC of
    /// `bsfc_ratio`·BSFC_min.
    // Called each interval of a backward run: a call there spills the
    // loop's live floats to the stack (docs/PERFORMANCE.md).
    #[inline(always)]
    pub fn engine_window(&self, drive: &EngineDrive, gear: usize, speed_mps: f64, bsfc_ratio: f64) -> EngineWindow {
        let (engine, transmission) = (&drive.engine, &drive.transmission);
        let ratio = transmission.overall_ratio(gear);
        let engine_radps = (speed_mps * drive.rolling_radius_reciprocal_per_m * ratio).max(engine.idle_speed_radps);
        let to_force = ratio * transmission.efficiency / drive.rolling_radius_m;
        if engine_radps > engine.redline_radps {
            return EngineWindow::NONE;
        }
        let full_load_n = engine.full_load_torque_nm(engine_radps) * to_force;
        match engine.torque_band_within_bsfc_nm(engine_radps, bsfc_ratio * self.best_bsfc_kg_per_j) {
            Some((low, high)) => {
                EngineWindow { acceptable_min_n: low * to_force, acceptable_max_n: high * to_force, full_load_n }
            }
            None => EngineWindow { full_load_n, ..EngineWindow::NONE },
        }
    }
}

/// The most the motor can drive with and regenerate at the ground now, N,
/// both ≥ 0 (regeneration 0 below its minimum speed or switched off), from
/// its torque range at its speed (`MotorDrive::torque_range_nm`, which the
/// caller also holds the motor to).
pub fn motor_force_range_n(drive: &MotorDrive, speed_mps: f64, speed_radps: f64, range_nm: (f64, f64)) -> (f64, f64) {
    let (most_braking, most_driving) = range_nm;
    (
        motor_drive_force_n(drive, speed_radps, most_driving),
        motor_regenerate_force_n(drive, speed_mps, speed_radps, || most_braking),
    )
}

/// The driving end of [`motor_force_range_n`], from the driving end of the
/// torque range.
pub fn motor_drive_force_n(drive: &MotorDrive, speed_radps: f64, most_driving_nm: f64) -> f64 {
    (drive.wheel_torque_nm(most_driving_nm, speed_radps) / drive.rolling_radius_m).max(0.0)
}

/// The regenerating end of [`motor_force_range_n`]; `most_braking_nm`, the
/// braking end of the torque range, is asked only where the motor may
/// regenerate.
pub fn motor_regenerate_force_n(
    drive: &MotorDrive,
    speed_mps: f64,
    speed_radps: f64,
    most_braking_nm: impl FnOnce() -> f64,
) -> f64 {
    if drive.may_regenerate(speed_mps) {
        (-drive.wheel_torque_nm(most_braking_nm(), speed_radps) / drive.rolling_radius_m).max(0.0)
    } else {
        0.0
    }
}

#[cfg(test)]
mod tests {
    use crate::vehicle::{Powertrain, Vehicle};

    #[test]
    fn the_window_narrows_to_nothing_at_full_charge_and_widens_as_the_tolerance_grows() {
        let vehicle = Vehicle::builtin("pacifica-phev").expect("builds");
        let Powertrain::ThroughTheRoad { engine, controls, .. } = &vehicle.powertrain else { panic!("a hybrid") };
        // 3rd gear at 20 m/s: about 1900 rpm, short of the best point's speed.
        let strict = controls.engine_window(engine, 3, 20.0, 1.0);
        assert!(strict.acceptable_min_n.is_infinite(), "{strict:?}");
        let loose = controls.engine_window(engine, 3, 20.0, 1.3);
        let looser = controls.engine_window(engine, 3, 20.0, 2.0);
        assert!(loose.acceptable_min_n.is_finite() && looser.acceptable_min_n < loose.acceptable_min_n);
        assert_eq!(loose.acceptable_max_n, loose.full_load_n);
        // Past the redline in 1st: no window and no force.
        let over = controls.engine_window(engine, 1, 40.0, 2.0);
        assert_eq!(over.full_load_n, 0.0);
        // The acceptable minimum is never below 0, which lets the supervisor
        // leave the window out when braking (HybridController::reads_engine_window).
        for gear in 1..=4 {
            for speed in [0.0, 1.0, 5.0, 12.0, 25.0, 40.0] {
                for ratio in [1.0, 1.05, 1.3, 2.0, 5.0] {
                    let window = controls.engine_window(engine, gear, speed, ratio);
                    assert!(window.acceptable_min_n >= 0.0, "gear {gear}, {speed} m/s, ×{ratio}: {window:?}");
                }
            }
        }
    }
}
