//! Cycle statistics: the rows of the thesis's Tables 4.1, 4.3, 4.5, 4.7, 4.9.
//!
//! Over each interval [t_i, t_i+1] the speed is taken at the midpoint,
//! v̄ = (v_i + v_i+1)/2, and the acceleration as a = (v_i+1 − v_i)/Δt. The
//! road-load force at the wheels is
//!
//!   F = f_m·m·a + ½·ρ·C_d·A·v̄² + C_rr·m·g·cos θ·[v̄ > 0] + m·g·sin θ,
//!
//! with θ = atan(grade) and f_m the rotating-mass factor. The power F·v̄ is
//! propulsion where positive and braking where negative; each is integrated
//! over the cycle. Distance is the trapezoidal integral of speed.

use serde::Serialize;

use super::DriveCycle;
use crate::units;

/// The vehicle's quasi-static road load, as its spec gives it.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RoadLoad {
    pub mass_kg: f64,
    /// Effective mass over static mass, for rotating inertia (≥ 1).
    pub rotating_mass_factor: f64,
    /// Drag coefficient times frontal area, m².
    pub drag_area_m2: f64,
    pub air_density_kgpm3: f64,
    pub rolling_resistance_coefficient: f64,
}

impl RoadLoad {
    /// Tractive force at the wheels, N, positive driving the vehicle forward.
    pub fn wheel_force_n(&self, speed_mps: f64, acceleration_mps2: f64, grade_fraction: f64) -> f64 {
        let (sin, cos) = units::grade_angle_sin_cos(grade_fraction);
        let weight_n = self.mass_kg * units::GRAVITY_MPS2;
        let inertia_n = self.rotating_mass_factor * self.mass_kg * acceleration_mps2;
        let aero_n = 0.5 * self.air_density_kgpm3 * self.drag_area_m2 * speed_mps * speed_mps;
        let rolling_n = if speed_mps > 0.0 { self.rolling_resistance_coefficient * weight_n * cos } else { 0.0 };
        inertia_n + aero_n + rolling_n + weight_n * sin
    }
}

/// Statistics of one cycle for one road load, in SI units.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CycleStatistics {
    pub duration_s: f64,
    pub max_speed_mps: f64,
    /// Distance over duration.
    pub mean_speed_mps: f64,
    /// Arithmetic mean of all samples, the thesis's convention.
    pub sample_mean_speed_mps: f64,
    pub distance_m: f64,
    pub max_acceleration_mps2: f64,
    pub max_deceleration_mps2: f64,
    pub propulsion_energy_j: f64,
    pub braking_energy_j: f64,
    pub peak_propulsion_power_w: f64,
    pub peak_braking_power_w: f64,
}

/// One interval [t_i, t_i+1] of a cycle under a road load.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Interval {
    pub start_time_s: f64,
    pub step_s: f64,
    /// Speed at the start of the interval, m/s.
    pub start_speed_mps: f64,
    /// Midpoint speed (v_i + v_i+1)/2, m/s.
    pub mean_speed_mps: f64,
    pub acceleration_mps2: f64,
    pub mean_grade_fraction: f64,
    /// Road-load power at the wheels F·v̄, W: positive propelling.
    pub wheel_power_w: f64,
}

/// The intervals of `cycle` under `road_load`, in time order.
pub fn intervals<'a>(cycle: &'a DriveCycle, road_load: &'a RoadLoad) -> impl Iterator<Item = Interval> + 'a {
    // Each sample beside the next, so that no index is checked.
    let pairs = |values: &'a [f64]| values.iter().zip(values.iter().skip(1)).map(|(&start, &end)| (start, end));
    let samples = pairs(cycle.time_s()).zip(pairs(cycle.speed_mps())).zip(pairs(cycle.grade_fraction()));
    samples.map(move |((time, speed), grade)| {
        let step_s = time.1 - time.0;
        let mean_speed_mps = 0.5 * (speed.0 + speed.1);
        let acceleration_mps2 = (speed.1 - speed.0) / step_s;
        let mean_grade_fraction = 0.5 * (grade.0 + grade.1);
        Interval {
            start_time_s: time.0,
            step_s,
            start_speed_mps: speed.0,
            mean_speed_mps,
            acceleration_mps2,
            mean_grade_fraction,
            wheel_power_w: road_load.wheel_force_n(mean_speed_mps, acceleration_mps2, mean_grade_fraction)
                * mean_speed_mps,
        }
    })
}

/// Computes the statistics of `cycle` under `road_load`.
pub fn statistics(cycle: &DriveCycle, road_load: &RoadLoad) -> CycleStatistics {
    let mut distance_m = 0.0;
    let mut propulsion_energy_j = 0.0;
    let mut braking_energy_j = 0.0;
    let mut peak_propulsion_power_w: f64 = 0.0;
    let mut peak_braking_power_w: f64 = 0.0;
    let mut max_acceleration_mps2: f64 = 0.0;
    let mut max_deceleration_mps2: f64 = 0.0;
    for interval in intervals(cycle, road_load) {
        distance_m += interval.mean_speed_mps * interval.step_s;
        max_acceleration_mps2 = max_acceleration_mps2.max(interval.acceleration_mps2);
        max_deceleration_mps2 = max_deceleration_mps2.max(-interval.acceleration_mps2);
        let power_w = interval.wheel_power_w;
        if power_w > 0.0 {
            propulsion_energy_j += power_w * interval.step_s;
            peak_propulsion_power_w = peak_propulsion_power_w.max(power_w);
        } else {
            braking_energy_j -= power_w * interval.step_s;
            peak_braking_power_w = peak_braking_power_w.max(-power_w);
        }
    }
    let speed = cycle.speed_mps();
    let duration_s = cycle.duration_s();
    CycleStatistics {
        duration_s,
        max_speed_mps: speed.iter().copied().fold(0.0, f64::max),
        mean_speed_mps: distance_m / duration_s,
        sample_mean_speed_mps: speed.iter().sum::<f64>() / speed.len() as f64,
        distance_m,
        max_acceleration_mps2,
        max_deceleration_mps2,
        propulsion_energy_j,
        braking_energy_j,
        peak_propulsion_power_w,
        peak_braking_power_w,
    }
}

/// How the mean speed is taken.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum MeanSpeedConvention {
    /// Distance over duration.
    DistanceOverTime,
    /// Mean of all T+1 samples, as the thesis's tables do.
    SampleMean,
}

/// How a report presents the statistics.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ReportConvention {
    /// Distance over time, full precision.
    Standard,
    /// The thesis's tables: sample-mean speed, and every value truncated
    /// (not rounded) to the decimals its table prints.
    Thesis,
}

impl ReportConvention {
    fn mean_speed(self) -> MeanSpeedConvention {
        match self {
            ReportConvention::Standard => MeanSpeedConvention::DistanceOverTime,
            ReportConvention::Thesis => MeanSpeedConvention::SampleMean,
        }
    }

    /// Applies the convention's rounding for a value the thesis prints with
    /// `decimals` digits.
    fn present(self, value: f64, decimals: i32) -> f64 {
        match self {
            ReportConvention::Standard => value,
            ReportConvention::Thesis => {
                let scale = 10f64.powi(decimals);
                // The small nudge keeps e.g. 11.99 from truncating to 11.98
                // when binary floating point stores it as 11.98999….
                (value * scale + 1e-9).trunc() / scale
            }
        }
    }
}

/// The Table 4.x rows, in the units the thesis prints, with unit-suffixed
/// names (the JSON keys).
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct CycleReport {
    pub duration_s: f64,
    pub duration_min: f64,
    pub max_speed_kmph: f64,
    pub mean_speed_kmph: f64,
    pub distance_km: f64,
    pub propulsion_energy_kwh: f64,
    pub propulsion_energy_kwh_per_km: f64,
    pub braking_energy_kwh: f64,
    pub braking_energy_kwh_per_km: f64,
    pub braking_to_propulsion_ratio: f64,
    pub peak_propulsion_power_kw: f64,
    pub peak_braking_power_kw: f64,
    pub max_acceleration_mps2: f64,
    pub max_deceleration_mps2: f64,
}

impl CycleReport {
    /// The report's keys, in table order.
    pub const KEYS: [&'static str; 14] = [
        "duration_s",
        "duration_min",
        "max_speed_kmph",
        "mean_speed_kmph",
        "distance_km",
        "propulsion_energy_kwh",
        "propulsion_energy_kwh_per_km",
        "braking_energy_kwh",
        "braking_energy_kwh_per_km",
        "braking_to_propulsion_ratio",
        "peak_propulsion_power_kw",
        "peak_braking_power_kw",
        "max_acceleration_mps2",
        "max_deceleration_mps2",
    ];

    /// Builds the report rows under a convention.
    pub fn new(statistics: &CycleStatistics, convention: ReportConvention) -> Self {
        let mean_speed_mps = match convention.mean_speed() {
            MeanSpeedConvention::DistanceOverTime => statistics.mean_speed_mps,
            MeanSpeedConvention::SampleMean => statistics.sample_mean_speed_mps,
        };
        let distance_km = units::km_from_m(statistics.distance_m);
        let propulsion_kwh = units::kwh_from_j(statistics.propulsion_energy_j);
        let braking_kwh = units::kwh_from_j(statistics.braking_energy_j);
        let present = |value: f64, decimals: i32| convention.present(value, decimals);
        CycleReport {
            duration_s: statistics.duration_s,
            duration_min: present(statistics.duration_s / 60.0, 2),
            max_speed_kmph: present(units::kmph_from_mps(statistics.max_speed_mps), 2),
            mean_speed_kmph: present(units::kmph_from_mps(mean_speed_mps), 2),
            distance_km: present(distance_km, 2),
            propulsion_energy_kwh: present(propulsion_kwh, 4),
            propulsion_energy_kwh_per_km: present(propulsion_kwh / distance_km, 4),
            braking_energy_kwh: present(braking_kwh, 4),
            braking_energy_kwh_per_km: present(braking_kwh / distance_km, 4),
            braking_to_propulsion_ratio: present(braking_kwh / propulsion_kwh, 4),
            peak_propulsion_power_kw: present(statistics.peak_propulsion_power_w / 1000.0, 2),
            peak_braking_power_kw: present(statistics.peak_braking_power_w / 1000.0, 2),
            max_acceleration_mps2: present(statistics.max_acceleration_mps2, 2),
            max_deceleration_mps2: present(statistics.max_deceleration_mps2, 2),
        }
    }

    /// The rows as (key, label, value) in table order.
    pub fn rows(&self) -> Vec<(&'static str, &'static str, f64)> {
        const LABELS: [&str; 14] = [
            "Total time (s)",
            "Total time (min)",
            "Max. speed (km/h)",
            "Average speed (km/h)",
            "Distance travelled (km)",
            "Propulsion energy per cycle (kWh)",
            "Propulsion energy per km (kWh/km)",
            "Braking energy per cycle (kWh)",
            "Braking energy per km (kWh/km)",
            "Ratio of braking to propulsion energy",
            "Peak propulsion power (kW)",
            "Peak braking power (kW)",
            "Max. acceleration (m/s²)",
            "Max. deceleration (m/s²)",
        ];
        let values = [
            self.duration_s,
            self.duration_min,
            self.max_speed_kmph,
            self.mean_speed_kmph,
            self.distance_km,
            self.propulsion_energy_kwh,
            self.propulsion_energy_kwh_per_km,
            self.braking_energy_kwh,
            self.braking_energy_kwh_per_km,
            self.braking_to_propulsion_ratio,
            self.peak_propulsion_power_kw,
            self.peak_braking_power_kw,
            self.max_acceleration_mps2,
            self.max_deceleration_mps2,
        ];
        Self::KEYS.iter().zip(LABELS).zip(values).map(|((key, label), value)| (*key, label, value)).collect()
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;

    fn load(mass_kg: f64) -> RoadLoad {
        RoadLoad {
            mass_kg,
            rotating_mass_factor: 1.0,
            drag_area_m2: 0.0,
            air_density_kgpm3: 1.2,
            rolling_resistance_coefficient: 0.0,
        }
    }

    /// 0 → 10 m/s in 10 s, hold 10 s, 10 → 0 m/s in 10 s.
    fn trapezoid() -> DriveCycle {
        DriveCycle::new("trap", vec![0.0, 10.0, 20.0, 30.0], vec![0.0, 10.0, 10.0, 0.0], None).unwrap()
    }

    #[test]
    fn kinetic_energy_only_by_hand() {
        // With no drag and no rolling resistance, propulsion and braking
        // energy are each ½·m·v² = ½·1000·10² = 50 kJ.
        let stats = statistics(&trapezoid(), &load(1000.0));
        assert_relative_eq!(stats.propulsion_energy_j, 50_000.0, max_relative = 1e-12);
        assert_relative_eq!(stats.braking_energy_j, 50_000.0, max_relative = 1e-12);
        // Distance = 50 + 100 + 50 m; mean = 200/30 m/s; samples mean = 5 m/s.
        assert_relative_eq!(stats.distance_m, 200.0);
        assert_relative_eq!(stats.mean_speed_mps, 200.0 / 30.0);
        assert_relative_eq!(stats.sample_mean_speed_mps, 5.0);
        assert_relative_eq!(stats.max_acceleration_mps2, 1.0);
        assert_relative_eq!(stats.max_deceleration_mps2, 1.0);
        // One 10 s interval at a mean speed of 5 m/s: P = m·a·v̄ = 5 kW.
        assert_relative_eq!(stats.peak_propulsion_power_w, 1000.0 * 1.0 * 5.0);
    }

    #[test]
    fn drag_and_rolling_resistance_by_hand() {
        let road = RoadLoad {
            mass_kg: 1000.0,
            rotating_mass_factor: 1.0,
            drag_area_m2: 1.0,
            air_density_kgpm3: 1.2,
            rolling_resistance_coefficient: 0.01,
        };
        let cruise = DriveCycle::new("c", vec![0.0, 100.0], vec![20.0, 20.0], None).unwrap();
        let stats = statistics(&cruise, &road);
        // F = ½·1.2·1·400 + 0.01·1000·9.81 = 240 + 98.1 N over 2000 m.
        assert_relative_eq!(stats.propulsion_energy_j, 338.1 * 2000.0, max_relative = 1e-12);
        assert_eq!(stats.braking_energy_j, 0.0);
        // 5 % uphill adds m·g·sin(atan 0.05) and scales rolling by cos.
        let hill = DriveCycle::new("h", vec![0.0, 100.0], vec![20.0, 20.0], Some(vec![0.05, 0.05])).unwrap();
        let angle = 0.05f64.atan();
        let expected = (240.0 + 98.1 * angle.cos() + 9810.0 * angle.sin()) * 2000.0;
        assert_relative_eq!(statistics(&hill, &road).propulsion_energy_j, expected, max_relative = 1e-12);
    }

    #[test]
    fn thesis_convention_truncates_and_uses_sample_mean() {
        let stats = statistics(&trapezoid(), &load(1000.0));
        let standard = CycleReport::new(&stats, ReportConvention::Standard);
        let thesis = CycleReport::new(&stats, ReportConvention::Thesis);
        assert_relative_eq!(standard.mean_speed_kmph, 200.0 / 30.0 * 3.6);
        assert_relative_eq!(thesis.mean_speed_kmph, 18.0);
        // 30 s = 0.5 min; 0.2 km. 50 kJ = 0.013888… kWh truncates to 0.0138.
        assert_relative_eq!(thesis.duration_min, 0.5);
        assert_relative_eq!(thesis.propulsion_energy_kwh, 0.0138);
        assert_relative_eq!(standard.propulsion_energy_kwh, 50_000.0 / 3.6e6);
        assert_relative_eq!(thesis.braking_to_propulsion_ratio, 1.0);
        assert_eq!(thesis.rows().len(), 14);
    }
}
