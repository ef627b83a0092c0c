//! Chassis parameters, built from a validated vehicle spec.

use crate::config::vehicle::VehicleSpec;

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
    /// From a validated spec. The load-transfer lag (0.05 s) and the
    /// rolling-resistance fade speed (0.05 m/s) are phevsim's choices,
    /// documented in docs/DECISIONS.md.
    pub fn from_spec(spec: &VehicleSpec) -> Self {
        let chassis = &spec.chassis;
        ChassisParams {
            mass_kg: chassis.mass_kg,
            sprung_mass_kg: chassis.mass_kg - chassis.unsprung_mass_front_kg - chassis.unsprung_mass_rear_kg,
            unsprung_mass_front_kg: chassis.unsprung_mass_front_kg,
            unsprung_mass_rear_kg: chassis.unsprung_mass_rear_kg,
            yaw_inertia_kgm2: chassis.yaw_inertia_kgm2,
            roll_inertia_kgm2: chassis.roll_inertia_kgm2,
            roll_yaw_product_of_inertia_kgm2: chassis.roll_yaw_product_of_inertia_kgm2,
            cg_to_front_axle_m: chassis.cg_to_front_axle_m,
            cg_to_rear_axle_m: chassis.cg_to_rear_axle_m,
            cg_height_m: chassis.cg_height_m,
            roll_axis_to_cg_m: chassis.roll_axis_to_cg_m,
            track_width_front_m: chassis.track_width_front_m,
            track_width_rear_m: chassis.track_width_rear_m,
            roll_stiffness_front_nm_per_rad: chassis.roll_stiffness_front_nm_per_rad(),
            roll_stiffness_rear_nm_per_rad: chassis.roll_stiffness_rear_nm_per_rad(),
            roll_damping_front_nms_per_rad: chassis
                .front_suspension
                .roll_damping_nms_per_rad(chassis.track_width_front_m),
            roll_damping_rear_nms_per_rad: chassis.rear_suspension.roll_damping_nms_per_rad(chassis.track_width_rear_m),
            wheel_inertia_kgm2: spec.tires.wheel_inertia_kgm2,
            rolling_radius_m: spec.tires.rolling_radius_m,
            drag_area_m2: spec.aero.drag_coefficient * spec.aero.frontal_area_m2,
            air_density_kgpm3: spec.aero.air_density_kgpm3,
            load_transfer_time_constant_s: 0.05,
            rolling_resistance_fade_speed_mps: 0.05,
        }
    }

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
