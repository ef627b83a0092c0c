//! phevsim: a simulator for plug-in hybrid electric vehicles with more than one
//! peaking power source (a Li-ion battery and an ultracapacitor).
//!
//! The library follows `docs/ARCHITECTURE.md`: the component
//! modules ([`tire`], [`chassis`], [`powertrain`], [`brakes`], [`electric`])
//! depend only on [`units`], [`error`], [`table`], their specs in [`config`]
//! and the solver's trait; [`cycle`] holds the drive cycles; [`config`] loads and
//! validates the vehicle and scenario specs; [`control`] holds the driver
//! inputs and controllers; [`solver`] the integrators and the sampled-data
//! loop; [`sim`] runs the plant under a driver; [`results`] and [`plot`] write
//! outputs; [`study`] runs scenarios and the thesis reproduction. Nothing in
//! the library prints.
//!
//! Units are SI base units inside (m, s, kg, N, W, J, rad). Conversions to
//! km/h, mph, kWh, L/100 km and mpg live in [`units`] alone.
//!
//! Sign conventions (ISO 8855): x forward, y left, z up; traction force and
//! torque positive when driving; battery and ultracapacitor current positive
//! when discharging; slip ratio positive under traction.
//!
//! Arithmetic: in the runs' hot paths a division by a parameter is written
//! as a product with its reciprocal, `x * (1.0 / r)`, not `x / r`. The
//! reciprocal does not wait on `x`, so it is worked out off the run's
//! chain of dependent operations, which a division would hold up by some
//! 13 cycles; the product differs from the quotient in its last bit or
//! two at most (docs/PERFORMANCE.md).

pub mod brakes;
pub mod chassis;
pub mod config;
pub mod control;
pub mod cycle;
pub mod electric;
pub mod error;
pub mod input;
pub mod lag;
pub mod plot;
pub mod powertrain;
pub mod results;
pub mod root;
pub mod sim;
pub mod solver;
pub mod study;
pub mod table;
pub mod tire;
pub mod units;
mod validate;
pub mod vehicle;

pub use error::{Error, Result};
