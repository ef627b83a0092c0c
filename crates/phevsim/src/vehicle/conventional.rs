//! The conventional driveline in the forward run: engine, torque
//! converter, automatic transmission and shift logic, coupled to the
//! vehicle plant's driven wheels at the control tick.
//!
//! Each tick reads the throttle and the driven wheels' mean speed ω_w,
//! and returns the wheel torque held over the tick:
//! 1. the shift logic ticks on the vehicle speed and the larger of the
//!    pedal and the engine's power share (the power the throttle asks of the
//!    engine over the most wheel power any gear could give at this speed, as
//!    in the backward run, D20), so that a pedal the gear engaged cannot
//!    answer kicks down (D55), held until the pedal lifts (D61); a new gear
//!    starts a shift (vehicle::gear_shift, D54);
//! 2. the engine makes T_e(θ, ω_e) = θ·T_max (powertrain::engine, eq. 6.1),
//!    with an idle governor below idle speed, fuel cut-off above it at
//!    closed throttle and a rev limiter at the redline, less the
//!    accessories' P_acc/ω_e;
//! 3. with the lock-up open, the engine's spin (J_e + J_p)·dω_e/dt =
//!    T_e − T_acc − T_p(ω_e, ω_t) − T_lock-up is integrated over the tick in
//!    sub-steps; the gearbox input turns with the wheels, ω_t = ω_w·i, while
//!    a gear holds it, and freely, J_in·dω_in/dt = T_in − T_clutch, in a
//!    shift's inertia phase. With the lock-up closed, ω_e = ω_t;
//! 4. the wheel torque is the gearbox output ×η driving, /η driven; the
//!    inertia that turns with the wheels, J_t·i² open and (J_e + J_p + J_t)·i²
//!    locked (none in an inertia phase), is handed to the plant, which adds
//!    it to the wheels' own. (Subtracting the engine's inertia torque from
//!    the last tick's acceleration instead made the locked coupling
//!    unstable: the reflected inertia is 4–15 times the driven wheels'.)
//!
//! The converter's own time constant, J/(∂T_p/∂ω_e) ≈ 0.3 s at stall, is
//! thirty control periods, so advancing it at the tick against the held
//! wheel speed costs little accuracy (docs/DECISIONS.md D21). The
//! driveline keeps its energy as it goes (`DrivelineEnergy`).
//!
//! Signs: torques positive driving forward; the throttle is in [0, 1].

use super::gear_shift::{self, ClutchTorque, DrivelineEnergy, ShiftPhase, LOCKUP_ENGAGEMENT_S, TORQUE_PHASE_S};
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
/// How far the driver lifts from a kick-down's pedal before the schedule
/// lets it go (assumed, D61).
const KICK_DOWN_RELEASE: f64 = 0.2;
/// Slip within which a slipping clutch is taken to have synchronised, rad/s.
const SYNCHRONISED_RADPS: f64 = 1.0;
/// The shortest time a clutch controller plans to close a slip in, s: two
/// control periods, so that its gain stays within what the sub-steps follow.
const MIN_REMAINING_S: f64 = 0.02;
/// The longest an inertia phase may run before the clutch is closed, as a
/// multiple of its planned time.
const INERTIA_PHASE_LIMIT: f64 = 3.0;

/// The driveline's discrete and continuous state.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ConventionalState {
    pub engine: EngineState,
    pub shift: ShiftState,
    pub phase: ShiftPhase,
    /// The lock-up clutch closed: engine and turbine turn as one.
    pub locked: bool,
    /// How long the lock-up clutch has been engaging, s.
    pub lockup_elapsed_s: f64,
    pub turbine_speed_radps: f64,
    pub fuel_kg: f64,
    pub energy: DrivelineEnergy,
    /// The pedal a kick-down holds the schedule at, 0 when none.
    pub kick_down_pedal: f64,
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

/// The torques at one evaluation of the engine side and the gearbox input.
#[derive(Debug, Clone, Copy, Default)]
struct Evaluation {
    engine_rate_radps2: f64,
    input_rate_radps2: f64,
    engine_nm: f64,
    /// Torque at the gearbox output, before the gears' efficiency.
    output_nm: f64,
    converter_loss_w: f64,
    clutch_heat_w: f64,
    accessory_w: f64,
}

impl ConventionalDriveline {
    /// At rest in first, the engine idling.
    pub fn new(drive: &EngineDrive) -> Self {
        let state = ConventionalState {
            engine: EngineState { speed_radps: drive.engine.idle_speed_radps },
            shift: ShiftState::default(),
            phase: ShiftPhase::Engaged,
            locked: false,
            lockup_elapsed_s: 0.0,
            turbine_speed_radps: 0.0,
            fuel_kg: 0.0,
            energy: DrivelineEnergy::default(),
            kick_down_pedal: 0.0,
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
        (self.state.phase, self.state.locked, self.state.lockup_elapsed_s) = (ShiftPhase::Engaged, false, 0.0);
    }

    /// A tick with the engine off and declutched: the shift logic follows
    /// the road speed (so the gear is ready for a start), nothing turns
    /// with the wheels, and no fuel burns.
    pub fn tick_off(&mut self, period_s: f64, wheel_radps: f64, vehicle_speed_mps: f64) -> DriveOutput {
        self.state.shift = self.drive.schedule.tick(self.state.shift, period_s, vehicle_speed_mps, 0.0);
        self.state.engine.speed_radps = 0.0;
        (self.state.phase, self.state.locked, self.state.lockup_elapsed_s) = (ShiftPhase::Engaged, false, 0.0);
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
        drive.engine.throttle_for_torque(torque + drive.engine.accessory_torque_nm(speed), speed)
    }

    /// The kinetic energy of what turns apart from the wheels, J: the engine
    /// side while the converter slips, and the whole input in an inertia
    /// phase. (The rest turns with the wheels and is the plant's.)
    pub fn own_kinetic_energy_j(&self) -> f64 {
        let free_engine = if self.state.locked {
            0.0
        } else {
            0.5 * self.engine_side_inertia_kgm2() * self.state.engine.speed_radps.powi(2)
        };
        let free_input = match self.state.phase {
            ShiftPhase::Inertia { .. } => 0.5 * self.input_inertia_kgm2() * self.state.turbine_speed_radps.powi(2),
            _ => 0.0,
        };
        free_engine + free_input
    }

    /// The inertia on the gearbox's input shaft: the turbine's, and the
    /// engine side's too with the lock-up clutch closed.
    fn input_inertia_kgm2(&self) -> f64 {
        let engine_side = if self.state.locked { self.engine_side_inertia_kgm2() } else { 0.0 };
        self.drive.converter.turbine_inertia_kgm2 + engine_side
    }

    /// The engine's and the impeller's inertia, which turn together.
    fn engine_side_inertia_kgm2(&self) -> f64 {
        self.drive.engine.inertia_kgm2 + self.drive.converter.impeller_inertia_kgm2
    }

    /// The overall ratio of the gear that holds the input to the wheels:
    /// the engaged one, the old one in a torque phase, none in an inertia
    /// phase.
    fn held_ratio(&self) -> Option<f64> {
        let transmission = &self.drive.transmission;
        match self.state.phase {
            ShiftPhase::Engaged => Some(transmission.overall_ratio(self.state.shift.gear)),
            ShiftPhase::Torque { from_gear, .. } => Some(transmission.overall_ratio(from_gear)),
            ShiftPhase::Inertia { .. } => None,
        }
    }

    /// The shift logic's tick while a gear is engaged: a new gear starts an
    /// up-shift's torque phase or a down-shift's inertia phase, and opens the
    /// lock-up clutch if the new gear does not lock.
    fn schedule_tick(&mut self, period_s: f64, throttle: f64, vehicle_speed_mps: f64) {
        if self.state.phase != ShiftPhase::Engaged {
            self.state.shift.time_in_gear_s += period_s;
            return;
        }
        let previous = self.state.shift.gear;
        let asked_w = self.drive.engine.torque_at_throttle_nm(throttle, self.state.engine.speed_radps).max(0.0)
            * self.state.engine.speed_radps;
        let wheel_w = asked_w * self.drive.transmission.efficiency;
        // The engine's power share as the schedule reads it: θ₀ where the
        // engaged gear shows it to be at most θ₀, without the search over
        // every gear; the kick-down below reads the share itself.
        let demand = self.drive.schedule_pedal_fraction(wheel_w, vehicle_speed_mps, previous);
        // The pedal is a request (eq. 6.1): the schedule reads the larger of
        // it and the engine's power share, so that a pedal the gear engaged
        // cannot answer kicks down (D55). A kick-down holds its pedal until
        // the driver lifts by KICK_DOWN_RELEASE, so that the pedal's own
        // small swings cannot shift the box back and forth.
        if throttle < self.state.kick_down_pedal - KICK_DOWN_RELEASE {
            self.state.kick_down_pedal = 0.0;
        }
        let pedal = throttle.max(self.state.kick_down_pedal);
        self.state.shift = self.drive.schedule.tick(self.state.shift, period_s, vehicle_speed_mps, demand.max(pedal));
        let gear = self.state.shift.gear;
        if gear == previous {
            return;
        }
        if gear < previous && pedal > self.drive.pedal_fraction(wheel_w, vehicle_speed_mps) {
            // Kicked down by the pedal: hold it.
            self.state.kick_down_pedal = pedal;
        }
        self.state.phase = if gear > previous {
            ShiftPhase::Torque { from_gear: previous, elapsed_s: 0.0 }
        } else {
            ShiftPhase::Inertia { from_gear: previous, elapsed_s: 0.0 }
        };
        if !self.drive.converter.locked_in(gear) {
            self.state.locked = false;
        }
        self.state.lockup_elapsed_s = 0.0;
    }

    /// The engine side and gearbox input at engine speed `engine_radps`
    /// and input speed `input_radps`.
    /// `converter_cell` is where the converter's λ table is read first
    /// (`TorqueConverterParams::torques_near`).
    fn evaluate(
        &self,
        throttle: f64,
        wheel_radps: f64,
        speeds: (f64, f64),
        engaging: bool,
        converter_cell: usize,
    ) -> Evaluation {
        let (engine_radps, input_radps) = speeds;
        let drive = &self.drive;
        let converter = &drive.converter;
        let engine_side = self.engine_side_inertia_kgm2();
        let engine_nm = self.engine_torque_nm(throttle, engine_radps);
        // What the crankshaft passes on, the accessories served.
        let accessory_nm = drive.engine.accessory_torque_nm(engine_radps);
        let shaft_nm = engine_nm - accessory_nm;
        let ratio = drive.transmission.overall_ratio(self.state.shift.gear);
        let (mut evaluation, input_nm) = if self.state.locked {
            (Evaluation { engine_nm, accessory_w: accessory_nm * engine_radps, ..Evaluation::default() }, shaft_nm)
        } else {
            let torques = converter.torques_near(converter_cell, engine_radps, input_radps);
            let lockup = if engaging {
                let remaining = (LOCKUP_ENGAGEMENT_S - self.state.lockup_elapsed_s).max(MIN_REMAINING_S);
                let net = shaft_nm - torques.pump_nm;
                gear_shift::lockup_engagement(net, engine_side, engine_radps, input_radps, remaining)
            } else {
                ClutchTorque::default()
            };
            let evaluation = Evaluation {
                engine_rate_radps2: (shaft_nm - torques.pump_nm - lockup.input_nm) / engine_side,
                engine_nm,
                accessory_w: accessory_nm * engine_radps,
                converter_loss_w: torques.pump_nm * engine_radps - torques.turbine_nm * input_radps,
                clutch_heat_w: lockup.heat_w,
                ..Evaluation::default()
            };
            (evaluation, torques.turbine_nm + lockup.output_nm)
        };
        let clutch = match self.state.phase {
            ShiftPhase::Engaged => ClutchTorque { input_nm, output_nm: input_nm * ratio, heat_w: 0.0 },
            ShiftPhase::Torque { from_gear, elapsed_s } => {
                let ratios = (drive.transmission.overall_ratio(from_gear), ratio);
                gear_shift::torque_phase(input_nm, elapsed_s / TORQUE_PHASE_S, ratios, wheel_radps)
            }
            ShiftPhase::Inertia { from_gear, elapsed_s } => {
                let ratios = (drive.transmission.overall_ratio(from_gear), ratio);
                let remaining = (self.inertia_phase_time_s() - elapsed_s).max(MIN_REMAINING_S);
                let inertia = self.input_inertia_kgm2();
                let clutch = gear_shift::inertia_phase(input_nm, inertia, input_radps, ratios, wheel_radps, remaining);
                evaluation.input_rate_radps2 = (input_nm - clutch.input_nm) / inertia;
                if self.state.locked {
                    evaluation.engine_rate_radps2 = evaluation.input_rate_radps2;
                }
                clutch
            }
        };
        evaluation.output_nm = clutch.output_nm;
        evaluation.clutch_heat_w += clutch.heat_w;
        evaluation
    }

    /// The planned inertia phase: the shift time less the torque phase.
    fn inertia_phase_time_s(&self) -> f64 {
        (self.drive.transmission.shift_time_s - TORQUE_PHASE_S).max(0.05)
    }

    /// Advances one control tick of `period_s`.
    pub fn tick(&mut self, period_s: f64, throttle: f64, wheel_radps: f64, vehicle_speed_mps: f64) -> DriveOutput {
        self.schedule_tick(period_s, throttle, vehicle_speed_mps);
        let wheel = wheel_radps.max(0.0);
        let held_ratio = self.held_ratio();
        let (engine, converter) = (&self.drive.engine, &self.drive.converter);
        let efficiency = self.drive.transmission.efficiency;
        if let Some(ratio) = held_ratio {
            self.state.turbine_speed_radps = wheel * ratio;
        }
        let idle = engine.idle_speed_radps;
        if self.state.locked && held_ratio.is_some() && self.state.turbine_speed_radps < idle {
            // Too slow to stay locked: the engine would stall.
            self.state.locked = false;
        }
        // Engaging only above idle, with margin, so that it cannot chatter.
        let engaging = !self.state.locked
            && self.state.phase == ShiftPhase::Engaged
            && converter.locked_in(self.state.shift.gear)
            && self.state.turbine_speed_radps >= 1.1 * idle;
        if !engaging {
            self.state.lockup_elapsed_s = 0.0;
        }
        let step = period_s / SUBSTEPS as f64;
        let (mut output_sum, mut engine_sum) = (0.0, 0.0);
        let mut energy = self.state.energy;
        let (mut engine_radps, mut input_radps) = (self.state.engine.speed_radps, self.state.turbine_speed_radps);
        if self.state.locked && held_ratio.is_some() {
            engine_radps = input_radps;
        }
        // Locked with the input held by a gear, the engine turns with the
        // input, whose speed the tick does not move: every substep's midpoint
        // is the same point, and the start's rates are not read.
        let held_and_locked = self.state.locked && !matches!(self.state.phase, ShiftPhase::Inertia { .. });
        let mut held_point = None;
        // The substeps' speed ratios stay near the start's: one search of
        // the λ table a tick, then its cell first (a hint only: locked, the
        // converter is not read, and a cell the ratio leaves is searched).
        let converter_cell = if self.state.locked { 0 } else { converter.cell_at(engine_radps, input_radps) };
        for _ in 0..SUBSTEPS {
            let at = |this: &Self, omega_e: f64, omega_in: f64| {
                let omega_e = if this.state.locked { omega_in } else { omega_e };
                this.evaluate(throttle, wheel, (omega_e, omega_in), engaging, converter_cell)
            };
            let free_input = matches!(self.state.phase, ShiftPhase::Inertia { .. });
            let (middle, omega_e) = if held_and_locked {
                (*held_point.get_or_insert_with(|| at(self, input_radps, input_radps)), input_radps)
            } else {
                let start = at(self, engine_radps, input_radps);
                let middle_engine = (engine_radps + 0.5 * step * start.engine_rate_radps2).max(0.0);
                let middle_input = if free_input {
                    (input_radps + 0.5 * step * start.input_rate_radps2).max(0.0)
                } else {
                    input_radps
                };
                let omega_e = if self.state.locked { middle_input } else { middle_engine };
                (at(self, middle_engine, middle_input), omega_e)
            };
            energy.engine_work_j += middle.engine_nm * omega_e * step;
            energy.converter_loss_j += middle.converter_loss_w * step;
            energy.clutch_loss_j += middle.clutch_heat_w * step;
            energy.accessory_j += middle.accessory_w * step;
            let output =
                if middle.output_nm >= 0.0 { middle.output_nm * efficiency } else { middle.output_nm / efficiency };
            energy.gearbox_loss_j += (middle.output_nm - output) * wheel * step;
            output_sum += output;
            engine_sum += middle.engine_nm;
            if free_input {
                input_radps = (input_radps + step * middle.input_rate_radps2).max(0.0);
                if self.synchronised(wheel, input_radps) {
                    input_radps = self.close_shift(wheel, input_radps, &mut energy);
                }
            }
            engine_radps = if self.state.locked {
                input_radps
            } else {
                (engine_radps + step * middle.engine_rate_radps2).max(0.0)
            };
            if engaging {
                self.state.lockup_elapsed_s += step;
            }
        }
        self.state.engine.speed_radps = engine_radps;
        self.state.turbine_speed_radps = input_radps;
        self.state.energy = energy;
        self.advance_phase(period_s, wheel, engaging);
        let engine_nm = engine_sum / SUBSTEPS as f64;
        let fuel_rate = self.drive.engine.fuel_rate_kg_per_s(self.state.engine.speed_radps, engine_nm);
        self.state.fuel_kg += fuel_rate * period_s;
        // What turns with the wheels over the next tick, the phase it ends in.
        let reflected = self.held_ratio().map_or(0.0, |ratio| self.input_inertia_kgm2() * ratio * ratio);
        DriveOutput {
            wheel_torque_nm: output_sum / SUBSTEPS as f64,
            reflected_inertia_kgm2: reflected,
            engine_torque_nm: engine_nm,
            fuel_rate_kg_per_s: fuel_rate,
        }
    }

    /// Whether the input, in an inertia phase, has reached the new gear's
    /// speed (from above in an up-shift, from below in a down-shift).
    fn synchronised(&self, wheel_radps: f64, input_radps: f64) -> bool {
        let ShiftPhase::Inertia { from_gear, .. } = self.state.phase else { return false };
        let target = wheel_radps * self.drive.transmission.overall_ratio(self.state.shift.gear);
        if self.state.shift.gear > from_gear {
            input_radps <= target + SYNCHRONISED_RADPS
        } else {
            input_radps >= target - SYNCHRONISED_RADPS
        }
    }

    /// Closes the on-coming clutch: the input takes the new gear's speed, the
    /// last slip's kinetic energy booked as the clutch's heat; returns the
    /// input speed.
    fn close_shift(&mut self, wheel_radps: f64, input_radps: f64, energy: &mut DrivelineEnergy) -> f64 {
        let target = wheel_radps * self.drive.transmission.overall_ratio(self.state.shift.gear);
        energy.clutch_loss_j += 0.5 * self.input_inertia_kgm2() * (input_radps.powi(2) - target.powi(2));
        if self.state.locked {
            self.state.engine.speed_radps = target;
        }
        self.state.phase = ShiftPhase::Engaged;
        target
    }

    /// After a tick's integration: the torque phase gives way to the
    /// inertia phase, a synchronised clutch closes (its last slip's energy
    /// booked as its heat), the lock-up clutch closes once the engine has
    /// come down to the turbine.
    fn advance_phase(&mut self, period_s: f64, wheel_radps: f64, engaging: bool) {
        match self.state.phase {
            ShiftPhase::Engaged => {}
            ShiftPhase::Torque { from_gear, elapsed_s } => {
                let elapsed_s = elapsed_s + period_s;
                self.state.phase = if elapsed_s >= TORQUE_PHASE_S - 1e-9 {
                    ShiftPhase::Inertia { from_gear, elapsed_s: 0.0 }
                } else {
                    ShiftPhase::Torque { from_gear, elapsed_s }
                };
            }
            ShiftPhase::Inertia { from_gear, elapsed_s } => {
                let elapsed_s = elapsed_s + period_s;
                self.state.phase = ShiftPhase::Inertia { from_gear, elapsed_s };
                if elapsed_s >= INERTIA_PHASE_LIMIT * self.inertia_phase_time_s() {
                    let mut energy = self.state.energy;
                    let input = self.close_shift(wheel_radps, self.state.turbine_speed_radps, &mut energy);
                    self.state.energy = energy;
                    self.state.turbine_speed_radps = input;
                }
            }
        }
        if engaging && self.state.engine.speed_radps - self.state.turbine_speed_radps <= SYNCHRONISED_RADPS {
            let engine_side = self.engine_side_inertia_kgm2();
            let turbine = self.state.turbine_speed_radps;
            self.state.energy.clutch_loss_j +=
                0.5 * engine_side * (self.state.engine.speed_radps.powi(2) - turbine.powi(2));
            self.state.engine.speed_radps = turbine;
            self.state.locked = true;
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::vehicle::build;
    use crate::vehicle::gear_shift::ShiftPhase;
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
        // Stall: T_e(ω) − P_acc/ω = (ω/K(0))²; with the full-load curve
        // about 2150 rpm.
        let mut driveline = driveline();
        for _ in 0..500 {
            driveline.tick(0.01, 1.0, 0.0, 0.0);
        }
        let rpm = crate::units::rpm_from_radps(driveline.state.engine.speed_radps);
        assert!((2000.0..=2300.0).contains(&rpm), "{rpm} rpm");
        let speed = driveline.state.engine.speed_radps;
        let engine = &driveline.drive.engine;
        let engine_nm = engine.full_load_torque_nm(speed) - engine.accessory_torque_nm(speed);
        let pump_nm = driveline.drive.converter.torques(speed, 0.0).pump_nm;
        assert_relative_eq!(engine_nm, pump_nm, max_relative = 0.01);
    }

    #[test]
    fn regression_a_shift_dips_the_wheel_torque_without_cutting_it_and_the_input_slows_through_the_clutch() {
        // The shift used to hold the wheel torque at zero for 0.4 s.
        let mut driveline = driveline();
        // Driving: the engine above the turbine (337 rad/s in 1st).
        driveline.state.engine.speed_radps = 380.0;
        driveline.state.shift.time_in_gear_s = 1.0;
        // 12 m/s at light throttle: up-shift to 2nd on the first tick.
        let wheel = 12.0 / 0.432;
        let mut phases = Vec::new();
        let mut torques = Vec::new();
        for _ in 0..60 {
            torques.push(driveline.tick(0.01, 0.3, wheel, 12.0).wheel_torque_nm);
            phases.push(driveline.state.phase);
        }
        assert_eq!(driveline.state.shift.gear, 2);
        assert!(matches!(phases[0], ShiftPhase::Torque { from_gear: 1, .. }), "{:?}", phases[0]);
        assert!(phases.iter().any(|phase| matches!(phase, ShiftPhase::Inertia { from_gear: 1, .. })));
        let engaged_at = phases.iter().position(|phase| *phase == ShiftPhase::Engaged).expect("synchronised");
        assert!((20..=50).contains(&engaged_at), "the shift took {engaged_at} ticks");
        assert!(torques.iter().all(|torque| *torque > 0.0), "never cut: {torques:?}");
        let ratio = driveline.drive.transmission.overall_ratio(2);
        assert_relative_eq!(driveline.state.turbine_speed_radps, wheel * ratio, max_relative = 1e-9);
        assert!(driveline.state.energy.clutch_loss_j > 0.0);
    }

    /// The driveline locked in `gear`, held there `time_in_gear_s`, with the
    /// engine turning with wheels rolling at `speed_mps`; and their spin.
    fn locked(gear: usize, speed_mps: f64, time_in_gear_s: f64) -> (ConventionalDriveline, f64) {
        let mut driveline = driveline();
        let wheel = speed_mps / 0.432;
        driveline.state.shift = ShiftState { gear, time_in_gear_s };
        driveline.state.locked = true;
        driveline.state.engine.speed_radps = wheel * driveline.drive.transmission.overall_ratio(gear);
        (driveline, wheel)
    }

    /// Locked in a gear, the engine turns with the wheels: a tick's output
    /// is the crankshaft's torque less the accessories' through the gear,
    /// and its work is that torque at that speed over the whole tick.
    #[test]
    fn a_locked_tick_passes_the_crankshaft_s_torque_through_the_gear() {
        let (mut driveline, wheel) = locked(4, 20.0, 10.0);
        let ratio = driveline.drive.transmission.overall_ratio(4);
        let speed = wheel * ratio;
        let output = driveline.tick(0.01, 0.3, wheel, 20.0);
        let engine = &driveline.drive.engine;
        let crank_nm = engine.torque_at_throttle_nm(0.3, speed);
        let shaft_nm = crank_nm - engine.accessory_torque_nm(speed);
        let efficiency = driveline.drive.transmission.efficiency;
        assert_eq!(driveline.state.shift.gear, 4);
        assert_eq!(driveline.state.engine.speed_radps, speed);
        assert_relative_eq!(output.engine_torque_nm, crank_nm, max_relative = 1e-12);
        assert_relative_eq!(output.wheel_torque_nm, shaft_nm * ratio * efficiency, max_relative = 1e-12);
        assert_relative_eq!(driveline.state.energy.engine_work_j, crank_nm * speed * 0.01, max_relative = 1e-12);
    }

    #[test]
    fn regression_a_pedal_the_gear_engaged_cannot_answer_kicks_down() {
        // HWFET at 297–305 s: locked in 3rd at 1200 rpm with the pedal near
        // the floor, the engine's share of the most power any gear gives was
        // under the light-throttle line, and the box never shifted down.
        let hold = |throttle: f64| {
            let (mut driveline, wheel) = locked(3, 13.0, 1.0);
            for _ in 0..20 {
                driveline.tick(0.01, throttle, wheel, 13.0);
            }
            driveline.state.shift.gear
        };
        assert!(hold(0.9) < 3, "kicks down");
        assert_eq!(hold(0.2), 3, "light pedal keeps the gear");
    }

    #[test]
    fn regression_a_kick_down_holds_while_the_pedal_swings_and_lets_go_when_lifted() {
        // At 30 m/s in 4th a pedal of 0.75 kicks down to 3rd, while 0.6
        // would shift back up: the PID driver's pedal swinging between the
        // two shifted the box every half second on HWFET (15 reversals).
        let (mut driveline, wheel) = locked(4, 30.0, 1.0);
        let mut gears = vec![4];
        for tick in 0..400 {
            let pedal = if (tick / 50) % 2 == 0 { 0.75 } else { 0.6 };
            driveline.tick(0.01, pedal, wheel, 30.0);
            gears.push(driveline.state.shift.gear);
        }
        let changes = gears.windows(2).filter(|pair| pair[0] != pair[1]).count();
        assert_eq!((changes, driveline.state.shift.gear), (1, 3), "one kick-down, held: {gears:?}");
        // Lifted by more than the release: back up to 4th.
        for _ in 0..100 {
            driveline.tick(0.01, 0.3, wheel, 30.0);
        }
        assert_eq!(driveline.state.shift.gear, 4);
    }
}
