//! Road loads: aerodynamic drag, rolling resistance and grade.
//!
//! Aero: F = −½·ρ·C_d·A·v·|v| (opposes motion in either direction).
//! Rolling resistance acts on each wheel as a moment (eq. 3.2):
//! M = f·F_z·r·tanh(ω·r / v_f), the tanh fading it in over v_f from
//! standstill so that a resting wheel feels none. Grade: F = −m·g·sin θ.

/// Aerodynamic drag along x, N (negative when moving forward).
pub fn aero_drag_force_n(air_density_kgpm3: f64, drag_area_m2: f64, speed_mps: f64) -> f64 {
    -0.5 * air_density_kgpm3 * drag_area_m2 * speed_mps * speed_mps.abs()
}

/// Rolling-resistance moment on a wheel, N·m, with the sign of its spin.
pub fn rolling_resistance_moment_nm(
    coefficient: f64,
    load_n: f64,
    rolling_radius_m: f64,
    wheel_speed_radps: f64,
    fade_speed_mps: f64,
) -> f64 {
    coefficient * load_n * rolling_radius_m * saturating_tanh(wheel_speed_radps * rolling_radius_m / fade_speed_mps)
}

/// tanh x, with |x| ≥ 22 taken as ±1 without the call: tanh 22 is
/// 1 − 1.6·10⁻¹⁹, which rounds to 1, as libm's tanh returns it there. A
/// wheel rolling faster than 22 fade speeds is most of any run.
fn saturating_tanh(x: f64) -> f64 {
    if x.abs() >= 22.0 {
        1f64.copysign(x)
    } else {
        x.tanh()
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;

    #[test]
    fn road_loads_by_hand() {
        // ½·1.23·1.008·30² = 557.9 N.
        assert_relative_eq!(aero_drag_force_n(1.23, 1.008, 30.0), -557.928, max_relative = 1e-6);
        assert_relative_eq!(aero_drag_force_n(1.23, 1.008, -30.0), 557.928, max_relative = 1e-6);
        // 0.009·5000·0.432 = 19.44 N·m well above the fade speed; none at rest.
        assert_relative_eq!(rolling_resistance_moment_nm(0.009, 5000.0, 0.432, 50.0, 0.05), 19.44, max_relative = 1e-9);
        assert_eq!(rolling_resistance_moment_nm(0.009, 5000.0, 0.432, 0.0, 0.05), 0.0);
    }

    #[test]
    fn the_saturated_tanh_is_the_library_tanh() {
        for x in [22.0, 22.0 + 1e-12, 30.0, 1e3, f64::MAX, f64::INFINITY] {
            assert_eq!(saturating_tanh(x), x.tanh(), "{x}");
            assert_eq!(saturating_tanh(-x), (-x).tanh(), "{x}");
        }
        for x in [0.0, 1e-3, 0.5, 5.0, 21.999_999] {
            assert_eq!(saturating_tanh(x), x.tanh(), "{x}");
        }
        assert!(saturating_tanh(f64::NAN).is_nan());
    }
}
