//! The automatic transmission and final drive: fixed ratios with one
//! efficiency for gears and differential (thesis Tables 3.2 and A.1).
//!
//!   ω_in = ω_wheel·i_g·i_fd,
//!   T_wheel = T_in·i_g·i_fd·η  driving,   T_in = T_wheel/(i_g·i_fd)·η  driven.
//!
//! Signs: torques positive driving the vehicle forward.

/// Validated transmission parameters.
#[derive(Debug, Clone, PartialEq)]
pub struct TransmissionParams {
    /// First gear first.
    pub gear_ratios: Vec<f64>,
    pub final_drive_ratio: f64,
    pub efficiency: f64,
    pub shift_time_s: f64,
}

impl TransmissionParams {
    pub fn gear_count(&self) -> usize {
        self.gear_ratios.len()
    }

    /// i_g·i_fd in `gear` (1-based, clamped to the gears there are).
    pub fn overall_ratio(&self, gear: usize) -> f64 {
        let index = gear.clamp(1, self.gear_count()) - 1;
        self.gear_ratios[index] * self.final_drive_ratio
    }

    /// The gearbox input speed for a wheel speed, rad/s.
    pub fn input_speed_radps(&self, gear: usize, wheel_radps: f64) -> f64 {
        wheel_radps * self.overall_ratio(gear)
    }

    /// The input torque that gives `wheel_nm` at the wheels: losses make a
    /// driving input larger and a driven (braking) one smaller, N·m.
    pub fn input_torque_nm(&self, gear: usize, wheel_nm: f64) -> f64 {
        let ratio = self.overall_ratio(gear);
        if wheel_nm >= 0.0 {
            wheel_nm * (1.0 / (ratio * self.efficiency))
        } else {
            wheel_nm * self.efficiency / ratio
        }
    }
}

#[cfg(test)]
mod tests {
    use crate::config::vehicle::VehicleSpec;
    use crate::vehicle::build;
    use approx::assert_relative_eq;

    #[test]
    fn ratios_speeds_and_torques_follow_the_41te_and_lose_8_percent_either_way() {
        let spec = VehicleSpec::builtin("pacifica-stock").expect("built-in").expect("valid");
        let transmission = build::transmission(spec.transmission.as_ref().expect("a gearbox"));
        assert_relative_eq!(transmission.overall_ratio(1), 2.84 * 4.27, max_relative = 1e-12);
        assert_relative_eq!(transmission.overall_ratio(9), 0.69 * 4.27, max_relative = 1e-12);
        assert_relative_eq!(transmission.input_speed_radps(3, 50.0), 213.5, max_relative = 1e-12);
        let driving = transmission.input_torque_nm(3, 1000.0);
        assert_relative_eq!(driving * 4.27 * 0.92, 1000.0, max_relative = 1e-12);
        let driven = transmission.input_torque_nm(3, -1000.0);
        assert_relative_eq!(driven * 4.27, -1000.0 * 0.92, max_relative = 1e-12);
    }
}
