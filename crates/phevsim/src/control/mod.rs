//! Controllers and driver inputs. Each keeps its discrete state explicit
//! and is evaluated at the control tick; between ticks its output is held.
//!
//! - [`steer`]: the thesis's open-loop steer functions (section 3.3.1);
//! - [`path`]: the ISO 3888-1 double-lane-change course and a look-ahead
//!   (pure-pursuit) path follower;
//! - [`prescribed`]: drive and brake torques at each wheel as functions of
//!   time.

pub mod path;
pub mod prescribed;
pub mod speed_hold;
pub mod steer;
