//! The chassis: road loads, and the vehicle body on four wheels in two
//! models sharing one state layout and one set of corner equations.
//!
//! - [`VehicleModel::Longitudinal`], the 5-mass model (eqs. 3.1–3.2): one
//!   lumped mass translating in x and four spinning wheels, with static and
//!   dynamic load transfer.
//! - [`VehicleModel::Ers`], the 8-DOF equivalent-roll-stiffness model
//!   (eqs. 3.6–3.13): x, y, yaw and roll of the body and four wheel spins.
//!
//! Axes are ISO 8855 (x forward, y left, z up); roll φ is positive with
//! the left side up (the body leans right in a left turn); yaw rate r is
//! positive turning left; steer δ is positive to the left.

mod corner;
mod ers;
mod params;
mod road_loads;
mod state;

pub use ers::{Evaluation, PlantInputs, VehicleModel, VehiclePlant, WheelCommand};
pub use params::ChassisParams;
pub use road_loads::{aero_drag_force_n, rolling_resistance_moment_nm};
pub use state::{StateIndex, CORNERS, STATE_DIMENSION};
