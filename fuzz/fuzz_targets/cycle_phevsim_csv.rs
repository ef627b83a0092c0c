//! The phevsim CSV cycle reader (see cycle_check.rs).
#![no_main]

#[path = "cycle_check.rs"]
mod cycle_check;

libfuzzer_sys::fuzz_target!(|data: &[u8]| cycle_check::check("time_s,speed_mps\n", data));
