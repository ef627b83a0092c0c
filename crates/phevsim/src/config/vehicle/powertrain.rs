//! Engine, torque converter, transmission, driveline and brake sections.

use serde::{Deserialize, Serialize};

use crate::error::Result;
use crate::validate::Section;

/// Checks a rectangular table `values[row][column]` against its axes.
pub(crate) fn validate_grid(
    section: Section,
    key: &str,
    values: &[Vec<f64>],
    rows: usize,
    columns: usize,
) -> Result<()> {
    if values.len() != rows {
        return Err(section.fail(
            key,
            format!("{} rows", values.len()),
            &format!("must have {rows} rows, one per value of its first axis"),
        ));
    }
    for (row, row_values) in values.iter().enumerate() {
        if row_values.len() != columns {
            return Err(section.fail(
                format!("{key}[{row}]"),
                format!("{} values", row_values.len()),
                &format!("must have {columns} values, one per value of its second axis"),
            ));
        }
        section.finite_list(format_args!("{key}[{row}]"), row_values, columns)?;
    }
    Ok(())
}

/// Checks that an axis is finite and strictly increasing.
pub(crate) fn validate_axis(section: Section, key: &str, axis: &[f64], min_len: usize) -> Result<()> {
    section.finite_list(key, axis, min_len)?;
    if let Some(index) = axis.windows(2).position(|pair| pair[1] <= pair[0]) {
        return Err(section.fail(format!("{key}[{}]", index + 1), axis[index + 1], "axis must be strictly increasing"));
    }
    Ok(())
}

/// The internal-combustion engine. The fuel map is generated from these
/// parameters (a Willans line with friction mean effective pressure) unless
/// a measured `fuel_map` table is given.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct EngineSpec {
    pub displacement_m3: f64,
    pub rated_power_w: f64,
    pub rated_speed_rpm: f64,
    pub peak_torque_nm: f64,
    pub peak_torque_speed_rpm: f64,
    pub idle_speed_rpm: f64,
    pub redline_rpm: f64,
    /// Full-load torque at idle as a fraction of peak torque (the WOT
    /// curve's low end; default 0.7, assumed).
    #[serde(default = "default_idle_full_load_torque_fraction")]
    pub idle_full_load_torque_fraction: f64,
    pub inertia_kgm2: f64,
    /// Indicated (gross) thermal efficiency of the Willans line.
    pub indicated_efficiency: f64,
    /// Friction mean effective pressure polynomial in engine speed:
    /// fmep = c0 + c1·(n/1000 rpm) + c2·(n/1000 rpm)², Pa.
    pub friction_mep_pa: Vec<f64>,
    /// Heat lost to the walls, as a mean effective pressure at 1000 rpm,
    /// Pa; it scales as 1/n (a cycle's heat loss grows with its duration).
    #[serde(default)]
    pub heat_loss_mep_at_1000_rpm_pa: f64,
    /// Lower heating value of the fuel, J/kg (isooctane: 44.3 MJ/kg).
    pub fuel_lower_heating_value_j_per_kg: f64,
    /// Fuel density, kg/L (Table A.1: isooctane, 0.688).
    pub fuel_density_kg_per_l: f64,
    /// Measured fuel map, replacing the generated one.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub fuel_map: Option<FuelMapTable>,
    /// The belt-driven accessories' load while the engine runs (alternator,
    /// power steering), W; 0 when absent.
    #[serde(default)]
    pub accessory_power_w: f64,
}

fn default_idle_full_load_torque_fraction() -> f64 {
    0.7
}

/// A fuel-rate table over engine speed and brake torque.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct FuelMapTable {
    pub speed_rpm: Vec<f64>,
    pub torque_nm: Vec<f64>,
    /// `fuel_rate_kg_per_s[speed][torque]`.
    pub fuel_rate_kg_per_s: Vec<Vec<f64>>,
}

impl EngineSpec {
    pub(crate) fn validate(&self, section: Section) -> Result<()> {
        section.plausible("displacement_m3", self.displacement_m3, 0.0001, 0.02)?;
        section.plausible("rated_power_w", self.rated_power_w, 1000.0, 1000000.0)?;
        section.plausible("peak_torque_nm", self.peak_torque_nm, 1.0, 5000.0)?;
        section.plausible("idle_speed_rpm", self.idle_speed_rpm, 300.0, 2000.0)?;
        section.less("idle_speed_rpm", self.idle_speed_rpm, "peak_torque_speed_rpm", self.peak_torque_speed_rpm)?;
        section.less("peak_torque_speed_rpm", self.peak_torque_speed_rpm, "rated_speed_rpm", self.rated_speed_rpm)?;
        section.less("rated_speed_rpm", self.rated_speed_rpm, "redline_rpm", self.redline_rpm + 1e-9)?;
        // Rated power cannot exceed peak torque at rated speed.
        let rated_torque_nm = self.rated_power_w / crate::units::radps_from_rpm(self.rated_speed_rpm);
        if rated_torque_nm > self.peak_torque_nm {
            return Err(section.fail(
                "rated_power_w",
                self.rated_power_w,
                &format!("implies {rated_torque_nm:.0} N·m at rated speed, above peak_torque_nm"),
            ));
        }
        section.within("idle_full_load_torque_fraction", self.idle_full_load_torque_fraction, 0.1, 1.0)?;
        section.plausible("inertia_kgm2", self.inertia_kgm2, 0.01, 5.0)?;
        section.within("indicated_efficiency", self.indicated_efficiency, 0.1, 0.6)?;
        section.finite_list("friction_mep_pa", &self.friction_mep_pa, 1)?;
        section.within("heat_loss_mep_at_1000_rpm_pa", self.heat_loss_mep_at_1000_rpm_pa, 0.0, 1.0e6)?;
        section.within("accessory_power_w", self.accessory_power_w, 0.0, 20_000.0)?;
        section.plausible(
            "fuel_lower_heating_value_j_per_kg",
            self.fuel_lower_heating_value_j_per_kg,
            10000000.0,
            150000000.0,
        )?;
        section.plausible("fuel_density_kg_per_l", self.fuel_density_kg_per_l, 0.05, 1.5)?;
        if let Some(map) = &self.fuel_map {
            let map_section = Section::new("engine.fuel_map");
            validate_axis(map_section, "speed_rpm", &map.speed_rpm, 2)?;
            validate_axis(map_section, "torque_nm", &map.torque_nm, 2)?;
            validate_grid(
                map_section,
                "fuel_rate_kg_per_s",
                &map.fuel_rate_kg_per_s,
                map.speed_rpm.len(),
                map.torque_nm.len(),
            )?;
        }
        Ok(())
    }
}

/// The torque converter: the pump's torque characteristic over speed
/// ratio, a table from a measured converter (docs/DECISIONS.md D53), and the torque ratio as a fourth-order polynomial (section 3.3.2).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct TorqueConverterSpec {
    /// K₀ = ω_p/√T_p at stall (SR 0), in (rad/s)/√(N·m).
    pub stall_capacity_factor: f64,
    /// Speed ratios of the pump-torque table, strictly increasing from 0 to 1.
    pub pump_torque_speed_ratios: Vec<f64>,
    /// λ(SR): the pump torque at each ratio over its stall value at the same
    /// pump speed; 1 at SR 0, non-increasing, 0 at SR 1 (a fluid coupling
    /// passes no torque unslipped).
    pub pump_torque_fractions: Vec<f64>,
    /// TR(SR) = Σ c_i·SR^i, five coefficients; TR(0) is the stall ratio.
    pub torque_ratio_coefficients: Vec<f64>,
    /// Speed ratio above which the converter couples (TR = 1).
    pub coupling_speed_ratio: f64,
    pub impeller_inertia_kgm2: f64,
    pub turbine_inertia_kgm2: f64,
    /// Lowest gear (1-based) in which the lock-up clutch may engage; 0 never.
    pub lockup_min_gear: usize,
}

impl TorqueConverterSpec {
    pub(crate) fn validate(&self, section: Section) -> Result<()> {
        let coefficients = &self.torque_ratio_coefficients;
        if coefficients.len() != 5 {
            return Err(section.fail(
                "torque_ratio_coefficients",
                format!("{} values", coefficients.len()),
                "must have 5 coefficients (fourth order)",
            ));
        }
        section.finite_list("torque_ratio_coefficients", coefficients, 5)?;
        section.within("torque_ratio_coefficients[0]", coefficients[0], 1.0, 4.0)?;
        section.positive("stall_capacity_factor", self.stall_capacity_factor)?;
        self.validate_pump_torque(section)?;
        section.within("coupling_speed_ratio", self.coupling_speed_ratio, 0.5, 1.0)?;
        section.non_negative("impeller_inertia_kgm2", self.impeller_inertia_kgm2)?;
        section.plausible("turbine_inertia_kgm2", self.turbine_inertia_kgm2, 0.005, 2.0)?;
        Ok(())
    }

    /// The pump-torque table: ratios 0 to 1 strictly increasing, fractions
    /// 1 to 0 never rising (so the turbine torque rises with pump speed,
    /// which the backward solve's bracket needs).
    fn validate_pump_torque(&self, section: Section) -> Result<()> {
        let (ratios, fractions) = (&self.pump_torque_speed_ratios, &self.pump_torque_fractions);
        section.finite_list("pump_torque_speed_ratios", ratios, 2)?;
        section.finite_list("pump_torque_fractions", fractions, 2)?;
        if fractions.len() != ratios.len() {
            return Err(section.fail(
                "pump_torque_fractions",
                format!("{} values", fractions.len()),
                &format!("must have one value per speed ratio ({})", ratios.len()),
            ));
        }
        let last = ratios.len() - 1;
        for (key, value, wanted) in [
            ("pump_torque_speed_ratios[0]", ratios[0], 0.0),
            (&format!("pump_torque_speed_ratios[{last}]") as &str, ratios[last], 1.0),
            ("pump_torque_fractions[0]", fractions[0], 1.0),
            (&format!("pump_torque_fractions[{last}]") as &str, fractions[last], 0.0),
        ] {
            if value != wanted {
                return Err(section.fail(key, value, &format!("must be {wanted}")));
            }
        }
        for index in 1..ratios.len() {
            if ratios[index] <= ratios[index - 1] {
                let key = format!("pump_torque_speed_ratios[{index}]");
                return Err(section.fail(&key, ratios[index], "must be > the ratio before it"));
            }
            if fractions[index] > fractions[index - 1] {
                let key = format!("pump_torque_fractions[{index}]");
                return Err(section.fail(&key, fractions[index], "must be <= the fraction before it"));
            }
        }
        Ok(())
    }
}

/// The automatic transmission and its shift schedule.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct TransmissionSpec {
    /// Gear ratios, first gear first (Table 3.2: 2.84, 1.57, 1.00, 0.69).
    pub gear_ratios: Vec<f64>,
    pub final_drive_ratio: f64,
    /// Gear and differential efficiency (Table A.1 "drivetrain efficiency").
    pub efficiency: f64,
    /// Time the torque path is interrupted during a shift, s.
    pub shift_time_s: f64,
    pub shift_schedule: ShiftScheduleSpec,
}

/// Up-shift speeds against throttle, with down-shift hysteresis.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ShiftScheduleSpec {
    /// Up-shift vehicle speed from gear i to i+1 at zero throttle, m/s.
    pub upshift_light_throttle_mps: Vec<f64>,
    /// Up-shift vehicle speed from gear i to i+1 at full throttle, m/s.
    pub upshift_full_throttle_mps: Vec<f64>,
    /// Down-shift happens this far below the up-shift speed, m/s.
    pub downshift_hysteresis_mps: f64,
    /// Up to this throttle the light-throttle speeds hold; from it to full
    /// throttle the shift speeds rise linearly to the full-throttle ones.
    #[serde(default = "default_light_throttle_limit_fraction")]
    pub light_throttle_limit_fraction: f64,
}

fn default_light_throttle_limit_fraction() -> f64 {
    0.5
}

impl TransmissionSpec {
    pub(crate) fn validate(&self, section: Section) -> Result<()> {
        section.finite_list("gear_ratios", &self.gear_ratios, 1)?;
        for (index, ratio) in self.gear_ratios.iter().enumerate() {
            section.plausible(format_args!("gear_ratios[{index}]"), *ratio, 0.2, 10.0)?;
        }
        if let Some(index) = self.gear_ratios.windows(2).position(|pair| pair[1] >= pair[0]) {
            return Err(section.fail(
                format!("gear_ratios[{}]", index + 1),
                self.gear_ratios[index + 1],
                "ratios must decrease from first gear up",
            ));
        }
        section.plausible("final_drive_ratio", self.final_drive_ratio, 1.0, 10.0)?;
        section.efficiency("efficiency", self.efficiency)?;
        section.non_negative("shift_time_s", self.shift_time_s)?;
        let schedule = Section::new("transmission.shift_schedule");
        let upshifts = self.gear_ratios.len() - 1;
        for (key, speeds) in [
            ("upshift_light_throttle_mps", &self.shift_schedule.upshift_light_throttle_mps),
            ("upshift_full_throttle_mps", &self.shift_schedule.upshift_full_throttle_mps),
        ] {
            if speeds.len() != upshifts {
                return Err(schedule.fail(
                    key,
                    format!("{} values", speeds.len()),
                    &format!("must have {upshifts} values, one per up-shift"),
                ));
            }
            validate_axis(schedule, key, speeds, upshifts.min(1))?;
            if let Some(first) = speeds.first() {
                schedule.positive(format_args!("{key}[0]"), *first)?;
            }
        }
        for (index, (light, full)) in self
            .shift_schedule
            .upshift_light_throttle_mps
            .iter()
            .zip(&self.shift_schedule.upshift_full_throttle_mps)
            .enumerate()
        {
            if full < light {
                return Err(schedule.fail(
                    format!("upshift_full_throttle_mps[{index}]"),
                    full,
                    "must be >= the light-throttle up-shift speed",
                ));
            }
        }
        schedule.plausible("downshift_hysteresis_mps", self.shift_schedule.downshift_hysteresis_mps, 0.1, 20.0)?;
        if let Some(first) = self.shift_schedule.upshift_light_throttle_mps.first() {
            schedule.less(
                "downshift_hysteresis_mps",
                self.shift_schedule.downshift_hysteresis_mps,
                "upshift_light_throttle_mps[0]",
                *first,
            )?;
        }
        schedule.within(
            "light_throttle_limit_fraction",
            self.shift_schedule.light_throttle_limit_fraction,
            0.0,
            0.99,
        )?;
        Ok(())
    }
}

/// Which axles the engine drives, whether a motor drives the other, or
/// whether a motor alone drives the car.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum DrivelineLayout {
    Fwd,
    Rwd,
    Awd,
    /// Engine on the front axle, traction motor on the rear (section 5.1).
    ThroughTheRoad,
    /// No engine: the traction motor drives the rear axle from the bus.
    Electric,
}

impl DrivelineLayout {
    /// The name used in spec files.
    pub fn name(self) -> &'static str {
        match self {
            DrivelineLayout::Fwd => "fwd",
            DrivelineLayout::Rwd => "rwd",
            DrivelineLayout::Awd => "awd",
            DrivelineLayout::ThroughTheRoad => "through-the-road",
            DrivelineLayout::Electric => "electric",
        }
    }
}

/// The driveline layout.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct DrivelineSpec {
    pub layout: DrivelineLayout,
    /// Share of engine torque sent to the front axle with `layout = "awd"`.
    pub awd_front_torque_fraction: f64,
}

impl DrivelineSpec {
    pub(crate) fn validate(&self, section: Section) -> Result<()> {
        section.within("awd_front_torque_fraction", self.awd_front_torque_fraction, 0.0, 1.0)
    }
}

/// Hydraulic brakes (eq. 3.14: T = n·μ_b·p_b·A_b·R_d) with ABS.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct BrakeSpec {
    /// Friction surfaces per brake, n.
    pub friction_surfaces: u32,
    /// Pad-to-rotor friction coefficient μ_b.
    pub pad_friction_coefficient: f64,
    pub piston_area_front_m2: f64,
    pub piston_area_rear_m2: f64,
    /// Radius from the wheel centre to the centre of the pad, R_d, m.
    pub pad_radius_front_m: f64,
    pub pad_radius_rear_m: f64,
    pub max_pressure_pa: f64,
    /// First-order lag of the line pressure, s.
    pub pressure_time_constant_s: f64,
    pub abs: AbsSpec,
}

/// Anti-lock braking.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct AbsSpec {
    pub enabled: bool,
    /// Braking slip magnitude above which pressure is released.
    pub release_slip: f64,
    /// Braking slip magnitude below which pressure is re-applied.
    pub reapply_slip: f64,
    /// No ABS intervention below this speed, m/s.
    pub min_speed_mps: f64,
}

impl BrakeSpec {
    pub(crate) fn validate(&self, section: Section) -> Result<()> {
        if self.friction_surfaces == 0 {
            return Err(section.fail("friction_surfaces", 0, "must be >= 1"));
        }
        section.within("pad_friction_coefficient", self.pad_friction_coefficient, 0.05, 1.0)?;
        section.plausible("piston_area_front_m2", self.piston_area_front_m2, 0.0001, 0.02)?;
        section.plausible("piston_area_rear_m2", self.piston_area_rear_m2, 0.0001, 0.02)?;
        section.plausible("pad_radius_front_m", self.pad_radius_front_m, 0.05, 0.5)?;
        section.plausible("pad_radius_rear_m", self.pad_radius_rear_m, 0.05, 0.5)?;
        section.plausible("max_pressure_pa", self.max_pressure_pa, 100000.0, 50000000.0)?;
        section.plausible("pressure_time_constant_s", self.pressure_time_constant_s, 0.001, 1.0)?;
        let abs = Section::new("brakes.abs");
        abs.within("release_slip", self.abs.release_slip, 0.01, 0.9)?;
        abs.within("reapply_slip", self.abs.reapply_slip, 0.0, 0.9)?;
        abs.less("reapply_slip", self.abs.reapply_slip, "release_slip", self.abs.release_slip)?;
        abs.non_negative("min_speed_mps", self.abs.min_speed_mps)
    }

    /// Brake torque per unit line pressure at a front and a rear wheel,
    /// N·m/Pa (eq. 3.14 without p_b).
    pub fn torque_per_pressure_nm_per_pa(&self) -> (f64, f64) {
        let per =
            |area: f64, radius: f64| f64::from(self.friction_surfaces) * self.pad_friction_coefficient * area * radius;
        (per(self.piston_area_front_m2, self.pad_radius_front_m), per(self.piston_area_rear_m2, self.pad_radius_rear_m))
    }
}
