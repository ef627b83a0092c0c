//! Every Spec→Params builder, in one place: the spec's sections go in,
//! validated component parameters come out. A spec has been validated
//! when it was loaded, so the builders only assemble.

use crate::brakes::BrakeParams;
use crate::config::vehicle::{DrivelineLayout, HybridMode, RegenStrategy, VehicleSpec};
use crate::control::abs::Abs;
use crate::control::driver::SpeedTracker;
use crate::control::shift_logic::ShiftSchedule;
use crate::electric::{BatteryParams, BusParams, DcDcParams, MotorParams, PeakingSource, UltracapacitorParams};
use crate::error::{Error, Result};
use crate::powertrain::{EngineParams, TorqueConverterParams, TransmissionParams};

use super::{DrivenWheels, EngineDrive, MotorDrive, Powertrain};

pub fn brakes(spec: &VehicleSpec) -> BrakeParams {
    BrakeParams::from_spec(&spec.brakes)
}

pub fn abs(spec: &VehicleSpec) -> Abs {
    Abs::from_spec(&spec.brakes.abs)
}

pub fn driver(spec: &VehicleSpec) -> SpeedTracker {
    SpeedTracker::from_spec(&spec.control.driver)
}

/// The engine, converter, gearbox and shift logic, on the wheels the
/// layout gives the engine.
pub fn engine_drive(spec: &VehicleSpec) -> EngineDrive {
    EngineDrive {
        engine: EngineParams::from_spec(&spec.engine),
        converter: TorqueConverterParams::from_spec(&spec.torque_converter),
        transmission: TransmissionParams::from_spec(&spec.transmission),
        schedule: ShiftSchedule::from_spec(&spec.transmission.shift_schedule, spec.transmission.shift_time_s),
        rolling_radius_m: spec.tires.rolling_radius_m,
        wheels: DrivenWheels::of_engine(spec),
    }
}

/// The battery, and the ultracapacitor behind its converter where the spec
/// has one; `None` without a battery.
pub fn bus(spec: &VehicleSpec) -> Result<Option<BusParams>> {
    let Some(battery) = &spec.battery else {
        return Ok(None);
    };
    let peaking = match (&spec.ultracapacitor, &spec.dcdc) {
        (Some(ultracapacitor), Some(dcdc)) => Some(PeakingSource {
            converter: DcDcParams::from_spec(dcdc),
            ultracapacitor: UltracapacitorParams::from_spec(ultracapacitor),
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
    Ok(Some(BusParams { battery: BatteryParams::from_spec(battery), peaking }))
}

/// The rear motor's driveline; regeneration stops below the regen
/// controller's minimum speed, and `[control.regen] strategy = "off"`
/// turns it off.
pub fn motor_drive(spec: &VehicleSpec) -> Option<MotorDrive> {
    let motor = spec.motor.as_ref()?;
    let regen = spec.control.regen.as_ref();
    Some(MotorDrive {
        motor: MotorParams::from_spec(motor),
        wheels: DrivenWheels::REAR,
        rolling_radius_m: spec.tires.rolling_radius_m,
        regeneration_enabled: regen.is_none_or(|regen| regen.strategy != RegenStrategy::Off),
        regeneration_min_speed_mps: regen.map_or(0.0, |regen| regen.min_speed_mps),
    })
}

/// The powertrain of the spec's layout.
pub fn powertrain(spec: &VehicleSpec) -> Result<Powertrain> {
    let engine = engine_drive(spec);
    if spec.driveline.layout != DrivelineLayout::ThroughTheRoad {
        return Ok(Powertrain::Conventional { engine });
    }
    // Validation guarantees these for a through-the-road spec.
    let missing = |section: &str| {
        Error::invalid(
            "driveline.layout",
            "\"through-the-road\"",
            format!("a through-the-road hybrid needs [{section}]"),
        )
    };
    let motor = motor_drive(spec).ok_or_else(|| missing("motor"))?;
    let bus = bus(spec)?.ok_or_else(|| missing("battery"))?;
    let mode = spec.control.hybrid.as_ref().map_or(HybridMode::Ev, |hybrid| hybrid.mode);
    Ok(Powertrain::ThroughTheRoad { engine, motor, bus, mode })
}
