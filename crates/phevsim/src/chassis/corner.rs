//! One corner of the plant: a wheel's tire forces, its spin (eq. 3.2)
//! and its slip states' rates, from what that corner alone sees. The body
//! equations (chassis::ers) sum the corners' forces and powers.
//!
//! A corner is a pure function of [`CornerInputs`], so two corners given
//! the same inputs to the bit (an axle's left and right wheel, driving
//! straight ahead) have the same result, and the plant works it out once.

use super::params::ChassisParams;
use super::road_loads::rolling_resistance_moment_nm;
use crate::tire::{low_speed_damping_force_n, slip_angle_state_rate, slip_ratio_rate, TireParams};

/// What one corner's equations read, in the wheel's frame.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(super) struct CornerInputs {
    pub load_n: f64,
    /// Wheel spin ω, rad/s.
    pub wheel_speed_radps: f64,
    /// The slip states κ and β = tan α.
    pub slip_ratio: f64,
    pub slip_angle_state: f64,
    /// The brake's mode: ±1 turning (the brake opposing the spin), 0 held.
    pub brake_mode: f64,
    /// The contact point's speed along and across the wheel, m/s.
    pub along_mps: f64,
    pub across_mps: f64,
    pub drive_torque_nm: f64,
    pub brake_torque_nm: f64,
    /// The wheel's own inertia and the driveline's turning with it, kg·m².
    pub inertia_kgm2: f64,
    /// Whether the plant has lateral motion (the ERS model).
    pub lateral: bool,
}

impl CornerInputs {
    /// Whether `other` is the same to the bit, so that even a zero's sign
    /// is the same and so is every result.
    pub fn same_bits(&self, other: &Self) -> bool {
        let bits = |inputs: &Self| {
            [
                inputs.load_n,
                inputs.wheel_speed_radps,
                inputs.slip_ratio,
                inputs.slip_angle_state,
                inputs.brake_mode,
                inputs.along_mps,
                inputs.across_mps,
                inputs.drive_torque_nm,
                inputs.brake_torque_nm,
                inputs.inertia_kgm2,
            ]
            .map(f64::to_bits)
        };
        // XORs folded, not an array compare: that was a memcmp call.
        let differing = bits(self).iter().zip(bits(other)).fold(0, |any, (a, b)| any | (a ^ b));
        self.lateral == other.lateral && differing == 0
    }
}

/// One corner's forces in the wheel's frame, its rates and its powers.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub(super) struct Corner {
    pub longitudinal_n: f64,
    pub lateral_n: f64,
    pub slip_angle_rad: f64,
    /// Torque on the wheel other than its brake, N·m.
    pub wheel_torque_nm: f64,
    pub wheel_speed_rate_radps2: f64,
    pub slip_ratio_rate_per_s: f64,
    pub slip_angle_state_rate_per_s: f64,
    /// Power lost in the tire's slip, W.
    pub slip_power_w: f64,
    /// Power the drive and the brake put into the wheel, W.
    pub torque_power_w: f64,
    /// Power the rolling resistance takes from the wheel, W (≥ 0 rolling).
    pub rolling_power_w: f64,
}

/// The corner's equations at `inputs`. Inlined at both of the plant's
/// call sites (left, and right when it differs): called, it cost 5 % more
/// instructions a run.
#[inline(always)]
pub(super) fn corner(chassis: &ChassisParams, tire: &TireParams, inputs: &CornerInputs) -> Corner {
    let radius = chassis.rolling_radius_m;
    let omega = inputs.wheel_speed_radps;
    let slip_ratio = inputs.slip_ratio;
    let slip_state = inputs.slip_angle_state;
    let along = inputs.along_mps;
    // atan(±0) is ±0: rolling straight skips the call.
    let slip_angle = if slip_state == 0.0 { slip_state } else { slip_state.atan() };
    let forces = tire.forces(inputs.load_n, slip_ratio, slip_angle);
    let slip_velocity = omega * radius - along;
    let mode = inputs.brake_mode;
    // A wheel its brake holds cannot turn: the tread's spring then carries
    // the car's corner, not the wheel, and that mode is the one to damp.
    let damped_mass_kg =
        if mode == 0.0 { 0.25 * chassis.mass_kg } else { chassis.wheel_inertia_kgm2 / (radius * radius) };
    // The mode exists while the tread sticks: fade the damping out between
    // the sliding slip κ_s and 2·κ_s, so that a sliding tire gives its Magic
    // Formula force alone.
    let sliding = forces.sliding_slip_ratio();
    let sticking = if sliding > 0.0 { (2.0 - slip_ratio.abs() / sliding).clamp(0.0, 1.0) } else { 0.0 };
    let damping = sticking
        * low_speed_damping_force_n(
            tire.low_speed_damping_ratio,
            tire.low_speed_damping_speed_mps,
            forces.longitudinal_stiffness_n,
            tire.longitudinal_relaxation_length_m,
            damped_mass_kg,
            along,
            slip_velocity,
        );
    // The damping acts through the contact patch, so friction bounds it
    // too: a wheel spun up while the car slides sideways past v_x = 0 once
    // drew 1 MN from it.
    let bound = forces.longitudinal_limit_n.max(forces.longitudinal_n.abs());
    let longitudinal = (forces.longitudinal_n + damping).clamp(-bound, bound);
    let lateral = if inputs.lateral { forces.lateral_n } else { 0.0 };
    // Wheel spin (eq. 3.2), with a brake that holds a stopped wheel.
    let rolling = rolling_resistance_moment_nm(
        tire.rolling_resistance_coefficient,
        inputs.load_n,
        radius,
        omega,
        chassis.rolling_resistance_fade_speed_mps,
    );
    let (drive, brake) = (inputs.drive_torque_nm, inputs.brake_torque_nm);
    let other = drive - radius * longitudinal - rolling;
    Corner {
        longitudinal_n: longitudinal,
        lateral_n: lateral,
        slip_angle_rad: slip_angle,
        wheel_torque_nm: other,
        wheel_speed_rate_radps2: wheel_spin_rate_radps2(other, brake, inputs.inertia_kgm2, mode),
        slip_ratio_rate_per_s: slip_ratio_rate(
            tire.longitudinal_relaxation_length_m,
            tire.low_speed_damping_speed_mps,
            along,
            omega * radius,
            slip_ratio,
            sliding,
        ),
        slip_angle_state_rate_per_s: if inputs.lateral {
            slip_angle_state_rate(tire.lateral_relaxation_length_m, along, inputs.across_mps, slip_state)
        } else {
            0.0
        },
        slip_power_w: longitudinal * slip_velocity - lateral * inputs.across_mps,
        torque_power_w: wheel_torque_power_w(omega, drive, brake, mode),
        rolling_power_w: omega * rolling,
    }
}

/// Wheel spin (eq. 3.2): dω/dt for the torque `other_nm` on the wheel
/// besides its brake, with a brake that holds a stopped wheel (`mode` 0).
pub(super) fn wheel_spin_rate_radps2(other_nm: f64, brake_nm: f64, inertia_kgm2: f64, mode: f64) -> f64 {
    (other_nm - brake_nm * mode) * (1.0 / inertia_kgm2) * mode.abs()
}

/// The power the drive and the brake put into a wheel, W.
pub(super) fn wheel_torque_power_w(omega_radps: f64, drive_nm: f64, brake_nm: f64, mode: f64) -> f64 {
    omega_radps * (drive_nm - brake_nm * mode)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Every input the corner reads is in the comparison, a zero's sign too:
    /// a partner differing in any one of them gets a corner of its own.
    #[test]
    fn inputs_differing_in_any_one_bit_are_not_the_same() {
        let inputs = CornerInputs {
            load_n: 5000.0,
            wheel_speed_radps: 30.0,
            slip_ratio: 0.01,
            slip_angle_state: 0.0,
            brake_mode: 1.0,
            along_mps: 12.9,
            across_mps: 0.0,
            drive_torque_nm: 200.0,
            brake_torque_nm: 0.0,
            inertia_kgm2: 1.2,
            lateral: true,
        };
        assert!(inputs.same_bits(&inputs));
        let nudged: [fn(&mut CornerInputs); 11] = [
            |inputs| inputs.load_n = inputs.load_n.next_up(),
            |inputs| inputs.wheel_speed_radps = inputs.wheel_speed_radps.next_up(),
            |inputs| inputs.slip_ratio = inputs.slip_ratio.next_up(),
            |inputs| inputs.slip_angle_state = -0.0,
            |inputs| inputs.brake_mode = 0.0,
            |inputs| inputs.along_mps = inputs.along_mps.next_down(),
            |inputs| inputs.across_mps = -0.0,
            |inputs| inputs.drive_torque_nm = inputs.drive_torque_nm.next_up(),
            |inputs| inputs.brake_torque_nm = -0.0,
            |inputs| inputs.inertia_kgm2 = inputs.inertia_kgm2.next_up(),
            |inputs| inputs.lateral = false,
        ];
        for (index, nudge) in nudged.iter().enumerate() {
            let mut other = inputs;
            nudge(&mut other);
            assert!(!inputs.same_bits(&other) && !other.same_bits(&inputs), "input {index}");
        }
    }
}
