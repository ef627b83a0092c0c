//! Assembling and running simulations: the forward dynamic run of the
//! vehicle plant under a driver that sets the held commands each tick (with
//! the conventional driveline and the brakes and ABS as the driver's
//! actuators, and the forward cycle run built on them), the backward
//! quasi-static run of a conventional vehicle over a cycle, and the
//! all-electric range.

mod braking;
mod conventional;
mod dynamic;
mod electric_range;
mod forward;
mod quasi_static;

pub use braking::BrakeSystem;
pub use conventional::{ConventionalDriveline, ConventionalState, DriveOutput, FUEL_CUT_OFF_SPEED_RPM};
pub use dynamic::{run_dynamic, DynamicOptions, DynamicRun, SIGNALS};
pub use electric_range::{run_electric_range, ElectricRangeRun, ELECTRIC_RANGE_SIGNALS};
pub use forward::{run_forward_cycle, DrivenWheels, ForwardRun};
pub use quasi_static::{run_quasi_static, QuasiStaticRun, QUASI_STATIC_SIGNALS};
