//! The internal-combustion engine: a quasi-static fuel map with idle and
//! redline limits (thesis section 3.3.2), and its spin.
//!
//! Speeds n are in rpm where the published data are, ω in rad/s inside.
//!
//! **Full-load (WOT) torque** through the published rated points:
//! - below the peak-torque speed n_T, a parabola with its vertex at
//!   (n_T, T_max) and T = f_idle·T_max at idle;
//! - from n_T to the rated speed n_P, a cubic Hermite curve from (n_T,
//!   T_max) with zero slope to (n_P, T_P = P_rated/ω_P) with slope −T_P/n_P,
//!   so that the power T·ω peaks at n_P and equals P_rated there;
//! - beyond n_P, the line of that slope, up to the redline; zero above it.
//!
//! **Fuel (Willans line).** Brake torque T_b is the indicated torque less
//! friction, T_f = fmep(n)·V_d/(4π) for a four-stroke engine, with
//! fmep = c₀ + c₁·N + c₂·N², N in 1000 rpm (Heywood 1988, eq. 13.15 form).
//! The gross work is the fuel's heat times a constant η_i, less the heat
//! lost to the walls, a mean effective pressure h₁/N that grows with the
//! cycle's duration (docs/DECISIONS.md D19), T_h = h₁/N·V_d/(4π):
//!
//!   ṁ_f = (T_b + T_f + T_h)·ω / (η_i·LHV),   and 0 while T_b ≤ −T_f
//!   (motored: fuel cut).
//!
//! A measured table `engine.fuel_map` replaces the Willans line.
//!
//! **Spin:** J·dω/dt = T_b − T_load, T_load the torque the torque converter
//! or clutch draws.
//!
//! Signs: brake torque positive when the engine drives, negative when it is
//! motored.

use std::f64::consts::PI;

use crate::table::Table2;
use crate::units::radps_from_rpm;

/// Fuel model: the generated Willans line or a measured table.
#[derive(Debug, Clone, PartialEq)]
pub(crate) enum FuelModel {
    Willans,
    /// Fuel rate, kg/s, over (engine speed rad/s, brake torque N·m).
    Table(Table2),
}

/// Validated engine parameters, SI.
#[derive(Debug, Clone, PartialEq)]
pub struct EngineParams {
    pub displacement_m3: f64,
    pub peak_torque_nm: f64,
    pub peak_torque_speed_radps: f64,
    pub rated_torque_nm: f64,
    pub rated_speed_radps: f64,
    pub idle_speed_radps: f64,
    pub redline_radps: f64,
    pub idle_torque_nm: f64,
    pub inertia_kgm2: f64,
    pub indicated_efficiency: f64,
    /// fmep polynomial coefficients c₀, c₁, c₂, Pa, in N = n/1000 rpm.
    pub friction_mep_pa: Vec<f64>,
    /// h₁: the heat-loss mep at 1000 rpm, Pa.
    pub heat_loss_mep_at_1000_rpm_pa: f64,
    pub lower_heating_value_j_per_kg: f64,
    pub fuel_density_kg_per_m3: f64,
    pub(crate) fuel: FuelModel,
    /// The accessories' load while the engine turns, W.
    pub accessory_power_w: f64,
    /// 1/(ω_peak − ω_idle) and 1/(ω_rated − ω_peak), s/rad, and the
    /// full-load line's slope past rated speed, −T_rated/ω_rated, N·m·s/rad:
    /// the full-load curve's constants, worked out when the engine is built
    /// (`vehicle::build`), as the motor's reciprocals are.
    pub(crate) rising_span_reciprocal_s_per_rad: f64,
    pub(crate) falling_span_reciprocal_s_per_rad: f64,
    pub(crate) end_slope_nm_s_per_rad: f64,
}

/// The engine's continuous state.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct EngineState {
    pub speed_radps: f64,
}

impl EngineParams {
    /// Full-load (wide-open-throttle) brake torque at `speed_radps`, N·m;
    /// below idle, the idle value; above the redline, 0.
    pub fn full_load_torque_nm(&self, speed_radps: f64) -> f64 {
        let speed = speed_radps.max(self.idle_speed_radps);
        let (peak_speed, rated_speed) = (self.peak_torque_speed_radps, self.rated_speed_radps);
        if speed > self.redline_radps {
            0.0
        } else if speed <= peak_speed {
            let fraction = (peak_speed - speed) * self.rising_span_reciprocal_s_per_rad;
            self.peak_torque_nm - (self.peak_torque_nm - self.idle_torque_nm) * fraction * fraction
        } else {
            let end_slope = self.end_slope_nm_s_per_rad;
            if speed <= rated_speed {
                let span = rated_speed - peak_speed;
                let t = (speed - peak_speed) * self.falling_span_reciprocal_s_per_rad;
                let (t2, t3) = (t * t, t * t * t);
                (2.0 * t3 - 3.0 * t2 + 1.0) * self.peak_torque_nm
                    + (-2.0 * t3 + 3.0 * t2) * self.rated_torque_nm
                    + (t3 - t2) * span * end_slope
            } else {
                (self.rated_torque_nm + end_slope * (speed - rated_speed)).max(0.0)
            }
        }
    }

    /// The accessories' torque on the crankshaft at `speed_radps`, N·m: their
    /// power over the speed, taken at no less than half idle so that a
    /// cranking engine does not meet an infinite load.
    pub fn accessory_torque_nm(&self, speed_radps: f64) -> f64 {
        self.accessory_power_w / speed_radps.max(0.5 * self.idle_speed_radps)
    }

    /// Friction (and pumping) torque T_f = fmep·V_d/(4π), N·m, ≥ 0.
    pub fn friction_torque_nm(&self, speed_radps: f64) -> f64 {
        let thousands_rpm = crate::units::rpm_from_radps(speed_radps.abs()) * 1e-3;
        let fmep = crate::table::polynomial(&self.friction_mep_pa, thousands_rpm);
        (fmep * (self.displacement_m3 * (1.0 / (4.0 * PI)))).max(0.0)
    }

    /// Heat lost to the walls as a torque, T_h = h₁·(1000 rpm/n)·V_d/(4π),
    /// N·m (taken at idle below idle speed).
    pub fn heat_loss_torque_nm(&self, speed_radps: f64) -> f64 {
        let thousands_rpm = crate::units::rpm_from_radps(speed_radps.abs().max(self.idle_speed_radps)) * 1e-3;
        (self.heat_loss_mep_at_1000_rpm_pa * self.displacement_m3 * (1.0 / (4.0 * PI))) / thousands_rpm
    }

    /// The brake torque at a throttle in [0, 1], N·m: the pedal a torque
    /// request, T = θ·T_max(ω) (thesis eq. 6.1), the closed throttle
    /// motoring against friction (D55).
    pub fn torque_at_throttle_nm(&self, throttle: f64, speed_radps: f64) -> f64 {
        if throttle > 0.0 {
            throttle.min(1.0) * self.full_load_torque_nm(speed_radps)
        } else {
            -self.friction_torque_nm(speed_radps)
        }
    }

    /// The throttle that asks for `torque_nm` at `speed_radps`, the
    /// inverse of [`Self::torque_at_throttle_nm`], in [0, 1].
    pub fn throttle_for_torque(&self, torque_nm: f64, speed_radps: f64) -> f64 {
        Self::throttle_for_full_load(torque_nm, self.full_load_torque_nm(speed_radps))
    }

    /// [`Self::throttle_for_torque`] with the full-load torque at the speed
    /// already in hand.
    pub fn throttle_for_full_load(torque_nm: f64, full_load_nm: f64) -> f64 {
        if full_load_nm > 0.0 {
            (torque_nm / full_load_nm).clamp(0.0, 1.0)
        } else {
            0.0
        }
    }

    /// Fuel mass rate at this speed and brake torque, kg/s (0 when the
    /// engine is motored).
    pub fn fuel_rate_kg_per_s(&self, speed_radps: f64, brake_torque_nm: f64) -> f64 {
        match &self.fuel {
            FuelModel::Willans => {
                let friction = self.friction_torque_nm(speed_radps);
                if brake_torque_nm + friction <= 0.0 {
                    return 0.0;
                }
                let gross = brake_torque_nm + friction + self.heat_loss_torque_nm(speed_radps);
                gross * speed_radps * (1.0 / (self.indicated_efficiency * self.lower_heating_value_j_per_kg))
            }
            FuelModel::Table(table) => {
                if brake_torque_nm + self.friction_torque_nm(speed_radps) <= 0.0 {
                    0.0
                } else {
                    table.lookup(speed_radps, brake_torque_nm).max(0.0)
                }
            }
        }
    }

    /// Brake-specific fuel consumption, kg/J (∞ at or below zero torque).
    pub fn brake_specific_fuel_kg_per_j(&self, speed_radps: f64, brake_torque_nm: f64) -> f64 {
        let power = brake_torque_nm * speed_radps;
        if power <= 0.0 {
            f64::INFINITY
        } else {
            self.fuel_rate_kg_per_s(speed_radps, brake_torque_nm) / power
        }
    }

    /// The band of brake torques at this speed whose BSFC is at most
    /// `bsfc_max_kg_per_j`, N·m, or `None` where there is none. The Willans
    /// line's BSFC, (T + T_f + T_h)/(η·LHV·T), falls with load, so its band
    /// runs from a closed-form minimum to full load; a tabulated map is
    /// scanned and bisected on either side of its best torque.
    // Called each interval of a backward run: a call there spills the
    // loop's live floats to the stack (docs/PERFORMANCE.md).
    #[inline(always)]
    pub fn torque_band_within_bsfc_nm(&self, speed_radps: f64, bsfc_max_kg_per_j: f64) -> Option<(f64, f64)> {
        let full = self.full_load_torque_nm(speed_radps);
        if full <= 0.0 || speed_radps <= 0.0 {
            return None;
        }
        match &self.fuel {
            FuelModel::Willans => {
                let scale = self.indicated_efficiency * self.lower_heating_value_j_per_kg * bsfc_max_kg_per_j;
                let losses = self.friction_torque_nm(speed_radps) + self.heat_loss_torque_nm(speed_radps);
                let lowest = if scale > 1.0 { losses / (scale - 1.0) } else { f64::INFINITY };
                (lowest <= full).then_some((lowest, full))
            }
            FuelModel::Table(_) => {
                let bsfc = |torque: f64| self.brake_specific_fuel_kg_per_j(speed_radps, torque);
                const SAMPLES: usize = 32;
                // The best sample, each evaluated once (this runs every
                // interval of a hybrid's backward run).
                let (best, best_bsfc) = (1..=SAMPLES)
                    .map(|index| full * index as f64 / SAMPLES as f64)
                    .map(|torque| (torque, bsfc(torque)))
                    .fold((full, f64::INFINITY), |low, point| if point.1 < low.1 { point } else { low });
                if best_bsfc > bsfc_max_kg_per_j {
                    return None;
                }
                // Each edge where BSFC crosses the tolerated value, falling
                // below the best point and rising above it, bracketed to
                // 10⁻⁹ of full load (crate::root), its acceptable side kept.
                let width = 1e-9 * full;
                let margin = |torque: f64| bsfc_max_kg_per_j - bsfc(torque);
                let lower = if best_bsfc == bsfc_max_kg_per_j {
                    best
                } else {
                    crate::root::illinois(margin, (0.0, margin(0.0)), (best, margin(best)), width).1
                };
                let full_bsfc = bsfc(full);
                let upper = if full_bsfc <= bsfc_max_kg_per_j {
                    full
                } else {
                    let excess = |torque: f64| bsfc(torque) - bsfc_max_kg_per_j;
                    crate::root::illinois(excess, (best, -margin(best)), (full, full_bsfc - bsfc_max_kg_per_j), width).0
                };
                Some((lower, upper))
            }
        }
    }

    /// The best point of the map: (speed rad/s, torque N·m, BSFC kg/J),
    /// by a scan every 10 rpm and 1 % of full load from idle to redline.
    /// The Willans line's BSFC, (T + T_f + T_h)/(η·LHV·T), falls with load
    /// wherever there is friction or heat loss, so at each speed only the
    /// scan's full-load torque can win and only it is evaluated: the whole
    /// scan, 57 000 evaluations, was two thirds of building a hybrid (a test
    /// holds the two equal).
    pub fn best_efficiency_point(&self) -> (f64, f64, f64) {
        let loads = match self.fuel {
            FuelModel::Willans => 100..=100,
            FuelModel::Table(_) => 1..=100,
        };
        self.best_of_scan(loads)
    }

    /// The scan of [`Self::best_efficiency_point`] over the load
    /// percentages `loads`.
    fn best_of_scan(&self, loads: std::ops::RangeInclusive<u32>) -> (f64, f64, f64) {
        let step = radps_from_rpm(10.0);
        let count = ((self.redline_radps - self.idle_speed_radps) / step).floor() as usize;
        let mut best = (self.idle_speed_radps, 0.0, f64::INFINITY);
        for index in 0..=count {
            let speed = self.idle_speed_radps + index as f64 * step;
            let full = self.full_load_torque_nm(speed);
            for percent in loads.clone() {
                let torque = full * f64::from(percent) / 100.0;
                let bsfc = self.brake_specific_fuel_kg_per_j(speed, torque);
                if bsfc < best.2 {
                    best = (speed, torque, bsfc);
                }
            }
        }
        best
    }

    /// dω/dt of the engine's spin, rad/s².
    pub fn speed_rate_radps2(&self, brake_torque_nm: f64, load_torque_nm: f64) -> f64 {
        (brake_torque_nm - load_torque_nm) / self.inertia_kgm2
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::config::vehicle::VehicleSpec;
    use crate::units::rpm_from_radps;
    use crate::vehicle::build;
    use approx::assert_relative_eq;

    fn engine() -> EngineParams {
        let spec = VehicleSpec::builtin("pacifica-stock").expect("built-in").expect("valid");
        build::engine(spec.engine.as_ref().expect("an engine"))
    }

    #[test]
    fn full_load_curve_passes_through_the_published_rated_points() {
        let engine = engine();
        // 250 lb-ft at 3950 rpm and 250 hp at 6400 rpm (published).
        assert_relative_eq!(engine.full_load_torque_nm(radps_from_rpm(3950.0)), 339.0, max_relative = 1e-12);
        let rated = radps_from_rpm(6400.0);
        assert_relative_eq!(engine.full_load_torque_nm(rated) * rated, 186_425.0, max_relative = 1e-12);
        // Peak torque is the maximum and rated power the maximum power.
        let (mut peak_torque, mut peak_power, mut peak_power_speed) = (0.0_f64, 0.0_f64, 0.0);
        for rpm in (700..=6500).step_by(5) {
            let speed = radps_from_rpm(f64::from(rpm));
            let torque = engine.full_load_torque_nm(speed);
            peak_torque = peak_torque.max(torque);
            if torque * speed > peak_power {
                (peak_power, peak_power_speed) = (torque * speed, f64::from(rpm));
            }
        }
        assert_relative_eq!(peak_torque, 339.0, max_relative = 1e-9);
        assert_relative_eq!(peak_power, 186_425.0, max_relative = 1e-6);
        assert_eq!(peak_power_speed, 6400.0);
        // Idle at 70 % of peak (assumed); nothing above the redline.
        assert_relative_eq!(engine.full_load_torque_nm(radps_from_rpm(700.0)), 0.7 * 339.0, max_relative = 1e-12);
        assert_eq!(engine.full_load_torque_nm(radps_from_rpm(6600.0)), 0.0);
    }

    #[test]
    fn willans_fuel_is_the_losses_over_efficiency_at_zero_torque_and_cut_when_motored() {
        let engine = engine();
        let speed = radps_from_rpm(2000.0);
        // fmep at 2000 rpm: 97 + 15·2 + 5·4 = 147 kPa; T_f = 147e3·0.0035/(4π).
        let friction = 147_000.0 * 0.0035 / (4.0 * PI);
        assert_relative_eq!(engine.friction_torque_nm(speed), friction, max_relative = 1e-12);
        // Heat loss at 2000 rpm: 47 kPa / 2.
        let heat = 23_500.0 * 0.0035 / (4.0 * PI);
        assert_relative_eq!(engine.heat_loss_torque_nm(speed), heat, max_relative = 1e-12);
        let idle_fuel = (friction + heat) * speed / (0.385 * 44.3e6);
        assert_relative_eq!(engine.fuel_rate_kg_per_s(speed, 0.0), idle_fuel, max_relative = 1e-12);
        assert_eq!(engine.fuel_rate_kg_per_s(speed, -friction - 1.0), 0.0);
        // The Willans line: fuel is affine in torque, slope ω/(η_i·LHV).
        let slope = (engine.fuel_rate_kg_per_s(speed, 200.0) - engine.fuel_rate_kg_per_s(speed, 100.0)) / 100.0;
        assert_relative_eq!(slope, speed / (0.385 * 44.3e6), max_relative = 1e-12);
        // Throttle 0 motors against friction; above it the pedal asks for a
        // share of full load (eq. 6.1), with no dead band.
        assert_relative_eq!(engine.torque_at_throttle_nm(0.0, speed), -friction, max_relative = 1e-12);
        assert_relative_eq!(engine.torque_at_throttle_nm(1.0, speed), engine.full_load_torque_nm(speed));
        let quarter = engine.torque_at_throttle_nm(0.25, speed);
        assert_relative_eq!(quarter, 0.25 * engine.full_load_torque_nm(speed), max_relative = 1e-12);
        assert_relative_eq!(engine.throttle_for_torque(quarter, speed), 0.25, max_relative = 1e-12);
    }

    #[test]
    fn best_bsfc_is_that_of_a_modern_port_injected_v6() {
        // A minimum BSFC of about 235–250 g/kWh (Heywood 1988, D34 F10), at full
        // load and middle speed, where SI engine maps put their best island.
        let (speed, torque, bsfc) = engine().best_efficiency_point();
        let grams_per_kwh = bsfc * 3.6e9;
        assert!((235.0..=250.0).contains(&grams_per_kwh), "{grams_per_kwh} g/kWh");
        assert!((1800.0..=3500.0).contains(&rpm_from_radps(speed)), "{} rpm", rpm_from_radps(speed));
        assert!(torque > 0.8 * 339.0, "{torque} N·m");
    }

    #[test]
    fn the_willans_best_point_is_the_whole_scans() {
        for heat_loss in [0.0, 47e3, 150e3] {
            let engine = EngineParams { heat_loss_mep_at_1000_rpm_pa: heat_loss, ..engine() };
            assert_eq!(engine.best_efficiency_point(), engine.best_of_scan(1..=100), "{heat_loss} Pa");
        }
    }

    #[test]
    fn a_measured_map_replaces_the_willans_line() {
        let mut spec =
            VehicleSpec::builtin("pacifica-stock").expect("built-in").expect("valid").engine.expect("an engine");
        spec.fuel_map = Some(crate::config::vehicle::FuelMapTable {
            speed_rpm: vec![1000.0, 3000.0],
            torque_nm: vec![0.0, 300.0],
            fuel_rate_kg_per_s: vec![vec![0.0002, 0.004], vec![0.0006, 0.012]],
        });
        let engine = build::engine(&spec);
        // The cell's centre: the mean of its corners.
        assert_relative_eq!(engine.fuel_rate_kg_per_s(radps_from_rpm(2000.0), 150.0), 0.0042, max_relative = 1e-12);
        assert_eq!(engine.fuel_rate_kg_per_s(radps_from_rpm(2000.0), -200.0), 0.0, "motored: fuel cut");
    }

    #[test]
    fn the_acceptable_torque_band_bounds_the_bsfc_on_either_model() {
        let willans = engine();
        let speed = radps_from_rpm(2500.0);
        let best = willans.best_efficiency_point().2;
        let (low, high) = willans.torque_band_within_bsfc_nm(speed, 1.2 * best).expect("a band");
        assert_relative_eq!(willans.brake_specific_fuel_kg_per_j(speed, low), 1.2 * best, max_relative = 1e-9);
        assert_eq!(high, willans.full_load_torque_nm(speed));
        assert!(willans.brake_specific_fuel_kg_per_j(speed, 0.9 * low) > 1.2 * best);
        // Stricter than the map's best: no band anywhere.
        assert_eq!(willans.torque_band_within_bsfc_nm(speed, 0.99 * best), None);
        // A tabulated map whose BSFC rises again near full load.
        let mut spec =
            VehicleSpec::builtin("pacifica-stock").expect("built-in").expect("valid").engine.expect("an engine");
        spec.fuel_map = Some(crate::config::vehicle::FuelMapTable {
            speed_rpm: vec![1000.0, 3000.0],
            torque_nm: vec![0.0, 150.0, 300.0],
            fuel_rate_kg_per_s: vec![vec![0.0005, 0.0025, 0.008], vec![0.0005, 0.0025, 0.008]],
        });
        let table = build::engine(&spec);
        let bsfc_max = 1.1 * table.brake_specific_fuel_kg_per_j(speed, 150.0);
        let (low, high) = table.torque_band_within_bsfc_nm(speed, bsfc_max).expect("a band");
        assert!(low < 150.0 && high > 150.0 && high < 300.0, "{low} {high}");
        for edge in [low, high] {
            assert_relative_eq!(table.brake_specific_fuel_kg_per_j(speed, edge), bsfc_max, max_relative = 1e-6);
        }
    }

    #[test]
    fn the_spin_accelerates_with_the_torque_surplus() {
        let engine = engine();
        assert_relative_eq!(engine.speed_rate_radps2(100.0, 30.0), 70.0 / 0.2, max_relative = 1e-12);
        let state = EngineState { speed_radps: 80.0 };
        assert!(engine.fuel_rate_kg_per_s(state.speed_radps, 50.0) > 0.0);
    }
}
