//! Hydraulic friction brakes (thesis section 3.3.3).
//!
//! Each brake's torque capacity is eq. 3.14, B_T = n·μ_b·p_b·A_b·R_d, with
//! n friction surfaces, pad friction μ_b, line pressure p_b, piston area
//! A_b and pad radius R_d. The line pressure at each wheel follows its
//! command through a first-order lag τ, advanced exactly over a control
//! tick: p ← p_cmd + (p − p_cmd)·e^(−Δt/τ). The wheel's hold mode (brake
//! holding a stopped wheel) is the chassis plant's (chassis::ers).
//!
//! Signs: pressures and torque capacities ≥ 0; the torque opposes the
//! wheel's spin.
//!
//! [`distribution`] has the axle-force physics of section 6.2.1.

pub mod distribution;

/// Validated brake parameters, corners in the order FL, FR, RL, RR.
#[derive(Debug, Clone, PartialEq)]
pub struct BrakeParams {
    /// n·μ_b·A_b·R_d of each corner: torque per unit pressure, N·m/Pa.
    pub torque_per_pressure_nm_per_pa: [f64; 4],
    pub max_pressure_pa: f64,
    pub pressure_time_constant_s: f64,
}

/// Line pressure at each wheel, Pa.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct BrakeState {
    pub pressure_pa: [f64; 4],
}

impl BrakeParams {
    /// Eq. 3.14 at each corner, N·m.
    pub fn torque_nm(&self, state: &BrakeState) -> [f64; 4] {
        let mut torque = [0.0; 4];
        for (corner, value) in torque.iter_mut().enumerate() {
            *value = self.torque_per_pressure_nm_per_pa[corner] * state.pressure_pa[corner];
        }
        torque
    }

    /// Eq. 3.14 over all four corners at the full line pressure, N·m.
    pub fn full_torque_nm(&self) -> f64 {
        self.torque_per_pressure_nm_per_pa.iter().map(|per_pressure| per_pressure * self.max_pressure_pa).sum()
    }

    /// The pressures after a tick with the commands held, each clamped to
    /// [0, p_max]; `decay` = e^(−Δt/τ) is how much of a step the tick
    /// leaves (`lag::decay`, or kept from tick to tick by `lag::HeldDecay`).
    pub fn advance(&self, state: &BrakeState, command_pa: &[f64; 4], decay: f64) -> BrakeState {
        let mut next = *state;
        for (corner, pressure) in next.pressure_pa.iter_mut().enumerate() {
            let target = command_pa[corner].clamp(0.0, self.max_pressure_pa);
            *pressure = target + (*pressure - target) * decay;
        }
        next
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::config::vehicle::VehicleSpec;
    use crate::vehicle::build;
    use approx::assert_relative_eq;

    fn brakes() -> BrakeParams {
        build::brake_params(&VehicleSpec::builtin("pacifica-stock").expect("built-in").expect("valid").brakes)
    }

    #[test]
    fn torque_is_eq_3_14() {
        // Front: 2 · 0.4 · 10 MPa · 0.0045 m² · 0.13 m = 4680 N·m.
        let brakes = brakes();
        let torque = brakes.torque_nm(&BrakeState { pressure_pa: [10.0e6; 4] });
        assert_relative_eq!(torque[0], 2.0 * 0.4 * 10.0e6 * 0.0045 * 0.13, max_relative = 1e-12);
        assert_relative_eq!(torque[3], 2.0 * 0.4 * 10.0e6 * 0.0021 * 0.12, max_relative = 1e-12);
    }

    #[test]
    fn pressure_follows_its_command_with_the_first_order_lag_and_stays_in_range() {
        let brakes = brakes();
        let mut state = BrakeState::default();
        // One time constant (50 ms, five 10 ms ticks): 1 − 1/e of the step.
        for _ in 0..5 {
            state = brakes.advance(&state, &[5.0e6; 4], crate::lag::decay(0.01, brakes.pressure_time_constant_s));
        }
        assert_relative_eq!(state.pressure_pa[0], 5.0e6 * (1.0 - (-1.0_f64).exp()), max_relative = 1e-9);
        let clamped = brakes.advance(
            &BrakeState { pressure_pa: [12.0e6; 4] },
            &[1.0e9; 4],
            crate::lag::decay(1.0, brakes.pressure_time_constant_s),
        );
        assert!(clamped.pressure_pa.iter().all(|p| *p <= 12.0e6 + 1e-6));
    }
}
