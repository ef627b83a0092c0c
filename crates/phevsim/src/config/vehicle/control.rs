//! Controller parameters: driver, hybrid torque split and engine on/off,
//! regenerative braking, and the peaking-power-source (PPS) logic.

use serde::{Deserialize, Serialize};

use crate::error::Result;
use crate::validate::Section;

/// All controllers, each ticking at `control_period_s`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ControlSpec {
    /// Period of every controller (ECU rate), s.
    pub control_period_s: f64,
    pub driver: DriverSpec,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub hybrid: Option<HybridSpec>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub regen: Option<RegenSpec>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub pps: Option<PpsSpec>,
}

/// The PID speed tracker (section 3.3.1). Pedal commands are fractions in
/// [0, 1]; the speed error is target minus actual, m/s.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct DriverSpec {
    /// Pedal per unit speed error, s/m.
    pub proportional_gain_s_per_m: f64,
    /// Pedal per unit integrated speed error, 1/m.
    pub integral_gain_per_m: f64,
    /// Pedal per unit error rate, s²/m.
    pub derivative_gain_s2_per_m: f64,
    /// Aggressiveness: multiplies the whole PID output (1 = nominal).
    pub aggressiveness: f64,
    /// Look-ahead on the cycle, s (0 = the thesis's reactive driver).
    pub preview_time_s: f64,
}

/// Operating mode of the hybrid supervisor (section 2.3.1).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum HybridMode {
    /// All-electric until `charge_sustaining_soc`, then charge sustaining.
    Ev,
    /// Hold the battery SOC near `charge_sustaining_soc`.
    ChargeSustaining,
    /// Engine and motor share the load by eq. 6.2 until depletion.
    Blend,
}

impl HybridMode {
    /// The name as a spec spells it.
    pub fn name(self) -> &'static str {
        match self {
            HybridMode::Ev => "ev",
            HybridMode::ChargeSustaining => "charge-sustaining",
            HybridMode::Blend => "blend",
        }
    }
}

/// The integrated hybrid controller (eqs. 6.1–6.2) and engine on/off.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct HybridSpec {
    pub mode: HybridMode,
    /// c1 of eq. 6.2: weight of the battery SOC.
    pub bsfc_battery_weight: f64,
    /// c2 of eq. 6.2: weight of the ultracapacitor SOC.
    pub bsfc_ultracapacitor_weight: f64,
    /// c3 of eq. 6.2: shape exponent.
    pub bsfc_shape_exponent: f64,
    /// Battery SOC at which charge-depleting modes hand over to charge
    /// sustaining, and which charge sustaining holds (s*).
    pub charge_sustaining_soc: f64,
    /// Half-width Δ of the band charge sustaining holds, in SOC.
    pub charge_sustaining_band: f64,
    /// The most the engine charges through the road in charge sustaining, W.
    pub charge_sustaining_power_w: f64,
    /// Engine stays off below this vehicle speed, m/s.
    pub engine_on_min_speed_mps: f64,
    /// Minimum time between engine starts and stops, s.
    pub engine_min_dwell_s: f64,
    /// Relative hysteresis of the on/off threshold (0.1: on at 1.1× the
    /// acceptable window's minimum, off below it over 1.1).
    pub engine_on_off_hysteresis: f64,
    /// A start's fuel, as seconds of idling (D44).
    pub engine_start_idle_equivalent_s: f64,
}

/// Regenerative-braking strategy (section 6.2).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum RegenStrategy {
    /// Friction brakes only.
    Off,
    /// Motor first, friction for the rest (Fig. 6.11 a–d).
    Hybrid,
    /// Motor alone wherever it can (Fig. 6.15: best recovery, worse stops).
    MotorOnly,
}

/// The regenerative-braking controller.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RegenSpec {
    pub strategy: RegenStrategy,
    /// Regeneration fades out below this speed, m/s.
    pub min_speed_mps: f64,
    /// Road adhesion assumed for the rear-lock limit (r-line, eq. 6.12).
    pub design_adhesion_coefficient: f64,
}

/// Peaking-power-source strategy (section 6.3).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum PpsStrategy {
    /// The rule table of Table 6.1.
    RuleTable,
    /// Battery first up to its limit, ultracapacitor for the rest
    /// (section 6.3.3, Figs. 6.21–6.22).
    BatteryFirst,
    /// The battery follows the demand through a first-order low-pass
    /// filter, the ultracapacitor gives the rest (not the thesis's;
    /// docs/DECISIONS.md D51).
    LowPass,
}

/// The PPS controller splitting current between battery and ultracapacitor.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PpsSpec {
    pub strategy: PpsStrategy,
    /// m of Table 6.1: battery share of the load current.
    pub battery_share: f64,
    /// n of Table 6.1: ultracapacitor share of the load current.
    pub ultracapacitor_share: f64,
    /// v_max of eq. 6.14: speed whose full regeneration fills the
    /// ultracapacitor, m/s.
    pub full_regeneration_speed_mps: f64,
    /// SOC_min of eq. 6.14 for the ultracapacitor.
    pub ultracapacitor_soc_min: f64,
    /// Battery SOC above which the battery counts as HIGH in Table 6.1.
    pub battery_soc_high: f64,
    /// How far below its threshold a HIGH source must fall to count as LOW.
    pub level_hysteresis: f64,
    /// Largest current the battery sends to recharge the ultracapacitor, A
    /// (and the ultracapacitor back to the battery, with the option below).
    pub max_recharge_current_a: f64,
    /// Section 8.2's option: at or above this speed the ultracapacitor sends
    /// its charge above eq. 6.14's desired SOC to the battery, m/s (absent:
    /// never).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub ultracapacitor_to_battery_min_speed_mps: Option<f64>,
    /// The low-pass strategy's filter time constant, s (that strategy
    /// needs it; the others ignore it).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub low_pass_time_constant_s: Option<f64>,
}

impl ControlSpec {
    pub(crate) fn validate(&self, section: Section) -> Result<()> {
        section.within("control_period_s", self.control_period_s, 1e-4, 1.0)?;
        let driver = Section::new("control.driver");
        driver.non_negative("proportional_gain_s_per_m", self.driver.proportional_gain_s_per_m)?;
        driver.non_negative("integral_gain_per_m", self.driver.integral_gain_per_m)?;
        driver.non_negative("derivative_gain_s2_per_m", self.driver.derivative_gain_s2_per_m)?;
        driver.within("aggressiveness", self.driver.aggressiveness, 0.05, 20.0)?;
        driver.within("preview_time_s", self.driver.preview_time_s, 0.0, 10.0)?;
        if let Some(hybrid) = &self.hybrid {
            let hybrid_section = Section::new("control.hybrid");
            hybrid_section.non_negative("bsfc_battery_weight", hybrid.bsfc_battery_weight)?;
            hybrid_section.non_negative("bsfc_ultracapacitor_weight", hybrid.bsfc_ultracapacitor_weight)?;
            if hybrid.bsfc_battery_weight + hybrid.bsfc_ultracapacitor_weight <= 0.0 {
                return Err(hybrid_section.fail(
                    "bsfc_battery_weight",
                    hybrid.bsfc_battery_weight,
                    "c1 + c2 must be > 0",
                ));
            }
            hybrid_section.within("bsfc_shape_exponent", hybrid.bsfc_shape_exponent, -20.0, 20.0)?;
            if hybrid.bsfc_shape_exponent > 0.0 {
                // D44: a positive c3 tolerates less BSFC as the SOCs fall, and
                // with c1 + c2 ≤ 1 less than the engine's best: it would run
                // only where the motor falls short, silently an EV mode.
                return Err(hybrid_section.fail(
                    "bsfc_shape_exponent",
                    hybrid.bsfc_shape_exponent,
                    "c3 must be ≤ 0, so that eq. 6.2 tolerates more BSFC as the SOCs fall (docs/DECISIONS.md D44)",
                ));
            }
            hybrid_section.within("charge_sustaining_soc", hybrid.charge_sustaining_soc, 0.0, 1.0)?;
            hybrid_section.within("charge_sustaining_band", hybrid.charge_sustaining_band, 0.005, 0.5)?;
            hybrid_section.plausible("charge_sustaining_power_w", hybrid.charge_sustaining_power_w, 0.0, 500_000.0)?;
            hybrid_section.plausible("engine_on_min_speed_mps", hybrid.engine_on_min_speed_mps, 0.0, 50.0)?;
            hybrid_section.plausible("engine_min_dwell_s", hybrid.engine_min_dwell_s, 0.0, 600.0)?;
            hybrid_section.within("engine_on_off_hysteresis", hybrid.engine_on_off_hysteresis, 0.0, 1.0)?;
            hybrid_section.plausible(
                "engine_start_idle_equivalent_s",
                hybrid.engine_start_idle_equivalent_s,
                0.0,
                120.0,
            )?;
        }
        if let Some(regen) = &self.regen {
            let regen_section = Section::new("control.regen");
            regen_section.non_negative("min_speed_mps", regen.min_speed_mps)?;
            regen_section.within("design_adhesion_coefficient", regen.design_adhesion_coefficient, 0.05, 1.5)?;
        }
        if let Some(pps) = &self.pps {
            let pps_section = Section::new("control.pps");
            pps_section.within("battery_share", pps.battery_share, 0.0, 1.0)?;
            pps_section.within("ultracapacitor_share", pps.ultracapacitor_share, 0.0, 1.0)?;
            let total = pps.battery_share + pps.ultracapacitor_share;
            if (total - 1.0).abs() > 1e-9 {
                return Err(pps_section.fail(
                    "battery_share",
                    pps.battery_share,
                    &format!("battery_share + ultracapacitor_share must be 1, is {total}"),
                ));
            }
            pps_section.plausible("full_regeneration_speed_mps", pps.full_regeneration_speed_mps, 1.0, 100.0)?;
            pps_section.within("ultracapacitor_soc_min", pps.ultracapacitor_soc_min, 0.0, 1.0)?;
            pps_section.within("battery_soc_high", pps.battery_soc_high, 0.0, 1.0)?;
            pps_section.within("level_hysteresis", pps.level_hysteresis, 0.0, 0.5)?;
            pps_section.plausible("max_recharge_current_a", pps.max_recharge_current_a, 0.0, 2000.0)?;
            match (pps.strategy, pps.low_pass_time_constant_s) {
                (_, Some(tau)) => pps_section.within("low_pass_time_constant_s", tau, 0.01, 3600.0)?,
                (PpsStrategy::LowPass, None) => {
                    return Err(pps_section.fail(
                        "low_pass_time_constant_s",
                        "absent",
                        "strategy \"low-pass\" needs its filter time constant",
                    ))
                }
                _ => {}
            }
            if let Some(speed) = pps.ultracapacitor_to_battery_min_speed_mps {
                pps_section.plausible("ultracapacitor_to_battery_min_speed_mps", speed, 0.0, 100.0)?;
            }
        }
        Ok(())
    }
}
