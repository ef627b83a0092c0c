//! The engine's driveline: engine, torque converter, automatic gearbox and
//! shift logic on the wheels it drives. Its backward solve gives the
//! engine's operating point for a wheel torque and speed (D20):
//!
//! - the turbine turns at ω_t = v̄/r·i and delivers T_t = T_w/(i·η) plus
//!   the turbine's inertia torque; locked, the engine turns with it,
//!   otherwise the pump speed that delivers T_t is solved for, and never
//!   below idle;
//! - the engine's torque is the pump torque plus its and the pump's inertia
//!   torque (J_e + J_p)·a·i/r and the accessories' P_acc/ω_e; the fuel rate
//!   is the map's;
//! - braking or coasting, the engine is cut off while the turbine turns it
//!   above the fuel cut-off speed, and idles against the converter below it.
//!
//! Signs: torques positive driving forward.

use super::conventional::FUEL_CUT_OFF_SPEED_RPM;
use super::DrivenWheels;
use crate::control::shift_logic::ShiftSchedule;
use crate::powertrain::{EngineParams, TorqueConverterParams, TransmissionParams};
use crate::units::radps_from_rpm;

/// The engine's driveline parameters.
#[derive(Debug, Clone, PartialEq)]
pub struct EngineDrive {
    pub engine: EngineParams,
    pub converter: TorqueConverterParams,
    pub transmission: TransmissionParams,
    pub schedule: ShiftSchedule,
    pub rolling_radius_m: f64,
    pub wheels: DrivenWheels,
    /// 1/r, 1/m, worked out when the drive is built (`vehicle::build`), as
    /// the motor's reciprocals are.
    pub(crate) rolling_radius_reciprocal_per_m: f64,
}

/// The engine's operating point in one interval.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct EngineOperatingPoint {
    pub gear: usize,
    pub engine_speed_radps: f64,
    pub engine_torque_nm: f64,
    pub speed_ratio: f64,
    /// Whether the engine could make the torque asked of it.
    pub met: bool,
    /// The accessories' power in the engine's torque, W (none while motored).
    pub accessory_w: f64,
    /// The throttle that gives the torque at the speed, in [0, 1].
    pub throttle_fraction: f64,
    /// Turned by the wheels above the fuel cut-off speed: no fuel burns.
    pub fuel_cut: bool,
}

impl EngineDrive {
    /// The most wheel power any gear could give at `speed_mps`, W: the
    /// full-load power at the engine speed each gear gives (within idle and
    /// redline), the best of them, through the gearbox's efficiency.
    pub fn available_wheel_power_w(&self, speed_mps: f64) -> f64 {
        let (engine, transmission) = (&self.engine, &self.transmission);
        let wheel_radps = speed_mps * self.rolling_radius_reciprocal_per_m;
        let mut best = 0.0_f64;
        for gear in 1..=transmission.gear_count() {
            best = best.max(Self::full_load_power_w(engine, wheel_radps * transmission.overall_ratio(gear)));
        }
        best * transmission.efficiency
    }

    /// The full-load power at the engine speed a gear gives, held within
    /// idle and redline, W.
    fn full_load_power_w(engine: &EngineParams, engine_radps: f64) -> f64 {
        let engine_radps = engine_radps.clamp(engine.idle_speed_radps, engine.redline_radps);
        engine.full_load_torque_nm(engine_radps) * engine_radps
    }

    /// The pedal as the shift schedule reads it in `gear`
    /// (`ShiftSchedule::tick`): [`Self::pedal_fraction`] wherever it is
    /// above the schedule's light-throttle limit θ₀. At or below θ₀ the
    /// schedule's speeds do not depend on it, so where the power `gear`
    /// alone could give shows the pedal to be at most θ₀, θ₀ is returned
    /// without the search over every gear (most of a city cycle).
    pub fn schedule_pedal_fraction(&self, wheel_power_w: f64, speed_mps: f64, gear: usize) -> f64 {
        if wheel_power_w <= 0.0 {
            return 0.0;
        }
        let (engine, transmission) = (&self.engine, &self.transmission);
        let limit = self.schedule.light_throttle_limit_fraction;
        let wheel_radps = speed_mps / self.rolling_radius_m;
        let in_gear_w =
            Self::full_load_power_w(engine, wheel_radps * transmission.overall_ratio(gear)) * transmission.efficiency;
        if wheel_power_w <= limit * in_gear_w {
            limit
        } else {
            self.pedal_fraction(wheel_power_w, speed_mps)
        }
    }

    /// The backward run's pedal: `wheel_power_w` over the most any gear
    /// could give at `speed_mps`, in [0, 1]; 0, without the full-load
    /// search, when the wheels ask for no power.
    pub fn pedal_fraction(&self, wheel_power_w: f64, speed_mps: f64) -> f64 {
        if wheel_power_w > 0.0 {
            (wheel_power_w / self.available_wheel_power_w(speed_mps)).min(1.0)
        } else {
            0.0
        }
    }

    /// The engine's point in `gear` for a wheel torque and speed, driving.
    // Called each interval of a backward run: a call there spills the
    // loop's live floats to the stack (docs/PERFORMANCE.md).
    #[inline(always)]
    pub fn driving(&self, gear: usize, wheel_nm: f64, speed_mps: f64, acceleration_mps2: f64) -> EngineOperatingPoint {
        let ratio = self.transmission.overall_ratio(gear);
        let wheel_radps = speed_mps / self.rolling_radius_m;
        let turbine_radps = wheel_radps * ratio;
        let spin_up = acceleration_mps2 * self.rolling_radius_reciprocal_per_m * ratio;
        let turbine_nm =
            self.transmission.input_torque_nm(gear, wheel_nm) + self.converter.turbine_inertia_kgm2 * spin_up;
        let engine = &self.engine;
        let (pump_radps, pump_nm, speed_ratio) = if self.converter.locked_in(gear) {
            (turbine_radps.max(engine.idle_speed_radps), turbine_nm, 1.0)
        } else {
            match self.converter.pump_for_turbine_torque(turbine_radps, turbine_nm, engine.redline_radps) {
                Some((pump, torques)) if pump >= engine.idle_speed_radps => {
                    (pump, torques.pump_nm, turbine_radps / pump)
                }
                Some(_) => {
                    let idle = engine.idle_speed_radps;
                    (idle, self.converter.torques(idle, turbine_radps).pump_nm, turbine_radps / idle)
                }
                None => (engine.redline_radps, f64::INFINITY, turbine_radps / engine.redline_radps),
            }
        };
        let accessory_nm = engine.accessory_torque_nm(pump_radps);
        let engine_nm = pump_nm + (engine.inertia_kgm2 + self.converter.impeller_inertia_kgm2) * spin_up + accessory_nm;
        let limit = engine.full_load_torque_nm(pump_radps);
        let engine_torque_nm = engine_nm.min(limit);
        EngineOperatingPoint {
            gear,
            engine_speed_radps: pump_radps,
            engine_torque_nm,
            speed_ratio,
            met: engine_nm <= limit,
            accessory_w: accessory_nm * pump_radps,
            throttle_fraction: EngineParams::throttle_for_full_load(engine_torque_nm, limit),
            fuel_cut: false,
        }
    }

    /// Braking, coasting or at rest: the engine idles against the
    /// converter or is cut off.
    // Called each interval of a backward run: a call there spills the
    // loop's live floats to the stack (docs/PERFORMANCE.md).
    #[inline(always)]
    pub fn not_driving(&self, gear: usize, speed_mps: f64) -> EngineOperatingPoint {
        let turbine_radps = speed_mps / self.rolling_radius_m * self.transmission.overall_ratio(gear);
        let idle = self.engine.idle_speed_radps;
        let fuel_cut = turbine_radps > radps_from_rpm(FUEL_CUT_OFF_SPEED_RPM);
        let (engine_speed_radps, engine_torque_nm, accessory_w, throttle_fraction) = if fuel_cut {
            // Driven by the wheels: motored, no fuel, the throttle closed; the
            // wheels turn the accessories as they turn the friction (neither
            // charged, D49).
            (turbine_radps, -self.engine.friction_torque_nm(turbine_radps), 0.0, 0.0)
        } else {
            let accessory_nm = self.engine.accessory_torque_nm(idle);
            let pump_nm = self.converter.torques(idle, turbine_radps).pump_nm.max(0.0);
            let torque_nm = pump_nm + accessory_nm;
            (idle, torque_nm, accessory_nm * idle, self.engine.throttle_for_torque(torque_nm, idle))
        };
        EngineOperatingPoint {
            gear,
            engine_speed_radps,
            engine_torque_nm,
            speed_ratio: (turbine_radps / engine_speed_radps).min(1.0),
            met: true,
            accessory_w,
            throttle_fraction,
            fuel_cut,
        }
    }

    /// The fuel rate at the point, kg/s: the map's, none at fuel cut-off.
    pub fn fuel_rate_kg_per_s(&self, point: &EngineOperatingPoint) -> f64 {
        if point.fuel_cut {
            0.0
        } else {
            self.engine.fuel_rate_kg_per_s(point.engine_speed_radps, point.engine_torque_nm)
        }
    }
}

#[cfg(test)]
mod tests {
    use crate::control::shift_logic::ShiftState;
    use crate::vehicle::{Powertrain, Vehicle};

    /// A point's throttle is the engine's for its torque at its speed, and
    /// a point at fuel cut-off burns what the map gives a motored engine:
    /// nothing.
    #[test]
    fn a_point_s_throttle_and_fuel_are_the_engine_s() {
        let vehicle = Vehicle::builtin("pacifica-stock").expect("builds");
        let Powertrain::Conventional { engine: drive } = &vehicle.powertrain else { panic!("conventional") };
        let engine = &drive.engine;
        let mut cut = 0;
        for gear in 1..=4 {
            for speed in [0.0, 0.5, 3.0, 12.0, 25.0, 38.0] {
                let mut points = vec![drive.not_driving(gear, speed)];
                points.extend([50.0, 400.0, 1500.0, 4000.0].map(|wheel_nm| drive.driving(gear, wheel_nm, speed, 0.3)));
                for point in points {
                    let (torque, radps) = (point.engine_torque_nm, point.engine_speed_radps);
                    assert_eq!(point.throttle_fraction, engine.throttle_for_torque(torque, radps), "{point:?}");
                    assert_eq!(drive.fuel_rate_kg_per_s(&point), engine.fuel_rate_kg_per_s(radps, torque), "{point:?}");
                    cut += usize::from(point.fuel_cut);
                }
            }
        }
        assert!(cut >= 8, "{cut} points at fuel cut-off");
    }

    /// The schedule's pedal, where it stops short of the search, leaves
    /// every shift as the exact pedal makes it, and is exact where it does
    /// not stop short.
    #[test]
    fn the_schedule_s_pedal_shifts_as_the_exact_pedal_does() {
        let vehicle = Vehicle::builtin("pacifica-stock").expect("builds");
        let Powertrain::Conventional { engine: drive } = &vehicle.powertrain else { panic!("conventional") };
        let (mut short, mut exact) = (0, 0);
        for gear in 1..=4 {
            for speed in [0.5, 3.0, 8.0, 12.0, 17.0, 24.0, 31.0, 38.0] {
                for power in [-5e3, 0.0, 2e3, 8e3, 20e3, 45e3, 80e3, 120e3, 160e3] {
                    let full = drive.pedal_fraction(power, speed);
                    let read = drive.schedule_pedal_fraction(power, speed, gear);
                    let state = ShiftState { gear, time_in_gear_s: 10.0 };
                    let (with_full, with_read) =
                        (drive.schedule.tick(state, 1.0, speed, full), drive.schedule.tick(state, 1.0, speed, read));
                    assert_eq!(with_full, with_read, "gear {gear}, {speed} m/s, {power} W: {full} against {read}");
                    if read == full {
                        exact += 1;
                    } else {
                        assert!(full <= read && read == drive.schedule.light_throttle_limit_fraction);
                        short += 1;
                    }
                }
            }
        }
        assert!(short > 20 && exact > 20, "{short} stopped short, {exact} exact");
    }
}
