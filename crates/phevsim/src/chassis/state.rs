//! The plant's state layout, shared by both vehicle models.

/// Corner order of every per-wheel array: front left, front right, rear
/// left, rear right.
pub const CORNERS: [&str; 4] = ["front_left", "front_right", "rear_left", "rear_right"];

/// Indices into the state vector.
#[derive(Debug, Clone, Copy)]
pub struct StateIndex;

impl StateIndex {
    /// Global position X, Y (m) and heading ψ (rad).
    pub const POSITION_X: usize = 0;
    pub const POSITION_Y: usize = 1;
    pub const HEADING: usize = 2;
    /// Body-frame velocities (m/s) and yaw rate (rad/s).
    pub const SPEED_X: usize = 3;
    pub const SPEED_Y: usize = 4;
    pub const YAW_RATE: usize = 5;
    /// Roll angle (rad) and roll rate (rad/s).
    pub const ROLL: usize = 6;
    pub const ROLL_RATE: usize = 7;
    /// Wheel spin speeds, rad/s, corners FL, FR, RL, RR.
    pub const WHEEL_SPEED: usize = 8;
    /// Longitudinal slip ratios (eq. 3.4).
    pub const SLIP_RATIO: usize = 12;
    /// Lateral slip states β = tan α.
    pub const SLIP_ANGLE_STATE: usize = 16;
    /// Lagged body accelerations for load transfer, m/s².
    pub const FILTERED_ACCELERATION_X: usize = 20;
    pub const FILTERED_ACCELERATION_Y: usize = 21;
    /// Energy dissipated in tire slip, J.
    pub const TIRE_SLIP_ENERGY: usize = 22;
    /// Work done on the wheels by drive and brake torques, J.
    pub const WHEEL_TORQUE_WORK: usize = 23;
    /// Work done by aero drag, rolling resistance and grade, J (≤ 0 on level road).
    pub const ROAD_LOAD_WORK: usize = 24;
    /// Energy dissipated by the roll dampers, J.
    pub const ROLL_DAMPING_ENERGY: usize = 25;
    /// The brake mode of each wheel, a discrete state changed only between
    /// integration steps so that the right-hand side stays smooth within a
    /// step: +1 spinning forward (the brake acts backward), −1 spinning
    /// backward, 0 held at rest by its brake.
    pub const BRAKE_MODE: usize = 26;
}

/// Length of the state vector.
pub const STATE_DIMENSION: usize = 30;
