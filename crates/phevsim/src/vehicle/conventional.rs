//! The conventional driveline in the forward run: engine, torque
//! converter, automatic transmission and shift logic, coupled to the
//! vehicle plant's driven wheels at the control tick.
//!
//! Each tick reads the throttle and the driven wheels' mean speed ω_w,
//! and returns the wheel torque held over the tick:
//! 1. the shift logic ticks on the vehicle speed and the driver's demand,
//!    the power the throttle asks of the engine over the most wheel power any
//!    gear could give at this speed, as in the backward run (D20: a demand
//!    that depends on the gear engaged makes the box hunt); a shift opens the
//!    torque path for the shift time;
//! 2. the engine makes T_e(θ, ω_e) (powertrain::engine), with an idle
//!    governor below idle speed, fuel cut-off above it at closed throttle
//!    and a rev limiter at the redline;
//! 3. unlocked, the engine's spin (J_e + J_p)·dω_e/dt = T_e − T_p(ω_e, ω_t)
//!    is integrated over the tick in sub-steps, with the turbine speed
//!    ω_t = ω_w·i held; the turbine torque is the tick's mean of TR·T_p.
//!    Locked, ω_e = ω_t and the turbine passes T_e;
//! 4. the wheel torque is T_t·i·η driving, T_t·i/η driven; the inertia that
//!    turns with the wheels, J_t·i² unlocked and (J_e + J_p + J_t)·i²
//!    locked, is handed to the plant, which adds it to the wheels' own.
//!    (Subtracting the engine's inertia torque from the last tick's
//!    acceleration instead made the locked coupling unstable: the reflected
//!    inertia is 4–15 times the driven wheels'.)
//!
//! The converter's own time constant, J/(∂T_p/∂ω_e) ≈ 0.3 s at stall, is
//! thirty control periods, so advancing it at the tick against the held
//! wheel speed costs little accuracy (docs/DECISIONS.md D21).
//!
//! Signs: torques positive driving forward; the throttle is in [0, 1].

use super::EngineDrive;
use crate::control::shift_logic::ShiftState;
use crate::powertrain::EngineState;
use crate::units::radps_from_rpm;

/// Sub-steps of the engine's spin per control tick.
const SUBSTEPS: usize = 4;
/// Idle governor gain: throttle per rad/s below idle.
const IDLE_GOVERNOR_PER_RADPS: f64 = 0.2;
/// Engine speed above which a closed throttle cuts the fuel, rpm.
pub const FUEL_CUT_OFF_SPEED_RPM: f64 = 1100.0;

/// The driveline's discrete and continuous state.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ConventionalState {
    pub engine: EngineState,
    pub shift: ShiftState,
    /// Time left in which a shift holds the torque path open, s.
    pub shift_remaining_s: f64,
    pub turbine_speed_radps: f64,
    pub fuel_kg: f64,
}

/// One tick's outputs.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct DriveOutput {
    /// Total torque at the driven wheels, N·m.
    pub wheel_torque_nm: f64,
    /// Driveline inertia turning with the driven wheels, reflected to
    /// them, kg·m² in all.
    pub reflected_inertia_kgm2: f64,
    pub engine_torque_nm: f64,
    pub fuel_rate_kg_per_s: f64,
}

/// The driveline of a conventional vehicle.
#[derive(Debug, Clone)]
pub struct ConventionalDriveline {
    pub drive: EngineDrive,
    pub state: ConventionalState,
}

impl ConventionalDriveline {
    /// At rest in first, the engine idling.
    pub fn new(drive: &EngineDrive) -> Self {
        let state = ConventionalState {
            engine: EngineState { speed_radps: drive.engine.idle_speed_radps },
            shift: ShiftState::default(),
            shift_remaining_s: 0.0,
            turbine_speed_radps: 0.0,
            fuel_kg: 0.0,
        };
        ConventionalDriveline { drive: drive.clone(), state }
    }

    /// The engine's brake torque at this throttle and speed, with the idle
    /// governor, the closed-throttle fuel cut and the rev limiter.
    fn engine_torque_nm(&self, throttle: f64, speed_radps: f64) -> f64 {
        let engine = &self.drive.engine;
        if speed_radps >= engine.redline_radps {
            return -engine.friction_torque_nm(speed_radps);
        }
        let governor = (IDLE_GOVERNOR_PER_RADPS * (engine.idle_speed_radps - speed_radps)).clamp(0.0, 1.0);
        let cut = throttle <= 0.0 && speed_radps > radps_from_rpm(FUEL_CUT_OFF_SPEED_RPM);
        if cut {
            -engine.friction_torque_nm(speed_radps)
        } else {
            engine.torque_at_throttle_nm(throttle.max(governor), speed_radps)
        }
    }

    /// The engine started: it turns at idle (the starter's work is the
    /// start's fuel, vehicle::HybridControls), the gear engaged as scheduled.
    pub fn start(&mut self) {
        self.state.engine.speed_radps = self.drive.engine.idle_speed_radps;
        self.state.shift_remaining_s = 0.0;
    }

    /// A tick with the engine off and declutched: the shift logic follows
    /// the road speed (so the gear is ready for a start), nothing turns
    /// with the wheels, and no fuel burns.
    pub fn tick_off(&mut self, period_s: f64, wheel_radps: f64, vehicle_speed_mps: f64) -> DriveOutput {
        self.state.shift = self.drive.schedule.tick(self.state.shift, period_s, vehicle_speed_mps, 0.0);
        self.state.engine.speed_radps = 0.0;
        self.state.shift_remaining_s = 0.0;
        self.state.turbine_speed_radps =
            wheel_radps.max(0.0) * self.drive.transmission.overall_ratio(self.state.shift.gear);
        DriveOutput::default()
    }

    /// The throttle that asks the engine, at its present speed, for the
    /// torque that puts `wheel_force_n` on the road in the present gear
    /// through a coupled converter (the inverse of
    /// `EngineParams::torque_at_throttle_nm`), in [0, 1].
    pub fn throttle_for_force(&self, wheel_force_n: f64) -> f64 {
        let drive = &self.drive;
        let ratio = drive.transmission.overall_ratio(self.state.shift.gear);
        let torque = wheel_force_n * drive.rolling_radius_m / (ratio * drive.transmission.efficiency);
        let speed = self.state.engine.speed_radps.max(drive.engine.idle_speed_radps);
        let friction = drive.engine.friction_torque_nm(speed);
        ((torque + friction) / (drive.engine.full_load_torque_nm(speed) + friction)).clamp(0.0, 1.0)
    }

    /// Advances one control tick of `period_s`.
    pub fn tick(&mut self, period_s: f64, throttle: f64, wheel_radps: f64, vehicle_speed_mps: f64) -> DriveOutput {
        let previous_gear = self.state.shift.gear;
        let asked_w = self.drive.engine.torque_at_throttle_nm(throttle, self.state.engine.speed_radps).max(0.0)
            * self.state.engine.speed_radps;
        let available_w = self.drive.available_wheel_power_w(vehicle_speed_mps);
        let demand = (asked_w * self.drive.transmission.efficiency / available_w).clamp(0.0, 1.0);
        self.state.shift = self.drive.schedule.tick(self.state.shift, period_s, vehicle_speed_mps, demand);
        if self.state.shift.gear != previous_gear {
            self.state.shift_remaining_s = self.drive.transmission.shift_time_s;
        }
        let gear = self.state.shift.gear;
        let ratio = self.drive.transmission.overall_ratio(gear);
        let turbine = wheel_radps.max(0.0) * ratio;
        self.state.turbine_speed_radps = turbine;
        let inertia = self.drive.engine.inertia_kgm2 + self.drive.converter.impeller_inertia_kgm2;
        let locked = self.drive.converter.locked_in(gear) && turbine >= self.drive.engine.idle_speed_radps;
        let (turbine_nm, engine_nm) = if locked {
            self.state.engine.speed_radps = turbine;
            let engine_nm = self.engine_torque_nm(throttle, turbine);
            (engine_nm, engine_nm)
        } else {
            let step = period_s / SUBSTEPS as f64;
            let (mut turbine_sum, mut engine_sum) = (0.0, 0.0);
            let mut speed = self.state.engine.speed_radps;
            // The engine and converter torques at ω_e, one evaluation each.
            let torques_at =
                |omega: f64| (self.engine_torque_nm(throttle, omega), self.drive.converter.torques(omega, turbine));
            for _ in 0..SUBSTEPS {
                // Explicit midpoint on the engine's spin; the midpoint's
                // torques also give the tick's mean turbine torque.
                let (engine_start, converter_start) = torques_at(speed);
                let middle = (speed + 0.5 * step * (engine_start - converter_start.pump_nm) / inertia).max(0.0);
                let (engine_middle, converter_middle) = torques_at(middle);
                speed = (speed + step * (engine_middle - converter_middle.pump_nm) / inertia).max(0.0);
                turbine_sum += converter_middle.turbine_nm;
                engine_sum += engine_middle;
            }
            self.state.engine.speed_radps = speed;
            (turbine_sum / SUBSTEPS as f64, engine_sum / SUBSTEPS as f64)
        };
        let mut wheel_nm = if turbine_nm >= 0.0 {
            turbine_nm * ratio * self.drive.transmission.efficiency
        } else {
            turbine_nm * ratio / self.drive.transmission.efficiency
        };
        if self.state.shift_remaining_s > 0.0 {
            self.state.shift_remaining_s -= period_s;
            wheel_nm = 0.0;
        }
        let fuel_rate = self.drive.engine.fuel_rate_kg_per_s(self.state.engine.speed_radps, engine_nm);
        self.state.fuel_kg += fuel_rate * period_s;
        let turning = if locked {
            inertia + self.drive.converter.turbine_inertia_kgm2
        } else {
            self.drive.converter.turbine_inertia_kgm2
        };
        DriveOutput {
            wheel_torque_nm: wheel_nm,
            reflected_inertia_kgm2: turning * ratio * ratio,
            engine_torque_nm: engine_nm,
            fuel_rate_kg_per_s: fuel_rate,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::vehicle::build;
    use approx::assert_relative_eq;

    fn driveline() -> ConventionalDriveline {
        let spec = crate::config::vehicle::VehicleSpec::builtin("pacifica-stock").expect("built-in").expect("valid");
        ConventionalDriveline::new(&build::engine_drive(&spec).expect("an engine"))
    }

    #[test]
    fn at_rest_the_idle_governor_holds_the_engine_near_idle_against_the_converter() {
        let mut driveline = driveline();
        for _ in 0..500 {
            driveline.tick(0.01, 0.0, 0.0, 0.0);
        }
        let idle = driveline.drive.engine.idle_speed_radps;
        let speed = driveline.state.engine.speed_radps;
        // A proportional governor: a 2 % droop.
        assert!(speed < idle && speed > 0.98 * idle, "{speed} vs idle {idle}");
        // The wheels, held, feel the converter's stall torque times TR(0)·i·η.
        let output = driveline.tick(0.01, 0.0, 0.0, 0.0);
        let creep = driveline.drive.converter.torques(speed, 0.0).turbine_nm * 2.84 * 4.27 * 0.92;
        assert_relative_eq!(output.wheel_torque_nm, creep, max_relative = 0.02);
        assert!(output.fuel_rate_kg_per_s > 0.0);
    }

    #[test]
    fn full_throttle_against_held_wheels_stalls_the_converter_near_2200_rpm() {
        // Stall: T_e(ω) = (ω/K(0))²; with the full-load curve about 2150 rpm.
        let mut driveline = driveline();
        for _ in 0..500 {
            driveline.tick(0.01, 1.0, 0.0, 0.0);
        }
        let rpm = crate::units::rpm_from_radps(driveline.state.engine.speed_radps);
        assert!((2000.0..=2300.0).contains(&rpm), "{rpm} rpm");
        let engine_nm = driveline.drive.engine.full_load_torque_nm(driveline.state.engine.speed_radps);
        let pump_nm = driveline.drive.converter.torques(driveline.state.engine.speed_radps, 0.0).pump_nm;
        assert_relative_eq!(engine_nm, pump_nm, max_relative = 0.01);
    }

    #[test]
    fn a_shift_opens_the_torque_path_for_the_shift_time() {
        let mut driveline = driveline();
        driveline.state.engine.speed_radps = 300.0;
        driveline.state.shift.time_in_gear_s = 1.0;
        // 12 m/s at light throttle: up-shift to 2nd on the first tick.
        let wheel = 12.0 / 0.432;
        let first = driveline.tick(0.01, 0.1, wheel, 12.0);
        assert_eq!(driveline.state.shift.gear, 2);
        assert_eq!(first.wheel_torque_nm, 0.0);
        let mut ticks = 1;
        while driveline.tick(0.01, 0.1, wheel, 12.0).wheel_torque_nm == 0.0 {
            ticks += 1;
            assert!(ticks < 100);
        }
        assert_eq!(ticks, 40, "0.4 s at 10 ms");
    }
}
