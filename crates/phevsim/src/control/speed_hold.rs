//! A speed-holding drive-torque controller for maneuvers at constant speed
//! (steady cornering, the double lane change): PI on the speed error with a
//! road-load feed-forward. Its integral is its explicit discrete state.
//!
//!   T = r·(F_ff + m·(k_p·e + k_i·∫e dt)),  e = v_target − v

/// The controller and its state.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SpeedHold {
    pub target_speed_mps: f64,
    /// Acceleration per unit speed error, 1/s.
    pub proportional_gain_per_s: f64,
    /// Acceleration per unit integrated error, 1/s².
    pub integral_gain_per_s2: f64,
    /// The integrated speed error, m.
    pub integral_m: f64,
}

impl SpeedHold {
    /// A controller for `target_speed_mps` with gains that settle in about
    /// a second on a passenger car.
    pub fn new(target_speed_mps: f64) -> Self {
        SpeedHold { target_speed_mps, proportional_gain_per_s: 2.0, integral_gain_per_s2: 0.5, integral_m: 0.0 }
    }

    /// Total wheel torque for this tick, N·m, given the measured speed, the
    /// road-load force to feed forward, the mass and the wheel radius.
    pub fn update(&mut self, period_s: f64, speed_mps: f64, feed_forward_n: f64, mass_kg: f64, radius_m: f64) -> f64 {
        let error = self.target_speed_mps - speed_mps;
        self.integral_m += error * period_s;
        radius_m
            * (feed_forward_n
                + mass_kg * (self.proportional_gain_per_s * error + self.integral_gain_per_s2 * self.integral_m))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn pushes_toward_the_target_and_integrates() {
        let mut hold = SpeedHold::new(20.0);
        let below = hold.update(0.01, 19.0, 0.0, 1000.0, 0.3);
        assert!(below > 0.0);
        assert!((hold.integral_m - 0.01).abs() < 1e-12);
        let mut fresh = SpeedHold::new(20.0);
        assert!(fresh.update(0.01, 21.0, 0.0, 1000.0, 0.3) < 0.0);
        assert!((SpeedHold::new(20.0).update(0.01, 20.0, 500.0, 1000.0, 0.3) - 150.0).abs() < 1e-9);
    }
}
