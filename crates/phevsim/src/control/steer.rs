//! Open-loop steer inputs (section 3.3.1): none, steady, double lane change,
//! sinusoid, increasing sinusoid and ramp. Each starts after an initial
//! delay t₀ and runs for `active_s`; a final delay follows, in which a steady
//! or ramp input holds its last value and the oscillating inputs are zero.
//! With τ = t − t₀ in [0, active_s] and A the amplitude (road-wheel angle,
//! rad, positive left):
//!
//! - steady: δ = A
//! - sinusoid: δ = A·sin(2πfτ)
//! - increasing sinusoid: δ = A·(τ/active_s)·sin(2πfτ)
//! - ramp: δ = rate·τ
//! - double lane change: one period of A·sin(2πfτ), a hold of `hold_s`,
//!   then one period of −A·sin(2πfτ′): out to the other lane and back.

use serde::{Deserialize, Serialize};

use crate::error::Result;
use crate::validate::Section;

/// The shape of a steer input.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(tag = "kind", rename_all = "kebab-case", deny_unknown_fields)]
pub enum SteerShape {
    None,
    Steady { amplitude_rad: f64 },
    Sinusoid { amplitude_rad: f64, frequency_hz: f64 },
    IncreasingSinusoid { amplitude_rad: f64, frequency_hz: f64 },
    Ramp { rate_radps: f64 },
    DoubleLaneChange { amplitude_rad: f64, frequency_hz: f64, hold_s: f64 },
}

/// A steer input with its delays.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SteerInput {
    pub shape: SteerShape,
    #[serde(default)]
    pub initial_delay_s: f64,
    /// Length of the active part, s.
    #[serde(default)]
    pub active_s: f64,
    #[serde(default)]
    pub final_delay_s: f64,
}

impl Default for SteerInput {
    fn default() -> Self {
        SteerInput { shape: SteerShape::None, initial_delay_s: 0.0, active_s: 0.0, final_delay_s: 0.0 }
    }
}

impl SteerInput {
    /// Checks the numbers under a key prefix.
    pub fn validate(&self, prefix: &str) -> Result<()> {
        let section = Section::new(prefix);
        section.non_negative("initial_delay_s", self.initial_delay_s)?;
        section.non_negative("active_s", self.active_s)?;
        section.non_negative("final_delay_s", self.final_delay_s)?;
        let angle_limit = 0.7;
        match self.shape {
            SteerShape::None => Ok(()),
            SteerShape::Steady { amplitude_rad } => {
                section.within("amplitude_rad", amplitude_rad, -angle_limit, angle_limit)
            }
            SteerShape::Sinusoid { amplitude_rad, frequency_hz }
            | SteerShape::IncreasingSinusoid { amplitude_rad, frequency_hz } => {
                section.within("amplitude_rad", amplitude_rad, -angle_limit, angle_limit)?;
                section.positive("frequency_hz", frequency_hz)
            }
            SteerShape::Ramp { rate_radps } => section.within("rate_radps", rate_radps, -1.0, 1.0),
            SteerShape::DoubleLaneChange { amplitude_rad, frequency_hz, hold_s } => {
                section.within("amplitude_rad", amplitude_rad, -angle_limit, angle_limit)?;
                section.positive("frequency_hz", frequency_hz)?;
                section.non_negative("hold_s", hold_s)
            }
        }
    }

    /// Total length: initial delay, active part and final delay, s.
    pub fn total_s(&self) -> f64 {
        self.initial_delay_s + self.active_s + self.final_delay_s
    }

    /// Road-wheel steer angle at time `time_s`, rad.
    pub fn angle_rad(&self, time_s: f64) -> f64 {
        let tau = time_s - self.initial_delay_s;
        if tau <= 0.0 {
            return 0.0;
        }
        let holds = matches!(self.shape, SteerShape::Steady { .. } | SteerShape::Ramp { .. });
        let tau = if tau > self.active_s {
            if !holds {
                return 0.0;
            }
            self.active_s
        } else {
            tau
        };
        let phase = |frequency_hz: f64, t: f64| (2.0 * std::f64::consts::PI * frequency_hz * t).sin();
        match self.shape {
            SteerShape::None => 0.0,
            SteerShape::Steady { amplitude_rad } => amplitude_rad,
            SteerShape::Sinusoid { amplitude_rad, frequency_hz } => amplitude_rad * phase(frequency_hz, tau),
            SteerShape::IncreasingSinusoid { amplitude_rad, frequency_hz } => {
                let growth = if self.active_s > 0.0 { tau / self.active_s } else { 0.0 };
                amplitude_rad * growth * phase(frequency_hz, tau)
            }
            SteerShape::Ramp { rate_radps } => rate_radps * tau,
            SteerShape::DoubleLaneChange { amplitude_rad, frequency_hz, hold_s } => {
                let period = 1.0 / frequency_hz;
                if tau < period {
                    amplitude_rad * phase(frequency_hz, tau)
                } else if tau < period + hold_s {
                    0.0
                } else if tau < 2.0 * period + hold_s {
                    -amplitude_rad * phase(frequency_hz, tau - period - hold_s)
                } else {
                    0.0
                }
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;

    fn input(shape: SteerShape) -> SteerInput {
        SteerInput { shape, initial_delay_s: 1.0, active_s: 4.0, final_delay_s: 2.0 }
    }

    #[test]
    fn each_shape_by_hand() {
        let sine = input(SteerShape::Sinusoid { amplitude_rad: 0.1, frequency_hz: 0.5 });
        assert_eq!(sine.angle_rad(0.5), 0.0, "initial delay");
        assert_relative_eq!(sine.angle_rad(1.5), 0.1, max_relative = 1e-12);
        assert_eq!(sine.angle_rad(5.5), 0.0, "final delay");
        assert_relative_eq!(sine.total_s(), 7.0);
        let growing = input(SteerShape::IncreasingSinusoid { amplitude_rad: 0.1, frequency_hz: 0.25 });
        assert_relative_eq!(growing.angle_rad(2.0), 0.1 * 0.25, max_relative = 1e-12);
        let ramp = input(SteerShape::Ramp { rate_radps: 0.01 });
        assert_relative_eq!(ramp.angle_rad(3.0), 0.02);
        assert_relative_eq!(ramp.angle_rad(6.5), 0.04, max_relative = 1e-12);
        let steady = input(SteerShape::Steady { amplitude_rad: 0.05 });
        assert_relative_eq!(steady.angle_rad(6.9), 0.05);
        assert_eq!(input(SteerShape::None).angle_rad(3.0), 0.0);
        let lane_change = input(SteerShape::DoubleLaneChange { amplitude_rad: 0.05, frequency_hz: 1.0, hold_s: 1.0 });
        assert_relative_eq!(lane_change.angle_rad(1.25), 0.05, max_relative = 1e-12);
        assert_eq!(lane_change.angle_rad(2.5), 0.0);
        assert_relative_eq!(lane_change.angle_rad(3.25), -0.05, max_relative = 1e-12);
        assert!(input(SteerShape::Sinusoid { amplitude_rad: 0.1, frequency_hz: 0.0 }).validate("steer").is_err());
    }
}
