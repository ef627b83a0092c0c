//! The backward quasi-static run of any vehicle: the cycle's speed is met
//! exactly where the powertrain can, and the wheel torque it takes is pushed
//! back through the powertrain at the cycle's own time step (the thesis's
//! range simulator, Fig. 5.2, and FASTSim's method).
//!
//! In each interval [t_i, t_i+1], at the mean speed v̄ and the acceleration
//! a = Δv/Δt, the wheel torque is T_w = F·r with F the road load (aero,
//! rolling, grade, inertia with the wheels' rotating mass; cycle::RoadLoad).
//! Then, by layout:
//! - conventional (backward::conventional): the shift logic picks the gear
//!   from v̄ and the driver's pedal, the wheel power asked over the most any
//!   gear could give at v̄, one tick per interval; when the engine cannot
//!   make the torque, lower gears are tried (kick-down); the engine's point
//!   and fuel follow (vehicle::EngineDrive); braking, the friction brakes
//!   take the torque;
//! - electric, and through the road in EV mode: the engine (if any) is off
//!   and declutched; the rear
//!   motor gives T_w within its envelope and what the bus can give
//!   (vehicle::MotorDrive, electric::bus), regenerates within what the bus
//!   accepts above its minimum speed, and the friction brakes take the rest.
//!
//! Demand beyond what the powertrain can give is capped and counted as
//! unmet time. Nothing here allocates after the recorder is made.

use super::energy_audit::EnergyAudit;
use crate::cycle::{self, DriveCycle, Interval};
use crate::electric::{BusAccounts, BusFlow, BusParams, BusState};
use crate::error::Result;
use crate::powertrain::EngineParams;
use crate::results::Recorder;
use crate::vehicle::{
    DrivenWheels, EngineDrive, EngineOperatingPoint, MotorDrive, MotorOperatingPoint, Powertrain, SlipStiffness,
    Vehicle,
};

use crate::control::shift_logic::ShiftState;

crate::record! {
    /// One row per cycle interval, timed at its start. Speeds, torques,
    /// rates and powers are the interval's (held over it); what accrues or
    /// is stored, `fuel_used_kg`, `distance_m` and the SOCs, is at its end,
    /// so that the last row holds the run's totals (the distance was at the
    /// start, a row behind the fuel and SOC beside it).
    pub struct BackwardRecord {
        pub speed_mps: f64,
        pub acceleration_mps2: f64,
        pub wheel_torque_nm: f64,
        pub gear_index: f64,
        pub engine_speed_radps: f64,
        pub engine_torque_nm: f64,
        pub throttle_fraction: f64,
        pub converter_speed_ratio: f64,
        pub fuel_rate_kg_per_s: f64,
        /// Through the interval's end.
        pub fuel_used_kg: f64,
        pub motor_speed_radps: f64,
        pub motor_torque_nm: f64,
        pub motor_electrical_power_w: f64,
        pub friction_brake_power_w: f64,
        /// Braking power the motor takes at the wheels, W, ≥ 0.
        pub regenerative_brake_power_w: f64,
        /// Burnt in the resistor bank, W, ≥ 0.
        pub resistor_power_w: f64,
        /// 1 while the engine runs, 0 while it is off (hybrids).
        pub engine_on_flag: f64,
        /// Power at the wheels the powertrain could not give, W, ≥ 0: the
        /// rows add up to the audit's unmet work.
        pub unmet_power_w: f64,
        /// At the interval's end, as is the ultracapacitor's.
        pub battery_soc: f64,
        pub ultracapacitor_soc: f64,
        pub battery_current_a: f64,
        pub battery_power_w: f64,
        pub ultracapacitor_current_a: f64,
        /// Driven through the interval's end.
        pub distance_m: f64,
    }
}

impl BackwardRecord {
    /// This row with the bus's columns: its flow over the interval and
    /// its state at the interval's end.
    pub(super) fn with_bus(self, bus: &BusParams, state: &BusState, flow: &BusFlow) -> Self {
        BackwardRecord {
            resistor_power_w: flow.resistor_power_w,
            battery_soc: state.battery.soc,
            ultracapacitor_soc: state.ultracapacitor_soc(bus),
            battery_current_a: flow.battery_current_a,
            battery_power_w: flow.battery_power_w,
            ultracapacitor_current_a: flow.ultracapacitor_current_a,
            ..self
        }
    }
}

/// Where the stored energy starts.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct InitialCharge {
    pub battery_soc: f64,
    /// V_c/V_max.
    pub ultracapacitor_soc: f64,
}

impl InitialCharge {
    /// Both sources full: the battery at its SOC_max, the ultracapacitor at
    /// V_max (the thesis's chapter 7 starts).
    pub fn full(bus: &BusParams) -> Self {
        InitialCharge { battery_soc: bus.battery.soc_max, ultracapacitor_soc: 1.0 }
    }

    /// The bus's state at this charge. An SOC outside [0, 1], or not a
    /// number, is refused (the scenario's `initial` keys are held to the
    /// same), so that a run never starts from a charge that cannot be.
    pub fn state(&self, bus: &BusParams) -> Result<BusState> {
        let initial = crate::validate::Section::new("initial");
        initial.within("battery_soc", self.battery_soc, 0.0, 1.0)?;
        initial.within("ultracapacitor_soc", self.ultracapacitor_soc, 0.0, 1.0)?;
        Ok(BusState {
            battery: crate::electric::BatteryState { soc: self.battery_soc },
            ultracapacitor: bus.peaking.as_ref().map(|peaking| crate::electric::UltracapacitorState {
                voltage_v: self.ultracapacitor_soc * peaking.ultracapacitor.max_voltage_v,
            }),
        })
    }
}

/// The electrical side of a run.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ElectricalRun {
    pub start: BusState,
    pub end: BusState,
    pub accounts: BusAccounts,
    /// ∫T·ω dt at the motor's air gap, J (net: motoring less generating).
    pub motor_air_gap_work_j: f64,
    /// ∫(P_dc − T·ω) dt: the motor's and inverter's electrical losses, J.
    pub motor_loss_j: f64,
}

impl ElectricalRun {
    /// Nothing yet drawn from `start`.
    pub fn starting(start: BusState) -> Self {
        ElectricalRun {
            start,
            end: start,
            accounts: BusAccounts::default(),
            motor_air_gap_work_j: 0.0,
            motor_loss_j: 0.0,
        }
    }
}

/// What a backward run found.
#[derive(Debug, Clone)]
pub struct BackwardRun {
    pub records: Recorder<BackwardRecord>,
    pub fuel_kg: f64,
    pub distance_m: f64,
    /// Time in which the powertrain could not give the torque asked, s.
    pub unmet_time_s: f64,
    /// Engine work out and the fuel's heat in, over the positive-work
    /// intervals, J.
    pub engine_work_j: f64,
    pub fuel_energy_j: f64,
    /// Energy the friction brakes took at the wheels, J.
    pub friction_brake_energy_j: f64,
    /// Braking energy the motor took at the wheels, J.
    pub regenerative_brake_energy_j: f64,
    /// Time the engine ran, s (the whole cycle for a conventional car).
    pub engine_on_time_s: f64,
    pub engine_starts_count: u32,
    pub electrical: Option<ElectricalRun>,
    /// Where the energy went (sim::energy_audit).
    pub energy: EnergyAudit,
}

/// Whether a backward run keeps its time series.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Recording {
    /// One row per interval.
    EveryInterval,
    /// No row: the run's totals alone, the same to the bit. A blend-mode
    /// run over UDDS takes some 4 % fewer instructions, the stock car's 9 %.
    TotalsOnly,
}

/// Runs `vehicle` backward over `drive_cycle`, recording every interval.
/// `charge` sets where a hybrid's stored energy starts (default: full).
pub fn run_backward(vehicle: &Vehicle, drive_cycle: &DriveCycle, charge: Option<InitialCharge>) -> Result<BackwardRun> {
    run_backward_recording(vehicle, drive_cycle, charge, Recording::EveryInterval)
}

/// [`run_backward`], keeping the time series or not by `recording`.
pub fn run_backward_recording(
    vehicle: &Vehicle,
    drive_cycle: &DriveCycle,
    charge: Option<InitialCharge>,
    recording: Recording,
) -> Result<BackwardRun> {
    let records = match recording {
        // One row per interval: record every one.
        Recording::EveryInterval => {
            Recorder::new(drive_cycle.duration_s(), drive_cycle.shortest_step_s(), "cycle time step")?
        }
        Recording::TotalsOnly => Recorder::none(),
    };
    let mut run = BackwardRun {
        records,
        fuel_kg: 0.0,
        distance_m: 0.0,
        unmet_time_s: 0.0,
        engine_work_j: 0.0,
        fuel_energy_j: 0.0,
        friction_brake_energy_j: 0.0,
        regenerative_brake_energy_j: 0.0,
        engine_on_time_s: 0.0,
        engine_starts_count: 0,
        electrical: None,
        energy: EnergyAudit::default(),
    };
    match &vehicle.powertrain {
        Powertrain::Conventional { engine } => conventional::conventional(vehicle, engine, drive_cycle, &mut run),
        Powertrain::Electric { motor, bus } => {
            let start = charge.unwrap_or_else(|| InitialCharge::full(bus)).state(bus)?;
            electric(vehicle, motor, bus, start, drive_cycle, &mut run);
        }
        Powertrain::ThroughTheRoad { engine, motor, bus, controls } => {
            let start = charge.unwrap_or_else(|| InitialCharge::full(bus)).state(bus)?;
            let parts = hybrid::Parts { engine, motor, bus, controls };
            hybrid::through_the_road(vehicle, &parts, start, drive_cycle, &mut run);
        }
    }
    Ok(run)
}

/// What the wheels ask in one interval, from the cycle and the car alone.
#[derive(Debug, Clone, Copy, Default)]
struct WheelDemand {
    interval: Interval,
    /// T_w = F·r at v̄, N·m (0 at rest).
    wheel_nm: f64,
    /// The driven wheels' speed v̄·(1 + κ), m/s, at their slip κ.
    wheel_speed_mps: f64,
}

/// How many intervals' demands are worked out ahead of the stateful loop.
const DEMAND_BLOCK: usize = 64;

/// Calls `each` with every interval's [`WheelDemand`] in time order, the
/// driven wheels slipping by the force `slipping_force_n(T_w)` gives them.
fn for_each_wheel_demand(
    vehicle: &Vehicle,
    wheels: &DrivenWheels,
    radius_m: f64,
    drive_cycle: &DriveCycle,
    slipping_force_n: impl Fn(f64) -> f64,
    mut each: impl FnMut(&WheelDemand),
) {
    for_each_demand_block(vehicle, wheels, radius_m, drive_cycle, slipping_force_n, |block| {
        block.iter().for_each(&mut each)
    });
}

/// Calls `each` with the [`WheelDemand`]s of each block of at most
/// [`DEMAND_BLOCK`] intervals, in time order (see [`for_each_block`]).
fn for_each_demand_block(
    vehicle: &Vehicle,
    wheels: &DrivenWheels,
    radius_m: f64,
    drive_cycle: &DriveCycle,
    slipping_force_n: impl Fn(f64) -> f64,
    each: impl FnMut(&[WheelDemand]),
) {
    let mut stiffness = StiffnessMemo::new(vehicle, wheels);
    let demand = |interval: Interval| {
        let speed = interval.mean_speed_mps;
        let wheel_nm = if speed > 0.0 { interval.wheel_power_w / speed * radius_m } else { 0.0 };
        let force_n = slipping_force_n(wheel_nm);
        // No force, no slip (Vehicle::slip_ratio): no stiffness is asked.
        let slip =
            if force_n == 0.0 { 0.0 } else { stiffness.at(interval.acceleration_mps2).slip_ratio(wheels, force_n) };
        WheelDemand { interval, wheel_nm, wheel_speed_mps: speed * (1.0 + slip) }
    };
    for_each_block(vehicle, drive_cycle, demand, each);
}

/// The driven axles' slip stiffness at each acceleration a run has met,
/// kept by the acceleration's bits: bit for bit
/// [`Vehicle::slip_stiffness`], whose exponential (the tire's load
/// sensitivity) is then worked out about once an acceleration, not once an
/// interval. UDDS's 1128 moving intervals hold 374 accelerations to the
/// bit; in 256 slots, 506 of the intervals work theirs out (64 slots: 731;
/// more than 256 cost more to clear at each run than they save).
pub(super) struct StiffnessMemo<'a> {
    vehicle: &'a Vehicle,
    wheels: &'a DrivenWheels,
    slots: [(u64, SlipStiffness); STIFFNESS_SLOTS],
}

/// log₂ of the slots of a [`StiffnessMemo`].
const STIFFNESS_SLOT_BITS: u32 = 8;
const STIFFNESS_SLOTS: usize = 1 << STIFFNESS_SLOT_BITS;

/// An empty slot's key: the bits of a NaN that no arithmetic makes, and no
/// acceleration of a validated cycle (finite speeds, increasing times) is.
const EMPTY_SLOT: u64 = u64::MAX;

impl<'a> StiffnessMemo<'a> {
    pub(super) fn new(vehicle: &'a Vehicle, wheels: &'a DrivenWheels) -> Self {
        StiffnessMemo { vehicle, wheels, slots: [(EMPTY_SLOT, SlipStiffness::default()); STIFFNESS_SLOTS] }
    }

    /// The stiffness at `acceleration_mps2`, from its slot if the slot
    /// holds it; else worked out, and kept in place of what the slot held.
    pub(super) fn at(&mut self, acceleration_mps2: f64) -> SlipStiffness {
        let key = acceleration_mps2.to_bits();
        // Fibonacci hashing: the top bits of the key times 2⁶⁴/φ.
        let slot = &mut self.slots[(key.wrapping_mul(0x9E37_79B9_7F4A_7C15) >> (64 - STIFFNESS_SLOT_BITS)) as usize];
        if slot.0 == key {
            return slot.1;
        }
        let stiffness = self.vehicle.slip_stiffness(self.wheels, acceleration_mps2);
        *slot = (key, stiffness);
        stiffness
    }
}

/// Calls `each` with the demands `demand` makes of each block of at most
/// [`DEMAND_BLOCK`] of the cycle's intervals, in time order. None of a
/// demand may depend on the powertrain's state, so a block's demands are
/// worked out in a pass of their own before `each` runs the stateful loop
/// over them: out of that loop, the slip's exponential and the divisions of
/// one interval overlap the next's, and a stock car's run is some 19 %
/// faster, the hybrid's some 10 %, bit for bit the same
/// (docs/PERFORMANCE.md). The block is on the
/// stack: a run's extra heap would be one more chance for the allocator to
/// hand memory back to the system and fault it in again, run after run.
pub(super) fn for_each_block<D: Copy + Default>(
    vehicle: &Vehicle,
    drive_cycle: &DriveCycle,
    mut demand: impl FnMut(Interval) -> D,
    mut each: impl FnMut(&[D]),
) {
    let mut intervals = cycle::intervals(drive_cycle, &vehicle.road_load);
    let mut block = [D::default(); DEMAND_BLOCK];
    loop {
        let mut count = 0;
        for (slot, interval) in block.iter_mut().zip(intervals.by_ref()) {
            *slot = demand(interval);
            count += 1;
        }
        if count > 0 {
            each(&block[..count]);
        }
        if count < DEMAND_BLOCK {
            return;
        }
    }
}

/// An interval's engine powers, W: at the crankshaft, to the accessories,
/// and given at the ground.
pub(super) struct EnginePowers {
    pub crank_w: f64,
    pub accessory_w: f64,
    pub ground_w: f64,
}

/// The engine's terms of the audit over one interval: the fuel's heat less
/// the crankshaft's work, the accessories' work, and the rest less the
/// work at the ground.
pub(super) fn audit_engine(
    energy: &mut EnergyAudit,
    engine: &EngineParams,
    fuel_rate_kg_per_s: f64,
    powers: EnginePowers,
    step_s: f64,
) {
    energy.engine_loss_j += (fuel_rate_kg_per_s * engine.lower_heating_value_j_per_kg - powers.crank_w) * step_s;
    energy.accessory_j += powers.accessory_w * step_s;
    energy.engine_driveline_loss_j += (powers.crank_w - powers.accessory_w - powers.ground_w) * step_s;
}

/// The engine's point in the scheduled gear, or, when it cannot make the
/// torque there, in the highest lower gear that can (kick-down).
// Called each interval of a backward run: a call there spills the
// loop's live floats to the stack (docs/PERFORMANCE.md).
#[inline(always)]
pub(super) fn driving_with_kick_down(
    drive: &EngineDrive,
    shift: &mut ShiftState,
    wheel_nm: f64,
    wheel_speed_mps: f64,
    acceleration_mps2: f64,
) -> EngineOperatingPoint {
    let scheduled = drive.driving(shift.gear, wheel_nm, wheel_speed_mps, acceleration_mps2);
    if scheduled.met {
        return scheduled;
    }
    let lower = (1..shift.gear)
        .rev()
        .map(|gear| drive.driving(gear, wheel_nm, wheel_speed_mps, acceleration_mps2))
        .find(|point| point.met);
    match lower {
        Some(point) => {
            *shift = ShiftState { gear: point.gear, time_in_gear_s: 0.0 };
            point
        }
        None => scheduled,
    }
}

fn electric(
    vehicle: &Vehicle,
    drive: &MotorDrive,
    bus: &BusParams,
    start: BusState,
    drive_cycle: &DriveCycle,
    run: &mut BackwardRun,
) {
    let radius = drive.rolling_radius_m;
    let mut state = start;
    let mut electrical = ElectricalRun::starting(start);
    // The cycle's intervals are mostly alike: one leakage decay for each run of them.
    let mut held = bus.held_interval(drive_cycle.shortest_step_s());
    // Where the SOC lay on the battery's tables last interval (none yet).
    let mut soc_cell = usize::MAX;
    // The rear tires slip by the force the motor puts through them, ahead
    // of the road driving and behind it regenerating.
    let slipping_force_n = |wheel_nm: f64| wheel_nm / radius;
    for_each_wheel_demand(vehicle, &drive.wheels, radius, drive_cycle, slipping_force_n, |demand| {
        let WheelDemand { interval, wheel_nm, wheel_speed_mps } = *demand;
        let speed = interval.mean_speed_mps;
        let step = interval.step_s;
        bus.renew_held_interval(&mut held, step);
        let (limits, cell) = bus.limits_from_cell(&state, &held, soc_cell);
        soc_cell = cell;
        let point = drive.backward(wheel_nm, wheel_speed_mps, interval.acceleration_mps2, &limits);
        let flow = if point.electrical_power_w == 0.0 {
            BusFlow::default()
        } else {
            bus.split(&state, &limits, point.electrical_power_w, step)
        };
        let wheel_radps = if speed > 0.0 { speed / radius } else { 0.0 };
        let met = account_motor(&mut electrical, &point, &flow, step);
        let ground_w = point.wheel_torque_nm * wheel_radps;
        let unpowered = Unpowered::of(ground_w, met);
        // Braking the motor does not take, or the bus cannot power, goes to
        // the friction brakes.
        let friction_power = ((point.wheel_torque_nm - wheel_nm) * wheel_radps).max(0.0) + unpowered.braking_w;
        let shortfall = ((wheel_nm - point.wheel_torque_nm) * wheel_radps).max(0.0) + unpowered.lacking_w;
        let unmet_power = book_unmet(run, shortfall, interval.wheel_power_w, step);
        run.friction_brake_energy_j += friction_power * step;
        let regenerative_power =
            met * ((-point.wheel_torque_nm) * wheel_radps).max(0.0).min((-wheel_nm * wheel_radps).max(0.0));
        run.regenerative_brake_energy_j += regenerative_power * step;
        let energy = &mut run.energy;
        energy.road_work_j += interval.wheel_power_w * step;
        energy.friction_brake_j += friction_power * step;
        audit_motor(energy, &point, met, ground_w, step);
        state = bus.advance_over(&state, &flow, &held, &mut electrical.accounts);
        run.distance_m += speed * step;
        run.records.record_step(
            interval.start_time_s,
            BackwardRecord {
                speed_mps: speed,
                acceleration_mps2: interval.acceleration_mps2,
                wheel_torque_nm: wheel_nm,
                motor_speed_radps: point.speed_radps,
                motor_torque_nm: point.torque_nm,
                motor_electrical_power_w: point.electrical_power_w,
                friction_brake_power_w: friction_power,
                regenerative_brake_power_w: regenerative_power,
                unmet_power_w: unmet_power,
                distance_m: run.distance_m,
                ..BackwardRecord::default()
            }
            .with_bus(bus, &state, &flow),
        );
    });
    electrical.end = state;
    run.energy.close_bus(bus, &electrical);
    run.electrical = Some(electrical);
}

/// The motor's share of the energy accounts over one interval; what the
/// bus could not give is taken off the air-gap work in proportion. Returns
/// that proportion, the share of the motor's demand met.
pub(super) fn account_motor(
    electrical: &mut ElectricalRun,
    point: &MotorOperatingPoint,
    flow: &BusFlow,
    step_s: f64,
) -> f64 {
    let air_gap_w = point.torque_nm * point.speed_radps;
    // Met in full (x/x is 1 exactly), no division.
    let met = if flow.demand_w > 0.0 && flow.unmet_power_w != 0.0 {
        (flow.demand_w - flow.unmet_power_w) / flow.demand_w
    } else {
        1.0
    };
    electrical.motor_air_gap_work_j += met * air_gap_w * step_s;
    electrical.motor_loss_j += met * (point.electrical_power_w - air_gap_w) * step_s;
    met
}

/// The motor's term of the audit over one interval: of its work at the
/// ground `ground_w` (F·v̄), the share `met` the bus could give (the rest
/// is [`Unpowered`]); gears, slip and the rotor take the rest of the
/// air-gap work.
fn audit_motor(energy: &mut EnergyAudit, point: &MotorOperatingPoint, met: f64, ground_w: f64, step_s: f64) {
    energy.motor_driveline_loss_j += met * (point.torque_nm * point.speed_radps - ground_w) * step_s;
}

/// Books the power the car lacked over an interval of `step_s`: the
/// `shortfall_w`, unless it is below a millionth of the interval's wheel
/// power `wheel_power_w` (rounding), in the run's unmet time and the
/// audit's unmet work. Returns it, W.
pub(super) fn book_unmet(run: &mut BackwardRun, shortfall_w: f64, wheel_power_w: f64, step_s: f64) -> f64 {
    let unmet_w = if shortfall_w > 1e-6 * wheel_power_w.abs().max(1.0) { shortfall_w } else { 0.0 };
    if unmet_w > 0.0 {
        run.unmet_time_s += step_s;
    }
    run.energy.unmet_work_j += unmet_w * step_s;
    unmet_w
}

/// The share of the motor's work at the ground that the bus could not
/// power, W, each ≥ 0.
#[derive(Debug, Clone, Copy, PartialEq)]
struct Unpowered {
    /// Driving: power the car lacks.
    lacking_w: f64,
    /// Braking (a motor braking so lightly that its losses exceed the
    /// braking draws power): the friction brakes take it.
    braking_w: f64,
}

impl Unpowered {
    /// Of the motor's ground power `ground_w` (F·v̄, negative braking), the
    /// share the bus did not power, `met` being the share it did.
    fn of(ground_w: f64, met: f64) -> Self {
        let missing_w = (1.0 - met) * ground_w;
        Unpowered { lacking_w: missing_w.max(0.0), braking_w: (-missing_w).max(0.0) }
    }
}

mod conventional;
mod hybrid;

#[cfg(test)]
mod tests;
