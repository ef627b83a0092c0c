//! The all-electric range by the backward range simulator of the
//! thesis's section 5.2.1 (Fig. 5.2): the cycle is driven backward in EV
//! mode (sim::run_backward) and repeated, each repeat starting where the
//! last left the battery and ultracapacitor, until the range ends.
//!
//! The range ends at whichever comes first (D31):
//! - the battery reaches its SOC_min: the distance is interpolated to the
//!   crossing within its interval;
//! - the trace is missed: an interval the motor and bus could not power
//!   (SAE J1711's rule for the end of a charge-depleting test). Its
//!   distance is not counted.
//!
//! Every limit of the backward run holds here: the motor's envelope and
//! minimum regeneration speed, the battery's current and power limits both
//! ways, and the ultracapacitor's floor.

use super::backward::{run_backward, BackwardRecord, InitialCharge};
use crate::cycle::DriveCycle;
use crate::error::{Error, Result};
use crate::results::Recorder;
use crate::vehicle::Vehicle;

crate::record! {
    /// One row per cycle interval over all repeats.
    pub struct RangeRecord {
        pub distance_m: f64,
        pub speed_mps: f64,
        pub battery_soc: f64,
        pub ultracapacitor_soc: f64,
        pub motor_electrical_power_w: f64,
        pub motor_torque_nm: f64,
    }
}

/// Why the range ended.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum RangeEnd {
    /// The battery reached its minimum SOC.
    MinimumSoc,
    /// An interval could not be powered.
    TraceMissed,
    /// Neither, within the repeats allowed.
    NotReached,
}

/// What an electric-range run found.
#[derive(Debug, Clone)]
pub struct ElectricRangeRun {
    pub records: Recorder<RangeRecord>,
    /// Distance at which the range ended, m (all that was driven if it did not).
    pub range_m: f64,
    pub end: RangeEnd,
    /// Energy out of the battery's terminals, net of what regeneration put
    /// back, up to the end, J.
    pub battery_energy_j: f64,
    /// Energy the motor fed back into the bus, up to the end, J.
    pub regenerated_energy_j: f64,
    pub repeats_count: u32,
}

/// Runs `vehicle` in EV mode over `drive_cycle`, repeated up to
/// `max_repeats` times, from both sources full.
pub fn run_electric_range(vehicle: &Vehicle, drive_cycle: &DriveCycle, max_repeats: u32) -> Result<ElectricRangeRun> {
    // The all-electric range is EV mode's by definition.
    let vehicle = &vehicle.in_ev_mode();
    let Some(bus) = vehicle.powertrain.bus() else {
        return Err(Error::invalid(
            "driveline.layout",
            format!("vehicle {}", vehicle.name),
            format!(
                "the electric-range analysis needs a motor and a battery; a {} has none",
                vehicle.powertrain.name()
            ),
        ));
    };
    let duration = drive_cycle.duration_s() * f64::from(max_repeats);
    let mut run = ElectricRangeRun {
        records: Recorder::new(duration, drive_cycle.shortest_step_s(), "cycle time step")?,
        range_m: 0.0,
        end: RangeEnd::NotReached,
        battery_energy_j: 0.0,
        regenerated_energy_j: 0.0,
        repeats_count: 0,
    };
    let soc_min = bus.battery.soc_min;
    let mut charge = InitialCharge::full(bus);
    let mut time_offset = 0.0;
    for _ in 0..max_repeats {
        let repeat = run_backward(vehicle, drive_cycle, Some(charge))?;
        run.repeats_count += 1;
        let electrical = repeat.electrical.expect("a vehicle with a bus has an electrical run");
        let mut soc_before = charge.battery_soc;
        for (time, row) in repeat.records.time_s().iter().zip(repeat.records.rows()) {
            if row.unmet_power_w > 0.0 {
                run.end = RangeEnd::TraceMissed;
                return Ok(run);
            }
            let step = interval_s(drive_cycle, *time);
            // The share of the interval before the SOC reaches its minimum.
            let fraction = if row.battery_soc <= soc_min {
                ((soc_before - soc_min) / (soc_before - row.battery_soc)).clamp(0.0, 1.0)
            } else {
                1.0
            };
            run.range_m += fraction * row.speed_mps * step;
            run.battery_energy_j += fraction * row.battery_power_w * step;
            run.regenerated_energy_j += fraction * (-row.motor_electrical_power_w).max(0.0) * step;
            if fraction < 1.0 || row.battery_soc <= soc_min {
                run.end = RangeEnd::MinimumSoc;
                run.records.record(time_offset + time, range_row(row, run.range_m, soc_min));
                return Ok(run);
            }
            soc_before = row.battery_soc;
            run.records.record(time_offset + time, range_row(row, run.range_m, row.battery_soc));
        }
        charge = InitialCharge {
            battery_soc: electrical.end.battery.soc,
            ultracapacitor_soc: electrical.end.ultracapacitor_soc(bus),
        };
        time_offset += drive_cycle.duration_s();
    }
    Ok(run)
}

/// The length of the cycle interval that starts at `time_s`, s.
fn interval_s(drive_cycle: &DriveCycle, time_s: f64) -> f64 {
    let time = drive_cycle.time_s();
    let next = time.partition_point(|t| *t <= time_s).min(time.len() - 1);
    time[next] - time_s
}

fn range_row(row: &BackwardRecord, distance_m: f64, battery_soc: f64) -> RangeRecord {
    RangeRecord {
        distance_m,
        speed_mps: row.speed_mps,
        battery_soc,
        ultracapacitor_soc: row.ultracapacitor_soc,
        motor_electrical_power_w: row.motor_electrical_power_w,
        motor_torque_nm: row.motor_torque_nm,
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::config::vehicle::VehicleSpec;

    fn udds() -> DriveCycle {
        crate::cycle::builtin("udds").expect("built-in").expect("valid")
    }

    #[test]
    fn udds_repeats_until_the_battery_is_down_to_its_minimum() {
        let run = run_electric_range(&Vehicle::builtin("pacifica-phev").expect("built-in"), &udds(), 20).expect("runs");
        assert_eq!(run.end, RangeEnd::MinimumSoc);
        let soc = run.records.series(|row| row.battery_soc);
        assert!(soc.windows(2).all(|pair| pair[1] <= pair[0] + 1e-3), "regeneration only nudges it up");
        assert!((20_000.0..=120_000.0).contains(&run.range_m), "{} m", run.range_m);
        assert!(run.regenerated_energy_j > 0.0);
        let last = soc.last().copied().expect("rows");
        assert!((last - 0.2).abs() < 1e-12);
    }

    /// Regression: the range simulator enforced only the battery's current
    /// limit, not its 27.3 kW power limit, and counted the distance of the
    /// intervals it could not power.
    #[test]
    fn a_battery_alone_misses_the_trace_at_udds_first_hard_acceleration() {
        let mut spec = VehicleSpec::builtin("pacifica-phev").expect("built-in").expect("valid");
        spec.ultracapacitor = None;
        spec.dcdc = None;
        let vehicle = Vehicle::from_spec(&spec).expect("valid");
        let run = run_electric_range(&vehicle, &udds(), 20).expect("runs");
        assert_eq!(run.end, RangeEnd::TraceMissed);
        assert!(run.range_m < 12_000.0, "within the first cycle: {} m", run.range_m);
        let peak = run.records.rows().iter().map(|row| row.motor_electrical_power_w).fold(0.0, f64::max);
        assert!(peak <= 27_300.0 + 1e-6, "{peak} W over the battery's limit");
    }

    #[test]
    fn a_conventional_vehicle_has_no_electric_range() {
        let error = run_electric_range(&Vehicle::builtin("pacifica-stock").expect("built-in"), &udds(), 1)
            .expect_err("refused");
        assert!(error.to_string().contains("electric-range"), "{error}");
    }
}
