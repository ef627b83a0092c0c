//! The all-electric range by the backward quasi-static range simulator of
//! the thesis's section 5.2.1 (Fig. 5.2): the cycle is repeated until the
//! battery reaches its minimum SOC, with the rear motor alone driving.
//!
//! In each interval, at the mean speed v̄ with wheel torque T_w = F·r
//! (cycle::RoadLoad):
//! - driving, the motor gives T_m = T_w/(G·η_g) at ω_m = v̄/r·G, up to its
//!   envelope (beyond it the demand is capped and counted unmet);
//! - braking, it takes back T_m = T_w·η_g/G down to its envelope and to the
//!   battery's charge power; the friction brakes take the rest;
//! - the battery gives the motor's electrical power (electric::motor) and its
//!   SOC follows eq. 2.3 (electric::battery). At rest the inverter is off.
//!
//! The regeneration here takes all of a stop's braking the motor and
//! battery can absorb, on the rear axle alone; the thesis's regenerative
//! braking optimisation (chapter 6) is the controlled version.

use crate::config::vehicle::VehicleSpec;
use crate::cycle::{self, DriveCycle};
use crate::electric::{BatteryParams, BatteryState, MotorParams};
use crate::error::{Error, Result};
use crate::results::History;

/// The recorded signals, one row per cycle interval over all repeats.
pub const ELECTRIC_RANGE_SIGNALS: [&str; 6] =
    ["time_s", "distance_m", "speed_mps", "battery_soc", "battery_power_w", "motor_torque_nm"];

/// What an electric-range run found.
#[derive(Debug, Clone)]
pub struct ElectricRangeRun {
    pub history: History,
    /// Distance at which the SOC reached its minimum, m (the whole distance
    /// driven if it never did).
    pub range_m: f64,
    pub reached_min_soc: bool,
    /// Energy out of the battery's terminals, net of what regeneration put
    /// back, J.
    pub battery_energy_j: f64,
    /// Energy regeneration put back into the battery, J.
    pub regenerated_energy_j: f64,
    /// Time in which the motor or battery could not meet the cycle, s.
    pub unmet_time_s: f64,
}

/// Runs `vehicle` on its motor over `drive_cycle`, repeated up to
/// `max_repeats` times, from its battery's maximum SOC.
pub fn run_electric_range(
    vehicle: &VehicleSpec,
    drive_cycle: &DriveCycle,
    max_repeats: u32,
) -> Result<ElectricRangeRun> {
    let (Some(motor_spec), Some(battery_spec)) = (&vehicle.motor, &vehicle.battery) else {
        return Err(Error::invalid("vehicle", &vehicle.name, "the electric range needs a [motor] and a [battery]"));
    };
    let motor = MotorParams::from_spec(motor_spec);
    let battery = BatteryParams::from_spec(battery_spec);
    let road_load = vehicle.road_load();
    let radius = vehicle.tires.rolling_radius_m;
    let duration = drive_cycle.duration_s() * f64::from(max_repeats);
    let shortest_step = drive_cycle.shortest_step_s();
    let mut run = ElectricRangeRun {
        history: History::new(&ELECTRIC_RANGE_SIGNALS, duration, shortest_step)?,
        range_m: 0.0,
        reached_min_soc: false,
        battery_energy_j: 0.0,
        regenerated_energy_j: 0.0,
        unmet_time_s: 0.0,
    };
    let mut state = BatteryState { soc: battery.soc_max };
    let mut time_offset = 0.0;
    'repeats: for _ in 0..max_repeats {
        for interval in cycle::intervals(drive_cycle, &road_load) {
            let speed = interval.mean_speed_mps;
            let motor_radps = speed / radius * motor.gear_ratio;
            let wheel_nm = if speed > 0.0 { interval.wheel_power_w / speed * radius } else { 0.0 };
            let asked_nm = if wheel_nm >= 0.0 {
                wheel_nm / (motor.gear_ratio * motor.gear_efficiency)
            } else {
                wheel_nm * motor.gear_efficiency / motor.gear_ratio
            };
            let limit = motor.max_torque_nm(motor_radps);
            let mut torque = asked_nm.clamp(-limit, limit);
            if asked_nm > limit {
                run.unmet_time_s += interval.step_s;
            }
            let mut power = if speed > 0.0 { motor.electrical_power_w(torque, motor_radps) } else { 0.0 };
            if power < -battery.max_power_w {
                // Regeneration limited by what the battery takes.
                power = -battery.max_power_w;
                torque = torque.max(-battery.max_power_w / motor_radps);
            }
            let current = match battery.current_for_power_a(state.soc, power) {
                Some(current) if current <= battery.max_discharge_current_a => current,
                _ => {
                    run.unmet_time_s += interval.step_s;
                    battery.max_discharge_current_a
                }
            };
            let terminal_power = battery.terminal_voltage_v(state.soc, current) * current;
            let soc_next = state.soc + battery.soc_rate_per_s(current) * interval.step_s;
            let distance_step = speed * interval.step_s;
            if soc_next <= battery.soc_min {
                let fraction = (state.soc - battery.soc_min) / (state.soc - soc_next);
                run.range_m += fraction * distance_step;
                run.battery_energy_j += fraction * terminal_power * interval.step_s;
                run.reached_min_soc = true;
                run.history.record(
                    time_offset + interval.start_time_s + fraction * interval.step_s,
                    &[run.range_m, speed, battery.soc_min, terminal_power, torque],
                );
                break 'repeats;
            }
            state.soc = soc_next;
            run.range_m += distance_step;
            run.battery_energy_j += terminal_power * interval.step_s;
            if terminal_power < 0.0 {
                run.regenerated_energy_j -= terminal_power * interval.step_s;
            }
            run.history
                .record(time_offset + interval.start_time_s, &[run.range_m, speed, state.soc, terminal_power, torque]);
        }
        time_offset += drive_cycle.duration_s();
    }
    Ok(run)
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;

    fn phev() -> VehicleSpec {
        VehicleSpec::builtin("pacifica-phev").expect("built-in").expect("valid")
    }

    #[test]
    fn a_steady_cruise_drains_the_battery_at_the_road_load_over_the_driveline() {
        // 20 m/s for 600 s: the battery gives P_elec(T_m, ω_m) all along.
        let vehicle = phev();
        let time: Vec<f64> = (0..=600).map(f64::from).collect();
        let cruise = DriveCycle::new("cruise", time, vec![20.0; 601], None).expect("valid");
        let run = run_electric_range(&vehicle, &cruise, 1).expect("runs");
        let motor = MotorParams::from_spec(vehicle.motor.as_ref().expect("motor"));
        let radius = vehicle.tires.rolling_radius_m;
        let force = vehicle.road_load().wheel_force_n(20.0, 0.0, 0.0);
        let torque = force * radius / (motor.gear_ratio * motor.gear_efficiency);
        let power = motor.electrical_power_w(torque, 20.0 / radius * motor.gear_ratio);
        assert_relative_eq!(run.battery_energy_j, power * 600.0, max_relative = 1e-9);
        assert_relative_eq!(run.range_m, 12_000.0, max_relative = 1e-12);
        assert!(!run.reached_min_soc);
        assert_eq!(run.unmet_time_s, 0.0);
    }

    #[test]
    fn udds_repeats_until_the_battery_is_down_to_its_minimum() {
        let udds = crate::cycle::builtin("udds").expect("built-in").expect("valid");
        let run = run_electric_range(&phev(), &udds, 20).expect("runs");
        assert!(run.reached_min_soc);
        let soc = run.history.column("battery_soc").expect("soc");
        assert!(soc.windows(2).all(|pair| pair[1] <= pair[0] + 1e-3), "regeneration only nudges it up");
        // 0.8 of 9.6 kWh out over tens of km.
        assert!((20_000.0..=120_000.0).contains(&run.range_m), "{} m", run.range_m);
        assert!(run.regenerated_energy_j > 0.0);
        // UDDS's hardest accelerations ask more than the battery's 100 A
        // (27.3 kW): the peaking source's job. With a stronger battery none
        // are unmet, so the motor's 67 kW is not what limits.
        assert!(run.unmet_time_s > 0.0);
        let mut strong = phev();
        let battery = strong.battery.as_mut().expect("battery");
        battery.max_discharge_current_a = 400.0;
        battery.max_power_w = 100_000.0;
        let unlimited = run_electric_range(&strong, &udds, 20).expect("runs");
        assert_eq!(unlimited.unmet_time_s, 0.0);
        // Capped intervals still count their distance but not the energy
        // they lacked, so the limited battery's range is the longer.
        assert!(unlimited.range_m < run.range_m);
    }

    #[test]
    fn a_conventional_vehicle_has_no_electric_range() {
        let stock = VehicleSpec::builtin("pacifica-stock").expect("built-in").expect("valid");
        let udds = crate::cycle::builtin("udds").expect("built-in").expect("valid");
        assert!(run_electric_range(&stock, &udds, 1).is_err());
    }
}
