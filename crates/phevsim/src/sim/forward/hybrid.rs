//! One forward tick of the through-the-road hybrid under its controls
//! (vehicle::HybridControls), in every mode:
//! 1. limits: the bus's, so what the motor can drive with and regenerate
//!    (none while a rear wheel's ABS releases); the engine's window in its
//!    gear at eq. 6.2's tolerated BSFC, where the request or the
//!    supervisor reads it;
//! 2. the request of eq. 6.1, T_req = pedal·T_max, with T_max the most the
//!    machines the mode permits could give (the motor alone before EV mode
//!    ends; the engine's full load in its gear and the motor's envelope
//!    otherwise); braking, the pedal asks that share of the friction
//!    brakes' full force;
//! 3. the supervisor's tick (control::hybrid), or braking the regenerative
//!    brake's split (control::regen): the motor's force, and each axle's
//!    friction force as a pedal at each wheel;
//! 4. the engine, on, follows its share through a throttle
//!    (vehicle::ConventionalDriveline) and, off, is declutched; the motor
//!    follows its share with its lag, the bus meeting its power.
//!
//! The selector in neutral idles the inverter and declutches the engine.

use super::{drive_motor, MotorLimits, PpsTick, Workspace};
use crate::control::abs::AbsPhase;
use crate::control::hybrid::{HybridObservation, HybridState, OperatingMode};
use crate::control::pps::{PpsLevels, PpsObservation};
use crate::electric::BusParams;
use crate::vehicle::{motor_force_range_n, EngineDrive, HybridControls, MotorDrive, Vehicle};

/// The supervisor's state and the hybrid's accounts over a run.
#[derive(Debug, Clone, Copy, Default)]
pub(super) struct HybridWork {
    pub supervisor: HybridState,
    pub pps_levels: Option<PpsLevels>,
    pub start_fuel_kg: f64,
    pub engine_on_time_s: f64,
    pub engine_starts_count: u32,
}

/// The hybrid, borrowed from its vehicle.
pub(super) struct Parts<'a> {
    pub vehicle: &'a Vehicle,
    pub engine: &'a EngineDrive,
    pub motor: &'a MotorDrive,
    pub bus: &'a BusParams,
    pub controls: &'a HybridControls,
    /// The friction brakes' torque at full pressure, all wheels, N·m.
    pub full_brake_nm: f64,
}

/// What this tick reads.
pub(super) struct Tick<'a> {
    pub period_s: f64,
    pub time_s: f64,
    /// Accelerator > 0, brake < 0.
    pub pedal: f64,
    pub neutral: bool,
    pub speed_mps: f64,
    pub state: &'a [f64],
}

/// Drive torques, driveline inertias and friction pedals at each wheel.
type Commands = ([f64; 4], [f64; 4], [f64; 4]);

pub(super) fn tick(parts: &Parts<'_>, work: &mut Workspace, tick: &Tick<'_>) -> Commands {
    let Parts { vehicle, engine, motor, bus, controls, full_brake_nm } = *parts;
    let (period, pedal, speed) = (tick.period_s, tick.pedal, tick.speed_mps);
    let radius = motor.rolling_radius_m;
    let rear_wheel_radps = motor.wheels.speed_radps(tick.state);
    let front_wheel_radps = engine.wheels.speed_radps(tick.state);
    let motor_radps = motor.motor_speed_radps(rear_wheel_radps);
    let bus_state = work.bus.expect("a hybrid has a bus");
    let (battery_soc, ultracapacitor_soc) = (bus_state.battery.soc, bus_state.ultracapacitor_soc(bus));
    let sources = PpsObservation { speed_mps: speed, battery_soc, ultracapacitor_soc, demand_w: 0.0 };
    let physical = work.bus_limits(bus, period);
    let levels = controls.pps.levels(work.hybrid.pps_levels, &sources);
    work.hybrid.pps_levels = Some(levels);
    let limits = controls.pps.limits(&physical, levels);
    let rear_abs = work.brakes.wheels[2..].iter().any(|wheel| wheel.phase == AbsPhase::Release);
    let range_nm = motor.torque_range_nm(motor_radps, &limits);
    let (motor_drive_n, motor_regenerate_n) = motor_force_range_n(motor, speed, motor_radps, range_nm);
    let motor_regenerate_n = if rear_abs || tick.neutral { 0.0 } else { motor_regenerate_n };
    let driveline = work.driveline.as_mut().expect("a hybrid has an engine");
    let supervisor = &controls.supervisor;
    let motor_most_n = motor.wheel_torque_nm(motor.motor.max_torque_nm(motor_radps), motor_radps) / radius;
    let electric_only = supervisor.mode == OperatingMode::Ev && !work.hybrid.supervisor.sustaining;
    let request_for = |most_n: f64| if tick.neutral { 0.0 } else { pedal.max(0.0) * most_n };
    // The pedal's scale reads the window too, unless the car is electric
    // only, whose request the motor's scale gives.
    let asked = (request_for(motor_most_n), motor_drive_n);
    let window = (!electric_only || supervisor.reads_engine_window(&work.hybrid.supervisor, battery_soc, speed, asked))
        .then(|| {
            let ratio = supervisor.bsfc_ratio(&work.hybrid.supervisor, battery_soc, ultracapacitor_soc);
            controls.engine_window(engine, driveline.state.shift.gear, speed, ratio)
        });
    let most_n = match window {
        Some(window) if !electric_only => motor_most_n + window.full_load_n,
        _ => motor_most_n,
    };
    let request_n = request_for(most_n);
    let observation = HybridObservation {
        speed_mps: speed,
        battery_soc,
        ultracapacitor_soc,
        request_n,
        motor_drive_n,
        motor_regenerate_n,
        engine: window,
    };
    let (command, next) = supervisor.tick(work.hybrid.supervisor, period, &observation);
    work.hybrid.supervisor = next;
    let engine_on = command.engine_on && !tick.neutral;
    // Braking: the regenerative brake shares the pedal's demand.
    let mut friction_pedal = [0.0; 4];
    let motor_force_n = if pedal < 0.0 {
        let demand_n = (-pedal).min(1.0) * full_brake_nm / radius;
        let split = controls.regen.split(demand_n, motor_regenerate_n);
        let per_pressure = vehicle.brakes.torque_per_pressure_nm_per_pa;
        let full_pa = vehicle.brakes.max_pressure_pa;
        for (wheel, share) in friction_pedal.iter_mut().enumerate() {
            let axle_n = if wheel < 2 { split.friction.front_n } else { split.friction.rear_n };
            *share = (0.5 * axle_n * radius / (per_pressure[wheel] * full_pa)).clamp(0.0, 1.0);
        }
        -split.regenerative_n
    } else if tick.neutral {
        0.0
    } else {
        command.motor_n
    };
    let motor_command_nm = if motor_force_n == 0.0 && tick.neutral {
        0.0
    } else {
        motor.torque_for_wheel_nm(motor_force_n * radius, motor_radps)
    };
    let point = drive_motor(
        work,
        motor,
        bus,
        Some(PpsTick { controller: &controls.pps, sources, physical: &physical, levels }),
        motor_command_nm,
        motor_radps,
        MotorLimits { bus: &limits, torque_range_nm: range_nm },
        period,
    );
    let driveline = work.driveline.as_mut().expect("a hybrid has an engine");
    if command.started && engine_on {
        driveline.start();
        work.hybrid.start_fuel_kg += controls.engine_start_fuel_kg;
        work.hybrid.engine_starts_count += 1;
    }
    let output = if engine_on {
        work.hybrid.engine_on_time_s += period;
        let gear = driveline.state.shift.gear;
        let throttle = driveline.throttle_for_force(command.engine_n);
        let output = driveline.tick(period, throttle, front_wheel_radps, speed);
        if driveline.state.shift.gear > gear && work.upshift_times_s.len() < work.upshift_times_s.capacity() {
            work.upshift_times_s.push(tick.time_s);
        }
        output
    } else {
        driveline.tick_off(period, front_wheel_radps, speed)
    };
    let row = &mut work.row;
    row.gear_index = driveline.state.shift.gear as f64;
    row.engine_on_flag = if engine_on { 1.0 } else { 0.0 };
    row.engine_speed_radps = driveline.state.engine.speed_radps;
    row.engine_torque_nm = output.engine_torque_nm;
    row.fuel_used_kg = driveline.state.fuel_kg + work.hybrid.start_fuel_kg;
    super::record_driveline_energy(row, driveline);
    let mut drive_torque_nm = engine.wheels.split(output.wheel_torque_nm);
    let mut inertia_kgm2 = engine.wheels.split(output.reflected_inertia_kgm2);
    let rear_torque = motor.wheels.split(point.wheel_torque_nm);
    let rear_inertia = motor.wheels.split(motor.reflected_inertia_kgm2());
    for wheel in 0..4 {
        drive_torque_nm[wheel] += rear_torque[wheel];
        inertia_kgm2[wheel] += rear_inertia[wheel];
    }
    (drive_torque_nm, inertia_kgm2, friction_pedal)
}
