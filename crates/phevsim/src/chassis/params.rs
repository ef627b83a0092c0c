//! Chassis parameters (built from a vehicle spec by
//! `config::vehicle::VehicleSpec::chassis_params`).

/// Geometry and mass properties of body and wheels, SI.
#[derive(Debug, Clone, PartialEq)]
pub struct ChassisParams {
    pub mass_kg: f64,
    pub sprung_mass_kg: f64,
    pub unsprung_mass_front_kg: f64,
    pub unsprung_mass_rear_kg: f64,
    pub yaw_inertia_kgm2: f64,
    /// Sprung-mass roll inertia about the roll axis.
    pub roll_inertia_kgm2: f64,
    pub roll_yaw_product_of_inertia_kgm2: f64,
    pub cg_to_front_axle_m: f64,
    pub cg_to_rear_axle_m: f64,
    pub cg_height_m: f64,
    /// h: sprung-mass CG above the roll axis.
    pub roll_axis_to_cg_m: f64,
    pub track_width_front_m: f64,
    pub track_width_rear_m: f64,
    pub roll_stiffness_front_nm_per_rad: f64,
    pub roll_stiffness_rear_nm_per_rad: f64,
    pub roll_damping_front_nms_per_rad: f64,
    pub roll_damping_rear_nms_per_rad: f64,
    pub wheel_inertia_kgm2: f64,
    pub rolling_radius_m: f64,
    pub drag_area_m2: f64,
    pub air_density_kgpm3: f64,
    /// Lag of the accelerations that drive load transfer, s: a stand-in
    /// for the pitch and heave dynamics the model does not carry, and what
    /// keeps the loads an explicit function of the state.
    pub load_transfer_time_constant_s: f64,
    /// Speed over which rolling resistance fades in from standstill, m/s.
    pub rolling_resistance_fade_speed_mps: f64,
}

impl ChassisParams {
    /// Wheelbase L = a + b, m.
    pub fn wheelbase_m(&self) -> f64 {
        self.cg_to_front_axle_m + self.cg_to_rear_axle_m
    }

    /// Total roll stiffness, N·m/rad.
    pub fn roll_stiffness_nm_per_rad(&self) -> f64 {
        self.roll_stiffness_front_nm_per_rad + self.roll_stiffness_rear_nm_per_rad
    }

    /// Height of the roll axis above ground, m.
    pub fn roll_axis_height_m(&self) -> f64 {
        self.cg_height_m - self.roll_axis_to_cg_m
    }

    /// Steady roll angle per lateral acceleration from the roll statics of
    /// eq. 3.13: φ/a_y = m_s·h / (K − m_s·g·h), rad per m/s².
    pub fn roll_gradient_rad_per_mps2(&self) -> f64 {
        let moment_arm = self.sprung_mass_kg * self.roll_axis_to_cg_m;
        moment_arm / (self.roll_stiffness_nm_per_rad() - moment_arm * crate::units::GRAVITY_MPS2)
    }

    /// Position (x forward, y left) of each wheel's contact point from the
    /// CG, in corner order FL, FR, RL, RR, m.
    pub fn corner_positions_m(&self) -> [(f64, f64); 4] {
        let (a, b) = (self.cg_to_front_axle_m, self.cg_to_rear_axle_m);
        let (front, rear) = (0.5 * self.track_width_front_m, 0.5 * self.track_width_rear_m);
        [(a, front), (a, -front), (-b, rear), (-b, -rear)]
    }
}
