//! The regenerative-braking controller (thesis section 6.2.2, Fig. 6.11):
//! it shares one braking demand between the rear motor and the friction
//! brakes of each axle. It is stateless: each tick is a pure function of
//! the demand, the deceleration it asks, what the motor can regenerate now
//! (its torque and speed limits, its minimum speed and what the bus
//! accepts, all found by the caller) and the adhesion it designs for.
//!
//! Strategies:
//! - `Off`: friction only, at the brakes' fixed proportioning β (eq. 6.8);
//! - `Hybrid`, Fig. 6.11: (a) the motor alone while it can; (b) past its
//!   capacity, the motor at its most and the front brakes the rest; (c) the
//!   rear is held at or below its lock limit μ·W_r(z), the r-line (eq.
//!   6.12) on the line of constant deceleration, so the rear never locks
//!   first; (d) as z grows that limit falls and the motor gives way to the
//!   front brakes. The front is held within its own lock limit and within
//!   ECE R13's bound (eq. 6.13); the rear friction brakes take what
//!   neither may;
//! - `MotorOnly`, Fig. 6.15's "optimal regen": the motor takes all it can
//!   with no lock limit, and the friction brakes the rest at β. Best
//!   recovery, worse stability.
//!
//! Signs: forces at the ground, braking, ≥ 0, N.

use crate::brakes::distribution::{AxleForces, BrakingGeometry};
use crate::units::GRAVITY_MPS2;

/// Which strategy shares the demand.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum RegenMode {
    Off,
    Hybrid,
    MotorOnly,
}

/// The controller's parameters.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RegenController {
    pub mode: RegenMode,
    pub geometry: BrakingGeometry,
    /// β: the friction brakes' front share at equal pressure.
    pub friction_front_share: f64,
    /// The road adhesion the lock limits assume.
    pub design_adhesion: f64,
}

/// How one demand is shared, N at the ground, each ≥ 0.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct BrakeSplit {
    pub regenerative_n: f64,
    pub friction: AxleForces,
}

impl BrakeSplit {
    pub fn total_n(&self) -> f64 {
        self.regenerative_n + self.friction.total_n()
    }
}

impl RegenController {
    /// Shares `demand_n` (≥ 0) when the motor could regenerate at most
    /// `regenerative_capacity_n` (≥ 0) at the rear wheels.
    pub fn split(&self, demand_n: f64, regenerative_capacity_n: f64) -> BrakeSplit {
        let demand = demand_n.max(0.0);
        let capacity = regenerative_capacity_n.max(0.0);
        let weight = self.geometry.mass_kg * GRAVITY_MPS2;
        let z = demand / weight;
        match self.mode {
            RegenMode::Off => {
                BrakeSplit { regenerative_n: 0.0, friction: self.geometry.proportioned_n(self.friction_front_share, z) }
            }
            RegenMode::MotorOnly => {
                let regenerative = demand.min(capacity);
                let rest = self.geometry.proportioned_n(self.friction_front_share, (demand - regenerative) / weight);
                BrakeSplit { regenerative_n: regenerative, friction: rest }
            }
            RegenMode::Hybrid => self.hybrid(demand, capacity, z),
        }
    }

    fn hybrid(&self, demand: f64, capacity: f64, z: f64) -> BrakeSplit {
        let geometry = &self.geometry;
        let adhesion = self.design_adhesion;
        let rear_limit = geometry.rear_lock_limit_n(adhesion, z);
        // (a)–(d): the motor up to its capacity and the rear's lock limit.
        let regenerative = demand.min(capacity).min(rear_limit);
        let rest = demand - regenerative;
        // The front within its lock limit and ECE R13's bound.
        let front_limit = geometry.front_lock_limit_n(adhesion, z).min(geometry.ece_max_front_n(z).max(0.0));
        let front = rest.min(front_limit);
        // The rear friction brakes up to the rear's limit, then whatever is
        // left beyond both limits (z above the design adhesion) goes to the
        // front, which locks first and stays stable (section 6.2.1).
        let rear = (rest - front).min((rear_limit - regenerative).max(0.0));
        let front = demand - regenerative - rear;
        BrakeSplit { regenerative_n: regenerative, friction: AxleForces { front_n: front, rear_n: rear } }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;
    use proptest::prelude::*;

    const GEOMETRY: BrakingGeometry =
        BrakingGeometry { mass_kg: 2299.0, cg_to_front_axle_m: 1.3293, cg_to_rear_axle_m: 1.6247, cg_height_m: 0.644 };
    const WEIGHT: f64 = 2299.0 * GRAVITY_MPS2;

    fn controller(mode: RegenMode, adhesion: f64) -> RegenController {
        RegenController { mode, geometry: GEOMETRY, friction_front_share: 0.7, design_adhesion: adhesion }
    }

    #[test]
    fn fig_6_11_a_the_motor_alone_while_it_can() {
        let split = controller(RegenMode::Hybrid, 0.8).split(0.15 * WEIGHT, 6000.0);
        assert_relative_eq!(split.regenerative_n, 0.15 * WEIGHT, max_relative = 1e-12);
        assert_eq!(split.friction, AxleForces::default());
    }

    #[test]
    fn fig_6_11_b_the_motor_at_capacity_and_the_front_brakes_the_rest() {
        let split = controller(RegenMode::Hybrid, 0.8).split(0.3 * WEIGHT, 3000.0);
        assert_relative_eq!(split.regenerative_n, 3000.0, max_relative = 1e-12);
        assert_relative_eq!(split.friction.front_n, 0.3 * WEIGHT - 3000.0, max_relative = 1e-12);
        assert_eq!(split.friction.rear_n, 0.0);
    }

    #[test]
    fn fig_6_11_c_d_the_rear_lock_limit_caps_the_motor_and_falls_as_z_grows() {
        let hybrid = controller(RegenMode::Hybrid, 0.8);
        let unlimited = 1.0e6;
        let at = |z: f64| hybrid.split(z * WEIGHT, unlimited);
        // Above 0.3 g the r-line binds: μ·W_r(z), falling with z.
        let (moderate, hard) = (at(0.5), at(0.7));
        assert_relative_eq!(moderate.regenerative_n, GEOMETRY.rear_lock_limit_n(0.8, 0.5), max_relative = 1e-12);
        assert!(hard.regenerative_n < moderate.regenerative_n);
        assert!(hard.friction.front_n > moderate.friction.front_n);
    }

    #[test]
    fn friction_only_and_motor_only_use_the_fixed_proportioning_for_friction() {
        let off = controller(RegenMode::Off, 0.8).split(0.5 * WEIGHT, 1.0e6);
        assert_eq!(off.regenerative_n, 0.0);
        assert_relative_eq!(off.friction.front_n, 0.7 * 0.5 * WEIGHT, max_relative = 1e-12);
        // Motor only: past the r-line, as Fig. 6.15's best recovery does.
        let greedy = controller(RegenMode::MotorOnly, 0.8).split(0.5 * WEIGHT, 1.0e6);
        assert_relative_eq!(greedy.regenerative_n, 0.5 * WEIGHT, max_relative = 1e-12);
        let partial = controller(RegenMode::MotorOnly, 0.8).split(0.5 * WEIGHT, 4000.0);
        assert_relative_eq!(partial.friction.front_n / partial.friction.total_n(), 0.7, max_relative = 1e-12);
    }

    #[test]
    fn at_0_3_g_the_hybrid_brake_regenerates_at_least_80_percent_when_the_motor_can() {
        // Thesis section 6.2.3: about 85 % of the braking energy at 0.3 g.
        let split = controller(RegenMode::Hybrid, 0.8).split(0.3 * WEIGHT, 1.0e6);
        assert!(split.regenerative_n / split.total_n() >= 0.8, "{split:?}");
    }

    proptest! {
        /// On any adhesion, for any demand the road can carry, the rear is
        /// never past its lock limit (so it cannot lock before the front),
        /// the front is within its own, and the demand is met exactly.
        #[test]
        fn on_no_adhesion_does_the_rear_lock_before_the_front(
            adhesion in 0.1f64..1.2,
            z_share in 0.0f64..1.0,
            capacity in 0.0f64..20_000.0,
        ) {
            let z = z_share * adhesion;
            let hybrid = controller(RegenMode::Hybrid, adhesion);
            let split = hybrid.split(z * WEIGHT, capacity);
            let rear = split.regenerative_n + split.friction.rear_n;
            prop_assert!((split.total_n() - z * WEIGHT).abs() <= 1e-9 * WEIGHT);
            prop_assert!(rear <= GEOMETRY.rear_lock_limit_n(adhesion, z) + 1e-6);
            prop_assert!(split.friction.front_n <= GEOMETRY.front_lock_limit_n(adhesion, z) + 1e-6);
            prop_assert!(split.regenerative_n <= capacity + 1e-9);
            prop_assert!(split.friction.front_n >= 0.0 && split.friction.rear_n >= 0.0);
        }
    }
}
