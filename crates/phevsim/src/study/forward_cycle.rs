//! A drive cycle driven forward (thesis chapter 4, Tables 4.2–4.10): the
//! reactive PID driver (control::driver) chases the cycle's speed through
//! the conventional driveline (sim::ConventionalDriveline), the brakes and
//! the ABS (sim::BrakeSystem), on the vehicle plant. Reported: the
//! largest and mean |v − v_cycle| (the thesis's "velocity variation") and
//! the fuel.

use std::path::Path;

use super::dynamics::{common_metrics, driven_share, options, plant, Outcome};
use super::{column, write_figure, FigureKind};
use crate::chassis::{StateIndex as S, VehicleModel, WheelCommand};
use crate::config::scenario::Scenario;
use crate::config::vehicle::VehicleSpec;
use crate::control::driver::{SpeedTracker, TrackerState};
use crate::plot::{Panel, Series};
use crate::sim::{run_dynamic, BrakeSystem, ConventionalDriveline};
use crate::units;

pub(super) fn run(
    scenario: &Scenario,
    vehicle: &VehicleSpec,
    model: VehicleModel,
    out_dir: &Path,
) -> crate::error::Result<Outcome> {
    let drive_cycle = scenario.cycle()?;
    let mut plant = plant(vehicle, model)?;
    let initial = plant.initial_state(drive_cycle.speed_mps()[0]);
    let share = driven_share(vehicle);
    let total_share: f64 = share.iter().sum();
    let period = vehicle.control.control_period_s;
    let driver = SpeedTracker::from_spec(&vehicle.control.driver);
    let mut tracker = TrackerState::default();
    let mut driveline = ConventionalDriveline::new(vehicle);
    let mut brakes = BrakeSystem::new(vehicle);
    let duration = drive_cycle.duration_s();
    let run = run_dynamic(&mut plant, initial, &options(scenario, vehicle, duration), |time, state, _| {
        let speed = state[S::SPEED_X];
        let (target, _) = drive_cycle.sample_at(time + driver.preview_time_s);
        let (pedal, next) = driver.tick(tracker, period, target, speed);
        tracker = next;
        let wheel_radps: f64 =
            (0..4).map(|wheel| share[wheel] * state[S::WHEEL_SPEED + wheel]).sum::<f64>() / total_share;
        let drive = driveline.tick(period, pedal.max(0.0), wheel_radps, speed);
        let slip = [0, 1, 2, 3].map(|wheel| state[S::SLIP_RATIO + wheel]);
        WheelCommand {
            steer_angle_rad: 0.0,
            drive_torque_nm: share.map(|fraction| fraction / total_share * drive.wheel_torque_nm),
            brake_torque_nm: brakes.tick(period, (-pedal).max(0.0), &slip, speed),
            driveline_inertia_kgm2: share.map(|fraction| fraction / total_share * drive.reflected_inertia_kgm2),
        }
    })?;
    let history = &run.history;
    let (time, speed, position) =
        (column(history, "time_s"), column(history, "speed_x_mps"), column(history, "position_x_m"));
    let target: Vec<f64> = time.iter().map(|t| drive_cycle.sample_at(*t).0).collect();
    let errors: Vec<f64> = speed.iter().zip(&target).map(|(v, goal)| (v - goal).abs()).collect();
    let distance = position.last().copied().unwrap_or(0.0) - position.first().copied().unwrap_or(0.0);
    let fuel_l = driveline.state.fuel_kg / vehicle.engine.fuel_density_kg_per_l;
    let mut metrics = common_metrics(&run);
    metrics.extend([
        ("max_speed_error_mps".into(), errors.iter().fold(0.0_f64, |worst, e| worst.max(*e))),
        ("mean_speed_error_mps".into(), errors.iter().sum::<f64>() / errors.len().max(1) as f64),
        ("fuel_used_kg".into(), driveline.state.fuel_kg),
        ("fuel_l_per_100km".into(), units::l_per_100km_from_volume(fuel_l, distance)),
        ("distance_km".into(), units::km_from_m(distance)),
        ("abs_releases_count".into(), f64::from(brakes.releases_count)),
    ]);
    let mut figures = Vec::new();
    if scenario.spec.outputs.figures {
        let to_kmph = |values: &[f64]| -> Vec<f64> { values.iter().map(|v| units::kmph_from_mps(*v)).collect() };
        let (speed_kmph, target_kmph) = (to_kmph(speed), to_kmph(&target));
        let title = format!("{}: {} driven forward", drive_cycle.name().to_uppercase(), vehicle.name);
        let panels = [
            Panel {
                y_label: "speed (km/h)",
                series: vec![
                    Series { label: "cycle", x: time, y: &target_kmph },
                    Series { label: "vehicle", x: time, y: &speed_kmph },
                ],
            },
            Panel {
                y_label: "|speed error| (m/s)",
                series: vec![Series { label: "speed error", x: time, y: &errors }],
            },
        ];
        figures.push(write_figure(scenario, out_dir, "", &title, FigureKind::TimeSeries(&panels))?);
    }
    Ok((metrics, Some(run.history), figures))
}
