//! Running simulations: the forward dynamic run of any vehicle under any
//! driver, with its powertrain, brakes and ABS ticking at the control
//! period ([`run_forward`]); the backward quasi-static run of any vehicle
//! over a cycle ([`run_backward`]); and the all-electric range built on it.

mod backward;
mod dynamic;
mod electric_range;
mod energy_audit;
mod forward;

pub use backward::{
    run_backward, run_backward_recording, BackwardRecord, BackwardRun, ElectricalRun, InitialCharge, Recording,
};
pub use dynamic::{run_dynamic, ChassisRecord, DynamicOptions, DynamicRun};
pub use electric_range::{run_electric_range, ElectricRangeRun, RangeEnd, RangeRecord};
pub use energy_audit::{stored_energy_out_j, EnergyAudit};
pub use forward::{
    run_forward, run_forward_cycle, CycleDriver, Driver, DriverCommand, ForwardRun, HeldPedal, Observation,
    PowertrainRecord,
};
