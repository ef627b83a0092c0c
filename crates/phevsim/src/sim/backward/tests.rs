use super::*;
use crate::config::vehicle::{HybridMode, VehicleSpec};
use crate::cycle::builtin;
use crate::electric::UltracapacitorState;
use approx::assert_relative_eq;

/// The hybrid's spec with neither engine nor gearbox: an electric vehicle.
fn electric_vehicle() -> Vehicle {
    let mut electric = VehicleSpec::builtin("pacifica-phev").expect("built-in").expect("valid");
    electric.driveline.layout = crate::config::vehicle::DrivelineLayout::Electric;
    (electric.engine, electric.torque_converter, electric.transmission, electric.control.hybrid) =
        (None, None, None, None);
    Vehicle::from_spec(&electric).expect("an electric vehicle")
}

/// A built-in vehicle, a hybrid in EV mode.
fn vehicle(name: &str) -> Vehicle {
    Vehicle::builtin(name).expect("built-in").in_ev_mode()
}

fn cruise(speed_mps: f64, duration_s: u32) -> DriveCycle {
    let time: Vec<f64> = (0..=duration_s).map(f64::from).collect();
    DriveCycle::new("cruise", time, vec![speed_mps; duration_s as usize + 1], None).expect("valid")
}

#[test]
fn standing_still_the_engine_idles_at_stall_and_burns_its_idle_fuel() {
    let vehicle = vehicle("pacifica-stock");
    let still = DriveCycle::new("still", vec![0.0, 60.0], vec![0.0, 0.0], None).expect("valid cycle");
    let run = run_backward(&vehicle, &still, None).expect("runs");
    let drive = vehicle.powertrain.engine().expect("an engine");
    let (engine, converter) = (&drive.engine, &drive.converter);
    let stall_nm = converter.torques(engine.idle_speed_radps, 0.0).pump_nm;
    // (73.3 rad/s / 12.5)² = 34.4 N·m of converter drag at idle.
    assert_relative_eq!(stall_nm, (engine.idle_speed_radps / 12.5).powi(2), max_relative = 1e-12);
    // And the accessories' 1 kW: 13.6 N·m more.
    let load_nm = stall_nm + 1000.0 / engine.idle_speed_radps;
    let expected = engine.fuel_rate_kg_per_s(engine.idle_speed_radps, load_nm) * 60.0;
    assert_relative_eq!(run.fuel_kg, expected, max_relative = 1e-12);
    assert_eq!(run.distance_m, 0.0);
}

#[test]
fn a_steady_cruise_burns_what_the_road_load_over_the_engine_and_driveline_asks() {
    // 25 m/s for 100 s: once up in 4th and locked, the fuel rate is the
    // map's at T_e = F·r/(i·η) + P_acc/ω_e, ω_e = v/r·i.
    let vehicle = vehicle("pacifica-stock");
    let run = run_backward(&vehicle, &cruise(25.0, 100), None).expect("runs");
    let force = vehicle.road_load.wheel_force_n(25.0, 0.0, 0.0);
    let drive = vehicle.powertrain.engine().expect("an engine");
    let radius = drive.rolling_radius_m;
    let ratio = drive.transmission.overall_ratio(4);
    let torque = force * radius / (ratio * 0.92);
    // The front tires turn faster than the road by F/(2·C_κ) each.
    let slip = vehicle.slip_ratio(&drive.wheels, force, 0.0);
    assert!((0.001..0.02).contains(&slip), "{slip}");
    let engine_radps = 25.0 * (1.0 + slip) / radius * ratio;
    let expected = drive.engine.fuel_rate_kg_per_s(engine_radps, torque + 1000.0 / engine_radps);
    let last = run.records.last().expect("rows");
    assert_relative_eq!(last.fuel_rate_kg_per_s, expected, max_relative = 1e-9);
    assert_relative_eq!(run.distance_m, 2500.0, max_relative = 1e-12);
    assert_eq!(run.unmet_time_s, 0.0);
    let gears = run.records.series(|row| row.gear_index);
    assert_eq!(&gears[..4], &[2.0, 3.0, 4.0, 4.0], "one up-shift a tick");
}

#[test]
fn udds_fuel_lies_near_the_real_vehicle_and_every_second_is_met() {
    let run = run_backward(&vehicle("pacifica-stock"), &builtin("udds").expect("built-in").expect("valid"), None)
        .expect("runs");
    let litres_per_100km = run.fuel_kg / 0.688 / (run.distance_m / 1.0e5);
    // EPA unadjusted UDDS value for the 2004-2006 Pacifica, about 12.4
    // L/100 km (docs/DECISIONS.md D30); the thesis's own model gave 23.6.
    assert!((10.0..=15.0).contains(&litres_per_100km), "{litres_per_100km} L/100 km");
    assert_eq!(run.unmet_time_s, 0.0);
    let gears = run.records.series(|row| row.gear_index);
    assert!(gears.contains(&4.0) && gears.contains(&1.0));
    assert!(run.electrical.is_none());
}

#[test]
fn an_ev_cruise_drains_the_battery_alone_at_the_road_load_over_the_rear_driveline() {
    // 20 m/s for 600 s, below the battery's 27.3 kW: the ultracapacitor
    // rests and the battery gives P_dc(T, ω) all along, with no fuel.
    let vehicle = vehicle("pacifica-phev");
    let run = run_backward(&vehicle, &cruise(20.0, 600), None).expect("runs");
    let Powertrain::ThroughTheRoad { motor, .. } = &vehicle.powertrain else { panic!("a hybrid") };
    let force = vehicle.road_load.wheel_force_n(20.0, 0.0, 0.0);
    let slip = vehicle.slip_ratio(&motor.wheels, force, 0.0);
    let speed = 20.0 * (1.0 + slip) / motor.rolling_radius_m * motor.motor.gear_ratio;
    let wheel_nm = force * motor.rolling_radius_m;
    let torque = motor.torque_for_wheel_nm(wheel_nm, speed);
    let power = motor.motor.electrical_power_w(torque, speed);
    let electrical = run.electrical.expect("a bus");
    assert_relative_eq!(electrical.accounts.battery_terminal_energy_j, power * 600.0, max_relative = 1e-9);
    assert_eq!(electrical.accounts.ultracapacitor_charge_c, 0.0);
    assert_eq!(run.fuel_kg, 0.0);
    assert_eq!(run.unmet_time_s, 0.0);
    assert_relative_eq!(run.distance_m, 12_000.0, max_relative = 1e-12);
}

#[test]
fn ev_energy_out_of_storage_is_the_air_gap_work_plus_every_loss_on_every_built_in_cycle() {
    let vehicle = vehicle("pacifica-phev");
    for name in ["udds", "hwfet", "us06"] {
        let run = run_backward(&vehicle, &builtin(name).expect("built-in").expect("valid"), None).expect("runs");
        let electrical = run.electrical.expect("a bus");
        let out = crate::sim::stored_energy_out_j(vehicle.powertrain.bus().expect("a bus"), &electrical);
        let accounted = electrical.motor_air_gap_work_j + electrical.motor_loss_j + electrical.accounts.losses_j();
        assert_relative_eq!(out, accounted, max_relative = 0.01);
        assert!(out > 0.0 && electrical.accounts.regenerated_energy_j > 0.0, "{name}");
        assert_eq!(run.fuel_kg, 0.0);
    }
}

#[test]
fn ev_regeneration_raises_the_final_soc_and_off_leaves_it_to_the_friction_brakes() {
    let udds = builtin("udds").expect("built-in").expect("valid");
    let with = run_backward(&vehicle("pacifica-phev"), &udds, None).expect("runs");
    let mut spec =
        VehicleSpec::builtin("pacifica-phev").expect("built-in").expect("valid").with_hybrid_mode(HybridMode::Ev);
    spec.control.regen.as_mut().expect("regen").strategy = crate::config::vehicle::RegenStrategy::Off;
    let without = run_backward(&Vehicle::from_spec(&spec).expect("valid"), &udds, None).expect("runs");
    let soc = |run: &BackwardRun| run.electrical.expect("bus").end.battery.soc;
    assert!(soc(&with) > soc(&without) + 0.01, "{} vs {}", soc(&with), soc(&without));
    assert!(without.friction_brake_energy_j > with.friction_brake_energy_j);
    assert_eq!(without.electrical.expect("bus").accounts.regenerated_energy_j, 0.0);
}

#[test]
fn blend_runs_backward() {
    let mut spec = VehicleSpec::builtin("pacifica-phev").expect("built-in").expect("valid");
    spec.control.hybrid.as_mut().expect("hybrid").mode = HybridMode::Blend;
    let vehicle = Vehicle::from_spec(&spec).expect("valid");
    let run = run_backward(&vehicle, &cruise(10.0, 10), None).expect("runs");
    assert_eq!(run.unmet_time_s, 0.0);
}

#[test]
fn an_empty_ultracapacitor_and_a_weak_battery_leave_a_hard_launch_unmet() {
    let mut spec =
        VehicleSpec::builtin("pacifica-phev").expect("built-in").expect("valid").with_hybrid_mode(HybridMode::Ev);
    spec.battery.as_mut().expect("battery").max_power_w = 5000.0;
    let vehicle = Vehicle::from_spec(&spec).expect("valid");
    let bus = vehicle.powertrain.bus().expect("bus");
    let floor = bus.peaking.as_ref().map(|p| p.ultracapacitor.min_voltage_fraction).expect("uc");
    let launch = DriveCycle::new("launch", vec![0.0, 5.0, 10.0], vec![0.0, 12.0, 20.0], None).expect("valid");
    let charge = InitialCharge { battery_soc: 0.9, ultracapacitor_soc: floor };
    let run = run_backward(&vehicle, &launch, Some(charge)).expect("runs");
    assert!(run.unmet_time_s > 0.0);
    let end = run.electrical.expect("bus").end;
    assert!(end.ultracapacitor.map(|uc: UltracapacitorState| uc.voltage_v).expect("uc") > 0.0);
    assert!(run.records.rows().iter().all(|row| row.unmet_power_w.is_finite() && row.battery_soc.is_finite()));
}

/// At rest the engine's point and fuel are worked out once and reused
/// while the gear holds: every standing interval's are those of its own
/// gear, as the drive gives them, both while a hard stop has left the box
/// in second and after its shift down to first.
#[test]
fn every_standing_interval_idles_in_its_own_gear() {
    let mut vehicle = vehicle("pacifica-stock");
    // A box that holds each gear 2 s, so that a hard stop leaves it in a
    // higher gear, standing, for a while.
    let Powertrain::Conventional { engine } = &mut vehicle.powertrain else { panic!("conventional") };
    engine.schedule.min_time_in_gear_s = 2.0;
    // Quarter-second samples: up to 18 m/s, a stop at 18 m/s², 5 s at rest.
    let time: Vec<f64> = (0..=140).map(|quarter| f64::from(quarter) * 0.25).collect();
    let speed: Vec<f64> = time
        .iter()
        .map(|&t| if t < 25.0 { (1.5 * t).min(18.0) } else { (18.0 - 18.0 * (t - 25.0)).max(0.0) })
        .collect();
    let cycle = DriveCycle::new("stop", time, speed, None).expect("valid");
    let run = run_backward(&vehicle, &cycle, None).expect("runs");
    let drive = vehicle.powertrain.engine().expect("an engine");
    let mut standing_gears = Vec::new();
    for row in run.records.rows().iter().filter(|row| row.speed_mps.to_bits() == 0) {
        let gear = row.gear_index as usize;
        let point = drive.not_driving(gear, 0.0);
        assert_eq!((row.engine_speed_radps, row.engine_torque_nm), (point.engine_speed_radps, point.engine_torque_nm));
        assert_eq!(row.fuel_rate_kg_per_s, drive.fuel_rate_kg_per_s(&point), "gear {gear}");
        standing_gears.push(gear);
    }
    standing_gears.dedup();
    assert!(standing_gears.len() >= 2, "standing in gears {standing_gears:?}");
}

/// The conventional run's ticks, done a chunk ahead of the engine's points
/// and done again after a kick-down, give the run that one tick and one
/// point an interval, in time order, gives: bit for bit, on cycles and a
/// heavy car that kick down many times.
#[test]
fn the_conventional_run_in_passes_is_the_interval_by_interval_loop_bit_for_bit() {
    let stock = vehicle("pacifica-stock");
    let mut heavy = stock.clone();
    heavy.chassis.mass_kg *= 1.8;
    heavy.road_load.mass_kg *= 1.8;
    let mut kick_downs = 0;
    for vehicle in [&stock, &heavy] {
        let drive = vehicle.powertrain.engine().expect("an engine");
        let radius = drive.rolling_radius_m;
        for name in ["udds", "us06", "hwfet"] {
            let cycle = builtin(name).expect("built-in").expect("valid");
            let run = run_backward(vehicle, &cycle, None).expect("runs");
            let mut shift = ShiftState::default();
            let mut fuel_kg = 0.0;
            let intervals = cycle::intervals(&cycle, &vehicle.road_load);
            for (interval, row) in intervals.zip(run.records.rows()) {
                let speed = interval.mean_speed_mps;
                let wheel_nm = if speed > 0.0 { interval.wheel_power_w / speed * radius } else { 0.0 };
                let slip = vehicle.slip_ratio(&drive.wheels, wheel_nm.max(0.0) / radius, interval.acceleration_mps2);
                let pedal = drive.schedule_pedal_fraction(interval.wheel_power_w, speed, shift.gear);
                shift = drive.schedule.tick(shift, interval.step_s, speed, pedal);
                let point = if wheel_nm > 0.0 {
                    let scheduled = shift.gear;
                    let wheel_speed = speed * (1.0 + slip);
                    let point =
                        driving_with_kick_down(drive, &mut shift, wheel_nm, wheel_speed, interval.acceleration_mps2);
                    kick_downs += usize::from(shift.gear != scheduled);
                    point
                } else {
                    drive.not_driving(shift.gear, speed)
                };
                let fuel_rate = drive.fuel_rate_kg_per_s(&point);
                fuel_kg += fuel_rate * interval.step_s;
                let at = format!("{name}, {} kg, {} s", vehicle.chassis.mass_kg, interval.start_time_s);
                assert_eq!(row.gear_index, point.gear as f64, "{at}");
                assert_eq!(row.engine_speed_radps.to_bits(), point.engine_speed_radps.to_bits(), "{at}");
                assert_eq!(row.engine_torque_nm.to_bits(), point.engine_torque_nm.to_bits(), "{at}");
                assert_eq!(row.fuel_rate_kg_per_s.to_bits(), fuel_rate.to_bits(), "{at}");
            }
            assert_eq!(run.records.len(), cycle.len() - 1);
            assert_eq!(run.fuel_kg.to_bits(), fuel_kg.to_bits(), "{name}");
        }
    }
    assert!(kick_downs >= 20, "{kick_downs} kick-downs");
}

/// Every layout's backward run keeps one row at the start of each of a
/// cycle's intervals, however uneven its steps: the recorder is sized by
/// the shortest, and no row is decimated.
#[test]
fn a_backward_run_keeps_a_row_for_every_interval_of_an_uneven_cycle() {
    let time = vec![0.0, 0.25, 1.25, 1.55, 3.55, 4.0, 4.1, 6.0, 6.35, 7.0];
    let speed = vec![0.0, 0.5, 2.0, 2.6, 6.0, 6.2, 6.2, 3.0, 1.0, 0.0];
    let cycle = DriveCycle::new("uneven", time.clone(), speed, None).expect("valid");
    let blend = Vehicle::builtin("pacifica-phev").expect("built-in");
    for vehicle in [vehicle("pacifica-stock"), vehicle("pacifica-phev"), blend] {
        let run = run_backward(&vehicle, &cycle, None).expect("runs");
        assert_eq!(run.records.time_s(), &time[..time.len() - 1], "{}", vehicle.name);
    }
}

/// Regression: a conventional car's rows gave 0 W unmet in the intervals
/// its engine could not make the torque in, though the run counted their
/// time and the audit their work. Now each row gives the power it lacked,
/// and they add up to the audit's unmet work.
#[test]
fn regression_a_conventional_car_s_rows_give_the_power_its_engine_could_not() {
    // 0 to 30 m/s in 4 s: more than the stock engine gives.
    let launch = DriveCycle::new("launch", vec![0.0, 2.0, 4.0, 6.0], vec![0.0, 15.0, 30.0, 30.0], None).expect("valid");
    let run = run_backward(&vehicle("pacifica-stock"), &launch, None).expect("runs");
    assert!(run.unmet_time_s > 0.0);
    let unmet = run.records.series(|row| row.unmet_power_w);
    assert!(unmet.iter().any(|power| *power > 1000.0), "{unmet:?}");
    let steps = launch.time_s().windows(2).map(|pair| pair[1] - pair[0]);
    let work: f64 = unmet.iter().zip(steps).map(|(power, step)| power * step).sum();
    assert_relative_eq!(work, run.energy.unmet_work_j, max_relative = 1e-12);
}

/// Regression: from a bus at its floor (the battery at SOC_min, the
/// ultracapacitor near its lowest voltage), a motor braking so lightly that
/// its losses exceed the braking it does asks the bus for power the bus
/// cannot give. The audit booked that braking as negative unmet work
/// (energy from nothing); the rows gave the bus's electrical shortfall as
/// unmet power, which did not add up to the audit's, and counted the time
/// as unmet though the friction brakes can take the braking. Now the
/// braking the bus cannot power goes to the friction brakes, a driving
/// force it cannot power is power the car lacks, and the rows add up to
/// the audit, for the hybrid and for an electric vehicle.
#[test]
fn regression_braking_the_bus_cannot_power_goes_to_the_friction_brakes() {
    let electric = electric_vehicle();
    let udds = builtin("udds").expect("built-in").expect("valid");
    let steps: Vec<f64> = udds.time_s().windows(2).map(|pair| pair[1] - pair[0]).collect();
    for (label, vehicle) in [("hybrid in EV mode", vehicle("pacifica-phev")), ("electric", electric)] {
        let bus = vehicle.powertrain.bus().expect("a bus");
        let charge = InitialCharge { battery_soc: bus.battery.soc_min, ultracapacitor_soc: 0.26 };
        let run = run_backward(&vehicle, &udds, Some(charge)).expect("runs");
        let audit = run.energy;
        assert_eq!(audit.negative_loss(1e-9 * audit.supplied_j().abs().max(1.0)), None, "{label}: {audit:?}");
        assert!(audit.error_fraction() < 0.01, "{label}: {audit:?}");
        let work = |power: fn(&BackwardRecord) -> f64| -> f64 {
            run.records.rows().iter().zip(&steps).map(|(row, step)| power(row) * step).sum()
        };
        assert_relative_eq!(work(|row| row.unmet_power_w), audit.unmet_work_j, max_relative = 1e-12);
        assert_relative_eq!(work(|row| row.friction_brake_power_w), audit.friction_brake_j, max_relative = 1e-12);
        // Braking the bus could not power: all of it on the friction brakes.
        let radius = vehicle.chassis.rolling_radius_m;
        let unpowered =
            run.records.rows().iter().filter(|row| {
                row.wheel_torque_nm < 0.0 && row.motor_torque_nm < 0.0 && row.motor_electrical_power_w > 0.0
            });
        let mut count = 0;
        for row in unpowered.filter(|row| row.battery_power_w == 0.0 && row.ultracapacitor_current_a == 0.0) {
            count += 1;
            assert_eq!(row.regenerative_brake_power_w, 0.0, "{label}: {row:?}");
            let braking_w = -row.wheel_torque_nm / radius * row.speed_mps;
            assert_relative_eq!(row.friction_brake_power_w, braking_w, max_relative = 1e-9);
            assert_eq!(row.unmet_power_w, 0.0, "{label}: {row:?}");
        }
        assert!(count > 0, "{label}: no interval braked without the bus's power");
    }
}

/// Regression: a run given a charge that cannot be (an SOC above 1, below
/// 0, or not a number) ran from it: a NaN SOC gave NaN results, one of
/// 1.5 a pack fuller than full. Now both runs refuse it, naming the key.
#[test]
fn regression_a_charge_that_cannot_be_is_refused() {
    let vehicle = Vehicle::builtin("pacifica-phev").expect("built-in");
    let udds = builtin("udds").expect("built-in").expect("valid");
    let options = crate::sim::DynamicOptions {
        method: crate::config::scenario::SolverSpec::default().method(),
        duration_s: 10.0,
        control_period_s: vehicle.control_period_s,
        output_interval_s: 1.0,
        max_steps: crate::solver::DEFAULT_MAX_STEPS,
        progress: None,
    };
    let model = crate::chassis::VehicleModel::Longitudinal;
    for (battery_soc, ultracapacitor_soc, key) in [
        (f64::NAN, 1.0, "initial.battery_soc"),
        (1.5, 1.0, "initial.battery_soc"),
        (-0.1, 1.0, "initial.battery_soc"),
        (0.5, 2.0, "initial.ultracapacitor_soc"),
    ] {
        let charge = Some(InitialCharge { battery_soc, ultracapacitor_soc });
        let backward = run_backward(&vehicle, &udds, charge).expect_err("refused").to_string();
        assert!(backward.contains(key), "{backward}");
        let forward =
            crate::sim::run_forward_cycle(&vehicle, &udds, model, &options, charge).expect_err("refused").to_string();
        assert!(forward.contains(key), "{forward}");
    }
    let charge = Some(InitialCharge { battery_soc: 0.5, ultracapacitor_soc: 0.8 });
    assert!(run_backward(&vehicle, &udds, charge).is_ok());
}

/// Regression: a row's distance was its interval's start, a row behind the
/// fuel and SOC beside it, which are its end (timeseries.csv paired each
/// SOC with the distance an interval short of it). Every accruing column
/// is now at the interval's end, so the last row holds the run's totals.
#[test]
fn each_row_holds_what_accrued_through_its_interval_s_end() {
    let blend = Vehicle::builtin("pacifica-phev").expect("built-in");
    for vehicle in [vehicle("pacifica-stock"), vehicle("pacifica-phev"), blend] {
        let run = run_backward(&vehicle, &cruise(20.0, 10), None).expect("runs");
        let rows = run.records.rows();
        assert_eq!(rows.len(), 10, "{}", vehicle.name);
        assert_relative_eq!(rows[0].distance_m, 20.0, max_relative = 1e-12);
        let last = rows[rows.len() - 1];
        assert_eq!(last.distance_m, run.distance_m, "{}", vehicle.name);
        assert_eq!(last.fuel_used_kg, run.fuel_kg, "{}", vehicle.name);
        if let Some(electrical) = &run.electrical {
            assert_eq!(last.battery_soc, electrical.end.battery.soc, "{}", vehicle.name);
        }
    }
}

proptest::proptest! {
    /// The hybrid's run works each interval's slip stiffnesses out ahead
    /// of its force (one axle drives for each of its engine and motor):
    /// the mean slip of an axle's two tires, each carrying half the force,
    /// is F/2 over C_κ at the axle's half load, static plus the transfer
    /// m·a·h/L, held to ±0.15.
    #[test]
    fn the_slip_from_stiffness_worked_out_ahead_is_each_axle_s_own(
        force_n in -20_000.0..20_000.0f64,
        acceleration_mps2 in -4.0..4.0f64,
    ) {
        let vehicle = vehicle("pacifica-phev");
        let Powertrain::ThroughTheRoad { engine, motor, .. } = &vehicle.powertrain else { panic!("a hybrid") };
        let chassis = &vehicle.chassis;
        let wheelbase = chassis.cg_to_front_axle_m + chassis.cg_to_rear_axle_m;
        let weight = chassis.mass_kg * crate::units::GRAVITY_MPS2;
        let transfer = chassis.mass_kg * acceleration_mps2 * chassis.cg_height_m / wheelbase;
        let front_load = 0.5 * (weight * chassis.cg_to_rear_axle_m / wheelbase - transfer);
        let rear_load = 0.5 * (weight * chassis.cg_to_front_axle_m / wheelbase + transfer);
        for (wheels, load) in [(&engine.wheels, front_load), (&motor.wheels, rear_load)] {
            let stiffness = vehicle.slip_stiffness(wheels, acceleration_mps2);
            let ahead = stiffness.slip_ratio(wheels, force_n);
            let expected = (0.5 * force_n / vehicle.tire.longitudinal_stiffness_n(load)).clamp(-0.15, 0.15);
            approx::assert_relative_eq!(ahead, expected, max_relative = 1e-12);
            // The two alike corners, each worked out and summed, to the bit
            // (the axle works one out and doubles it).
            let axle_n = if wheels.share[0] > 0.0 { stiffness.front_n } else { stiffness.rear_n };
            let corner = 0.5 * (0.5 * force_n / axle_n).clamp(-0.15, 0.15);
            proptest::prop_assert_eq!(ahead.to_bits(), (corner + corner).to_bits());
            proptest::prop_assert_eq!(ahead, vehicle.slip_ratio(wheels, force_n, acceleration_mps2));
        }
    }
}

proptest::proptest! {
    /// The memo's stiffness is the one worked out, to the bit, whether it
    /// is met first, again, or after another took its slot: 1000 draws of
    /// 600 accelerations meet some 490, more than the memo's 256 slots.
    #[test]
    fn a_remembered_stiffness_is_the_one_worked_out(
        picks in proptest::collection::vec(0..600usize, 1000),
        step_mps2 in 0.001..0.02f64,
    ) {
        let vehicle = vehicle("pacifica-phev");
        let Powertrain::ThroughTheRoad { engine, motor, .. } = &vehicle.powertrain else { panic!("a hybrid") };
        for wheels in [&engine.wheels, &motor.wheels] {
            let mut memo = StiffnessMemo::new(&vehicle, wheels);
            for &pick in &picks {
                let acceleration_mps2 = (pick as f64 - 300.0) * step_mps2;
                let remembered = memo.at(acceleration_mps2);
                let worked_out = vehicle.slip_stiffness(wheels, acceleration_mps2);
                proptest::prop_assert_eq!(remembered.front_n.to_bits(), worked_out.front_n.to_bits());
                proptest::prop_assert_eq!(remembered.rear_n.to_bits(), worked_out.rear_n.to_bits());
            }
        }
    }
}

/// A run that keeps no time series finds the same totals, to the bit, for
/// every layout: the conventional car, the electric one, the hybrid in
/// blend mode (also from a part charge) and in EV mode.
#[test]
fn a_run_keeping_its_totals_alone_finds_them_to_the_bit_and_records_no_row() {
    let udds = builtin("udds").expect("built-in").expect("valid");
    let blend = Vehicle::builtin("pacifica-phev").expect("built-in");
    let part = Some(InitialCharge { battery_soc: 0.35, ultracapacitor_soc: 0.6 });
    let cases = [
        (vehicle("pacifica-stock"), None),
        (electric_vehicle(), None),
        (blend.clone(), None),
        (blend.clone(), part),
        (blend.in_ev_mode(), None),
    ];
    for (vehicle, charge) in &cases {
        let every = run_backward_recording(vehicle, &udds, *charge, Recording::EveryInterval).expect("runs");
        let totals = run_backward_recording(vehicle, &udds, *charge, Recording::TotalsOnly).expect("runs");
        assert_eq!(every.records.len(), udds.len() - 1, "{}", vehicle.name);
        assert!(totals.records.is_empty(), "{}", vehicle.name);
        let sums = |run: &BackwardRun| {
            [
                run.fuel_kg,
                run.distance_m,
                run.unmet_time_s,
                run.engine_work_j,
                run.fuel_energy_j,
                run.friction_brake_energy_j,
                run.regenerative_brake_energy_j,
                run.engine_on_time_s,
                f64::from(run.engine_starts_count),
            ]
            .map(f64::to_bits)
        };
        assert_eq!(sums(&every), sums(&totals), "{}", vehicle.name);
        assert_eq!(every.electrical, totals.electrical, "{}", vehicle.name);
        assert_eq!(every.energy, totals.energy, "{}", vehicle.name);
        // The run did something for the comparison to hold on.
        assert!(every.distance_m > 11_000.0 && every.energy.road_work_j > 0.0, "{}", vehicle.name);
    }
}
