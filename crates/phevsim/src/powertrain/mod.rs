//! The conventional powertrain's components (thesis section 3.3.2). Each
//! has validated `…Params` built from its spec, a small `…State` where it
//! has continuous states, and pure functions for its outputs and rates.
//!
//! - [`engine`]: the fuel map (Willans line or a measured table) with idle
//!   and redline limits, the full-load torque curve, and the engine's spin.

pub mod engine;

pub use engine::{EngineParams, EngineState};
