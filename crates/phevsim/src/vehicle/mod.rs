//! The assembled vehicle: the chassis plant's parameters, the brakes, the
//! driver and a [`Powertrain`], built once from a spec ([`Vehicle::from_spec`]).
//!
//! The powertrain is a closed set of layouts. Each answers two questions,
//! limits first and then the solve, so that controllers can ask what is
//! available before they command it:
//! - forward ([`crate::sim::run_forward`]): from the driver's pedal and the
//!   wheel speeds, the torques at the wheels over the next control tick;
//! - backward ([`crate::sim::run_backward`]): from the wheel torque, speed and
//!   acceleration over an interval, the operating point and the flows.
//!
//! Every Spec→Params builder is in [`build`], so that the component modules
//! need not know the spec's shape beyond their own section.

mod braking;
pub mod build;
mod conventional;
mod engine_drive;
pub mod gear_shift;
mod hybrid_drive;
mod motor_drive;

pub use braking::BrakeSystem;
pub use conventional::{ConventionalDriveline, ConventionalState, DriveOutput, FUEL_CUT_OFF_SPEED_RPM};
pub use engine_drive::{EngineDrive, EngineOperatingPoint};
pub use hybrid_drive::{motor_drive_force_n, motor_force_range_n, motor_regenerate_force_n, HybridControls};
pub use motor_drive::{EvCommand, MotorDrive, MotorOperatingPoint, MotorState};

use crate::brakes::BrakeParams;
use crate::chassis::{ChassisParams, StateIndex as S};
use crate::config::vehicle::{DrivelineLayout, VehicleSpec};
use crate::control::abs::Abs;
use crate::control::driver::SpeedTracker;
use crate::cycle::RoadLoad;
use crate::electric::BusParams;
use crate::error::Result;
use crate::tire::TireParams;

/// The wheels one machine drives, each with its share of the machine's
/// wheel torque (the shares sum to 1), corners FL, FR, RL, RR.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DrivenWheels {
    pub share: [f64; 4],
}

impl DrivenWheels {
    pub const FRONT: DrivenWheels = DrivenWheels { share: [0.5, 0.5, 0.0, 0.0] };
    pub const REAR: DrivenWheels = DrivenWheels { share: [0.0, 0.0, 0.5, 0.5] };

    /// The wheels the engine drives in this spec's layout (the motor's, in
    /// an electric vehicle).
    pub fn of_engine(vehicle: &VehicleSpec) -> Self {
        match vehicle.driveline.layout {
            DrivelineLayout::Fwd | DrivelineLayout::ThroughTheRoad => Self::FRONT,
            DrivelineLayout::Rwd | DrivelineLayout::Electric => Self::REAR,
            DrivelineLayout::Awd => {
                let front = vehicle.driveline.awd_front_torque_fraction;
                DrivenWheels { share: [0.5 * front, 0.5 * front, 0.5 * (1.0 - front), 0.5 * (1.0 - front)] }
            }
        }
    }

    /// The share-weighted mean spin of the driven wheels, rad/s.
    pub fn speed_radps(&self, state: &[f64]) -> f64 {
        (0..4).map(|wheel| self.share[wheel] * state[S::WHEEL_SPEED + wheel]).sum()
    }

    /// A total over the driven wheels (a torque, an inertia), split by share.
    pub fn split(&self, total: f64) -> [f64; 4] {
        self.share.map(|fraction| fraction * total)
    }
}

/// The largest slip the backward run's linear estimate gives: about the
/// slip of the Magic Formula's peak.
const MAX_BACKWARD_SLIP: f64 = 0.15;

/// The longitudinal slip stiffness C_κ of one corner of each axle, N (both
/// corners of an axle carry the same load), 0 for an axle whose wheels do
/// not drive: [`Vehicle::slip_stiffness`].
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct SlipStiffness {
    pub front_n: f64,
    pub rear_n: f64,
}

impl SlipStiffness {
    /// [`Vehicle::slip_ratio`] at these stiffnesses, bit for bit: each
    /// driving corner's share of `force_n` over its stiffness, held to the
    /// backward run's largest slip, weighted by the share.
    pub fn slip_ratio(&self, wheels: &DrivenWheels, force_n: f64) -> f64 {
        if force_n == 0.0 {
            return 0.0;
        }
        let axle = |left: f64, right: f64, stiffness: f64| {
            if left <= 0.0 && right <= 0.0 {
                return 0.0;
            }
            let corner = |share: f64| {
                if share > 0.0 {
                    share * (share * force_n / stiffness).clamp(-MAX_BACKWARD_SLIP, MAX_BACKWARD_SLIP)
                } else {
                    0.0
                }
            };
            // Alike corners (a symmetric car) have the same slip, to the bit,
            // and c + c is 2c exactly: one division, not two.
            if left == right {
                2.0 * corner(left)
            } else {
                corner(left) + corner(right)
            }
        };
        let [front_left, front_right, rear_left, rear_right] = wheels.share;
        axle(front_left, front_right, self.front_n) + axle(rear_left, rear_right, self.rear_n)
    }
}

/// The closed set of powertrain layouts.
// One per vehicle, built once: the variants' sizes cost nothing worth a box.
#[allow(clippy::large_enum_variant)]
#[derive(Debug, Clone)]
pub enum Powertrain {
    /// Engine, torque converter and automatic gearbox.
    Conventional { engine: EngineDrive },
    /// The traction motor alone on the rear axle, fed by the bus.
    Electric { motor: MotorDrive, bus: BusParams },
    /// Through the road (Fig. 5.1): the conventional driveline on the front
    /// axle, the traction motor on the rear, the bus feeding the motor,
    /// under the hybrid controls.
    ThroughTheRoad { engine: EngineDrive, motor: MotorDrive, bus: BusParams, controls: HybridControls },
}

impl Powertrain {
    /// The layout's name, for messages.
    pub fn name(&self) -> &'static str {
        match self {
            Powertrain::Conventional { .. } => "conventional",
            Powertrain::Electric { .. } => "electric vehicle",
            Powertrain::ThroughTheRoad { .. } => "through-the-road hybrid",
        }
    }

    /// The electrical bus, where there is one.
    pub fn bus(&self) -> Option<&BusParams> {
        match self {
            Powertrain::Conventional { .. } => None,
            Powertrain::Electric { bus, .. } | Powertrain::ThroughTheRoad { bus, .. } => Some(bus),
        }
    }

    /// The engine's driveline, where there is one.
    pub fn engine(&self) -> Option<&EngineDrive> {
        match self {
            Powertrain::Conventional { engine } | Powertrain::ThroughTheRoad { engine, .. } => Some(engine),
            Powertrain::Electric { .. } => None,
        }
    }
}

/// A vehicle assembled from its spec.
#[derive(Debug, Clone)]
pub struct Vehicle {
    pub name: String,
    pub chassis: ChassisParams,
    pub tire: TireParams,
    pub road_load: RoadLoad,
    pub brakes: BrakeParams,
    pub abs: Abs,
    pub driver: SpeedTracker,
    pub control_period_s: f64,
    pub powertrain: Powertrain,
}

impl Vehicle {
    /// Builds every component once from a validated spec.
    pub fn from_spec(spec: &VehicleSpec) -> Result<Self> {
        Ok(Vehicle {
            name: spec.name.clone(),
            chassis: crate::vehicle::build::chassis(spec),
            tire: crate::vehicle::build::tire(spec)?,
            road_load: crate::vehicle::build::road_load(spec),
            brakes: build::brakes(spec),
            abs: build::abs(spec),
            driver: build::driver(spec),
            control_period_s: spec.control.control_period_s,
            powertrain: build::powertrain(spec)?,
        })
    }

    /// The mean slip ratio of the tires on `wheels` when together they
    /// carry `force_n` at a steady acceleration `acceleration_mps2`: each
    /// corner's share of the force over its longitudinal stiffness C_κ at
    /// its load, static plus the transfer m·a·h/L (D33). It is what the
    /// backward run adds to a driven wheel's speed, ω = v·(1 + κ)/r.
    pub fn slip_ratio(&self, wheels: &DrivenWheels, force_n: f64, acceleration_mps2: f64) -> f64 {
        // No force, no slip: coasting, braking on the friction brakes, at rest.
        if force_n == 0.0 {
            return 0.0;
        }
        self.slip_stiffness(wheels, acceleration_mps2).slip_ratio(wheels, force_n)
    }

    /// The longitudinal stiffness C_κ of each axle that `wheels` drive, at
    /// its load at a steady acceleration `acceleration_mps2` (static plus
    /// the transfer m·a·h/L, D33): what [`Self::slip_ratio`] divides by,
    /// for a caller that works it out ahead of the force.
    pub fn slip_stiffness(&self, wheels: &DrivenWheels, acceleration_mps2: f64) -> SlipStiffness {
        let chassis = &self.chassis;
        let wheelbase = chassis.cg_to_front_axle_m + chassis.cg_to_rear_axle_m;
        let weight = chassis.mass_kg * crate::units::GRAVITY_MPS2;
        let transfer = acceleration_mps2 * (chassis.mass_kg * chassis.cg_height_m / wheelbase);
        let front = 0.5 * (weight * chassis.cg_to_rear_axle_m / wheelbase - transfer);
        let rear = 0.5 * (weight * chassis.cg_to_front_axle_m / wheelbase + transfer);
        // Both corners of an axle carry the same load: one stiffness each,
        // for the axles that drive.
        let axle = |left: f64, right: f64, load_n: f64| {
            if left <= 0.0 && right <= 0.0 {
                0.0
            } else {
                self.tire.longitudinal_stiffness_n(load_n.max(1.0))
            }
        };
        let [front_left, front_right, rear_left, rear_right] = wheels.share;
        SlipStiffness { front_n: axle(front_left, front_right, front), rear_n: axle(rear_left, rear_right, rear) }
    }

    /// This vehicle with a hybrid's supervisor in EV mode (itself
    /// otherwise): the all-electric range and EV analyses drive it so.
    pub fn in_ev_mode(&self) -> Self {
        let mut vehicle = self.clone();
        if let Powertrain::ThroughTheRoad { controls, .. } = &mut vehicle.powertrain {
            controls.supervisor.mode = crate::control::hybrid::OperatingMode::Ev;
        }
        vehicle
    }

    /// A built-in vehicle, built (for tests and examples).
    pub fn builtin(name: &str) -> Result<Self> {
        let spec = VehicleSpec::resolve(name)?;
        Self::from_spec(&spec)
    }
}
