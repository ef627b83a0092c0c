//! The fixed-step mode, classical Runge–Kutta at the 10 ms control period,
//! against adaptive Dormand–Prince 5(4) at tight tolerances (relative 10⁻⁶,
//! absolute 10⁻⁹) over UDDS on the ERS model: fuel and final battery SOC
//! within 0.5 % (docs/PERFORMANCE.md gives the measured 0.005–0.03 %).

use phevsim::chassis::VehicleModel;
use phevsim::config::scenario::SolverSpec;
use phevsim::cycle;
use phevsim::sim::{run_forward_cycle, DynamicOptions, ForwardRun};
use phevsim::vehicle::Vehicle;

fn run(vehicle: &Vehicle, solver: SolverSpec) -> ForwardRun {
    let udds = cycle::builtin("udds").expect("built-in").expect("valid");
    let options = DynamicOptions {
        method: solver.method(),
        duration_s: udds.duration_s(),
        control_period_s: vehicle.control_period_s,
        output_interval_s: 1.0,
        max_steps: phevsim::solver::DEFAULT_MAX_STEPS,
        progress: None,
    };
    run_forward_cycle(vehicle, &udds, VehicleModel::Ers, &options, None).expect("runs")
}

#[test]
fn rk4_at_the_control_period_keeps_fuel_and_soc_within_half_a_percent_of_tight_dormand_prince() {
    let fixed = SolverSpec::RungeKutta4 { step_s: 0.01, max_steps: phevsim::solver::DEFAULT_MAX_STEPS };
    let tight = SolverSpec::DormandPrince45 {
        relative_tolerance: 1e-6,
        absolute_tolerance: 1e-9,
        max_step_s: 0.1,
        max_steps: phevsim::solver::DEFAULT_MAX_STEPS,
    };
    for name in ["pacifica-stock", "pacifica-phev"] {
        let vehicle = Vehicle::builtin(name).expect("built-in");
        let (fast, reference) = (run(&vehicle, fixed), run(&vehicle, tight));
        assert!(reference.fuel_kg > 0.05, "{name}: {} kg", reference.fuel_kg);
        let fuel_error = (fast.fuel_kg / reference.fuel_kg - 1.0).abs();
        assert!(fuel_error < 0.005, "{name}: fuel {} against {} kg", fast.fuel_kg, reference.fuel_kg);
        if let (Some(fast), Some(reference)) = (&fast.electrical, &reference.electrical) {
            let (start, end) = (reference.start.battery.soc, reference.end.battery.soc);
            assert!(start - end > 0.02, "{name}: the battery works ({start} to {end})");
            let soc_error = (fast.end.battery.soc / end - 1.0).abs();
            assert!(soc_error < 0.005, "{name}: final SOC {} against {end}", fast.end.battery.soc);
            // And the charge used, a stricter measure than the level left.
            let used_error = ((start - fast.end.battery.soc) / (start - end) - 1.0).abs();
            assert!(used_error < 0.01, "{name}: SOC used {} against {}", start - fast.end.battery.soc, start - end);
        } else {
            assert_eq!(name, "pacifica-stock", "the hybrid has a bus");
        }
    }
}
