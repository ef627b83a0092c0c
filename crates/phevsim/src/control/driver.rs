//! The driver: a reactive PID speed tracker with an aggressiveness gain
//! (thesis section 3.3.1), ticked at the control period, its integral and
//! last error explicit state.
//!
//!   e = v_target(t + t_preview) − v,
//!   u = A·(K_p·e + K_i·∫e dt + K_d·de/dt),   pedal = clamp(u, −1, 1),
//!
//! with A the aggressiveness. A positive pedal is throttle, a negative one
//! the share of the brakes' full line pressure. The integral stops while
//! the pedal is saturated in the direction of the error (anti-windup).

/// The driver's gains.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SpeedTracker {
    pub proportional_gain_s_per_m: f64,
    pub integral_gain_per_m: f64,
    pub derivative_gain_s2_per_m: f64,
    pub aggressiveness: f64,
    pub preview_time_s: f64,
}

/// The driver's discrete state.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct TrackerState {
    /// ∫e dt, m.
    pub integral_m: f64,
    /// The last tick's error, m/s (None before the first tick).
    pub previous_error_mps: Option<f64>,
}

impl SpeedTracker {
    /// One tick: the pedal in [−1, 1] and the next state.
    pub fn tick(&self, state: TrackerState, period_s: f64, target_mps: f64, speed_mps: f64) -> (f64, TrackerState) {
        let error = target_mps - speed_mps;
        let derivative = state.previous_error_mps.map_or(0.0, |previous| (error - previous) / period_s);
        let integral = state.integral_m + error * period_s;
        let raw = |integral_m: f64| {
            self.aggressiveness
                * (self.proportional_gain_s_per_m * error
                    + self.integral_gain_per_m * integral_m
                    + self.derivative_gain_s2_per_m * derivative)
        };
        let unclamped = raw(integral);
        let saturated = (unclamped > 1.0 && error > 0.0) || (unclamped < -1.0 && error < 0.0);
        let kept = if saturated { state.integral_m } else { integral };
        let pedal = raw(kept).clamp(-1.0, 1.0);
        (pedal, TrackerState { integral_m: kept, previous_error_mps: Some(error) })
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;

    const DRIVER: SpeedTracker = SpeedTracker {
        proportional_gain_s_per_m: 0.3,
        integral_gain_per_m: 0.05,
        derivative_gain_s2_per_m: 0.0,
        aggressiveness: 1.0,
        preview_time_s: 0.0,
    };

    #[test]
    fn the_pedal_is_the_pid_of_the_speed_error_scaled_by_aggressiveness() {
        let (pedal, state) = DRIVER.tick(TrackerState::default(), 0.1, 12.0, 10.0);
        assert_relative_eq!(pedal, 0.3 * 2.0 + 0.05 * 0.2, max_relative = 1e-12);
        assert_relative_eq!(state.integral_m, 0.2, max_relative = 1e-12);
        let eager = SpeedTracker { aggressiveness: 1.5, ..DRIVER };
        let (eager_pedal, _) = eager.tick(TrackerState::default(), 0.1, 12.0, 10.0);
        assert_relative_eq!(eager_pedal, 1.5 * pedal, max_relative = 1e-12);
        // Too fast: brake.
        assert!(DRIVER.tick(TrackerState::default(), 0.1, 10.0, 12.0).0 < 0.0);
    }

    #[test]
    fn a_saturated_pedal_stops_the_integral_winding_up() {
        let mut state = TrackerState::default();
        for _ in 0..1000 {
            let (pedal, next) = DRIVER.tick(state, 0.01, 30.0, 0.0);
            assert_eq!(pedal, 1.0);
            state = next;
        }
        assert_eq!(state.integral_m, 0.0, "never integrated while saturated");
    }
}
