//! Assembling and running simulations: the forward dynamic run of the
//! vehicle plant under a driver that sets the held commands each tick.

mod dynamic;

pub use dynamic::{run_dynamic, DynamicOptions, DynamicRun, SIGNALS};
