//! Braking-force distribution between the axles (thesis section 6.2.1):
//! the ideal distribution (eqs. 6.3–6.7), fixed proportioning β and its
//! synchronous adhesion μ0 (eqs. 6.8–6.9), the f- and r-lines (eqs.
//! 6.10–6.12) and the ECE regulation's bound (eq. 6.13).
//!
//! The thesis's L_a is the CG-to-front-axle distance and L_b the
//! CG-to-rear-axle one (eq. 6.4 puts L_b in the front load). Two of its
//! equations are misprinted, and are used here in the form the derivation
//! gives (D43): eq. 6.6's denominator is L_a − h_g·ẍ/g, and the constant
//! of eq. 6.11 is m·g·L_b/h_g, not /L.
//!
//! Aerodynamic and rolling forces are neglected, as the thesis does. Signs:
//! braking forces ≥ 0, deceleration z = −ẍ/g ≥ 0 (in g).

use crate::units::GRAVITY_MPS2;

/// What the distribution needs of the vehicle.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BrakingGeometry {
    pub mass_kg: f64,
    /// L_a, m.
    pub cg_to_front_axle_m: f64,
    /// L_b, m.
    pub cg_to_rear_axle_m: f64,
    /// h_g, m.
    pub cg_height_m: f64,
}

/// Braking forces at the ground, N, each ≥ 0.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct AxleForces {
    pub front_n: f64,
    pub rear_n: f64,
}

impl AxleForces {
    pub fn total_n(&self) -> f64 {
        self.front_n + self.rear_n
    }
}

impl BrakingGeometry {
    fn wheelbase_m(&self) -> f64 {
        self.cg_to_front_axle_m + self.cg_to_rear_axle_m
    }

    fn weight_n(&self) -> f64 {
        self.mass_kg * GRAVITY_MPS2
    }

    /// Eqs. 6.4–6.5: the axle loads at deceleration `z` (in g), N.
    pub fn axle_loads_n(&self, z: f64) -> AxleForces {
        let (weight, wheelbase, height) = (self.weight_n(), self.wheelbase_m(), self.cg_height_m);
        AxleForces {
            front_n: weight / wheelbase * (self.cg_to_rear_axle_m + height * z),
            rear_n: weight / wheelbase * (self.cg_to_front_axle_m - height * z),
        }
    }

    /// Eq. 6.6: the ideal forces at deceleration `z`, proportional to the
    /// axle loads, so that both axles reach their adhesion together on a
    /// road of μ = z (eq. 6.7).
    pub fn ideal_forces_n(&self, z: f64) -> AxleForces {
        let loads = self.axle_loads_n(z);
        AxleForces { front_n: z * loads.front_n, rear_n: z * loads.rear_n }
    }

    /// Eq. 6.9: the adhesion on which a fixed front share β locks both
    /// axles together. Below it the front locks first; above it the rear.
    pub fn synchronous_adhesion(&self, front_share: f64) -> f64 {
        (self.wheelbase_m() * front_share - self.cg_to_rear_axle_m) / self.cg_height_m
    }

    /// Eq. 6.11, the f-line of adhesion μ: the rear force with the front
    /// axle at its lock limit while it brakes with `front_n`, N (negative:
    /// no such point).
    pub fn f_line_rear_n(&self, adhesion: f64, front_n: f64) -> f64 {
        let (wheelbase, height) = (self.wheelbase_m(), self.cg_height_m);
        (wheelbase - adhesion * height) / (adhesion * height) * front_n
            - self.weight_n() * self.cg_to_rear_axle_m / height
    }

    /// Eq. 6.12, the r-line of adhesion μ: the rear force at the rear
    /// axle's lock limit while the front brakes with `front_n`, N.
    pub fn r_line_rear_n(&self, adhesion: f64, front_n: f64) -> f64 {
        let (wheelbase, height) = (self.wheelbase_m(), self.cg_height_m);
        (-adhesion * height * front_n + adhesion * self.weight_n() * self.cg_to_front_axle_m)
            / (wheelbase + adhesion * height)
    }

    /// The most rear force at deceleration `z` on adhesion μ before the rear
    /// wheels lock: μ·W_r(z), the r-line met on the line of constant
    /// deceleration, N.
    pub fn rear_lock_limit_n(&self, adhesion: f64, z: f64) -> f64 {
        (adhesion * self.axle_loads_n(z).rear_n).max(0.0)
    }

    /// The most front force at deceleration `z` on adhesion μ, N.
    pub fn front_lock_limit_n(&self, adhesion: f64, z: f64) -> f64 {
        (adhesion * self.axle_loads_n(z).front_n).max(0.0)
    }

    /// Eq. 6.13, ECE R13's z ≥ 0.1 + 0.85(k − 0.2) for the front axle's
    /// adhesion utilisation k = F_bf/W_f: the most front force at
    /// deceleration `z`, N. The rest, m·g·z less it, is the least force
    /// the rear must carry.
    pub fn ece_max_front_n(&self, z: f64) -> f64 {
        let utilisation = (z - 0.1) / 0.85 + 0.2;
        utilisation * self.axle_loads_n(z).front_n
    }

    /// The fixed proportioning of eq. 6.8 at deceleration `z`.
    pub fn proportioned_n(&self, front_share: f64, z: f64) -> AxleForces {
        let total = self.weight_n() * z;
        AxleForces { front_n: front_share * total, rear_n: (1.0 - front_share) * total }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;

    /// The Pacifica's Table 3.2 geometry.
    const PACIFICA: BrakingGeometry =
        BrakingGeometry { mass_kg: 2299.0, cg_to_front_axle_m: 1.3293, cg_to_rear_axle_m: 1.6247, cg_height_m: 0.644 };

    #[test]
    fn axle_loads_sum_to_the_weight_and_shift_forward_by_m_z_h_over_l() {
        let weight = 2299.0 * GRAVITY_MPS2;
        for z in [0.0, 0.3, 0.8] {
            let loads = PACIFICA.axle_loads_n(z);
            assert_relative_eq!(loads.total_n(), weight, max_relative = 1e-12);
            let static_front = weight * 1.6247 / 2.954;
            assert_relative_eq!(loads.front_n - static_front, weight * z * 0.644 / 2.954, max_relative = 1e-9);
        }
    }

    #[test]
    fn the_ideal_distribution_meets_eq_6_3_and_eq_6_7() {
        for z in [0.1, 0.5, 0.9] {
            let ideal = PACIFICA.ideal_forces_n(z);
            // Eq. 6.3: the forces decelerate the car at z.
            assert_relative_eq!(ideal.total_n(), 2299.0 * GRAVITY_MPS2 * z, max_relative = 1e-12);
            // Both axles use the same adhesion, z.
            let loads = PACIFICA.axle_loads_n(z);
            assert_relative_eq!(ideal.front_n / loads.front_n, ideal.rear_n / loads.rear_n, max_relative = 1e-12);
        }
    }

    #[test]
    fn at_mu_0_the_fixed_proportioning_line_crosses_the_ideal_curve() {
        let beta = 0.75;
        let mu_0 = PACIFICA.synchronous_adhesion(beta);
        // (2.954·0.75 − 1.6247)/0.644 = 0.9173.
        assert_relative_eq!(mu_0, (2.954 * 0.75 - 1.6247) / 0.644, max_relative = 1e-12);
        let ideal = PACIFICA.ideal_forces_n(mu_0);
        assert_relative_eq!(ideal.front_n / ideal.total_n(), beta, max_relative = 1e-9);
    }

    #[test]
    fn f_and_r_lines_of_one_adhesion_cross_on_the_ideal_curve() {
        // Both axles at their limit on μ: the ideal point at z = μ.
        for adhesion in [0.2, 0.5, 0.8, 1.0] {
            let ideal = PACIFICA.ideal_forces_n(adhesion);
            assert_relative_eq!(PACIFICA.f_line_rear_n(adhesion, ideal.front_n), ideal.rear_n, max_relative = 1e-9);
            assert_relative_eq!(PACIFICA.r_line_rear_n(adhesion, ideal.front_n), ideal.rear_n, max_relative = 1e-9);
        }
    }

    #[test]
    fn the_r_line_is_the_rear_lock_limit_on_the_constant_deceleration_line() {
        let (adhesion, z) = (0.8, 0.3);
        let rear = PACIFICA.rear_lock_limit_n(adhesion, z);
        let front = 2299.0 * GRAVITY_MPS2 * z - rear;
        assert_relative_eq!(PACIFICA.r_line_rear_n(adhesion, front), rear, max_relative = 1e-9);
    }

    #[test]
    fn the_ece_bound_admits_the_ideal_distribution_and_refuses_front_only_braking() {
        for z in [0.2, 0.4, 0.6, 0.8] {
            let ideal = PACIFICA.ideal_forces_n(z);
            assert!(ideal.front_n <= PACIFICA.ece_max_front_n(z), "z = {z}");
            assert!(2299.0 * GRAVITY_MPS2 * z > PACIFICA.ece_max_front_n(z), "z = {z}");
        }
    }
}
