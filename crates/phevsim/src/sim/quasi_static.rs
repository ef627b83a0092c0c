//! The backward quasi-static run of a conventional vehicle: the cycle's
//! speed is met exactly, and the wheel torque it takes is pushed back
//! through the transmission, the torque converter and the engine at the
//! cycle's own time step (the GUIDE's second run mode; FASTSim's method).
//!
//! In each interval [t_i, t_i+1], at the mean speed v̄ and the acceleration
//! a = Δv/Δt:
//! 1. wheel torque T_w = F·r, with F the road load (aero, rolling,
//!    grade, inertia with the wheels' rotating mass) (cycle::RoadLoad);
//! 2. the shift logic picks the gear from v̄ and the driver's pedal, one
//!    tick per interval; when the engine cannot make the torque, lower gears
//!    are tried (kick-down). The pedal is the wheel power asked over the
//!    most any gear could give at v̄, F·v̄/(η·max_g P_full(ω_g)), so that it
//!    does not depend on the gear engaged (an engine-load throttle made the
//!    box hunt between 3rd and 4th);
//! 3. the turbine turns at ω_t = v̄/r·i and delivers T_t = T_w/(i·η) plus
//!    the turbine's inertia torque; locked, the engine turns with it,
//!    otherwise the pump speed that delivers T_t is solved for, and never
//!    below idle;
//! 4. the engine's torque is the pump torque plus its and the pump's
//!    inertia torque (J_e + J_p)·a·i/r; the fuel rate is the map's;
//! 5. braking or coasting, the friction brakes take the torque; the engine
//!    is cut off while the turbine turns it above the fuel cut-off speed, and
//!    idles against the converter below it. At rest it idles at stall.
//!
//! Demand beyond the full-load torque in every gear is capped and counted
//! as unmet time. Nothing here allocates after the history is made.

use super::conventional::{available_wheel_power_w, FUEL_CUT_OFF_SPEED_RPM};
use crate::config::vehicle::VehicleSpec;
use crate::control::shift_logic::{ShiftSchedule, ShiftState};
use crate::cycle::{self, DriveCycle};
use crate::error::Result;
use crate::powertrain::{EngineParams, TorqueConverterParams, TransmissionParams};
use crate::results::History;
use crate::units::radps_from_rpm;

/// The recorded signals, one row per cycle interval.
pub const QUASI_STATIC_SIGNALS: [&str; 11] = [
    "time_s",
    "speed_mps",
    "acceleration_mps2",
    "wheel_torque_nm",
    "gear_index",
    "engine_speed_radps",
    "engine_torque_nm",
    "throttle_fraction",
    "converter_speed_ratio",
    "fuel_rate_kg_per_s",
    "fuel_used_kg",
];

/// What a quasi-static run found.
#[derive(Debug, Clone)]
pub struct QuasiStaticRun {
    pub history: History,
    pub fuel_kg: f64,
    pub distance_m: f64,
    /// Time in which the engine could not make the torque asked of it, s.
    pub unmet_time_s: f64,
    /// Engine work out over the fuel's heat in, over the positive-work
    /// intervals.
    pub engine_work_j: f64,
    pub fuel_energy_j: f64,
}

/// The engine's operating point in one interval.
#[derive(Debug, Clone, Copy, PartialEq)]
struct OperatingPoint {
    gear: usize,
    engine_speed_radps: f64,
    engine_torque_nm: f64,
    speed_ratio: f64,
    met: bool,
}

/// The powertrain pieces of one conventional vehicle.
struct Powertrain {
    engine: EngineParams,
    converter: TorqueConverterParams,
    transmission: TransmissionParams,
    radius_m: f64,
}

impl Powertrain {
    /// The engine's point in `gear` for a wheel torque and speed, driving.
    fn driving(&self, gear: usize, wheel_nm: f64, speed_mps: f64, acceleration_mps2: f64) -> OperatingPoint {
        let ratio = self.transmission.overall_ratio(gear);
        let wheel_radps = speed_mps / self.radius_m;
        let turbine_radps = wheel_radps * ratio;
        let spin_up = acceleration_mps2 / self.radius_m * ratio;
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
        let engine_nm = pump_nm + (engine.inertia_kgm2 + self.converter.impeller_inertia_kgm2) * spin_up;
        let limit = engine.full_load_torque_nm(pump_radps);
        OperatingPoint {
            gear,
            engine_speed_radps: pump_radps,
            engine_torque_nm: engine_nm.min(limit),
            speed_ratio,
            met: engine_nm <= limit,
        }
    }

    /// Braking, coasting or at rest: the engine idles against the
    /// converter or is cut off.
    fn not_driving(&self, gear: usize, speed_mps: f64) -> OperatingPoint {
        let turbine_radps = speed_mps / self.radius_m * self.transmission.overall_ratio(gear);
        let idle = self.engine.idle_speed_radps;
        let (engine_speed_radps, engine_torque_nm) = if turbine_radps > radps_from_rpm(FUEL_CUT_OFF_SPEED_RPM) {
            // Driven by the wheels: motored, no fuel.
            (turbine_radps, -self.engine.friction_torque_nm(turbine_radps))
        } else {
            (idle, self.converter.torques(idle, turbine_radps).pump_nm.max(0.0))
        };
        OperatingPoint {
            gear,
            engine_speed_radps,
            engine_torque_nm,
            speed_ratio: (turbine_radps / engine_speed_radps).min(1.0),
            met: true,
        }
    }
}

/// Runs `vehicle` backward over `drive_cycle`, recording every interval.
pub fn run_quasi_static(vehicle: &VehicleSpec, drive_cycle: &DriveCycle) -> Result<QuasiStaticRun> {
    let road_load = vehicle.road_load();
    let powertrain = Powertrain {
        engine: EngineParams::from_spec(&vehicle.engine),
        converter: TorqueConverterParams::from_spec(&vehicle.torque_converter),
        transmission: TransmissionParams::from_spec(&vehicle.transmission),
        radius_m: vehicle.tires.rolling_radius_m,
    };
    let schedule = ShiftSchedule::from_spec(&vehicle.transmission.shift_schedule, vehicle.transmission.shift_time_s);
    // One row per interval: record every one.
    let shortest_step = drive_cycle.shortest_step_s();
    let history = History::new(&QUASI_STATIC_SIGNALS, drive_cycle.duration_s(), shortest_step)?;
    let mut shift = ShiftState::default();
    let mut run = QuasiStaticRun {
        history,
        fuel_kg: 0.0,
        distance_m: 0.0,
        unmet_time_s: 0.0,
        engine_work_j: 0.0,
        fuel_energy_j: 0.0,
    };
    for interval in cycle::intervals(drive_cycle, &road_load) {
        let speed = interval.mean_speed_mps;
        let wheel_nm = if speed > 0.0 { interval.wheel_power_w / speed * powertrain.radius_m } else { 0.0 };
        let available =
            available_wheel_power_w(&powertrain.engine, &powertrain.transmission, powertrain.radius_m, speed);
        let pedal = (interval.wheel_power_w / available).clamp(0.0, 1.0);
        shift = schedule.tick(shift, interval.step_s, speed, pedal);
        let point = if wheel_nm > 0.0 {
            let scheduled = powertrain.driving(shift.gear, wheel_nm, speed, interval.acceleration_mps2);
            if scheduled.met {
                scheduled
            } else {
                // Kick-down: the highest lower gear that makes the torque.
                let lower = (1..shift.gear)
                    .rev()
                    .map(|gear| powertrain.driving(gear, wheel_nm, speed, interval.acceleration_mps2))
                    .find(|point| point.met);
                match lower {
                    Some(point) => {
                        shift = ShiftState { gear: point.gear, time_in_gear_s: 0.0 };
                        point
                    }
                    None => scheduled,
                }
            }
        } else {
            powertrain.not_driving(shift.gear, speed)
        };
        let engine = &powertrain.engine;
        let full_load = engine.full_load_torque_nm(point.engine_speed_radps);
        let friction = engine.friction_torque_nm(point.engine_speed_radps);
        let throttle = ((point.engine_torque_nm + friction) / (full_load + friction)).clamp(0.0, 1.0);
        let fuel_rate = engine.fuel_rate_kg_per_s(point.engine_speed_radps, point.engine_torque_nm);
        run.fuel_kg += fuel_rate * interval.step_s;
        run.distance_m += speed * interval.step_s;
        if !point.met {
            run.unmet_time_s += interval.step_s;
        }
        let engine_power = point.engine_torque_nm * point.engine_speed_radps;
        if engine_power > 0.0 {
            run.engine_work_j += engine_power * interval.step_s;
            run.fuel_energy_j += fuel_rate * interval.step_s * engine.lower_heating_value_j_per_kg;
        }
        run.history.record(
            interval.start_time_s,
            &[
                speed,
                interval.acceleration_mps2,
                wheel_nm,
                point.gear as f64,
                point.engine_speed_radps,
                point.engine_torque_nm,
                throttle,
                point.speed_ratio,
                fuel_rate,
                run.fuel_kg,
            ],
        );
    }
    Ok(run)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::cycle::{builtin, DriveCycle};
    use approx::assert_relative_eq;

    fn vehicle() -> VehicleSpec {
        VehicleSpec::builtin("pacifica-stock").expect("built-in").expect("valid")
    }

    #[test]
    fn standing_still_the_engine_idles_at_stall_and_burns_its_idle_fuel() {
        let vehicle = vehicle();
        let still = DriveCycle::new("still", vec![0.0, 60.0], vec![0.0, 0.0], None).expect("valid cycle");
        let run = run_quasi_static(&vehicle, &still).expect("runs");
        let engine = EngineParams::from_spec(&vehicle.engine);
        let converter = TorqueConverterParams::from_spec(&vehicle.torque_converter);
        let stall_nm = converter.torques(engine.idle_speed_radps, 0.0).pump_nm;
        // (73.3 rad/s / 12.5)² = 34.4 N·m of converter drag at idle.
        assert_relative_eq!(stall_nm, (engine.idle_speed_radps / 12.5).powi(2), max_relative = 1e-12);
        let expected = engine.fuel_rate_kg_per_s(engine.idle_speed_radps, stall_nm) * 60.0;
        assert_relative_eq!(run.fuel_kg, expected, max_relative = 1e-12);
        assert_eq!(run.distance_m, 0.0);
    }

    #[test]
    fn a_steady_cruise_burns_what_the_road_load_over_the_engine_and_driveline_asks() {
        // 25 m/s for 100 s: once up in 4th and locked, the fuel rate is the
        // map's at T_e = F·r/(i·η), ω_e = v/r·i.
        let vehicle = vehicle();
        let time: Vec<f64> = (0..=100).map(f64::from).collect();
        let cruise = DriveCycle::new("cruise", time, vec![25.0; 101], None).expect("valid");
        let run = run_quasi_static(&vehicle, &cruise).expect("runs");
        let road = vehicle.road_load();
        let force = road.wheel_force_n(25.0, 0.0, 0.0);
        let transmission = TransmissionParams::from_spec(&vehicle.transmission);
        let engine = EngineParams::from_spec(&vehicle.engine);
        let radius = vehicle.tires.rolling_radius_m;
        let ratio = transmission.overall_ratio(4);
        let torque = force * radius / (ratio * 0.92);
        let expected = engine.fuel_rate_kg_per_s(25.0 / radius * ratio, torque);
        let rates = run.history.column("fuel_rate_kg_per_s").expect("fuel rate");
        assert_relative_eq!(*rates.last().expect("rows"), expected, max_relative = 1e-9);
        assert_relative_eq!(run.distance_m, 2500.0, max_relative = 1e-12);
        assert_eq!(run.unmet_time_s, 0.0);
        let gears = run.history.column("gear_index").expect("gear");
        assert_eq!(&gears[..4], &[2.0, 3.0, 4.0, 4.0], "one up-shift a tick");
    }

    #[test]
    fn udds_fuel_lies_near_the_real_vehicle_and_every_second_is_met() {
        let run = run_quasi_static(&vehicle(), &builtin("udds").expect("built-in").expect("valid")).expect("runs");
        let litres_per_100km = run.fuel_kg / 0.688 / (run.distance_m / 1.0e5);
        // EPA unadjusted UDDS value for the 2004-2006 Pacifica, ~12.4 L/100 km
        // (GUIDE section 3); the thesis's own model gave 23.6.
        assert!((10.0..=15.0).contains(&litres_per_100km), "{litres_per_100km} L/100 km");
        assert_eq!(run.unmet_time_s, 0.0);
        let gears = run.history.column("gear_index").expect("gear");
        assert!(gears.contains(&4.0) && gears.contains(&1.0));
    }
}
