//! One builder per spec section: a validated section in, its component's
//! parameters out. The component modules know nothing of the spec.

use crate::brakes::BrakeParams;
use crate::config::vehicle::{
    AbsSpec, BatterySpec, BrakeSpec, DcDcSpec, DriverSpec, EngineSpec, MotorSpec, ShiftScheduleSpec,
    TorqueConverterSpec, TransmissionSpec, UltracapacitorSpec,
};
use crate::control::abs::Abs;
use crate::control::driver::SpeedTracker;
use crate::control::shift_logic::ShiftSchedule;
use crate::electric::battery::CellTables;
use crate::electric::{BatteryParams, DcDcParams, MotorParams, UltracapacitorParams};
use crate::powertrain::engine::FuelModel;
use crate::powertrain::{EngineParams, TorqueConverterParams, TransmissionParams};
use crate::table::{SharedAxis, Table1, Table2};
use crate::units::radps_from_rpm;

/// From a spec that `VehicleSpec` validation has accepted.
pub fn engine(spec: &EngineSpec) -> EngineParams {
    let rated_speed_radps = radps_from_rpm(spec.rated_speed_rpm);
    let fuel = match &spec.fuel_map {
        None => FuelModel::Willans,
        Some(map) => FuelModel::Table(Table2 {
            x: map.speed_rpm.iter().map(|n| radps_from_rpm(*n)).collect(),
            y: map.torque_nm.clone(),
            z: map.fuel_rate_kg_per_s.clone(),
        }),
    };
    let (peak_torque_speed_radps, idle_speed_radps) =
        (radps_from_rpm(spec.peak_torque_speed_rpm), radps_from_rpm(spec.idle_speed_rpm));
    let rated_torque_nm = spec.rated_power_w / rated_speed_radps;
    EngineParams {
        displacement_m3: spec.displacement_m3,
        peak_torque_nm: spec.peak_torque_nm,
        peak_torque_speed_radps,
        rated_torque_nm,
        rated_speed_radps,
        idle_speed_radps,
        redline_radps: radps_from_rpm(spec.redline_rpm),
        idle_torque_nm: spec.idle_full_load_torque_fraction * spec.peak_torque_nm,
        inertia_kgm2: spec.inertia_kgm2,
        indicated_efficiency: spec.indicated_efficiency,
        friction_mep_pa: spec.friction_mep_pa.clone(),
        heat_loss_mep_at_1000_rpm_pa: spec.heat_loss_mep_at_1000_rpm_pa,
        lower_heating_value_j_per_kg: spec.fuel_lower_heating_value_j_per_kg,
        fuel_density_kg_per_m3: spec.fuel_density_kg_per_l * 1000.0,
        fuel,
        accessory_power_w: spec.accessory_power_w,
        rising_span_reciprocal_s_per_rad: 1.0 / (peak_torque_speed_radps - idle_speed_radps),
        falling_span_reciprocal_s_per_rad: 1.0 / (rated_speed_radps - peak_torque_speed_radps),
        end_slope_nm_s_per_rad: -rated_torque_nm / rated_speed_radps,
    }
}

/// From a spec that `VehicleSpec` validation has accepted (five torque-ratio
/// coefficients, a pump-torque table from SR 0 to 1).
pub fn torque_converter(spec: &TorqueConverterSpec) -> TorqueConverterParams {
    TorqueConverterParams::new(
        spec.stall_capacity_factor,
        Table1 { x: spec.pump_torque_speed_ratios.clone(), y: spec.pump_torque_fractions.clone() },
        five(&spec.torque_ratio_coefficients),
        spec.coupling_speed_ratio,
        spec.impeller_inertia_kgm2,
        spec.turbine_inertia_kgm2,
        spec.lockup_min_gear,
    )
}

pub fn transmission(spec: &TransmissionSpec) -> TransmissionParams {
    TransmissionParams {
        gear_ratios: spec.gear_ratios.clone(),
        final_drive_ratio: spec.final_drive_ratio,
        efficiency: spec.efficiency,
        shift_time_s: spec.shift_time_s,
    }
}

pub fn brake_params(spec: &BrakeSpec) -> BrakeParams {
    let per_surface = f64::from(spec.friction_surfaces) * spec.pad_friction_coefficient;
    let front = per_surface * spec.piston_area_front_m2 * spec.pad_radius_front_m;
    let rear = per_surface * spec.piston_area_rear_m2 * spec.pad_radius_rear_m;
    BrakeParams {
        torque_per_pressure_nm_per_pa: [front, front, rear, rear],
        max_pressure_pa: spec.max_pressure_pa,
        pressure_time_constant_s: spec.pressure_time_constant_s,
    }
}

pub fn battery(spec: &BatterySpec) -> BatteryParams {
    // Each table sliced at the pack's temperature, on the spec's one SOC axis.
    let table = |values: &Vec<Vec<f64>>| {
        Table2 { x: spec.tables.temperature_k.clone(), y: spec.tables.soc.clone(), z: values.clone() }
            .at_x(spec.temperature_k)
            .y
    };
    BatteryParams {
        capacity_c: spec.capacity_ah * 3600.0,
        capacity_reciprocal_per_c: 1.0 / (spec.capacity_ah * 3600.0),
        cells_in_series: f64::from(spec.cells_in_series),
        max_power_w: spec.max_power_w,
        max_discharge_current_a: spec.max_discharge_current_a,
        max_charge_current_a: spec.max_charge_current_a,
        coulombic_efficiency: spec.coulombic_efficiency,
        soc_min: spec.soc_min,
        soc_max: spec.soc_max,
        temperature_k: spec.temperature_k,
        cell_tables: CellTables {
            soc: SharedAxis { x: spec.tables.soc.clone() },
            open_circuit_voltage_v: table(&spec.tables.open_circuit_voltage_v),
            discharge_resistance_ohm: table(&spec.tables.discharge_resistance_ohm),
            charge_resistance_ohm: table(&spec.tables.charge_resistance_ohm),
        },
    }
}

pub fn dcdc(spec: &DcDcSpec) -> DcDcParams {
    DcDcParams::new(spec.efficiency, spec.max_power_w)
}

pub fn motor(spec: &MotorSpec) -> MotorParams {
    let losses = &spec.losses;
    MotorParams {
        peak_torque_nm: spec.peak_torque_nm,
        peak_power_w: spec.peak_power_w,
        continuous_power_w: spec.continuous_power_w,
        max_speed_radps: radps_from_rpm(spec.max_speed_rpm),
        gear_ratio: spec.gear_ratio,
        gear_efficiency: spec.gear_efficiency,
        rotor_inertia_kgm2: spec.rotor_inertia_kgm2,
        torque_time_constant_s: spec.torque_time_constant_s,
        copper_loss_at_peak_torque_w: losses.copper_loss_at_peak_torque_w,
        iron_loss_at_max_speed_w: losses.iron_loss_at_max_speed_w,
        friction_loss_at_max_speed_w: losses.friction_loss_at_max_speed_w,
        inverter_constant_loss_w: losses.inverter_constant_loss_w,
        inverter_loss_fraction: losses.inverter_loss_fraction,
        efficiency_map: spec.efficiency_map.as_ref().map(|map| Table2 {
            x: map.speed_rpm.iter().map(|n| radps_from_rpm(*n)).collect(),
            y: map.torque_nm.clone(),
            z: map.efficiency.clone(),
        }),
        peak_torque_reciprocal_per_nm: 1.0 / spec.peak_torque_nm,
        max_speed_reciprocal_s_per_rad: 1.0 / radps_from_rpm(spec.max_speed_rpm),
        base_speed_radps: spec.peak_power_w / spec.peak_torque_nm,
        reduction_reciprocal: 1.0 / (spec.gear_ratio * spec.gear_efficiency),
    }
}

pub fn ultracapacitor(spec: &UltracapacitorSpec) -> UltracapacitorParams {
    UltracapacitorParams {
        capacitance_f: spec.capacitance_f,
        max_voltage_v: spec.max_voltage_v,
        series_resistance_ohm: spec.series_resistance_ohm,
        leakage_resistance_ohm: spec.leakage_resistance_ohm,
        max_power_w: spec.max_power_w,
        min_voltage_fraction: spec.min_voltage_fraction,
        max_voltage_reciprocal_per_v: 1.0 / spec.max_voltage_v,
    }
}

pub fn abs_params(spec: &AbsSpec) -> Abs {
    Abs {
        enabled: spec.enabled,
        release_slip: spec.release_slip,
        reapply_slip: spec.reapply_slip,
        min_speed_mps: spec.min_speed_mps,
    }
}

pub fn speed_tracker(spec: &DriverSpec) -> SpeedTracker {
    SpeedTracker {
        proportional_gain_s_per_m: spec.proportional_gain_s_per_m,
        integral_gain_per_m: spec.integral_gain_per_m,
        derivative_gain_s2_per_m: spec.derivative_gain_s2_per_m,
        aggressiveness: spec.aggressiveness,
        preview_time_s: spec.preview_time_s,
    }
}

pub fn shift_schedule(spec: &ShiftScheduleSpec, min_time_in_gear_s: f64) -> ShiftSchedule {
    ShiftSchedule {
        upshift_light_throttle_mps: spec.upshift_light_throttle_mps.clone(),
        upshift_full_throttle_mps: spec.upshift_full_throttle_mps.clone(),
        downshift_hysteresis_mps: spec.downshift_hysteresis_mps,
        light_throttle_limit_fraction: spec.light_throttle_limit_fraction,
        min_time_in_gear_s,
    }
}

/// The first five coefficients, zero-padded (validation allows no more).
fn five(values: &[f64]) -> [f64; 5] {
    let mut out = [0.0; 5];
    for (slot, value) in out.iter_mut().zip(values) {
        *slot = *value;
    }
    out
}

#[cfg(test)]
mod tests {
    use crate::config::vehicle::VehicleSpec;
    use crate::vehicle::build;

    /// The reciprocals worked out at build are those of the built values,
    /// to the bit, so that a product with one is the `x * (1.0 / p)` it
    /// replaced (docs/PERFORMANCE.md).
    #[test]
    fn the_reciprocals_worked_out_at_build_are_those_of_the_built_values() {
        let spec = VehicleSpec::builtin("pacifica-phev").expect("built-in").expect("valid");
        let motor = build::motor(spec.motor.as_ref().expect("a motor"));
        assert_eq!(motor.peak_torque_reciprocal_per_nm.to_bits(), (1.0 / motor.peak_torque_nm).to_bits());
        assert_eq!(motor.max_speed_reciprocal_s_per_rad.to_bits(), (1.0 / motor.max_speed_radps).to_bits());
        assert_eq!(motor.base_speed_radps().to_bits(), (motor.peak_power_w / motor.peak_torque_nm).to_bits());
        let reduction = 1.0 / (motor.gear_ratio * motor.gear_efficiency);
        assert_eq!(motor.reduction_reciprocal.to_bits(), reduction.to_bits());
        let battery = build::battery(spec.battery.as_ref().expect("a battery"));
        assert_eq!(battery.capacity_reciprocal_per_c.to_bits(), (1.0 / battery.capacity_c).to_bits());
        let ultracapacitor = build::ultracapacitor(spec.ultracapacitor.as_ref().expect("an ultracapacitor"));
        let reciprocal = 1.0 / ultracapacitor.max_voltage_v;
        assert_eq!(ultracapacitor.max_voltage_reciprocal_per_v.to_bits(), reciprocal.to_bits());
        let converter = build::dcdc(spec.dcdc.as_ref().expect("a converter"));
        assert_eq!(converter.efficiency_reciprocal().to_bits(), (1.0 / converter.efficiency).to_bits());
        let drive = build::engine_drive(&spec).expect("an engine");
        let engine = &drive.engine;
        let (idle, peak, rated) = (engine.idle_speed_radps, engine.peak_torque_speed_radps, engine.rated_speed_radps);
        assert_eq!(engine.rising_span_reciprocal_s_per_rad.to_bits(), (1.0 / (peak - idle)).to_bits());
        assert_eq!(engine.falling_span_reciprocal_s_per_rad.to_bits(), (1.0 / (rated - peak)).to_bits());
        assert_eq!(engine.end_slope_nm_s_per_rad.to_bits(), (-engine.rated_torque_nm / rated).to_bits());
        let motor_drive = build::motor_drive(&spec).expect("a motor");
        for radius in [drive.rolling_radius_reciprocal_per_m, motor_drive.rolling_radius_reciprocal_per_m] {
            assert_eq!(radius.to_bits(), (1.0 / spec.tires.rolling_radius_m).to_bits());
        }
    }
}
