//! Unit conversions at the edges of the program, and physical constants.
//!
//! Everything inside phevsim is SI base units. Only this module knows km/h,
//! mph, kWh, L/100 km, US mpg and rpm. Each function name says both units.

/// Acceleration of gravity used throughout, m/s². The thesis does not state
/// its value; 9.81 m/s² is the value customary in its MATLAB models.
pub const GRAVITY_MPS2: f64 = 9.81;

/// Density of isooctane, the thesis's fuel, kg/L (Table A.1).
pub const ISOOCTANE_DENSITY_KG_PER_L: f64 = 0.688;

/// Lower heating value of isooctane, J/kg (Heywood 1988, App. D), used only
/// for a vehicle that has no engine section to name its fuel.
pub const ISOOCTANE_LOWER_HEATING_VALUE_J_PER_KG: f64 = 44.3e6;

/// One international mile, m.
pub const MILE_M: f64 = 1609.344;

/// One US liquid gallon, L.
pub const US_GALLON_L: f64 = 3.785_411_784;

/// Seconds in an hour.
pub const HOUR_S: f64 = 3600.0;

/// Joules in a kilowatt-hour.
pub const KWH_J: f64 = 3.6e6;

/// Watts in one mechanical horsepower (550 ft·lbf/s).
pub const HORSEPOWER_W: f64 = 745.699_871_582_270_2;

/// Newton-metres in one pound-foot.
pub const POUND_FOOT_NM: f64 = 1.355_817_948_331_400_4;

/// km/h to m/s.
pub fn mps_from_kmph(speed_kmph: f64) -> f64 {
    speed_kmph / 3.6
}

/// m/s to km/h.
pub fn kmph_from_mps(speed_mps: f64) -> f64 {
    speed_mps * 3.6
}

/// mph to m/s.
pub fn mps_from_mph(speed_mph: f64) -> f64 {
    speed_mph * MILE_M / HOUR_S
}

/// m/s to mph.
pub fn mph_from_mps(speed_mps: f64) -> f64 {
    speed_mps * HOUR_S / MILE_M
}

/// m to km.
pub fn km_from_m(distance_m: f64) -> f64 {
    distance_m / 1000.0
}

/// J to kWh.
pub fn kwh_from_j(energy_j: f64) -> f64 {
    energy_j / KWH_J
}

/// kWh to J.
pub fn j_from_kwh(energy_kwh: f64) -> f64 {
    energy_kwh * KWH_J
}

/// rad/s to rpm.
pub fn rpm_from_radps(speed_radps: f64) -> f64 {
    speed_radps * (60.0 / (2.0 * std::f64::consts::PI))
}

/// rpm to rad/s.
pub fn radps_from_rpm(speed_rpm: f64) -> f64 {
    speed_rpm * 2.0 * std::f64::consts::PI / 60.0
}

/// Fuel economy, US mpg to L/100 km. The map is its own inverse.
pub fn l_per_100km_from_mpg(economy_mpg: f64) -> f64 {
    100.0 * US_GALLON_L * 1000.0 / (MILE_M * economy_mpg)
}

/// Fuel consumption, L/100 km to US mpg.
pub fn mpg_from_l_per_100km(consumption_l_per_100km: f64) -> f64 {
    100.0 * US_GALLON_L * 1000.0 / (MILE_M * consumption_l_per_100km)
}

/// Fuel consumption in L/100 km from a fuel volume (L) over a distance (m).
pub fn l_per_100km_from_volume(fuel_l: f64, distance_m: f64) -> f64 {
    fuel_l / (distance_m / 100_000.0)
}

/// Isooctane mass (kg) to volume (L).
pub fn fuel_l_from_kg(fuel_kg: f64) -> f64 {
    fuel_kg / ISOOCTANE_DENSITY_KG_PER_L
}

/// Isooctane volume (L) to mass (kg).
pub fn fuel_kg_from_l(fuel_l: f64) -> f64 {
    fuel_l * ISOOCTANE_DENSITY_KG_PER_L
}

/// Brake-specific fuel consumption, kg/J to g/kWh.
pub fn g_per_kwh_from_kg_per_j(bsfc_kg_per_j: f64) -> f64 {
    bsfc_kg_per_j * 1000.0 * KWH_J
}

/// A fuel mass rate, kg/s, to a volume rate, L/h, at a density in kg/L.
pub fn l_per_h_from_kg_per_s(rate_kg_per_s: f64, density_kg_per_l: f64) -> f64 {
    rate_kg_per_s / density_kg_per_l * HOUR_S
}

/// The sine and cosine of a road's angle from its grade (rise over run),
/// θ = atan(grade). A level road, most of any cycle, needs no calls:
/// atan ±0 = ±0, sin ±0 = ±0 and cos 0 = 1 exactly.
pub fn grade_angle_sin_cos(grade_fraction: f64) -> (f64, f64) {
    if grade_fraction == 0.0 {
        (grade_fraction, 1.0)
    } else {
        let angle_rad = grade_fraction.atan();
        (angle_rad.sin(), angle_rad.cos())
    }
}

/// Percent grade (rise over run × 100) to a fraction.
pub fn fraction_from_percent(percent: f64) -> f64 {
    percent / 100.0
}

/// Fraction to percent.
pub fn percent_from_fraction(fraction: f64) -> f64 {
    fraction * 100.0
}

/// The unit a column or key name carries in its suffix, for reports.
/// Returns "1" for dimensionless names (ratios, fractions, counts).
pub fn unit_of_name(name: &str) -> &'static str {
    const SUFFIXES: &[(&str, &str)] = &[
        ("_kwh_per_km", "kWh/km"),
        ("_wh_per_km", "Wh/km"),
        ("_g_per_kwh", "g/kWh"),
        ("_l_per_h", "L/h"),
        ("_kg_per_s", "kg/s"),
        ("_g_per_s", "g/s"),
        ("_deg_per_g", "deg/g"),
        ("_n_per_deg", "N/deg"),
        ("_degps", "deg/s"),
        ("_l_per_100km", "L/100 km"),
        ("_mpg", "mpg"),
        ("_kmph", "km/h"),
        ("_mps2", "m/s²"),
        ("_mps", "m/s"),
        ("_mph", "mph"),
        ("_radps", "rad/s"),
        ("_rpm", "rpm"),
        ("_rad", "rad"),
        ("_deg", "deg"),
        ("_kwh", "kWh"),
        ("_km", "km"),
        ("_kn", "kN"),
        ("_nm", "N·m"),
        ("_ohm", "Ω"),
        ("_kw", "kW"),
        ("_w", "W"),
        ("_j", "J"),
        ("_n", "N"),
        ("_m", "m"),
        ("_s", "s"),
        ("_min", "min"),
        ("_a", "A"),
        ("_v", "V"),
        ("_l", "L"),
        ("_kg", "kg"),
        ("_percent", "%"),
        ("_g", "g"),
    ];
    SUFFIXES.iter().find(|(suffix, _)| name.ends_with(suffix)).map_or("1", |(_, unit)| unit)
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;

    #[test]
    fn a_level_road_skips_the_trigonometry_and_gives_the_same_bits() {
        for grade in [0.0, -0.0, 1e-300, 0.06, -0.3] {
            let angle = f64::atan(grade);
            let (sin, cos) = grade_angle_sin_cos(grade);
            assert_eq!((sin.to_bits(), cos.to_bits()), (angle.sin().to_bits(), angle.cos().to_bits()), "{grade}");
        }
    }

    #[test]
    fn speed_conversions_match_definitions() {
        // 100 km/h = 27.777... m/s by definition of the km and the hour.
        assert_relative_eq!(mps_from_kmph(100.0), 27.777_777_777_777_78, max_relative = 1e-12);
        assert_relative_eq!(kmph_from_mps(mps_from_kmph(91.25)), 91.25, max_relative = 1e-12);
        // 60 mph = 26.8224 m/s exactly (1 mile = 1609.344 m).
        assert_relative_eq!(mps_from_mph(60.0), 26.8224, max_relative = 1e-12);
        assert_relative_eq!(mph_from_mps(26.8224), 60.0, max_relative = 1e-12);
    }

    #[test]
    fn fuel_economy_conversions_match_thesis_tables() {
        // Table 3.5: 22 mpg is 10.7 L/100 km; Table 3.6: 17 mpg is 13.8 L/100 km.
        assert!((l_per_100km_from_mpg(22.0) - 10.69).abs() < 0.01);
        assert!((l_per_100km_from_mpg(17.0) - 13.84).abs() < 0.01);
        assert_relative_eq!(mpg_from_l_per_100km(l_per_100km_from_mpg(20.6)), 20.6, max_relative = 1e-12);
        assert_relative_eq!(l_per_100km_from_volume(5.0, 50_000.0), 10.0, max_relative = 1e-12);
    }

    #[test]
    fn specific_fuel_and_fuel_rate_conversions() {
        // 250 g/kWh = 0.25 kg / 3.6e6 J.
        assert_relative_eq!(g_per_kwh_from_kg_per_j(0.25 / 3.6e6), 250.0, max_relative = 1e-12);
        // 0.688 kg/h of isooctane is 1 L/h.
        assert_relative_eq!(l_per_h_from_kg_per_s(0.688 / 3600.0, 0.688), 1.0, max_relative = 1e-12);
        assert_eq!(unit_of_name("best_bsfc_g_per_kwh"), "g/kWh");
        assert_eq!(unit_of_name("idle_fuel_rate_l_per_h"), "L/h");
    }

    #[test]
    fn energy_speed_and_fuel_conversions() {
        assert_relative_eq!(kwh_from_j(3.6e6), 1.0);
        assert_relative_eq!(j_from_kwh(kwh_from_j(1234.5)), 1234.5, max_relative = 1e-12);
        assert_relative_eq!(rpm_from_radps(std::f64::consts::PI * 2.0), 60.0, max_relative = 1e-12);
        assert_relative_eq!(radps_from_rpm(rpm_from_radps(400.0)), 400.0, max_relative = 1e-12);
        // Table A.1: 0.688 kg/L isooctane.
        assert_relative_eq!(fuel_l_from_kg(0.688), 1.0, max_relative = 1e-12);
        assert_relative_eq!(fuel_kg_from_l(2.0), 1.376, max_relative = 1e-12);
        assert_relative_eq!(fraction_from_percent(6.0), 0.06);
        assert_relative_eq!(percent_from_fraction(0.06), 6.0);
        assert_relative_eq!(km_from_m(1500.0), 1.5);
        // 250 hp is 186.4 kW; 250 lb-ft is 339 N·m (docs/DECISIONS.md D34 F1).
        assert!((250.0 * HORSEPOWER_W - 186_425.0).abs() < 1.0);
        assert!((250.0 * POUND_FOOT_NM - 338.95).abs() < 0.01);
    }

    #[test]
    fn unit_suffixes_are_read_longest_first() {
        assert_eq!(unit_of_name("propulsion_energy_kwh_per_km"), "kWh/km");
        assert_eq!(unit_of_name("max_speed_kmph"), "km/h");
        assert_eq!(unit_of_name("acceleration_mps2"), "m/s²");
        assert_eq!(unit_of_name("speed_mps"), "m/s");
        assert_eq!(unit_of_name("duration_s"), "s");
        assert_eq!(unit_of_name("braking_to_propulsion_ratio"), "1");
        // Regression: a fuel rate in g/s read as seconds.
        assert_eq!(unit_of_name("max_fuel_rate_g_per_s"), "g/s");
        assert_eq!(unit_of_name("fuel_rate_kg_per_s"), "kg/s");
    }
}
