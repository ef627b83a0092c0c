//! Charge sustaining holds the battery's SOC within its band over any
//! cycle (issue "Hybrid control", item 2; docs/DECISIONS.md D44): UDDS,
//! US06 and HWFET, each repeated from s* until the SOC at the end of a
//! repeat settles, by the backward run.

use phevsim::config::vehicle::{HybridMode, VehicleSpec};
use phevsim::cycle;
use phevsim::sim::{run_backward, InitialCharge};
use phevsim::vehicle::Vehicle;

#[test]
fn charge_sustaining_holds_the_battery_within_its_band_on_udds_us06_and_hwfet() {
    let spec = VehicleSpec::builtin("pacifica-phev")
        .expect("built-in")
        .expect("valid")
        .with_hybrid_mode(HybridMode::ChargeSustaining);
    let hybrid = spec.control.hybrid.clone().expect("a hybrid");
    let (target, band) = (hybrid.charge_sustaining_soc, hybrid.charge_sustaining_band);
    let vehicle = Vehicle::from_spec(&spec).expect("builds");
    for name in ["udds", "us06", "hwfet"] {
        let drive_cycle = cycle::builtin(name).expect("built-in").expect("valid");
        let mut charge = InitialCharge { battery_soc: target, ultracapacitor_soc: 1.0 };
        let mut ends = Vec::new();
        let (mut lowest, mut highest) = (f64::INFINITY, f64::NEG_INFINITY);
        let mut fuel_kg = 0.0;
        for _ in 0..6 {
            let run = run_backward(&vehicle, &drive_cycle, Some(charge)).expect("runs");
            for row in run.records.rows() {
                lowest = lowest.min(row.battery_soc);
                highest = highest.max(row.battery_soc);
            }
            fuel_kg = run.fuel_kg;
            let end = run.electrical.expect("a bus").end;
            let bus = vehicle.powertrain.bus().expect("a bus");
            charge = InitialCharge { battery_soc: end.battery.soc, ultracapacitor_soc: end.ultracapacitor_soc(bus) };
            ends.push(end.battery.soc);
        }
        let settled = (ends[5] - ends[4]).abs();
        // Measured: UDDS 0.244-0.260, US06 0.242-0.274, HWFET 0.246-0.260.
        assert!(lowest >= target - band && highest <= target + band, "{name}: {lowest}..{highest}, ends {ends:?}");
        assert!(settled < 0.5 * band, "{name}: the end SOC still moves by {settled}");
        assert!(fuel_kg > 0.0, "{name}: sustaining burns fuel");
    }
}
