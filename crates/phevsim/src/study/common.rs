//! What the analyses share: the run options, the plant of a spec, the
//! metrics every dynamic run reports, braking and motion figures, and the
//! speed-holding driver of the maneuvers.

use std::path::{Path, PathBuf};

use serde::Serialize;

use crate::chassis::{StateIndex as S, VehicleModel, VehiclePlant, WheelCommand};
use crate::config::scenario::Scenario;
use crate::config::vehicle::VehicleSpec;
use crate::control::speed_hold::SpeedHold;
use crate::error::Result;
#[cfg(feature = "plots")]
use crate::plot;
use crate::plot::{Grid, MapLabels, Panel, Series};
use crate::results::Recorder;
use crate::results::{History, Metrics};
use crate::sim::{ChassisRecord, DynamicOptions, DynamicRun, PowertrainRecord};
use crate::units::GRAVITY_MPS2;
use crate::vehicle::build;
use crate::vehicle::DrivenWheels;

/// Metrics every dynamic run reports ([`common_metrics`]).
pub(super) const DYNAMIC_METRICS: [&str; 7] = [
    "final_speed_mps",
    "max_yaw_rate_degps",
    "max_lateral_acceleration_mps2",
    "max_roll_angle_deg",
    "max_sideslip_deg",
    "min_slip_ratio",
    "solver_steps_count",
];

/// [`DYNAMIC_METRICS`] followed by an analysis's own.
pub(super) fn dynamic_metrics_and(own: &[&str]) -> Vec<String> {
    DYNAMIC_METRICS.iter().chain(own).map(|name| name.to_string()).collect()
}

/// An analysis's metrics, time series and figures.
pub(super) type Outcome = (Metrics, Option<History>, Vec<Figure>);

/// The plant of a scenario's vehicle.
pub(super) fn plant(vehicle: &VehicleSpec, model: VehicleModel) -> Result<VehiclePlant> {
    Ok(VehiclePlant::new(build::chassis(vehicle), build::tire(vehicle)?, model))
}

/// Where a run's stored energy starts: `[initial]`'s SOCs, each source
/// full where it says nothing.
pub(super) fn initial_charge(scenario: &Scenario, bus: &crate::electric::BusParams) -> crate::sim::InitialCharge {
    let full = crate::sim::InitialCharge::full(bus);
    let initial = &scenario.spec.initial;
    crate::sim::InitialCharge {
        battery_soc: initial.battery_soc.unwrap_or(full.battery_soc),
        ultracapacitor_soc: initial.ultracapacitor_soc.unwrap_or(full.ultracapacitor_soc),
    }
}

pub(super) fn options(scenario: &Scenario, vehicle: &VehicleSpec, duration_s: f64) -> DynamicOptions {
    DynamicOptions {
        method: scenario.spec.solver.method(),
        duration_s,
        control_period_s: vehicle.control.control_period_s,
        output_interval_s: scenario.spec.outputs.output_interval_s,
        max_steps: scenario.spec.solver.max_steps(),
        progress: scenario.progress.clone(),
    }
}

pub(super) fn max_abs(values: &[f64]) -> f64 {
    values.iter().fold(0.0, |max, value| max.max(value.abs()))
}

/// The values of [`DYNAMIC_METRICS`].
pub(super) fn common_metrics(run: &DynamicRun) -> Metrics {
    let history = &run.history;
    let speed_x = &history.series(|row| row.speed_x_mps);
    let speed_y = &history.series(|row| row.speed_y_mps);
    let sideslip = speed_x
        .iter()
        .zip(speed_y)
        .filter(|(vx, _)| vx.abs() > 1.0)
        .map(|(vx, vy)| (vy / vx).atan().to_degrees())
        .fold(0.0, |max: f64, value| max.max(value.abs()));
    let min_slip = history.rows().iter().flat_map(ChassisRecord::slip_ratios).fold(f64::INFINITY, f64::min);
    vec![
        ("final_speed_mps".into(), run.final_state[S::SPEED_X]),
        ("max_yaw_rate_degps".into(), max_abs(&history.series(|row| row.yaw_rate_radps)).to_degrees()),
        ("max_lateral_acceleration_mps2".into(), max_abs(&history.series(|row| row.acceleration_y_mps2))),
        ("max_roll_angle_deg".into(), max_abs(&history.series(|row| row.roll_rad)).to_degrees()),
        ("max_sideslip_deg".into(), sideslip),
        ("min_slip_ratio".into(), min_slip),
        ("solver_steps_count".into(), run.statistics.accepted_steps as f64),
    ]
}

/// The front-left and rear-left slip ratios, for braking figures.
pub(super) struct SlipSeries {
    front_left: Vec<f64>,
    rear_left: Vec<f64>,
}

impl SlipSeries {
    pub(super) fn of(history: &Recorder<ChassisRecord>) -> Self {
        SlipSeries {
            front_left: history.series(|row| row.front_left_slip_ratio),
            rear_left: history.series(|row| row.rear_left_slip_ratio),
        }
    }

    /// Their panel against `time`.
    pub(super) fn panel<'a>(&'a self, time: &'a [f64]) -> Panel<'a> {
        Panel {
            y_label: "slip ratio (-)",
            series: vec![
                Series { label: "front left", x: time, y: &self.front_left },
                Series { label: "rear left", x: time, y: &self.rear_left },
            ],
        }
    }
}

pub(super) fn motion_figure(
    scenario: &Scenario,
    out_dir: &Path,
    history: &Recorder<ChassisRecord>,
    title: &str,
) -> Result<Option<Figure>> {
    let time = history.time_s();
    let yaw_degps = history.series(|row| row.yaw_rate_radps.to_degrees());
    let steer_deg = history.series(|row| row.steer_angle_rad.to_degrees());
    let roll_deg = history.series(|row| row.roll_rad.to_degrees());
    let speed = history.series(|row| row.speed_x_mps);
    let (longitudinal, lateral) =
        (history.series(|row| row.acceleration_x_mps2), history.series(|row| row.acceleration_y_mps2));
    write_figure(
        scenario,
        out_dir,
        "motion",
        title,
        FigureKind::TimeSeries(&[
            Panel { y_label: "speed (m/s)", series: vec![Series { label: "forward speed", x: time, y: &speed }] },
            Panel {
                y_label: "angle (deg), rate (deg/s)",
                series: vec![
                    Series { label: "road-wheel steer (deg)", x: time, y: &steer_deg },
                    Series { label: "yaw rate (deg/s)", x: time, y: &yaw_degps },
                    Series { label: "roll (deg)", x: time, y: &roll_deg },
                ],
            },
            Panel {
                y_label: "acceleration (m/s²)",
                series: vec![
                    Series { label: "longitudinal", x: time, y: &longitudinal },
                    Series { label: "lateral", x: time, y: &lateral },
                ],
            },
        ]),
    )
}

/// Wheels driven by the engine, for the speed-holding controller.
/// Road load to feed forward at `speed_mps`, N.
fn road_load_n(plant: &VehiclePlant, speed_mps: f64) -> f64 {
    let chassis = &plant.chassis;
    0.5 * chassis.air_density_kgpm3 * chassis.drag_area_m2 * speed_mps * speed_mps
        + plant.tire.rolling_resistance_coefficient * chassis.mass_kg * GRAVITY_MPS2
}

/// A driver that holds a speed and steers by `steer(time, state, plant)`.
pub(super) fn speed_holding_driver(
    vehicle: &VehicleSpec,
    target_speed_mps: f64,
    mut steer: impl FnMut(f64, &[f64], &VehiclePlant) -> f64,
) -> impl FnMut(f64, &[f64], &mut VehiclePlant) -> WheelCommand {
    let mut hold = SpeedHold::new(target_speed_mps);
    let driven = DrivenWheels::of_engine(vehicle);
    let period = vehicle.control.control_period_s;
    move |time, state, plant| {
        let speed = state[S::SPEED_X];
        let torque = hold.update(
            period,
            speed,
            road_load_n(plant, speed),
            plant.chassis.mass_kg,
            plant.chassis.rolling_radius_m,
        );
        WheelCommand {
            steer_angle_rad: steer(time, state, plant),
            drive_torque_nm: driven.split(torque),
            brake_torque_nm: [0.0; 4],
            driveline_inertia_kgm2: [0.0; 4],
        }
    }
}

/// A figure a run wrote.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Figure {
    /// The thesis's label where the figure reproduces one, else a name.
    pub label: String,
    pub title: String,
    /// The file, relative to the run's output folder.
    pub file: PathBuf,
}

/// What a figure shows.
// Without the `plots` feature nothing reads the data.
#[cfg_attr(not(feature = "plots"), allow(dead_code))]
pub(crate) enum FigureKind<'a> {
    /// Stacked time-series panels.
    TimeSeries(&'a [Panel<'a>]),
    /// Curves on one set of x–y axes.
    Curves { x_label: &'a str, y_label: &'a str, curves: &'a [Series<'a>] },
    /// Contours of z over an x–y grid, with points marked on it.
    Map { labels: MapLabels<'a>, grid: Grid<'a>, levels: &'a [f64], points: &'a [(f64, f64)] },
}

/// Writes one of a run's figures, named after its experiment (plus
/// `-suffix` unless empty), into `out_dir`, and describes it; `None` in a
/// build without the `plots` feature, which draws nothing.
pub(crate) fn write_figure(
    scenario: &Scenario,
    out_dir: &Path,
    suffix: &str,
    title: &str,
    kind: FigureKind<'_>,
) -> Result<Option<Figure>> {
    #[cfg(not(feature = "plots"))]
    {
        let _ = (scenario, out_dir, suffix, title, kind);
        Ok(None)
    }
    #[cfg(feature = "plots")]
    {
        let experiment = &scenario.spec.experiment;
        let label = if suffix.is_empty() { experiment.clone() } else { format!("{experiment}-{suffix}") };
        let file = format!("{label}.svg");
        let path = out_dir.join(&file);
        match kind {
            FigureKind::TimeSeries(panels) => plot::time_series(&path, title, "time (s)", panels)?,
            FigureKind::Curves { x_label, y_label, curves } => plot::xy_curves(&path, title, x_label, y_label, curves)?,
            FigureKind::Map { labels, grid, levels, points } => {
                plot::contour_map(&path, &MapLabels { title, ..labels }, &grid, levels, points)?
            }
        }
        Ok(Some(Figure { label, title: title.to_string(), file: file.into() }))
    }
}

/// A forward run's engine trace (Figs. 4.2, 4.4 and on): gear, engine
/// speed and engine torque against time, as `<experiment>-engine.svg`;
/// none for a vehicle whose engine never ran.
pub(super) fn write_engine_figure(
    scenario: &Scenario,
    out_dir: &Path,
    title: &str,
    powertrain: &Recorder<PowertrainRecord>,
) -> Result<Option<Figure>> {
    if !powertrain.rows().iter().any(|row| row.engine_on_flag > 0.0) {
        return Ok(None);
    }
    let time = powertrain.time_s();
    let gear = powertrain.series(|row| row.gear_index);
    let rpm = powertrain.series(|row| crate::units::rpm_from_radps(row.engine_speed_radps));
    let torque = powertrain.series(|row| row.engine_torque_nm);
    let panels = [
        Panel { y_label: "gear", series: vec![Series { label: "gear engaged", x: time, y: &gear }] },
        Panel { y_label: "engine speed (rpm)", series: vec![Series { label: "engine speed", x: time, y: &rpm }] },
        Panel { y_label: "engine torque (N·m)", series: vec![Series { label: "brake torque", x: time, y: &torque }] },
    ];
    write_figure(scenario, out_dir, "engine", &format!("{title}: engine"), FigureKind::TimeSeries(&panels))
}

/// For tests: the PHEV's chassis, motor and bus with the engine side taken
/// out, a battery-electric Pacifica.
#[cfg(test)]
pub(super) fn electric_pacifica() -> VehicleSpec {
    let mut spec = VehicleSpec::builtin("pacifica-phev").expect("built-in").expect("valid");
    spec.driveline.layout = crate::config::vehicle::DrivelineLayout::Electric;
    (spec.engine, spec.torque_converter, spec.transmission, spec.control.hybrid) = (None, None, None, None);
    spec.validate().expect("an electric vehicle");
    spec
}
