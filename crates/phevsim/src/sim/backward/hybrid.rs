//! The backward run of the through-the-road hybrid under its controls, in
//! every mode. In each interval, from the cycle's request F = T_w/r:
//! 1. limits: what the bus gives and takes, so, for a driving request, what
//!    the motor can drive with and, braking or where the supervisor's command
//!    would have the motor generate, regenerate; the gear, from the schedule
//!    at the request's share of the engine's best wheel power; the engine's
//!    window in that gear at eq. 6.2's tolerated BSFC, where the supervisor
//!    reads it;
//! 2. the supervisor's tick (control::hybrid): engine on or off, and the
//!    split of a driving request;
//! 3. braking, the regenerative-braking controller (control::regen) shares
//!    the demand between the motor and the friction brakes;
//! 4. the motor's point is solved first; the engine gives the rest of a
//!    driving request (with kick-down), so the two always add to the
//!    request where they can; the bus meets the motor's power.
//!
//! What depends on the cycle alone (the request, the motor's rolling speed,
//! the rear tires' slip stiffness) is worked out a block of intervals ahead
//! of the stateful loop ([`super::for_each_block`]).
//!
//! An engine that is off burns nothing and is declutched; a start costs the
//! controls' start fuel. Nothing here allocates after the recorder is made.

use super::{
    account_motor, audit_engine, audit_motor, book_unmet, driving_with_kick_down, BackwardRecord, BackwardRun,
    ElectricalRun, EnginePowers, StiffnessMemo, Unpowered,
};
use crate::control::hybrid::{HybridObservation, HybridState};
use crate::control::pps::PpsObservation;
use crate::control::shift_logic::ShiftState;
use crate::cycle::{DriveCycle, Interval};
use crate::electric::{BusParams, BusState};
use crate::vehicle::{
    motor_drive_force_n, motor_regenerate_force_n, EngineDrive, HybridControls, MotorDrive, SlipStiffness, Vehicle,
};

/// The hybrid's powertrain, borrowed from its vehicle.
pub(super) struct Parts<'a> {
    pub engine: &'a EngineDrive,
    pub motor: &'a MotorDrive,
    pub bus: &'a BusParams,
    pub controls: &'a HybridControls,
}

/// What an interval asks of the hybrid, from the cycle and the car alone,
/// worked out ahead of the stateful loop (super::for_each_block).
#[derive(Debug, Clone, Copy, Default)]
struct HybridDemand {
    interval: Interval,
    /// F = T_w/r, N (0 at rest).
    request_n: f64,
    /// At the wheels' rolling speed v̄/r, rad/s.
    motor_radps: f64,
    /// Moving, what the rear tires slip by under the motor's force; at rest
    /// none is worked out. The front tires' is worked out in the loop, only
    /// where the engine drives (22 s of UDDS in blend mode).
    rear: SlipStiffness,
}

pub(super) fn through_the_road(
    vehicle: &Vehicle,
    parts: &Parts<'_>,
    start: BusState,
    drive_cycle: &DriveCycle,
    run: &mut BackwardRun,
) {
    let Parts { engine, motor, bus, controls } = *parts;
    let radius = motor.rolling_radius_m;
    let mut state = start;
    let mut shift = ShiftState::default();
    let mut supervisor = HybridState::default();
    let mut pps_levels = None;
    let mut electrical = ElectricalRun::starting(start);
    // The cycle's intervals are mostly alike: one leakage decay for each run of them.
    let mut held = bus.held_interval(drive_cycle.shortest_step_s());
    // Where the SOC lay on the battery's tables last interval (none yet).
    let mut soc_cell = usize::MAX;
    let mut rear_stiffness = StiffnessMemo::new(vehicle, &motor.wheels);
    let demand = |interval: Interval| {
        let speed = interval.mean_speed_mps;
        let moving = speed > 0.0;
        HybridDemand {
            interval,
            request_n: if moving { interval.wheel_power_w / speed } else { 0.0 },
            motor_radps: motor.motor_speed_radps(speed / radius),
            rear: if moving { rear_stiffness.at(interval.acceleration_mps2) } else { SlipStiffness::default() },
        }
    };
    super::for_each_block(vehicle, drive_cycle, demand, |block| {
        for &HybridDemand { interval, request_n, motor_radps, rear } in block {
            let (speed, step, acceleration) = (interval.mean_speed_mps, interval.step_s, interval.acceleration_mps2);
            let (battery_soc, ultracapacitor_soc) = (state.battery.soc, state.ultracapacitor_soc(bus));
            let mut sources = PpsObservation { speed_mps: speed, battery_soc, ultracapacitor_soc, demand_w: 0.0 };
            bus.renew_held_interval(&mut held, step);
            let (physical, cell) = bus.limits_from_cell(&state, &held, soc_cell);
            soc_cell = cell;
            let levels = controls.pps.levels(pps_levels, &sources);
            let limits = controls.pps.limits(&physical, levels);
            // Asked for no driving force (braking, at rest), the tick does not
            // read what the motor could drive with (control::hybrid's proptest).
            let motor_drive_n = if request_n > 0.0 {
                motor_drive_force_n(motor, motor_radps, motor.most_driving_torque_nm(motor_radps, &limits))
            } else {
                0.0
            };
            // From full charge the regenerating end is a solve: driving, it is
            // worked out only where the supervisor's command would regenerate.
            let most_braking = || motor.most_braking_torque_nm(motor_radps, &limits);
            let regenerate_n = || motor_regenerate_force_n(motor, speed, motor_radps, most_braking);
            let braking = request_n < 0.0;
            // Not worked out (infinite) unless braking.
            let motor_regenerate_n = if braking { regenerate_n() } else { f64::INFINITY };
            let pedal = engine.schedule_pedal_fraction(interval.wheel_power_w, speed, shift.gear);
            shift = engine.schedule.tick(shift, step, speed, pedal);
            // `reads_engine_window` is false braking too; asking `braking`
            // first, which the loop holds already, lays the loop out better:
            // without it 1.827 M instructions a blend-mode UDDS run, not 1.817 M.
            let reads_window = !braking
                && controls.supervisor.reads_engine_window(&supervisor, battery_soc, speed, (request_n, motor_drive_n));
            let window = reads_window.then(|| {
                let ratio = controls.supervisor.bsfc_ratio(&supervisor, battery_soc, ultracapacitor_soc);
                controls.engine_window(engine, shift.gear, speed, ratio)
            });
            let observation = HybridObservation {
                speed_mps: speed,
                battery_soc,
                ultracapacitor_soc,
                request_n,
                motor_drive_n,
                motor_regenerate_n,
                engine: window,
            };
            let (command, next) = if braking {
                controls.supervisor.tick(supervisor, step, &observation)
            } else {
                controls.supervisor.tick_unless_regenerating(supervisor, step, &observation).unwrap_or_else(|| {
                    let limited = HybridObservation { motor_regenerate_n: regenerate_n(), ..observation };
                    controls.supervisor.tick(supervisor, step, &limited)
                })
            };
            supervisor = next;
            let motor_target_n = if braking {
                -controls.regen.split(-request_n, motor_regenerate_n).regenerative_n
            } else {
                command.motor_n
            };
            // The rear tires slip by the motor's force, the front by the engine's.
            // At rest no force reaches the ground, and no stiffness was worked out.
            let rear_slip = if speed > 0.0 { rear.slip_ratio(&motor.wheels, motor_target_n) } else { 0.0 };
            let motor_point = motor.backward(motor_target_n * radius, speed * (1.0 + rear_slip), acceleration, &limits);
            let motor_n = motor_point.wheel_torque_nm / radius;
            let engine_n = if command.engine_on { (request_n - motor_n).max(0.0) } else { 0.0 };
            let engine_point = match (command.engine_on, engine_n > 0.0) {
                (false, _) => None,
                (true, true) => {
                    let front_slip = vehicle.slip_ratio(&engine.wheels, engine_n, acceleration);
                    let wheel_speed = speed * (1.0 + front_slip);
                    Some(driving_with_kick_down(engine, &mut shift, engine_n * radius, wheel_speed, acceleration))
                }
                (true, false) => Some(engine.not_driving(shift.gear, speed)),
            };
            let fuel_rate = engine_point.map_or(0.0, |point| engine.fuel_rate_kg_per_s(&point));
            let start_fuel_kg = if command.started { controls.engine_start_fuel_kg } else { 0.0 };
            run.fuel_kg += fuel_rate * step + start_fuel_kg;
            run.energy.engine_loss_j += start_fuel_kg * engine.engine.lower_heating_value_j_per_kg;
            if command.engine_on {
                run.engine_on_time_s += step;
            }
            if command.started {
                run.engine_starts_count += 1;
            }
            if let Some(point) = engine_point {
                let power = point.engine_torque_nm * point.engine_speed_radps;
                if power > 0.0 {
                    run.engine_work_j += power * step;
                    run.fuel_energy_j += fuel_rate * step * engine.engine.lower_heating_value_j_per_kg;
                }
            }
            sources.demand_w = motor_point.electrical_power_w;
            let (_, flow, next) = controls.pps.tick(bus, (&state, &physical), levels, &sources, step);
            pps_levels = Some(next);
            let met = account_motor(&mut electrical, &motor_point, &flow, step);
            let unpowered = Unpowered::of(motor_n * speed, met);
            // Braking the motor does not take, or the bus cannot power, goes to
            // the friction brakes.
            let braking_n = (-request_n).max(0.0);
            let regenerative_n = (-motor_n).clamp(0.0, braking_n);
            let friction_power = (braking_n - regenerative_n) * speed + unpowered.braking_w;
            let regenerative_power = met * regenerative_n * speed;
            let engine_short = engine_point.is_some_and(|point| !point.met);
            let motor_short = !command.engine_on && request_n > motor_n;
            let shortfall_n = if engine_short || motor_short { (request_n - motor_n).max(0.0) } else { 0.0 };
            let shortfall = shortfall_n * speed + unpowered.lacking_w;
            let unmet_power = book_unmet(run, shortfall, interval.wheel_power_w, step);
            run.friction_brake_energy_j += friction_power * step;
            run.regenerative_brake_energy_j += regenerative_power * step;
            let energy = &mut run.energy;
            energy.road_work_j += interval.wheel_power_w * step;
            energy.friction_brake_j += friction_power * step;
            audit_motor(energy, &motor_point, met, motor_n * speed, step);
            if let Some(point) = engine_point {
                let given_w = if engine_short { 0.0 } else { engine_n * speed };
                let crank_w = point.engine_torque_nm * point.engine_speed_radps;
                let powers = EnginePowers { crank_w, accessory_w: point.accessory_w, ground_w: given_w };
                audit_engine(energy, &engine.engine, fuel_rate, powers, step);
            }
            state = bus.advance_over(&state, &flow, &held, &mut electrical.accounts);
            let (gear, engine_speed, engine_torque) = engine_point
                .map_or((0.0, 0.0, 0.0), |point| (point.gear as f64, point.engine_speed_radps, point.engine_torque_nm));
            run.distance_m += speed * step;
            run.records.record_step(
                interval.start_time_s,
                BackwardRecord {
                    speed_mps: speed,
                    acceleration_mps2: acceleration,
                    wheel_torque_nm: request_n * radius,
                    gear_index: gear,
                    engine_speed_radps: engine_speed,
                    engine_torque_nm: engine_torque,
                    throttle_fraction: engine_point.map_or(0.0, |point| point.throttle_fraction),
                    converter_speed_ratio: engine_point.map_or(0.0, |point| point.speed_ratio),
                    fuel_rate_kg_per_s: fuel_rate,
                    fuel_used_kg: run.fuel_kg,
                    motor_speed_radps: motor_point.speed_radps,
                    motor_torque_nm: motor_point.torque_nm,
                    motor_electrical_power_w: motor_point.electrical_power_w,
                    friction_brake_power_w: friction_power,
                    regenerative_brake_power_w: regenerative_power,
                    engine_on_flag: if command.engine_on { 1.0 } else { 0.0 },
                    unmet_power_w: unmet_power,
                    distance_m: run.distance_m,
                    ..BackwardRecord::default()
                }
                .with_bus(bus, &state, &flow),
            );
        }
    });
    electrical.end = state;
    run.energy.close_fuel(run.fuel_kg, engine.engine.lower_heating_value_j_per_kg);
    run.energy.close_bus(bus, &electrical);
    run.electrical = Some(electrical);
}
