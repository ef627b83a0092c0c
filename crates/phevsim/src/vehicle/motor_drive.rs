//! The rear electric driveline (Fig. 5.1): the traction motor through its
//! single reduction G (17.5:1, Table A.1) and differential to the rear
//! wheels. The motor is always geared to the wheels: it spins with them, and
//! its friction and rotor inertia load them whether or not it is powered.
//!
//! Torques: T is the motor's electromagnetic torque; the shaft gives
//! T + T_fw(ω) (T_fw opposes the spin); the axle gets
//! (T + T_fw)·G·η_g driving and (T + T_fw)·G/η_g when the wheels drive it.
//! The commanded torque reaches T through the first-order lag of section
//! 5.4.1, T ← T_cmd + (T − T_cmd)·e^(−Δt/τ), exact over a held tick.
//!
//! Signs: torque positive driving forward; electrical power positive drawn.

use super::DrivenWheels;
use crate::electric::{BusLimits, MotorParams};

/// The rear driveline's parameters.
#[derive(Debug, Clone, PartialEq)]
pub struct MotorDrive {
    pub motor: MotorParams,
    pub wheels: DrivenWheels,
    pub rolling_radius_m: f64,
    /// `[control.regen] strategy = "off"` clears it.
    pub regeneration_enabled: bool,
    /// No regeneration below this vehicle speed, m/s (section 7.1.1).
    pub regeneration_min_speed_mps: f64,
    /// 1/r, 1/m, worked out when the drive is built (`vehicle::build`), as
    /// the motor's reciprocals are.
    pub(crate) rolling_radius_reciprocal_per_m: f64,
}

/// The motor's lagged electromagnetic torque, N·m.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct MotorState {
    pub torque_nm: f64,
}

/// The motor's point over one interval.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct MotorOperatingPoint {
    pub speed_radps: f64,
    /// Electromagnetic torque, N·m.
    pub torque_nm: f64,
    /// Total torque the motor puts on its axle, N·m.
    pub wheel_torque_nm: f64,
    /// Drawn from the bus (negative: fed back), W.
    pub electrical_power_w: f64,
}

/// One forward tick's command in EV mode.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct EvCommand {
    /// The motor's electromagnetic torque command, N·m.
    pub torque_nm: f64,
    /// The share of the brake pedal left to the friction brakes, in [0, 1].
    pub friction_pedal: f64,
}

impl MotorDrive {
    /// The motor's speed for a wheel speed, rad/s.
    pub fn motor_speed_radps(&self, wheel_radps: f64) -> f64 {
        wheel_radps * self.motor.gear_ratio
    }

    /// Rotor inertia reflected to the axle, J·G², kg·m² in all.
    pub fn reflected_inertia_kgm2(&self) -> f64 {
        self.motor.rotor_inertia_kgm2 * self.motor.gear_ratio * self.motor.gear_ratio
    }

    /// Limits: the electromagnetic torques the motor's envelope and the bus
    /// allow at this speed, (most braking ≤ 0, most driving ≥ 0), N·m.
    pub fn torque_range_nm(&self, speed_radps: f64, bus: &BusLimits) -> (f64, f64) {
        (self.most_braking_torque_nm(speed_radps, bus), self.most_driving_torque_nm(speed_radps, bus))
    }

    /// The driving end of [`Self::torque_range_nm`], ≥ 0, for a caller that
    /// needs only it (each end may take a solve).
    // Called each interval of a backward run: a call there spills the
    // loop's live floats to the stack (docs/PERFORMANCE.md).
    #[inline(always)]
    pub fn most_driving_torque_nm(&self, speed_radps: f64, bus: &BusLimits) -> f64 {
        let motor = &self.motor;
        let envelope = motor.max_torque_nm(speed_radps);
        // The solve starts from the power at the envelope found here.
        let discharge = bus.discharge_w();
        let drawn_at_envelope = motor.electrical_power_w(envelope, speed_radps);
        let drive = if drawn_at_envelope > discharge {
            motor.torque_short_of_limit_nm(discharge, speed_radps, envelope, drawn_at_envelope - discharge.abs())
        } else {
            envelope
        };
        drive.max(0.0)
    }

    /// The braking end of [`Self::torque_range_nm`], ≤ 0: generating,
    /// P_dc ≥ −(what the storage accepts).
    // Called each interval of a backward run: a call there spills the
    // loop's live floats to the stack (docs/PERFORMANCE.md).
    #[inline(always)]
    pub fn most_braking_torque_nm(&self, speed_radps: f64, bus: &BusLimits) -> f64 {
        let motor = &self.motor;
        let envelope = motor.max_torque_nm(speed_radps);
        let charge = bus.charge_w();
        let fed_at_envelope = motor.electrical_power_w(-envelope, speed_radps);
        let brake = match (fed_at_envelope < -charge, charge > 0.0) {
            (false, _) => -envelope,
            (true, true) => motor.torque_short_of_limit_nm(-charge, speed_radps, envelope, -fed_at_envelope - charge),
            (true, false) => motor.torque_for_electrical_power_nm(-charge, speed_radps, envelope),
        };
        brake.min(0.0)
    }

    /// The torque on the axle for an electromagnetic torque, N·m.
    pub fn wheel_torque_nm(&self, torque_nm: f64, speed_radps: f64) -> f64 {
        let shaft = torque_nm + self.motor.friction_torque_nm(speed_radps);
        let ratio = self.motor.gear_ratio;
        if shaft >= 0.0 {
            shaft * ratio * self.motor.gear_efficiency
        } else {
            shaft * ratio / self.motor.gear_efficiency
        }
    }

    /// The electromagnetic torque that puts `wheel_nm` on the axle, N·m.
    pub fn torque_for_wheel_nm(&self, wheel_nm: f64, speed_radps: f64) -> f64 {
        let ratio = self.motor.gear_ratio;
        let shaft = if wheel_nm >= 0.0 {
            wheel_nm * self.motor.reduction_reciprocal
        } else {
            wheel_nm * self.motor.gear_efficiency / ratio
        };
        shaft - self.motor.friction_torque_nm(speed_radps)
    }

    /// Whether the motor may regenerate at this vehicle speed.
    pub fn may_regenerate(&self, speed_mps: f64) -> bool {
        self.regeneration_enabled && speed_mps > self.regeneration_min_speed_mps
    }

    /// The lag of section 5.4.1 over a held tick that leaves `decay` =
    /// e^(−Δt/τ) of a step (`lag::decay`, or `lag::HeldDecay`).
    pub fn lagged(state: MotorState, command_nm: f64, decay: f64) -> MotorState {
        MotorState { torque_nm: command_nm + (state.torque_nm - command_nm) * decay }
    }

    /// The backward solve over one interval for a wheel torque `wheel_nm`
    /// at this axle: the motor meets what its range allows, and the rotor's
    /// own spin-up J·α_m comes on top. Braking beyond what it may take is
    /// left to the friction brakes: the point's wheel torque is what the
    /// motor gives.
    // Called each interval of a backward run: a call there spills the
    // loop's live floats to the stack (docs/PERFORMANCE.md).
    #[inline(always)]
    pub fn backward(
        &self,
        wheel_nm: f64,
        speed_mps: f64,
        acceleration_mps2: f64,
        bus: &BusLimits,
    ) -> MotorOperatingPoint {
        let speed_radps = self.motor_speed_radps(speed_mps * self.rolling_radius_reciprocal_per_m);
        if speed_mps <= 0.0 {
            return MotorOperatingPoint::default();
        }
        let spin_up_nm = self.motor.rotor_inertia_kgm2
            * acceleration_mps2
            * self.rolling_radius_reciprocal_per_m
            * self.motor.gear_ratio;
        let needed = self.torque_for_wheel_nm(wheel_nm, speed_radps) + spin_up_nm;
        // A torque within the envelope that the bus gives or takes the power
        // of is its own point: P_dc(T) rises with T, so the end of the range
        // on its side is not nearer zero than it. A bus that takes nothing
        // idles the inverter (D47): not even a torque whose losses exceed
        // what it generates is its point.
        let point = |torque_nm: f64, electrical_power_w: f64| MotorOperatingPoint {
            speed_radps,
            torque_nm,
            wheel_torque_nm: self.wheel_torque_nm(torque_nm - spin_up_nm, speed_radps),
            electrical_power_w,
        };
        let regenerating = needed < 0.0 && self.may_regenerate(speed_mps);
        if (needed >= 0.0 || regenerating) && needed.abs() <= self.motor.max_torque_nm(speed_radps) {
            let power_w = self.motor.electrical_power_w(needed, speed_radps);
            let within = if regenerating {
                bus.charge_w() > 0.0 && power_w >= -bus.charge_w()
            } else {
                power_w <= bus.discharge_w()
            };
            if within {
                return point(needed, power_w);
            }
        }
        // Only the end of the range on the side asked is solved for.
        let torque_nm = if needed >= 0.0 {
            needed.min(self.most_driving_torque_nm(speed_radps, bus))
        } else if regenerating {
            needed.max(self.most_braking_torque_nm(speed_radps, bus))
        } else {
            0.0
        };
        point(torque_nm, self.motor.electrical_power_w(torque_nm, speed_radps))
    }

    /// EV mode's command for one tick (D29). Pedal in [−1, 1]. Driving, the
    /// accelerator asks pedal·T_max(ω) of the motor (eq. 6.1 with the motor
    /// alone), within the bus's limits. Braking, the brake pedal asks
    /// pedal·`full_brake_wheel_nm` in all; the motor takes what it may of it
    /// on the rear axle, and the friction brakes the rest, in proportion.
    /// `wheel_lock_risk` (an ABS cycle on a rear wheel) withdraws the motor.
    pub fn ev_command(
        &self,
        pedal: f64,
        speed_mps: f64,
        speed_radps: f64,
        bus: &BusLimits,
        full_brake_wheel_nm: f64,
        wheel_lock_risk: bool,
    ) -> EvCommand {
        if pedal >= 0.0 {
            let asked = pedal * self.motor.max_torque_nm(speed_radps);
            return EvCommand {
                torque_nm: asked.min(self.most_driving_torque_nm(speed_radps, bus)),
                friction_pedal: 0.0,
            };
        }
        let brake_pedal = (-pedal).min(1.0);
        if !self.may_regenerate(speed_mps) || wheel_lock_risk {
            return EvCommand { torque_nm: 0.0, friction_pedal: brake_pedal };
        }
        let asked_wheel_nm = brake_pedal * full_brake_wheel_nm;
        let most_braking = self.most_braking_torque_nm(speed_radps, bus);
        let regenerated_nm = self.torque_for_wheel_nm(-asked_wheel_nm, speed_radps).max(most_braking).min(0.0);
        let regenerated_wheel_nm = -self.wheel_torque_nm(regenerated_nm, speed_radps);
        let friction_share = (1.0 - regenerated_wheel_nm / asked_wheel_nm).clamp(0.0, 1.0);
        EvCommand { torque_nm: regenerated_nm, friction_pedal: brake_pedal * friction_share }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::config::vehicle::VehicleSpec;
    use crate::vehicle::build;
    use approx::assert_relative_eq;

    fn drive() -> MotorDrive {
        build::motor_drive(&VehicleSpec::builtin("pacifica-phev").expect("built-in").expect("valid")).expect("motor")
    }

    const OPEN: BusLimits = BusLimits {
        battery_discharge_w: 1.0e6,
        battery_charge_w: 1.0e6,
        ultracapacitor_discharge_w: 0.0,
        ultracapacitor_charge_w: 0.0,
        // No flow is found from these: the circuit is not read.
        battery_circuit: crate::electric::PackCircuit {
            open_circuit_voltage_v: 0.0,
            discharge_resistance_ohm: 0.0,
            charge_resistance_ohm: 0.0,
        },
    };

    #[test]
    fn wheel_and_motor_torques_invert_each_other_either_way() {
        let drive = drive();
        for (wheel, speed) in [(2000.0, 500.0), (-1500.0, 900.0), (10.0, 20.0)] {
            let torque = drive.torque_for_wheel_nm(wheel, speed);
            assert_relative_eq!(drive.wheel_torque_nm(torque, speed), wheel, max_relative = 1e-12);
        }
        // 190 N·m through 17.5:1 at 0.97: 3225 N·m at the axle, less friction.
        assert!((drive.wheel_torque_nm(190.0, 100.0) - 3225.25).abs() < 10.0);
    }

    #[test]
    fn the_bus_limits_the_torque_range() {
        let drive = drive();
        let speed = 1000.0;
        let (brake, most) = drive.torque_range_nm(speed, &OPEN);
        assert_relative_eq!(most, 67.0, max_relative = 1e-12);
        assert_relative_eq!(brake, -67.0, max_relative = 1e-12);
        let tight = BusLimits { battery_discharge_w: 20_000.0, battery_charge_w: 5000.0, ..OPEN };
        let (brake, most) = drive.torque_range_nm(speed, &tight);
        assert_relative_eq!(drive.motor.electrical_power_w(most, speed), 20_000.0, max_relative = 1e-9);
        assert_relative_eq!(drive.motor.electrical_power_w(brake, speed), -5000.0, max_relative = 1e-9);
    }

    #[test]
    fn ev_braking_gives_the_motor_what_it_can_take_and_the_rest_to_friction() {
        let drive = drive();
        // Below the base speed, where the envelope is the full 190 N·m.
        let (speed_mps, wheel_radps) = (5.0, 5.0 / 0.432);
        let speed_radps = drive.motor_speed_radps(wheel_radps);
        // A light stop: the motor alone.
        let light = drive.ev_command(-0.05, speed_mps, speed_radps, &OPEN, 10_000.0, false);
        assert!(light.torque_nm < 0.0);
        assert_relative_eq!(light.friction_pedal, 0.0, epsilon = 1e-12);
        assert_relative_eq!(-drive.wheel_torque_nm(light.torque_nm, speed_radps), 500.0, max_relative = 1e-9);
        // A hard one: the motor at its limit and friction for the rest.
        let hard = drive.ev_command(-0.8, speed_mps, speed_radps, &OPEN, 10_000.0, false);
        assert_relative_eq!(hard.torque_nm, -190.0, max_relative = 1e-12);
        let motor_share = -drive.wheel_torque_nm(-190.0, speed_radps) / 8000.0;
        assert_relative_eq!(hard.friction_pedal, 0.8 * (1.0 - motor_share), max_relative = 1e-9);
        // Below the minimum speed, or with a rear wheel cycling its ABS: friction only.
        let slow = drive.ev_command(-0.5, 1.0, 20.0, &OPEN, 10_000.0, false);
        assert_eq!((slow.torque_nm, slow.friction_pedal), (0.0, 0.5));
        let locking = drive.ev_command(-0.5, speed_mps, speed_radps, &OPEN, 10_000.0, true);
        assert_eq!(locking.torque_nm, 0.0);
    }

    #[test]
    fn backward_braking_below_the_minimum_speed_leaves_the_motor_idle() {
        let drive = drive();
        let point = drive.backward(-800.0, 1.0, 0.0, &OPEN);
        assert_eq!(point.torque_nm, 0.0);
        assert_eq!(point.electrical_power_w, 0.0);
        // Its friction still drags the axle.
        assert!(point.wheel_torque_nm < 0.0);
        let regenerating = drive.backward(-800.0, 10.0, -1.0, &OPEN);
        assert!(regenerating.electrical_power_w < 0.0);
        assert_relative_eq!(regenerating.wheel_torque_nm, -800.0, max_relative = 1e-9);
    }

    proptest::proptest! {
        /// The point is the torque asked held to the solved end of the range
        /// on its side, to the bit. The torque asked is taken without the
        /// solve where the bus gives or takes its power, so within the
        /// solve's 10⁻¹² of the end the point may be the torque asked, which
        /// the bus then powers.
        #[test]
        fn a_point_is_the_torque_asked_within_the_end_of_the_range(
            wheel_nm in -4000.0..4000.0f64,
            speed_mps in 0.1..45.0f64,
            discharge_w in 0.0..1.5e5f64,
            charge_w in proptest::prop_oneof![proptest::strategy::Just(0.0), 0.0..1.5e5f64],
        ) {
            let drive = drive();
            let bus = BusLimits { battery_discharge_w: discharge_w, battery_charge_w: charge_w, ..OPEN };
            let point = drive.backward(wheel_nm, speed_mps, 0.0, &bus);
            let speed_radps = drive.motor_speed_radps(speed_mps * drive.rolling_radius_reciprocal_per_m);
            let asked = drive.torque_for_wheel_nm(wheel_nm, speed_radps);
            let (braking_end, driving_end) = drive.torque_range_nm(speed_radps, &bus);
            let solved = if asked >= 0.0 {
                asked.min(driving_end)
            } else if drive.may_regenerate(speed_mps) {
                asked.max(braking_end)
            } else {
                0.0
            };
            if point.torque_nm.to_bits() != solved.to_bits() {
                proptest::prop_assert_eq!(point.torque_nm, asked);
                let beyond = if asked >= 0.0 { asked - driving_end } else { braking_end - asked };
                proptest::prop_assert!(beyond <= 1e-12 * drive.motor.max_torque_nm(speed_radps));
                proptest::prop_assert!(point.electrical_power_w <= discharge_w);
                proptest::prop_assert!(point.electrical_power_w >= -charge_w);
            }
            let power = drive.motor.electrical_power_w(point.torque_nm, speed_radps);
            proptest::prop_assert_eq!(point.electrical_power_w.to_bits(), power.to_bits());
            let wheel = drive.wheel_torque_nm(point.torque_nm, speed_radps);
            proptest::prop_assert_eq!(point.wheel_torque_nm.to_bits(), wheel.to_bits());
        }
    }
}
