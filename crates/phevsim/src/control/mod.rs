//! Controllers and driver inputs. Each keeps its discrete state explicit
//! and is evaluated at the control tick; between ticks its output is held.
//!
//! - [`steer`]: the thesis's open-loop steer functions (section 3.3.1);
//! - [`course`]: the ISO 3888-1 double-lane-change course and the body
//!   outline checked against its cones;
//! - [`reference_path`] and [`path_planner`]: the path to follow, along the
//!   lane centres or planned to keep the whole body inside the cones;
//! - [`path`]: a look-ahead (single-point preview) path follower;
//! - [`speed_hold`]: a PI speed hold for the constant-speed maneuvers;
//! - [`driver`]: the reactive PID speed tracker with its aggressiveness gain;
//! - [`abs`]: the anti-lock braking controller, per wheel;
//! - [`shift_logic`]: the automatic transmission's shift schedule with
//!   hysteresis and a hold time;
//! - [`hybrid`]: the integrated hybrid controller, eqs. 6.1–6.2, with
//!   engine on/off and the operating modes;
//! - [`pps`]: the peaking-power-source control of section 6.3 (Table 6.1,
//!   eq. 6.14, recharging and the section 8.2 transfer);
//! - [`regen`]: the regenerative-braking controller of Fig. 6.11;
//! - [`prescribed`]: drive and brake torques at each wheel as functions of
//!   time.

pub mod abs;
pub mod course;
pub mod driver;
pub mod hybrid;
pub mod path;
pub mod path_planner;
pub mod pps;
pub mod prescribed;
pub mod reference_path;
pub mod regen;
pub mod shift_logic;
pub mod speed_hold;
pub mod steer;
