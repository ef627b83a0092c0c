//! Slip dynamics.
//!
//! Longitudinal relaxation (eq. 3.4), with σ the relaxation length (the
//! thesis's B), v_x the contact-point speed along the wheel and ω·r the
//! wheel's circumferential speed:
//!
//!   σ·dκ/dt = ω·r − v_x − |v_x|·κ
//!
//! Its steady state is eq. 3.3, κ = (ω·r − v_x)/|v_x|, and it stays finite
//! through zero speed and in reverse. The thesis prints the last term with
//! the opposite sign, dSR/dt = −(1/B)(ẋ − ω·r − SR·|ẋ|), which makes every
//! slip error grow as e^(|ẋ|·t/B) (docs/DECISIONS.md D37). The slip angle relaxes likewise on a
//! state β = tan α:  σ_y·dβ/dt = v_y − |v_x|·β.
//!
//! Low-speed damping. Coupled to the wheel spin, the relaxation rings at
//! ω_n = r·√(C_κ/(I_w·σ)) with damping ratio |v_x|/(2·σ·ω_n), under 0.02
//! near 1 m/s. The thesis damps it with eq. 3.5, switching the term's sign at
//! every step, which no adaptive integrator can follow. phevsim instead adds
//! a smooth viscous force on the slip velocity,
//!
//!   F_d = 2·ζ·√(k·m)·(ω·r − v_x)·w(v_x),  k = C_κ/σ,  m = I_w/r²,
//!   w = 1/(1 + (v_x/v_0)²),
//!
//! which gives the wheel mode a damping ratio near ζ at standstill and fades
//! out above v_0. It always dissipates energy. The plant applies it only
//! while the tread sticks (|κ| below twice the sliding slip), bounds the
//! total force by friction, and, for a wheel its brake holds, uses the
//! corner's share of the car's mass for m: the mode is then the car rocking
//! on its treads (docs/DECISIONS.md D10, D11).

/// Speed at which slip beyond sliding relaxes at standstill, m/s: with
/// σ = 0.3 m the excess decays in about 10 ms.
pub const SLIDING_RELAXATION_SPEED_MPS: f64 = 30.0;

/// dκ/dt of eq. 3.4, 1/s, with a standstill correction: at rest κ·σ is
/// the tread's deflection, and a slip beyond `sliding_slip_ratio` (where
/// the tread's linear spring, C_κ·κ, reaches the friction limit) is sliding,
/// not a deflection the tire can store. The excess relaxes at
/// `SLIDING_RELAXATION_SPEED_MPS`/σ, weighted by w = 1/(1 + (v/v₀)⁴) so that
/// it vanishes at speed; without it a wheel locked at κ = −1 would spring
/// the stopped car back as if its tread were deflected by σ = 0.3 m.
pub fn slip_ratio_rate(
    relaxation_length_m: f64,
    fade_speed_mps: f64,
    contact_speed_mps: f64,
    circumferential_speed_mps: f64,
    slip_ratio: f64,
    sliding_slip_ratio: f64,
) -> f64 {
    let relaxation = circumferential_speed_mps - contact_speed_mps - contact_speed_mps.abs() * slip_ratio;
    let excess = (slip_ratio.abs() - sliding_slip_ratio).max(0.0) * slip_ratio.signum();
    let ratio_squared = (contact_speed_mps * (1.0 / fade_speed_mps)).powi(2);
    let fade = 1.0 / (1.0 + ratio_squared * ratio_squared);
    (relaxation - excess * SLIDING_RELAXATION_SPEED_MPS * fade) * (1.0 / relaxation_length_m)
}

/// dβ/dt for β = tan α, 1/s.
pub fn slip_angle_state_rate(
    relaxation_length_m: f64,
    contact_speed_mps: f64,
    lateral_speed_mps: f64,
    slip_angle_state: f64,
) -> f64 {
    (lateral_speed_mps - contact_speed_mps.abs() * slip_angle_state) * (1.0 / relaxation_length_m)
}

/// The smooth low-speed damping force on the slip velocity ω·r − v_x, N,
/// positive forward.
pub fn low_speed_damping_force_n(
    damping_ratio: f64,
    fade_speed_mps: f64,
    slip_stiffness_n: f64,
    relaxation_length_m: f64,
    wheel_equivalent_mass_kg: f64,
    contact_speed_mps: f64,
    slip_velocity_mps: f64,
) -> f64 {
    let stiffness_n_per_m = slip_stiffness_n / relaxation_length_m;
    let coefficient = 2.0 * damping_ratio * (stiffness_n_per_m * wheel_equivalent_mass_kg).sqrt();
    let ratio = contact_speed_mps / fade_speed_mps;
    coefficient * slip_velocity_mps / (1.0 + ratio * ratio)
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;

    #[test]
    fn steady_state_is_eq_3_3_forward_and_reverse() {
        // At κ = (ωr − v)/|v| the rate vanishes, in either direction, while
        // |κ| is below the sliding slip...
        for (speed, circumferential) in [(20.0, 21.0), (-5.0, -4.0), (3.0, 2.8)] {
            let steady = (circumferential - speed) / f64::abs(speed);
            assert_relative_eq!(slip_ratio_rate(0.3, 1.0, speed, circumferential, steady, 0.25), 0.0, epsilon = 1e-12);
        }
        // ...and beyond it, at speed, the standstill correction is a
        // 1/(1 + 5⁴) trace: 0.13·30/626/0.3 = 0.021 1/s against the
        // 16.7 1/s at which a slip error of 1 relaxes at 5 m/s.
        let beyond = slip_ratio_rate(0.3, 1.0, -5.0, -4.0, 0.2, 0.07);
        assert_relative_eq!(beyond, -0.13 * 30.0 / 626.0 / 0.3, max_relative = 1e-9);
        // At standstill the slip integrates the slip velocity: finite.
        assert_relative_eq!(slip_ratio_rate(0.3, 1.0, 0.0, 0.03, 0.05, 0.07), 0.1);
        // A locked wheel at speed still tends to κ = −1 (the correction is
        // 1/(1 + 20⁴) of its standstill size at 20 m/s)...
        assert!(slip_ratio_rate(0.3, 1.0, 20.0, 0.0, -0.99, 0.07) < 0.0);
        // ...while at rest a slip beyond sliding relaxes back.
        assert!(slip_ratio_rate(0.3, 1.0, 0.0, 0.0, -1.0, 0.07) > 0.0);
        assert_relative_eq!(slip_angle_state_rate(0.6, 10.0, 1.0, 0.1), 0.0);
    }

    /// Eq. 3.4 as printed, dSR/dt = −(1/B)(ẋ − ω·r − SR·|ẋ|), against the
    /// stable form used: from a slip error of 0.01 with the wheel rolling
    /// freely at 20 m/s, phevsim's decays as e^(−|v|·t/σ), the printed one
    /// grows as e^(+|v|·t/σ).
    #[test]
    fn eq_3_4_as_printed_diverges_and_the_form_used_decays() {
        let (relaxation_m, speed, step) = (0.3, 20.0, 1e-5);
        let printed = |slip: f64| -(speed - speed - slip * speed) / relaxation_m;
        let (mut ours, mut theirs) = (0.01, 0.01);
        for _ in 0..1000 {
            ours += step * slip_ratio_rate(relaxation_m, 1.0, speed, speed, ours, 0.1);
            theirs += step * printed(theirs);
        }
        // 10 ms is 0.67 time constants: e^(∓0.667).
        assert_relative_eq!(ours, 0.01 * (-0.6667_f64).exp(), max_relative = 1e-3);
        assert_relative_eq!(theirs, 0.01 * 0.6667_f64.exp(), max_relative = 1e-3);
    }

    #[test]
    fn damping_opposes_the_slip_velocity_and_fades_with_speed() {
        let at_rest = low_speed_damping_force_n(0.7, 1.0, 1.0e5, 0.3, 10.0, 0.0, -0.01);
        assert!(at_rest < 0.0, "the force follows the sign of ωr − v");
        let fast = low_speed_damping_force_n(0.7, 1.0, 1.0e5, 0.3, 10.0, 20.0, -0.01);
        assert!(fast.abs() < at_rest.abs() / 100.0);
        // ζ = 0.7 of √(k m): c = 2·0.7·√(1e5/0.3·10).
        assert_relative_eq!(at_rest, -0.01 * 2.0 * 0.7 * (1.0e5f64 / 0.3 * 10.0).sqrt(), max_relative = 1e-12);
    }
}
