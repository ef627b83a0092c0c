use super::*;
use crate::config::scenario::SolverSpec;
use crate::sim::run_backward;

fn options(duration_s: f64) -> DynamicOptions {
    DynamicOptions {
        method: SolverSpec::default().method(),
        duration_s,
        control_period_s: 0.01,
        output_interval_s: 1.0,
        max_steps: crate::solver::DEFAULT_MAX_STEPS,
        progress: None,
    }
}

/// Holding 15 m/s up a 5 % grade burns more fuel than on the level, by
/// about the climb's work over the engine and driveline's efficiency.
#[test]
fn a_graded_cycle_is_driven_uphill() {
    let vehicle = Vehicle::builtin("pacifica-stock").expect("built-in");
    let time: Vec<f64> = (0..=60).map(f64::from).collect();
    let run = |grade: f64| {
        let cycle = DriveCycle::new("hill", time.clone(), vec![15.0; 61], Some(vec![grade; 61])).expect("valid");
        run_forward_cycle(&vehicle, &cycle, VehicleModel::Longitudinal, &options(60.0), None).expect("runs")
    };
    let (level, hill) = (run(0.0), run(0.05));
    let extra_kg = hill.fuel_kg - level.fuel_kg;
    // m·g·sin(atan 0.05)·v·t = 2299·9.81·0.04994·15·60 J of climbing.
    let climb_j = 2299.0 * 9.81 * 0.05_f64.atan().sin() * 15.0 * 60.0;
    let efficiency = climb_j / (extra_kg * 44.3e6);
    assert!((0.15..=0.40).contains(&efficiency), "marginal efficiency {efficiency}");
    let speed = &hill.run.history.series(|row| row.speed_x_mps);
    assert!((speed[speed.len() - 1] - 15.0).abs() < 0.5, "holds the speed uphill");
}

#[test]
fn ev_mode_burns_no_fuel_and_drives_the_rear_wheels_only() {
    let vehicle = Vehicle::builtin("pacifica-phev").expect("built-in").in_ev_mode();
    let mut driver = HeldPedal { pedal_fraction: 1.0, neutral: false };
    let run = run_forward(&vehicle, &mut driver, VehicleModel::Longitudinal, &options(10.0), 0.0, None).expect("runs");
    assert_eq!(run.fuel_kg, 0.0);
    let history = &run.run.history;
    let speed = &history.series(|row| row.speed_x_mps);
    assert!(speed[speed.len() - 1] > 15.0, "{} m/s after 10 s", speed[speed.len() - 1]);
    let front = &history.series(|row| row.front_left_longitudinal_force_n);
    let rear = &history.series(|row| row.rear_left_longitudinal_force_n);
    assert!(front[5] < 0.0 && rear[5] > 1000.0, "front {} N rolling, rear {} N driving", front[5], rear[5]);
    let soc = run.powertrain.series(|row| row.battery_soc);
    assert!(soc[soc.len() - 1] < soc[0]);
    // 190 N·m through 17.5:1 at low speed, on both rear wheels.
    let torque = run.powertrain.series(|row| row.motor_torque_nm);
    assert!(torque[2] > 180.0 && torque[2] <= 190.0, "{}", torque[2]);
}

#[test]
fn ev_udds_forward_closes_its_energy_balance_and_agrees_with_the_backward_run() {
    let vehicle = Vehicle::builtin("pacifica-phev").expect("built-in").in_ev_mode();
    let udds = crate::cycle::builtin("udds").expect("built-in").expect("valid");
    let forward = run_forward_cycle(&vehicle, &udds, VehicleModel::Longitudinal, &options(udds.duration_s()), None)
        .expect("runs");
    let electrical = forward.electrical.expect("a bus");
    let bus = vehicle.powertrain.bus().expect("bus");
    let stored = bus.battery.energy_j(electrical.end.battery.soc, electrical.start.battery.soc)
        + bus.peaking.as_ref().map_or(0.0, |peaking| {
            let uc = &peaking.ultracapacitor;
            uc.energy_j(&electrical.start.ultracapacitor.expect("uc"))
                - uc.energy_j(&electrical.end.ultracapacitor.expect("uc"))
        });
    let accounted = electrical.motor_air_gap_work_j + electrical.motor_loss_j + electrical.accounts.losses_j();
    assert!((stored - accounted).abs() <= 0.01 * stored, "{stored} J out against {accounted} J accounted");
    let backward = run_backward(&vehicle, &udds, None).expect("runs");
    let drop = |start: f64, end: f64| start - end;
    let forward_drop = drop(electrical.start.battery.soc, electrical.end.battery.soc);
    let backward_electrical = backward.electrical.expect("bus");
    let backward_drop = drop(backward_electrical.start.battery.soc, backward_electrical.end.battery.soc);
    assert!(
        (forward_drop - backward_drop).abs() <= 0.03 * backward_drop,
        "forward ΔSOC {forward_drop}, backward {backward_drop}"
    );
}

/// The injected observer sees each run start and reach its end (the CLI's
/// progress bar reads it from another thread).
#[test]
fn a_run_reports_its_simulated_time_to_its_observer() {
    let vehicle = Vehicle::builtin("pacifica-stock").expect("built-in");
    let cycle = DriveCycle::new("still", vec![0.0, 5.0], vec![0.0, 0.0], None).expect("valid");
    let progress = std::sync::Arc::new(crate::solver::RunProgress::default());
    assert_eq!(progress.read(), (0, 0.0, 0.0));
    let options = DynamicOptions { progress: Some(std::sync::Arc::clone(&progress)), ..options(5.0) };
    for run in 1..=2 {
        run_forward_cycle(&vehicle, &cycle, VehicleModel::Longitudinal, &options, None).expect("runs");
        assert_eq!(progress.read(), (run, 5.0, 5.0));
    }
}

/// The forward run drives the hybrid's controls: charge sustaining holds
/// the battery inside its band over UDDS, burning fuel, and EV mode burns
/// none.
#[test]
fn the_forward_run_drives_charge_sustaining_within_its_band_and_ev_mode_without_fuel() {
    use crate::config::vehicle::{HybridMode, VehicleSpec};
    let spec = VehicleSpec::builtin("pacifica-phev").expect("built-in").expect("valid");
    let hybrid = spec.control.hybrid.clone().expect("a hybrid");
    let (target, band) = (hybrid.charge_sustaining_soc, hybrid.charge_sustaining_band);
    let udds = crate::cycle::builtin("udds").expect("built-in").expect("valid");
    let sustaining = Vehicle::from_spec(&spec.with_hybrid_mode(HybridMode::ChargeSustaining)).expect("valid");
    let charge = InitialCharge { battery_soc: target, ultracapacitor_soc: 1.0 };
    let run = run_forward_cycle(&sustaining, &udds, VehicleModel::Ers, &options(udds.duration_s()), Some(charge))
        .expect("runs");
    let soc = run.powertrain.series(|row| row.battery_soc);
    let (lowest, highest) = soc.iter().fold((1.0_f64, 0.0_f64), |(low, high), s| (low.min(*s), high.max(*s)));
    assert!(lowest >= target - band && highest <= target + band, "{lowest}..{highest}");
    assert!(run.fuel_kg > 0.0 && run.engine_starts_count > 0 && run.engine_on_time_s > 0.0);
    let ev = Vehicle::from_spec(&spec.with_hybrid_mode(HybridMode::Ev)).expect("valid");
    let run = run_forward_cycle(&ev, &udds, VehicleModel::Ers, &options(300.0), None).expect("runs");
    assert_eq!((run.fuel_kg, run.engine_starts_count), (0.0, 0));
}

/// The whole vehicle's energy at full throttle through two up-shifts
/// and the lock-up (issue "Fidelity", Must show): the engine's brake work
/// is the kinetic energy gained, by the body and wheels and by what turns
/// apart from them, plus the road loads, the tire slip, the accessories and
/// the driveline's losses, within 0.5 %. Before the shift was modelled the
/// locked 2→3 shift set the engine straight to the new turbine speed,
/// deleting about 100 kJ (regression).
#[test]
fn the_energy_balance_of_a_full_throttle_run_with_shifts_closes() {
    let vehicle = Vehicle::builtin("pacifica-stock").expect("built-in");
    let mut driver = HeldPedal { pedal_fraction: 1.0, neutral: false };
    let options = DynamicOptions { output_interval_s: 0.01, ..options(40.0) };
    let run = run_forward(&vehicle, &mut driver, VehicleModel::Longitudinal, &options, 0.0, None).expect("runs");
    assert_eq!(run.upshift_times_s.len(), 2, "1→2 and 2→3: {:?}", run.upshift_times_s);
    let (plant, powertrain) = (run.run.history.rows(), run.powertrain.rows());
    let (first, last) = (plant[0], plant[plant.len() - 1]);
    let (start, end) = (powertrain[0], powertrain[powertrain.len() - 1]);
    let wheel_work_j = run.run.final_state[S::WHEEL_TORQUE_WORK];
    // The plant's own losses and road work: −Δ(dissipated) − wheel work.
    let road_and_slip_j = -(last.dissipated_energy_j - first.dissipated_energy_j) - wheel_work_j;
    let gained_j = last.mechanical_energy_j - first.mechanical_energy_j + end.driveline_kinetic_energy_j
        - start.driveline_kinetic_energy_j;
    let supplied_j = end.engine_work_j - end.driveline_loss_j - end.accessory_work_j + road_and_slip_j;
    let error = (gained_j - supplied_j).abs() / end.engine_work_j;
    assert!(error < 0.005, "gained {gained_j} J, supplied {supplied_j} J: {error}");
    // Measured 0.0014 %. The converter, clutches and gears take 11 %.
    assert!(end.driveline_loss_j > 0.05 * end.engine_work_j && end.driveline_loss_j < 0.2 * end.engine_work_j);
    // The accessories' 1 kW over the 40 s.
    assert!((end.accessory_work_j - 40_000.0).abs() < 500.0, "{}", end.accessory_work_j);
}

/// Regression: a hybrid whose bus is spent (the battery at SOC_min, the
/// ultracapacitor at its floor) stood still for a whole forward run: below
/// its minimum speed the engine stayed off although the motor had nothing
/// to drive with, so the car never reached that speed. Now the request
/// the motor cannot meet starts the engine from rest, and the car follows
/// a launch to 10 m/s, in blend mode and in EV mode once it sustains.
#[test]
fn regression_a_hybrid_with_a_spent_bus_moves_off_on_its_engine() {
    use crate::config::vehicle::{HybridMode, VehicleSpec};
    let spec = VehicleSpec::builtin("pacifica-phev").expect("built-in").expect("valid");
    let time: Vec<f64> = (0..=30).map(f64::from).collect();
    let speed: Vec<f64> = time.iter().map(|t| (t * 0.5).min(10.0)).collect();
    let launch = DriveCycle::new("launch", time, speed, None).expect("valid");
    for mode in [HybridMode::Blend, HybridMode::Ev] {
        let vehicle = Vehicle::from_spec(&spec.with_hybrid_mode(mode)).expect("valid");
        let bus = vehicle.powertrain.bus().expect("a bus");
        let floor = bus.peaking.as_ref().expect("an ultracapacitor").ultracapacitor.min_voltage_fraction;
        let spent = InitialCharge { battery_soc: bus.battery.soc_min, ultracapacitor_soc: floor };
        let run = run_forward_cycle(&vehicle, &launch, VehicleModel::Longitudinal, &options(30.0), Some(spent))
            .expect("runs");
        let speed = run.run.history.series(|row| row.speed_x_mps);
        assert!((speed[speed.len() - 1] - 10.0).abs() < 0.5, "{mode:?}: {speed:?}");
        assert!(run.fuel_kg > 0.0 && run.engine_starts_count > 0, "{mode:?}");
    }
}
