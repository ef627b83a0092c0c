//! The backward run of the conventional car: in each interval the shift
//! logic picks the gear from v̄ and the driver's pedal, the wheel power
//! asked over the most any gear could give at v̄, one tick per interval;
//! when the engine cannot make the torque, lower gears are tried
//! (kick-down); the engine's point and fuel follow (vehicle::EngineDrive);
//! braking, the friction brakes take the torque.
//!
//! Only the gear runs from one interval to the next, so each block of
//! demands is done in passes: the shift ticks of a chunk of intervals, then
//! their engine points, and once the block's points are in hand, their
//! accounts. The points of a chunk do not wait on one another, so the
//! converter's and the map's chains of divisions of one interval overlap
//! the next's and the ticks' (docs/PERFORMANCE.md). A kick-down changes
//! the gear the later ticks start from, so the chunk's ticks after it are
//! done again. The run is bit for bit the one a tick and a point an
//! interval, in time order, gives (a test holds it so).

use super::{audit_engine, driving_with_kick_down, for_each_demand_block, BackwardRecord, BackwardRun};
use super::{EnginePowers, WheelDemand, DEMAND_BLOCK};
use crate::control::shift_logic::ShiftState;
use crate::cycle::DriveCycle;
use crate::vehicle::{EngineDrive, EngineOperatingPoint, Vehicle};

/// How many intervals' ticks are done ahead of their points: after a
/// kick-down the rest of them are done again, so the fewer the cheaper a
/// kick-down. On the stock car over UDDS, 4 to 12 ran alike, 16 and more
/// slower, the whole block of 64 slower than no chunks at all
/// (docs/PERFORMANCE.md).
const SCHEDULE_CHUNK: usize = 8;

/// An interval's engine point and its fuel rate, kg/s.
type FuelledPoint = (EngineOperatingPoint, f64);

pub(super) fn conventional(vehicle: &Vehicle, drive: &EngineDrive, drive_cycle: &DriveCycle, run: &mut BackwardRun) {
    let radius = drive.rolling_radius_m;
    let mut shift = ShiftState::default();
    // At rest (+0 m/s) the engine idles against the standing turbine: the
    // point and its fuel depend on the gear alone, so are worked out again
    // only when the gear changes.
    let mut at_rest: Option<FuelledPoint> = None;
    let mut points = [(EngineOperatingPoint::default(), 0.0); DEMAND_BLOCK];
    // Driving, the engine's wheels turn faster than the road by their slip;
    // braking, the friction brakes take the torque and they do not slip.
    let slipping_force_n = |wheel_nm: f64| wheel_nm.max(0.0) / radius;
    for_each_demand_block(vehicle, &drive.wheels, radius, drive_cycle, slipping_force_n, |demands| {
        let points = &mut points[..demands.len()];
        shift = engine_points(drive, shift, demands, points, &mut at_rest);
        for (demand, (point, fuel_rate)) in demands.iter().zip(points.iter()) {
            account(drive, demand, point, *fuel_rate, run);
        }
    });
    run.energy.close_fuel(run.fuel_kg, drive.engine.lower_heating_value_j_per_kg);
}

/// The engine's point and fuel rate in each interval of `demands`, the
/// shift logic starting from `shift`. Returns the logic's state after the
/// last interval.
fn engine_points(
    drive: &EngineDrive,
    mut shift: ShiftState,
    demands: &[WheelDemand],
    points: &mut [FuelledPoint],
    at_rest: &mut Option<FuelledPoint>,
) -> ShiftState {
    let mut shifts = [ShiftState::default(); SCHEDULE_CHUNK];
    let mut from = 0;
    while from < demands.len() {
        let to = demands.len().min(from + SCHEDULE_CHUNK);
        let shifts = &mut shifts[..to - from];
        schedule(drive, shift, &demands[from..to], shifts);
        let done = points_in_gear(drive, &demands[from..to], shifts, &mut points[from..to], at_rest);
        shift = shifts[done - 1];
        from += done;
    }
    shift
}

/// The shift logic's state after each interval's tick, from `shift`,
/// before any kick-down.
fn schedule(drive: &EngineDrive, mut shift: ShiftState, demands: &[WheelDemand], shifts: &mut [ShiftState]) {
    for (demand, slot) in demands.iter().zip(shifts) {
        let interval = &demand.interval;
        let speed = interval.mean_speed_mps;
        let pedal = drive.schedule_pedal_fraction(interval.wheel_power_w, speed, shift.gear);
        shift = drive.schedule.tick(shift, interval.step_s, speed, pedal);
        *slot = shift;
    }
}

/// The engine's point in each interval's scheduled gear, up to and with
/// the first kick-down, which leaves its lower gear in `shifts`. Returns
/// how many intervals it did (at least one, if there are any).
fn points_in_gear(
    drive: &EngineDrive,
    demands: &[WheelDemand],
    shifts: &mut [ShiftState],
    points: &mut [FuelledPoint],
    at_rest: &mut Option<FuelledPoint>,
) -> usize {
    for (index, ((demand, shift), slot)) in demands.iter().zip(shifts.iter_mut()).zip(points).enumerate() {
        let WheelDemand { ref interval, wheel_nm, wheel_speed_mps } = *demand;
        let speed = interval.mean_speed_mps;
        let gear = shift.gear;
        *slot = if wheel_nm > 0.0 {
            let point = driving_with_kick_down(drive, shift, wheel_nm, wheel_speed_mps, interval.acceleration_mps2);
            (point, drive.fuel_rate_kg_per_s(&point))
        } else if speed.to_bits() == 0 {
            match *at_rest {
                Some((point, fuel_rate)) if point.gear == gear => (point, fuel_rate),
                _ => {
                    let point = drive.not_driving(gear, 0.0);
                    *at_rest.insert((point, drive.fuel_rate_kg_per_s(&point)))
                }
            }
        } else {
            let point = drive.not_driving(gear, speed);
            (point, drive.fuel_rate_kg_per_s(&point))
        };
        if shift.gear != gear {
            return index + 1;
        }
    }
    demands.len()
}

/// One interval's fuel, work, energy terms and record.
fn account(
    drive: &EngineDrive,
    demand: &WheelDemand,
    point: &EngineOperatingPoint,
    fuel_rate: f64,
    run: &mut BackwardRun,
) {
    let interval = &demand.interval;
    let speed = interval.mean_speed_mps;
    let engine = &drive.engine;
    run.fuel_kg += fuel_rate * interval.step_s;
    if !point.met {
        run.unmet_time_s += interval.step_s;
    }
    let engine_power = point.engine_torque_nm * point.engine_speed_radps;
    if engine_power > 0.0 {
        run.engine_work_j += engine_power * interval.step_s;
        run.fuel_energy_j += fuel_rate * interval.step_s * engine.lower_heating_value_j_per_kg;
    }
    let friction_power = (-interval.wheel_power_w).max(0.0);
    run.friction_brake_energy_j += friction_power * interval.step_s;
    let given_w = if point.met { interval.wheel_power_w.max(0.0) } else { 0.0 };
    let powers = EnginePowers { crank_w: engine_power, accessory_w: point.accessory_w, ground_w: given_w };
    audit_engine(&mut run.energy, engine, fuel_rate, powers, interval.step_s);
    let energy = &mut run.energy;
    energy.road_work_j += interval.wheel_power_w * interval.step_s;
    energy.friction_brake_j += friction_power * interval.step_s;
    let unmet_power = interval.wheel_power_w.max(0.0) - given_w;
    energy.unmet_work_j += unmet_power * interval.step_s;
    run.engine_on_time_s += interval.step_s;
    run.distance_m += speed * interval.step_s;
    run.records.record_step(
        interval.start_time_s,
        BackwardRecord {
            speed_mps: speed,
            acceleration_mps2: interval.acceleration_mps2,
            wheel_torque_nm: demand.wheel_nm,
            engine_on_flag: 1.0,
            gear_index: point.gear as f64,
            engine_speed_radps: point.engine_speed_radps,
            engine_torque_nm: point.engine_torque_nm,
            throttle_fraction: point.throttle_fraction,
            converter_speed_ratio: point.speed_ratio,
            fuel_rate_kg_per_s: fuel_rate,
            fuel_used_kg: run.fuel_kg,
            friction_brake_power_w: friction_power,
            unmet_power_w: unmet_power,
            distance_m: run.distance_m,
            ..BackwardRecord::default()
        },
    );
}
