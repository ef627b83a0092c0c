//! The conventional powertrain's components (thesis section 3.3.2). Each
//! has validated `…Params` built from its spec, a small `…State` where it
//! has continuous states, and pure functions for its outputs and rates.
//!
//! - [`engine`]: the fuel map (Willans line or a measured table) with idle
//!   and redline limits, the full-load torque curve, and the engine's spin;
//! - [`torque_converter`]: capacity factor and torque ratio polynomials,
//!   reverse running and the lock-up clutch;
//! - [`transmission`]: gear and final-drive ratios with their efficiency.

pub mod engine;
pub mod torque_converter;
pub mod transmission;

pub use engine::{EngineParams, EngineState};
pub use torque_converter::{ConverterTorques, TorqueConverterParams};
pub use transmission::TransmissionParams;
