//! The rear traction motor and its inverter (thesis section 5.4, Table
//! A.1): 190 N·m up to the base speed ω_b = P_peak/T_peak, constant peak
//! power above it, nothing beyond the maximum speed.
//!
//! Losses, generated unless a measured efficiency map is given, with
//! s = ω/ω_max and T the electromagnetic (air-gap) torque:
//!
//!   P_cu = P_cu,peak·(T/T_peak)²            copper, ∝ current²
//!   P_fe = P_fe,max·s^1.5                    iron (hysteresis and eddy)
//!   P_ac = T·ω + P_cu + P_fe
//!   P_dc = P_ac + P_inv,0 + k_inv·|P_ac|     inverter
//!
//! With the inverter idle (T = 0) the stator carries no current: no
//! copper, iron or inverter loss, and P_dc = 0 (D28). Friction and windage,
//! P_fw = P_fw,max·(s + s³)/2, are a mechanical drag on the shaft whatever
//! the inverter does: the shaft gives T − T_fw with T_fw = P_fw/ω.
//!
//! With a map η(ω, |T|) instead: P_dc = T·ω/η motoring, T·ω·η generating,
//! and the map's η already holds the friction.
//!
//! Signs: torque and mechanical power positive motoring; electrical power
//! P_dc positive drawn from the bus.

use crate::table::Table2;

/// Built from its spec by `vehicle::build`, which works out the
/// reciprocals beside the fields: to change a field, change the spec and
/// build again.
#[derive(Debug, Clone, PartialEq)]
pub struct MotorParams {
    pub peak_torque_nm: f64,
    pub peak_power_w: f64,
    pub continuous_power_w: f64,
    pub max_speed_radps: f64,
    pub gear_ratio: f64,
    pub gear_efficiency: f64,
    pub rotor_inertia_kgm2: f64,
    pub torque_time_constant_s: f64,
    pub copper_loss_at_peak_torque_w: f64,
    pub iron_loss_at_max_speed_w: f64,
    pub friction_loss_at_max_speed_w: f64,
    pub inverter_constant_loss_w: f64,
    pub inverter_loss_fraction: f64,
    /// Measured efficiency over (speed rad/s, |torque| N·m).
    pub(crate) efficiency_map: Option<Table2>,
    /// 1/T_peak, 1/ω_max and ω_b = P_peak/T_peak, worked out when the motor
    /// is built (`vehicle::build`): a division each interval of a backward
    /// run held the divider (docs/PERFORMANCE.md).
    pub(crate) peak_torque_reciprocal_per_nm: f64,
    pub(crate) max_speed_reciprocal_s_per_rad: f64,
    pub(crate) base_speed_radps: f64,
    /// 1/(G·η_g): the shaft torque per wheel torque driving.
    pub(crate) reduction_reciprocal: f64,
}

impl MotorParams {
    /// ω_b = P_peak/T_peak, rad/s.
    pub fn base_speed_radps(&self) -> f64 {
        self.base_speed_radps
    }

    /// The torque limit at this speed (either sign), N·m.
    pub fn max_torque_nm(&self, speed_radps: f64) -> f64 {
        let speed = speed_radps.abs();
        if speed > self.max_speed_radps {
            0.0
        } else if speed <= self.base_speed_radps() {
            self.peak_torque_nm
        } else {
            self.peak_power_w / speed
        }
    }

    /// Electromagnetic losses before the inverter, W, ≥ 0 (0 at T = 0).
    pub fn motor_loss_w(&self, torque_nm: f64, speed_radps: f64) -> f64 {
        if torque_nm == 0.0 {
            return 0.0;
        }
        self.copper_loss_at_peak_torque_w * (torque_nm * self.peak_torque_reciprocal_per_nm).powi(2)
            + self.iron_loss_w(speed_radps)
    }

    /// P_fe = P_fe,max·s^1.5, W (s·√s: `powf` was 14 % of a backward run).
    fn iron_loss_w(&self, speed_radps: f64) -> f64 {
        let share = speed_radps.abs() * self.max_speed_reciprocal_s_per_rad;
        self.iron_loss_at_max_speed_w * share * share.sqrt()
    }

    /// Friction and windage as a torque opposing rotation, N·m (signed
    /// against `speed_radps`); it fades out below 1 rad/s so that a
    /// standing rotor feels none.
    pub fn friction_torque_nm(&self, speed_radps: f64) -> f64 {
        if self.efficiency_map.is_some() {
            return 0.0;
        }
        let share = speed_radps.abs() * self.max_speed_reciprocal_s_per_rad;
        // P_fw/ω = P_fw,max·(1 + s²)/(2·ω_max).
        let magnitude =
            self.friction_loss_at_max_speed_w * 0.5 * (1.0 + share * share) * self.max_speed_reciprocal_s_per_rad;
        -magnitude * speed_radps.clamp(-1.0, 1.0)
    }

    /// Electrical power drawn from the bus (negative: fed back) at an
    /// electromagnetic torque, W; 0 with the inverter idle.
    pub fn electrical_power_w(&self, torque_nm: f64, speed_radps: f64) -> f64 {
        if torque_nm == 0.0 {
            return 0.0;
        }
        let mechanical = torque_nm * speed_radps;
        if let Some(map) = &self.efficiency_map {
            let efficiency = map.lookup(speed_radps.abs(), torque_nm.abs()).clamp(1e-3, 1.0);
            return if mechanical >= 0.0 { mechanical / efficiency } else { mechanical * efficiency };
        }
        let terminal = mechanical + self.motor_loss_w(torque_nm, speed_radps);
        terminal + self.inverter_constant_loss_w + self.inverter_loss_fraction * terminal.abs()
    }

    /// The electromagnetic torque of the sign of `target_w` whose electrical
    /// power is `target_w` (drawn > 0, fed back < 0), within ±`limit_nm`, on
    /// the monotonic P_dc(T); where no torque reaches it, the limit. Used
    /// only when a bus limit binds, at every interval of a full battery, so
    /// it solves the loss model's quadratic where it can
    /// (`closed_form_torque_nm`) and otherwise brackets the root by
    /// the Illinois method (crate::root); it returns the feasible side,
    /// P_dc ≤ target, within 10⁻¹² of the limit.
    pub fn torque_for_electrical_power_nm(&self, target_w: f64, speed_radps: f64, limit_nm: f64) -> f64 {
        let sign = if target_w >= 0.0 { 1.0 } else { -1.0 };
        let high_excess = sign * self.electrical_power_w(sign * limit_nm, speed_radps) - target_w.abs();
        if high_excess <= 0.0 {
            return sign * limit_nm;
        }
        self.torque_short_of_limit_nm(target_w, speed_radps, limit_nm, high_excess)
    }

    /// [`Self::torque_for_electrical_power_nm`] where the limit is known to
    /// overshoot: `high_excess` > 0 is how far, s·P_dc(s·limit) − |target|
    /// with s the target's sign (the caller has P_dc at the limit already).
    // Called each interval of a backward run: a call there spills the
    // loop's live floats to the stack (docs/PERFORMANCE.md).
    #[inline(always)]
    pub fn torque_short_of_limit_nm(&self, target_w: f64, speed_radps: f64, limit_nm: f64, high_excess: f64) -> f64 {
        let sign = if target_w >= 0.0 { 1.0 } else { -1.0 };
        let excess = |magnitude: f64| sign * self.electrical_power_w(sign * magnitude, speed_radps) - target_w.abs();
        if let Some(torque) = self.closed_form_torque_nm(target_w, speed_radps) {
            let magnitude = (sign * torque).clamp(0.0, limit_nm);
            if excess(magnitude) <= 0.0 {
                return sign * magnitude;
            }
            // The feasible side of the root, as the bracket returns it.
            let magnitude = magnitude * (1.0 - 1e-12);
            if excess(magnitude) <= 0.0 {
                return sign * magnitude;
            }
        }
        let bracket = ((0.0, -target_w.abs()), (limit_nm, high_excess));
        let (low, _) = crate::root::illinois(excess, bracket.0, bracket.1, 1e-12 * limit_nm);
        sign * low
    }

    /// With generated losses, P_dc(T) at a fixed speed is quadratic in T on
    /// each side of P_ac = 0: P_ac = T·ω + a·T² + P_fe and
    /// P_dc = P_ac + P_inv,0 + k·|P_ac|. The torque on its rising branch
    /// (T > −ω/(2a)) whose P_dc is `target_w`, where one exists; `None` with
    /// a map, at standstill or past the quadratic's reach (the caller
    /// brackets instead).
    fn closed_form_torque_nm(&self, target_w: f64, speed_radps: f64) -> Option<f64> {
        if self.efficiency_map.is_some() || speed_radps <= 1e-6 || self.copper_loss_at_peak_torque_w <= 0.0 {
            return None;
        }
        let k = self.inverter_loss_fraction;
        let net = target_w - self.inverter_constant_loss_w;
        let ac = if net >= 0.0 { net / (1.0 + k) } else { net / (1.0 - k) };
        let a = self.copper_loss_at_peak_torque_w / (self.peak_torque_nm * self.peak_torque_nm);
        let discriminant = speed_radps * speed_radps - 4.0 * a * (self.iron_loss_w(speed_radps) - ac);
        (discriminant >= 0.0).then(|| (-speed_radps + discriminant.sqrt()) / (2.0 * a))
    }

    /// Efficiency of motor and inverter together, at the shaft: shaft over
    /// electrical power motoring, electrical over shaft generating (0 where
    /// no power passes or losses exceed what generating gives).
    pub fn efficiency(&self, torque_nm: f64, speed_radps: f64) -> f64 {
        let shaft = (torque_nm + self.friction_torque_nm(speed_radps)) * speed_radps;
        let electrical = self.electrical_power_w(torque_nm, speed_radps);
        if shaft > 0.0 && electrical > 0.0 {
            shaft / electrical
        } else if shaft < 0.0 {
            (electrical / shaft).max(0.0)
        } else {
            0.0
        }
    }

    /// The best efficiency over the envelope, motoring, with its speed and
    /// torque: a scan every 1 % of the speed range and torque limit.
    pub fn peak_efficiency(&self) -> (f64, f64, f64) {
        let mut best = (0.0, 0.0, 0.0);
        for i in 1..=100 {
            let speed = self.max_speed_radps * f64::from(i) / 100.0;
            for j in 1..=100 {
                let torque = self.max_torque_nm(speed) * f64::from(j) / 100.0;
                let efficiency = self.efficiency(torque, speed);
                if efficiency > best.0 {
                    best = (efficiency, speed, torque);
                }
            }
        }
        best
    }
}

/// Motor speed for a wheel speed through the reduction, rad/s.
pub fn motor_speed_radps(motor: &MotorParams, wheel_radps: f64) -> f64 {
    wheel_radps * motor.gear_ratio
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::config::vehicle::VehicleSpec;
    use crate::units::rpm_from_radps;
    use crate::vehicle::build;
    use approx::assert_relative_eq;

    fn motor() -> MotorParams {
        let spec = VehicleSpec::builtin("pacifica-phev").expect("built-in").expect("valid");
        build::motor(spec.motor.as_ref().expect("a motor"))
    }

    #[test]
    fn the_envelope_is_190_nm_to_about_3370_rpm_then_67_kw() {
        // P/T = 67 kW / 190 N·m: base speed about 3370 rpm (D34 F15).
        let motor = motor();
        assert!((rpm_from_radps(motor.base_speed_radps()) - 3367.0).abs() < 5.0);
        assert_eq!(motor.max_torque_nm(100.0), 190.0);
        assert_relative_eq!(motor.max_torque_nm(1000.0) * 1000.0, 67_000.0, max_relative = 1e-12);
        assert_eq!(motor.max_torque_nm(motor.max_speed_radps + 1.0), 0.0);
        // 100 km/h on 0.432 m through 17.5:1 turns about 10,700 rpm.
        let wheel = 100.0 / 3.6 / 0.432;
        assert!((rpm_from_radps(motor_speed_radps(&motor, wheel)) - 10_746.0).abs() < 5.0);
    }

    #[test]
    fn peak_efficiency_is_that_of_an_induction_motor_and_inverter() {
        // About 0.91–0.92 for motor and inverter together (D34 F16).
        let (efficiency, speed, torque) = motor().peak_efficiency();
        assert!((0.90..=0.93).contains(&efficiency), "{efficiency} at {} rpm, {torque} N·m", rpm_from_radps(speed));
    }

    #[test]
    fn generating_returns_less_than_the_shaft_gives_and_motoring_draws_more() {
        let motor = motor();
        let (torque, speed) = (100.0, 500.0);
        assert!(motor.electrical_power_w(torque, speed) > torque * speed);
        let fed_back = motor.electrical_power_w(-torque, speed);
        assert!(fed_back < 0.0 && fed_back > -torque * speed);
        let shaft = (-torque + motor.friction_torque_nm(speed)) * speed;
        assert_relative_eq!(motor.efficiency(-torque, speed), fed_back / shaft, max_relative = 1e-12);
    }

    /// Regression: the idle inverter drew iron, friction and standby losses
    /// from the battery, 2.9 kW at 100 km/h with no torque asked.
    #[test]
    fn an_idle_inverter_draws_nothing_and_friction_drags_the_shaft() {
        let motor = motor();
        let speed = 100.0 / 3.6 / 0.432 * 17.5;
        assert_eq!(motor.electrical_power_w(0.0, speed), 0.0);
        let drag = motor.friction_torque_nm(speed);
        // P_fw at s = 0.733: 1000·(0.733 + 0.394)/2 = 563 W, as a torque.
        let share = speed / motor.max_speed_radps;
        assert_relative_eq!(-drag * speed, 1000.0 * 0.5 * (share + share.powi(3)), max_relative = 1e-12);
        assert_eq!(motor.friction_torque_nm(0.0), 0.0);
        assert!(motor.friction_torque_nm(-speed) > 0.0, "drag opposes rotation either way");
    }

    #[test]
    fn locked_rotor_and_overspeed_saturate_without_nan() {
        let motor = motor();
        // Locked rotor: full torque at no speed draws copper and inverter losses only.
        let locked = motor.electrical_power_w(190.0, 0.0);
        assert!(locked.is_finite() && locked > 5000.0 && locked < 6000.0, "{locked}");
        assert_eq!(motor.efficiency(190.0, 0.0), 0.0);
        // Past the top speed no torque is available, so none is drawn.
        let over = motor.max_speed_radps * 1.2;
        assert_eq!(motor.max_torque_nm(over), 0.0);
        let torque = motor.torque_for_electrical_power_nm(30_000.0, over, motor.max_torque_nm(over));
        assert_eq!(torque, 0.0);
    }

    #[test]
    fn the_torque_for_a_power_inverts_the_electrical_power() {
        let motor = motor();
        for (power, speed) in [(20_000.0, 800.0), (-15_000.0, 1200.0), (5_000.0, 100.0)] {
            let torque = motor.torque_for_electrical_power_nm(power, speed, 190.0);
            assert_relative_eq!(motor.electrical_power_w(torque, speed), power, max_relative = 1e-9);
            // The bracket's feasible end: never past the bus's limit.
            assert!(power.signum() * motor.electrical_power_w(torque, speed) <= power.abs());
        }
        // A bus that takes nothing (a full battery asks for −0 W): the
        // inverter idles, drawing nothing and feeding nothing back.
        let torque = motor.torque_for_electrical_power_nm(-0.0, 900.0, 190.0);
        assert_eq!((torque, motor.electrical_power_w(torque, 900.0)), (0.0, 0.0));
        // Asking more than the envelope gives gives the envelope.
        assert_eq!(motor.torque_for_electrical_power_nm(1.0e6, 800.0, 83.75), 83.75);
    }

    #[test]
    fn the_quadratic_solve_agrees_with_the_bracket_over_the_envelope() {
        let motor = motor();
        for speed in [5.0, 100.0, 400.0, 800.0, 1200.0, 1450.0] {
            let limit = motor.max_torque_nm(speed);
            for power in [-60_000.0_f64, -20_000.0, -3000.0, -100.0, 50.0, 2000.0, 15_000.0, 40_000.0, 66_000.0] {
                let sign: f64 = if power >= 0.0 { 1.0 } else { -1.0 };
                let excess = |magnitude: f64| sign * motor.electrical_power_w(sign * magnitude, speed) - power.abs();
                if excess(limit) <= 0.0 {
                    continue;
                }
                let (low, _) =
                    crate::root::illinois(excess, (0.0, -power.abs()), (limit, excess(limit)), 1e-12 * limit);
                let torque = motor.torque_for_electrical_power_nm(power, speed, limit);
                assert!(
                    (torque - sign * low).abs() <= 1e-9 * limit,
                    "{power} W at {speed}: {torque} vs {}",
                    sign * low
                );
                assert!(sign * motor.electrical_power_w(torque, speed) <= power.abs(), "{power} W at {speed}");
            }
        }
    }
}
