//! Every Spec→Params builder, in one place: the spec's sections go in,
//! validated component parameters come out (the per-section builders are
//! in `components`; this module assembles them). A spec has been
//! validated when it was loaded, so the builders only assemble, except for
//! the names of coefficient sets, which only the tire module knows.

mod components;

pub use components::*;

use crate::brakes::distribution::BrakingGeometry;
use crate::brakes::BrakeParams;
use crate::chassis::ChassisParams;
use crate::config::vehicle::{DrivelineLayout, HybridMode, HybridSpec, RegenStrategy, VehicleSpec};
use crate::control::abs::Abs;
use crate::control::driver::SpeedTracker;
use crate::control::hybrid::{HybridController, OperatingMode};
use crate::control::pps::{PpsController, PpsStrategy as PpsRule};
use crate::control::regen::{RegenController, RegenMode};
use crate::cycle::RoadLoad;
use crate::electric::{BusParams, PeakingSource};
use crate::error::{Error, Result};
use crate::tire::{lateral_set, longitudinal_set, CombinedSlip, PeakTargets, TireParams};

use super::{DrivenWheels, EngineDrive, HybridControls, MotorDrive, Powertrain};

/// The quasi-static road load of this vehicle.
pub fn road_load(spec: &VehicleSpec) -> RoadLoad {
    RoadLoad {
        mass_kg: spec.chassis.mass_kg,
        rotating_mass_factor: spec.chassis.rotating_mass_factor,
        drag_area_m2: spec.aero.drag_coefficient * spec.aero.frontal_area_m2,
        air_density_kgpm3: spec.aero.air_density_kgpm3,
        rolling_resistance_coefficient: spec.tires.rolling_resistance_coefficient,
    }
}

/// From a validated spec. The load-transfer lag (0.05 s) and the
/// rolling-resistance fade speed (0.05 m/s) are phevsim's choices,
/// documented in docs/DECISIONS.md.
pub fn chassis(spec: &VehicleSpec) -> ChassisParams {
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
        roll_damping_front_nms_per_rad: chassis.front_suspension.roll_damping_nms_per_rad(chassis.track_width_front_m),
        roll_damping_rear_nms_per_rad: chassis.rear_suspension.roll_damping_nms_per_rad(chassis.track_width_rear_m),
        wheel_inertia_kgm2: spec.tires.wheel_inertia_kgm2,
        rolling_radius_m: spec.tires.rolling_radius_m,
        drag_area_m2: spec.aero.drag_coefficient * spec.aero.frontal_area_m2,
        air_density_kgpm3: spec.aero.air_density_kgpm3,
        load_transfer_time_constant_s: 0.05,
        rolling_resistance_fade_speed_mps: 0.05,
    }
}

/// The tire model of this spec.
pub fn tire(vehicle: &VehicleSpec) -> Result<TireParams> {
    let spec = &vehicle.tires;
    let longitudinal = longitudinal_set(&spec.longitudinal_coefficients).ok_or_else(|| {
        Error::invalid("tires.longitudinal_coefficients", &spec.longitudinal_coefficients, "unknown coefficient set")
    })?;
    let lateral = lateral_set(&spec.lateral_coefficients).ok_or_else(|| {
        Error::invalid("tires.lateral_coefficients", &spec.lateral_coefficients, "unknown coefficient set")
    })?;
    Ok(TireParams {
        longitudinal,
        lateral,
        longitudinal_relaxation_length_m: spec.longitudinal_relaxation_length_m,
        lateral_relaxation_length_m: spec.lateral_relaxation_length_m,
        low_speed_damping_ratio: spec.low_speed_damping_ratio,
        low_speed_damping_speed_mps: spec.low_speed_damping_speed_mps,
        rolling_resistance_coefficient: spec.rolling_resistance_coefficient,
        combined_slip: match spec.combined_slip.as_str() {
            "friction-ellipse" => CombinedSlip::FrictionEllipse,
            "normalised-slip" => CombinedSlip::NormalisedSlip,
            other => return Err(Error::invalid("tires.combined_slip", other, "unknown combined-slip method")),
        },
        road_friction_scale: spec.road_friction_scale,
        peak_targets: PeakTargets::of(&longitudinal, &lateral),
    })
}

pub fn brakes(spec: &VehicleSpec) -> BrakeParams {
    brake_params(&spec.brakes)
}

pub fn abs(spec: &VehicleSpec) -> Abs {
    abs_params(&spec.brakes.abs)
}

pub fn driver(spec: &VehicleSpec) -> SpeedTracker {
    speed_tracker(&spec.control.driver)
}

/// The engine, converter, gearbox and shift logic, on the wheels the
/// layout gives the engine; `None` without an engine.
pub fn engine_drive(spec: &VehicleSpec) -> Option<EngineDrive> {
    let (Some(engine_spec), Some(converter), Some(gearbox)) =
        (&spec.engine, &spec.torque_converter, &spec.transmission)
    else {
        return None;
    };
    Some(EngineDrive {
        engine: engine(engine_spec),
        converter: torque_converter(converter),
        transmission: transmission(gearbox),
        schedule: shift_schedule(&gearbox.shift_schedule, gearbox.shift_time_s),
        rolling_radius_m: spec.tires.rolling_radius_m,
        wheels: DrivenWheels::of_engine(spec),
        rolling_radius_reciprocal_per_m: 1.0 / spec.tires.rolling_radius_m,
    })
}

/// The battery, and the ultracapacitor behind its converter where the spec
/// has one; `None` without a battery.
pub fn bus(spec: &VehicleSpec) -> Result<Option<BusParams>> {
    let Some(battery) = &spec.battery else {
        return Ok(None);
    };
    let peaking = match (&spec.ultracapacitor, &spec.dcdc) {
        (Some(ultracapacitor), Some(dcdc)) => Some(PeakingSource {
            converter: components::dcdc(dcdc),
            ultracapacitor: components::ultracapacitor(ultracapacitor),
        }),
        (None, None) => None,
        _ => {
            return Err(Error::invalid(
                "dcdc",
                if spec.dcdc.is_some() { "present" } else { "absent" },
                "an ultracapacitor and a DC/DC converter go together",
            ))
        }
    };
    Ok(Some(BusParams { battery: components::battery(battery), peaking }))
}

/// The rear motor's driveline; regeneration stops below the regen
/// controller's minimum speed, and `[control.regen] strategy = "off"`
/// turns it off.
pub fn motor_drive(spec: &VehicleSpec) -> Option<MotorDrive> {
    let motor = spec.motor.as_ref()?;
    let regen = spec.control.regen.as_ref();
    Some(MotorDrive {
        motor: components::motor(motor),
        wheels: DrivenWheels::REAR,
        rolling_radius_m: spec.tires.rolling_radius_m,
        regeneration_enabled: regen.is_none_or(|regen| regen.strategy != RegenStrategy::Off),
        regeneration_min_speed_mps: regen.map_or(0.0, |regen| regen.min_speed_mps),
        rolling_radius_reciprocal_per_m: 1.0 / spec.tires.rolling_radius_m,
    })
}

/// The powertrain of the spec's layout.
pub fn powertrain(spec: &VehicleSpec) -> Result<Powertrain> {
    // Validation guarantees the sections each layout needs.
    let missing = |section: &str| {
        Error::invalid(
            "driveline.layout",
            format!("\"{}\"", spec.driveline.layout.name()),
            format!("this layout needs [{section}]"),
        )
    };
    let engine = || engine_drive(spec).ok_or_else(|| missing("engine"));
    let electric = || -> Result<(MotorDrive, BusParams)> {
        Ok((motor_drive(spec).ok_or_else(|| missing("motor"))?, bus(spec)?.ok_or_else(|| missing("battery"))?))
    };
    Ok(match spec.driveline.layout {
        DrivelineLayout::Fwd | DrivelineLayout::Rwd | DrivelineLayout::Awd => {
            Powertrain::Conventional { engine: engine()? }
        }
        DrivelineLayout::Electric => {
            let (motor, bus) = electric()?;
            Powertrain::Electric { motor, bus }
        }
        DrivelineLayout::ThroughTheRoad => {
            let (motor, bus) = electric()?;
            let engine = engine()?;
            let hybrid = spec.control.hybrid.as_ref().ok_or_else(|| missing("control.hybrid"))?;
            let controls = hybrid_controls(spec, hybrid, &engine, &bus);
            Powertrain::ThroughTheRoad { engine, motor, bus, controls }
        }
    })
}

/// The regenerative-braking controller: the spec's strategy (hybrid when
/// the spec has none) on the chassis's geometry, with the friction brakes'
/// front share of torque per unit pressure as β.
pub fn regen_controller(spec: &VehicleSpec) -> RegenController {
    let regen = spec.control.regen.as_ref();
    let brakes = brake_params(&spec.brakes);
    let per_pressure = brakes.torque_per_pressure_nm_per_pa;
    let total: f64 = per_pressure.iter().sum();
    RegenController {
        mode: match regen.map(|regen| regen.strategy) {
            Some(RegenStrategy::Off) => RegenMode::Off,
            Some(RegenStrategy::MotorOnly) => RegenMode::MotorOnly,
            Some(RegenStrategy::Hybrid) | None => RegenMode::Hybrid,
        },
        geometry: BrakingGeometry {
            mass_kg: spec.chassis.mass_kg,
            cg_to_front_axle_m: spec.chassis.cg_to_front_axle_m,
            cg_to_rear_axle_m: spec.chassis.cg_to_rear_axle_m,
            cg_height_m: spec.chassis.cg_height_m,
        },
        friction_front_share: (per_pressure[0] + per_pressure[1]) / total,
        design_adhesion: regen.map_or(0.8, |regen| regen.design_adhesion_coefficient),
    }
}

/// The supervisor, the regenerative brake and the engine constants they use.
fn hybrid_controls(spec: &VehicleSpec, hybrid: &HybridSpec, engine: &EngineDrive, bus: &BusParams) -> HybridControls {
    let idle = engine.engine.idle_speed_radps;
    let idle_fuel = engine.engine.fuel_rate_kg_per_s(idle, 0.0);
    HybridControls {
        supervisor: HybridController {
            mode: match hybrid.mode {
                HybridMode::Ev => OperatingMode::Ev,
                HybridMode::Blend => OperatingMode::Blend,
                HybridMode::ChargeSustaining => OperatingMode::ChargeSustaining,
            },
            battery_weight: hybrid.bsfc_battery_weight,
            ultracapacitor_weight: hybrid.bsfc_ultracapacitor_weight,
            shape_exponent: hybrid.bsfc_shape_exponent,
            charge_sustaining_soc: hybrid.charge_sustaining_soc,
            ev_depletion_soc: bus.battery.soc_min,
            charge_sustaining_band: hybrid.charge_sustaining_band,
            charging_power_w: hybrid.charge_sustaining_power_w,
            engine_on_min_speed_mps: hybrid.engine_on_min_speed_mps,
            engine_min_on_s: hybrid.engine_min_dwell_s,
            engine_min_off_s: hybrid.engine_min_dwell_s,
            on_off_hysteresis: hybrid.engine_on_off_hysteresis,
        },
        regen: regen_controller(spec),
        pps: pps_controller(spec, bus),
        best_bsfc_kg_per_j: engine.engine.best_efficiency_point().2,
        engine_start_fuel_kg: idle_fuel * hybrid.engine_start_idle_equivalent_s,
    }
}

/// The PPS controller of the spec's `[control.pps]`, battery first without
/// one. Its recharge current becomes a power at the battery's open-circuit
/// voltage halfway through its SOC window.
pub fn pps_controller(spec: &VehicleSpec, bus: &BusParams) -> PpsController {
    let battery = &bus.battery;
    let volts = battery.open_circuit_voltage_v(0.5 * (battery.soc_min + battery.soc_max));
    let floor = bus.peaking.as_ref().map_or(0.6, |peaking| peaking.ultracapacitor.min_voltage_fraction);
    match &spec.control.pps {
        Some(pps) => PpsController {
            strategy: match pps.strategy {
                crate::config::vehicle::PpsStrategy::RuleTable => PpsRule::RuleTable,
                crate::config::vehicle::PpsStrategy::BatteryFirst => PpsRule::BatteryFirst,
                crate::config::vehicle::PpsStrategy::LowPass => PpsRule::LowPass,
            },
            battery_share: pps.battery_share,
            ultracapacitor_share: pps.ultracapacitor_share,
            full_regeneration_speed_mps: pps.full_regeneration_speed_mps,
            ultracapacitor_soc_min: pps.ultracapacitor_soc_min,
            battery_soc_high: pps.battery_soc_high,
            level_hysteresis: pps.level_hysteresis,
            max_transfer_power_w: pps.max_recharge_current_a * volts,
            transfer_min_speed_mps: pps.ultracapacitor_to_battery_min_speed_mps.unwrap_or(f64::INFINITY),
            low_pass_time_constant_s: pps.low_pass_time_constant_s.unwrap_or(f64::INFINITY),
        },
        None => PpsController {
            strategy: PpsRule::BatteryFirst,
            battery_share: 1.0,
            ultracapacitor_share: 0.0,
            full_regeneration_speed_mps: 35.0,
            ultracapacitor_soc_min: floor,
            battery_soc_high: 0.5,
            level_hysteresis: 0.0,
            max_transfer_power_w: 0.0,
            transfer_min_speed_mps: f64::INFINITY,
            low_pass_time_constant_s: f64::INFINITY,
        },
    }
}
