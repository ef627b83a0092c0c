//! The forward run of any vehicle under any driver: at each control tick
//! the driver reads the plant and returns a pedal in [−1, 1] and a steer
//! angle; the powertrain turns the pedal into wheel torques (limits first,
//! then the solve), the brakes and ABS into brake torques; the plant
//! integrates with them held to the next tick.
//!
//! By layout:
//! - conventional: the accelerator is the throttle of the conventional
//!   driveline (vehicle::ConventionalDriveline) on the engine's wheels;
//! - electric, and through the road in EV mode: the engine (if any) is off
//!   and declutched, and the
//!   rear motor follows the pedal with its lag within the bus's limits; the
//!   brake pedal goes to the motor first and to the friction brakes for the
//!   rest (vehicle::MotorDrive::ev_command). The bus is advanced over the
//!   tick with its currents held (electric::bus).

use super::backward::{ElectricalRun, InitialCharge};
use super::{run_dynamic, DynamicOptions, DynamicRun};
use crate::chassis::{StateIndex as S, VehicleModel, VehiclePlant, WheelCommand};
use crate::control::abs::AbsPhase;
use crate::control::driver::TrackerState;
use crate::cycle::DriveCycle;
use crate::electric::{BusLimits, BusParams, BusState, HeldInterval};
use crate::error::Result;
use crate::results::Recorder;
use crate::vehicle::{BrakeSystem, ConventionalDriveline, MotorState, Powertrain, Vehicle};

/// The engine driveline's energy terms into a powertrain row.
fn record_driveline_energy(row: &mut PowertrainRecord, driveline: &ConventionalDriveline) {
    let energy = &driveline.state.energy;
    row.engine_work_j = energy.engine_work_j;
    row.driveline_loss_j = energy.converter_loss_j + energy.clutch_loss_j + energy.gearbox_loss_j;
    row.driveline_kinetic_energy_j = driveline.own_kinetic_energy_j();
    row.accessory_work_j = energy.accessory_j;
}

crate::record! {
    /// The powertrain's signals, at the plant's output instants, each a
    /// control tick's start: the commands, speeds, torques, currents and
    /// powers are the tick's (held over it); the fuel, the SOCs and the
    /// work since the start are through the tick's end, as the tick
    /// advances the powertrain's own states (as in the backward run's rows).
    pub struct PowertrainRecord {
        /// The driver's pedal: accelerator > 0, brake < 0.
        pub pedal_fraction: f64,
        pub gear_index: f64,
        pub engine_speed_radps: f64,
        pub engine_torque_nm: f64,
        pub fuel_used_kg: f64,
        pub motor_speed_radps: f64,
        pub motor_torque_nm: f64,
        pub motor_electrical_power_w: f64,
        pub battery_soc: f64,
        pub ultracapacitor_soc: f64,
        pub battery_current_a: f64,
        pub ultracapacitor_current_a: f64,
        /// Brake torque capacity over all four wheels.
        pub friction_brake_torque_nm: f64,
        /// 1 while the engine runs (always, for a conventional car).
        pub engine_on_flag: f64,
        /// The engine's brake work since the start (vehicle::DrivelineEnergy).
        pub engine_work_j: f64,
        /// The converter's, the clutches' and the gears' losses since the start.
        pub driveline_loss_j: f64,
        /// What turns in the engine's driveline apart from the wheels.
        pub driveline_kinetic_energy_j: f64,
        /// The accessories' work off the crankshaft since the start.
        pub accessory_work_j: f64,
    }
}

/// What the driver reads each tick.
#[derive(Debug, Clone, Copy)]
pub struct Observation<'a> {
    pub time_s: f64,
    pub speed_mps: f64,
    /// The plant's whole state (chassis::StateIndex).
    pub state: &'a [f64],
}

/// What the driver commands for the next tick.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct DriverCommand {
    /// Accelerator > 0, brake < 0, in [−1, 1].
    pub pedal_fraction: f64,
    /// Road-wheel steer angle, rad, positive left.
    pub steer_angle_rad: f64,
    /// The selector in neutral: the engine's driveline is declutched and
    /// the motor's inverter idles (its rotor still turns with the wheels).
    pub neutral: bool,
}

/// A driver: a pure tick with its own state.
pub trait Driver {
    fn tick(&mut self, period_s: f64, observation: &Observation<'_>) -> DriverCommand;

    /// The road's grade under the vehicle at this time (rise over run).
    fn grade_fraction(&self, _time_s: f64) -> f64 {
        0.0
    }
}

/// The thesis's reactive PID driver on a drive cycle (control::driver),
/// with the cycle's grade.
#[derive(Debug, Clone)]
pub struct CycleDriver<'a> {
    pub cycle: &'a DriveCycle,
    pub tracker: crate::control::driver::SpeedTracker,
    pub state: TrackerState,
}

impl<'a> CycleDriver<'a> {
    pub fn new(vehicle: &Vehicle, cycle: &'a DriveCycle) -> Self {
        CycleDriver { cycle, tracker: vehicle.driver, state: TrackerState::default() }
    }
}

impl Driver for CycleDriver<'_> {
    fn tick(&mut self, period_s: f64, observation: &Observation<'_>) -> DriverCommand {
        let (target, _) = self.cycle.sample_at(observation.time_s + self.tracker.preview_time_s);
        let (pedal, next) = self.tracker.tick(self.state, period_s, target, observation.speed_mps);
        self.state = next;
        DriverCommand { pedal_fraction: pedal, steer_angle_rad: 0.0, neutral: false }
    }

    fn grade_fraction(&self, time_s: f64) -> f64 {
        self.cycle.sample_at(time_s).1
    }
}

/// A pedal held from the start: 1 is full throttle, −1 a full-pedal stop.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct HeldPedal {
    pub pedal_fraction: f64,
    pub neutral: bool,
}

impl Driver for HeldPedal {
    fn tick(&mut self, _period_s: f64, _observation: &Observation<'_>) -> DriverCommand {
        DriverCommand { pedal_fraction: self.pedal_fraction, steer_angle_rad: 0.0, neutral: self.neutral }
    }
}

/// What a forward run leaves.
#[derive(Debug, Clone)]
pub struct ForwardRun {
    pub run: DynamicRun,
    pub powertrain: Recorder<PowertrainRecord>,
    pub fuel_kg: f64,
    pub abs_releases_count: u32,
    /// Time the engine ran and its starts (hybrids; 0 otherwise).
    pub engine_on_time_s: f64,
    pub engine_starts_count: u32,
    /// Times of the up-shifts, s, in order.
    pub upshift_times_s: Vec<f64>,
    /// Σ brake torque capacity·|ω_wheel| over the run, J.
    pub friction_brake_energy_j: f64,
    /// The motor's braking work at the wheels while it generates, J.
    pub regenerative_brake_energy_j: f64,
    pub electrical: Option<ElectricalRun>,
}

/// The powertrain's run-time state.
struct Workspace {
    /// The engine's driveline, where there is one.
    driveline: Option<ConventionalDriveline>,
    motor: MotorState,
    /// The motor's torque lag over a tick, kept from tick to tick.
    motor_decay: crate::lag::HeldDecay,
    bus: Option<BusState>,
    /// The bus's held tick and its leakage decay, kept from tick to tick.
    bus_interval: Option<HeldInterval>,
    /// Where the battery's SOC lay on its tables last tick (none yet).
    soc_cell: usize,
    electrical: Option<ElectricalRun>,
    brakes: BrakeSystem,
    upshift_times_s: Vec<f64>,
    friction_brake_energy_j: f64,
    regenerative_brake_energy_j: f64,
    /// The hybrid supervisor's state and accounts.
    hybrid: hybrid::HybridWork,
    row: PowertrainRecord,
}

impl Workspace {
    /// What the bus gives and takes over the next tick of `period_s`: the
    /// held tick renewed for it (which the bus's advance reads after), the
    /// battery's SOC found on its tables from where it lay last tick.
    fn bus_limits(&mut self, bus: &BusParams, period_s: f64) -> BusLimits {
        let (Some(state), Some(held)) = (&self.bus, &mut self.bus_interval) else {
            unreachable!("a vehicle with a motor has a bus")
        };
        bus.renew_held_interval(held, period_s);
        let (limits, cell) = bus.limits_from_cell(state, held, self.soc_cell);
        self.soc_cell = cell;
        limits
    }
}

/// A tick's PPS control: the controller, what it read, the sources'
/// physical limits and its levels.
struct PpsTick<'a> {
    controller: &'a crate::control::pps::PpsController,
    sources: crate::control::pps::PpsObservation,
    physical: &'a BusLimits,
    levels: crate::control::pps::PpsLevels,
}

/// What holds the motor this tick: the bus's limits and the torque range
/// they and the envelope give at the motor's speed.
struct MotorLimits<'a> {
    bus: &'a BusLimits,
    torque_range_nm: (f64, f64),
}

/// Commands the motor's torque for one tick: the inverter holds the lagged
/// torque inside the range; the bus meets its power over the tick held
/// where its limits were found ([`Workspace::bus_limits`]).
///
/// `pps` shares the power between the sources within their physical limits
/// (battery first without one); `limits` hold the motor.
#[allow(clippy::too_many_arguments)] // one tick's whole electrical context
fn drive_motor(
    work: &mut Workspace,
    motor: &crate::vehicle::MotorDrive,
    bus: &BusParams,
    pps: Option<PpsTick<'_>>,
    command_nm: f64,
    speed_radps: f64,
    limits: MotorLimits<'_>,
    period_s: f64,
) -> crate::vehicle::MotorOperatingPoint {
    let (Some(bus_state), Some(electrical), Some(held)) = (&mut work.bus, &mut work.electrical, &work.bus_interval)
    else {
        unreachable!("a vehicle with a motor has a bus")
    };
    let (lowest, highest) = limits.torque_range_nm;
    let decay = work.motor_decay.over(period_s, motor.motor.torque_time_constant_s);
    let lagged = crate::vehicle::MotorDrive::lagged(work.motor, command_nm, decay).torque_nm.clamp(lowest, highest);
    work.motor = MotorState { torque_nm: lagged };
    let point = crate::vehicle::MotorOperatingPoint {
        speed_radps,
        torque_nm: lagged,
        wheel_torque_nm: motor.wheel_torque_nm(lagged, speed_radps),
        electrical_power_w: motor.motor.electrical_power_w(lagged, speed_radps),
    };
    if lagged < 0.0 {
        let wheel_radps = speed_radps / motor.motor.gear_ratio;
        work.regenerative_brake_energy_j += (-point.wheel_torque_nm * wheel_radps).max(0.0) * period_s;
    }
    let demand_w = point.electrical_power_w;
    let flow = match pps {
        Some(PpsTick { controller, sources, physical, levels }) => {
            let observation = crate::control::pps::PpsObservation { demand_w, ..sources };
            let (_, flow, next) = controller.tick(bus, (bus_state, physical), levels, &observation, period_s);
            work.hybrid.pps_levels = Some(next);
            flow
        }
        None if demand_w == 0.0 => crate::electric::BusFlow::default(),
        None => bus.split(bus_state, limits.bus, demand_w, period_s),
    };
    super::backward::account_motor(electrical, &point, &flow, period_s);
    *bus_state = bus.advance_over(bus_state, &flow, held, &mut electrical.accounts);
    electrical.end = *bus_state;
    let row = &mut work.row;
    row.motor_speed_radps = speed_radps;
    row.motor_torque_nm = lagged;
    row.motor_electrical_power_w = point.electrical_power_w;
    row.battery_soc = bus_state.battery.soc;
    row.ultracapacitor_soc = bus_state.ultracapacitor_soc(bus);
    row.battery_current_a = flow.battery_current_a;
    row.ultracapacitor_current_a = flow.ultracapacitor_current_a;
    point
}

/// Drives `vehicle` on `model` under `driver` for the options' duration.
/// `charge` sets where a hybrid's stored energy starts (default: full);
/// `initial_speed_mps` where the vehicle does.
pub fn run_forward(
    vehicle: &Vehicle,
    driver: &mut impl Driver,
    model: VehicleModel,
    options: &DynamicOptions,
    initial_speed_mps: f64,
    charge: Option<InitialCharge>,
) -> Result<ForwardRun> {
    let mut plant = VehiclePlant::new(vehicle.chassis.clone(), vehicle.tire.clone(), model);
    let initial = plant.initial_state(initial_speed_mps);
    let period = options.control_period_s;
    let engine = vehicle.powertrain.engine();
    let bus_start = vehicle
        .powertrain
        .bus()
        .map(|bus| charge.unwrap_or_else(|| InitialCharge::full(bus)).state(bus))
        .transpose()?;
    let mut work = Workspace {
        driveline: engine.map(ConventionalDriveline::new),
        motor: MotorState::default(),
        motor_decay: crate::lag::HeldDecay::default(),
        bus: bus_start,
        bus_interval: vehicle.powertrain.bus().map(|bus| bus.held_interval(period)),
        soc_cell: usize::MAX,
        electrical: bus_start.map(ElectricalRun::starting),
        brakes: BrakeSystem::new(&vehicle.brakes, vehicle.abs),
        upshift_times_s: Vec::with_capacity(engine.map_or(0, |drive| drive.transmission.gear_count())),
        friction_brake_energy_j: 0.0,
        regenerative_brake_energy_j: 0.0,
        hybrid: hybrid::HybridWork::default(),
        row: PowertrainRecord::default(),
    };
    let full_brake_nm = vehicle.brakes.full_torque_nm();
    let mut records = Recorder::new(options.duration_s, options.output_interval_s, "outputs.output_interval_s")?;
    let run = run_dynamic(&mut plant, initial, options, |time_s, state, plant| {
        let speed_mps = state[S::SPEED_X];
        plant.set_grade_fraction(driver.grade_fraction(time_s));
        let command = driver.tick(period, &Observation { time_s, speed_mps, state });
        let pedal = command.pedal_fraction.clamp(-1.0, 1.0);
        let slip = [0, 1, 2, 3].map(|wheel| state[S::SLIP_RATIO + wheel]);
        let wheel_speeds = [0, 1, 2, 3].map(|wheel| state[S::WHEEL_SPEED + wheel]);
        let (drive_torque_nm, driveline_inertia_kgm2, friction_pedal) = match &vehicle.powertrain {
            Powertrain::Conventional { .. } if command.neutral => ([0.0; 4], [0.0; 4], [(-pedal).max(0.0); 4]),
            Powertrain::Conventional { engine } => {
                let driveline = work.driveline.as_mut().expect("a conventional vehicle has an engine");
                let gear = driveline.state.shift.gear;
                let output = driveline.tick(period, pedal.max(0.0), engine.wheels.speed_radps(state), speed_mps);
                if driveline.state.shift.gear > gear && work.upshift_times_s.len() < work.upshift_times_s.capacity() {
                    work.upshift_times_s.push(time_s);
                }
                work.row.gear_index = driveline.state.shift.gear as f64;
                work.row.engine_on_flag = 1.0;
                work.row.engine_speed_radps = driveline.state.engine.speed_radps;
                work.row.engine_torque_nm = output.engine_torque_nm;
                work.row.fuel_used_kg = driveline.state.fuel_kg;
                record_driveline_energy(&mut work.row, driveline);
                (
                    engine.wheels.split(output.wheel_torque_nm),
                    engine.wheels.split(output.reflected_inertia_kgm2),
                    [(-pedal).max(0.0); 4],
                )
            }
            Powertrain::Electric { motor, bus } => {
                let speed_radps = motor.motor_speed_radps(motor.wheels.speed_radps(state));
                let limits = work.bus_limits(bus, period);
                let rear_abs = work.brakes.wheels[2..].iter().any(|wheel| wheel.phase == AbsPhase::Release);
                let ev = if command.neutral {
                    crate::vehicle::EvCommand { torque_nm: 0.0, friction_pedal: (-pedal).max(0.0) }
                } else {
                    motor.ev_command(pedal, speed_mps, speed_radps, &limits, full_brake_nm, rear_abs)
                };
                let range_nm = motor.torque_range_nm(speed_radps, &limits);
                let limits = MotorLimits { bus: &limits, torque_range_nm: range_nm };
                let point = drive_motor(&mut work, motor, bus, None, ev.torque_nm, speed_radps, limits, period);
                let inertia = motor.reflected_inertia_kgm2();
                (motor.wheels.split(point.wheel_torque_nm), motor.wheels.split(inertia), [ev.friction_pedal; 4])
            }
            Powertrain::ThroughTheRoad { engine, motor, bus, controls } => {
                let parts = hybrid::Parts { vehicle, engine, motor, bus, controls, full_brake_nm };
                let tick = hybrid::Tick { period_s: period, time_s, pedal, neutral: command.neutral, speed_mps, state };
                hybrid::tick(&parts, &mut work, &tick)
            }
        };
        let brake_torque_nm = work.brakes.tick(period, friction_pedal, &slip, speed_mps);
        let brake_total: f64 = brake_torque_nm.iter().sum();
        work.friction_brake_energy_j +=
            brake_torque_nm.iter().zip(&wheel_speeds).map(|(torque, omega)| torque * omega.abs()).sum::<f64>() * period;
        work.row.pedal_fraction = pedal;
        work.row.friction_brake_torque_nm = brake_total;
        records.record(time_s, work.row);
        WheelCommand {
            steer_angle_rad: command.steer_angle_rad,
            drive_torque_nm,
            brake_torque_nm,
            driveline_inertia_kgm2,
        }
    })?;
    Ok(ForwardRun {
        run,
        powertrain: records,
        fuel_kg: work.driveline.as_ref().map_or(0.0, |driveline| driveline.state.fuel_kg) + work.hybrid.start_fuel_kg,
        engine_on_time_s: work.hybrid.engine_on_time_s,
        engine_starts_count: work.hybrid.engine_starts_count,
        abs_releases_count: work.brakes.releases_count,
        upshift_times_s: work.upshift_times_s,
        friction_brake_energy_j: work.friction_brake_energy_j,
        regenerative_brake_energy_j: work.regenerative_brake_energy_j,
        electrical: work.electrical,
    })
}

/// Drives `drive_cycle` forward with the vehicle's PID driver on `model`,
/// on the cycle's grade, from the cycle's first speed.
pub fn run_forward_cycle(
    vehicle: &Vehicle,
    drive_cycle: &DriveCycle,
    model: VehicleModel,
    options: &DynamicOptions,
    charge: Option<InitialCharge>,
) -> Result<ForwardRun> {
    let mut driver = CycleDriver::new(vehicle, drive_cycle);
    run_forward(vehicle, &mut driver, model, options, drive_cycle.speed_mps()[0], charge)
}

mod hybrid;

#[cfg(test)]
mod tests;
