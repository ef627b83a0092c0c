//! Chassis, aero and tire sections of the vehicle spec.

use serde::{Deserialize, Serialize};

use crate::error::Result;
use crate::validate::Section;

/// Mass properties and geometry (Table 3.2, Table A.1).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ChassisSpec {
    /// Total vehicle mass, kg.
    pub mass_kg: f64,
    /// Effective over static mass for the quasi-static road load (≥ 1).
    pub rotating_mass_factor: f64,
    pub yaw_inertia_kgm2: f64,
    /// Roll inertia of the sprung mass about the roll axis, kg·m².
    pub roll_inertia_kgm2: f64,
    /// Roll-yaw product of inertia I_xz, kg·m².
    pub roll_yaw_product_of_inertia_kgm2: f64,
    pub cg_to_front_axle_m: f64,
    pub cg_to_rear_axle_m: f64,
    /// Height of the centre of gravity above ground, m.
    pub cg_height_m: f64,
    /// Height h of the sprung-mass CG above the roll axis (eq. 3.13), m.
    pub roll_axis_to_cg_m: f64,
    pub track_width_front_m: f64,
    pub track_width_rear_m: f64,
    /// Body width, for the ISO 3888-1 lane widths and cone checks, m.
    pub overall_width_m: f64,
    /// Body length ahead of the front axle, m.
    pub front_overhang_m: f64,
    /// Body length behind the rear axle, m.
    pub rear_overhang_m: f64,
    pub unsprung_mass_front_kg: f64,
    pub unsprung_mass_rear_kg: f64,
    pub front_suspension: AxleSuspensionSpec,
    pub rear_suspension: AxleSuspensionSpec,
}

/// One axle's suspension, at the wheels: what the roll stiffness and roll
/// damping of the ERS model come from (section 3.3).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct AxleSuspensionSpec {
    /// Vertical spring rate of one wheel, measured at the wheel, N/m.
    pub wheel_rate_n_per_m: f64,
    /// Equivalent linear damping of one wheel, at the wheel, N·s/m.
    pub damping_rate_ns_per_m: f64,
    /// Anti-roll bar stiffness in roll, N·m/rad.
    pub anti_roll_bar_nm_per_rad: f64,
}

impl AxleSuspensionSpec {
    /// Roll stiffness of the axle: ½·k_w·t² + K_bar, N·m/rad. Each wheel
    /// sits t/2 from the roll axis, so the springs give 2·k_w·(t/2)².
    pub fn roll_stiffness_nm_per_rad(&self, track_width_m: f64) -> f64 {
        0.5 * self.wheel_rate_n_per_m * track_width_m * track_width_m + self.anti_roll_bar_nm_per_rad
    }

    /// Roll damping of the axle: ½·c_w·t², N·m·s/rad.
    pub fn roll_damping_nms_per_rad(&self, track_width_m: f64) -> f64 {
        0.5 * self.damping_rate_ns_per_m * track_width_m * track_width_m
    }

    fn validate(&self, section: Section) -> Result<()> {
        section.plausible("wheel_rate_n_per_m", self.wheel_rate_n_per_m, 5000.0, 500000.0)?;
        section.non_negative("damping_rate_ns_per_m", self.damping_rate_ns_per_m)?;
        section.non_negative("anti_roll_bar_nm_per_rad", self.anti_roll_bar_nm_per_rad)
    }
}

impl ChassisSpec {
    /// Front-axle roll stiffness, N·m/rad.
    pub fn roll_stiffness_front_nm_per_rad(&self) -> f64 {
        self.front_suspension.roll_stiffness_nm_per_rad(self.track_width_front_m)
    }

    /// Rear-axle roll stiffness, N·m/rad.
    pub fn roll_stiffness_rear_nm_per_rad(&self) -> f64 {
        self.rear_suspension.roll_stiffness_nm_per_rad(self.track_width_rear_m)
    }

    pub(crate) fn validate(&self, section: Section) -> Result<()> {
        section.plausible("mass_kg", self.mass_kg, 300.0, 10000.0)?;
        section.within("rotating_mass_factor", self.rotating_mass_factor, 1.0, 2.0)?;
        section.plausible("yaw_inertia_kgm2", self.yaw_inertia_kgm2, 100.0, 50000.0)?;
        section.plausible("roll_inertia_kgm2", self.roll_inertia_kgm2, 50.0, 20000.0)?;
        section.finite("roll_yaw_product_of_inertia_kgm2", self.roll_yaw_product_of_inertia_kgm2)?;
        section.plausible("cg_to_front_axle_m", self.cg_to_front_axle_m, 0.3, 4.0)?;
        section.plausible("cg_to_rear_axle_m", self.cg_to_rear_axle_m, 0.3, 4.0)?;
        section.plausible("cg_height_m", self.cg_height_m, 0.2, 2.0)?;
        section.non_negative("roll_axis_to_cg_m", self.roll_axis_to_cg_m)?;
        section.less("roll_axis_to_cg_m", self.roll_axis_to_cg_m, "cg_height_m", self.cg_height_m)?;
        section.plausible("track_width_front_m", self.track_width_front_m, 0.8, 2.5)?;
        section.plausible("track_width_rear_m", self.track_width_rear_m, 0.8, 2.5)?;
        section.plausible("overall_width_m", self.overall_width_m, 1.0, 3.0)?;
        section.less(
            "track_width_front_m",
            self.track_width_front_m.max(self.track_width_rear_m),
            "overall_width_m",
            self.overall_width_m,
        )?;
        section.non_negative("front_overhang_m", self.front_overhang_m)?;
        section.non_negative("rear_overhang_m", self.rear_overhang_m)?;
        section.non_negative("unsprung_mass_front_kg", self.unsprung_mass_front_kg)?;
        section.non_negative("unsprung_mass_rear_kg", self.unsprung_mass_rear_kg)?;
        section.less(
            "unsprung_mass_front_kg",
            self.unsprung_mass_front_kg + self.unsprung_mass_rear_kg,
            "mass_kg",
            self.mass_kg,
        )?;
        self.front_suspension.validate(Section::new("chassis.front_suspension"))?;
        self.rear_suspension.validate(Section::new("chassis.rear_suspension"))?;
        // The roll must be statically stable: K_total > m_s·g·h (eq. 3.13).
        let sprung_mass_kg = self.mass_kg - self.unsprung_mass_front_kg - self.unsprung_mass_rear_kg;
        let overturning_nm_per_rad = sprung_mass_kg * crate::units::GRAVITY_MPS2 * self.roll_axis_to_cg_m;
        let stiffness = self.roll_stiffness_front_nm_per_rad() + self.roll_stiffness_rear_nm_per_rad();
        if stiffness <= overturning_nm_per_rad {
            return Err(section.fail(
                "front_suspension",
                format!("{stiffness:.0} N·m/rad of roll stiffness front and rear"),
                &format!("must exceed m_s·g·h = {overturning_nm_per_rad:.0} N·m/rad"),
            ));
        }
        Ok(())
    }
}

/// Aerodynamic drag (Table 3.2, Table A.1).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct AeroSpec {
    pub drag_coefficient: f64,
    pub frontal_area_m2: f64,
    pub air_density_kgpm3: f64,
}

impl AeroSpec {
    pub(crate) fn validate(&self, section: Section) -> Result<()> {
        section.within("drag_coefficient", self.drag_coefficient, 0.0, 2.0)?;
        section.plausible("frontal_area_m2", self.frontal_area_m2, 0.5, 10.0)?;
        section.within("air_density_kgpm3", self.air_density_kgpm3, 0.5, 1.5)
    }
}

/// Names of the longitudinal Magic Formula coefficient sets.
pub const LONGITUDINAL_SETS: &[&str] = &["thesis-table-a2", "phevsim-default"];
/// Names of the lateral Magic Formula coefficient sets.
pub const LATERAL_SETS: &[&str] = &["bakker-1987"];
/// Names of the combined-slip methods.
pub const COMBINED_SLIP_METHODS: &[&str] = &["normalised-slip", "friction-ellipse"];

/// Tires and wheels.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct TireSpec {
    /// Effective rolling radius, m.
    pub rolling_radius_m: f64,
    /// Spin inertia of one wheel with its tire and brake rotor, kg·m².
    pub wheel_inertia_kgm2: f64,
    pub rolling_resistance_coefficient: f64,
    /// Longitudinal coefficient set, by name (see `LONGITUDINAL_SETS`).
    pub longitudinal_coefficients: String,
    /// Lateral coefficient set, by name (see `LATERAL_SETS`).
    pub lateral_coefficients: String,
    /// How longitudinal and lateral slip combine.
    pub combined_slip: String,
    /// The road's friction over the coefficient set's test surface (MF
    /// λ_μ): 1 is dry asphalt, about 0.8 a dry but worn road, 0.5 wet.
    #[serde(default = "unit_scale")]
    pub road_friction_scale: f64,
    /// Longitudinal relaxation length B of eq. 3.4, m.
    pub longitudinal_relaxation_length_m: f64,
    /// Lateral (slip-angle) relaxation length, m.
    pub lateral_relaxation_length_m: f64,
    /// Damping ratio ζ of the low-speed slip damping (replaces eq. 3.5).
    pub low_speed_damping_ratio: f64,
    /// Speed below which the low-speed damping fades in, m/s.
    pub low_speed_damping_speed_mps: f64,
}

fn unit_scale() -> f64 {
    1.0
}

impl TireSpec {
    pub(crate) fn validate(&self, section: Section) -> Result<()> {
        section.within("road_friction_scale", self.road_friction_scale, 0.05, 1.5)?;
        section.plausible("rolling_radius_m", self.rolling_radius_m, 0.15, 1.5)?;
        section.plausible("wheel_inertia_kgm2", self.wheel_inertia_kgm2, 0.1, 50.0)?;
        section.within("rolling_resistance_coefficient", self.rolling_resistance_coefficient, 0.0, 0.1)?;
        for (key, value, known) in [
            ("longitudinal_coefficients", &self.longitudinal_coefficients, LONGITUDINAL_SETS),
            ("lateral_coefficients", &self.lateral_coefficients, LATERAL_SETS),
            ("combined_slip", &self.combined_slip, COMBINED_SLIP_METHODS),
        ] {
            if !known.contains(&value.as_str()) {
                return Err(section.fail(key, format!("\"{value}\""), &format!("must be one of {known:?}")));
            }
        }
        section.within("longitudinal_relaxation_length_m", self.longitudinal_relaxation_length_m, 0.01, 1.0)?;
        section.within("lateral_relaxation_length_m", self.lateral_relaxation_length_m, 0.01, 2.0)?;
        section.within("low_speed_damping_ratio", self.low_speed_damping_ratio, 0.0, 2.0)?;
        section.plausible("low_speed_damping_speed_mps", self.low_speed_damping_speed_mps, 0.01, 10.0)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;

    #[test]
    fn roll_stiffness_and_damping_from_wheel_rates_and_bar() {
        // Two 25 kN/m wheels 1.68 m apart: 2·25000·0.84² = 35 280 N·m/rad,
        // plus an 18 720 N·m/rad bar.
        let axle = AxleSuspensionSpec {
            wheel_rate_n_per_m: 25_000.0,
            damping_rate_ns_per_m: 2126.0,
            anti_roll_bar_nm_per_rad: 18_720.0,
        };
        assert_relative_eq!(axle.roll_stiffness_nm_per_rad(1.68), 54_000.0, max_relative = 1e-12);
        assert_relative_eq!(axle.roll_damping_nms_per_rad(1.68), 2126.0 * 2.0 * 0.84 * 0.84, max_relative = 1e-12);
    }
}
